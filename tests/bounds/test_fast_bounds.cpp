// The float fast paths of bounds/fast_bounds.h against the double-precision bounds of geometric_bounds.h
// (themselves checked against sampled maxima in test_tightness.cpp): never below them, and at most a few
// kFastCosineSlack above, over 10^6 random configurations each, with the degenerate ones mixed in (boxes of zero
// size, touching or holding the origin, axes along +-z and the other coordinate axes, boxes far from the origin
// and tiny ones, very thin and very flat boxes).
#include <gtest/gtest.h>

#include <cstdlib>

#include "bound_test_util.h"
#include "bounds/fast_bounds.h"
#include "bounds/material_bounds.h"

using namespace lc;
using namespace lc::bt;

namespace {

// LC_BOUNDS_CONFIGS overrides the count (sanitizer runs; the tightness tests take LC_TIGHTNESS_CONFIGS).
int configCount() {
    const char* e = std::getenv("LC_BOUNDS_CONFIGS");
    return e ? std::max(100, std::atoi(e)) : 1000000;
}
const int kConfigs = configCount();

// A box of vectors: a centre at a log-uniform distance in a random direction, extents from zero to far larger
// than the distance, sometimes flat along one axis, sometimes snapped so a face passes through the origin.
Bounds3 randomVectorBox(TestRng& r) {
    double scale = r.logUniform(1e-6, 1e6);
    D3 c = r.logUniform(1e-3, 1e3) * scale * uniformSphere(r);
    if (r.chance(0.05)) c = D3(0, 0, 0);
    D3 e(r.logUniform(1e-4, 1e3) * scale, r.logUniform(1e-4, 1e3) * scale, r.logUniform(1e-4, 1e3) * scale);
    if (r.chance(0.1)) e = D3(0, 0, 0);  // a single point
    if (r.chance(0.1)) {
        int k = r.index(3);
        (k == 0 ? e.x : (k == 1 ? e.y : e.z)) = 0;  // flat
    }
    Bounds3 b;
    b.pMin = (c - e).f();
    b.pMax = (c + e).f();
    if (r.chance(0.05)) b.pMin[r.index(3)] = 0;  // a face through the origin's plane
    if (r.chance(0.05)) b.pMax[r.index(3)] = 0;
    for (int k = 0; k < 3; ++k)
        if (b.pMin[k] > b.pMax[k]) std::swap(b.pMin[k], b.pMax[k]);
    return b;
}

// Distance of the box from the origin relative to its largest coordinate. Within ~1e-6 of the origin (the
// shading point on the cluster's box, up to float rounding) the fast path may answer 1: conservative, and the
// exact cosine there is not resolvable in float anyway.
double relativeDistanceFromOrigin(const Bounds3& b) {
    double m = 0;
    for (int k = 0; k < 3; ++k) m = std::max({m, std::abs(double(b.pMin[k])), std::abs(double(b.pMax[k]))});
    return m > 0 ? std::sqrt(double(minSquaredLength(b))) / m : 0;
}

Vec3 randomAxis(TestRng& r) {
    if (r.chance(0.1)) {
        Vec3 a(0.f);
        a[r.index(3)] = r.chance(0.5) ? 1.f : -1.f;  // along a coordinate axis, +-z included
        return a;
    }
    return normalize(uniformSphere(r).f());
}

}  // namespace

TEST(FastBounds, MaxCosineNeverBelowTheExactValueAndWithinSlack) {
    TestRng r(101);
    int below = 0, loose = 0, nearOriginLoose = 0;
    double worstExcess = 0;
    for (int i = 0; i < kConfigs; ++i) {
        Bounds3 b = randomVectorBox(r);
        Vec3 a = randomAxis(r);
        float exact = maxCosine(b, a), fast = CosineBox(b).maxCos(a);
        below += fast < exact;
        double excess = double(fast) - double(exact);
        bool nearOrigin = relativeDistanceFromOrigin(b) < 1e-5;
        if (!nearOrigin) worstExcess = std::max(worstExcess, excess);
        nearOriginLoose += nearOrigin && excess > 3 * kFastCosineSlack;
        loose += !nearOrigin && excess > 3 * kFastCosineSlack;
    }
    RecordProperty("near_origin_loose", std::to_string(nearOriginLoose));
    RecordProperty("worst_excess", std::to_string(worstExcess));
    EXPECT_EQ(below, 0);
    EXPECT_EQ(loose, 0) << "worst excess " << worstExcess;
}

