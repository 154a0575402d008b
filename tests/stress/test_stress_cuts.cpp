// Integrator-level stress cases (docs/robustness.md, "Numerical stress suite"): 10^6 VPLs in configurations
// that break naive code, trees from both builders, cuts at fixed-seed receivers of the mock host compared with
// the brute-force sum. Each case: every tree validates, every estimate is finite and >= 0, and the error
// against brute force stays within the cut's reported bound.
#include "cut_stress_util.h"

using namespace lc;
using namespace lc::test;

namespace {

constexpr int kReceivers = 120;

MockHost shadowingHost() {
    MockHost h;
    h.blockerZ = 1.f;
    h.blockerHalfWidth = 0.7f;
    return h;
}

// Receivers on the floor and, facing down, above the slab (z = 5): lights whose normals point up reach them.
std::vector<Receiver> floorAndCeilingReceivers(int count, uint64_t seed) {
    std::vector<Receiver> r = floorReceivers(count / 2, seed);
    for (Receiver c : floorReceivers(count - count / 2, seed + 1)) {
        c.p.z = 5;
        c.n.z = -c.n.z;
        c.wo.z = -c.wo.z;
        r.push_back(c);
    }
    return r;
}

float equal(size_t, RNG&) { return 1e-6f; }

// One case per test and builder: 10^6 lights, 120 receivers, ~3-13 s in Release on the shared 2-core machine
// (brute force ~2 s, bottom-up build up to ~8 s).
class StressCuts : public ::testing::TestWithParam<TreeBuilder> {
  protected:
    CutCaseResult check(const VPLSet& vpls, const std::vector<Receiver>& rs, const ManyLightHost& host) const {
        return checkCuts(vpls, rs, host, GetParam());
    }
};

}  // namespace

