// Coated BxDFs: "coateddiffuse" and "coatedconductor" as an ANALYTIC layered model, not pbrt-v4's stochastic
// random walk (pbrt-v4 book section 14.3, LayeredBxDF). Both are reflection-only and two-sided (wo below the
// surface is mirrored to the top, as pbrt-v4's twoSided layers do).
//
// The layer: a dielectric coat (relative IOR eta, smooth or Trowbridge-Reitz rough) over a base, separated by a
// slab of thickness tau with unit extinction, as in pbrt-v4. Notation: mu = cos theta outside, mu' the cosine
// of the refracted direction inside (Snell: sin theta' = sin theta / eta, same azimuth), rho(w) the
// directional albedo of the coat's reflection lobe (the Fresnel term F(mu) when smooth; tabulated by numerical
// integration of the GGX reflection lobe when rough, see CoatTables), A(mu') = exp(-sigma / mu') with
// sigma = tau * (1 - albedo) the attenuation of one pass through the slab. <x> denotes the cosine-weighted
// hemispherical average (1/pi) int x cos dw.
//
// coateddiffuse, f = f_coat + f_base with
//     f_base(wo, wi) = R / (pi eta^2 (1 - R r)) * g(wo) g(wi),   g(w) = (1 - rho(w)) A(mu').
// This is the exact multiple-scattering sum for a smooth coat over a Lambertian base R (light enters with
// 1 - F, crosses the slab, reflects diffusely, and the part reflected back down by the coat, r, returns to
// the base: the geometric series 1 / (1 - R r); 1/eta^2 is the radiance scaling on exit). t and r are the
// escaping and returning fractions of diffuse light leaving the base upward:
//     t = <(1 - rho) A> / eta^2,   r = <rho A^2> / eta^2 + (TIR part: 2 int_0^mu_c A(nu)^2 nu dnu),
// integrated by Gauss-Legendre quadrature (outside directions; mu_c: critical cosine inside). Since t + r <= 1
// and R <= 1 the albedo is <= 1 for every wo, and exactly 1 for R = 1, tau = 0 and a smooth coat. f is
// symmetric in (wo, wi): reciprocal.
//
// coatedconductor, f = f_coat + f_base + f_trap with the first base bounce seen through the coat,
//     f_base(wo, wi) = (1 - rho(wo)) (1 - rho(wi)) A(wo') A(wi') f_cond(wo', wi') / eta^2,
// f_cond the rough-conductor BRDF for the relative IOR (eta_c + i k_c) / eta at the refracted directions, and
// the light that the coat sends back after that first bounce (largely total internal reflection of the
// lobe's tails) as a reciprocal "trapped light" term
//     f_trap(wo, wi) = e h(wo) h(wi) / H,   h(w) = (1 - rho(w)) A(mu') Fc(mu') T(mu', alpha_base, alpha_coat),
// where T is the tabulated fraction of a white GGX lobe leaving w' that the coat reflects back (CoatTables),
// H = int h cos dw normalizes, and e = <A^2> Fbar t / (1 - Fbar r) is the fraction of that light which escapes
// after further diffuse-like bounces between metal (cosine-averaged Fresnel Fbar) and coat (t, r as above).
// Energy: f_trap returns e h(wo) <= the trapped energy. A smooth base gives a delta lobe at the mirror
// direction weighted by the exact series (1 - rho)^2 A^2 Fc / (1 - rho Fc A^2).
//
// How this differs from pbrt-v4's random walk (what is approximated):
// - A rough coat is treated as a smooth one for the refraction geometry (directions refract through the
//   macro normal) with transmittance 1 - rho, where rho is the rough lobe's albedo (so energy still adds up).
//   Anisotropic coats take for rho the largest of the isotropic albedos of their two roughnesses and F (an
//   upper bound, so energy is conserved; the base is a little darker at grazing angles than it could be).
//   For coatedconductor the blur of two passes through a rough coat is folded into the base roughness:
//   alpha_base^2 = alpha_conductor^2 + (alpha_coat (1 - 1/eta))^2 / 2 per axis (small-slope variance sum,
//   in the spirit of Belcour 2018, "Efficient Rendering of Layered Materials").
// - coatedconductor's light after the first bounce is redistributed as if diffuse (f_trap) instead of
//   following the metal's lobe; T ignores the metal's Fresnel variation across the lobe and the slab.
// - Medium scattering is approximated as purely forward: "albedo" only reduces the extinction to absorption,
//   sigma = tau (1 - albedo); the phase asymmetry "g" is ignored, so a thick, bright scattering slab does not
//   glow as pbrt-v4's does. With the default albedo 0 the slab attenuation matches pbrt-v4's exactly.
// - "maxdepth" and "nsamples" have no meaning here (the series are summed to infinity; results are noise-free).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "host/materials/bsdf.h"
#include "host/materials/microfacet.h"

namespace lc {

// Tables for one coat IOR eta, on grids bilinear in (sqrt(mu), sqrt(alpha / kAlphaMax)) of isotropic GGX:
// - albedo(mu, alpha): directional albedo of the coat's reflection lobe D G F / (4 cos cos) seen from outside;
// - trapped(mu', alphaBase, alphaCoat): fraction of a white GGX reflection lobe leaving the inside direction mu'
//   that the coat reflects back down (total internal reflection, else the coat's albedo rho at the outside
//   angle, which is its internal reflectance by reciprocity), linear between coat-roughness levels that are
//   built on first use. Stored as a lower envelope along mu' (see trappedLevel) so that it does not exceed the
//   integral.
class CoatTables {
  public:
    explicit CoatTables(float eta);
    CoatTables(const CoatTables&) = delete;
    CoatTables& operator=(const CoatTables&) = delete;
    // One shared set per eta (built on first use, thread-safe, lives until exit).
    static const CoatTables& forEta(float eta);
    float eta() const { return eta_; }
    float albedo(float mu, float alpha) const;
    float trapped(float muIn, float alphaBase, float alphaCoat) const;
    static constexpr int kMu = 32, kAlpha = 32, kCoatLevels = 12;
    static constexpr float kAlphaMax = 2;  // larger alphas use the value at kAlphaMax

