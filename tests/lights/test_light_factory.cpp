#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "base/rng.h"
#include "host/core/error.h"
#include "host/lights/diffuse_area_light.h"
#include "host/lights/distant_light.h"
#include "host/lights/infinite_lights.h"
#include "host/lights/light.h"
#include "host/lights/point_light.h"
#include "host/lights/spot_light.h"
#include "tests/lights/quad_shape.h"

using namespace lc;

namespace {

ParsedParameter num(const std::string& type, const std::string& name, std::vector<float> v, int line = 2) {
    ParsedParameter p;
    p.type = type;
    p.name = name;
    p.floats = std::move(v);
    p.loc = {"lights.pbrt", line, 5};
    return p;
}
ParsedParameter str(const std::string& name, const std::string& v, int line = 2) {
    ParsedParameter p;
    p.type = "string";
    p.name = name;
    p.strings = {v};
    p.loc = {"lights.pbrt", line, 5};
    return p;
}
ParsedParameter boolean(const std::string& name, bool v) {
    ParsedParameter p;
    p.type = "bool";
    p.name = name;
    p.bools = {uint8_t(v)};
    p.loc = {"lights.pbrt", 2, 5};
    return p;
}

ParameterDictionary dict(ParsedParameterVector v) {
    return ParameterDictionary(std::move(v), {"lights.pbrt", 1, 1});
}

LightCreateContext context(const Transform& t = Transform(), const std::string& baseDir = "") {
    LightCreateContext c;
    c.renderFromLight = t;
    c.baseDir = baseDir;
    c.loc = {"lights.pbrt", 1, 1};
    return c;
}

LightSampleContext at(const Point3& p) {
    LightSampleContext c;
    c.p = p;
    c.n = {0, 0, 1};
    return c;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(LightFactory, PointPowerGivesIntensityOverFourPi) {
    auto light = createLight("point", dict({num("float", "power", {100})}), context());
    auto* p = dynamic_cast<PointLight*>(light.get());
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->intensity().g, 100 / (4 * kPi), 1e-4f);
    EXPECT_NEAR(light->phi().r, 100, 1e-3f);
    // "scale" multiplies on top, as in pbrt-v4.
    auto scaled =
        createLight("point", dict({num("float", "power", {100}), num("float", "scale", {2})}), context());
    EXPECT_NEAR(scaled->phi().b, 200, 2e-3f);
}

TEST(LightFactory, PointFromComposesWithTheCTM) {
    auto light = createLight("point", dict({num("point3", "from", {0, 2, 0}), num("rgb", "I", {1, 2, 3})}),
                             context(translate({1, 0, 0})));
    auto* p = dynamic_cast<PointLight*>(light.get());
    ASSERT_TRUE(p);
    EXPECT_LT(length(p->position() - Vec3(1, 2, 0)), 1e-6f);
    EXPECT_EQ(p->intensity().b, 3.f);
}

TEST(LightFactory, SpotPowerAndFrame) {
    auto light = createLight("spot",
                             dict({num("float", "power", {50}), num("point3", "from", {0, 0, 0}),
                                   num("point3", "to", {1, 0, 0}), num("float", "coneangle", {40}),
                                   num("float", "conedeltaangle", {10})}),
                             context(translate({0, 1, 0})));
    EXPECT_NEAR(light->phi().g, 50, 1e-3f);
    auto* s = dynamic_cast<SpotLight*>(light.get());
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->cosFalloffEnd(), std::cos(radians(40)), 1e-6f);
    EXPECT_NEAR(s->cosFalloffStart(), std::cos(radians(30)), 1e-6f);
    float I = 50 / spotPowerPerIntensity(std::cos(radians(30)), std::cos(radians(40)));
    auto onAxis = light->sampleLi(at({3, 1, 0}), {0.5f, 0.5f});
    ASSERT_TRUE(onAxis);
    EXPECT_NEAR(onAxis->L.r, I / 9, 1e-4f * I);
    EXPECT_FALSE(light->sampleLi(at({2, 3, 0}), {0.5f, 0.5f}));  // 45 degrees off the axis
    EXPECT_FALSE(light->sampleLi(at({-3, 1, 0}), {0.5f, 0.5f}));
}

