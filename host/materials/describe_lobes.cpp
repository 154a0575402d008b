// Each BxDF's non-delta lobes as MaterialLobes, for the lightcuts material bounds (bounds/material_bounds.h).
// Every description must bound f |cos| from above; tests/bounds checks it against these BxDFs.
#include "host/materials/bxdfs.h"
#include "host/materials/coated.h"

namespace lc {

static MaterialLobes::Microfacet microfacetLobe(const TrowbridgeReitz& d, float scale, bool transmission = false,
                                                float eta = 1) {
    MaterialLobes::Microfacet m;
    m.alphaX = d.alphaX();
    m.alphaY = d.alphaY();
    m.scale = scale;
    m.transmission = transmission;
    m.eta = eta;
    return m;
}

void DiffuseBxDF::describeLobes(const Vec3&, MaterialLobes* lobes) const {
    lobes->diffuseReflectance += r_.maxComponent();
}

void DiffuseTransmissionBxDF::describeLobes(const Vec3&, MaterialLobes* lobes) const {
    lobes->diffuseReflectance += r_.maxComponent();
    lobes->diffuseTransmittance += t_.maxComponent();
}

void ConductorBxDF::describeLobes(const Vec3&, MaterialLobes* lobes) const {
    // Fresnel of a conductor is at most 1; a smooth conductor is a delta lobe (followed, not bounded).
    if (!distrib_.effectivelySmooth()) lobes->addMicrofacet(microfacetLobe(distrib_, 1.f));
}

void DielectricBxDF::describeLobes(const Vec3& wo, MaterialLobes* lobes) const {
    if (isSmooth()) return;
    lobes->addMicrofacet(microfacetLobe(distrib_, 1.f));
    // Transmission toward the far side: its relative IOR and the radiance scaling 1/eta'^2 of Radiance
    // transport (F_t <= 1).
    float etaFar = wo.z > 0 ? eta_ : 1 / eta_;
    lobes->addMicrofacet(microfacetLobe(distrib_, 1 / sqr(etaFar), true, etaFar));
}

void ThinDielectricBxDF::describeLobes(const Vec3&, MaterialLobes*) const {}  // delta lobes only

void CoatedDiffuseBxDF::describeLobes(const Vec3& wo, MaterialLobes* lobes) const {
    // f_base = k g(wo) g(wi) with g <= 1: a Lambertian lobe of reflectance pi k g(wo) bounds it.
    Vec3 w = wo.z < 0 ? -wo : wo;  // two-sided: the lower side mirrors the upper one
    lobes->diffuseReflectance += kPi * (k_ * g(w)).maxComponent();
    if (coat_.hasReflection() && !coat_.smooth()) lobes->addMicrofacet(microfacetLobe(coat_.distrib(), 1.f));
}

// Largest value of the GGX distribution: D = 1 / (pi ax ay (cos^2 + sin^2 k)^2) with
// k = cos^2 phi / ax^2 + sin^2 phi / ay^2 >= 1 / max(ax, ay)^2, largest at the pole when k >= 1.
static double maxGGX(const TrowbridgeReitz& d) {
    double ax = d.alphaX(), ay = d.alphaY(), kMin = 1 / sqr(std::max(ax, ay));
    return 1 / (kPi * ax * ay * sqr(std::min(1.0, kMin)));
}

// The base lobe lives in refracted directions, so it is not a microfacet lobe of the outside directions (so
// described, it was measured to under-bound: a rough coat over a smooth metal). Each term is bounded by a
// constant in wi instead, given to the bounds as a Lambertian lobe of reflectance pi C (f |cos| <= C cos):
// - base: Fc, G, A, 1 - rho <= 1 and D <= maxGGX, and the inside cosine of any outside direction is at least
//   sqrt(1 - 1/eta^2) (Snell), so f_base <= (1 - rho(wo)) A(wo') maxGGX / (4 wo'_z sqrt(1 - 1/eta^2) eta^2);
// - trap: h <= 1 (a product of fractions), so f_trap <= (e / H) h(wo).
// A coat of eta <= 1 leaves inside cosines unbounded below: no description (refined to leaves).
void CoatedConductorBxDF::describeLobes(const Vec3& wo, MaterialLobes* lobes) const {
    Vec3 w = wo.z < 0 ? -wo : wo;  // two-sided: the lower side mirrors the upper one
    if (w.z == 0) return;           // f is 0 for grazing wo
    double eta = coat_.eta();
    if (!base_.effectivelySmooth() && !(eta > 1)) {
        lobes->otherMax = kInfinity;
        return;
    }
    double c = 0;
    Vec3 woIn;
    if (!base_.effectivelySmooth() && coat_.toInside(w, &woIn) && woIn.z > 0) {
        double cosMinIn = std::sqrt(1 - 1 / (eta * eta));
        double through = (1 - coat_.albedo(w)) * attenuation(woIn.z).maxComponent();
        c += through * maxGGX(base_) / (4 * double(woIn.z) * cosMinIn * eta * eta);
    }
    if (hasTrap_) c += (trapScale_ * h(w)).maxComponent();
    // 1e-3 covers the host's float evaluation of f.
    lobes->diffuseReflectance += float(kPi * c * (1 + 1e-3));
    if (coat_.hasReflection() && !coat_.smooth()) lobes->addMicrofacet(microfacetLobe(coat_.distrib(), 1.f));
}

}  // namespace lc
