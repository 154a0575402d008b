// Pixel filters: integrals against quadrature, importance-sampled weights against the filter, distributions.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "base/rng.h"
#include "host/film/filter.h"

using namespace lc;

namespace {

struct Case {
    std::string label;
    std::shared_ptr<Filter> filter;
};

std::vector<Case> allFilters() {
    return {
        {"box", std::make_shared<BoxFilter>()},
        {"box-aniso", std::make_shared<BoxFilter>(Vec2(1.5f, 0.5f))},
        {"triangle", std::make_shared<TriangleFilter>()},
        {"triangle-aniso", std::make_shared<TriangleFilter>(Vec2(1.f, 0.5f))},
        {"gaussian", std::make_shared<GaussianFilter>()},
        {"gaussian-aniso", std::make_shared<GaussianFilter>(Vec2(1.f, 2.5f), 0.7f)},
        {"mitchell", std::make_shared<MitchellFilter>()},
        {"mitchell-aniso", std::make_shared<MitchellFilter>(Vec2(1.5f, 3.f), 0.f, 0.5f)},
    };
}

// Midpoint-rule integral of g(p) * f(p) over the filter's support.
double quadrature(const Filter& f, const std::function<double(Point2, double)>& g, int n = 1000) {
    Vec2 r = f.radius();
    double dx = 2.0 * r.x / n, dy = 2.0 * r.y / n, sum = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            Point2 p(float(-r.x + (i + 0.5) * dx), float(-r.y + (j + 0.5) * dy));
            sum += g(p, f.evaluate(p));
        }
    return sum * dx * dy;
}

// A test function with curvature and asymmetry, to compare sampled and integrated weighted means.
double testFunction(Point2 p) { return (p.x + 0.3) * (p.x + 0.3) + 0.5 * p.y + p.x * p.y + std::cos(2.0 * p.y); }

struct Stats {
    double mean = 0, stderror = 0;
};
template <typename F>
Stats estimate(int n, F&& sampleValue) {
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
        double v = sampleValue(i);
        s += v;
        s2 += v * v;
    }
    double mean = s / n;
    return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean) / n)};
}

}  // namespace

TEST(Filter, IntegralMatchesQuadrature) {
    for (const Case& c : allFilters()) {
        double numeric = quadrature(*c.filter, [](Point2, double f) { return f; });
        EXPECT_NEAR(numeric, c.filter->integral(), 1e-4 * c.filter->integral()) << c.label;
    }
}

TEST(Filter, PbrtDefaultsAndShapes) {
    EXPECT_EQ(BoxFilter().radius().x, 0.5f);
    EXPECT_EQ(TriangleFilter().radius().y, 2.f);
    EXPECT_EQ(GaussianFilter().radius().x, 1.5f);
    EXPECT_EQ(MitchellFilter().radius().y, 2.f);
    // Gaussian: shifted so it vanishes at the radius, positive inside.
    GaussianFilter g;
    EXPECT_NEAR(g.evaluate({1.5f, 0.f}), 0.f, 1e-6f);
    EXPECT_GT(g.evaluate({1.4f, 1.4f}), 0.f);
    EXPECT_EQ(g.evaluate({1.6f, 0.f}), 0.f);
    // Mitchell-Netravali with B = C = 1/3: value (6 - 2B)/6 at 0, zero at |x| = 1 and 2.
    MitchellFilter m;
    EXPECT_NEAR(m.mitchell1D(0.f), 8.f / 9.f, 1e-6f);
    EXPECT_NEAR(m.mitchell1D(1.f), 1.f / 18.f, 1e-6f);  // (B/6) at the knot
    EXPECT_NEAR(m.mitchell1D(2.f), 0.f, 1e-6f);
    EXPECT_LT(m.mitchell1D(1.5f), 0.f);
    // Partition of unity: integer shifts sum to 1 for any B, C (why the 1D integral is 1).
    for (float b : {0.f, 1.f / 3.f, 1.f})
        for (float c : {0.f, 1.f / 3.f, 0.5f}) {
            MitchellFilter mf({2, 2}, b, c);
            for (float x : {0.f, 0.1f, 0.37f, 0.5f, 0.9f}) {
                float s = 0;
                for (int k = -3; k <= 3; ++k) s += mf.mitchell1D(x + float(k));
                EXPECT_NEAR(s, 1.f, 1e-5f) << "B=" << b << " C=" << c << " x=" << x;
            }
        }
}

