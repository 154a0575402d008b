// Bound-tightness tests: for each light type (omni, oriented, directional) and each case of each material family
// (10^5 configurations per case, fixed seeds, one in five degenerate: zero-size clusters, shading points on or
// inside the box, grazing wo, axes along +-z, half-angles 0/90/120/180 degrees, clusters in or across the
// tangent plane), zero violations (bound >= true max * (1 - 1e-4)) of the geometric bound G, the material bound
// M (world box with the shading frame; local box via boxToFrame; cone for directional lights), the product M G
// the cut uses, and the float fast paths of each, where the true maximum is searched over the whole box or cone
// (true_maximum.h); and the median and 90th percentile of bound / true max of the regular and of the degenerate
// configurations against tightness_thresholds.inc (tightness_thresholds.h says why each threshold is what it is).
#include <algorithm>
#include <cstdlib>

#include "tests/bounds/tightness_harness.h"
#include "tests/bounds/tightness_thresholds.h"

using namespace lc;
using namespace lc::bt;

namespace {

const double kAlphas[] = {1e-3, 0.01, 0.1, 0.5, 1};
const double kEtas[] = {1.33, 1.5, 2.4, 1 / 1.33, 1 / 1.5, 1 / 2.4};
const double kNearOneEtas[] = {1.02, 1.05, 1 / 1.02, 1 / 1.05};

MaterialFamily diffuseR() {
    return {"diffuseR", {"R"}, [](TestRng& r, int) {
                Material m;
                m.setDiffuse(r.uniform(0.05, 1), 0);
                return m;
            }};
}

MaterialFamily diffuseT() {
    return {"diffuseT", {"T"}, [](TestRng& r, int) {
                Material m;
                m.setDiffuse(0, r.uniform(0.05, 1));
                return m;
            }};
}

MaterialFamily ggxR() {
    return {"ggxR", {"a=0.001", "a=0.01", "a=0.1", "a=0.5", "a=1", "aniso"}, [](TestRng& r, int c) {
                Material m;
                if (c < 5) {
                    m.addGGX(kAlphas[c], kAlphas[c], 1, false, 1);
                } else {
                    m.addGGX(r.logUniform(0.01, 1), r.logUniform(0.01, 1), 1, false, 1);
                }
                return m;
            }};
}

MaterialFamily ggxT() {
    return {"ggxT", {"a=0.001", "a=0.01", "a=0.1", "a=0.5", "a=1", "aniso", "eta~1"}, [](TestRng& r, int c) {
                Material m;
                // Relative IOR of the far side as seen from wo (both orders of the media), scale 1/eta^2: the
                // radiance factor, as the host describes a dielectric. "eta~1": nearly index-matched media.
                double eta = c == 6 ? kNearOneEtas[r.index(4)] : kEtas[r.index(6)];
                if (c < 5) {
                    m.addGGX(kAlphas[c], kAlphas[c], 1 / (eta * eta), true, eta);
                } else if (c == 5) {
                    m.addGGX(r.logUniform(0.01, 1), r.logUniform(0.01, 1), 1 / (eta * eta), true, eta);
                } else {
                    double a = r.logUniform(1e-3, 1);
                    m.addGGX(a, a, 1 / (eta * eta), true, eta);
                }
                return m;
            }};
}

// A metal's lobe under a dielectric coat (MaterialLobes::Microfacet::coatEta, the coated conductor's base), alone
// and with the coat's own rough reflection lobe.
MaterialFamily coated() {
    return {"coated", {"a=0.001", "a=0.01", "a=0.1", "a=0.5", "aniso", "withcoat"}, [](TestRng& r, int c) {
                const double coatEtas[] = {1.33, 1.5, 2.0};
                double eta = coatEtas[r.index(3)], scale = r.uniform(0.2, 1) / (eta * eta);
                Material m;
                if (c < 4) {
                    m.addCoatedGGX(kAlphas[c], kAlphas[c], scale, eta);
                } else if (c == 4) {
                    m.addCoatedGGX(r.logUniform(0.01, 1), r.logUniform(0.01, 1), scale, eta);
                } else {
                    double a = r.logUniform(0.01, 1);
                    m.addCoatedGGX(a, a, scale, eta);
                    m.addGGX(r.logUniform(0.01, 1), r.logUniform(0.01, 1), 1, false, 1);
                }
                return m;
            }};
}

MaterialFamily sums() {
    return {"sum", {"coated", "roughglass", "diffRT+ggx"}, [](TestRng& r, int c) {
                Material m;
                double a = r.logUniform(0.01, 1);
                if (c == 0) {  // diffuse base under a glossy coat
                    m.setDiffuse(r.uniform(0.2, 0.8), 0);
                    m.addGGX(a, a, r.uniform(0.04, 1), false, 1);
                } else if (c == 1) {  // rough dielectric: reflection and transmission lobes
                    double eta = kEtas[r.index(6)];
                    m.addGGX(a, a, 1, false, 1);
                    m.addGGX(a, a, 1 / (eta * eta), true, eta);
                } else {  // diffuse reflection and transmission with an anisotropic glossy lobe
                    m.setDiffuse(r.uniform(0.1, 0.5), r.uniform(0.1, 0.5));
                    m.addGGX(a, r.logUniform(0.01, 1), r.uniform(0.1, 1), false, 1);
                }
                return m;
            }};
}

}  // namespace

#define LC_TIGHTNESS_TEST(Type, Family, Seed) \
    TEST(Tightness, Type##_##Family) { runFamily(LightType::Type, Family(), tightnessConfigsPerCase(), Seed); }

LC_TIGHTNESS_TEST(Omni, diffuseR, 101)
LC_TIGHTNESS_TEST(Omni, diffuseT, 102)
LC_TIGHTNESS_TEST(Omni, ggxR, 103)
LC_TIGHTNESS_TEST(Omni, ggxT, 104)
LC_TIGHTNESS_TEST(Omni, sums, 105)
LC_TIGHTNESS_TEST(Omni, coated, 106)
LC_TIGHTNESS_TEST(Oriented, diffuseR, 201)
LC_TIGHTNESS_TEST(Oriented, diffuseT, 202)
LC_TIGHTNESS_TEST(Oriented, ggxR, 203)
LC_TIGHTNESS_TEST(Oriented, ggxT, 204)
LC_TIGHTNESS_TEST(Oriented, sums, 205)
LC_TIGHTNESS_TEST(Oriented, coated, 206)
LC_TIGHTNESS_TEST(Directional, diffuseR, 301)
LC_TIGHTNESS_TEST(Directional, diffuseT, 302)
LC_TIGHTNESS_TEST(Directional, ggxR, 303)
LC_TIGHTNESS_TEST(Directional, ggxT, 304)
LC_TIGHTNESS_TEST(Directional, sums, 305)
LC_TIGHTNESS_TEST(Directional, coated, 306)
