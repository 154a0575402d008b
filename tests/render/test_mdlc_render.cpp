// Integrator "mdlc" in the bundled host: refined to its leaves it renders what vpl renders over the same gather
// points (gatherscope pixel: the same camera samples, seeds and film weights); at its defaults nearly every pixel
// is within 2% of that brute force and none is outside its error-bound AOV; bad parameters are errors at their
// line.
#include <cmath>
#include <cstdio>

#include "host/integrators/integrator.h"
#include "many_light_render_util.h"

using namespace lc;
using namespace lc::test;

TEST(MdlcRender, RefinedToTheLeavesItIsVplAtTheSameGatherPoints) {
    RenderResult vpl = renderCornell("vpl \"integer vpls\" [1500] \"string gatherscope\" \"pixel\"", 4, 20);
    RenderResult mdlc = renderCornell(
        "mdlc \"integer vpls\" [1500] \"float maxerror\" [1e-7] \"integer maxcutsize\" [100000000] "
        "\"float minerror\" [0]",
        4, 20);
    ASSERT_GT(test::meanRGB(vpl.image).luminance(), 0.01f);
    EXPECT_LT(worstRelativeDifference(vpl.image, mdlc.image), 1e-4);
    EXPECT_EQ(vpl.stats.number("shading_points"), mdlc.stats.number("shading_points"));
    EXPECT_EQ(mdlc.stats.number("gather_points_per_pixel") * 400, mdlc.stats.number("shading_points"));
}

// At the defaults (with fewer VPLs, so the brute force stays quick), on the Cornell box at 16 samples per pixel.
TEST(MdlcRender, DefaultsStayWithinTwoPercentOfVplAndWithinTheErrorBound) {
    RenderResult vpl = renderCornell("vpl \"integer vpls\" [4000] \"string gatherscope\" \"pixel\"", 16, 32);
    RenderResult mdlc = renderCornell("mdlc \"integer vpls\" [4000]", 16, 32);
    const int bound = channelOf(mdlc.image, "mdlc.errorbound"), pairs = channelOf(mdlc.image, "mdlc.pairs");
    const int gathered = channelOf(mdlc.image, "mdlc.gatherpoints");
    double mean = test::meanRGB(vpl.image).luminance();
    int within = 0, outsideBound = 0;
    double gatheredSum = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            float a = luminanceAt(mdlc.image, x, y), b = luminanceAt(vpl.image, x, y);
            within += std::abs(a - b) <= 0.02 * std::max(double(b), 1e-3 * mean);
            // The AOV bounds the pixel's error; 1e-5 relative for the film's float sums.
            outsideBound += std::abs(a - b) > mdlc.image.at(x, y, bound) + 1e-5f * std::max(a, b);
            EXPECT_GE(mdlc.image.at(x, y, pairs), 1.f);
            gatheredSum += mdlc.image.at(x, y, gathered);
        }
    // 16 camera samples, about one gather point each (those that see the light directly have none).
    EXPECT_GT(gatheredSum / (32 * 32), 15.0);
    EXPECT_LE(gatheredSum / (32 * 32), 16.0);
    EXPECT_GE(within, int(0.99 * 32 * 32));
    EXPECT_EQ(outsideBound, 0);
    // Far fewer pairs and rays than the brute force's point x light products.
    EXPECT_LT(mdlc.stats.number("mean_pairs_per_pixel"), 2000);
    EXPECT_LT(mdlc.stats.number("shadow_rays"), 0.05 * vpl.stats.number("shadow_rays"));
    EXPECT_GT(mdlc.stats.number("gather_split_share"), 0.05);
}

