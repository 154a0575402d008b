// The path tracer's diffuse fast path (host/integrators/path/diffuse_fast_path.h) against its general path: which
// scenes take it, and that both give the same image, sample for sample, to float rounding.
#include "render_test_util.h"

using namespace lc;

namespace {

struct Render {
    Image image;
    Stats stats;
};

Render render(const std::string& sceneText, int res, int spp, const std::string& baseDir = ".") {
    SceneOverrides ov;
    ov.xResolution = ov.yResolution = res;
    ov.spp = spp;
    std::unique_ptr<Scene> scene = loadSceneFromString(sceneText, ov, baseDir);
    RenderOptions opt;
    opt.quiet = true;
    opt.nThreads = 2;
    RenderResult r = renderScene(*scene, opt);
    return {r.image, r.stats};
}

// The bundled Cornell box (path, maxdepth 65) with another sampler and extra path parameters.
std::string cornellBox(const std::string& sampler, const std::string& pathParams) {
    std::string scene = test::cornellBoxWithSampler(sampler);
    size_t at = scene.find("Integrator \"path\"");
    EXPECT_NE(at, std::string::npos);
    scene.replace(at, 17, "Integrator \"path\" " + pathParams);
    return scene;
}

// The two paths take the same samples through the same formulas: all but 1% of the pixels agree to 1e-5 relative
// (float rounding that happens to flip a Russian-roulette or hemisphere test changes a whole path; none did at
// these sizes when this was written), and so do the means.
void expectSameImage(const Image& fast, const Image& general) {
    ASSERT_EQ(fast.width, general.width);
    ASSERT_EQ(fast.height, general.height);
    int pixels = fast.width * fast.height, differing = 0;
    for (int y = 0; y < fast.height; ++y)
        for (int x = 0; x < fast.width; ++x) {
            bool same = true;
            for (int c = 0; c < 3; ++c) {
                float a = fast.at(x, y, c), b = general.at(x, y, c);
                same &= std::abs(a - b) <= 1e-5f * std::max(1.f, std::abs(b));
            }
            differing += !same;
        }
    EXPECT_LE(differing, pixels / 100) << differing << " of " << pixels << " pixels differ";
    RGB mf = test::meanRGB(fast), mg = test::meanRGB(general);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mf[c], mg[c], 1e-3f * mg[c] + 1e-6f) << "channel " << c;
    EXPECT_TRUE(test::allFinite(fast));
}

}  // namespace

TEST(DiffuseFastPath, CornellBoxMatchesTheGeneralPathWithEitherSampler) {
    for (const char* sampler : {"sobol", "independent"}) {
        SCOPED_TRACE(sampler);
        Render fast = render(cornellBox(sampler, ""), 32, 16, "scenes/cornell-box");
        Render general =
            render(cornellBox(sampler, "\"bool diffusefastpath\" false"), 32, 16, "scenes/cornell-box");
        EXPECT_EQ(fast.stats.number("diffuse_fast_path"), 1);
        EXPECT_EQ(general.stats.number("diffuse_fast_path"), 0);
        // Not only the same image: the same number of path vertices and light samples.
        EXPECT_EQ(fast.stats.number("path_vertices"), general.stats.number("path_vertices"));
        EXPECT_EQ(fast.stats.number("light_samples"), general.stats.number("light_samples"));
        expectSameImage(fast.image, general.image);
    }
}

