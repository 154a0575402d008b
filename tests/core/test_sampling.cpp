#include <gtest/gtest.h>

#include "base/rng.h"
#include "base/sampling.h"

using namespace lc;

TEST(Sampling, CosineHemisphereIsUnitAndUpper) {
    RNG rng(7);
    for (int i = 0; i < 10000; ++i) {
        Vec3 w = sampleCosineHemisphere({rng.uniform(), rng.uniform()});
        EXPECT_NEAR(length(w), 1.f, 1e-4f);
        EXPECT_GE(w.z, 0.f);
    }
}

// The concentric map's polynomial sine and cosine: within 2 ulp of the double-precision functions over the
// angles it takes, and the map itself within 2.5e-7 of the map written with std::sin and std::cos.
TEST(Sampling, QuarterPiSinCosIsWithinTwoUlp) {
    const int n = 1 << 20;
    for (int i = 0; i <= n; ++i) {
        float x = float(-kPi / 4 + (kPi / 2) * double(i) / n), s, c;
        sinCosQuarterPi(x, &s, &c);
        double ts = std::sin(double(x)), tc = std::cos(double(x));
        if (ts != 0) {
            EXPECT_LE(std::abs(s - ts), 2 * std::ldexp(1.0, std::ilogb(ts) - 23)) << x;
        }
        EXPECT_LE(std::abs(c - tc), 2 * std::ldexp(1.0, std::ilogb(tc) - 23)) << x;
    }
    for (int i = 0; i < 512; ++i)
        for (int j = 0; j < 512; ++j) {
            Point2 u((i + 0.5f) / 512, (j + 0.5f) / 512), d = sampleUniformDiskConcentric(u);
            double ox = 2.0 * u.x - 1, oy = 2.0 * u.y - 1, r, theta;
            if (std::abs(ox) > std::abs(oy)) {
                r = ox;
                theta = kPi / 4 * (oy / ox);
            } else {
                r = oy;
                theta = kPi / 2 - kPi / 4 * (ox / oy);
            }
            EXPECT_NEAR(d.x, r * std::cos(theta), 2.5e-7);
            EXPECT_NEAR(d.y, r * std::sin(theta), 2.5e-7);
        }
}

TEST(Sampling, Distribution1DMatchesWeights) {
    Distribution1D d({1, 0, 3});
    EXPECT_NEAR(d.pmf(0), 0.25f, 1e-6f);
    EXPECT_EQ(d.pmf(1), 0.f);
    RNG rng(3);
    int counts[3] = {0, 0, 0};
    const int n = 40000;
    for (int i = 0; i < n; ++i) counts[d.sampleDiscrete(rng.uniform())]++;
    EXPECT_EQ(counts[1], 0);  // a zero-weight item is never drawn
    EXPECT_NEAR(counts[0] / double(n), 0.25, 0.01);
}

TEST(Sampling, Distribution2DPdfIntegratesToOne) {
    std::vector<float> v = {1, 2, 3, 4, 0, 0, 5, 1};
    Distribution2D d(v, 4, 2);
    double sum = 0;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) sum += d.pdf({(x + 0.5f) / 4, (y + 0.5f) / 2}) / 8.0;
    EXPECT_NEAR(sum, 1.0, 1e-5);
    RNG rng(11);
    for (int i = 0; i < 1000; ++i) {
        float pdf;
        Point2 p = d.sample({rng.uniform(), rng.uniform()}, &pdf);
        EXPECT_GT(pdf, 0.f);
        EXPECT_NEAR(pdf, d.pdf(p), 1e-3f * pdf);
    }
}

TEST(Sampling, RngIsReproducible) {
    RNG a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 100; ++i) {
        uint32_t x = a.nextUInt();
        EXPECT_EQ(x, b.nextUInt());
        differs |= (x != c.nextUInt());
    }
    EXPECT_TRUE(differs);
}