// Motion blur: a moving scene gets 16 time instants by default, each with its own VPLs on the scene as it stands
// then; vpl, lightcuts and mdlc shade the same gather points, each meeting its instant's lights only, and mdlc
// stays within 2% of vpl and within its error bound. The instants blur: against one instant, the moving sphere's
// pixels change by far more than a static scene's do between the same two settings (there, other VPLs only).
TEST(MdlcRender, MovingSceneMeetsItsInstantsLightsOnly) {
    const std::string vplSpec = "vpl \"integer vpls\" [4000] \"string gatherscope\" \"pixel\"";
    RenderResult vpl = renderCornell(vplSpec, 16, 24, true);
    RenderResult cuts =
        renderCornell("lightcuts \"integer vpls\" [4000] \"string gatherscope\" \"pixel\"", 16, 24, true);
    RenderResult mdlc = renderCornell("mdlc \"integer vpls\" [4000]", 16, 24, true);
    EXPECT_EQ(vpl.stats.number("time_instants"), 16);
    EXPECT_EQ(mdlc.stats.number("time_instants"), 16);
    EXPECT_EQ(vpl.stats.number("shading_points"), mdlc.stats.number("shading_points"));
    const int bound = channelOf(mdlc.image, "mdlc.errorbound");
    double mean = test::meanRGB(vpl.image).luminance();
    int withinMdlc = 0, withinCuts = 0, outsideBound = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            float a = luminanceAt(mdlc.image, x, y), b = luminanceAt(vpl.image, x, y),
                  c = luminanceAt(cuts.image, x, y);
            float tolerance = 0.02f * std::max(b, 1e-3f * float(mean));
            withinMdlc += std::abs(a - b) <= tolerance;
            withinCuts += std::abs(c - b) <= tolerance;
            outsideBound += std::abs(a - b) > mdlc.image.at(x, y, bound) + 1e-5f * std::max(a, b);
        }
    EXPECT_GE(withinMdlc, int(0.98 * 24 * 24));
    EXPECT_GE(withinCuts, int(0.98 * 24 * 24));
    EXPECT_EQ(outsideBound, 0);
    // Blur: pixels that change by more than 10% between 16 instants and one, moving and static, in direct light
    // (whose VPLs are stratified: the static scene's change is their noise alone).
    const std::string direct = vplSpec + " \"integer maxdepth\" [1]";
    auto changed = [&](bool moving) {
        RenderResult many = renderCornell(direct + " \"integer timeinstants\" [16]", 16, 24, moving);
        RenderResult one = renderCornell(direct + " \"integer timeinstants\" [1]", 16, 24, moving);
        EXPECT_EQ(one.stats.number("time_instants"), 1);
        EXPECT_EQ(many.stats.number("time_instants"), 16);
        int n = 0;
        for (int y = 0; y < 24; ++y)
            for (int x = 0; x < 24; ++x) {
                float a = luminanceAt(many.image, x, y), b = luminanceAt(one.image, x, y);
                n += std::abs(a - b) > 0.1f * std::max({a, b, 1e-3f * float(mean)});
            }
        return n;
    };
    int movingChanged = changed(true), staticChanged = changed(false);
    printf("pixels changed by more than 10%%: moving %d, static %d of %d\n", movingChanged, staticChanged,
           24 * 24);
    EXPECT_GT(movingChanged, 20);
    EXPECT_GT(movingChanged, 4 * staticChanged);
    // A static scene left at the automatic choice has one instant.
    EXPECT_EQ(renderCornell(vplSpec, 1, 8).stats.number("time_instants"), 1);
}


TEST(MdlcRender, BadParametersAreErrorsAtTheirLine) {
    SceneError e = integratorError("Integrator \"mdlc\"\n  \"string gatherscope\" \"sample\"\n");
    EXPECT_NE(e.message().find("gatherscope"), std::string::npos) << e.message();
    EXPECT_EQ(e.location().line, 2);
    e = integratorError("Integrator \"mdlc\" \"integer cuberesolution\" [0]\n");
    EXPECT_NE(e.message().find("cuberesolution"), std::string::npos) << e.message();
    EXPECT_EQ(e.location().line, 1);
    e = integratorError("Integrator \"mdlc\" \"string splitrule\" \"widest\"\n");
    EXPECT_NE(e.message().find("largerbox"), std::string::npos) << e.message();
    e = integratorError("Integrator \"mdlc\"\n\n  \"integer timeinstants\" [-1]\n");
    EXPECT_NE(e.message().find("timeinstants"), std::string::npos) << e.message();
    EXPECT_EQ(e.location().line, 3);
    e = integratorError("Integrator \"mdlc\" \"float penumbrascale\" [0.5]\n");  // a lightcuts parameter
    EXPECT_NE(e.message().find("penumbrascale"), std::string::npos) << e.message();
}
