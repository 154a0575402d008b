// The VPL generator's contract (integrator/vpl_generator.cpp): VPL intensities such that the vpl image converges
// to the path image as the VPL count grows, apart from what the mindist clamp removes. Checked: each light type
// alone with direct light only (maxdepth 1); indirect light (instant radiosity) in an area-lit room, the bundled
// Cornell box and a spot-lit room; the error against path falling with the VPL count. Compared: the mean luminance
// of the light surfaces reflect, i.e. the image minus what the camera sees of emitters directly (path maxdepth 0),
// which both integrators add the same way.
//
// Every camera ray goes through its pixel's centre (see throughPixelCentres), so that vpl at 1 spp and path at
// many spp shade the same points: with the usual box filter, the antialiasing noise of a 1-spp image alone moved
// the mean by 0.3-14% in these scenes (a visible emitter, spot edges, the room against a black background).
#include <cmath>
#include <cstdio>

#include "host/image/image_io.h"
#include "host/lights/sphere_mapping.h"
#include "tests/render/render_test_util.h"
#include "tests/stress/scene_stress_util.h"
#include "tests/temp_dir.h"

namespace lc::test {
namespace {

// A box filter of radius 1e-9 pixel: below float resolution at pixel coordinates (x + 0.5 + offset rounds to
// x + 0.5), so every sample of a pixel is the same camera ray in both integrators.
const char* kCentreFilter = "PixelFilter \"box\" \"float xradius\" [1e-9] \"float yradius\" [1e-9]";

std::string throughPixelCentres(std::string scene) {
    for (const std::string filter :
         {"PixelFilter \"triangle\"\n    \"float xradius\" [ 1 ]\n    \"float yradius\" [ 1 ]",
          "PixelFilter \"box\""}) {
        size_t at = scene.find(filter);
        if (at != std::string::npos) return scene.replace(at, filter.size(), kCentreFilter);
    }
    ADD_FAILURE() << "no PixelFilter to replace in:\n" << scene;
    return scene;
}

// A large floor with a sphere and a box on it, seen from above so that the floor fills the view: open to
// distant and environment light, with no background in the image.
std::string yardScene(const std::string& light) {
    return "Film \"rgb\"\nPixelFilter \"box\"\nLookAt 0 6 6  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" "
           "[40]\nWorldBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.6 0.6 0.6]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-12 0 -12  12 0 -12  12 0 12  -12 0 12] "
           "\"integer indices\" [0 1 2 0 2 3]\n"
           "AttributeBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.6 0.1 0.1]\nTranslate -1 0.75 0\n"
           "Shape \"sphere\" \"float radius\" [0.75]\nAttributeEnd\n"
           "AttributeBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.1 0.5 0.1]\n"
           "Shape \"trianglemesh\" \"point3 P\" [0.5 0 -0.5  1.5 0 -0.5  1.5 0 0.5  0.5 0 0.5  "
           "0.5 1 -0.5  1.5 1 -0.5  1.5 1 0.5  0.5 1 0.5] \"integer indices\" [4 5 6 4 6 7  0 1 5 0 5 4  "
           "1 2 6 1 6 5  2 3 7 2 7 6  3 0 4 3 4 7]\nAttributeEnd\n" +
           light;
}

const std::string kPointLight = "LightSource \"point\" \"point3 from\" [0.5 3 1] \"rgb I\" [8 8 8]\n";
// Its cone reaches 1.27 across the 4 x 4 floor and the falloff (12 to 20 degrees) covers the sphere's top.
const std::string kSpotLight =
    "LightSource \"spot\" \"point3 from\" [0 3.5 0.5] \"point3 to\" [0 0 0.5] "
    "\"rgb I\" [20 20 20] \"float coneangle\" [20] \"float conedeltaangle\" [8]\n";
const std::string kDistantLight =
    "LightSource \"distant\" \"point3 from\" [1 3 2] \"point3 to\" [0 0 0] \"rgb L\" [3 3 3]\n";

// A dim sky with a sun holding most of the power (40 at the centre, ~0.13 rad wide), so importance sampling
// matters; `latLong` 64 x 32, else 32 x 32 equal-area. Directions in the light frame (z up).
void writeSkyMap(const std::string& path, bool latLong) {
    Image im;
    im.height = 32;
    im.width = latLong ? 64 : 32;
    im.channelNames = {"R", "G", "B"};
    im.pixels.resize(size_t(im.width) * im.height * 3);
    Vec3 sun = normalize(Vec3(0.4f, -0.3f, 0.8f));
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            Point2 uv((x + 0.5f) / im.width, (y + 0.5f) / im.height);
            Vec3 d = latLong ? latLongSquareToSphere(uv) : equalAreaSquareToSphere(uv);
            float spot = 40 * std::exp(-60 * (1 - dot(d, sun)));
            RGB c(0.05f + spot, 0.08f + 0.5f * spot, 0.1f + 0.05f * std::max(0.f, d.z) + 0.2f * spot);
            for (int k = 0; k < 3; ++k) im.at(x, y, k) = c[k];
        }
    writeImage(path, im, OutputSettings());
}

// The map's z (up) turned to the scene's y: the sun at (0.4, 0.8, 0.3), above the floor.
std::string mapLight(const std::string& file) {
    return "AttributeBegin\nRotate -90 1 0 0\nLightSource \"infinite\" \"string filename\" \"" + file +
           "\"\nAttributeEnd\n";
}

// roomScene's light (L 6 at y = 3.5, 1 x 1) as n x n quads, 2 n^2 triangles: each one emitter, so that with fewer
// than 4 VPLs per emitter each VPL picks its emitter by power (the generator's other branch).
std::string tiledAreaLight(int n) {
    std::string points, indices;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            points += num(-0.5 + double(i) / n) + " 3.5 " + num(-0.5 + double(j) / n) + "  ";
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;  // as roomScene's 0 1 2 0 2 3
            for (int k : {a, b, c, a, c, d}) indices += std::to_string(k) + " ";
        }
    return "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [6 6 6]\nShape \"trianglemesh\" \"point3 P\" [" +
           points + "] \"integer indices\" [" + indices + "]\nAttributeEnd\n";
}

