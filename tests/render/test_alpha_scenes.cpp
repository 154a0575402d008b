// Shape "alpha" in scene files: parameter errors, holes that leave an image exactly as without the shape, and
// emitters whose holes do not emit, in the path tracer and the VPL integrators alike.
#include "render_test_util.h"

using namespace lc;
using test::loadError;

namespace {

const char* kView =
    "LookAt 0 -4 1.5  0 0 0  0 0 1\n"
    "Camera \"perspective\" \"float fov\" [50]\n"
    "Sampler \"independent\" \"integer pixelsamples\" [16]\n"
    "Film \"rgb\" \"integer xresolution\" [24] \"integer yresolution\" [24] \"string filename\" "
    "\"a.exr\"\n"
    "PixelFilter \"box\"\n";

std::string square(float half, float z, const std::string& extra = "") {
    std::string h = std::to_string(half), zs = std::to_string(z);
    return "Shape \"trianglemesh\" \"point3 P\" [-" + h + " -" + h + " " + zs + "  " + h + " -" + h + " " + zs +
           "  " + h + " " + h + " " + zs + "  -" + h + " " + h + " " + zs +
           "] \"integer indices\" [0 1 2 0 2 3] \"point2 uv\" [0 0 1 0 1 1 0 1] " + extra + "\n";
}

// A floor lit by a two-sided square light above it; `between` goes between the two, in view of the camera.
std::string litFloor(const std::string& integrator, const std::string& between,
                     const std::string& lightExtra = "") {
    return "Integrator " + integrator + "\n" + kView +
           "WorldBegin\n"
           "Texture \"holes\" \"float\" \"checkerboard\" \"float uscale\" [4] \"float vscale\" [4] "
           "\"float tex1\" [1] \"float tex2\" [0]\n"
           "AttributeBegin\n"
           "AreaLightSource \"diffuse\" \"rgb L\" [3 3 3] \"bool twosided\" true\n" +
           square(1, 3, lightExtra) +
           "AttributeEnd\n"
           "Material \"diffuse\" \"rgb reflectance\" [0.5 0.5 0.5]\n" +
           square(4, 0) + between;
}

bool sameImage(const Image& a, const Image& b) { return a.width == b.width && a.pixels == b.pixels; }

// The general path tracer throughout: a scene without alpha would otherwise take the diffuse fast path, whose
// images equal the general path's to rounding, not bit for bit as these comparisons need.
const char* kPath = "\"path\" \"integer maxdepth\" [3] \"bool diffusefastpath\" false";
const char* kVpl = "\"vpl\" \"integer vpls\" [400] \"integer maxdepth\" [2]";

}  // namespace

TEST(AlphaScenes, NegativeAlphaIsAnErrorAtItsLine) {
    SceneError e = loadError(litFloor(kPath, square(1, 1.5f, "\n  \"float alpha\" [-0.5]")));
    EXPECT_NE(e.message().find("alpha"), std::string::npos) << e.message();
    EXPECT_EQ(e.location().line, 16);  // the parameter's own line, below its Shape (line 15)
}

TEST(AlphaScenes, AlphaTextureMustExistAndBeAFloatTexture) {
    SceneError unknown = loadError(litFloor(kPath, square(1, 1.5f, "\"texture alpha\" \"nosuch\"")));
    EXPECT_NE(unknown.message().find("nosuch"), std::string::npos) << unknown.message();
    SceneError rgb = loadError(litFloor(kPath, "Texture \"c\" \"spectrum\" \"constant\" \"rgb value\" [1 1 1]\n" +
                                                   square(1, 1.5f, "\"texture alpha\" \"c\"")));
    EXPECT_NE(rgb.message().find("float texture"), std::string::npos) << rgb.message();
}

TEST(AlphaScenes, ZeroAlphaShapeLeavesTheImageAsWithoutIt) {
    // The occluder hides part of the floor from the camera and the light; with alpha 0 every ray passes it, and
    // the image is bit for bit the one without it (the same rays, the same samples).
    for (const char* integrator : {kPath, kVpl}) {
        Image without = test::renderString(litFloor(integrator, ""));
        Image holes = test::renderString(litFloor(integrator, square(1, 1.5f, "\"float alpha\" [0]")));
        Image solid = test::renderString(litFloor(integrator, square(1, 1.5f)));
        EXPECT_TRUE(sameImage(without, holes)) << integrator;
        EXPECT_FALSE(sameImage(without, solid)) << integrator;  // the occluder matters
        Image alphaOne = test::renderString(litFloor(integrator, square(1, 1.5f, "\"float alpha\" [1]")));
        EXPECT_TRUE(sameImage(solid, alphaOne)) << integrator;
    }
}

TEST(AlphaScenes, HolesOfAnEmitterDoNotEmit) {
    // A checkerboard mask takes half of the light's area: the floor gets about half the direct light.
    for (const char* integrator :
         {"\"path\" \"integer maxdepth\" [1]", "\"vpl\" \"integer vpls\" [4000] \"integer maxdepth\" [1]",
          "\"lightcuts\" \"integer vpls\" [4000] \"integer maxdepth\" [1]"}) {
        RGB full = test::meanRGB(test::renderString(litFloor(integrator, "")));
        RGB half = test::meanRGB(test::renderString(litFloor(integrator, "", "\"texture alpha\" \"holes\"")));
        ASSERT_GT(full.g, 0.f);
        EXPECT_NEAR(half.g / full.g, 0.5f, 0.04f) << integrator;  // measured: 0.492, 0.497, 0.499
    }
}
