// Integrator "mrcs" in the bundled host: with every lit pixel a row and a column per light it renders what vpl
// renders over the same gather points (gatherscope image); at its defaults the image's mean stays that of vpl;
// bad parameters are errors at their line.
#include <cmath>

#include "many_light_render_util.h"

using namespace lc;
using namespace lc::test;

TEST(MrcsRender, EveryRowAndAColumnPerLightIsVplAtTheSameGatherPoints) {
    RenderResult vpl = renderCornell("vpl \"integer vpls\" [1500] \"string gatherscope\" \"image\"", 4, 20);
    RenderResult mrcs =
        renderCornell("mrcs \"integer vpls\" [1500] \"integer rows\" [1000] \"integer columns\" [5000]", 4, 20);
    ASSERT_GT(test::meanRGB(vpl.image).luminance(), 0.01f);
    EXPECT_LT(worstRelativeDifference(vpl.image, mrcs.image), 1e-4);
    EXPECT_EQ(mrcs.stats.number("shading_points"), vpl.stats.number("shading_points"));
    // Every lit pixel a row; the lights that reach none of them are the zero columns.
    EXPECT_EQ(mrcs.stats.number("columns") + mrcs.stats.number("zero_columns"), mrcs.stats.number("vpl_count"));
}

// At the default rows and local lights but 600 columns (at the default 4,800 each of these 4,000 lights would be
// its own cluster, exactly), on the Cornell box at 4 samples per pixel: the mean is vpl's, the pixels near it
// (measured: relative RMSE 0.0021 here; the limit is 3x that), and far fewer shadow rays than vpl casts.
TEST(MrcsRender, SixHundredColumnsKeepTheMeanAndCastFarFewerRays) {
    RenderResult vpl = renderCornell("vpl \"integer vpls\" [4000] \"string gatherscope\" \"image\"", 4, 32);
    RenderResult mrcs = renderCornell("mrcs \"integer vpls\" [4000] \"integer columns\" [600]", 4, 32);
    double mean = test::meanRGB(vpl.image).luminance(), se = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
            se += std::pow(luminanceAt(mrcs.image, x, y) - luminanceAt(vpl.image, x, y), 2);
    double relRmse = std::sqrt(se / (32 * 32)) / mean;
    printf("mrcs, 600 columns: mean %.5f vs vpl %.5f, relative RMSE %.4f\n", test::meanRGB(mrcs.image).luminance(),
           mean, relRmse);
    EXPECT_NEAR(test::meanRGB(mrcs.image).luminance(), mean, 0.01 * mean);
    EXPECT_LT(relRmse, 0.0065);
    EXPECT_EQ(mrcs.stats.number("rows"), 300);
    EXPECT_LE(mrcs.stats.number("columns"), 600);
    EXPECT_LT(mrcs.stats.number("shadow_rays"), 0.5 * vpl.stats.number("shadow_rays"));
}

// Without local lights the image has the spikes of the representatives near the pixels they light (scaled by
// their clusters' weight); computing each light exactly within the near radius takes them out, and every ray
// of that pass is counted.
TEST(MrcsRender, NearLightsTakeOutTheRepresentativesSpikes) {
    RenderResult vpl = renderCornell("vpl \"integer vpls\" [4000] \"string gatherscope\" \"image\"", 1, 32);
    const std::string mrcs = "mrcs \"integer vpls\" [4000] \"integer columns\" [600] ";
    RenderResult none = renderCornell(mrcs + "\"integer nearlights\" [0]", 1, 32);
    RenderResult near = renderCornell(mrcs + "\"integer nearlights\" [32]", 1, 32);
    auto relRmse = [&](const Image& img) {
        double se = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) se += std::pow(luminanceAt(img, x, y) - luminanceAt(vpl.image, x, y), 2);
        return std::sqrt(se / (32 * 32)) / test::meanRGB(vpl.image).luminance();
    };
    double without = relRmse(none.image), with = relRmse(near.image);
    printf("relative RMSE without local lights %.4f, with %.4f\n", without, with);
    EXPECT_LT(with, 0.5 * without);
    EXPECT_EQ(none.stats.number("near_light_shadow_rays"), 0);
    EXPECT_GT(near.stats.number("near_light_radius"), 0);
    double nearLights = 0;
    const int channel = channelOf(near.image, "mrcs.nearlights");
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) nearLights += near.image.at(x, y, channel);
    EXPECT_NEAR(nearLights, near.stats.number("near_light_shadow_rays"),
                1e-3 * near.stats.number("near_light_shadow_rays"));  // one sample per pixel
}

