#include <gtest/gtest.h>

#include <functional>

#include "base/rng.h"
#include "base/sampling.h"
#include "host/core/error.h"
#include "host/lights/infinite_lights.h"
#include "host/lights/sphere_mapping.h"

using namespace lc;

namespace {

using DirFn = std::function<RGB(const Vec3&)>;

// An in-memory environment map whose pixel centers sample fn (given in the light frame).
Image makeMap(EnvMapping mapping, int height, const DirFn& fn) {
    Image im;
    im.height = height;
    im.width = mapping == EnvMapping::EqualArea ? height : 2 * height;
    im.channelNames = {"R", "G", "B"};
    im.pixels.resize(size_t(im.width) * im.height * 3);
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            Point2 uv((x + 0.5f) / im.width, (y + 0.5f) / im.height);
            Vec3 d = mapping == EnvMapping::EqualArea ? equalAreaSquareToSphere(uv) : latLongSquareToSphere(uv);
            RGB c = fn(d);
            for (int k = 0; k < 3; ++k) im.at(x, y, k) = c[k];
        }
    return im;
}

// A dim sky with a bright sun-like spot: most of the power in a few pixels, so importance sampling matters.
RGB brightSpot(const Vec3& d) {
    Vec3 sun = normalize(Vec3(0.4f, -0.3f, 0.8f));
    float spot = 40 * std::exp(-60 * (1 - dot(d, sun)));
    return RGB(0.05f + spot, 0.08f + 0.5f * spot, 0.1f + 0.05f * std::max(0.f, d.z) + 0.2f * spot);
}

// Stratified (jittered M x M in z and phi, each cell the same solid angle) integral of g over the sphere.
double sphereIntegral(const std::function<double(const Vec3&)>& g, int m, uint64_t seed) {
    RNG rng(seed);
    double sum = 0;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            float z = -1 + 2 * (i + rng.uniform()) / m;
            float phi = 2 * kPi * (j + rng.uniform()) / m;
            float r = safeSqrt(1 - z * z);
            sum += g(Vec3(r * std::cos(phi), r * std::sin(phi), z));
        }
    return sum * 4 * kPi / (double(m) * m);
}

LightSampleContext at(const Point3& p, const Normal3& n) {
    LightSampleContext c;
    c.p = p;
    c.n = n;
    return c;
}

Ray rayAlong(const Vec3& d) {
    Ray r;
    r.d = d;
    return r;
}

struct Estimate {
    double mean, stderr_;
};

// Irradiance at a point with normal n from light sampling: mean of L cos+ / pdf.
Estimate irradianceBySampling(const Light& light, const Normal3& n, int count, uint64_t seed) {
    RNG rng(seed);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < count; ++i) {
        auto s = light.sampleLi(at({0, 0, 0}, n), {rng.uniform(), rng.uniform()});
        if (!s) continue;
        double v = s->L.g * std::max(0.f, dot(s->wi, n)) / s->pdf;
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / count;
    return {mean, std::sqrt(std::max(0.0, sum2 / count - mean * mean) / count)};
}

const EnvMapping kMappings[] = {EnvMapping::EqualArea, EnvMapping::LatLong};
const char* name(EnvMapping m) { return m == EnvMapping::EqualArea ? "equal-area" : "lat-long"; }

}  // namespace

TEST(UniformInfiniteLight, IrradianceIsPiL) {
    UniformInfiniteLight light(RGB(1, 1, 1), 1.f);
    light.preprocess(Bounds3({-1, -1, -1}, {1, 1, 1}));
    EXPECT_EQ(light.type(), LightType::Infinite);
    Estimate e = irradianceBySampling(light, normalize(Vec3(0.2f, 0.1f, 1)), 200000, 8);
    EXPECT_LT(e.stderr_, 0.01 * kPi);
    EXPECT_NEAR(e.mean, kPi, 5 * e.stderr_);
    RNG rng(9);
    for (int i = 0; i < 1000; ++i) {
        auto s = light.sampleLi(at({0.3f, 0, 0}, {0, 0, 1}), {rng.uniform(), rng.uniform()});
        ASSERT_TRUE(s);
        EXPECT_FLOAT_EQ(s->pdf, light.pdfLi(at({0.3f, 0, 0}, {0, 0, 1}), s->wi, nullptr));
        EXPECT_GT(length(s->pLight), std::sqrt(3.f));
    }
    EXPECT_EQ(light.Le(rayAlong({0, 1, 0})).b, 1.f);
    EXPECT_NEAR(light.phi().r, 4 * kPi * kPi * 3, 1e-3f);
}