std::string depth(int maxdepth) { return " \"integer maxdepth\" [" + std::to_string(maxdepth) + "]"; }

double meanOf(const std::string& scene, const std::string& integrator, int spp, int resolution) {
    RenderResult r = renderStress(throughPixelCentres(scene), integrator, spp, resolution);
    expectValidImage(r, integrator);
    EXPECT_EQ(r.image.width, resolution) << "the resolution override";
    EXPECT_EQ(r.image.height, resolution) << "the resolution override";
    return meanLuminance(r.image);
}

// path's means: what the camera sees of emitters (maxdepth 0), with direct light (1) and at `maxdepth`.
struct PathReference {
    double emitted = 0, direct = 0, total = 0;
    double reflected() const { return total - emitted; }
    double indirect() const { return total - direct; }
};

PathReference pathReference(const std::string& scene, int maxdepth, int spp, int resolution) {
    PathReference p;
    p.emitted = meanOf(scene, "path" + depth(0), 1, resolution);
    p.total = meanOf(scene, "path" + depth(maxdepth), spp, resolution);
    p.direct = maxdepth == 1 ? p.total : meanOf(scene, "path" + depth(1), spp / 4, resolution);
    return p;
}

double vplMean(const std::string& scene, int vpls, int maxdepth, int seed, int resolution) {
    return meanOf(scene,
                  "vpl \"integer vpls\" [" + std::to_string(vpls) + "]" + depth(maxdepth) +
                      " \"float mindist\" [0.01] \"integer vplseed\" [" + std::to_string(seed) + "]",
                  1, resolution);
}

// (vpl - path) / path of the reflected light, direct light only.
double directDifference(const std::string& what, const std::string& scene, int vpls, int pathSpp) {
    const int resolution = 32;
    PathReference p = pathReference(scene, 1, pathSpp, resolution);
    double v = vplMean(scene, vpls, 1, 0, resolution);
    double rel = (v - p.total) / p.reflected();
    std::printf(
        "[vpl convergence] %s direct: %d VPLs %+.4f%% of path's reflected light (path %.6g at %d spp, "
        "emitted %.6g, vpl %.6g)\n",
        what.c_str(), vpls, 100 * rel, p.total, pathSpp, p.emitted, v);
    EXPECT_GT(p.reflected(), 0) << what;
    return rel;
}

struct IndirectDifference {
    double ofReflected, ofIndirect;  // (vpl - path) / path's reflected light, and / path's indirect light
};

