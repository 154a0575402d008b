#include <gtest/gtest.h>

#include "base/rng.h"
#include "host/lights/distant_light.h"
#include "host/lights/point_light.h"
#include "host/lights/spot_light.h"

using namespace lc;

namespace {
LightSampleContext at(const Point3& p, const Normal3& n = {0, 0, 1}) {
    LightSampleContext c;
    c.p = p;
    c.n = n;
    return c;
}
void expectRGBNear(const RGB& a, const RGB& b, float relTol) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], relTol * std::max(1e-6f, std::abs(b[c])));
}
}  // namespace

TEST(PointLight, InverseSquareIntensity) {
    PointLight light(translate({1, 2, 3}), RGB(2, 3, 4), 0.5f);
    EXPECT_EQ(light.type(), LightType::DeltaPosition);
    auto s = light.sampleLi(at({1, 2, 1}), {0.3f, 0.7f});
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->isDeltaLight);
    EXPECT_EQ(s->pdf, 1.f);
    EXPECT_LT(length(s->wi - Vec3(0, 0, 1)), 1e-6f);
    EXPECT_LT(length(s->pLight - Vec3(1, 2, 3)), 1e-6f);
    expectRGBNear(s->L, RGB(1, 1.5f, 2) / 4, 1e-6f);  // scale * I / d^2 with d = 2
    EXPECT_EQ(light.pdfLi(at({0, 0, 0}), {0, 0, 1}, nullptr), 0.f);
    expectRGBNear(light.phi(), 4 * kPi * RGB(1, 1.5f, 2), 1e-6f);
    EXPECT_NE(light.toString().find("PointLight"), std::string::npos);
}

TEST(PointLight, SampleLeLeavesTheLightAndRecoversPower) {
    PointLight light(translate({-1, 0, 2}), RGB(1, 2, 3), 1.f);
    RNG rng(5);
    RGB sum;
    const int n = 1000;
    for (int i = 0; i < n; ++i) {
        auto s = light.sampleLe({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, 0);
        ASSERT_TRUE(s);
        EXPECT_LT(length(s->ray.o - Vec3(-1, 0, 2)), 1e-6f);
        EXPECT_NEAR(length(s->ray.d), 1.f, 1e-5f);
        EXPECT_GT(s->pdfPos, 0.f);
        EXPECT_GT(s->pdfDir, 0.f);
        sum += s->L / (s->pdfPos * s->pdfDir);
    }
    expectRGBNear(sum / float(n), light.phi(), 1e-4f);
}

// Spot with coneangle 30 and delta 5: full intensity inside 25 degrees, zero beyond 30, smoothstep in cos theta
// between (pbrt-v4 section 12.2.1).
TEST(SpotLight, FalloffAtTheConeEdges) {
    SpotLight light(Transform(), RGB(1, 1, 1), 2.f, 30, 25);
    float cEnd = std::cos(radians(30)), cStart = std::cos(radians(25));
    EXPECT_NEAR(light.cosFalloffEnd(), cEnd, 1e-6f);
    EXPECT_NEAR(light.cosFalloffStart(), cStart, 1e-6f);
    auto I = [&](float thetaDeg) {
        float t = radians(thetaDeg);
        return light.intensity({std::sin(t), 0, std::cos(t)}).g;
    };
    EXPECT_NEAR(I(0), 2.f, 1e-6f);
    EXPECT_NEAR(I(24.9f), 2.f, 1e-6f);
    EXPECT_NEAR(I(25.f), 2.f, 1e-4f);
    EXPECT_NEAR(I(30.f), 0.f, 1e-4f);
    EXPECT_EQ(I(30.5f), 0.f);
    EXPECT_EQ(I(90.f), 0.f);
    EXPECT_EQ(I(180.f), 0.f);
    // Halfway in cos theta the smoothstep is exactly 1/2; at 1/4 of the way it is 3t^2 - 2t^3 = 5/32.
    float cMid = 0.5f * (cEnd + cStart);
    EXPECT_NEAR(light.intensity({std::sqrt(1 - cMid * cMid), 0, cMid}).r, 1.f, 1e-3f);
    float cQ = cEnd + 0.25f * (cStart - cEnd);
    EXPECT_NEAR(light.intensity({std::sqrt(1 - cQ * cQ), 0, cQ}).r, 2 * 5.f / 32, 1e-3f);
    // Monotone across the falloff.
    float prev = 2.f;
    for (float t = 25; t <= 30; t += 0.25f) {
        float v = I(t);
        EXPECT_LE(v, prev + 1e-6f);
        prev = v;
    }
}

TEST(SpotLight, SampleLiFollowsTheFrame) {
    // Apex at (0, 0, 5), axis toward -z.
    Transform renderFromLight = translate({0, 0, 5}) * rotate(180, {1, 0, 0});
    SpotLight light(renderFromLight, RGB(3, 3, 3), 1.f, 30, 25);
    auto inside = light.sampleLi(at({0, 0, 1}), {0.5f, 0.5f});
    ASSERT_TRUE(inside);
    EXPECT_NEAR(inside->L.r, 3.f / 16, 1e-5f);
    EXPECT_LT(length(inside->wi - Vec3(0, 0, 1)), 1e-5f);
    EXPECT_TRUE(inside->isDeltaLight);
    // 40 degrees off the axis: dark.
    float t = radians(40);
    EXPECT_FALSE(light.sampleLi(at(Point3(std::sin(t), 0, 5 - std::cos(t))), {0.5f, 0.5f}));
    // Behind the apex: dark.
    EXPECT_FALSE(light.sampleLi(at({0, 0, 6}), {0.5f, 0.5f}));
}

// phi() must be the integral of the intensity over the sphere; integrate it in cos theta numerically.
TEST(SpotLight, PhiIsTheIntegralOfIntensity) {
    SpotLight light(Transform(), RGB(1, 2, 3), 1.5f, 40, 28);
    const int n = 200000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        float c = -1 + 2 * (i + 0.5f) / n;
        sum += light.intensity({std::sqrt(1 - c * c), 0, c}).g * (2.0 / n) * 2 * kPi;
    }
    EXPECT_NEAR(light.phi().g, sum, 1e-4 * sum);
    float k = spotPowerPerIntensity(std::cos(radians(28)), std::cos(radians(40)));
    EXPECT_NEAR(light.phi().g, 2 * 1.5f * k, 1e-5);
}

