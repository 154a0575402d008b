// Multidimensional lightcuts on the mock host (integrator/mdlc.h): the gather tree's invariants, every pair's
// bound above the exact sum over its gather points and lights, the cut refined to its leaves equal to the brute
// force over the same gather points, and at the default maxerror an error within the cut's bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "integrator/mdlc.h"
#include "integrator/vpl_generator.h"
#include "mock_host.h"

using namespace lc;

namespace {

// Lights of every kind on a slab above the receivers (mock_host.h), reaching down to z = 1.
VPLSet slabVPLs(size_t n, uint64_t seed) {
    VPLSet s = test::slabVPLs(n, seed, 1, 3);
    s.sceneRadius = 10;
    return s;
}

// One pixel's gather points: `n` points in a square of side `size` around `centre` on (or near) the floor, with
// normals spread by `tilt` around +z, of one mock material each (cycling when `material` is -1), strengths of a
// filter weight and a tint.
struct PixelPoints {
    std::vector<GatherPoint> points;
    std::vector<std::unique_ptr<SurfaceResponse>> surfaces;
    double weightSum = 0;
};
PixelPoints pixelPoints(int n, Point3 centre, float size, float tilt, int material, uint64_t seed) {
    PixelPoints px;
    RNG rng(seed);
    for (int i = 0; i < n; ++i) {
        Normal3 nrm = normalize(Vec3(tilt * (rng.uniform() - 0.5f), tilt * (rng.uniform() - 0.5f), 1.f));
        Vec3 wo = normalize(Vec3(0.3f * (rng.uniform() - 0.5f) + 0.2f, 0.1f, 1));
        int m = material >= 0 ? material : i % test::kMockMaterialCount;
        px.surfaces.push_back(test::makeMockSurface(test::MockMaterial(m), nrm, wo));
        GatherPoint g;
        g.sp.p = centre + Vec3(size * (rng.uniform() - 0.5f), size * (rng.uniform() - 0.5f),
                               0.2f * size * (rng.uniform() - 0.5f));
        g.sp.ng = g.sp.ns = nrm;
        g.sp.wo = wo;
        g.sp.surface = px.surfaces.back().get();
        float w = 0.5f + rng.uniform();
        g.strength = RGB(w * (0.6f + 0.4f * rng.uniform()), w, w * (0.6f + 0.4f * rng.uniform())) / float(n);
        g.pixel = 0;
        px.weightSum += w / n;
        px.points.push_back(g);
    }
    return px;
}

RGB bruteForce(const VPLSet& vpls, const std::vector<GatherPoint>& points, const ManyLightHost& host) {
    RGB L(0.f);
    for (const GatherPoint& g : points)
        for (const VPL& v : vpls.lights) L += g.strength * vplUnshadowed(v, g.sp, vpls.minDist2) * vplTransmittance(v, g.sp, host);
    return L;
}

// The leaves (points or lights) under a tree reference.
template <class Tree, class Node>
void leavesOf(const Tree& t, uint32_t ref, std::vector<uint32_t>* out, const Node& (Tree::*node)(uint32_t) const) {
    if (isLeaf(ref)) {
        out->push_back(leafLight(ref));
        return;
    }
    leavesOf(t, (t.*node)(ref).child[0], out, node);
    leavesOf(t, (t.*node)(ref).child[1], out, node);
}

// Up to `nodes` inner nodes of a tree and up to `leaves` of its leaves, as references.
template <class Tree, class Node>
std::vector<uint32_t> someRefs(const Tree& t, size_t nodes, size_t leaves,
                               const Node& (Tree::*node)(uint32_t) const) {
    std::vector<uint32_t> refs, all;
    for (uint32_t i = 0; i < uint32_t(std::min(nodes, t.nodeCount())); ++i) refs.push_back(i);
    leavesOf(t, t.root(), &all, node);
    for (size_t i = 0; i < std::min(leaves, all.size()); ++i) refs.push_back(makeLeafRef(all[i * all.size() / leaves]));
    return refs;
}

}  // namespace

TEST(GatherTree, HoldsEveryPointOnceWithMapsAboveTheirPoints) {
    CubeMapGeometry cube(4);
    for (int n : {1, 2, 3, 17, 64}) {
        PixelPoints px = pixelPoints(n, Point3(0.f), 0.3f, 0.8f, -1, uint64_t(n));
        px.points[0].strength = RGB(0.f);  // dropped: adds nothing
        GatherTree tree;
        tree.build(px.points, &cube, 2.5f, 7);
        EXPECT_EQ(tree.leafCount(), size_t(n - 1));
        EXPECT_EQ(tree.validate(), "") << n << " points";
        if (n > 2) {
            EXPECT_EQ(tree.nodeCount(), size_t(n - 2));
        }
    }
}

