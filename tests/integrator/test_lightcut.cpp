#include <gtest/gtest.h>

#include <tuple>

#include "integrator/lightcut.h"
#include "integrator/vpl_generator.h"
#include "mock_host.h"

using namespace lc;

namespace {

// Lights on a ceiling-like slab above the receivers (mock_host.h).
VPLSet sceneVPLs(size_t n, uint64_t seed) { return test::slabVPLs(n, seed, 2, 3); }

RGB exactSum(const VPLSet& vpls, const ShadingPoint& sp, const ManyLightHost& host) {
    RGB L(0.f);
    for (const VPL& v : vpls.lights)
        L += vplUnshadowed(v, sp, vpls.minDist2) * vplTransmittance(v, sp, host);
    return L;
}

}  // namespace

// The cut's error is at most the sum of its nodes' bounds: estimate and truth of a cluster both lie in
// [0, bound]. With shadows (a blocker) and without, over many shading points of every mock material (Lambertian,
// conductors, dielectric, coated); with the adaptive shadow test (representatives of small clusters get the
// cut's visibility ratio) as well, whose skipped leaves are counted in the bound. tests/cuts/ checks the same
// node by node.
class LightcutBound : public ::testing::TestWithParam<float> {};

TEST_P(LightcutBound, ErrorNeverExceedsTheCutsErrorBound) {
    VPLSet vpls = sceneVPLs(3000, 4);
    LightForest forest = LightForest::build(vpls, TreeBuilder::TopDown, 1, RepresentativeChoice::Random);
    test::MockHost host;
    host.blockerZ = 1.f;
    host.blockerHalfWidth = 0.7f;
    LightcutSettings s;
    s.adaptiveShadow = GetParam();
    LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
    int skipped = 0;
    RNG rng(12);
    int checked = 0;
    for (int i = 0; i < 400; ++i) {
        Normal3 n = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, 1.f));
        Vec3 wo = normalize(Vec3(0.2f, 0.1f, 1));
        std::unique_ptr<SurfaceResponse> surf =
            test::makeMockSurface(test::MockMaterial(i % test::kMockMaterialCount), n, wo);
        ShadingPoint sp;
        sp.p = Point3(rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, 0);
        sp.ng = sp.ns = n;
        sp.wo = wo;
        sp.surface = surf.get();
        CutStats st;
        RGB est = cuts.evaluate(sp, &st);
        RGB exact = exactSum(vpls, sp, host);
        float err = std::abs(est.luminance() - exact.luminance());
        EXPECT_LE(err, st.errorBound * 1.001f + 1e-7f) << "point " << i;
        EXPECT_LE(st.cutSize, s.maxCutSize);
        EXPECT_GT(st.cutSize, 0);
        skipped += st.shadowRaysSkipped;
        ++checked;
    }
    EXPECT_EQ(checked, 400);
    if (GetParam() > 0)
        EXPECT_GT(skipped, 0);  // the test must actually skip rays to mean anything
    else
        EXPECT_EQ(skipped, 0);
}

INSTANTIATE_TEST_SUITE_P(AdaptiveShadow, LightcutBound, ::testing::Values(0.f, 0.3f, 0.9f));

// Gather points in a participating medium (no normals, an isotropic phase function as their material term) and
// shadow rays that return a transmittance in (0, 1) per channel (homogeneous fog) besides the blocker's 0:
// refined to the leaves the cut is the brute-force sum, and at the default maxerror its error stays within its
// bound, as on surfaces.
TEST(Lightcut, MediumPointsAndTransmittance) {
    VPLSet vpls = sceneVPLs(2000, 21);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 2, RepresentativeChoice::Random);
    test::MockHost host;
    host.blockerZ = 1.f;
    host.blockerHalfWidth = 0.6f;
    host.fogSigma = RGB(0.1f, 0.3f, 0.6f);
    LightcutSettings exact;
    exact.maxError = 1e-9f;
    exact.maxCutSize = 100000;
    LightcutEvaluator leaves(vpls, forest, host, exact, 0.f), cuts(vpls, forest, host, LightcutSettings{}, 0.f);
    RNG rng(5);
    double relativeError = 0;
    int lit = 0;
    for (int i = 0; i < 200; ++i) {
        test::IsotropicMedium medium(RGB(0.8f, 0.6f, 0.4f), normalize(Vec3(rng.uniform() - 0.5f, 0.3f, 1)));
        ShadingPoint sp;
        sp.p = Point3(rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, rng.uniform() * 1.5f);
        sp.wo = medium.wo;
        sp.surface = &medium;
        ASSERT_TRUE(sp.inMedium());
        RGB truth = exactSum(vpls, sp, host);
        CutStats all, st;
        RGB sum = leaves.evaluate(sp, &all);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], truth[c], 1e-4f * truth[c] + 1e-9f) << "point " << i;
        RGB est = cuts.evaluate(sp, &st);
        EXPECT_LE(std::abs(est.luminance() - truth.luminance()), st.errorBound * 1.001f + 1e-7f) << "point " << i;
        if (truth.luminance() == 0) continue;  // under the blocker: every light is hidden
        EXPECT_LT(st.cutSize, all.cutSize);
        relativeError += std::abs(est.luminance() - truth.luminance()) / truth.luminance();
        ++lit;
    }
    EXPECT_GT(lit, 100);
    EXPECT_LT(relativeError / lit, 0.02);  // the mean relative error of the default cuts
}

