#include <set>

#include "host/cameras/camera.h"
#include "host/samplers/sampler.h"
#include "render_test_util.h"

using namespace lc;

TEST(Camera, PerspectiveCentreRayLooksDownPlusZAndFovMatches) {
    CameraSettings cs;
    cs.xResolution = 200;
    cs.yResolution = 100;
    AnimatedTransform id;
    auto cam = createCamera("perspective", ParameterDictionary({}, {}), id, cs, nullptr, {});
    CameraSample s;
    s.pFilm = Point2(100, 50);
    Ray r = cam->generateRay(s);
    EXPECT_NEAR(r.d.z, 1.f, 1e-5f);
    // Default fov 90 spans the shorter (vertical) axis: the top edge ray is 45 degrees up. Raster y grows down.
    s.pFilm = Point2(100, 0);
    r = cam->generateRay(s);
    EXPECT_NEAR(r.d.y / r.d.z, 1.f, 1e-4f);
    s.pFilm = Point2(200, 50);
    r = cam->generateRay(s);
    EXPECT_NEAR(r.d.x / r.d.z, 2.f, 1e-4f);
}

TEST(Camera, SphericalMapsTheFilmToDirections) {
    CameraSettings cs;
    cs.xResolution = 200;
    cs.yResolution = 100;
    AnimatedTransform id;
    ParsedParameter equirect;
    equirect.type = "string";
    equirect.name = "mapping";
    equirect.strings = {"equirectangular"};
    ParsedParameterVector pv{equirect};
    auto cam = createCamera("spherical", ParameterDictionary(std::move(pv), {}), id, cs, nullptr, {});
    auto dirAt = [&](float x, float y) {
        CameraSample s;
        s.pFilm = Point2(x, y);
        Ray r = cam->generateRay(s);
        EXPECT_NEAR(length(r.d), 1.f, 1e-5f);
        EXPECT_EQ(r.o, Point3(0, 0, 0));
        return r.d;
    };
    // theta = pi v, phi = 2 pi u, then y and z swap: the top row looks along +y, the centre along -x.
    Vec3 top = dirAt(37, 0), centre = dirAt(100, 50), quarter = dirAt(50, 50), threeQ = dirAt(150, 50);
    EXPECT_NEAR(top.y, 1.f, 1e-5f);
    EXPECT_NEAR(centre.x, -1.f, 1e-5f);
    EXPECT_NEAR(quarter.z, 1.f, 1e-5f);  // phi = pi/2: sin(phi) went to z
    EXPECT_NEAR(threeQ.z, -1.f, 1e-5f);
    EXPECT_NEAR(dirAt(100, 100).y, -1.f, 1e-5f);

    // Equal area (the default): the film's centre is the octahedral map's centre, +z, which the swap makes +y.
    CameraSettings sq;
    sq.xResolution = sq.yResolution = 64;
    auto ea = createCamera("spherical", ParameterDictionary({}, {}), id, sq, nullptr, {});
    CameraSample s;
    s.pFilm = Point2(32, 32);
    EXPECT_NEAR(ea->generateRay(s).d.y, 1.f, 1e-5f);
    // Equal-area: a uniform grid of film points gives directions uniform on the sphere (mean ~ 0).
    Vec3 sum(0, 0, 0);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            s.pFilm = Point2(x + 0.5f, y + 0.5f);
            sum += ea->generateRay(s).d;
        }
    EXPECT_NEAR(length(sum) / 4096, 0.f, 1e-3f);
}

