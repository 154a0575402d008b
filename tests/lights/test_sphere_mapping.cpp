#include <gtest/gtest.h>

#include "base/rng.h"
#include "base/sampling.h"
#include "host/lights/sphere_mapping.h"

using namespace lc;

namespace {
float dist(const Vec3& a, const Vec3& b) { return length(a - b); }
}  // namespace

TEST(EqualAreaMapping, KnownPoints) {
    EXPECT_LT(dist(equalAreaSquareToSphere({0.5f, 0.5f}), {0, 0, 1}), 1e-6f);
    EXPECT_LT(dist(equalAreaSquareToSphere({1.f, 0.5f}), {1, 0, 0}), 1e-6f);
    EXPECT_LT(dist(equalAreaSquareToSphere({0.f, 0.5f}), {-1, 0, 0}), 1e-6f);
    EXPECT_LT(dist(equalAreaSquareToSphere({0.5f, 1.f}), {0, 1, 0}), 1e-6f);
    EXPECT_LT(dist(equalAreaSquareToSphere({0.5f, 0.f}), {0, -1, 0}), 1e-6f);
    for (Point2 c : {Point2(0, 0), Point2(1, 0), Point2(0, 1), Point2(1, 1)})
        EXPECT_LT(dist(equalAreaSquareToSphere(c), {0, 0, -1}), 1e-6f);
}

TEST(EqualAreaMapping, RoundTripsSquareToSphereToSquare) {
    RNG rng(1);
    for (int i = 0; i < 20000; ++i) {
        Point2 uv(rng.uniform(), rng.uniform());
        Vec3 d = equalAreaSquareToSphere(uv);
        ASSERT_NEAR(length(d), 1.f, 2e-6f);
        Point2 back = equalAreaSphereToSquare(d);
        ASSERT_NEAR(back.x, uv.x, 1e-5f) << uv.x << " " << uv.y;
        ASSERT_NEAR(back.y, uv.y, 1e-5f) << uv.x << " " << uv.y;
    }
}

TEST(EqualAreaMapping, RoundTripsSphereToSquareToSphere) {
    RNG rng(2);
    for (int i = 0; i < 20000; ++i) {
        Vec3 d = sampleUniformSphere({rng.uniform(), rng.uniform()});
        Point2 uv = equalAreaSphereToSquare(d);
        ASSERT_GE(uv.x, 0.f);
        ASSERT_LE(uv.x, 1.f);
        ASSERT_GE(uv.y, 0.f);
        ASSERT_LE(uv.y, 1.f);
        ASSERT_LT(dist(equalAreaSquareToSphere(uv), d), 1e-5f);
    }
}

// The Jacobian determinant |dd/du x dd/dv| of an area-preserving map onto the sphere is 4 pi everywhere (away from
// the fold lines u' = 0, v' = 0 and |u'| + |v'| = 1 where the map is only continuous).
TEST(EqualAreaMapping, JacobianIsFourPi) {
    const double h = 1e-3;
    int checked = 0;
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j < 64; ++j) {
            Point2 p((i + 0.5f) / 64, (j + 0.5f) / 64);
            float u = 2 * p.x - 1, v = 2 * p.y - 1;
            float margin = 4 * float(h);
            if (std::abs(u) < margin || std::abs(v) < margin || std::abs(std::abs(u) + std::abs(v) - 1) < margin)
                continue;
            auto m = [](float x, float y) { return equalAreaSquareToSphere({x, y}); };
            float fh = float(h);
            Vec3 du = (m(p.x + fh, p.y) - m(p.x - fh, p.y)) / (2 * fh);
            Vec3 dv = (m(p.x, p.y + fh) - m(p.x, p.y - fh)) / (2 * fh);
            EXPECT_NEAR(length(cross(du, dv)), 4 * kPi, 4 * kPi * 5e-3f) << p.x << " " << p.y;
            ++checked;
        }
    EXPECT_GT(checked, 3000);
}

