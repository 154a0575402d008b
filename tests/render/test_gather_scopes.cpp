// The three ways the bundled host hands gather points to the many-light module ("gatherscope": per camera
// sample, per pixel, per image; integrator/driver.h) shade the same gather points: the same image up to the
// float rounding of the film's sums, the same AOVs and the same counters, on the Cornell box at 4 spp with a
// Gaussian filter (weights that differ between samples), with vpl and lightcuts.
#include <cmath>

#include "render_test_util.h"

using namespace lc;

namespace {

RenderResult renderCornell(const std::string& integrator) {
    SceneOverrides ov;
    ov.spp = 4;
    ov.xResolution = ov.yResolution = 24;
    ov.integrator = parseIntegratorSpec(integrator);
    std::string scene = test::cornellBoxText();
    scene.insert(scene.find("WorldBegin"), "PixelFilter \"gaussian\"\n");
    RenderOptions opt;
    opt.quiet = true;
    opt.nThreads = 2;
    return renderScene(*loadSceneFromString(scene, ov, "scenes/cornell-box"), opt);
}

// The largest difference between two images, relative to the larger value (or absolute below 1e-6).
double largestDifference(const Image& a, const Image& b, int channelBegin, int channelEnd) {
    double worst = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = channelBegin; c < channelEnd; ++c) {
                double u = a.at(x, y, c), v = b.at(x, y, c);
                worst = std::max(worst, std::abs(u - v) / std::max({std::abs(u), std::abs(v), 1e-6}));
            }
    return worst;
}

}  // namespace

TEST(GatherScopes, PixelAndImageShadeWhatSampleShades) {
    for (const char* method : {"vpl", "lightcuts"}) {
        std::string base = std::string(method) + " \"integer vpls\" [3000]";
        RenderResult sample = renderCornell(base);
        ASSERT_GT(test::meanRGB(sample.image).luminance(), 0.01f);
        for (const char* scope : {"pixel", "image"}) {
            SCOPED_TRACE(std::string(method) + ", gatherscope " + scope);
            RenderResult other = renderCornell(base + " \"string gatherscope\" \"" + scope + "\"");
            ASSERT_EQ(other.image.channels(), sample.image.channels());
            EXPECT_LT(largestDifference(sample.image, other.image, 0, 3), 1e-5);
            // AOVs: cut sizes and ray counts are sums of integers; the error bound a sum of floats.
            EXPECT_LT(largestDifference(sample.image, other.image, 3, sample.image.channels()), 1e-5);
            EXPECT_EQ(sample.stats.number("shadow_rays"), other.stats.number("shadow_rays"));
            EXPECT_EQ(sample.stats.number("shading_points"), other.stats.number("shading_points"));
        }
    }
}