// Every pair of a gather-tree node (or point) and a light-tree node (or light) is bounded by pairErrorBound (or,
// for a single point, lightcuts' per-point bound): the exact unshadowed sum over its points and lights, in
// luminance, never exceeds it. Over pixels of every mock material, mixed and alone, tilted normals, and pixels
// whose box reaches into the light slab.
TEST(PairBound, DominatesTheExactSumOfEveryPair) {
    VPLSet vpls = slabVPLs(400, 3);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 1, RepresentativeChoice::Central);
    CubeMapGeometry cube(4);
    int checked = 0, violations = 0;
    std::vector<double> pointRatios, clusterRatios;  // bound / exact sum, for a gather point or cluster
    for (int pixel = 0; pixel < 14; ++pixel) {
        int material = pixel < test::kMockMaterialCount ? pixel : -1;
        float size = pixel == 13 ? 3.f : 0.2f + 0.1f * float(pixel % 3);
        Point3 centre(0.3f * float(pixel % 5) - 0.6f, 0.2f, pixel == 13 ? 1.5f : 0.f);
        PixelPoints px = pixelPoints(24, centre, size, pixel % 2 ? 1.5f : 0.3f, material, uint64_t(100 + pixel));
        GatherTree tree;
        tree.build(px.points, &cube, 2.5f, 9);
        std::vector<uint32_t> gatherRefs = someRefs(tree, tree.nodeCount(), 4, &GatherTree::node);
        for (int k = 0; k < kVPLKindCount; ++k) {
            const LightTree& lt = forest.trees[size_t(k)];
            std::vector<uint32_t> lightRefs = someRefs(lt, 60, 4, &LightTree::node);
            for (uint32_t g : gatherRefs)
                for (uint32_t l : lightRefs) {
                    std::vector<uint32_t> pts, lights;
                    leavesOf(tree, g, &pts, &GatherTree::node);
                    leavesOf(lt, l, &lights, &LightTree::node);
                    double exact = 0;
                    for (uint32_t p : pts)
                        for (uint32_t i : lights)
                            exact += (px.points[p].strength *
                                      vplUnshadowed(vpls.lights[i], px.points[p].sp, vpls.minDist2))
                                         .luminance();
                    ClusterInfo info = lt.info(l, vpls);
                    float bound;
                    if (isLeaf(g)) {
                        info.intensity = info.intensity * px.points[leafLight(g)].strength;
                        bound = clusterErrorBound(info, VPLKind(k), px.points[leafLight(g)].sp, vpls.minDist2);
                    } else {
                        bound = pairErrorBound(tree.box(g), tree.strength(g), tree.texels(g), cube, info,
                                               VPLKind(k), vpls.minDist2);
                    }
                    ++checked;
                    if (exact > 1e-9 && std::isfinite(bound)) (isLeaf(g) ? pointRatios : clusterRatios).push_back(bound / exact);
                    if (!(exact <= bound * (1 + 1e-4) + 1e-12)) {
                        if (++violations <= 5)
                            ADD_FAILURE() << "pixel " << pixel << " kind " << k << " gather " << g << " light " << l
                                          << ": exact " << exact << " > bound " << bound;
                    }
                }
        }
    }
    EXPECT_GT(checked, 10000);
    EXPECT_EQ(violations, 0);
    auto quantile = [](std::vector<double> v, double q) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[size_t(q * double(v.size() - 1))];
    };
    printf("TIGHTNESS pair bound / exact: points median %.3g p90 %.3g (%zu), clusters median %.3g p90 %.3g (%zu)\n",
           quantile(pointRatios, 0.5), quantile(pointRatios, 0.9), pointRatios.size(), quantile(clusterRatios, 0.5),
           quantile(clusterRatios, 0.9), clusterRatios.size());
    // Tightness against the exact sums (the pairs mix every light kind and cone, so many sums are far below any
    // box bound): measured medians 2.2 (one point) and 35.9 (clusters), limits with a quarter of slack, so a
    // looser pair bound fails (tests/mutations/M10).
    EXPECT_LE(quantile(pointRatios, 0.5), 2.75);
    EXPECT_LE(quantile(clusterRatios, 0.5), 45);
}