TEST(FastBounds, ConeBoundNeverBelowTheExactValueAndWithinSlack) {
    TestRng r(202);
    int below = 0, loose = 0, nearOriginLoose = 0;
    double worstExcess = 0;
    for (int i = 0; i < kConfigs; ++i) {
        Bounds3 b = randomVectorBox(r);
        DirectionCone cone{randomAxis(r), float(r.chance(0.1) ? -1.0 : (r.chance(0.2) ? 1.0 : r.uniform(-1, 1)))};
        float exact = cosineBoundCone(b, cone), fast = cosineBoundConeFast(CosineBox(b), cone);
        below += fast < exact;
        double excess = double(fast) - double(exact);
        worstExcess = std::max(worstExcess, excess);
        // cos(theta - beta) near theta = beta has slope sin(beta) / sin(theta) -> large for tiny angles: the
        // cosine's slack grows by at most sqrt(2 slack) there.
        bool nearOrigin = relativeDistanceFromOrigin(b) < 1e-5;
        nearOriginLoose += nearOrigin && excess > 3 * kFastCosineSlack;
        loose += !nearOrigin && excess > 3 * kFastCosineSlack + std::sqrt(2 * kFastCosineSlack);
    }
    RecordProperty("near_origin_loose", std::to_string(nearOriginLoose));
    RecordProperty("worst_excess", std::to_string(worstExcess));
    EXPECT_EQ(below, 0);
    EXPECT_EQ(loose, 0) << "worst excess " << worstExcess;
}

