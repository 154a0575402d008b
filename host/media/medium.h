// Participating media (pbrt-v4 chapter 11). The interface is written for tracking against a majorant so that
// grid media (OpenVDB/NanoVDB) can follow the homogeneous one without changing the integrators.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "base/rgb.h"
#include "base/rng.h"
#include "host/core/interaction.h"
#include "host/core/transform.h"
#include "host/parser/params.h"

namespace lc {

// Henyey-Greenstein phase function (pbrt-v4 11.3.1); p() includes the 1/(4 pi) normalization.
struct HGPhaseFunction {
    float g = 0;
    float p(const Vec3& wo, const Vec3& wi) const;
    // Samples wi given wo (both pointing away from the scattering point); pdf == p.
    Vec3 sample(const Vec3& wo, Point2 u, float* pdf) const;
};

// A real scattering event sampled along a ray.
struct MediumScatter {
    float t = 0;            // ray parameter of the event
    RGB weight;             // throughput multiplier: sigma_s * Tr / pdf
    HGPhaseFunction phase;
};

class Medium {
  public:
    virtual ~Medium() = default;
    // Samples a scattering event on ray in (0, tMax) (ray.d may be unnormalized: t is in units of ray.d).
    // On return *weight holds the throughput multiplier: with an event, sigma_s Tr / pdf; without one,
    // Tr(tMax) / P(no event). Emission is handled by the integrator through Le().
    virtual std::optional<MediumScatter> sample(const Ray& ray, float tMax, RNG& rng, RGB* weight) const = 0;
    // Transmittance along ray over (0, tMax); rng is for unbiased estimators of heterogeneous media.
    virtual RGB transmittance(const Ray& ray, float tMax, RNG& rng) const = 0;
    virtual bool isEmissive() const { return false; }
    virtual std::string toString() const = 0;
};

// Homogeneous medium: closed-form transmittance; distances are sampled with one-sample spectral MIS
// over the three channels' extinction (the single-collision special case of spectral tracking).
class HomogeneousMedium : public Medium {
  public:
    HomogeneousMedium(const RGB& sigmaA, const RGB& sigmaS, float g)
        : sigmaA_(sigmaA), sigmaS_(sigmaS), sigmaT_(sigmaA + sigmaS), phase_{g} {}
    std::optional<MediumScatter> sample(const Ray& ray, float tMax, RNG& rng, RGB* weight) const override;
    RGB transmittance(const Ray& ray, float tMax, RNG& rng) const override;
    std::string toString() const override;

  private:
    RGB sigmaA_, sigmaS_, sigmaT_;
    HGPhaseFunction phase_;
};

// MakeNamedMedium ... "string type" "homogeneous": "sigma_a", "sigma_s", "scale", "g", "preset" (not
// supported: error), "Le"/"Lescale" (emission: error unless zero). Other types name the supported set.
std::shared_ptr<Medium> createMedium(const std::string& type, const ParameterDictionary& params,
                                     const Transform& renderFromMedium, const FileLoc& loc);

}  // namespace lc