TEST(SpotLight, SampleLeStaysInTheConeAndRecoversPower) {
    Transform renderFromLight = translate({1, 1, 1}) * rotate(90, {0, 1, 0});  // axis along +x
    SpotLight light(renderFromLight, RGB(1, 1, 1), 1.f, 30, 25);
    RNG rng(6);
    const int n = 200000;
    double sum = 0, sum2 = 0;
    float cEnd = std::cos(radians(30));
    for (int i = 0; i < n; ++i) {
        auto s = light.sampleLe({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, 0);
        ASSERT_TRUE(s);
        ASSERT_LT(length(s->ray.o - Vec3(1, 1, 1)), 1e-5f);
        ASSERT_GE(dot(s->ray.d, Vec3(1, 0, 0)), cEnd - 1e-5f);
        ASSERT_GT(s->pdfDir, 0.f);
        ASSERT_GT(s->pdfPos, 0.f);
        double v = s->L.r / (s->pdfPos * s->pdfDir);
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / n, stderr_ = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_LT(stderr_, 0.01 * light.phi().r);
    EXPECT_NEAR(mean, light.phi().r, 5 * stderr_);
}

TEST(DistantLight, ConstantRadianceFromOneDirection) {
    DistantLight light({0, 1, 1}, RGB(1, 2, 3), 2.f);
    light.preprocess(Bounds3({-1, -1, -1}, {1, 1, 1}));
    float r = std::sqrt(3.f);
    EXPECT_EQ(light.type(), LightType::DeltaDirection);
    auto s = light.sampleLi(at({0.5f, 0, 0}), {0.2f, 0.9f});
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->isDeltaLight);
    EXPECT_EQ(s->pdf, 1.f);
    EXPECT_LT(length(s->wi - normalize(Vec3(0, 1, 1))), 1e-6f);
    expectRGBNear(s->L, RGB(2, 4, 6), 1e-6f);
    EXPECT_GT(length(s->pLight), r);  // the shadow ray's end lies outside the scene
    expectRGBNear(light.phi(), kPi * r * r * RGB(2, 4, 6), 1e-5f);
    EXPECT_EQ(light.pdfLi(at({0, 0, 0}), s->wi, nullptr), 0.f);
}

TEST(DistantLight, SampleLeComesFromADiskFacingTheLight) {
    Vec3 w = normalize(Vec3(1, -2, 0.5f));
    DistantLight light(w, RGB(1, 1, 1), 1.f);
    Bounds3 b({0, 0, 0}, {2, 4, 2});
    light.preprocess(b);
    Point3 c = b.center();
    float r = length(b.pMax - c);
    RNG rng(7);
    RGB sum;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        auto s = light.sampleLe({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, 0);
        ASSERT_TRUE(s);
        EXPECT_LT(length(s->ray.d + w), 1e-5f);
        Vec3 rel = s->ray.o - c;
        EXPECT_NEAR(dot(rel, w), r, 1e-4f * r);                      // on the plane a radius toward the light
        EXPECT_LE(length(rel - dot(rel, w) * w), r * (1 + 1e-5f));   // within the disk
        EXPECT_NEAR(s->pdfPos, 1 / (kPi * r * r), 1e-6f);
        sum += s->L / (s->pdfPos * s->pdfDir);
    }
    expectRGBNear(sum / float(n), light.phi(), 1e-4f);
}
