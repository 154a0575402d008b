// Scene-level stress cases about geometry and the camera (docs/robustness.md, "Numerical stress suite"): the
// scene far from the origin and tiny, degenerate triangles, grazing camera rays. Each renders 24x24 at 1 spp
// with vpl, lightcuts and path: every channel finite and >= 0, lightcuts within its error bound of vpl.
#include <algorithm>
#include <vector>

#include "scene_stress_util.h"

using namespace lc;
using namespace lc::test;

namespace {

const std::string kVPLs = "\"integer vpls\" [3000] \"integer maxdepth\" [3] \"integer vplseed\" [5]";

// Per pixel |a - b| / max(a, b, 1% of the mean): the median and the 90th percentile over the image.
std::pair<double, double> relativeDifferencePercentiles(const Image& a, const Image& b) {
    std::vector<double> rel;
    double floor = 0.01 * meanLuminance(a);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            double u = pixelLuminance(a, x, y), v = pixelLuminance(b, x, y);
            rel.push_back(std::abs(u - v) / std::max({u, v, floor}));
        }
    std::sort(rel.begin(), rel.end());
    return {rel[rel.size() / 2], rel[rel.size() * 9 / 10]};
}

// The same scene placed elsewhere renders the same picture: VPLs and paths are drawn from the same random
// numbers, the clamping distance is relative to the scene radius, and radiance does not depend on scale. So
// the mean stays within 1% and 90% of the pixels within 1% of the unit room (measured with a scale-relative ray
// offset: median 0, 90th percentile 3e-7 at scale 1e-6). Ray offsets that do not follow the scene's scale
// lose shadows and indirect light: a 90th percentile of ~0.5.
void expectSameAsUnitRoom(double scale, double offset, const std::string& what) {
    for (const std::string& integrator : {"vpl " + kVPLs, std::string("path \"integer maxdepth\" [3]")}) {
        SCOPED_TRACE(integrator);
        RenderResult ref = renderStress(roomScene(1, 0), integrator, 4);
        RenderResult moved = renderStress(roomScene(scale, offset), integrator, 4);
        expectValidImage(moved, what);
        double ratio = meanLuminance(moved.image) / meanLuminance(ref.image);
        auto [median, p90] = relativeDifferencePercentiles(ref.image, moved.image);
        std::printf("[stress] %s, %s: mean luminance / unit room's %.5f, per-pixel relative difference median "
                    "%.3g, 90th percentile %.3g\n",
                    what.c_str(), integrator.substr(0, 4).c_str(), ratio, median, p90);
        EXPECT_NEAR(ratio, 1.0, 0.01) << what;
        EXPECT_LE(p90, 0.01) << what << ", median " << median;
    }
}

}  // namespace

TEST(StressGeometry, UnitRoomReference) {
    BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 0), kVPLs, "unit room");
    EXPECT_GT(b.meanVPL, 0);
}

// Everything (camera, shapes, light) translated by 1e6 on every axis. Floats are 1/16 apart there, so hit points
// carry errors of that order, and the host's ray offset 1e-4 max(|p|, 1) is 100 units, far outside the 4-unit
// room: shadow rays and light paths start beyond the walls. pbrt-v4 renders such scenes in a space centred
// on the camera ("cameraworld"), where the room's coordinates are small again.
TEST(StressGeometry, FarFromTheOrigin) {
    BoundCheck b = checkLightcutsAgainstVPL(roomScene(1, 1e6), kVPLs, "room at 1e6");
    EXPECT_GT(b.meanVPL, 0);
    expectSameAsUnitRoom(1, 1e6, "room at 1e6");
}

// Everything scaled by 1e-6: squared distances ~1e-12, the clamping distance ~3e-8. The host's ray offset
// 1e-4 max(|p|, 1) has an absolute floor of 1e-4, 25 times the room's size.
TEST(StressGeometry, TinyScene) {
    BoundCheck b = checkLightcutsAgainstVPL(roomScene(1e-6, 0), kVPLs, "room scaled 1e-6");
    EXPECT_GT(b.meanVPL, 0);
    expectSameAsUnitRoom(1e-6, 0, "room scaled 1e-6");
}