// vpl against path at `maxdepth`: half the VPLs are direct, light paths make the rest (vpl_generator.cpp).
IndirectDifference indirectDifference(const std::string& what, const std::string& scene, int maxdepth, int vpls,
                                      int resolution) {
    const int pathSpp = 4096;
    PathReference p = pathReference(scene, maxdepth, pathSpp, resolution);
    double v = vplMean(scene, vpls, maxdepth, 0, resolution);
    IndirectDifference d{(v - p.total) / p.reflected(), (v - p.total) / p.indirect()};
    std::printf(
        "[vpl convergence] %s maxdepth %d, %dx%d: %d VPLs %+.3f%% of path's reflected light, %+.2f%% of its "
        "indirect light (indirect %.1f%% of reflected; path %.6g at %d spp, direct %.6g, emitted %.6g; "
        "vpl %.6g)\n",
        what.c_str(), maxdepth, resolution, resolution, vpls, 100 * d.ofReflected, 100 * d.ofIndirect,
        100 * p.indirect() / p.reflected(), p.total, pathSpp, p.direct, p.emitted, v);
    EXPECT_GT(p.indirect(), 0.1 * p.reflected()) << what << ": too little indirect light to test";
    return d;
}

// Relative differences of `vpls` VPLs to path over vplseeds 0..seeds-1 (direct light only, 32x32).
struct SeedSpread {
    double mean = 0, rms = 0;
};

SeedSpread spreadOverSeeds(const std::string& what, const std::string& scene, const PathReference& p, int vpls,
                           int seeds) {
    SeedSpread s;
    std::printf("[vpl convergence] %s, %5d VPLs:", what.c_str(), vpls);
    for (int seed = 0; seed < seeds; ++seed) {
        double rel = (vplMean(scene, vpls, 1, seed, 32) - p.total) / p.reflected();
        std::printf(" %+.3f%%", 100 * rel);
        s.mean += rel / seeds;
        s.rms += rel * rel / seeds;
    }
    s.rms = std::sqrt(s.rms);
    std::printf("; mean %+.3f%%, rms %.3f%%\n", 100 * s.mean, 100 * s.rms);
    return s;
}

}  // namespace

// Figures below: this machine, 32x32, vplseed 0 as asserted; in brackets vplseeds 0-3, and path's spread over
// sampler seeds 1-3 (its noise). All relative to path's reflected light.

// One quad: measured +0.016% with 3000 VPLs (+0.012..+0.021%), path at 1024 spp within 0.04% of itself. Tolerance
// 0.15%, 4x path's noise. Tiled into 2048 emitters with 6000 VPLs (picked by power): +0.083% (-0.031..+0.083%;
// path 0.002%), tolerance 0.3%.
TEST(VPLConvergence, AreaLightDirectMatchesPath) {
    EXPECT_NEAR(directDifference("area light", roomScene(1, 0), 3000, 1024), 0, 0.0015);
    EXPECT_NEAR(
        directDifference("area light of 2048 triangles", roomScene(1, 0, tiledAreaLight(32), false), 6000, 1024),
        0, 0.003);
}

// Delta lights are one VPL each and path samples them exactly: the same sum at the same points. Measured 0.0000%
// (point, distant) and -0.0002% (spot); path's noise 0. Tolerance 0.05%, for float differences only.
TEST(VPLConvergence, PointLightDirectMatchesPath) {
    EXPECT_NEAR(directDifference("point light", roomScene(1, 0, kPointLight, false), 1, 16), 0, 0.0005);
}

TEST(VPLConvergence, SpotLightDirectMatchesPath) {
    EXPECT_NEAR(directDifference("spot light", roomScene(1, 0, kSpotLight, false), 1, 16), 0, 0.0005);
}

TEST(VPLConvergence, DistantLightDirectMatchesPath) {
    EXPECT_NEAR(directDifference("distant light", yardScene(kDistantLight), 1, 16), 0, 0.0005);
}

// Measured -0.009% with 3000 VPLs (-0.009..+0.002%), path at 1024 spp within 0.002%. Tolerance 0.05%.
TEST(VPLConvergence, UniformInfiniteLightDirectMatchesPath) {
    EXPECT_NEAR(directDifference("uniform infinite light",
                                 yardScene("LightSource \"infinite\" \"rgb L\" [1 1 1]\n"), 3000, 1024),
                0, 0.0005);
}

// Measured with 10000 VPLs: lat-long -0.051% (-0.092..+0.013%), equal-area -0.026% (-0.103..+0.081%); path at
// 1024 spp within 0.011%. Tolerance 0.3%, 3x the widest seed.
TEST(VPLConvergence, ImageInfiniteLightDirectMatchesPath) {
    TempFolder dir("vpl_convergence");
    for (bool latLong : {true, false}) {
        std::string file = dir.file(latLong ? "sky_latlong.exr" : "sky_equalarea.exr");
        writeSkyMap(file, latLong);
        EXPECT_NEAR(
            directDifference(latLong ? "lat-long map" : "equal-area map", yardScene(mapLight(file)), 10000, 1024),
            0, 0.003);
    }
}

