// Per-pixel RMSE falls as 1/sqrt(spp): the Cornell box at 16 and 256 spp against a 4096-spp reference made
// with the independent sampler (so a sampler that stops converging cannot hide behind its own reference).
#include "render_test_util.h"

using namespace lc;

static Image renderCornell(int spp, const std::string& sampler, uint64_t seed) {
    std::string scene = test::cornellBoxWithSampler(sampler);
    SceneOverrides ov;
    ov.xResolution = ov.yResolution = 24;
    ov.spp = spp;
    ov.seed = seed;
    std::unique_ptr<Scene> s = loadSceneFromString(scene, ov, "scenes/cornell-box");
    RenderOptions opt;
    opt.quiet = true;
    opt.nThreads = 2;
    return renderScene(*s, opt).image;
}

static double maskedRmse(const Image& a, const Image& ref) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            if (std::max(ref.at(x, y, 0), std::max(ref.at(x, y, 1), ref.at(x, y, 2))) >= 1) continue;  // the light
            for (int c = 0; c < 3; ++c) sum += sqr(a.at(x, y, c) - ref.at(x, y, c));
            n += 3;
        }
    return std::sqrt(sum / n);
}

TEST(Convergence, CornellBoxRmseFallsAsOneOverSqrtSpp) {
    Image ref = renderCornell(4096, "independent", 99);
    double e16 = maskedRmse(renderCornell(16, "zsobol", 1), ref);
    double e256 = maskedRmse(renderCornell(256, "zsobol", 1), ref);
    RecordProperty("rmse16", std::to_string(e16));
    RecordProperty("rmse256", std::to_string(e256));
    // 16x the samples: 1/4 the error for Monte Carlo; the reference's own noise (1/16 of e16's variance at
    // 4096 spp) adds a little.
    EXPECT_LT(e256 / e16, 0.33) << "rmse 16 spp " << e16 << ", 256 spp " << e256;
    EXPECT_GT(e256 / e16, 0.15);
}