// Zero-area triangles (repeated indices, collinear and coincident vertices) mixed into a mesh, a mesh made only
// of them, and an emitter with degenerate triangles: the loader drops them (with a warning), so the image must
// equal the one without them, pixel for pixel.
TEST(StressGeometry, DegenerateTriangles) {
    const std::string degenerateMesh =
        "Shape \"trianglemesh\" \"point3 P\" [1 0.0625 -1  1.5 0.0625 -1  1.5 0.5 -1  2 1 -1  1 1 -1] "
        "\"integer indices\" [0 1 2  0 0 1  1 1 1  2 2 0  0 1 0]\n";  // one valid triangle, four degenerate
    const std::string validOnly =
        "Shape \"trianglemesh\" \"point3 P\" [1 0.0625 -1  1.5 0.0625 -1  1.5 0.5 -1] "
        "\"integer indices\" [0 1 2]\n";
    const std::string allDegenerate =
        "Shape \"trianglemesh\" \"point3 P\" [0 1 1  1 2 2  2 3 3  -1 1 1] "
        "\"integer indices\" [0 1 2  0 0 3  3 3 3]\n"
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [50 50 50]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-1 2 0  0 2 0  1 2 0] "
        "\"integer indices\" [0 1 2  1 1 2]\nAttributeEnd\n";
    // An emitter mesh with one valid and two degenerate triangles.
    const std::string emitterWith =
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [3 3 3]\n"
        "Shape \"trianglemesh\" \"point3 P\" [1 2.5 0.5  1.5 2.5 0.5  1.5 2.5 1  1.5 2.5 1] "
        "\"integer indices\" [0 1 2  2 3 2  1 1 0]\nAttributeEnd\n";
    const std::string emitterWithout =
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [3 3 3]\n"
        "Shape \"trianglemesh\" \"point3 P\" [1 2.5 0.5  1.5 2.5 0.5  1.5 2.5 1] "
        "\"integer indices\" [0 1 2]\nAttributeEnd\n";
    std::string with = roomScene(1, 0, degenerateMesh + allDegenerate + emitterWith);
    std::string without = roomScene(1, 0, validOnly + emitterWithout);
    BoundCheck b = checkLightcutsAgainstVPL(with, kVPLs, "degenerate triangles");
    EXPECT_GT(b.meanVPL, 0);
    RenderResult a = renderStress(with, "vpl " + kVPLs), c = renderStress(without, "vpl " + kVPLs);
    ASSERT_EQ(a.image.pixels.size(), c.image.pixels.size());
    size_t differ = 0;
    for (size_t i = 0; i < a.image.pixels.size(); ++i) differ += a.image.pixels[i] != c.image.pixels[i];
    EXPECT_EQ(differ, 0u);
    RenderResult path = renderStress(with, "path \"integer maxdepth\" [3]", 4);
    expectValidImage(path, "degenerate triangles path");
}

// The camera a hair above a large floor, looking along it: most rays hit it at grazing angles (cos ~1e-4 and
// below), where BSDFs and material bounds divide by small cosines. Diffuse and glossy floors.
TEST(StressGeometry, GrazingCameraRays) {
    for (const char* floorMaterial :
         {"\"diffuse\" \"rgb reflectance\" [0.5 0.5 0.5]",
          "\"conductor\" \"float roughness\" [0.05] \"rgb reflectance\" [0.9 0.9 0.9]",
          "\"coateddiffuse\" \"float roughness\" [0.01] \"rgb reflectance\" [0.5 0.5 0.5]"}) {
        SCOPED_TRACE(floorMaterial);
        std::string scene =
            "Film \"rgb\"\nPixelFilter \"box\"\nLookAt 0 0.001 5  0 0.001 -100  0 1 0\n"
            "Camera \"perspective\" \"float fov\" [30]\nWorldBegin\n"
            "Material " + std::string(floorMaterial) + "\n"
            "Shape \"trianglemesh\" \"point3 P\" [-200 0 -200  200 0 -200  200 0 200  -200 0 200] "
            "\"integer indices\" [0 1 2 0 2 3]\n"
            "Material \"diffuse\"\nAttributeBegin\nTranslate 0 0.5 -6\nShape \"sphere\" "
            "\"float radius\" [0.5]\nAttributeEnd\n"
            "LightSource \"point\" \"point3 from\" [0 2 -8] \"rgb I\" [20 20 20]\n"
            "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [4 4 4]\n"
            "Shape \"trianglemesh\" \"point3 P\" [-3 3 -12  3 3 -12  3 3 -9  -3 3 -9] "
            "\"integer indices\" [0 1 2 0 2 3]\n"
            "AttributeEnd\n";
        BoundCheck b = checkLightcutsAgainstVPL(scene, kVPLs, std::string("grazing ") + floorMaterial);
        EXPECT_GT(b.meanVPL, 0);
        RenderResult path = renderStress(scene, "path \"integer maxdepth\" [3]", 4);
        expectValidImage(path, "grazing path");
    }
}
