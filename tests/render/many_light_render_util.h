// Helpers of the many-light render tests (mdlc, mrcs): the bundled Cornell box rendered through an integrator
// spec, pixel lookups, and the error of creating an integrator.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "host/integrators/integrator.h"
#include "render_test_util.h"

namespace lc::test {

// A sphere that moves 0.6 to the right over the shutter, in front of the back wall (motion blur).
inline const char* kMovingSphere = R"(
AttributeBegin
    Material "diffuse" "rgb reflectance" [0.7 0.7 0.7]
    Translate -0.4 0.45 0.1
    ActiveTransform EndTime
    Translate 0.6 0 0
    ActiveTransform All
    Shape "sphere" "float radius" [0.3]
AttributeEnd
)";

inline RenderResult renderCornell(const std::string& integrator, int spp, int resolution, bool moving = false) {
    SceneOverrides ov;
    ov.spp = spp;
    ov.xResolution = ov.yResolution = resolution;
    ov.integrator = parseIntegratorSpec(integrator);
    std::string scene = cornellBoxText();
    scene.insert(scene.find("WorldBegin"), "PixelFilter \"gaussian\"\n");  // weights that differ between samples
    if (moving) scene += kMovingSphere;
    RenderOptions opt;
    opt.quiet = true;
    opt.nThreads = 2;
    return renderScene(*loadSceneFromString(scene, ov, "scenes/cornell-box"), opt);
}

inline float luminanceAt(const Image& img, int x, int y) {
    return RGB(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)).luminance();
}

// The largest relative difference between two images' RGB values (relative to the larger, at least 1e-6).
inline double worstRelativeDifference(const Image& a, const Image& b) {
    double worst = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                double u = a.at(x, y, c), v = b.at(x, y, c);
                worst = std::max(worst, std::abs(u - v) / std::max({u, v, 1e-6}));
            }
    return worst;
}

inline int channelOf(const Image& img, const std::string& name) {
    for (int c = 0; c < img.channels(); ++c)
        if (img.channelNames[size_t(c)] == name) return c;
    ADD_FAILURE() << "no channel " << name;
    return 0;
}

// The error of creating the integrator of `directive` (an Integrator line) on a small scene; fails the test if
// it is created.
inline SceneError integratorError(const std::string& directive) {
    const char* header =
        "Film \"rgb\" \"integer xresolution\" [8] \"integer yresolution\" [8]\n"
        "Camera \"perspective\"\nWorldBegin\n";
    auto scene = loadSceneFromString(directive + header, SceneOverrides{});
    try {
        createIntegrator(scene->integrator, *scene);
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "expected an error for " << directive;
    return SceneError(FileLoc{}, "");
}

}  // namespace lc::test
