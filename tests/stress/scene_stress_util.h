// Helpers of the scene-level stress tests: small scenes rendered in memory (24x24, 1 spp, so that vpl and
// lightcuts shade the same points), the checks every image must pass, and the lightcuts-versus-vpl relation.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "host/render/render_job.h"

namespace lc::test {

inline RenderResult renderStress(const std::string& scene, const std::string& integrator, int spp = 1,
                                 int resolution = 24) {
    SceneOverrides ov;
    ov.xResolution = ov.yResolution = resolution;
    ov.spp = spp;
    ov.integrator = parseIntegratorSpec(integrator);
    std::unique_ptr<Scene> s = loadSceneFromString(scene, ov);
    RenderOptions opt;
    opt.nThreads = 2;
    opt.quiet = true;
    return renderScene(*s, opt);
}

inline float pixelLuminance(const Image& img, int x, int y) {
    return 0.2126f * img.at(x, y, 0) + 0.7152f * img.at(x, y, 1) + 0.0722f * img.at(x, y, 2);
}

inline double meanLuminance(const Image& img) {
    double s = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) s += pixelLuminance(img, x, y);
    return s / (double(img.width) * img.height);
}

// Every channel of every pixel (colour and AOVs) finite and >= 0, and no sample dropped by the film for being
// non-finite (the film drops NaN/inf samples, so a finite image alone would hide them).
inline void expectValidImage(const RenderResult& r, const std::string& what) {
    const Image& img = r.image;
    int bad = 0;
    std::string first;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < img.channels(); ++c) {
                float v = img.at(x, y, c);
                if (std::isfinite(v) && v >= 0) continue;
                if (bad++ == 0)
                    first = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") channel " +
                            img.channelNames[size_t(c)] + " = " + std::to_string(v);
            }
    EXPECT_EQ(bad, 0) << what << ": " << bad << " bad values, first " << first;
    EXPECT_EQ(r.stats.number("dropped_nonfinite_samples"), 0) << what;
}

struct BoundCheck {
    double worstRatio = 0;  // max |lum(lightcuts) - lum(vpl)| / errorbound over pixels with a nonzero bound
    int violations = 0;
    double meanLightcuts = 0, meanVPL = 0;
};

// Per pixel |lum(lightcuts) - lum(vpl)| <= the lightcuts.errorbound AOV (channel 5) plus float tolerance: 0.1% of
// the bound and 1e-5 of the pixel (both integrators sum thousands of float terms in different orders).
inline BoundCheck expectWithinErrorBound(const RenderResult& lc, const RenderResult& vpl,
                                         const std::string& what) {
    BoundCheck b;
    EXPECT_EQ(lc.stats.number("vpl_count"), vpl.stats.number("vpl_count")) << what;
    EXPECT_EQ(lc.image.channels(), 6) << what;
    if (lc.image.channels() != 6) return b;
    std::string first;
    for (int y = 0; y < lc.image.height; ++y)
        for (int x = 0; x < lc.image.width; ++x) {
            double a = pixelLuminance(lc.image, x, y), r = pixelLuminance(vpl.image, x, y);
            double bound = lc.image.at(x, y, 5);
            double diff = std::abs(a - r);
            if (!(diff <= bound * 1.001 + 1e-5 * std::max(a, r))) {
                if (b.violations++ == 0)
                    first = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "): lightcuts " +
                            std::to_string(a) + ", vpl " + std::to_string(r) + ", bound " + std::to_string(bound);
            }
            if (bound > 0) b.worstRatio = std::max(b.worstRatio, diff / bound);
        }
    b.meanLightcuts = meanLuminance(lc.image);
    b.meanVPL = meanLuminance(vpl.image);
    EXPECT_EQ(b.violations, 0) << what << ": first " << first;
    std::printf("[stress] %s: worst |lightcuts - vpl| / bound %.4g, %d violations, mean luminance lightcuts %.5g "
                "vpl %.5g\n",
                what.c_str(), b.worstRatio, b.violations, b.meanLightcuts, b.meanVPL);
    ::testing::Test::RecordProperty("worst_error_over_bound_" + what, std::to_string(b.worstRatio));
    return b;
}

// Renders with vpl and lightcuts (same VPL parameters), checks both images and the bound relation; lightcuts
// also with four representatives per estimate (estimatelevels 2), which must keep the same relation. Returns the
// check of the default lightcuts render.
inline BoundCheck checkLightcutsAgainstVPL(const std::string& scene, const std::string& vplParams,
                                           const std::string& what, const std::string& lightcutsParams = "") {
    RenderResult vpl = renderStress(scene, "vpl " + vplParams);
    RenderResult lc = renderStress(scene, "lightcuts " + vplParams + " " + lightcutsParams);
    RenderResult four =
        renderStress(scene, "lightcuts " + vplParams + " " + lightcutsParams + " \"integer estimatelevels\" [2]");
    expectValidImage(vpl, what + " vpl");
    expectValidImage(lc, what + " lightcuts");
    expectValidImage(four, what + " lightcuts estimatelevels 2");
    expectWithinErrorBound(four, vpl, what + "_estimatelevels2");
    return expectWithinErrorBound(lc, vpl, what);
}

inline std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.9g", v);
    return buf;
}

// A small open room (floor, back and left walls, a sphere) under an optional square area light, placed at
// scale * p + offset; every coordinate is a multiple of 1/16, so translating by 1e6 keeps the geometry exact.
inline std::string roomScene(double scale, double offset, const std::string& extraWorld = "",
                             bool areaLight = true) {
    auto at = [&](double x, double y, double z) {
        return num(x * scale + offset) + " " + num(y * scale + offset) + " " + num(z * scale + offset);
    };
    return "Film \"rgb\"\nPixelFilter \"box\"\nLookAt " + at(0, 2, 7) + " " + at(0, 1, 0) +
           " 0 1 0\nCamera \"perspective\" \"float fov\" [45]\nWorldBegin\n"
           "Translate " + num(offset) + " " + num(offset) + " " + num(offset) + "\nScale " + num(scale) + " " +
           num(scale) + " " + num(scale) +
           "\nMaterial \"diffuse\" \"rgb reflectance\" [0.6 0.6 0.6]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2  2 0 -2  2 0 2  -2 0 2] "
           "\"integer indices\" [0 1 2 0 2 3]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2  2 0 -2  2 4 -2  -2 4 -2] "
           "\"integer indices\" [0 1 2 0 2 3]\n"
           "AttributeBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.6 0.1 0.1]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2  -2 0 2  -2 4 2  -2 4 -2] "
           "\"integer indices\" [0 1 2 0 2 3]\n"
           "AttributeEnd\n"
           "AttributeBegin\nTranslate 0.5 0.75 0.25\nShape \"sphere\" \"float radius\" [0.75]\nAttributeEnd\n" +
           std::string(areaLight ? "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [6 6 6]\n"
                                   "Shape \"trianglemesh\" \"point3 P\" [-0.5 3.5 -0.5  0.5 3.5 -0.5  0.5 3.5 0.5 "
                                   " -0.5 3.5 0.5] \"integer indices\" [0 1 2 0 2 3]\nAttributeEnd\n"
                                 : "") +
           extraWorld;
}

}  // namespace lc::test