// Indirect light (maxdepth 3 and 5, half the VPLs on light paths), each asserted relative to path's reflected
// light and to its indirect part; a 10% error in the indirect VPLs' intensity is a 10% error of the latter. What
// vpl misses is near-field light: the mindist clamp, and shading points on edges where two surfaces meet (VPLs
// never come close enough to them; in the Cornell box 16 such pixels of 1024 hold 0.54% of the 0.91% below, and
// mindist 0 gives the same image there). Path's spread at 4096 spp: 0.04% of the reflected light, 0.3% of the
// indirect.

// Measured with 40000 VPLs: -0.23% of the reflected light (-0.23..+0.01%), -1.2% of the indirect (-1.2..+0.07%).
// Tolerances 0.75% and 4%, 3x the widest seed.
TEST(VPLConvergence, IndirectLightMatchesPathInTheAreaLitRoom) {
    IndirectDifference d = indirectDifference("area-lit room", roomScene(1, 0), 3, 40000, 32);
    EXPECT_NEAR(d.ofReflected, 0, 0.0075);
    EXPECT_NEAR(d.ofIndirect, 0, 0.04);
}

// The bundled Cornell box (its 1024x1024 film and triangle filter overridden). Measured with 100000 VPLs: -0.41%
// of the reflected light (-0.51..-0.41%), -0.91% of the indirect (-1.12..-0.90%). Tolerances 1.5% and 3.5%.
TEST(VPLConvergence, IndirectLightMatchesPathInTheCornellBox) {
    IndirectDifference d = indirectDifference("Cornell box", cornellBoxText(), 5, 100000, 32);
    EXPECT_NEAR(d.ofReflected, 0, 0.015);
    EXPECT_NEAR(d.ofIndirect, 0, 0.035);
}

// Light paths from a delta light: SpotLight::sampleLe's weights make these VPLs. Measured with 40000 VPLs: -0.07%
// of the reflected light (-0.07..+0.05%), -0.37% of the indirect (-0.37..+0.26%). Tolerances 0.25% and 1.5%.
TEST(VPLConvergence, IndirectLightMatchesPathUnderASpotLight) {
    IndirectDifference d = indirectDifference("spot-lit room", roomScene(1, 0, kSpotLight, false), 3, 40000, 32);
    EXPECT_NEAR(d.ofReflected, 0, 0.0025);
    EXPECT_NEAR(d.ofIndirect, 0, 0.015);
}

// The error against path is noise that falls with the VPL count, not a bias, over vplseeds 0-7: its rms at the
// large count is small (and 5x below the small count's) and its mean at the small count is near 0. Measured: area
// light rms 0.63% with 10 VPLs, 0.023% with 1000, mean +0.35% with 10; lat-long map rms 4.4% with 30 VPLs, 0.12%
// with 3000, mean -0.81% with 30. Tolerances: large-count rms 0.1% and 0.4% (3-4x); small-count mean 1% and 4.5%,
// about 3x its standard error over 8 seeds (0.22% and 1.6%), so that another draw of the same VPLs passes too.
// A 10% intensity error would put the large-count rms at ~10% (fails) and both rms near 10% (fails the 5x). An
// error of 1 / count (an off-by-one in a normalisation), all but invisible at large counts, is -17% with 10 VPLs
// on the room's two-triangle light (tried: fails here, while the direct-light tests pass at -0.05%); the map's
// mean at 30 VPLs is too noisy for such biases (tried: -4.0%).
TEST(VPLConvergence, ErrorFallsWithTheVPLCount) {
    TempFolder dir("vpl_convergence");
    std::string map = dir.file("sky_latlong.exr");
    writeSkyMap(map, true);
    struct Case {
        std::string what, scene;
        int few, many;
        double manyRmsTolerance, fewMeanTolerance;
    } cases[] = {{"area light", roomScene(1, 0), 10, 1000, 0.001, 0.01},
                 {"lat-long map", yardScene(mapLight(map)), 30, 3000, 0.004, 0.045}};
    const int seeds = 8;
    for (const Case& c : cases) {
        PathReference p = pathReference(c.scene, 1, 1024, 32);
        SeedSpread few = spreadOverSeeds(c.what, c.scene, p, c.few, seeds);
        SeedSpread many = spreadOverSeeds(c.what, c.scene, p, c.many, seeds);
        EXPECT_LT(many.rms, c.manyRmsTolerance) << c.what;
        EXPECT_GT(few.rms, 5 * many.rms) << c.what;
        EXPECT_LT(std::abs(few.mean), c.fewMeanTolerance) << c.what;
    }
}

}  // namespace lc::test
