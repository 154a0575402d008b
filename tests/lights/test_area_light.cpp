#include <gtest/gtest.h>

#include "base/rng.h"
#include "host/lights/diffuse_area_light.h"
#include "tests/lights/quad_shape.h"

using namespace lc;
using test::QuadShape;

namespace {

LightSampleContext at(const Point3& p, const Normal3& n) {
    LightSampleContext c;
    c.p = p;
    c.n = n;
    return c;
}

// Irradiance at the origin (normal +z) from a rectangle [0,a] x [0,b] at height h parallel to the receiver, with
// one corner straight above it, for unit radiance: pi times the form factor of a differential area to a parallel
// rectangle (Howell's catalog of configuration factors, case B-3).
double cornerRectangleIrradiance(double a, double b, double h) {
    double x = a / h, y = b / h;
    double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
    return 0.5 * (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy));
}

// A rectangle centered above the receiver: four corner rectangles.
double centeredRectangleIrradiance(double a, double b, double h) {
    return 4 * cornerRectangleIrradiance(a / 2, b / 2, h);
}

std::shared_ptr<QuadShape> downwardQuad(float a, float b, float h) {
    // e1 x e2 = (0, 0, -ab): facing down toward the receiver.
    return std::make_shared<QuadShape>(
        std::vector<QuadShape::Quad>{{Point3(-a / 2, -b / 2, h), Vec3(0, b, 0), Vec3(a, 0, 0), false}});
}

struct Estimate {
    double mean, se;
};