// What the fast path treats without its tables: point, spot and infinite lights (through Light::sampleLi and
// Le), a two-sided emitter, smooth (per-vertex) normals, a mesh without N, reversed orientation, maxdepth and
// the uniform light sampler.
TEST(DiffuseFastPath, GeneralLightsAndSmoothMeshesMatchTheGeneralPath) {
    const std::string scene = R"(
LookAt 0 1.2 4  0 0.6 0  0 1 0
Camera "perspective" "float fov" [45]
Sampler "independent"
Integrator "path" "integer maxdepth" [6] "string lightsampler" "%LS%" %FAST%
WorldBegin
LightSource "infinite" "rgb L" [0.2 0.3 0.4]
LightSource "point" "point3 from" [1 2 1] "rgb I" [2 2 2]
LightSource "spot" "point3 from" [-1 2 1] "point3 to" [0 0 0] "float coneangle" [40] "rgb I" [3 2 1]
Material "diffuse" "rgb reflectance" [0.6 0.6 0.6]
Shape "trianglemesh" "point3 P" [-2 0 -2  2 0 -2  2 0 2  -2 0 2] "integer indices" [0 1 2 0 2 3]
AttributeBegin
  Material "diffuse" "rgb reflectance" [0.7 0.3 0.2]
  ReverseOrientation
  Shape "trianglemesh" "point3 P" [-1 0 -1  0 1.5 -1  1 0 -1  0 0.7 0]
      "normal N" [-1 0 0.3  0 1 0.3  1 0 0.3  0 0.2 1]
      "integer indices" [0 1 3  1 2 3]
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 3] "bool twosided" true
  Material "diffuse" "rgb reflectance" [0.2 0.2 0.2]
  Shape "trianglemesh" "point3 P" [-0.4 1.8 -0.2  0.4 1.8 -0.2  0.4 1.9 0.4  -0.4 1.9 0.4]
      "integer indices" [0 1 2 0 2 3]
AttributeEnd
)";
    auto with = [&](const std::string& ls, bool fast) {
        std::string s = scene;
        s.replace(s.find("%LS%"), 4, ls);
        s.replace(s.find("%FAST%"), 6, fast ? "" : "\"bool diffusefastpath\" false");
        return s;
    };
    for (const char* ls : {"power", "uniform"}) {
        SCOPED_TRACE(ls);
        Render fast = render(with(ls, true), 24, 16), general = render(with(ls, false), 24, 16);
        EXPECT_EQ(fast.stats.number("diffuse_fast_path"), 1);
        EXPECT_EQ(fast.stats.number("path_vertices"), general.stats.number("path_vertices"));
        expectSameImage(fast.image, general.image);
        EXPECT_GT(test::meanRGB(fast.image).g, 0.01f);  // lit: the comparison is not of two black images
    }
}

// Every feature the fast path leaves to the general path sends the whole scene there, and --stats says why.
TEST(DiffuseFastPath, ScenesItDoesNotHandleTakeTheGeneralPath) {
    const std::string camera =
        "Camera \"perspective\"\nSampler \"independent\"\nIntegrator \"%I%\"\nWorldBegin\n"
        "LightSource \"point\" \"point3 from\" [0 0 -1] \"rgb I\" [1 1 1]\n";
    const std::string quad =
        "Shape \"trianglemesh\" \"point3 P\" [-1 -1 2  1 -1 2  1 1 2  -1 1 2] "
        "\"integer indices\" [0 1 2 0 2 3]";
    struct Case {
        const char* integrator;
        std::string world;
        const char* why;
    } cases[] = {
        {"path", "Material \"conductor\"\n" + quad, "materials other than diffuse"},
        {"path",
         "Texture \"c\" \"spectrum\" \"checkerboard\"\nMaterial \"diffuse\" \"texture reflectance\" \"c\"\n" +
             quad,
         "materials other than diffuse"},
        {"path", "Material \"diffuse\"\n" + quad.substr(0, quad.size()) + " \"float alpha\" [0.5]", "alpha masks"},
        {"path", "Material \"diffuse\"\nTranslate 0 0 3\nShape \"sphere\"", "shapes other than triangle meshes"},
        {"path", "Material \"diffuse\"\nObjectBegin \"q\"\n" + quad + "\nObjectEnd\nObjectInstance \"q\"",
         "object instances or motion blur"},
        {"volpath",
         "MakeNamedMedium \"fog\" \"string type\" \"homogeneous\"\nMediumInterface \"fog\" \"\"\n"
         "Material \"diffuse\"\n" +
             quad,
         "participating media"},
    };
    for (const Case& c : cases) {
        std::string text = camera + c.world + "\n";
        text.replace(text.find("%I%"), 3, c.integrator);
        SCOPED_TRACE(text);
        SceneOverrides ov;
        ov.xResolution = ov.yResolution = 4;
        ov.spp = 1;
        std::unique_ptr<Scene> scene = loadSceneFromString(text, ov);
        RenderOptions opt;
        opt.quiet = true;
        opt.nThreads = 1;
        RenderResult r = renderScene(*scene, opt);
        EXPECT_EQ(r.stats.number("diffuse_fast_path"), 0);
        EXPECT_NE(r.stats.toJson().find(c.why), std::string::npos) << r.stats.toJson();
    }
}