  private:
    const float* trappedLevel(int level) const;
    float eta_, muCritical_;  // inside cosine of total internal reflection (0 when eta <= 1)
    float albedo_[kMu * kAlpha];
    mutable std::atomic<const float*> trapped_[kCoatLevels];
    mutable std::mutex buildMutex_;
    mutable std::vector<std::unique_ptr<float[]>> storage_;
};

// The coat on top: its reflection lobe, albedo and the refraction between outside and inside directions.
class DielectricCoat {
  public:
    DielectricCoat() = default;
    // tables may be null (then looked up by eta when needed).
    DielectricCoat(float eta, const TrowbridgeReitz& distrib, const CoatTables* tables = nullptr);
    float eta() const { return eta_; }
    bool hasReflection() const { return eta_ != 1; }
    bool smooth() const { return smooth_; }
    const TrowbridgeReitz& distrib() const { return distrib_; }
    const CoatTables& tables() const;
    // rho(w) for w in the upper hemisphere (depends on theta only).
    float albedo(const Vec3& w) const;
    // Rough reflection lobe (zero for a smooth coat); wo, wi in the upper hemisphere.
    float f(const Vec3& wo, const Vec3& wi) const;
    float pdf(const Vec3& wo, const Vec3& wi) const;
    bool sample(const Vec3& wo, Point2 u, Vec3* wi) const;
    // Inside direction (pointing up, toward the coat) that leaves along the outside direction w; false when no
    // inside direction does (eta < 1 beyond the critical angle).
    bool toInside(const Vec3& w, Vec3* wIn) const;
    // Outside direction of an upward inside direction; false on total internal reflection.
    bool toOutside(const Vec3& wIn, Vec3* w) const;
    // Escaping (t) and returning (r) fractions of diffuse light leaving the base upward (see the header).
    void diffuseTransport(const RGB& sigma, RGB* t, RGB* r) const;

  private:
    float eta_ = 1.5f;
    TrowbridgeReitz distrib_;
    mutable const CoatTables* tables_ = nullptr;
    bool smooth_ = true;
};

class CoatedDiffuseBxDF final : public BxDF {
  public:
    // thickness: tau of the slab; albedo: its single-scattering albedo (see the header comment).
    CoatedDiffuseBxDF(const RGB& reflectance, const DielectricCoat& coat, float thickness, const RGB& albedo);
    unsigned flags() const override;
    RGB f(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    std::optional<BSDFSample> sample(const Vec3& wo, float uc, Point2 u, TransportMode mode,
                                     BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const override;
    float pdf(const Vec3& wo, const Vec3& wi, TransportMode mode,
              BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const override;
    // The analytic directional albedo of the base term (for tests and lobe selection).
    RGB baseAlbedo(const Vec3& wo) const;

    void describeLobes(const Vec3& wo, MaterialLobes* lobes) const override;

  private:
    RGB g(const Vec3& w) const;  // (1 - rho) A per channel, w in the upper hemisphere
    float topProbability(const Vec3& wo) const;
    RGB r_;
    DielectricCoat coat_;
    RGB sigma_;
    RGB k_;       // R / (pi eta^2 (1 - R r))
    RGB escape_;  // R t / (1 - R r): base albedo = g(wo) * escape_
};

class CoatedConductorBxDF final : public BxDF {
  public:
    // conductorEta / conductorK: the metal's IOR relative to vacuum (divided by the coat's eta here).
    CoatedConductorBxDF(const DielectricCoat& coat, const TrowbridgeReitz& conductor, const RGB& conductorEta,
                        const RGB& conductorK, float thickness, const RGB& albedo);
    unsigned flags() const override;
    RGB f(const Vec3& wo, const Vec3& wi, TransportMode mode) const override;
    std::optional<BSDFSample> sample(const Vec3& wo, float uc, Point2 u, TransportMode mode,
                                     BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const override;
    float pdf(const Vec3& wo, const Vec3& wi, TransportMode mode,
              BxDFReflTransFlags sampleFlags = BxDFReflTransFlags::All) const override;
    const TrowbridgeReitz& baseDistribution() const { return base_; }
    // Directional albedo of the trapped-light term, e h(wo) (for tests).
    RGB trappedAlbedo(const Vec3& wo) const;

    void describeLobes(const Vec3& wo, MaterialLobes* lobes) const override;

  private:
    struct LobeWeights {
        float top = 0, base = 0, trap = 0;  // selection probabilities (sum 1), or all 0 when nothing reflects
    };
    RGB attenuation(float muIn) const;       // A(mu') per channel
    RGB specularBase(const Vec3& wo) const;  // weight of the delta base lobe at the mirror direction
    RGB glossyBase(const Vec3& wo, const Vec3& wi) const;
    float glossyBasePdf(const Vec3& wo, const Vec3& wi) const;
    RGB h(const Vec3& w) const;  // coupling of w to the trapped light
    LobeWeights lobeWeights(const Vec3& wo) const;
    DielectricCoat coat_;
    TrowbridgeReitz base_;
    float baseAlphaIso_ = 0, coatAlphaIso_ = 0;
    RGB eta_, k_;  // relative to the coat
    RGB sigma_;
    bool hasTrap_ = false;
    RGB trapScale_;   // e / H
    RGB trapEscape_;  // e: the trap lobe's albedo is e h(wo)
};

}  // namespace lc
