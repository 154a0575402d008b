// White-furnace tests of every BxDF in bxdf_cases.cpp (fixed seeds): the directional albedo is at most 1 (plus
// Monte-Carlo noise) for every wo, reaches its lossless bound where one applies, and two independent estimators
// (sampling the BxDF, uniform sampling of f) agree.
#include <gtest/gtest.h>

#include "base/rng.h"
#include "base/sampling.h"
#include "tests/materials/bsdf_checks.h"
#include "tests/materials/bxdf_cases.h"

using namespace lc;
using namespace lc::test;

namespace {

class BxDFStatistics : public ::testing::TestWithParam<BxDFCase> {};

std::string caseName(const ::testing::TestParamInfo<BxDFCase>& info) { return bxdfCaseName(info.param.name); }

// Directions for wo: above and (mirrored) below the surface, from near-normal to grazing.
std::vector<Vec3> furnaceDirections() {
    std::vector<Vec3> ws;
    for (float theta : {0.5f, 10.f, 30.f, 50.f, 70.f, 85.f, 89.f}) {
        ws.push_back(directionDeg(theta, 37));
        ws.push_back(directionDeg(180 - theta, 200));
    }
    return ws;
}

}  // namespace

TEST_P(BxDFStatistics, EnergyConservation) {
    const BxDFCase& c = GetParam();
    auto bxdf = c.make();
    // Transmission into the less dense side is scaled by eta^2 > 1 in Radiance mode (radiance is not
    // conserved there), so energy is checked in Importance mode, where it is.
    TransportMode mode = (c.props & kTransmissive) ? TransportMode::Importance : TransportMode::Radiance;
    uint64_t seed = 1;
    for (const Vec3& wo : furnaceDirections()) {
        AlbedoEstimate a = albedoBySampling(*bxdf, wo, mode, 20000, seed++);
        for (int ch = 0; ch < 3; ++ch) {
            EXPECT_LE(a.mean[ch], 1 + 1e-5f + 4 * a.stdError[ch])
                << c.name << " wo.z = " << wo.z << " channel " << ch << " albedo " << a.mean[ch] << " +- "
                << a.stdError[ch];
            bool fromBelowExempt = (c.props & kMinAlbedoOutsideOnly) && wo.z < 0;
            if (c.minAlbedo > 0 && std::abs(wo.z) >= std::cos(radians(70.f)) && !fromBelowExempt) {
                EXPECT_GE(a.mean[ch], c.minAlbedo - 4 * a.stdError[ch])
                    << c.name << " wo.z = " << wo.z << " channel " << ch;
            }
        }
        // The same integral by uniform sampling of f() alone must agree for lobes without deltas.
        if ((c.props & kNonDelta) && !(c.props & kMixedDelta)) {
            AlbedoEstimate u = albedoByUniformSampling(*bxdf, wo, mode, 100000, seed++);
            for (int ch = 0; ch < 3; ++ch) {
                float sigma = std::sqrt(sqr(a.stdError[ch]) + sqr(u.stdError[ch]));
                EXPECT_NEAR(a.mean[ch], u.mean[ch], 5 * sigma + 1e-4f)
                    << c.name << " wo.z = " << wo.z << " channel " << ch;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllBxDFs, BxDFStatistics, ::testing::ValuesIn(bxdfCases()), caseName);

