// The host's lobe descriptions (BxDF::describeLobes, host/materials/describe_lobes.cpp) against the host BxDFs
// themselves: for every BxDF of tests/materials/bxdf_cases.cpp, random wo (grazing included) and random cones and
// boxes of incident directions, materialBound / materialBoundBox must bound f(wo, wi, Radiance) |cos_i| (largest
// RGB channel) at sampled directions and at the maximum over the whole cone or box, searched from the lobes'
// peaks (true_maximum.h). This checks the conventions between the host and bounds/ (eta relative to wo's side,
// the radiance factor in scale, the coated majorants), and measures how tight each BxDF's description is against
// the BxDF's own f |cos|: median and 90th percentile of bound / true maximum, held to tightness_thresholds.inc
// (keys host/<case>/cone and host/<case>/box).
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <memory>

#include "bounds/material_bounds.h"
#include "host/materials/bsdf.h"
#include "tests/bounds/bound_test_util.h"
#include "tests/bounds/tightness_harness.h"
#include "tests/bounds/true_maximum.h"
#include "tests/materials/bxdf_cases.h"

using namespace lc;
using namespace lc::bt;

namespace {

// The host evaluates in float: 1e-3 relative covers its rounding near steep glossy peaks.
constexpr double kHostTol = 1e-3;

Vec3 randomWo(TestRng& r, int i) {
    if (i % 8 == 7) {  // grazing
        double z = (r.chance(0.5) ? 1 : -1) * r.logUniform(1e-5, 1e-2);
        D3 t = uniformSphere(r);
        D3 w = normd(D3(t.x, t.y, 0));
        return unitFloat(D3(w.x * std::sqrt(1 - z * z), w.y * std::sqrt(1 - z * z), z));
    }
    return unitFloat(uniformSphere(r));
}

}  // namespace

class HostLobes : public ::testing::TestWithParam<test::BxDFCase> {};

TEST_P(HostLobes, DescriptionBoundsTheBxDF) {
    std::unique_ptr<BxDF> bxdf = GetParam().make();
    // A reference run (scripts/tightness_reference.sh) draws other configurations, twice as many.
    bool reference = std::getenv("LC_TIGHTNESS_REFERENCE") != nullptr;
    TestRng r(hashValues(std::hash<std::string>()(GetParam().name), reference ? 1 : 0));
    const int configs = reference ? 6000 : 3000;
    long checked = 0, nonzero = 0, violations = 0;
    double worst = 0;
    Ratios coneRatios, boxRatios;
    int evaluations = 0;
    for (int i = 0; i < configs; ++i) {
        Vec3 wo = randomWo(r, i);
        MaterialLobes lobes;
        bxdf->describeLobes(wo, &lobes);
        // A cone of incident directions (directional lights) and a box of vectors toward lights.
        D3 axis = uniformSphere(r);
        if (i % 3 == 0) axis = normd(D3(-wo.x, -wo.y, wo.z) + 0.1 * uniformSphere(r));  // near the mirror
        if (i % 3 == 1) axis = normd(-1.0 * D3(wo) + 0.3 * uniformSphere(r));           // near transmission
        DirectionCone cone{unitFloat(axis), float(std::cos(r.logUniform(1e-3, 1.5)))};
        D3 centre = r.logUniform(1, 10) * normd(D3(cone.axis));
        double ext = lend(centre) * r.logUniform(1e-3, 0.5);
        Bounds3 box((centre - D3(ext, ext * 0.7, ext * 0.4)).f(), (centre + D3(ext * 0.5, ext, ext * 0.8)).f());
        double bc = materialBound(lobes, wo, cone), bb = materialBoundBox(lobes, wo, box);
        D3 a = normd(D3(cone.axis));
        // The host's f |cos| over the whole cone and box, searched from the lobes' peaks (the reference lobes of
        // the description give the peak directions; the value searched is the host's own).
        auto hostFCos = [&](D3 w) {
            Vec3 wif = normd(w).f();
            return double(bxdf->f(wo, wif, TransportMode::Radiance).maxComponent()) * std::abs(double(wif.z));
        };
        RefLobes peaksOf;
        for (int m = 0; m < lobes.microfacetCount; ++m) {
            RefLobes::Mf f;
            f.transmission = lobes.microfacet[m].transmission;
            f.eta = lobes.microfacet[m].eta;
            peaksOf.mf.push_back(f);
        }
        std::vector<D3> seeds = lobePeaks(peaksOf, normd(D3(wo)));
        seeds.push_back(a);
        double tc = maximizeOverCone(hostFCos, a, cone.cosHalfAngle, seeds, SearchBudget(), &evaluations);
        std::vector<D3> boxSeeds = {centre};
        for (const D3& d : seeds) boxSeeds.push_back(lend(centre) * d);
        double tb = maximizeOverBox(hostFCos, box, D3(0, 0, 0), boxSeeds, SearchBudget(), &evaluations);
        for (auto [bound, truth, what] : {std::tuple<double, double, const char*>{bc, tc, "cone"}, {bb, tb, "box"}}) {
            ++checked;
            if (truth > 0) ++nonzero;
            if (bound < truth * (1 - kHostTol)) {
                ++violations;
                worst = std::max(worst, truth / bound);
                if (violations <= 3)
                    ADD_FAILURE() << GetParam().name << ": " << what << " bound " << bound << " < searched f|cos| "
                                  << truth << " at wo (" << wo.x << ", " << wo.y << ", " << wo.z << ")";
            }
        }
        if (i % 8 != 7) {  // tightness over regular (not grazing) wo
            coneRatios.add(bc, tc);
            boxRatios.add(bb, tb);
        }
        for (int k = 0; k < 16; ++k) {
            bool inBox = k % 2;
            D3 wi = inBox ? normd(D3(r.uniform(box.pMin.x, box.pMax.x), r.uniform(box.pMin.y, box.pMax.y),
                                     r.uniform(box.pMin.z, box.pMax.z)))
                          : sampleCone(r, a, cone.cosHalfAngle, 0.2);
            Vec3 wif = wi.f();
            double f = bxdf->f(wo, wif, TransportMode::Radiance).maxComponent() * std::abs(double(wif.z));
            double b = inBox ? bb : bc;
            ++checked;
            if (f > 0) ++nonzero;
            if (b < f * (1 - kHostTol)) {
                ++violations;
                worst = std::max(worst, f / b);
                if (violations <= 3)
                    ADD_FAILURE() << GetParam().name << ": bound " << b << " < f|cos| " << f << " at wo (" << wo.x
                                  << ", " << wo.y << ", " << wo.z << ") wi (" << wif.x << ", " << wif.y << ", "
                                  << wif.z << ")";
            }
        }
    }
    EXPECT_EQ(violations, 0) << GetParam().name << ": worst f / bound " << worst;
    if (GetParam().props & test::kNonDelta) {
        EXPECT_GT(nonzero, checked / 50) << GetParam().name;
        std::string key = "host/" + GetParam().name;
        checkTightness(key + "/cone", coneRatios, 100);
        checkTightness(key + "/box", boxRatios, 100);
        std::printf("%s: %.0f evaluations per configuration\n", GetParam().name.c_str(), evaluations / (2.0 * configs));
    }
}

INSTANTIATE_TEST_SUITE_P(AllBxDFs, HostLobes, ::testing::ValuesIn(test::bxdfCases()),
                         [](const ::testing::TestParamInfo<test::BxDFCase>& info) {
                             std::string n = info.param.name;
                             for (char& c : n) {
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             }
                             return n;
                         });