// Refining to the leaves (tiny maxerror, unlimited cut) gives the brute-force sum.
TEST(Lightcut, ZeroToleranceEqualsBruteForce) {
    VPLSet vpls = sceneVPLs(500, 9);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 3, RepresentativeChoice::Random);
    test::MockHost host;
    host.blockerZ = 1.5f;
    host.blockerHalfWidth = 0.5f;
    LightcutSettings s;
    s.maxError = 1e-9f;
    s.maxCutSize = 100000;
    LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
    test::LambertSurface surf(Vec3(0, 0, 1), RGB(0.5f), Vec3(0, 0, 1));
    ShadingPoint sp;
    sp.p = Point3(0.3f, -0.2f, 0);
    sp.ng = sp.ns = Vec3(0, 0, 1);
    sp.wo = Vec3(0, 0, 1);
    sp.surface = &surf;
    CutStats st;
    RGB est = cuts.evaluate(sp, &st);
    RGB exact = exactSum(vpls, sp, host);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(est[c], exact[c], 1e-4f * exact[c] + 1e-9f);
    EXPECT_LT(st.errorBound, 1e-6f);
}

namespace {
// Mean relative error and mean cut size of the cuts at `n` random points (seed `seed`) on the floor z = 0 below
// the lights (and the mock host's blocker, if any); each cut's error stays within its bound.
std::pair<double, double> floorErrorAndCut(const VPLSet& vpls, const LightForest& forest,
                                           const test::MockHost& host, const LightcutSettings& s, int n,
                                           uint64_t seed) {
    LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
    test::LambertSurface surf(Vec3(0, 0, 1), RGB(0.8f), Vec3(0, 0, 1));
    RNG rng(seed);
    double errSum = 0, cutSum = 0;
    for (int i = 0; i < n; ++i) {
        ShadingPoint sp;
        sp.p = Point3(rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, 0);
        sp.ng = sp.ns = sp.wo = Vec3(0, 0, 1);
        sp.surface = &surf;
        CutStats st;
        float est = cuts.evaluate(sp, &st).luminance();
        float exact = exactSum(vpls, sp, host).luminance();
        EXPECT_LE(std::abs(est - exact), st.errorBound * 1.001f + 1e-7f) << "point " << i;
        errSum += std::abs(est - exact) / std::max(exact, 1e-6f);
        cutSum += st.cutSize;
    }
    return {errSum / n, cutSum / n};
}
}  // namespace

// Each node of a finished cut has a bound below maxerror times the estimate. The error of a cut is a sum of
// representative-sampling errors, so it falls with maxerror (roughly as the square root of the cut size),
// and at the default 2% its mean stays below 2%; cut sizes stay far below the light count (sublinear cost).
TEST(Lightcut, ErrorFollowsMaxErrorAndCutsStaySmall) {
    VPLSet vpls = sceneVPLs(20000, 21);
    LightForest forest = LightForest::build(vpls, TreeBuilder::TopDown, 5, RepresentativeChoice::Random);
    test::MockHost host;
    double meanError[2], meanCut[2];
    const float maxErrors[2] = {0.02f, 0.005f};
    for (int m = 0; m < 2; ++m) {
        LightcutSettings s;
        s.maxError = maxErrors[m];
        std::tie(meanError[m], meanCut[m]) = floorErrorAndCut(vpls, forest, host, s, 300, 2);
    }
    EXPECT_LT(meanError[0], maxErrors[0]);
    EXPECT_LT(meanError[1], meanError[0]);
    EXPECT_GT(meanCut[1], meanCut[0]);
    EXPECT_LT(meanCut[0], 1000.0);
}

