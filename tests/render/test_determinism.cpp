#include <atomic>
#include <chrono>
#include <thread>

#include "host/integrators/many_lights/host_adapter.h"
#include "integrator/vpl_generator.h"
#include "render_test_util.h"

using namespace lc;

static const char* kScene = R"(
Integrator "path" "integer maxdepth" [5]
Sampler "zsobol" "integer pixelsamples" [8]
Film "rgb" "integer xresolution" [40] "integer yresolution" [30] "string filename" "d.exr"
LookAt 0 1 -4  0 0.5 0  0 1 0
Camera "perspective" "float fov" [45] "float lensradius" [0.05] "float focaldistance" [4]
WorldBegin
LightSource "distant" "point3 from" [1 3 -2] "point3 to" [0 0 0] "rgb L" [2 2 2]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 3 2]
  Translate 0 2.5 0
  Shape "sphere" "float radius" [0.3]
AttributeEnd
Material "conductor" "float roughness" [0.2]
Shape "sphere" "float radius" [0.5]
Material "diffuse" "rgb reflectance" [0.6 0.5 0.4]
Shape "trianglemesh" "point3 P" [-5 -0.5 -5  5 -0.5 -5  5 -0.5 5  -5 -0.5 5] "integer indices" [0 1 2 0 2 3]
)";

TEST(Determinism, SameImageBitForBitWithOneAndTwoThreads) {
    Image a = test::renderString(kScene, 1);
    Image b = test::renderString(kScene, 2);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_TRUE(a.pixels == b.pixels);
    // And the scene is not trivially black.
    EXPECT_GT(test::meanRGB(a).g, 0.01f);
    EXPECT_TRUE(test::allFinite(a));
}

TEST(Determinism, SeedChangesTheNoise) {
    std::string seeded = std::string(kScene);
    seeded.replace(seeded.find("Sampler \"zsobol\""), 16, "Sampler \"zsobol\" \"integer seed\" [7]");
    Image a = test::renderString(kScene, 2);
    Image b = test::renderString(seeded, 2);
    EXPECT_FALSE(a.pixels == b.pixels);
}

// VPL generation draws its random numbers into named values in a fixed order, so every compiler makes the same
// VPLs: the order in which a call's arguments are evaluated is unspecified (gcc goes right to left, clang left to
// right), and drawing them inside one call once gave the clang build other light paths. The first indirect VPL
// of the Cornell box (seed 0) lies on a wall, away from any edge, where the hit point does not depend on
// Embree's kernels; its position and intensity are those of the gcc build before the draws were named (the
// clang build, which had other VPLs then, now makes the same).
TEST(Determinism, VPLsDoNotDependOnTheCompilersArgumentOrder) {
    std::unique_ptr<Scene> scene = loadScene("scenes/cornell-box/scene-v4.pbrt", SceneOverrides{});
    HostAdapter host(*scene);
    VPLSettings settings;
    settings.vplCount = 200;
    VPLSet vpls = generateVPLs(host, settings);
    const VPL* first = nullptr;
    for (const VPL& v : vpls.lights)
        if (v.indirect) {
            first = &v;
            break;
        }
    ASSERT_NE(first, nullptr);
    // The old clang build's first indirect VPL: p (-0.344409, 0.2, -6.986075) in render space.
    EXPECT_NEAR(first->p.x, -0.082968f, 1e-4f);
    EXPECT_NEAR(first->p.y, -0.286792f, 1e-4f);
    EXPECT_NEAR(first->p.z, -7.8f, 1e-4f);
    EXPECT_NEAR(first->intensity.r, 0.0449233f, 1e-4f * 0.045f);
    EXPECT_NEAR(first->intensity.g, 0.0310545f, 1e-4f * 0.031f);
    EXPECT_NEAR(first->intensity.b, 0.00991411f, 1e-4f * 0.0099f);
}

// An exception thrown in a pixel function on a worker thread (a std::thread) reaches forEachPixel's caller
// once every worker has stopped, instead of std::terminate; so does one thrown on the calling thread while
// another worker runs.
TEST(PixelLoop, AnExceptionInAnyWorkerReachesTheCaller) {
    std::unique_ptr<Scene> scene = loadSceneFromString(kScene, SceneOverrides{});
    for (int thrower : {0, 1}) {
        SCOPED_TRACE("throwing thread " + std::to_string(thrower));
        RenderContext ctx{*scene, *scene->film, *scene->sampler, 2};
        std::atomic<bool> thrown{false}, waited{false};
        std::atomic<long> pixelsAfter{0};
        auto fn = [&](int x, int y, Sampler&, ThreadState& ts) {
            if (ts.threadIndex == thrower) {
                thrown = true;
                throw SceneError(FileLoc{"pixel.pbrt", 1, 1},
                                 "pixel " + std::to_string(x) + " " + std::to_string(y));
            }
            // The other thread's first pixel waits (up to 10 s) for the throw and 0.2 s more for the loop to
            // take note of it; it must then stop without another pixel.
            if (waited.exchange(true)) {
                ++pixelsAfter;
                return;
            }
            for (int i = 0; i < 10000 && !thrown; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        };
        try {
            forEachPixel(ctx, fn);
            ADD_FAILURE() << "no exception";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.location().file, "pixel.pbrt");
            EXPECT_EQ(e.message().rfind("pixel ", 0), 0u) << e.message();
        }
        EXPECT_TRUE(thrown);
        EXPECT_EQ(pixelsAfter.load(), 0);
    }
}