TEST_P(StressCuts, EqualIntensities) {
    VPLSet vpls = slabVPLs(kStressLights, 1, equal);
    CutCaseResult r = check(vpls, floorReceivers(kReceivers, 11), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Intensities log-uniform over 24 decades: sums, representative choice and thresholds must not overflow or
// lose the bright lights.
TEST_P(StressCuts, LogUniformIntensities1em12To1e12) {
    VPLSet vpls = slabVPLs(kStressLights, 2, [](size_t, RNG& rng) { return std::pow(10.f, rng.uniform() * 24 - 12); });
    CutCaseResult r = check(vpls, floorReceivers(kReceivers, 12), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Every light at one point: zero-size boxes at every level, cluster metric 0 everywhere (ties).
TEST_P(StressCuts, LightsAtOnePoint) {
    VPLSet vpls = slabVPLs(kStressLights, 3, equal);
    for (VPL& v : vpls.lights) v.p = Point3(0.3f, -0.2f, 2.5f);
    CutCaseResult r = check(vpls, floorReceivers(kReceivers, 13), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

TEST_P(StressCuts, ZeroIntensities) {
    VPLSet vpls = slabVPLs(kStressLights, 4, [](size_t, RNG&) { return 0.f; });
    CutCaseResult r = check(vpls, floorReceivers(kReceivers, 14), shadowingHost());
    EXPECT_EQ(r.meanBrute, 0);
    EXPECT_EQ(r.worstRatio, 0);
}

// Half the lights (at random) have zero intensity: representatives must come from the lit half.
TEST_P(StressCuts, MixedZeroAndNonzeroIntensities) {
    VPLSet vpls = slabVPLs(kStressLights, 5, [](size_t, RNG& rng) { return rng.uniform() < 0.5f ? 0.f : 2e-6f; });
    CutCaseResult r = check(vpls, floorReceivers(kReceivers, 15), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Every oriented and spot light shares one normal / axis exactly (zero-angle cones at every level), and every
// directional light one direction (their bottom-up metric is then 0 for every pair: ties).
TEST_P(StressCuts, CoincidentNormals) {
    VPLSet vpls = slabVPLs(kStressLights, 6, equal);
    Vec3 axis = normalize(Vec3(0.3f, 0.2f, -1));
    for (VPL& v : vpls.lights) v.n = axis;
    CutCaseResult r = check(vpls, floorReceivers(kReceivers, 16), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Pairs of oriented lights at the same spot with opposite normals (+n, -n): merged cones are the whole sphere
// from the first level; receivers below and above see one light of each pair.
TEST_P(StressCuts, OppositeNormalPairs) {
    VPLSet vpls = slabVPLs(kStressLights, 7, equal);
    for (size_t i = 0; i < vpls.lights.size(); ++i) {
        VPL& v = vpls.lights[i];
        v.kind = VPLKind::Oriented;
        if (i % 2) {
            v.p = vpls.lights[i - 1].p;
            v.n = -vpls.lights[i - 1].n;
        }
    }
    CutCaseResult r = check(vpls, floorAndCeilingReceivers(kReceivers, 17), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Opposite normals at one point: half the lights face +n, half -n, all at one spot.
TEST_P(StressCuts, OppositeNormalsAtOnePoint) {
    VPLSet vpls = slabVPLs(kStressLights, 8, equal);
    Vec3 axis = normalize(Vec3(-0.2f, 0.1f, -1));
    for (size_t i = 0; i < vpls.lights.size(); ++i) {
        VPL& v = vpls.lights[i];
        v.kind = VPLKind::Oriented;
        v.p = Point3(-0.4f, 0.5f, 2.2f);
        v.n = i % 2 ? -axis : axis;
    }
    CutCaseResult r = check(vpls, floorAndCeilingReceivers(kReceivers, 18), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Oriented, spot and directional lights with axes exactly +z or -z: the frames and cross(z, axis) of naive
// cone code degenerate here (and the directional lights tie in the bottom-up metric).
TEST_P(StressCuts, AxesAlongPlusMinusZ) {
    VPLSet vpls = slabVPLs(kStressLights, 9, equal);
    for (size_t i = 0; i < vpls.lights.size(); ++i) vpls.lights[i].n = Vec3(0, 0, (i / 10) % 2 ? 1.f : -1.f);
    CutCaseResult r = check(vpls, floorAndCeilingReceivers(kReceivers, 19), shadowingHost());
    EXPECT_GT(r.meanBrute, 0);
}

// Receivers placed exactly on VPLs (d = 0 to one light of the tree, the shading point inside boxes at every
// level), with the clamping on and off (minDist2 = 0: the bounds of the containing clusters are +inf until
// the refinement isolates the coincident leaf, whose contribution is 0 by convention).
TEST_P(StressCuts, ReceiversExactlyOnVPLs) {
    for (float minDist2 : {1e-4f, 0.f}) {
        SCOPED_TRACE("minDist2 " + std::to_string(minDist2));
        VPLSet vpls = slabVPLs(kStressLights, 10, equal);
        vpls.minDist2 = minDist2;
        std::vector<Receiver> rs;
        RNG rng(20);
        for (int i = 0; i < kReceivers / 2; ++i) {
            const VPL& v = vpls.lights[size_t(rng.uniform() * float(kStressLights)) % kStressLights];
            if (v.kind == VPLKind::Directional) continue;
            // Facing up (toward the lights above) or down (toward the lights below and the floor).
            Normal3 nrm = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, i % 2 ? 1.f : -1.f));
            rs.push_back({v.p, nrm, nrm});
        }
        CutCaseResult r = check(vpls, rs, MockHost());
        EXPECT_GT(r.meanBrute, 0);
    }
}

// Coincident omni lights of pure red, green and blue: all share one M G V, so a cut of one node (the root) is
// exact in every channel whichever light represents it. The representative's M G V must not be recovered by
// dividing its contribution by its intensity, which loses the channels where that intensity is 0.
TEST_P(StressCuts, CoincidentSingleChannelLightsCutOfOneNodeIsExact) {
    VPLSet vpls = slabVPLs(3000, 11, equal);
    for (size_t i = 0; i < vpls.lights.size(); ++i) {
        VPL& v = vpls.lights[i];
        v.kind = VPLKind::Omni;
        v.p = Point3(0.1f, 0.2f, 2.5f);
        v.intensity = RGB(i % 3 == 0 ? 1e-3f : 0.f, i % 3 == 1 ? 1e-3f : 0.f, i % 3 == 2 ? 1e-3f : 0.f);
    }
    LightForest forest = LightForest::build(vpls, GetParam(), 3, RepresentativeChoice::Random);
    LightcutSettings s;
    s.maxCutSize = 1;
    MockHost host;
    LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
    std::vector<Receiver> rs = floorReceivers(40, 23);
    std::vector<std::array<double, 3>> brute = bruteForce(vpls, rs, host);
    int wrong = 0;
    std::string first;
    for (size_t i = 0; i < rs.size(); ++i) {
        ReceiverShading shading(rs[i]);
        const ShadingPoint& sp = shading.sp;
        CutStats st;
        RGB est = cuts.evaluate(sp, &st);
        EXPECT_EQ(st.cutSize, 1);
        for (int c = 0; c < 3; ++c) {
            if (std::abs(est[c] - brute[i][size_t(c)]) <= 1e-4 * brute[i][size_t(c)]) continue;
            if (wrong++ == 0)
                first = "point " + std::to_string(i) + " channel " + std::to_string(c) + ": cut " +
                        std::to_string(est[c]) + ", brute " + std::to_string(brute[i][size_t(c)]);
        }
    }
    EXPECT_EQ(wrong, 0) << "of " << 3 * rs.size() << " channel values; first " << first;
}

INSTANTIATE_TEST_SUITE_P(Builders, StressCuts, ::testing::Values(TreeBuilder::TopDown, TreeBuilder::BottomUp),
                         [](const ::testing::TestParamInfo<TreeBuilder>& info) {
                             return std::string(info.param == TreeBuilder::TopDown ? "TopDown" : "BottomUp");
                         });

// Lights the bottom-up metric cannot tell apart (all at one point, or all dark: every merge costs 0) must
// still give a balanced tree in about log2(n) rounds of mutual-nearest-neighbour merges. A tie-break toward
// the lowest index in the window merges one pair per round: n rounds of O(n) work and a tree of depth ~n/2.
TEST(StressCutsBottomUp, TiedMetricsGiveABalancedTree) {
    for (bool zero : {false, true}) {
        SCOPED_TRACE(zero ? "zero intensities" : "all at one point");
        VPLSet vpls = slabVPLs(2048, 22, [zero](size_t, RNG&) { return zero ? 0.f : 1.f; });
        for (VPL& v : vpls.lights) {
            v.kind = VPLKind::Omni;
            if (!zero) v.p = Point3(0.f, 0.f, 2.f);
        }
        LightTree t = LightTree::build(vpls, VPLKind::Omni, TreeBuilder::BottomUp, 1, RepresentativeChoice::Random);
        EXPECT_EQ(t.validate(vpls), "");
        EXPECT_LE(t.depth(), 2 * 11 + 1);  // 2048 = 2^11 leaves
    }
}
