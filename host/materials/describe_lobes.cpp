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

// The base lobe lives in refracted directions, so it is not a microfacet lobe of the outside directions (so
// described, it was measured to under-bound: a rough coat over a smooth metal). It is described as the metal's
// lobe under the coat (Microfacet::coatEta: the bounds refract the directions first). The trapped light is a
// constant in wi, given as a Lambertian lobe of reflectance pi C (f |cos| <= C cos): h <= 1 (a product of
// fractions), so f_trap <= (e / H) h(wo). A coat of eta <= 1 leaves inside cosines unbounded below: no
// description (refined to leaves).
void CoatedConductorBxDF::describeLobes(const Vec3& wo, MaterialLobes* lobes) const {
    Vec3 w = wo.z < 0 ? -wo : wo;  // two-sided: the lower side mirrors the upper one
    if (w.z == 0) return;           // f is 0 for grazing wo
    double eta = coat_.eta();
    if (!base_.effectivelySmooth() && !(eta > 1)) {
        lobes->otherMax = kInfinity;
        return;
    }
    Vec3 woIn;
    if (!base_.effectivelySmooth() && coat_.toInside(w, &woIn) && woIn.z > 0) {
        // The metal's lobe at the inside directions (MaterialLobes::Microfacet::coatEta), times what the coat
        // lets through: Fc, A(wi'), 1 - rho(wi) <= 1. 1e-3 covers the host's float evaluation of f.
        double through = (1 - coat_.albedo(w)) * attenuation(woIn.z).maxComponent();
        MaterialLobes::Microfacet base = microfacetLobe(base_, float(through / (eta * eta) * (1 + 1e-3)));
        base.coatEta = float(eta);
        lobes->addMicrofacet(base);
    }
    // 1e-3 covers the host's float evaluation of f.
    if (hasTrap_) lobes->diffuseReflectance += float(kPi * (trapScale_ * h(w)).maxComponent() * (1 + 1e-3));
    if (coat_.hasReflection() && !coat_.smooth()) lobes->addMicrofacet(microfacetLobe(coat_.distrib(), 1.f));
}

}  // namespace lc