// Uniform points in the square must land uniformly on the sphere: 10 bins in z (uniform on [-1,1] for a uniform
// sphere) times 10 in phi give 100 cells of equal solid angle. Pearson chi-square, 99 degrees of freedom; 148.2 is
// the 0.999 quantile, so a correct map fails with probability 1e-3 (and never for this fixed seed).
TEST(EqualAreaMapping, UniformSquareGivesUniformSphere) {
    const int nz = 10, nphi = 10, n = 200000;
    std::vector<int> counts(nz * nphi, 0);
    RNG rng(3);
    for (int i = 0; i < n; ++i) {
        Vec3 d = equalAreaSquareToSphere({rng.uniform(), rng.uniform()});
        int iz = std::min(nz - 1, int((d.z + 1) / 2 * nz));
        float phi = std::atan2(d.y, d.x);
        if (phi < 0) phi += 2 * kPi;
        int ip = std::min(nphi - 1, int(phi / (2 * kPi) * nphi));
        counts[iz * nphi + ip]++;
    }
    double expected = double(n) / (nz * nphi), chi2 = 0;
    for (int c : counts) chi2 += sqr(float(c - expected)) / expected;
    EXPECT_LT(chi2, 148.2);
    // And a gross distortion would be caught: the z histogram of a non-area-preserving map (the square's radius
    // used as the polar angle) is far from uniform.
    std::vector<int> wrong(nz, 0);
    for (int i = 0; i < n; ++i) {
        float u = 2 * rng.uniform() - 1, v = 2 * rng.uniform() - 1;
        float z = std::cos(kPi * std::min(1.f, std::sqrt(u * u + v * v)));
        wrong[std::min(nz - 1, int((z + 1) / 2 * nz))]++;
    }
    double chi2Wrong = 0, expWrong = double(n) / nz;
    for (int c : wrong) chi2Wrong += sqr(float(c - expWrong)) / expWrong;
    EXPECT_GT(chi2Wrong, 1000);
}

// The pixel just outside an edge of an equal-area image, wrapped, must be the pixel whose center is next to the
// edge pixel's center on the sphere.
TEST(EqualAreaMapping, WrapFindsSphereNeighbours) {
    const int n = 16;
    auto center = [&](int x, int y) { return equalAreaSquareToSphere({(x + 0.5f) / n, (y + 0.5f) / n}); };
    float spacing = std::sqrt(4 * kPi / (n * n));  // typical angular distance between neighbouring centers
    for (int i = 0; i < n; ++i) {
        const int edges[4][4] = {{-1, i, 0, i}, {n, i, n - 1, i}, {i, -1, i, 0}, {i, n, i, n - 1}};
        for (const auto& e : edges) {
            int x = e[0], y = e[1];
            wrapEqualAreaPixel(n, &x, &y);
            ASSERT_GE(x, 0);
            ASSERT_LT(x, n);
            ASSERT_GE(y, 0);
            ASSERT_LT(y, n);
            float angle = std::acos(clampf(dot(center(x, y), center(e[2], e[3])), -1, 1));
            EXPECT_LT(angle, 1.5f * spacing) << "outside (" << e[0] << ", " << e[1] << ")";
        }
    }
}

TEST(LatLongMapping, ConventionAndRoundTrip) {
    // Row 0 looks along +z, u = 0 along +x, u = 1/4 along +y.
    EXPECT_LT(dist(latLongSquareToSphere({0.3f, 0.f}), {0, 0, 1}), 1e-6f);
    EXPECT_LT(dist(latLongSquareToSphere({0.7f, 1.f}), {0, 0, -1}), 1e-6f);
    EXPECT_LT(dist(latLongSquareToSphere({0.f, 0.5f}), {1, 0, 0}), 1e-6f);
    EXPECT_LT(dist(latLongSquareToSphere({0.25f, 0.5f}), {0, 1, 0}), 1e-6f);
    RNG rng(4);
    for (int i = 0; i < 20000; ++i) {
        Point2 uv(rng.uniform(), 0.001f + 0.998f * rng.uniform());
        Vec3 d = latLongSquareToSphere(uv);
        Point2 back = latLongSphereToSquare(d);
        float du = std::abs(back.x - uv.x);
        ASSERT_LT(std::min(du, 1 - du), 2e-5f);
        ASSERT_NEAR(back.y, uv.y, 2e-5f);
    }
}
