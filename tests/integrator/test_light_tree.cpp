#include <gtest/gtest.h>

#include "base/rng.h"
#include "integrator/light_tree.h"

using namespace lc;

static VPLSet randomVPLs(size_t n, uint64_t seed, bool wildIntensities = false) {
    VPLSet s;
    RNG rng(seed);
    for (size_t i = 0; i < n; ++i) {
        VPL v;
        v.kind = VPLKind(i % kVPLKindCount);
        v.p = Point3(rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, rng.uniform() * 4 - 2);
        v.n = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f));
        float scale = wildIntensities ? std::pow(10.f, rng.uniform() * 24 - 12) : 1.f;
        v.intensity = RGB(rng.uniform(), rng.uniform(), rng.uniform()) * scale;
        if (v.kind == VPLKind::Spot) {
            v.cosFalloffEnd = std::cos(radians(10 + 60 * rng.uniform()));
            v.cosFalloffStart = std::min(1.f, v.cosFalloffEnd + 0.05f);
        }
        s.lights.push_back(v);
    }
    return s;
}

class TreeBuilders : public ::testing::TestWithParam<TreeBuilder> {};

TEST_P(TreeBuilders, TreesHoldEveryLightOnceWithConsistentClusters) {
    VPLSet vpls = randomVPLs(2000, 3);
    for (int k = 0; k < kVPLKindCount; ++k) {
        LightTree t = LightTree::build(vpls, VPLKind(k), GetParam(), 9, RepresentativeChoice::Random);
        EXPECT_EQ(t.lightCount(), 500u);
        EXPECT_EQ(t.validate(vpls), "") << "kind " << k;
        // Leaves are not stored: n - 1 nodes of 64 bytes.
        EXPECT_EQ(t.memoryBytes(), 499u * 64u);
        EXPECT_LE(t.depth(), GetParam() == TreeBuilder::TopDown ? 10 : 64);
    }
}

TEST_P(TreeBuilders, BuildIsDeterministic) {
    VPLSet vpls = randomVPLs(20000, 5);
    LightTree a = LightTree::build(vpls, VPLKind::Oriented, GetParam(), 1, RepresentativeChoice::Random);
    LightTree b = LightTree::build(vpls, VPLKind::Oriented, GetParam(), 1, RepresentativeChoice::Random);
    ASSERT_EQ(a.memoryBytes(), b.memoryBytes());
    ASSERT_EQ(a.root(), b.root());
    for (uint32_t i = 0; i + 1 < a.lightCount(); ++i) {
        EXPECT_EQ(a.node(i).representative, b.node(i).representative);
        EXPECT_EQ(a.node(i).child[0], b.node(i).child[0]);
    }
}

TEST_P(TreeBuilders, WildlyUnequalIntensitiesStayFiniteAndAddUp) {
    VPLSet vpls = randomVPLs(4000, 8, true);
    LightTree t = LightTree::build(vpls, VPLKind::Omni, GetParam(), 2, RepresentativeChoice::Random);
    EXPECT_EQ(t.validate(vpls), "");
    EXPECT_TRUE(t.node(t.root()).intensity.isFinite());
}

TEST_P(TreeBuilders, SingleAndCoincidentLights) {
    VPLSet one = randomVPLs(1, 1);
    LightTree t = LightTree::build(one, VPLKind::Omni, GetParam(), 0, RepresentativeChoice::Random);
    EXPECT_TRUE(isLeaf(t.root()));
    EXPECT_EQ(t.memoryBytes(), 0u);
    VPLSet same;
    for (int i = 0; i < 300; ++i) {
        VPL v;
        v.kind = VPLKind::Oriented;
        v.n = Vec3(0, 0, 1);
        v.intensity = RGB(1.f);
        same.lights.push_back(v);
    }
    LightTree s = LightTree::build(same, VPLKind::Oriented, GetParam(), 0, RepresentativeChoice::Random);
    EXPECT_EQ(s.validate(same), "");
    EXPECT_NEAR(s.node(s.root()).intensity.g, 300.f, 1e-3f);
}

// Representatives are drawn in proportion to intensity: over many builds (seeds) the root's representative
// is light i with frequency I_i / sum I.
TEST(LightTree, RepresentativeFrequencyFollowsIntensity) {
    VPLSet vpls;
    const float w[4] = {1, 2, 3, 4};
    for (int i = 0; i < 4; ++i) {
        VPL v;
        v.kind = VPLKind::Omni;
        v.p = Point3(float(i), 0, 0);
        v.intensity = RGB(w[i]);
        vpls.lights.push_back(v);
    }
    int counts[4] = {0, 0, 0, 0};
    const int builds = 20000;
    for (int s = 0; s < builds; ++s) {
        LightTree t =
            LightTree::build(vpls, VPLKind::Omni, TreeBuilder::TopDown, uint64_t(s), RepresentativeChoice::Random);
        counts[t.node(t.root()).representative]++;
    }
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(counts[i] / double(builds), w[i] / 10.0, 0.015) << "light " << i;
}

// Central representatives: valid trees, the same for every seed, and each node keeps the child representative
// nearer the cluster's luminance-weighted mean.
TEST_P(TreeBuilders, CentralRepresentativesAreValidAndIgnoreTheSeed) {
    VPLSet vpls = randomVPLs(4000, 11);
    for (int k = 0; k < kVPLKindCount; ++k) {
        LightTree a = LightTree::build(vpls, VPLKind(k), GetParam(), 1, RepresentativeChoice::Central);
        LightTree b = LightTree::build(vpls, VPLKind(k), GetParam(), 2, RepresentativeChoice::Central);
        LightTree r = LightTree::build(vpls, VPLKind(k), GetParam(), 1, RepresentativeChoice::Random);
        EXPECT_EQ(a.validate(vpls), "") << "kind " << k;
        int differFromRandom = 0;
        for (uint32_t i = 0; i + 1 < a.lightCount(); ++i) {
            EXPECT_EQ(a.node(i).representative, b.node(i).representative);
            differFromRandom += a.node(i).representative != r.node(i).representative;
        }
        EXPECT_GT(differFromRandom, 0) << "kind " << k;  // the same tree shape, other choices
    }
}

TEST(LightTree, CentralRepresentativeIsNearerTheWeightedMean) {
    // Lights at x = 0, 1, 2, 10 with luminances 1, 3, 3, 1: the median split pairs {0, 1} (mean 0.75: light 1)
    // and {2, 10} (mean 4: light 2); the root's mean 19/8 is nearer light 2 than light 1.
    VPLSet vpls;
    const float x[4] = {0, 1, 2, 10}, w[4] = {1, 3, 3, 1};
    for (int i = 0; i < 4; ++i) {
        VPL v;
        v.kind = VPLKind::Omni;
        v.p = Point3(x[i], 0, 0);
        v.intensity = RGB(w[i]);
        vpls.lights.push_back(v);
    }
    LightTree t = LightTree::build(vpls, VPLKind::Omni, TreeBuilder::TopDown, 0, RepresentativeChoice::Central);
    ASSERT_EQ(t.validate(vpls), "");
    const LightTreeNode& root = t.node(t.root());
    EXPECT_EQ(root.representative, 2u);
    EXPECT_EQ(t.node(root.child[0]).representative, 1u);
    EXPECT_EQ(t.node(root.child[1]).representative, 2u);
}

INSTANTIATE_TEST_SUITE_P(Both, TreeBuilders, ::testing::Values(TreeBuilder::TopDown, TreeBuilder::BottomUp));