// Drawn per key, a cluster's representative falls on each point in proportion to its strength (luminance), and
// the child that holds its parent's draw draws the same point.
TEST(GatherTree, PerKeyRepresentativesFollowStrength) {
    PixelPoints px = pixelPoints(8, Point3(0.f), 0.3f, 0.5f, 0, 4);
    for (int i = 0; i < 8; ++i) px.points[size_t(i)].strength = RGB(float(i + 1));
    GatherTree tree;
    tree.build(px.points, nullptr, 2.5f, 3);
    const int draws = 80000;
    std::vector<int> count(8, 0);
    int consistent = 0;
    for (int k = 0; k < draws; ++k) {
        uint64_t key = hashValues(uint64_t(k), 99);
        uint32_t rep = tree.representativeFor(tree.root(), key);
        count[rep]++;
        const GatherTreeNode& root = tree.node(tree.root());
        consistent += tree.representativeFor(root.child[tree.drawnChild(tree.root(), key)], key) == rep;
    }
    EXPECT_EQ(consistent, draws);
    for (int i = 0; i < 8; ++i) {
        double expected = draws * (i + 1) / 36.0, sigma = std::sqrt(expected);
        EXPECT_NEAR(count[size_t(i)], expected, 5 * sigma) << "point " << i;
    }
}

namespace {
struct CutCase {
    GatherRepresentative representative;
    SplitRule rule;
};
class ProductCutCase : public ::testing::TestWithParam<CutCase> {};
}  // namespace

// Refined to its leaves the product cut is the brute force over the same gather points (every mock material, a
// blocker and homogeneous fog: transmittances in (0, 1)); at the default maxerror each pixel's error stays within
// the sum of its cut's bounds, and the cut is far smaller than points x lights.
TEST_P(ProductCutCase, ZeroToleranceIsBruteForceAndErrorsStayWithinTheBound) {
    VPLSet vpls = slabVPLs(600, 9);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 3, RepresentativeChoice::Central);
    test::MockHost host;
    host.blockerZ = 0.7f;
    host.blockerHalfWidth = 0.4f;
    host.fogSigma = RGB(0.05f, 0.1f, 0.2f);
    MdlcSettings exact;
    exact.gatherRepresentative = GetParam().representative;
    exact.splitRule = GetParam().rule;
    exact.maxError = 1e-9f;
    exact.maxCutSize = 100000000;
    MdlcSettings normal = exact;
    normal.maxError = MdlcSettings{}.maxError;
    normal.maxCutSize = MdlcSettings{}.maxCutSize;
    ProductCutEvaluator exactCut(vpls, forest, host, exact, 0.f), normalCut(vpls, forest, host, normal, 0.f);
    double pairsSum = 0;
    for (int pixel = 0; pixel < 12; ++pixel) {
        PixelPoints px = pixelPoints(pixel < 6 ? 16 : 48, Point3(0.25f * float(pixel % 6) - 0.6f, 0.1f, 0.f),
                                     0.15f, pixel % 2 ? 1.2f : 0.2f, pixel < 6 ? pixel : -1, uint64_t(pixel));
        RGB truth = bruteForce(vpls, px.points, host);
        PairCutStats st;
        RGB est = exactCut.evaluate(px.points, px.weightSum, uint64_t(pixel), &st);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(est[c], truth[c], 1e-4f * truth[c] + 1e-9f) << "pixel " << pixel;
        EXPECT_LT(st.errorBound, 1e-6f * truth.luminance());
        est = normalCut.evaluate(px.points, px.weightSum, uint64_t(pixel), &st);
        EXPECT_LE(std::abs(est.luminance() - truth.luminance()), st.errorBound * 1.001f + 1e-7f) << "pixel " << pixel;
        EXPECT_EQ(st.gatherPoints, int(px.points.size()));
        EXPECT_GT(st.gatherSplits + st.lightSplits, 0);
        EXPECT_LE(st.pairs, normal.maxCutSize);
        pairsSum += st.pairs;
    }
    EXPECT_LT(pairsSum / 12, 0.25 * 600 * 32);
}

INSTANTIATE_TEST_SUITE_P(
    RepresentativesAndRules, ProductCutCase,
    ::testing::Values(CutCase{GatherRepresentative::PerLight, SplitRule::LargerExtent},
                      CutCase{GatherRepresentative::Fixed, SplitRule::LargerBox},
                      CutCase{GatherRepresentative::PerLight, SplitRule::Alternate},
                      CutCase{GatherRepresentative::PerLight, SplitRule::SmallerBound}));