// 64 rows on a 32x32 image whose pixels are all lit: 8 bands of 8 blocks of 4x4 pixels, one row drawn in each
// (AOV mrcs.row), not one per band of scanlines.
TEST(MrcsRender, RowsAreOnePixelInEachBlockOfTheImage) {
    RenderResult mrcs = renderCornell("mrcs \"integer vpls\" [500] \"integer rows\" [64]", 1, 32);
    const int row = channelOf(mrcs.image, "mrcs.row");
    int blocks[8][8] = {}, rows = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
            if (mrcs.image.at(x, y, row) > 0) ++blocks[y / 4][x / 4], ++rows;
    EXPECT_EQ(rows, 64);
    EXPECT_EQ(mrcs.stats.number("rows"), 64);
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) EXPECT_EQ(blocks[j][i], 1) << "block " << i << ", " << j;
}

// Only a directional light (the sun, no bounces): one VPL, without position, so no local lights; mrcs is then
// the brute force, shadows included.
TEST(MrcsRender, OnlyADirectionalLightIsExact) {
    auto render = [](const std::string& integrator) {
        SceneOverrides ov;
        ov.integrator = parseIntegratorSpec(integrator);
        RenderOptions opt;
        opt.quiet = true;
        opt.nThreads = 2;
        const std::string scene = R"(
Film "rgb" "integer xresolution" [24] "integer yresolution" [24]
LookAt 0 4 3  0 0 0  0 0 1
Camera "perspective" "float fov" [50]
WorldBegin
LightSource "distant" "point3 from" [1 -2 3] "point3 to" [0 0 0] "rgb L" [3 3 3]
Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
Shape "trianglemesh" "point3 P" [-30 -30 0  30 -30 0  30 30 0  -30 30 0] "integer indices" [0 1 2 0 2 3]
Translate 0 0 1
Shape "sphere" "float radius" [0.6]
)";
        return renderScene(*loadSceneFromString(scene, ov, "."), opt);
    };
    RenderResult vpl = render("vpl \"integer maxdepth\" [1] \"string gatherscope\" \"image\"");
    RenderResult mrcs = render("mrcs \"integer maxdepth\" [1]");
    EXPECT_EQ(mrcs.stats.number("vpl_count"), 1);
    EXPECT_EQ(mrcs.stats.number("near_light_shadow_rays"), 0);
    ASSERT_GT(test::meanRGB(vpl.image).luminance(), 0.01f);
    EXPECT_LT(worstRelativeDifference(vpl.image, mrcs.image), 1e-4);
    // The floor fills the view around the sphere: the dark pixels are its shadow.
    int dark = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) dark += luminanceAt(mrcs.image, x, y) < 1e-4f;
    EXPECT_GT(dark, 0);
}

TEST(MrcsRender, BadParametersAreErrorsAtTheirLine) {
    SceneError e = integratorError("Integrator \"mrcs\"\n  \"string gatherscope\" \"pixel\"\n");
    EXPECT_NE(e.message().find("gatherscope"), std::string::npos) << e.message();
    EXPECT_EQ(e.location().line, 2);
    e = integratorError("Integrator \"mrcs\" \"integer columns\" [0]\n");
    EXPECT_NE(e.message().find("columns"), std::string::npos) << e.message();
    e = integratorError("Integrator \"mrcs\"\n \"integer vpls\" [1000000]\n \"integer rows\" [2000000000]\n");
    EXPECT_NE(e.message().find("MiB"), std::string::npos) << e.message();
    EXPECT_EQ(e.location().line, 3);
}