TEST(LightFactory, SpotDefaultsAndConeDeltaAlias) {
    auto def = createLight("spot", dict({}), context());
    auto* s = dynamic_cast<SpotLight*>(def.get());
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->cosFalloffEnd(), std::cos(radians(30)), 1e-6f);
    EXPECT_NEAR(s->cosFalloffStart(), std::cos(radians(25)), 1e-6f);
    auto alias = createLight("spot", dict({num("float", "conedelta", {2})}), context());
    EXPECT_NEAR(dynamic_cast<SpotLight*>(alias.get())->cosFalloffStart(), std::cos(radians(28)), 1e-6f);
    EXPECT_NE(errorOf([] {
                  createLight("spot", dict({num("float", "conedelta", {2}), num("float", "conedeltaangle", {3})}),
                              context());
              }).find("not both"),
              std::string::npos);
    EXPECT_NE(errorOf([] { createLight("spot", dict({num("float", "conedeltaangle", {40})}), context()); }), "");
    EXPECT_NE(errorOf([] { createLight("spot", dict({num("point3", "to", {0, 0, 0})}), context()); }), "");
}

TEST(LightFactory, DistantDirectionAndIlluminance) {
    auto light = createLight("distant",
                             dict({num("point3", "from", {0, 0, 1}), num("point3", "to", {0, 0, 0}),
                                   num("float", "illuminance", {3})}),
                             context(rotate(90, {1, 0, 0})));
    auto* d = dynamic_cast<DistantLight*>(light.get());
    ASSERT_TRUE(d);
    // from - to = +z in light space, rotated 90 degrees about x: -y in render space.
    EXPECT_LT(length(d->direction() - Vec3(0, -1, 0)), 1e-5f);
    EXPECT_NEAR(d->radiance().g, 3.f, 1e-6f);
    std::string err = errorOf([] { createLight("distant", dict({num("float", "power", {3}, 7)}), context()); });
    EXPECT_NE(err.find("illuminance"), std::string::npos);
    EXPECT_NE(err.find("lights.pbrt:7"), std::string::npos);
}

