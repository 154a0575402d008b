// Upper bounds of the material term M = f(wo, wi) |cos theta_i| over a set of incident directions
// (Lightcuts section 4.1 "material term"), from a description of a BSDF's non-delta lobes. Pure functions:
// the host turns its BSDF into MaterialLobes; delta lobes are followed by the integrator, never bounded.
#pragma once

#include "bounds/geometric_bounds.h"

namespace lc {

// Lobes in the shading frame (z = shading normal); wo is given separately.
struct MaterialLobes {
    // Lambertian parts: f = reflectance / pi on wo's side, transmittance / pi on the other side
    // (max over RGB channels).
    float diffuseReflectance = 0;
    float diffuseTransmittance = 0;
    // Trowbridge-Reitz (GGX) microfacet lobes with the height-correlated Smith G of host/materials/microfacet.h
    // (pbrt-v4 9.6). Reflection (wi on wo's side): f = scale * D(h) G(wo, wi) / (4 |cos_o cos_i|), h the half
    // vector; `scale` bounds F times any tint (<= 1 for conductors and dielectrics). Transmission (wi on the far
    // side, pbrt-v4 9.7.5, generalized half vector h ~ wo + eta wi): f = scale * D(h) G |wi.h| |wo.h| /
    // (|cos_o cos_i| (wi.h + wo.h / eta)^2); `scale` bounds (1 - F) times any tint times the transport's
    // radiance factor (1 / eta^2 for TransportMode::Radiance, 1 for Importance).
    struct Microfacet {
        float alphaX = 1, alphaY = 1;
        float scale = 1;
        bool transmission = false;
        // Transmission only: the relative IOR of the far side, IOR(wi's side) / IOR(wo's side), as seen from the
        // wo the lobes are described for (DielectricBxDF: eta for wo above, 1 / eta for wo below). eta == 1
        // (which the host treats as a delta pass-through) gives +inf.
        float eta = 1;
        // Reflection only, > 1: the lobe lies under a coat of this relative IOR that refracts wo and wi through
        // the macro normal (a coated metal's base): f is the lobe at the inside directions refract(wo),
        // refract(wi), and `scale` includes everything else (transmittances, the coat's 1 / eta^2).
        float coatEta = 0;
    };
    static constexpr int kMaxMicrofacet = 4;
    Microfacet microfacet[kMaxMicrofacet];
    int microfacetCount = 0;
    // Lobes the description cannot bound tightly: an upper bound of f |cos| over all directions (0: none).
    float otherMax = 0;

    bool isDiffuseOnly() const { return microfacetCount == 0 && otherMax == 0; }
    // Beyond kMaxMicrofacet lobes, m is merged into a lobe of the same kind (and eta) as one isotropic lobe
    // that dominates both (alpha = the smallest alpha, scale grown accordingly: see material_bounds.cpp);
    // without such a lobe otherMax becomes +inf (conservative: the integrator refines such clusters).
    void addMicrofacet(const Microfacet& m);
};

// Upper bound of f(wo, wi) |cos theta_i| over unit directions wi in `directions` (shading frame), the sum of the
// lobes' bounds plus otherMax. Every lobe is 0 when wo.z == 0, as in the host. Grazing wo stays finite for the
// microfacet lobes (G <= G1(wo) cancels the 1 / |cos_o|), except where the host's own float tan^2(wo)
// overflows (|cos_o| < ~1e-19): there the host takes Lambda(wo) = 0 and the bound is huge or +inf. +inf never
// comes out otherwise, except for eta == 1 transmission and otherMax = +inf (e.g. a lobe addMicrofacet could not
// fold).
float materialBound(const MaterialLobes& lobes, const Vec3& woLocal, const DirectionCone& directions);
// The same for the directions v / |v| of vectors v = y - p from the shading point toward lights, as a box
// in the shading frame (tighter cosine term than a cone; boxToFrame turns a world box into one).
float materialBoundBox(const MaterialLobes& lobes, const Vec3& woLocal, const Bounds3& vectorsLocal);
// The same for a box of vectors y - p in world space and the shading frame (z = shading normal): tighter than
// materialBoundBox(boxToFrame(...)), which loses the slack of bounding the rotated box, at ~2-3x the cost.
float materialBoundBox(const MaterialLobes& lobes, const Vec3& woLocal, const Bounds3& vectorsWorld,
                       const Frame& shadingFrame);

class CosineBox;
// The fast path of the cut's inner loop (bounds/fast_bounds.h): the directions toward the lights are -v / |v|
// for v in the box `pointMinusLights` (p - y, world space), with cosines from CosineBox. Never below
// materialBoundBox of the same set; a frame that is not orthonormal to 1e-6 gets the bound over all directions.
float materialBoundFast(const MaterialLobes& lobes, const Vec3& woLocal, const CosineBox& pointMinusLights,
                        const Frame& shadingFrame);
bool isOrthonormalForFastBounds(const Frame& f);

}  // namespace lc