TEST(UniformInfiniteLight, SampleLeRecoversPower) {
    UniformInfiniteLight light(RGB(0.5f, 1, 2), 2.f);
    Bounds3 b({-1, 0, 0}, {3, 2, 1});
    light.preprocess(b);
    float r = length(b.pMax - b.center());
    RNG rng(10);
    RGB sum;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        auto s = light.sampleLe({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, 0);
        ASSERT_TRUE(s);
        float d = length(s->ray.o - b.center());
        EXPECT_GE(d, r * (1 - 1e-5f));
        EXPECT_LE(d, r * std::sqrt(2.f) * (1 + 1e-5f));
        EXPECT_LT(dot(s->ray.o - b.center(), s->ray.d), 0.f);  // heading into the scene
        sum += s->L / (s->pdfPos * s->pdfDir);
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c] / n, light.phi()[c], 1e-4f * light.phi()[c]);
}

TEST(ImageInfiniteLight, PdfIntegratesToOne) {
    for (EnvMapping m : kMappings) {
        ImageInfiniteLight light(Transform(), makeMap(m, 32, brightSpot), 1.f, "spot", {});
        ASSERT_EQ(light.mapping(), m);
        double integral = sphereIntegral(
            [&](const Vec3& w) { return light.pdfLi(at({0, 0, 0}, {0, 0, 1}), w, nullptr); }, 1024, 11);
        EXPECT_NEAR(integral, 1.0, 5e-3) << name(m);
    }
}

TEST(ImageInfiniteLight, SampleLiAgreesWithPdfLiAndLe) {
    Transform transforms[] = {Transform(), rotate(35, {1, 2, 0}) * scale(1, 1, 1)};
    for (EnvMapping m : kMappings)
        for (const Transform& t : transforms) {
            ImageInfiniteLight light(t, makeMap(m, 32, brightSpot), 1.5f, "spot", {});
            light.preprocess(Bounds3({-1, -1, -1}, {1, 1, 1}));
            RNG rng(12);
            const int n = 20000;
            int pdfMismatch = 0, leMismatch = 0;
            for (int i = 0; i < n; ++i) {
                auto s = light.sampleLi(at({0, 0, 0}, {0, 0, 1}), {rng.uniform(), rng.uniform()});
                ASSERT_TRUE(s);
                ASSERT_GT(s->pdf, 0.f);
                ASSERT_NEAR(length(s->wi), 1.f, 1e-5f);
                float pdf = light.pdfLi(at({0, 0, 0}, {0, 0, 1}), s->wi, nullptr);
                if (std::abs(pdf - s->pdf) > 1e-3f * s->pdf) ++pdfMismatch;
                RGB le = light.Le(rayAlong(s->wi));
                if (std::abs(le.g - s->L.g) > 1e-3f * s->L.g + 1e-6f) ++leMismatch;
            }
            // Only a direction within float round-off of a pixel-cell border may land in the neighbouring cell
            // when mapped back (probability ~1e-4 per sample at this resolution).
            EXPECT_LE(pdfMismatch, n / 1000) << name(m);
            EXPECT_LE(leMismatch, n / 1000) << name(m);
        }
}

TEST(ImageInfiniteLight, IrradianceMatchesQuadrature) {
    Transform transforms[] = {Transform(), rotate(-50, {0, 1, 1})};
    Normal3 normals[] = {{0, 0, 1}, normalize(Vec3(1, -1, 0.3f))};
    for (EnvMapping m : kMappings)
        for (const Transform& t : transforms) {
            ImageInfiniteLight light(t, makeMap(m, 32, brightSpot), 1.f, "spot", {});
            for (const Normal3& n : normals) {
                double ref = sphereIntegral(
                    [&](const Vec3& w) { return light.Le(rayAlong(w)).g * std::max(0.f, dot(w, n)); }, 1024, 13);
                Estimate e = irradianceBySampling(light, n, 100000, 14);
                EXPECT_LT(e.stderr_, 0.01 * ref) << name(m);
                EXPECT_NEAR(e.mean, ref, 5 * e.stderr_) << name(m) << " n " << n.x << " " << n.z;
            }
        }
}

// Le > 0 must imply pdfLi > 0, or light sampling would be biased; here half the sphere is black.
TEST(ImageInfiniteLight, NoRadianceWithZeroDensity) {
    auto halfBlack = [](const Vec3& d) { return d.x < 0.1f ? RGB(0.f) : brightSpot(d); };
    for (EnvMapping m : kMappings) {
        ImageInfiniteLight light(Transform(), makeMap(m, 16, halfBlack), 1.f, "half", {});
        RNG rng(15);
        int lit = 0;
        for (int i = 0; i < 200000; ++i) {
            Vec3 w = sampleUniformSphere({rng.uniform(), rng.uniform()});
            if (light.Le(rayAlong(w)).maxComponent() > 0) {
                ++lit;
                ASSERT_GT(light.pdfLi(at({0, 0, 0}, {0, 0, 1}), w, nullptr), 0.f) << name(m);
            }
        }
        EXPECT_GT(lit, 50000);
        EXPECT_LT(lit, 150000);
    }
}

