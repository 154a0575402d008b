// BSDF interface (pbrt-v4 chapter 9 conventions): BxDFs work in a local shading frame with z = shading normal;
// BSDF converts world directions to that frame. f() excludes the cosine; integrators multiply |cos theta_i|.
#pragma once

#include <optional>

#include "base/rgb.h"
#include "base/vecmath.h"
#include "bounds/material_bounds.h"

namespace lc {

enum BxDFFlags : unsigned {
    kBxDFUnset = 0,
    kBxDFReflection = 1 << 0,
    kBxDFTransmission = 1 << 1,
    kBxDFDiffuse = 1 << 2,
    kBxDFGlossy = 1 << 3,
    kBxDFSpecular = 1 << 4,  // delta distribution: never evaluated by f(), only sampled
    kBxDFDiffuseReflection = kBxDFDiffuse | kBxDFReflection,
    kBxDFDiffuseTransmission = kBxDFDiffuse | kBxDFTransmission,
    kBxDFGlossyReflection = kBxDFGlossy | kBxDFReflection,
    kBxDFGlossyTransmission = kBxDFGlossy | kBxDFTransmission,
    kBxDFSpecularReflection = kBxDFSpecular | kBxDFReflection,
    kBxDFSpecularTransmission = kBxDFSpecular | kBxDFTransmission,
    kBxDFAll = kBxDFDiffuse | kBxDFGlossy | kBxDFSpecular | kBxDFReflection | kBxDFTransmission
};

// Which way light flows along the path being traced (non-symmetric scattering at refraction, pbrt-v4 9.5.2).
enum class TransportMode { Radiance, Importance };

// Which lobes sample() may choose from.
enum class BxDFReflTransFlags : unsigned { Reflection = 1, Transmission = 2, All = 3 };

struct BSDFSample {
    RGB f;
    Vec3 wi;
    float pdf = 0;
    unsigned flags = kBxDFUnset;
    float eta = 1;              // relative IOR for transmission (for Russian roulette's radiance scaling)
    bool pdfIsProportional = false;  // pdf only known up to a constant (stochastic layered lobes)
    bool isSpecular() const { return flags & kBxDFSpecular; }
    bool isTransmission() const { return flags & kBxDFTransmission; }
    bool isReflection() const { return flags & kBxDFReflection; }
};

class BxDF {
  public:
    virtual ~BxDF() = default;
    virtual unsigned flags() const = 0;
    virtual RGB f(const Vec3& wo, const Vec3& wi, TransportMode mode) const = 0;
    // uc picks a lobe, u the direction. nullopt when no sample is produced.
    virtual std::optional<BSDFSample> sample(const Vec3& wo, float uc, Point2 u, TransportMode mode,
                                             BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const = 0;
    virtual float pdf(const Vec3& wo, const Vec3& wi, TransportMode mode,
                      BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const = 0;
    // Adds this BxDF's non-delta lobes, seen from wo, to a description for the lightcuts material bounds
    // (bounds/material_bounds.h). The default claims nothing it cannot prove: an unbounded lobe, so clusters
    // are refined to leaves. Delta lobes are never described (integrators follow them).
    virtual void describeLobes(const Vec3& wo, MaterialLobes* lobes) const {
        (void)wo;
        lobes->otherMax = kInfinity;
    }
};

// A BxDF placed on a surface. An empty BSDF (no bxdf) marks an interface between media: rays pass through.
class BSDF {
  public:
    BSDF() = default;
    BSDF(const Normal3& ns, const Vec3& dpdu, const BxDF* bxdf)
        : frame_(Frame::fromNormalTangent(ns, dpdu)), bxdf_(bxdf) {}
    explicit operator bool() const { return bxdf_ != nullptr; }
    unsigned flags() const { return bxdf_ ? bxdf_->flags() : kBxDFUnset; }
    // True when the BSDF has a non-delta lobe (light sampling is worthwhile).
    bool isNonSpecular() const { return flags() & (kBxDFDiffuse | kBxDFGlossy); }
    const Frame& frame() const { return frame_; }
    const Vec3& shadingNormal() const { return frame_.z; }
    const BxDF* bxdf() const { return bxdf_; }
    Vec3 toLocal(const Vec3& w) const { return frame_.toLocal(w); }
    Vec3 fromLocal(const Vec3& w) const { return frame_.fromLocal(w); }

    RGB f(const Vec3& woWorld, const Vec3& wiWorld, TransportMode mode = TransportMode::Radiance) const {
        Vec3 wo = toLocal(woWorld), wi = toLocal(wiWorld);
        if (wo.z == 0) return {};
        return bxdf_->f(wo, wi, mode);
    }
    std::optional<BSDFSample> sample(const Vec3& woWorld, float uc, Point2 u,
                                     TransportMode mode = TransportMode::Radiance,
                                     BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const {
        Vec3 wo = toLocal(woWorld);
        // One object, built by the BxDF and returned as is: copying the sample into another optional would
        // store it in pieces that straddle its fields, and the caller's loads would stall on them.
        std::optional<BSDFSample> bs = wo.z != 0 && (bxdf_->flags() & unsigned(sampleFlags))
                                           ? bxdf_->sample(wo, uc, u, mode, sampleFlags)
                                           : std::optional<BSDFSample>();
        if (!bs || bs->f.isBlack() || bs->pdf == 0 || bs->wi.z == 0)
            bs.reset();
        else
            bs->wi = fromLocal(bs->wi);
        return bs;
    }
    // f() and pdf() (all lobes) with one change of frame, as light sampling needs both.
    RGB fAndPdf(const Vec3& woWorld, const Vec3& wiWorld, float* pdfOut,
                TransportMode mode = TransportMode::Radiance) const {
        Vec3 wo = toLocal(woWorld), wi = toLocal(wiWorld);
        if (wo.z == 0) {
            *pdfOut = 0;
            return {};
        }
        *pdfOut = bxdf_->pdf(wo, wi, mode, BxDFReflTransFlags::All);
        return bxdf_->f(wo, wi, mode);
    }
    float pdf(const Vec3& woWorld, const Vec3& wiWorld, TransportMode mode = TransportMode::Radiance,
              BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const {
        Vec3 wo = toLocal(woWorld), wi = toLocal(wiWorld);
        if (wo.z == 0) return 0;
        return bxdf_->pdf(wo, wi, mode, sampleFlags);
    }

  private:
    Frame frame_;
    const BxDF* bxdf_ = nullptr;
};

}  // namespace lc
