// The two environment maps in ../shared/scenes/envmaps (a pbrt-v4 equal-area PFM and a Mitsuba lat-long EXR),
// through the factory and readImageRGB. Skipped where ../shared is absent (a user's clone).
#include <gtest/gtest.h>

#include <fstream>

#include "base/rng.h"
#include "host/lights/infinite_lights.h"
#include "host/lights/light.h"

using namespace lc;

namespace {

const char* kDir = "../shared/scenes/envmaps";

std::shared_ptr<Light> load(const std::string& file) {
    ParsedParameter p;
    p.type = "string";
    p.name = "filename";
    p.strings = {file};
    LightCreateContext ctx;
    ctx.baseDir = kDir;
    return createLight("infinite", ParameterDictionary({p}, {}), ctx);
}

LightSampleContext origin() {
    LightSampleContext c;
    c.n = {0, 0, 1};
    return c;
}

}  // namespace

TEST(RealEnvironmentMaps, SamplingIsConsistent) {
    struct Case {
        const char* file;
        EnvMapping mapping;
        int width, height;
    } cases[] = {{"Skydome.pfm", EnvMapping::EqualArea, 512, 512}, {"museum.exr", EnvMapping::LatLong, 512, 256}};
    for (const Case& c : cases) {
        if (!std::ifstream(std::string(kDir) + "/" + c.file)) GTEST_SKIP() << kDir << " is not available";
        auto light = load(c.file);
        auto* im = dynamic_cast<ImageInfiniteLight*>(light.get());
        ASSERT_TRUE(im);
        EXPECT_EQ(im->mapping(), c.mapping);
        EXPECT_EQ(im->width(), c.width);
        EXPECT_EQ(im->height(), c.height);
        light->preprocess(Bounds3({-1, -1, -1}, {1, 1, 1}));

        // Density integrates to one (stratified over the sphere) and matches what sampleLi reports.
        RNG rng(30);
        const int m = 1024;
        double integral = 0;
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) {
                float z = -1 + 2 * (i + rng.uniform()) / m, phi = 2 * kPi * (j + rng.uniform()) / m;
                float r = safeSqrt(1 - z * z);
                integral += light->pdfLi(origin(), {r * std::cos(phi), r * std::sin(phi), z}, nullptr);
            }
        integral *= 4 * kPi / (double(m) * m);
        EXPECT_NEAR(integral, 1.0, 5e-3) << c.file;

        // Irradiance at an upward point: light sampling against uniform-sphere sampling of Le.
        const int n = 400000;
        double sl = 0, sl2 = 0, su = 0, su2 = 0;
        int mismatch = 0;
        for (int i = 0; i < n; ++i) {
            auto s = light->sampleLi(origin(), {rng.uniform(), rng.uniform()});
            ASSERT_TRUE(s);
            if (std::abs(light->pdfLi(origin(), s->wi, nullptr) - s->pdf) > 1e-3f * s->pdf) ++mismatch;
            double v = s->L.g * std::max(0.f, s->wi.z) / s->pdf;
            sl += v;
            sl2 += v * v;
            float z = 1 - 2 * rng.uniform(), phi = 2 * kPi * rng.uniform(), r = safeSqrt(1 - z * z);
            Ray ray;
            ray.d = {r * std::cos(phi), r * std::sin(phi), z};
            double w = light->Le(ray).g * std::max(0.f, z) * 4 * kPi;
            su += w;
            su2 += w * w;
        }
        double ml = sl / n, mu = su / n;
        double sel = std::sqrt((sl2 / n - ml * ml) / n), seu = std::sqrt((su2 / n - mu * mu) / n);
        EXPECT_LE(mismatch, n / 1000);
        EXPECT_NEAR(ml, mu, 5 * std::sqrt(sel * sel + seu * seu)) << c.file;
        EXPECT_LT(sel, seu) << "importance sampling should beat uniform sampling";
    }
}