TEST(Camera, SphericalCameraRendersTheWholeSphere) {
    // Inside a closed box of emitters whose six faces differ, the equirectangular image's rows see +y at the top
    // and -y at the bottom, and every pixel sees some face.
    std::string scene =
        "Camera \"spherical\" \"string mapping\" \"equirectangular\"\n"
        "Sampler \"independent\" \"integer pixelsamples\" [1]\n"
        "Film \"rgb\" \"integer xresolution\" [32] \"integer yresolution\" [16] \"string filename\" \"s.exr\"\n"
        "PixelFilter \"box\"\n"
        "WorldBegin\n"
        "Material \"interface\"\n";
    // Faces y = +1 (emits 1) and y = -1 (emits 2) facing inward, and the four others (emit 0.5).
    auto face = [](const std::string& p, float L) {
        return "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [" + std::to_string(L) + " " +
               std::to_string(L) + " " + std::to_string(L) + "] \"bool twosided\" true\n" +
               "Shape \"trianglemesh\" \"integer indices\" [0 1 2 0 2 3] \"point3 P\" [" + p + "]\nAttributeEnd\n";
    };
    scene += face("-1 1 -1  1 1 -1  1 1 1  -1 1 1", 1) + face("-1 -1 -1  1 -1 -1  1 -1 1  -1 -1 1", 2) +
             face("-1 -1 -1  -1 1 -1  -1 1 1  -1 -1 1", 0.5f) + face("1 -1 -1  1 1 -1  1 1 1  1 -1 1", 0.5f) +
             face("-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1", 0.5f) + face("-1 -1 1  1 -1 1  1 1 1  -1 1 1", 0.5f);
    Image img = test::renderString(scene);
    for (int x = 0; x < 32; ++x) {
        EXPECT_NEAR(img.at(x, 0, 1), 1.f, 1e-4f) << x;   // top row: +y
        EXPECT_NEAR(img.at(x, 15, 1), 2.f, 1e-4f) << x;  // bottom row: -y
        EXPECT_NEAR(img.at(x, 8, 1), 0.5f, 1e-4f) << x;  // the horizon: the side faces
    }
}

TEST(Camera, ThinLensRaysConvergeOnTheFocalPlane) {
    CameraSettings cs;
    cs.xResolution = cs.yResolution = 64;
    ParsedParameter lr, fd;
    lr.type = fd.type = "float";
    lr.name = "lensradius";
    lr.floats = {0.5f};
    fd.name = "focaldistance";
    fd.floats = {3.f};
    auto cam = createCamera("perspective", ParameterDictionary({lr, fd}, {}), AnimatedTransform{}, cs, nullptr, {});
    CameraSample s;
    s.pFilm = Point2(10, 20);
    Point3 focus;
    for (int i = 0; i < 4; ++i) {
        s.pLens = Point2(0.1f + 0.25f * i, 0.9f - 0.2f * i);
        Ray r = cam->generateRay(s);
        Point3 p = r.at((3.f - r.o.z) / r.d.z);
        if (i == 0) focus = p;
        EXPECT_NEAR(distance(p, focus), 0.f, 1e-4f);
    }
}

TEST(Camera, ShutterMapsSampleTime) {
    CameraSettings cs;
    cs.shutterOpen = 2;
    cs.shutterClose = 4;
    auto cam = createCamera("orthographic", ParameterDictionary({}, {}), AnimatedTransform{}, cs, nullptr, {});
    CameraSample s;
    s.time = 0.25f;
    EXPECT_NEAR(cam->generateRay(s).time, 2.5f, 1e-6f);
}

// A (0,2)-sequence puts exactly one point in each elementary interval of area 1/n (n a power of two).
TEST(Sampler, PaddedSobolIsStratifiedInEveryElementaryInterval) {
    PaddedSobolSampler sampler(64, 5);
    for (int dim = 0; dim < 6; dim += 2) {
        std::vector<Point2> pts;
        for (int i = 0; i < 64; ++i) {
            sampler.startPixelSample({3, 4}, i, dim);
            pts.push_back(sampler.get2D());
        }
        for (int lx = 0; lx <= 6; ++lx) {
            int nx = 1 << lx, ny = 64 / nx;
            std::set<int> cells;
            for (const Point2& p : pts) cells.insert(int(p.x * nx) * ny + int(p.y * ny));
            EXPECT_EQ(cells.size(), 64u) << "dimension " << dim << " intervals " << nx << "x" << ny;
        }
    }
}

