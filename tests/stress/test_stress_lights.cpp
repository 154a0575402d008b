// Scene-level stress cases about lights and materials (docs/robustness.md, "Numerical stress suite"): spot axes
// along +-z, coincident point lights, a point light on a surface, zero-intensity lights, 1e-12 and 1e12 in
// one scene, glossy lobes near the delta limit. 24x24 at 1 spp: every channel finite and >= 0, lightcuts
// within its error bound of vpl.
#include "scene_stress_util.h"

using namespace lc;
using namespace lc::test;

namespace {

const std::string kVPLs = "\"integer vpls\" [3000] \"integer maxdepth\" [3] \"integer vplseed\" [9]";
const std::string kDirectOnly = "\"integer vpls\" [100] \"integer maxdepth\" [1]";

std::string pointLight(const std::string& at, const std::string& rgb, const std::string& extra = "") {
    return "LightSource \"point\" \"point3 from\" [" + at + "] \"rgb I\" [" + rgb + "] " + extra + "\n";
}

void expectPixelsClose(const Image& a, const Image& b, double relative, const std::string& what) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    int bad = 0;
    double worst = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                double u = a.at(x, y, c), v = b.at(x, y, c);
                double d = std::abs(u - v);
                worst = std::max(worst, d / std::max(1e-30, std::max(std::abs(u), std::abs(v))));
                bad += !(d <= relative * std::max(std::abs(u), std::abs(v)));
            }
    EXPECT_EQ(bad, 0) << what << ": worst relative difference " << worst;
}

}  // namespace

// Spot lights whose axes are exactly -z and +z (light frames and cone code built with cross(z, axis)
// degenerate there), in a z-up box: one lights the floor, the other the ceiling; the second has a hard edge
// (conedeltaangle 0: falloff start = end).
TEST(StressLights, SpotAxesAlongPlusMinusZ) {
    const std::string box =
        "Film \"rgb\"\nPixelFilter \"box\"\nLookAt 0 -7 2  0 0 2  0 0 1\nCamera \"perspective\" "
        "\"float fov\" [50]\n"
        "WorldBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.6 0.6 0.6]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-3 -3 0  3 -3 0  3 3 0  -3 3 0] \"integer indices\" [0 1 2 0 2 3]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-3 -3 4  3 -3 4  3 3 4  -3 3 4] \"integer indices\" [0 1 2 0 2 3]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-3 3 0  3 3 0  3 3 4  -3 3 4] \"integer indices\" [0 1 2 0 2 3]\n";
    const std::string down = "LightSource \"spot\" \"point3 from\" [-1 0 2] \"point3 to\" [-1 0 0] "
                             "\"rgb I\" [10 10 10] \"float coneangle\" [30]\n";
    const std::string up = "LightSource \"spot\" \"point3 from\" [1 0 2] \"point3 to\" [1 0 7] "
                           "\"rgb I\" [10 10 10] \"float coneangle\" [30] \"float conedeltaangle\" [0]\n";
    BoundCheck b = checkLightcutsAgainstVPL(box + down + up, kVPLs, "spots along +-z");
    EXPECT_GT(b.meanVPL, 0);
    // Direct light of one delta light is exact in both integrators, from the same camera samples: the spot VPL
    // (axis, cone, falloff) must reproduce the host's spot light pixel for pixel.
    for (const std::string& spot : {down, up}) {
        RenderResult v = renderStress(box + spot, "vpl " + kDirectOnly, 4);
        RenderResult p = renderStress(box + spot, "path \"integer maxdepth\" [1]", 4);
        expectValidImage(p, "spot path");
        EXPECT_GT(meanLuminance(p.image), 0);
        expectPixelsClose(v.image, p.image, 1e-4, "spot VPL vs spot light: " + spot);
    }
}

// Many point lights at one position (zero-size clusters at every level of the light tree).
TEST(StressLights, CoincidentPointLights) {
    std::string many, one = pointLight("0 2 0.5", "16 16 16");
    for (int i = 0; i < 64; ++i) many += pointLight("0 2 0.5", "0.25 0.25 0.25");
    BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 0, many), kVPLs, "64 coincident point lights");
    EXPECT_GT(b.meanVPL, 0);
    // Direct light only: 64 lights of I/64 at one point are one light of I.
    RenderResult a = renderStress(roomScene(1, 0, many, false), "vpl " + kDirectOnly);
    RenderResult c = renderStress(roomScene(1, 0, one, false), "vpl " + kDirectOnly);
    expectPixelsClose(a.image, c.image, 1e-5, "64 coincident lights vs one");
}