TEST(FastBounds, VectorBoxHoldsTheExactOneAndDistanceIsNotAbove) {
    TestRng r(303);
    int notContained = 0, distanceAbove = 0;
    for (int i = 0; i < kConfigs; ++i) {
        // Light boxes anywhere up to 1e6 from the origin with sizes down to 1e-6; points near them.
        double far = r.chance(0.5) ? r.logUniform(1, 1e6) : 0;
        D3 base = far * uniformSphere(r);
        double size = r.logUniform(1e-6, 1e2);
        D3 lo = base + size * D3(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
        D3 hi = lo + size * D3(r.u(), r.u(), r.u());
        Bounds3 light(lo.f(), hi.f());
        Point3 p = (base + r.logUniform(1e-7, 1e3) * uniformSphere(r)).f();
        Bounds3 exact = vectorsToPoint(light, p), fast = vectorsToPointFast(light, p);
        for (int k = 0; k < 3; ++k) notContained += fast.pMin[k] > exact.pMin[k] || fast.pMax[k] < exact.pMax[k];
        distanceAbove += minSquaredLengthFast(fast) > minSquaredLength(exact);
    }
    EXPECT_EQ(notContained, 0);
    EXPECT_EQ(distanceAbove, 0);
}

TEST(FastBounds, DegenerateBoxes) {
    Vec3 z(0, 0, 1);
    // Empty box: no directions.
    EXPECT_EQ(CosineBox(Bounds3()).maxCos(z), -1.f);
    EXPECT_EQ(cosineBoundConeFast(CosineBox(Bounds3()), DirectionCone::sphere()), 0.f);
    // Holding or touching the origin: every direction.
    EXPECT_EQ(CosineBox(Bounds3(Point3(-1, -1, -1), Point3(1, 1, 1))).maxCos(-z), 1.f);
    EXPECT_EQ(CosineBox(Bounds3(Point3(0, 0, 0), Point3(1, 1, 1))).maxCos(-z), 1.f);
    // A point straight along -z: cosine -1 toward +z (exact), 1 toward -z.
    Bounds3 below(Point3(0, 0, -2));
    EXPECT_LE(CosineBox(below).maxCos(z), -1 + kFastCosineSlack);
    EXPECT_EQ(CosineBox(below).maxCos(-z), 1.f);
    // NaN or infinite coordinates give no bound rather than a wrong one.
    Bounds3 inf(Point3(1, 1, 1), Point3(kInfinity, 2, 2));
    EXPECT_EQ(CosineBox(inf).maxCos(-z), 1.f);
}

// The glossy fast path: the same lobe bounds fed with CosineBox cosines of the world box, never below the
// double-precision world-box bound, and almost always equal to it. Boxes within 1e-5 (relative) of the origin are
// left out of the comparison: for very elongated ones there the parallelepiped cosines of the double path
// (maxCosMapped) come out up to ~4e-5 above the true maximum (checked against a dense edge search), so the
// fast path may legitimately be below them; its cosines are checked against maxCosine above.
TEST(FastBounds, MaterialBoundNeverBelowTheWorldBoxBound) {
    TestRng r(404);
    int below = 0, configs = 0;
    std::vector<double> ratios;
    for (int i = 0; i < kConfigs / 4; ++i) {
        MaterialLobes lobes;
        if (r.chance(0.7)) lobes.diffuseReflectance = float(r.u());
        if (r.chance(0.2)) lobes.diffuseTransmittance = float(r.u());
        int nmf = 1 + r.index(3);
        for (int j = 0; j < nmf; ++j) {
            MaterialLobes::Microfacet m;
            m.alphaX = float(r.logUniform(1e-3, 1));
            m.alphaY = r.chance(0.5) ? m.alphaX : float(r.logUniform(1e-3, 1));
            m.scale = float(r.uniform(0.05, 1));
            m.transmission = r.chance(0.3);
            if (m.transmission) m.eta = float(r.chance(0.5) ? r.uniform(1.1, 2.5) : 1 / r.uniform(1.1, 2.5));
            lobes.addMicrofacet(m);
        }
        Frame frame = Frame::fromZ(normalize(uniformSphere(r).f()));
        D3 wo = uniformSphere(r);
        if (r.chance(0.05)) wo.z = 1e-3 * (r.chance(0.5) ? 1 : -1);  // grazing
        Vec3 woLocal = normalize(wo.f());
        Bounds3 v = randomVectorBox(r);
        Bounds3 toLights(-v.pMax, -v.pMin);
        float exact = materialBoundBox(lobes, woLocal, toLights, frame);
        float fast = materialBoundFast(lobes, woLocal, CosineBox(v), frame);
        if (relativeDistanceFromOrigin(v) < 1e-5) continue;
        below += fast < exact;
        if (exact > 0 && std::isfinite(exact)) ratios.push_back(double(fast) / exact);
        ++configs;
    }
    std::sort(ratios.begin(), ratios.end());
    double median = ratios[ratios.size() / 2], p90 = ratios[ratios.size() * 9 / 10];
    RecordProperty("ratio_median", std::to_string(median));
    RecordProperty("ratio_p90", std::to_string(p90));
    EXPECT_EQ(below, 0) << "of " << configs;
    EXPECT_LT(median, 1.001);
    EXPECT_LT(p90, 1.01);
}

// diffuseBoundFast (the cut's Lambertian path) against the double-precision world-box bound of the same lobes:
// never below it beyond float rounding, and at most the cosines' slack above.
TEST(FastBounds, DiffuseBoundNeverBelowTheWorldBoxBound) {
    TestRng r(405);
    int below = 0, configs = 0, grazing = 0;
    double worst = 0;
    for (int i = 0; i < kConfigs / 4; ++i) {
        MaterialLobes lobes;
        if (r.chance(0.8)) lobes.diffuseReflectance = float(r.u());
        if (r.chance(0.3)) lobes.diffuseTransmittance = float(r.u());
        Frame frame = Frame::fromZ(normalize(uniformSphere(r).f()));
        D3 wo = uniformSphere(r);
        if (r.chance(0.05)) wo.z = 0;  // grazing: both are 0
        Vec3 woLocal = wo.z == 0 ? Vec3(float(wo.x), float(wo.y), 0.f) : normalize(wo.f());
        Bounds3 v = randomVectorBox(r);
        Bounds3 toLights(-v.pMax, -v.pMin);
        float exact = materialBoundBox(lobes, woLocal, toLights, frame);
        float fast = diffuseBoundFast(lobes.diffuseReflectance, lobes.diffuseTransmittance, woLocal.z, frame.z,
                                      CosineBox(v));
        if (woLocal.z == 0) {
            EXPECT_EQ(fast, 0.f);
            ++grazing;
            continue;
        }
        if (relativeDistanceFromOrigin(v) < 1e-5) continue;  // as above: the double path's own slack
        // The float products round: up to ~1e-7 (relative) below the exact bound on 5 of 181k configurations;
        // clusterErrorBound's factor 1 + 1e-5 covers that, so anything more than 1e-6 below counts.
        below += double(fast) * (1 + 1e-6) < exact;
        worst = std::max(worst, double(fast) - exact);
        ++configs;
    }
    RecordProperty("largest_excess", std::to_string(worst));
    EXPECT_EQ(below, 0) << "of " << configs;
    EXPECT_LE(worst, 2 * kInvPi * 3 * kFastCosineSlack);  // two lobes, each within maxCos's 3 slacks (above)
    EXPECT_GT(grazing, 0);
}

TEST(FastBounds, MaterialBoundRefusesFramesThatAreNotOrthonormal) {
    Frame skew(Vec3(1, 0, 0), Vec3(0.01f, 1, 0), Vec3(0, 0, 1));
    EXPECT_FALSE(isOrthonormalForFastBounds(skew));
    EXPECT_TRUE(isOrthonormalForFastBounds(Frame::fromZ(normalize(Vec3(0.3f, -0.5f, 0.8f)))));
    MaterialLobes lobes;
    MaterialLobes::Microfacet m;
    m.alphaX = m.alphaY = 0.05f;
    lobes.addMicrofacet(m);
    Vec3 wo = normalize(Vec3(0.2f, 0.1f, 1));
    // A box of light directions far from the specular peak: the skewed frame gets the all-directions bound.
    Bounds3 v(Point3(-1, 5, -1.2f), Point3(-0.9f, 5.1f, -1.1f));
    float all = materialBound(lobes, wo, DirectionCone::sphere());
    EXPECT_GE(materialBoundFast(lobes, wo, CosineBox(v), skew), all);
    EXPECT_LT(materialBoundFast(lobes, wo, CosineBox(v), Frame()), all);
}