Estimate irradiance(const Light& light, const LightSampleContext& ctx, int n, uint64_t seed, int* misses) {
    RNG rng(seed);
    double sum = 0, sum2 = 0;
    *misses = 0;
    for (int i = 0; i < n; ++i) {
        auto s = light.sampleLi(ctx, {rng.uniform(), rng.uniform()});
        if (!s) {
            ++*misses;
            continue;
        }
        double v = s->L.r * std::max(0.f, dot(s->wi, ctx.n)) / s->pdf;
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

}  // namespace

TEST(DiffuseAreaLight, EmitsFromTheFrontOnly) {
    auto quad = downwardQuad(1, 1, 2);
    DiffuseAreaLight one(quad, 0, RGB(1, 2, 3), 2.f, false), two(quad, 0, RGB(1, 2, 3), 2.f, true);
    EXPECT_EQ(one.type(), LightType::Area);
    Normal3 n(0, 0, -1);
    EXPECT_EQ(one.L({0, 0, 2}, n, {0.5f, 0.5f}, {0, 0.3f, -1}).g, 4.f);
    EXPECT_TRUE(one.L({0, 0, 2}, n, {0.5f, 0.5f}, {0, 0.3f, 1}).isBlack());
    EXPECT_EQ(two.L({0, 0, 2}, n, {0.5f, 0.5f}, {0, 0.3f, 1}).b, 6.f);
    // Seen from above (behind), a one-sided light gives nothing.
    RNG rng(20);
    for (int i = 0; i < 100; ++i)
        EXPECT_FALSE(one.sampleLi(at({0, 0, 5}, {0, 0, -1}), {rng.uniform(), rng.uniform()}));
    EXPECT_NEAR(one.phi().r, kPi * 1 * 2, 1e-5f);
    EXPECT_NEAR(two.phi().r, 2 * kPi * 1 * 2, 1e-5f);
    EXPECT_NE(one.toString().find("DiffuseAreaLight"), std::string::npos);
}

TEST(DiffuseAreaLight, SampleLiPdfAgreesWithPdfLi) {
    // A tilted parallelogram and several receivers.
    auto quad = std::make_shared<QuadShape>(
        std::vector<QuadShape::Quad>{{Point3(-1, 0.5f, 2), Vec3(1.5f, 0.2f, 0.3f), Vec3(0.1f, 0.8f, -0.4f),
                                      true}});
    DiffuseAreaLight light(quad, 0, RGB(1), 1.f, true);
    RNG rng(21);
    Point3 refs[] = {{0, 0, 0}, {2, -1, 0.5f}, {-0.5f, 1, 5}};
    int checked = 0;
    for (const Point3& p : refs)
        for (int i = 0; i < 2000; ++i) {
            LightSampleContext ctx = at(p, {0, 0, 1});
            auto s = light.sampleLi(ctx, {rng.uniform(), rng.uniform()});
            if (!s) continue;
            ASSERT_GT(s->pdf, 0.f);
            // Trace the same direction to the light and ask for the density there.
            Ray ray;
            ray.o = p;
            ray.d = s->wi;
            SurfaceInteraction hit;
            ASSERT_TRUE(quad->intersect(0, ray, &hit));
            EXPECT_LT(length(hit.p - s->pLight), 1e-4f);
            float pdf = light.pdfLi(ctx, s->wi, &hit);
            EXPECT_NEAR(pdf, s->pdf, 1e-3f * s->pdf);
            ++checked;
        }
    EXPECT_GT(checked, 5000);
    EXPECT_EQ(light.pdfLi(at({0, 0, 0}, {0, 0, 1}), {0, 0, 1}, nullptr), 0.f);
}

TEST(DiffuseAreaLight, IrradianceMatchesTheRectangleFormula) {
    struct Case {
        float a, b, h;
    } cases[] = {{1, 1, 2}, {0.5f, 2, 0.7f}, {3, 3, 0.5f}};
    for (const Case& c : cases) {
        auto quad = downwardQuad(c.a, c.b, c.h);
        DiffuseAreaLight light(quad, 0, RGB(1.7f), 1.f, false);
        double ref = 1.7 * centeredRectangleIrradiance(c.a, c.b, c.h);
        int misses;
        Estimate e = irradiance(light, at({0, 0, 0}, {0, 0, 1}), 100000, 22, &misses);
        EXPECT_EQ(misses, 0);
        EXPECT_LT(e.se, 0.01 * ref);
        EXPECT_NEAR(e.mean, ref, 5 * e.se) << c.a << " " << c.b << " " << c.h;
    }
    // Off-center: the receiver at a corner sees a single corner rectangle.
    auto quad = std::make_shared<QuadShape>(
        std::vector<QuadShape::Quad>{{Point3(0, 0, 1.2f), Vec3(0, 0.6f, 0), Vec3(0.9f, 0, 0), false}});
    DiffuseAreaLight light(quad, 0, RGB(1), 1.f, false);
    int misses;
    Estimate e = irradiance(light, at({0, 0, 0}, {0, 0, 1}), 100000, 23, &misses);
    double ref = cornerRectangleIrradiance(0.9, 0.6, 1.2);
    EXPECT_NEAR(e.mean, ref, 5 * e.se);
    EXPECT_LT(e.se, 0.01 * ref);
}

TEST(DiffuseAreaLight, SampleLeLeavesTheSurfaceAndRecoversPower) {
    auto quad = downwardQuad(2, 1, 3);
    for (bool twoSided : {false, true}) {
        DiffuseAreaLight light(quad, 0, RGB(1, 1, 1), 1.5f, twoSided);
        RNG rng(24);
        const int n = 20000;
        int down = 0;
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            auto s = light.sampleLe({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, 0);
            ASSERT_TRUE(s);
            ASSERT_GT(s->pdfPos, 0.f);
            ASSERT_GT(s->pdfDir, 0.f);
            EXPECT_NEAR(s->pdfPos, 0.5f, 1e-6f);
            EXPECT_NEAR(s->ray.o.z, 3.f, 1e-3f);
            EXPECT_LE(std::abs(s->ray.o.x), 1.f + 1e-3f);
            EXPECT_LE(std::abs(s->ray.o.y), 0.5f + 1e-3f);
            EXPECT_LT(length(s->n - Vec3(0, 0, -1)), 1e-6f);
            if (s->ray.d.z < 0) ++down;
            if (!twoSided) {
                ASSERT_LT(s->ray.d.z, 0.f);
            }
            // The origin is offset to the side the ray leaves from.
            EXPECT_GT((s->ray.o.z - 3.f) * s->ray.d.z, 0.f);
            sum += s->L.r * std::abs(dot(s->ray.d, s->n)) / (s->pdfPos * s->pdfDir);
        }
        // Cosine-weighted directions make each term exactly pi L A (per side).
        EXPECT_NEAR(sum / n, light.phi().r, 1e-3 * light.phi().r);
        if (twoSided) {
            EXPECT_NEAR(down, n / 2, 5 * std::sqrt(n / 4.0));
        }
    }
}

TEST(DiffuseAreaLight, OnePerPrimitive) {
    auto shape = std::make_shared<QuadShape>(std::vector<QuadShape::Quad>{
        {Point3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), false},
        {Point3(0, 0, 1), Vec3(2, 0, 0), Vec3(0, 1, 0), false}});
    DiffuseAreaLight a(shape, 0, RGB(1), 1.f, false), b(shape, 1, RGB(1), 1.f, false);
    EXPECT_NEAR(a.area(), 1.f, 1e-6f);
    EXPECT_NEAR(b.area(), 2.f, 1e-6f);
    EXPECT_NEAR(b.phi().g, 2 * kPi, 1e-5f);
}