namespace {
// The slab's lights spread over `instants` time instants (in instant order, as generateVPLs lays them out), each
// instant's lights carrying the whole light (intensities times instants) and moved by `shift` along x per instant
// (as the VPLs on a moving object: small light clusters hold few instants).
VPLSet timedSlabVPLs(size_t n, uint64_t seed, int instants, float shift) {
    VPLSet s = slabVPLs(n, seed);
    std::vector<VPL> all = s.lights;
    s.lights.clear();
    s.instants = instants;
    s.instantBegin.assign(1, 0);
    s.instantTimes.clear();
    for (int k = 0; k < instants; ++k) {
        for (size_t i = size_t(k); i < n; i += size_t(instants)) {
            VPL v = all[i];
            v.instant = uint16_t(k);
            v.intensity *= float(instants);
            v.p.x += shift * float(k);
            s.lights.push_back(v);
        }
        s.instantBegin.push_back(s.lights.size());
        s.instantTimes.push_back((float(k) + 0.5f) / float(instants));
    }
    return s;
}

RGB bruteForceTimed(const VPLSet& vpls, const std::vector<GatherPoint>& points, const ManyLightHost& host) {
    RGB L(0.f);
    for (const GatherPoint& g : points)
        for (size_t i = vpls.instantBegin[g.sp.instant]; i < vpls.instantBegin[g.sp.instant + 1u]; ++i)
            L += g.strength * vplUnshadowed(vpls.lights[i], g.sp, vpls.minDist2) *
                 vplTransmittance(vpls.lights[i], g.sp, host);
    return L;
}
}  // namespace

// Motion blur's time instants: a light tree over several instants keeps per-instant clusters that add up
// (validate), and the product cut over points of several instants, refined to its leaves, is the brute force in
// which a point meets only its instant's lights (not all of them: that sum differs by far); at the default
// maxerror each pixel's error stays within its cut's bound.
TEST(ProductCutTime, PairsMeetOnlyWithinTheirInstant) {
    const int instants = 8;
    VPLSet vpls = timedSlabVPLs(800, 9, instants, 0.15f);
    for (auto choice : {RepresentativeChoice::Central, RepresentativeChoice::Random}) {
        LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 3, choice);
        for (int k = 0; k < kVPLKindCount; ++k) {
            const LightTree& t = forest.trees[size_t(k)];
            EXPECT_EQ(t.validate(vpls), "") << "kind " << k;
            if (t.nodeCount() > 0) {
                EXPECT_TRUE(t.perInstant());
            }
        }
        // A tree of one instant holds that instant's lights only.
        LightForest one = LightForest::build(vpls, TreeBuilder::BottomUp, 3, choice, 2);
        size_t held = 0;
        for (const LightTree& t : one.trees) {
            EXPECT_EQ(t.validate(vpls), "");
            held += t.lightCount();
        }
        EXPECT_EQ(held, vpls.instantBegin[3] - vpls.instantBegin[2]);
    }
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 3, RepresentativeChoice::Central);
    test::MockHost host;
    host.blockerZ = 0.7f;
    host.blockerHalfWidth = 0.4f;
    MdlcSettings exact;
    exact.maxError = 1e-9f;
    exact.maxCutSize = 100000000;
    ProductCutEvaluator exactCut(vpls, forest, host, exact, 0.f),
        normalCut(vpls, forest, host, MdlcSettings{}, 0.f);
    double pairsSum = 0;
    for (int pixel = 0; pixel < 8; ++pixel) {
        PixelPoints px = pixelPoints(32, Point3(0.25f * float(pixel % 6) - 0.6f, 0.1f, 0.f), 0.15f,
                                     pixel % 2 ? 1.2f : 0.2f, -1, uint64_t(pixel));
        for (size_t i = 0; i < px.points.size(); ++i) px.points[i].sp.instant = uint16_t(i % instants);
        RGB truth = bruteForceTimed(vpls, px.points, host);
        RGB everyInstant = bruteForce(vpls, px.points, host);
        EXPECT_GT(everyInstant.luminance(), 2 * truth.luminance());
        PairCutStats st;
        RGB est = exactCut.evaluate(px.points, px.weightSum, uint64_t(pixel), &st);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(est[c], truth[c], 1e-4f * truth[c] + 1e-9f) << "pixel " << pixel;
        est = normalCut.evaluate(px.points, px.weightSum, uint64_t(pixel), &st);
        EXPECT_LE(std::abs(est.luminance() - truth.luminance()), st.errorBound * 1.001f + 1e-7f)
            << "pixel " << pixel;
        pairsSum += st.pairs;
    }
    printf("mean pairs per pixel at the defaults: %.1f of %d point x light pairs\n", pairsSum / 8, 32 * 800 / 8);
    EXPECT_LT(pairsSum / 8, 0.6 * 32 * 800 / 8);
}