TEST(Sampler, StratifiedCoversEveryStratumOnce) {
    StratifiedSampler sampler(4, 4, true, 1);
    std::set<int> cells;
    for (int i = 0; i < 16; ++i) {
        sampler.startPixelSample({1, 2}, i, 0);
        Point2 p = sampler.get2D();
        cells.insert(int(p.x * 4) * 4 + int(p.y * 4));
    }
    EXPECT_EQ(cells.size(), 16u);
}

TEST(Sampler, SamplesDependOnlyOnPixelIndexAndSeed) {
    IndependentSampler a(4, 9), b(4, 9);
    a.startPixelSample({5, 6}, 2, 0);
    b.startPixelSample({0, 0}, 0, 0);
    b.get2D();
    b.startPixelSample({5, 6}, 2, 0);
    EXPECT_EQ(a.get1D(), b.get1D());
    PaddedSobolSampler c(16, 1), d(16, 2);
    c.startPixelSample({5, 6}, 2, 0);
    d.startPixelSample({5, 6}, 2, 0);
    EXPECT_NE(c.get1D(), d.get1D());
}

// Padding must decorrelate dimensions: in each pixel, whether dimension 3 lands in the lower half must not
// predict it for dimension 7. (A Laine-Karras style index shuffle kept the lowest index bit, correlating the
// first stratum of every dimension and stopping the image from converging.)
TEST(Sampler, PaddedSobolDimensionsAreUncorrelatedWithinAPixel) {
    PaddedSobolSampler sampler(64, 11);
    double meanDeviation = 0;
    const int pixels = 200;
    for (int p = 0; p < pixels; ++p) {
        int agree = 0;
        for (int i = 0; i < 64; ++i) {
            sampler.startPixelSample({p, 3 * p}, i, 3);
            float a = sampler.get1D();
            sampler.startPixelSample({p, 3 * p}, i, 7);
            float b = sampler.get1D();
            agree += (a < 0.5f) == (b < 0.5f);
        }
        meanDeviation += std::abs(agree / 64.0 - 0.5);
    }
    meanDeviation /= pixels;
    // Independent halves: |Binomial(64, 1/2)/64 - 1/2| averages about 0.05.
    EXPECT_LT(meanDeviation, 0.1);
}

// The padded Sobol sampler's per-pixel table (power-of-two spp up to 256, the first dimensions) returns what
// the direct computation gives, bit for bit, for every sample in any order of get1D/get2D, pixel changes
// included; and the spp it does not cover (non-powers of two, above 256, indices past spp) still work.
TEST(Sampler, PaddedSobolTableMatchesDirectComputation) {
    for (int spp : {2, 16, 64, 256, 24, 512}) {
        SCOPED_TRACE(spp);
        PaddedSobolSampler tabled(spp, 3), direct(spp, 3);
        for (int pixel = 0; pixel < 3; ++pixel)
            for (int index : {0, 1, spp / 2, spp - 1, spp + 5}) {
                tabled.startPixelSample({pixel, 7}, index, 0);
                for (int dim = 0; dim < 48;) {
                    direct.startPixelSample({pixel, 7}, index, 0);
                    Point2 want = direct.computed2D(dim);
                    if ((dim + index) % 3 == 0) {  // mixed 1D and 2D requests, as paths make them
                        EXPECT_EQ(tabled.get1D(), want.x) << "dim " << dim << " index " << index;
                        dim += 1;
                    } else {
                        Point2 got = tabled.get2D();
                        EXPECT_EQ(got.x, want.x) << "dim " << dim << " index " << index;
                        EXPECT_EQ(got.y, want.y) << "dim " << dim << " index " << index;
                        dim += 2;
                    }
                }
            }
    }
}