TEST(Filter, SamplesStayInsideRadiusAndAverageToOne) {
    const int n = 200000;
    for (const Case& c : allFilters()) {
        RNG rng(7);
        Vec2 r = c.filter->radius();
        int outside = 0;
        Stats s = estimate(n, [&](int) {
            FilterSample fs = c.filter->sample({rng.uniform(), rng.uniform()});
            if (std::abs(fs.p.x) > r.x || std::abs(fs.p.y) > r.y) ++outside;
            return double(fs.weight);
        });
        EXPECT_EQ(outside, 0) << c.label;
        // E[f / (pdf * integral)] = 1: the weights integrate to the filter's normalized integral.
        EXPECT_NEAR(s.mean, 1.0, 4 * s.stderror + 1e-6) << c.label;
    }
}

TEST(Filter, WeightedSamplesReproduceFilterMoments) {
    // E[w g(p)] must equal (integral of f g) / (integral of f) for a smooth test function g.
    const int n = 200000;
    for (const Case& c : allFilters()) {
        double expected = quadrature(*c.filter, [](Point2 p, double f) { return f * testFunction(p); }) /
                          double(c.filter->integral());
        RNG rng(11);
        Stats s = estimate(n, [&](int) {
            FilterSample fs = c.filter->sample({rng.uniform(), rng.uniform()});
            return double(fs.weight) * testFunction(fs.p);
        });
        EXPECT_NEAR(s.mean, expected, 4 * s.stderror + 1e-4 * std::abs(expected)) << c.label;
    }
}

TEST(Filter, MitchellNegativeLobesHaveNegativeWeights) {
    MitchellFilter m;
    double absIntegral = quadrature(m, [](Point2, double f) { return std::abs(f); });
    double negIntegral = quadrature(m, [](Point2, double f) { return std::min(f, 0.0); });
    ASSERT_LT(negIntegral, 0);
    const int n = 200000;
    RNG rng(3);
    int negative = 0, signMismatch = 0;
    double maxAbsWeight = 0;
    Stats neg = estimate(n, [&](int) {
        FilterSample fs = m.sample({rng.uniform(), rng.uniform()});
        float f = m.evaluate(fs.p);
        if (fs.weight < 0) ++negative;
        if ((fs.weight < 0) != (f < 0) || (fs.weight > 0) != (f > 0)) ++signMismatch;
        maxAbsWeight = std::max(maxAbsWeight, double(std::abs(fs.weight)));
        return fs.weight < 0 ? double(fs.weight) : 0.0;
    });
    EXPECT_GT(negative, n / 100);
    EXPECT_EQ(signMismatch, 0);
    // The negative lobes' share of the normalized integral is estimated without bias.
    EXPECT_NEAR(neg.mean, negIntegral / m.integral(), 4 * neg.stderror);
    // Sampling follows |f|, so |w| stays near the constant (integral of |f|) / (integral of f).
    EXPECT_LT(maxAbsWeight, 1.5 * absIntegral / m.integral());
}

TEST(Filter, BoxSamplingIsUniform) {
    BoxFilter box(Vec2(0.5f, 1.5f));
    const int bins = 16, n = 256000;
    std::vector<int> count(bins * bins, 0);
    RNG rng(5);
    for (int i = 0; i < n; ++i) {
        FilterSample s = box.sample({rng.uniform(), rng.uniform()});
        ASSERT_EQ(s.weight, 1.f);
        int bx = std::min(bins - 1, int((s.p.x + 0.5f) / 1.f * bins));
        int by = std::min(bins - 1, int((s.p.y + 1.5f) / 3.f * bins));
        ++count[size_t(by * bins + bx)];
    }
    double expected = double(n) / (bins * bins), chi2 = 0;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    // 255 degrees of freedom: 330 is the 0.1% upper tail.
    EXPECT_LT(chi2, 330.0);
}

TEST(Filter, TriangleSamplingFollowsTent) {
    TriangleFilter tri(Vec2(2.f, 1.f));
    const int bins = 20, n = 200000;
    std::vector<int> count(bins, 0);
    RNG rng(9);
    for (int i = 0; i < n; ++i) {
        FilterSample s = tri.sample({rng.uniform(), rng.uniform()});
        ASSERT_EQ(s.weight, 1.f);
        ++count[size_t(std::min(bins - 1, int((s.p.x + 2.f) / 4.f * bins)))];
    }
    // Tent CDF on [-2, 2]: F(x) = (x + 2)^2 / 8 left of 0, 1 - (2 - x)^2 / 8 right of it.
    auto cdf = [](double x) { return x < 0 ? (x + 2) * (x + 2) / 8 : 1 - (2 - x) * (2 - x) / 8; };
    double chi2 = 0;
    for (int b = 0; b < bins; ++b) {
        double e = n * (cdf(-2 + 4.0 * (b + 1) / bins) - cdf(-2 + 4.0 * b / bins));
        chi2 += (count[size_t(b)] - e) * (count[size_t(b)] - e) / e;
    }
    // 19 degrees of freedom: 43.8 is the 0.1% upper tail.
    EXPECT_LT(chi2, 43.8);
}