// Coincident point lights of pure red, green and blue: every light of a cluster has the same M G V, so a cut
// of one node (maxcutsize 1) is exact for any representative, in every channel. A representative whose
// intensity has zero channels must not zero those channels of the cluster's estimate.
TEST(StressLights, CoincidentSingleChannelPointLights) {
    std::string lights;
    for (int i = 0; i < 20; ++i)
        lights += pointLight("0 2 0.5", "3 0 0") + pointLight("0 2 0.5", "0 3 0") + pointLight("0 2 0.5", "0 0 3");
    std::string scene = roomScene(1, 0, lights, false);
    RenderResult v = renderStress(scene, "vpl " + kDirectOnly);
    RenderResult l = renderStress(scene, "lightcuts " + kDirectOnly + " \"integer maxcutsize\" [1]");
    expectValidImage(v, "single-channel lights vpl");
    expectValidImage(l, "single-channel lights lightcuts");
    expectPixelsClose(l.image, v.image, 1e-4, "single-channel coincident lights, cut of one node");
    expectWithinErrorBound(l, v, "single-channel coincident lights");
}

// A point light exactly on the floor (y = 0) and one exactly on the sphere's top: d = 0 for the light paths
// leaving them and 1/d^2 unbounded at the shading points around them (clamped by mindist; also with mindist 0).
TEST(StressLights, PointLightExactlyOnASurface) {
    std::string lights = pointLight("0 0 1", "5 5 5") + pointLight("0.5 1.5 0.25", "2 2 2");
    for (const char* mindist : {"", " \"float mindist\" [0]"}) {
        SCOPED_TRACE(mindist);
        BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 0, lights, false), kVPLs + mindist,
                                                std::string("point light on a surface") + mindist);
        EXPECT_GT(b.meanVPL, 0);
    }
    RenderResult p = renderStress(roomScene(1, 0, lights, false), "path \"integer maxdepth\" [3]", 4);
    expectValidImage(p, "point light on a surface path");
}

// Lights that emit nothing (I = 0, scale 0, L = 0 for every kind) beside one that does: the image is the one
// without them (the dark emitters' triangles stay, as plain geometry). And a scene whose every light is dark:
// black everywhere, with no VPL at all.
TEST(StressLights, ZeroIntensityLights) {
    const std::string darkLights =
        pointLight("0 2 0", "0 0 0") + pointLight("1 2 0", "1 1 1", "\"float scale\" [0]") +
        "LightSource \"spot\" \"point3 from\" [0 3 0] \"point3 to\" [0 0 0] \"rgb I\" [5 5 5] "
        "\"float scale\" [0]\n"
        "LightSource \"distant\" \"point3 from\" [0 1 1] \"point3 to\" [0 0 0] \"rgb L\" [0 0 0]\n"
        "LightSource \"infinite\" \"rgb L\" [0 0 0]\n";
    const std::string triangles[2] = {
        "Shape \"trianglemesh\" \"point3 P\" [1 3 1  1.5 3 1  1.5 3 1.5] \"integer indices\" [0 1 2]\n",
        "Shape \"trianglemesh\" \"point3 P\" [-1 3 1  -1.5 3 1  -1.5 3 1.5] \"integer indices\" [0 1 2]\n"};
    const std::string darkEmitters =
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [0 0 0]\n" + triangles[0] + "AttributeEnd\n" +
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [4 4 4] \"float scale\" [0]\n" + triangles[1] +
        "AttributeEnd\n";
    const std::string dark = darkLights + darkEmitters;
    BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 0, dark), kVPLs, "zero-intensity lights");
    EXPECT_GT(b.meanVPL, 0);
    for (const char* integrator : {"vpl", "lightcuts", "path"}) {
        SCOPED_TRACE(integrator);
        std::string params = integrator[0] == 'p' ? "" : " " + kVPLs;
        RenderResult with = renderStress(roomScene(1, 0, dark), integrator + params);
        RenderResult without = renderStress(roomScene(1, 0, triangles[0] + triangles[1]), integrator + params);
        expectPixelsClose(with.image, without.image, 1e-6,
                          std::string("zero-intensity lights vs none, ") + integrator);
        RenderResult r = renderStress(roomScene(1, 0, dark, false), integrator + params, 2);
        expectValidImage(r, std::string("all lights dark, ") + integrator);
        double sum = 0;
        for (int y = 0; y < r.image.height; ++y)
            for (int x = 0; x < r.image.width; ++x)
                for (int c = 0; c < 3; ++c) sum += r.image.at(x, y, c);
        EXPECT_EQ(sum, 0);
        if (integrator[0] != 'p') {
            EXPECT_EQ(r.stats.number("vpl_count"), 0);
        }
    }
}