// estimatelevels 2 estimates each cut node from its four grandchildren's representatives instead of its two
// children's: the same bounds refine the same cut, and the estimate comes closer to the exact sum, in the open and
// behind a blocker, every cut staying within its bound (checked in floorErrorAndCut). Measured: mean error
// 1.71% -> 1.06% in the open (cut 112.2 -> 112.8), 2.01% -> 0.89% behind the blocker (325.0 -> 326.7).
TEST(Lightcut, FourRepresentativesLowerTheErrorOfTheSameCut) {
    VPLSet vpls = sceneVPLs(6000, 17);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 2, RepresentativeChoice::Central);
    LightcutSettings two, four;
    four.estimateLevels = 2;
    // Without penumbra refinement, which four representatives trigger more often, the cuts are those of the
    // bounds alone.
    two.penumbraScale = four.penumbraScale = 1.f;
    test::MockHost open, shadowed;
    shadowed.blockerZ = 1.f;
    shadowed.blockerHalfWidth = 0.7f;
    for (const test::MockHost* host : {&open, &shadowed}) {
        auto [errTwo, cutTwo] = floorErrorAndCut(vpls, forest, *host, two, 300, 41);
        auto [errFour, cutFour] = floorErrorAndCut(vpls, forest, *host, four, 300, 41);
        std::printf("%s: two representatives error %.4f%%, cut %.1f; four: %.4f%%, cut %.1f\n",
                    host == &open ? "open" : "shadowed", errTwo * 100, cutTwo, errFour * 100, cutFour);
        EXPECT_LT(errFour, 0.8 * errTwo);
        EXPECT_NEAR(cutFour, cutTwo, 0.05 * cutTwo);
    }
}

// Penumbra refinement: clusters whose two representatives disagree on visibility (and their children) are
// refined to penumbrascale times the threshold. With the blocker that refines further and lowers the error,
// every cut staying within its bound; without it no representatives disagree, so it changes nothing. That it
// spends the cut better than a lower maxerror is checked on a render:
// LightcutsVsVPL.PenumbraRefinementBuysMoreAccuracyPerNodeThanALowerMaxError.
TEST(Lightcut, PenumbraRefinementLowersTheErrorAtShadowEdgesOnly) {
    VPLSet vpls = sceneVPLs(6000, 17);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 2, RepresentativeChoice::Central);
    LightcutSettings off, on;
    off.penumbraScale = 1.f;
    on.penumbraScale = 0.25f;
    test::MockHost open;
    auto [errOpenOff, cutOpenOff] = floorErrorAndCut(vpls, forest, open, off, 200, 31);
    auto [errOpenOn, cutOpenOn] = floorErrorAndCut(vpls, forest, open, on, 200, 31);
    EXPECT_EQ(errOpenOn, errOpenOff);
    EXPECT_EQ(cutOpenOn, cutOpenOff);
    test::MockHost shadowed;
    shadowed.blockerZ = 1.f;
    shadowed.blockerHalfWidth = 0.7f;
    auto [errOff, cutOff] = floorErrorAndCut(vpls, forest, shadowed, off, 400, 31);
    auto [errOn, cutOn] = floorErrorAndCut(vpls, forest, shadowed, on, 400, 31);
    ::testing::Test::RecordProperty("mean_error_off", std::to_string(errOff));
    ::testing::Test::RecordProperty("mean_error_on", std::to_string(errOn));
    ::testing::Test::RecordProperty("mean_cut_off", std::to_string(cutOff));
    ::testing::Test::RecordProperty("mean_cut_on", std::to_string(cutOn));
    std::printf("penumbrascale 1: error %.4f%%, cut %.1f; 0.25: error %.4f%%, cut %.1f\n", errOff * 100, cutOff,
                errOn * 100, cutOn);
    EXPECT_LT(errOn, errOff);
    EXPECT_GT(cutOn, cutOff);
    EXPECT_LT(cutOn, 1.5 * cutOff);
}