TEST(ImageInfiniteLight, NormalizationQuantitiesOfAConstantMap) {
    RGB c(0.5f, 1.f, 2.f);
    for (EnvMapping m : kMappings) {
        ImageInfiniteLight light(Transform(), makeMap(m, 32, [&](const Vec3&) { return c; }), 3.f, "const", {});
        RGB avg = light.averageRadiance();
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(avg[k], c[k], 1e-4f * c[k]) << name(m);
        // A uniform sky of radiance L gives illuminance pi Y(L) on an upward surface. Equal-area maps are summed
        // per pixel (midpoint rule, relative error ~ (pixel angle)^2 / 10 = 1e-3 at 32 x 32); lat-long rows are
        // integrated exactly.
        float e = kPi * c.luminance();
        EXPECT_NEAR(light.upperHemisphereIlluminance(), e, 2e-3f * e) << name(m);
        light.preprocess(Bounds3({0, 0, 0}, {2, 2, 2}));
        EXPECT_NEAR(light.phi().b, 4 * kPi * kPi * 3 * 3 * 2, 1e-3f * light.phi().b) << name(m);
        EXPECT_NEAR(light.Le(rayAlong(normalize(Vec3(1, 2, 3)))).r, 1.5f, 1e-5f);
    }
}

TEST(ImageInfiniteLight, SampleLeRecoversPower) {
    for (EnvMapping m : kMappings) {
        ImageInfiniteLight light(rotate(20, {1, 0, 0}), makeMap(m, 32, brightSpot), 1.f, "spot", {});
        Bounds3 b({-1, -1, 0}, {1, 1, 1});
        light.preprocess(b);
        float r = length(b.pMax - b.center());
        RNG rng(16);
        const int n = 100000;
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
            auto s = light.sampleLe({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, 0);
            ASSERT_TRUE(s);
            ASSERT_GT(s->pdfPos, 0.f);
            ASSERT_GT(s->pdfDir, 0.f);
            Vec3 rel = s->ray.o - b.center();
            ASSERT_NEAR(dot(rel, -s->ray.d), r, 1e-4f * r);
            double v = s->L.g / (s->pdfPos * s->pdfDir);
            sum += v;
            sum2 += v * v;
        }
        double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
        // phi averages the pixels and the sampled L is the bilinear reconstruction: the same integral, since
        // every pixel's tent filter integrates to one pixel's share of the sphere (up to the lat-long poles).
        double phi = light.phi().g;
        EXPECT_LT(se, 0.01 * phi);
        EXPECT_NEAR(mean, phi, 5 * se) << name(m);
    }
}

TEST(ImageInfiniteLight, RejectsBadImages) {
    auto one = [](const Vec3&) { return RGB(1.f); };
    Image wide = makeMap(EnvMapping::EqualArea, 8, one);
    wide.width = 6;  // 6 x 8: neither square nor 2:1
    wide.pixels.resize(6 * 8 * 3);
    EXPECT_THROW(ImageInfiniteLight(Transform(), wide, 1.f, "wide", {}), SceneError);
    Image nan = makeMap(EnvMapping::LatLong, 8, one);
    nan.at(3, 2, 1) = std::nanf("");
    EXPECT_THROW(ImageInfiniteLight(Transform(), nan, 1.f, "nan", {}), SceneError);
    Image gray;
    gray.width = gray.height = 4;
    gray.channelNames = {"Y"};
    gray.pixels.assign(16, 1.f);
    EXPECT_THROW(ImageInfiniteLight(Transform(), gray, 1.f, "gray", {}), SceneError);
    try {
        ImageInfiniteLight(Transform(), wide, 1.f, "wide.exr", {"scene.pbrt", 3, 1});
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("wide.exr"), std::string::npos);
        EXPECT_EQ(e.location().line, 3);
    }
}

TEST(ImageInfiniteLight, ToStringNamesTheMap) {
    ImageInfiniteLight light(Transform(), makeMap(EnvMapping::LatLong, 4, brightSpot), 1.f, "sky.exr", {});
    std::string s = light.toString();
    EXPECT_NE(s.find("ImageInfiniteLight"), std::string::npos);
    EXPECT_NE(s.find("sky.exr"), std::string::npos);
    EXPECT_NE(s.find("lat-long"), std::string::npos);
}
