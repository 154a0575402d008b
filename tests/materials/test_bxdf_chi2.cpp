// Chi-square goodness-of-fit tests of sample() against pdf() for every BxDF in bxdf_cases.cpp with non-delta
// lobes (fixed seeds, pbrt-v4 / Mitsuba style), with a control showing the test detects a small mismatch.
#include <gtest/gtest.h>

#include "base/rng.h"
#include "base/sampling.h"
#include "host/materials/bxdfs.h"
#include "tests/materials/bsdf_checks.h"
#include "tests/materials/bxdf_cases.h"

using namespace lc;
using namespace lc::test;

namespace {

class BxDFStatistics : public ::testing::TestWithParam<BxDFCase> {};

std::string caseName(const ::testing::TestParamInfo<BxDFCase>& info) { return bxdfCaseName(info.param.name); }

}  // namespace

TEST_P(BxDFStatistics, ChiSquareSamplingMatchesPdf) {
    const BxDFCase& c = GetParam();
    if (!(c.props & kNonDelta)) GTEST_SKIP() << "delta lobes only";
    auto bxdf = c.make();
    // Significance 1e-3 for the whole suite, split over every (case, wo) run (Sidak correction).
    const std::vector<Vec3> wos = {directionDeg(15, 25), directionDeg(60, 25), directionDeg(85, 25),
                                   directionDeg(130, 70)};
    size_t nonDeltaCases = 0;
    for (const BxDFCase& k : bxdfCases()) nonDeltaCases += (k.props & kNonDelta) ? 1 : 0;
    double runs = double(nonDeltaCases * wos.size());
    double significance = 1 - std::pow(1 - 1e-3, 1 / runs);
    uint64_t seed = 1000;
    for (const Vec3& wo : wos) {
        Chi2Result r = chi2Test(*bxdf, wo, TransportMode::Radiance, 120000, seed++, significance);
        EXPECT_TRUE(r.passed) << c.name << " wo.z = " << wo.z << ": " << r.message;
    }
}

INSTANTIATE_TEST_SUITE_P(AllBxDFs, BxDFStatistics, ::testing::ValuesIn(bxdfCases()), caseName);

namespace {
// Samples one rough conductor but reports f() and pdf() of a slightly rougher one: a sampling bug the
// chi-square test must catch (control for the test's power).
class MismatchedConductor final : public BxDF {
  public:
    MismatchedConductor(float sampledAlpha, float reportedAlpha)
        : sampled_(TrowbridgeReitz(sampledAlpha, sampledAlpha), RGB(1.5f), RGB(2.f)),
          reported_(TrowbridgeReitz(reportedAlpha, reportedAlpha), RGB(1.5f), RGB(2.f)) {}
    unsigned flags() const override { return kBxDFGlossyReflection; }
    RGB f(const Vec3& wo, const Vec3& wi, TransportMode mode) const override { return reported_.f(wo, wi, mode); }
    std::optional<BSDFSample> sample(const Vec3& wo, float uc, Point2 u, TransportMode mode,
                                     BxDFReflTransFlags flags = BxDFReflTransFlags::All) const override {
        auto s = sampled_.sample(wo, uc, u, mode, flags);
        if (s) s->pdf = reported_.pdf(wo, s->wi, mode, flags);
        return s;
    }
    float pdf(const Vec3& wo, const Vec3& wi, TransportMode mode,
              BxDFReflTransFlags flags = BxDFReflTransFlags::All) const override {
        return reported_.pdf(wo, wi, mode, flags);
    }

  private:
    ConductorBxDF sampled_, reported_;
};
}  // namespace

TEST(ChiSquare, DetectsASamplingMismatch) {
    MismatchedConductor wrong(0.3f, 0.33f);
    Chi2Result r = chi2Test(wrong, directionDeg(40, 10), TransportMode::Radiance, 120000, 99, 1e-5);
    EXPECT_FALSE(r.passed) << r.message;
    MismatchedConductor right(0.3f, 0.3f);
    Chi2Result ok = chi2Test(right, directionDeg(40, 10), TransportMode::Radiance, 120000, 99, 1e-5);
    EXPECT_TRUE(ok.passed) << ok.message;
}

TEST(ChiSquare, IncompleteGammaKnownValues) {
    // Q(1, x) = exp(-x); chi-square with 2 dof at 2x.
    for (double x : {0.1, 1.0, 5.0, 30.0}) EXPECT_NEAR(upperIncompleteGammaQ(1, x), std::exp(-x), 1e-12);
    // Q(1/2, x) = erfc(sqrt(x)).
    for (double x : {0.2, 2.0, 9.0}) EXPECT_NEAR(upperIncompleteGammaQ(0.5, x), std::erfc(std::sqrt(x)), 1e-10);
    // Median of chi-square with 100 dof is about 99.334.
    EXPECT_NEAR(upperIncompleteGammaQ(50, 99.334 / 2), 0.5, 1e-3);
}
