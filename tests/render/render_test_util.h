// Helpers for rendering small scenes in memory in tests.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "host/render/render_job.h"

namespace lc::test {

inline Image renderString(const std::string& sceneText, int nThreads = 2, const std::string& baseDir = ".") {
    SceneOverrides ov;
    std::unique_ptr<Scene> scene = loadSceneFromString(sceneText, ov, baseDir);
    RenderOptions opt;
    opt.nThreads = nThreads;
    opt.quiet = true;
    return renderScene(*scene, opt).image;
}

// The SceneError that loading `text` throws (a test failure, and an empty error, if it loads).
inline SceneError loadError(const std::string& text) {
    try {
        loadSceneFromString(text, SceneOverrides{});
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "expected a SceneError for:\n" << text;
    return SceneError(FileLoc{}, "");
}

// The text of the bundled Cornell box (scenes/cornell-box/scene-v4.pbrt; tests run in the source tree).
inline std::string cornellBoxText() {
    std::ifstream in("scenes/cornell-box/scene-v4.pbrt");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_FALSE(text.str().empty()) << "scenes/cornell-box/scene-v4.pbrt (tests run in the source tree)";
    return text.str();
}

// The bundled Cornell box with its "sobol" sampler replaced by `sampler`.
inline std::string cornellBoxWithSampler(const std::string& sampler) {
    std::string scene = cornellBoxText();
    size_t at = scene.find("Sampler \"sobol\"");
    EXPECT_NE(at, std::string::npos);
    if (at != std::string::npos) scene.replace(at, 15, "Sampler \"" + sampler + "\"");
    return scene;
}

inline RGB meanRGB(const Image& img) {
    double s[3] = {0, 0, 0};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) s[c] += img.at(x, y, c);
    double n = double(img.width) * img.height;
    return RGB(float(s[0] / n), float(s[1] / n), float(s[2] / n));
}

inline bool allFinite(const Image& img) {
    for (float v : img.pixels)
        if (!std::isfinite(v)) return false;
    return true;
}

}  // namespace lc::test