// Lights of scale 1e12 and 1e-12 in one scene (intensities 24 decades apart, pixels ~1e12).
TEST(StressLights, IntensitiesFrom1em12To1e12) {
    std::string lights = pointLight("1 2 1", "1 1 1", "\"float scale\" [1e12]") +
                         pointLight("-1 2 1", "1 1 1", "\"float scale\" [1e-12]") +
                         "LightSource \"spot\" \"point3 from\" [0 3 0] \"point3 to\" [0 0 0] \"rgb I\" [1 1 1] "
                         "\"float scale\" [1e-12]\n"
                         "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1] \"float scale\" [1e12]\n"
                         "Shape \"trianglemesh\" \"point3 P\" [-1.5 3 1  -1 3 1  -1 3 1.5] "
                         "\"integer indices\" [0 1 2]\n"
                         "AttributeEnd\n";
    BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 0, lights), kVPLs, "1e-12 and 1e12 lights");
    EXPECT_GT(b.meanVPL, 1e9);
    RenderResult p = renderStress(roomScene(1, 0, lights), "path \"integer maxdepth\" [3]", 4);
    expectValidImage(p, "1e-12 and 1e12 lights path");
}

// Glossy lobes at and near the delta limit: conductors with roughness 1e-4 (remapped: alpha 0.01), alpha 1e-3
// (the host's "effectively smooth" threshold: a delta mirror below it), 1.1e-3, anisotropic 1e-3 x 0.3; rough
// dielectrics with alpha 1e-3 and 1.1e-3, and one with eta 1.001 (the transmission lobe's 1/(eta-1)^2 peak).
// Grey conductors, so that a delta bounce's weight is a scalar and the pixel relation holds in luminance.
TEST(StressLights, GlossyLobesNearTheDeltaLimit) {
    const char* floors[] = {
        "\"conductor\" \"float roughness\" [1e-4] \"rgb reflectance\" [0.9 0.9 0.9]",
        "\"conductor\" \"float roughness\" [1e-3] \"bool remaproughness\" false \"rgb reflectance\" [0.9 0.9 0.9]",
        "\"conductor\" \"float roughness\" [1.1e-3] \"bool remaproughness\" false "
        "\"rgb reflectance\" [0.9 0.9 0.9]",
        "\"conductor\" \"float uroughness\" [1e-3] \"float vroughness\" [0.3] \"bool remaproughness\" false "
        "\"rgb reflectance\" [0.9 0.9 0.9]",
    };
    const char* spheres[] = {
        "\"dielectric\" \"float roughness\" [1e-3] \"bool remaproughness\" false",
        "\"dielectric\" \"float roughness\" [1.1e-3] \"bool remaproughness\" false",
        "\"dielectric\" \"float roughness\" [0.01] \"float eta\" [1.001]",
        "\"coateddiffuse\" \"float roughness\" [1.1e-3] \"bool remaproughness\" false",
    };
    for (int i = 0; i < 4; ++i) {
        std::string what = std::string("floor ") + floors[i] + ", sphere " + spheres[i];
        SCOPED_TRACE(what);
        std::string extra = "AttributeBegin\nMaterial " + std::string(floors[i]) +
                            "\nShape \"trianglemesh\" \"point3 P\" [-2 0.0625 -2  2 0.0625 -2  2 0.0625 2  "
                            "-2 0.0625 2] "
                            "\"integer indices\" [0 1 2 0 2 3]\nAttributeEnd\n"
                            "AttributeBegin\nMaterial " + std::string(spheres[i]) +
                            "\nTranslate -1 1 1\nShape \"sphere\" \"float radius\" [0.5]\nAttributeEnd\n" +
                            pointLight("1 2.5 1.5", "4 4 4");
        BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 0, extra), kVPLs, what);
        EXPECT_GT(b.meanVPL, 0);
        RenderResult p = renderStress(roomScene(1, 0, extra), "path \"integer maxdepth\" [3]", 4);
        expectValidImage(p, what + " path");
    }
}
