// Deterministic properties every BxDF must have, run over the configurations in bxdf_cases.cpp: reciprocity
// and agreement of sample() with f() and pdf(). The statistical ones are in test_bxdf_statistics.cpp.
#include <gtest/gtest.h>

#include "base/rng.h"
#include "base/sampling.h"
#include "tests/materials/bsdf_checks.h"
#include "tests/materials/bxdf_cases.h"

using namespace lc;
using namespace lc::test;

namespace {

class BxDFProperties : public ::testing::TestWithParam<BxDFCase> {};

std::string caseName(const ::testing::TestParamInfo<BxDFCase>& info) { return bxdfCaseName(info.param.name); }

float relDiff(float a, float b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-6f}); }
// Near-grazing microfacet configurations evaluate 1 - F with F close to 1, where float cancellation leaves only
// a few correct digits of values that are themselves tiny; such values are compared absolutely.
bool closeEnough(float a, float b, float rel) {
    return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + 1e-5f;
}

}  // namespace

TEST_P(BxDFProperties, Reciprocity) {
    const BxDFCase& c = GetParam();
    auto bxdf = c.make();
    RNG rng(17);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        Vec3 wo = sampleUniformSphere({rng.uniform(), rng.uniform()});
        Vec3 wi = sampleUniformSphere({rng.uniform(), rng.uniform()});
        if (std::abs(wo.z) < 1e-3f || std::abs(wi.z) < 1e-3f) continue;
        RGB a, b;
        if (sameHemisphere(wo, wi) || (c.props & kTransmissive) == 0) {
            a = bxdf->f(wo, wi, TransportMode::Radiance);
            b = bxdf->f(wi, wo, TransportMode::Radiance);
        } else {
            // Non-symmetric scattering at refraction (pbrt-v4 section 9.5.2): the adjoint BSDF used for
            // importance equals the radiance BSDF with the directions swapped.
            a = bxdf->f(wo, wi, TransportMode::Importance);
            b = bxdf->f(wi, wo, TransportMode::Radiance);
        }
        for (int ch = 0; ch < 3; ++ch) {
            if (a[ch] == 0 && b[ch] == 0) continue;
            ++checked;
            ASSERT_TRUE(closeEnough(a[ch], b[ch], 2e-3f))
                << c.name << " wo " << wo.x << "," << wo.y << "," << wo.z << " wi " << wi.x << "," << wi.y << ","
                << wi.z << ": " << a[ch] << " vs " << b[ch];
        }
    }
    if (c.props & kNonDelta) {
        EXPECT_GT(checked, 1000) << c.name;
    }
}

TEST_P(BxDFProperties, SampleAgreesWithFAndPdf) {
    const BxDFCase& c = GetParam();
    auto bxdf = c.make();
    RNG rng(5);
    int nonDelta = 0, delta = 0;
    for (int i = 0; i < 20000; ++i) {
        Vec3 wo = sampleUniformSphere({rng.uniform(), rng.uniform()});
        TransportMode mode = (i & 1) ? TransportMode::Importance : TransportMode::Radiance;
        auto s = bxdf->sample(wo, rng.uniform(), {rng.uniform(), rng.uniform()}, mode);
        if (!s) continue;
        ASSERT_GT(s->pdf, 0) << c.name;
        ASSERT_TRUE(s->f.isFinite()) << c.name;
        ASSERT_NEAR(length(s->wi), 1.f, 1e-3f) << c.name;
        ASSERT_EQ(s->flags & ~bxdf->flags(), 0u) << c.name << ": sampled lobe not among the BxDF's flags";
        ASSERT_EQ(s->isTransmission(), !sameHemisphere(wo, s->wi)) << c.name;
        if (s->isSpecular()) {
            ++delta;
            continue;
        }
        ++nonDelta;
        RGB f = bxdf->f(wo, s->wi, mode);
        float pdf = bxdf->pdf(wo, s->wi, mode);
        ASSERT_LT(relDiff(s->pdf, pdf), 1e-3f) << c.name << " sample pdf " << s->pdf << " pdf() " << pdf;
        for (int ch = 0; ch < 3; ++ch)
            ASSERT_LT(relDiff(s->f[ch], f[ch]), 1e-3f) << c.name << " sample f " << s->f[ch] << " f() " << f[ch];
    }
    if (c.props & kDeltaOnly) {
        EXPECT_EQ(nonDelta, 0) << c.name;
        // Delta lobes are never evaluated: f() and pdf() are zero for any pair of directions.
        for (int i = 0; i < 1000; ++i) {
            Vec3 wo = sampleUniformSphere({rng.uniform(), rng.uniform()});
            Vec3 wi = sampleUniformSphere({rng.uniform(), rng.uniform()});
            EXPECT_TRUE(bxdf->f(wo, wi, TransportMode::Radiance).isBlack()) << c.name;
            EXPECT_EQ(bxdf->pdf(wo, wi, TransportMode::Radiance), 0.f) << c.name;
        }
    }
    if (c.props & kNonDelta) {
        EXPECT_GT(nonDelta, 5000) << c.name;
    }
    if (c.props & (kDeltaOnly | kMixedDelta)) {
        EXPECT_GT(delta, 0) << c.name;
    }
}

INSTANTIATE_TEST_SUITE_P(AllBxDFs, BxDFProperties, ::testing::ValuesIn(bxdfCases()), caseName);
