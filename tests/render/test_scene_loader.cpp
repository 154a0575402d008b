// Scene-level errors: locations, unknown names and unused parameters reach the user as SceneErrors.
#include <fstream>

#include "host/integrators/integrator.h"
#include "render_test_util.h"

using namespace lc;

static const char* kHeader = "Film \"rgb\" \"integer xresolution\" [8] \"integer yresolution\" [8]\n"
                             "Camera \"perspective\"\nWorldBegin\n";

using test::loadError;

TEST(SceneLoader, UnknownIntegratorListsAvailableOnesAndHintsAtFlag) {
    auto scene = loadSceneFromString("Integrator \"bdpt\"\n" + std::string(kHeader), SceneOverrides{});
    try {
        createIntegrator(scene->integrator, *scene);
        FAIL() << "bdpt should not exist";
    } catch (const SceneError& e) {
        std::string m = e.message();
        EXPECT_NE(m.find("bdpt"), std::string::npos);
        EXPECT_NE(m.find("path"), std::string::npos);
        EXPECT_NE(m.find("volpath"), std::string::npos);
        EXPECT_NE(m.find("--integrator"), std::string::npos);
        EXPECT_EQ(e.location().line, 1);
    }
}

TEST(SceneLoader, MisspelledIntegratorParameterIsAnError) {
    auto scene = loadSceneFromString("Integrator \"path\" \"integer maxdepht\" [3]\n" + std::string(kHeader),
                                     SceneOverrides{});
    try {
        createIntegrator(scene->integrator, *scene);
        FAIL() << "unused parameter must be reported";
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("maxdepht"), std::string::npos);
        EXPECT_EQ(e.location().line, 1);
    }
}

TEST(SceneLoader, MisspelledMaterialParameterNamesLine) {
    SceneError e = loadError(std::string(kHeader) + "Material \"diffuse\"\n  \"rgb reflectanse\" [0.5 0.5 0.5]\n");
    EXPECT_NE(e.message().find("reflectanse"), std::string::npos);
    EXPECT_EQ(e.location().line, 5);
}

TEST(SceneLoader, ShapeBeforeWorldBeginIsAnError) {
    SceneError e = loadError("Shape \"sphere\"\nWorldBegin\n");
    EXPECT_NE(e.message().find("WorldBegin"), std::string::npos);
    EXPECT_EQ(e.location().line, 1);
}

TEST(SceneLoader, UnknownNamedMaterialAndMedium) {
    EXPECT_NE(loadError(std::string(kHeader) + "NamedMaterial \"nope\"\n").message().find("nope"),
              std::string::npos);
    SceneError e = loadError(std::string(kHeader) + "MediumInterface \"fog\" \"\"\nShape \"sphere\"\n");
    EXPECT_NE(e.message().find("fog"), std::string::npos);
}

TEST(SceneLoader, UnbalancedAttributeEndIsAnError) {
    SceneError e = loadError(std::string(kHeader) + "AttributeEnd\n");
    EXPECT_EQ(e.location().line, 4);
}

TEST(SceneLoader, NegativeRgbIsAnError) {
    SceneError e = loadError(std::string(kHeader) + "LightSource \"point\" \"rgb I\" [1 -1 1]\n");
    EXPECT_EQ(e.location().line, 4);
}

TEST(SceneLoader, NanInVertexPositionsIsAnError) {
    SceneError e = loadError(std::string(kHeader) +
                             "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 nan 1 0] \"integer indices\" [0 1 2]\n");
    EXPECT_EQ(e.location().line, 4);
}

TEST(SceneLoader, AttributeDefaultsApplyAndAreNotReportedUnused) {
    auto scene = loadSceneFromString(std::string(kHeader) +
                                         "Attribute \"shape\" \"float radius\" [2]\nShape \"sphere\"\n"
                                         "Shape \"disk\"\n",
                                     SceneOverrides{});
    Bounds3 b = scene->geometry.bounds();
    EXPECT_NEAR(b.pMax.x, 2.f, 1e-3f);
}

TEST(SceneLoader, OverridesReplaceFilmAndSampler) {
    SceneOverrides ov;
    ov.xResolution = 20;
    ov.yResolution = 10;
    ov.spp = 3;
    ov.outfile = "x.png";
    ov.cropWindow = std::array<float, 4>{0.5f, 1.f, 0.f, 0.5f};
    auto scene = loadSceneFromString("Sampler \"independent\" \"integer pixelsamples\" [99]\n" +
                                         std::string(kHeader),
                                     ov);
    EXPECT_EQ(scene->film->settings().xResolution, 20);
    EXPECT_EQ(scene->film->bounds().width(), 10);
    EXPECT_EQ(scene->film->bounds().height(), 5);
    EXPECT_EQ(scene->sampler->samplesPerPixel(), 3);
    EXPECT_EQ(scene->film->settings().filename, "x.png");
}

TEST(SceneLoader, IntegratorSpecParsesLikeADirective) {
    SceneEntity e = parseIntegratorSpec("path \"integer maxdepth\" [7]");
    EXPECT_EQ(e.name, "path");
    EXPECT_EQ(e.params.getOneInt("maxdepth", 0), 7);
    EXPECT_EQ(parseIntegratorSpec("volpath").name, "volpath");
    EXPECT_THROW(parseIntegratorSpec("path \"integer maxdepth\" [x]"), SceneError);
    EXPECT_THROW(parseIntegratorSpec("path WorldBegin"), SceneError);
}

// --integrator replaces the file's Integrator directive whole: a note at that directive names the parameters it
// drops; a directive without parameters gets none.
TEST(SceneLoader, IntegratorOverrideNamesTheParametersItDrops) {
    SceneOverrides ov;
    ov.integrator = parseIntegratorSpec("path");
    setWarningsQuiet(false);
    auto load = [&](const std::string& directive) {
        testing::internal::CaptureStderr();
        auto scene = loadSceneFromString(directive + kHeader, ov);
        EXPECT_EQ(scene->integrator.name, "path");
        EXPECT_FALSE(scene->integrator.params.parameters().size());
        return testing::internal::GetCapturedStderr();
    };
    std::string note = load("Integrator \"path\"\n  \"integer maxdepth\" [65] \"bool regularize\" true\n");
    EXPECT_NE(note.find("<string>:1:"), std::string::npos) << note;
    EXPECT_NE(note.find("\"maxdepth\", \"regularize\""), std::string::npos) << note;
    EXPECT_NE(note.find("--integrator path"), std::string::npos) << note;
    EXPECT_EQ(load("Integrator \"volpath\"\n"), "");
}

TEST(SceneLoader, IncludedFileErrorsNameTheIncludedFile) {
    std::string dir = ::testing::TempDir();
    {
        std::ofstream(dir + "/lc_inc_main.pbrt") << kHeader << "Include \"lc_inc_part.pbrt\"\n";
        std::ofstream(dir + "/lc_inc_part.pbrt") << "\n\nShape \"cylindre\"\n";
    }
    try {
        loadScene(dir + "/lc_inc_main.pbrt", SceneOverrides{});
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(e.location().file.find("lc_inc_part.pbrt"), std::string::npos);
        EXPECT_EQ(e.location().line, 3);
        EXPECT_NE(e.message().find("cylindre"), std::string::npos);
    }
}