// The intensity term of a timed pair (instantPairWeight) is exactly the sum over its points of S_j times their
// instant's lights' intensities (the paper's bound, S_G times the largest intensity over instants, is ~instants
// times that for a small light cluster of a moving object); the pair bound built on it dominates the exact sum of
// every pair over matching instants.
TEST(PairBound, TimedIntensityTermIsExactAndTheBoundDominates) {
    const int instants = 8;
    VPLSet vpls = timedSlabVPLs(800, 9, instants, 0.15f);
    LightForest forest = LightForest::build(vpls, TreeBuilder::BottomUp, 1, RepresentativeChoice::Central);
    CubeMapGeometry cube(4);
    int checked = 0, inexact = 0, violations = 0;
    std::vector<double> maxFormRatios;  // S_G max_t I_L(t) over the exact term
    for (int pixel = 0; pixel < 8; ++pixel) {
        PixelPoints px = pixelPoints(32, Point3(0.3f * float(pixel % 5) - 0.6f, 0.2f, 0.f), 0.3f,
                                     pixel % 2 ? 1.5f : 0.3f, -1, uint64_t(300 + pixel));
        for (size_t i = 0; i < px.points.size(); ++i)
            px.points[i].sp.instant = uint16_t((i * 5 + pixel) % instants);
        GatherTree tree;
        tree.build(px.points, &cube, 2.5f, 9);
        ASSERT_TRUE(tree.multiInstant());
        ASSERT_EQ(tree.validate(), "");
        std::vector<uint32_t> gatherRefs = someRefs(tree, tree.nodeCount(), 4, &GatherTree::node);
        for (int k = 0; k < kVPLKindCount; ++k) {
            const LightTree& lt = forest.trees[size_t(k)];
            for (uint32_t l : someRefs(lt, 60, 4, &LightTree::node))
                for (uint32_t g : gatherRefs) {
                    if (isLeaf(g)) continue;  // a single point takes lightcuts' bound at its own instant
                    std::vector<uint32_t> pts, lights;
                    leavesOf(tree, g, &pts, &GatherTree::node);
                    leavesOf(lt, l, &lights, &LightTree::node);
                    RGB term(0.f);
                    double exact = 0;
                    for (uint32_t p : pts)
                        for (uint32_t i : lights) {
                            if (vpls.lights[i].instant != px.points[p].sp.instant) continue;
                            term += px.points[p].strength * vpls.lights[i].intensity;
                            exact += (px.points[p].strength *
                                      vplUnshadowed(vpls.lights[i], px.points[p].sp, vpls.minDist2))
                                         .luminance();
                        }
                    RGB w = instantPairWeight(tree, g, lt, l, vpls);
                    for (int c = 0; c < 3; ++c) inexact += std::abs(w[c] - term[c]) > 1e-4f * term[c] + 1e-12f;
                    if (term.luminance() > 0)
                        maxFormRatios.push_back((tree.strength(g) * lt.maxInstantIntensity(l, vpls)).luminance() /
                                                term.luminance());
                    ClusterInfo info = lt.info(l, vpls);
                    info.intensity = RGB(1.f);
                    float bound =
                        pairErrorBound(tree.box(g), w, tree.texels(g), cube, info, VPLKind(k), vpls.minDist2);
                    ++checked;
                    if (!(exact <= bound * (1 + 1e-4) + 1e-12) && ++violations <= 5)
                        ADD_FAILURE() << "pixel " << pixel << " kind " << k << ": exact " << exact << " > bound "
                                      << bound;
                }
        }
    }
    std::sort(maxFormRatios.begin(), maxFormRatios.end());
    printf("TIGHTNESS S_G max_t I_L(t) / exact intensity term: median %.3g p90 %.3g (%zu pairs)\n",
           maxFormRatios[maxFormRatios.size() / 2], maxFormRatios[maxFormRatios.size() * 9 / 10],
           maxFormRatios.size());
    EXPECT_GT(checked, 5000);
    EXPECT_EQ(inexact, 0);
    EXPECT_EQ(violations, 0);
}