TEST(LightFactory, UniformInfiniteIlluminanceAndPower) {
    auto light = createLight("infinite", dict({num("float", "illuminance", {2})}), context());
    Ray r;
    r.d = {0, 0, 1};
    EXPECT_NEAR(light->Le(r).r, 2 / kPi, 1e-6f);
    auto p = createLight("infinite", dict({num("rgb", "L", {1, 1, 1}), num("float", "power", {3})}), context());
    EXPECT_NEAR(p->Le(r).g, 3 / kPi, 1e-5f);
    EXPECT_NE(errorOf([] {
                  createLight("infinite", dict({num("rgb", "L", {1, 1, 1}), str("filename", "sky.exr")}),
                              context());
              }),
              "");
    // A portal is accepted with a warning and changes nothing but sampling (not implemented: none).
    ParsedParameter portal = num("point3", "portal", {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    setWarningsQuiet(true);
    int before = warningCount();
    auto withPortal = createLight("infinite", dict({num("float", "illuminance", {2}), portal}), context());
    EXPECT_GT(warningCount(), before);
    setWarningsQuiet(false);
    EXPECT_EQ(withPortal->Le(r).r, light->Le(r).r);
    ParsedParameter threePoints = num("point3", "portal", {0, 0, 0, 1, 0, 0, 1, 1, 0});
    EXPECT_NE(errorOf([&] { createLight("infinite", dict({threePoints}), context()); }).find("4 points"),
              std::string::npos);
}

// An image written as a PFM (float, so linear) goes through readImageRGB: orientation (row 0 = top = +z) and the
// illuminance normalization are checked end to end.
TEST(LightFactory, InfiniteFromAFile) {
    char dir[] = "/tmp/lc_lights_XXXXXX";
    ASSERT_TRUE(mkdtemp(dir));
    const int w = 16, h = 8;
    {
        std::ofstream f(std::string(dir) + "/sky.pfm", std::ios::binary);
        f << "PF\n" << w << " " << h << "\n-1.0\n";
        // PFM scanlines run bottom to top: the last written rows are the image's top (theta near 0, +z).
        for (int y = h - 1; y >= 0; --y)
            for (int x = 0; x < w; ++x) {
                float v = y < h / 2 ? 4.f : 0.5f;
                float rgb[3] = {v, v, v};
                f.write(reinterpret_cast<const char*>(rgb), sizeof(rgb));
            }
    }
    auto light = createLight("infinite", dict({str("filename", "sky.pfm"), num("float", "illuminance", {10})}),
                             context(Transform(), dir));
    auto* im = dynamic_cast<ImageInfiniteLight*>(light.get());
    ASSERT_TRUE(im);
    EXPECT_EQ(im->mapping(), EnvMapping::LatLong);
    // The upper hemisphere is uniformly 4 before scaling, so the scale is 10 / (4 pi).
    EXPECT_NEAR(im->upperHemisphereIlluminance() * im->scale(), 10.f, 1e-3f);
    Ray up, down;
    up.d = {0, 0, 1};
    down.d = {0, 0, -1};
    EXPECT_NEAR(light->Le(up).r, 10 / kPi, 1e-3f);
    EXPECT_NEAR(light->Le(down).r, 0.5f * 10 / (4 * kPi), 1e-3f);
    std::string missing = errorOf(
        [&] { createLight("infinite", dict({str("filename", "missing.exr", 9)}), context(Transform(), dir)); });
    EXPECT_NE(missing.find("lights.pbrt:9"), std::string::npos);
    std::remove((std::string(dir) + "/sky.pfm").c_str());
    rmdir(dir);
}

TEST(LightFactory, AreaPowerCoversTheWholeShape) {
    auto shape = std::make_shared<test::QuadShape>(std::vector<test::QuadShape::Quad>{
        {Point3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), false},
        {Point3(0, 0, 1), Vec3(2, 0, 0), Vec3(0, 1, 0), false}});
    for (bool twoSided : {false, true}) {
        auto lights = createDiffuseAreaLights(
            dict({num("float", "power", {30}), boolean("twosided", twoSided), num("rgb", "L", {1, 1, 1})}), shape,
            context());
        ASSERT_EQ(lights.size(), 2u);
        float total = 0;
        for (auto& l : lights) total += l->phi().g;
        EXPECT_NEAR(total, 30.f, 1e-4f);
        auto* a = dynamic_cast<DiffuseAreaLight*>(lights[0].get());
        ASSERT_TRUE(a);
        EXPECT_NEAR(a->radiance().r, 30 / (kPi * 3 * (twoSided ? 2 : 1)), 1e-5f);
        EXPECT_EQ(a->twoSided(), twoSided);
    }
    auto plain = createDiffuseAreaLights(dict({num("blackbody", "L", {6500}), num("float", "scale", {2})}), shape,
                                         context());
    EXPECT_NEAR(dynamic_cast<DiffuseAreaLight*>(plain[0].get())->radiance().luminance(), 2.f, 2e-2f);
    EXPECT_NE(errorOf([&] { createDiffuseAreaLights(dict({str("filename", "glow.png")}), shape, context()); })
                  .find("not supported"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { createDiffuseAreaLights(dict({num("float", "radius", {1})}), shape, context()); }),
              "");
}

TEST(LightFactory, NamesAndUnusedParameters) {
    std::string unknown = errorOf([] { createLight("sun", dict({}), context()); });
    EXPECT_NE(unknown.find("point, spot, distant, infinite"), std::string::npos);
    EXPECT_NE(unknown.find("sun"), std::string::npos);
    for (const char* n : {"goniometric", "projection"}) {
        std::string e = errorOf([&] { createLight(n, dict({}), context()); });
        EXPECT_NE(e.find("not supported"), std::string::npos) << n;
    }
    EXPECT_NE(errorOf([] { createLight("point", dict({num("float", "radius", {1}, 4)}), context()); })
                  .find("lights.pbrt:4"),
              std::string::npos);
    EXPECT_NE(errorOf([] { createLight("point", dict({num("float", "scale", {-1})}), context()); }), "");
}

TEST(LightFactory, ToStrings) {
    const char* names[] = {"point", "spot", "distant", "infinite"};
    for (const char* n : names) {
        auto l = createLight(n, dict({}), context());
        EXPECT_FALSE(l->toString().empty());
        EXPECT_EQ(l->toString().front(), '[');
    }
}
