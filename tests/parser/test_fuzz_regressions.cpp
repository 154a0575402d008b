// Replays the inputs the libFuzzer targets crashed on (fuzz/regressions/) and the seed corpus through the
// same harness code (fuzz/parse_harness.cpp, fuzz/scene_harness.cpp), so the gcc suite guards every fix.
// Each input must end in a SceneError or load fine; a HarnessInvariantError or any other exception fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/parse_harness.h"
#include "fuzz/ply_harness.h"
#include "fuzz/scene_harness.h"
#include "host/parser/params.h"

using namespace lc;

namespace {

std::vector<std::string> filesIn(const std::string& folder) {
    std::vector<std::string> files;
    std::filesystem::path dir = std::filesystem::path(LC_SOURCE_DIR) / "fuzz" / folder;
    if (std::filesystem::is_directory(dir))
        for (const auto& e : std::filesystem::directory_iterator(dir))
            if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string testName(const testing::TestParamInfo<std::string>& info) {
    std::string n = std::filesystem::path(info.param).stem().string();
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
}

}  // namespace

class ParserRegression : public testing::TestWithParam<std::string> {};
class SceneRegression : public testing::TestWithParam<std::string> {};
class ParserCorpus : public testing::TestWithParam<std::string> {};

TEST_P(ParserRegression, EndsInSceneErrorOrParses) {
    HarnessResult r;
    EXPECT_NO_THROW(r = exerciseParser(readFile(GetParam())));
    EXPECT_FALSE(r.skipped);
}

TEST_P(SceneRegression, EndsInSceneErrorOrLoads) {
    HarnessResult r;
    EXPECT_NO_THROW(r = exerciseSceneLoader(readFile(GetParam())));
    EXPECT_FALSE(r.skipped);
}

// The seeds go through both harnesses too: the parser harness's invariants hold on real scenes.
TEST_P(ParserCorpus, SeedsParseThroughBothHarnesses) {
    std::string text = readFile(GetParam());
    EXPECT_NO_THROW(exerciseParser(text));
    EXPECT_NO_THROW(exerciseSceneLoader(text));
}

// The PLY reader's seeds and regression inputs (fuzz/corpus/ply/, fuzz/regressions/ply/): each ends in a
// SceneError naming the file or in a mesh TriangleMesh::create accepts (the harness checks both).
class PlyInput : public testing::TestWithParam<std::string> {};

TEST_P(PlyInput, EndsInSceneErrorOrAValidMesh) {
    HarnessResult r;
    EXPECT_NO_THROW(r = exercisePlyReader(readFile(GetParam())));
    EXPECT_TRUE(r.sceneError || r.triangles > 0) << r.message;
}

std::vector<std::string> plyInputs() {
    std::vector<std::string> files;
    for (const char* folder : {"corpus/ply", "regressions/ply"})
        for (const std::string& f : filesIn(folder))
            if (std::filesystem::path(f).extension() == ".ply") files.push_back(f);
    return files;
}

INSTANTIATE_TEST_SUITE_P(Fuzz, ParserRegression, testing::ValuesIn(filesIn("regressions/parser")), testName);
INSTANTIATE_TEST_SUITE_P(Fuzz, SceneRegression, testing::ValuesIn(filesIn("regressions/scene")), testName);
INSTANTIATE_TEST_SUITE_P(Fuzz, ParserCorpus, testing::ValuesIn(filesIn("corpus")), testName);
INSTANTIATE_TEST_SUITE_P(Fuzz, PlyInput, testing::ValuesIn(plyInputs()), testName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SceneRegression);

// The seeds are what their names say: the well-formed ones load, the malformed one fails with its reason.
TEST(PlyHarness, SeedsLoadOrFailAsIntended) {
    for (const std::string& f : plyInputs()) {
        if (f.find("regressions") != std::string::npos) continue;
        HarnessResult r = exercisePlyReader(readFile(f));
        if (f.find("bad-faces") != std::string::npos) {
            EXPECT_TRUE(r.sceneError) << f;
            EXPECT_NE(r.message.find("face 1 has 5 vertices"), std::string::npos) << r.message;
        } else {
            EXPECT_FALSE(r.sceneError) << f << ": " << r.message;
            EXPECT_GT(r.triangles, 0) << f;
        }
    }
    EXPECT_GE(plyInputs().size(), 7u);
    HarnessResult r = exercisePlyReader("ply\nformat ascii 1.0\nend_header\n");
    EXPECT_TRUE(r.sceneError);
    EXPECT_NE(r.message.find("fuzz.pbrt:1:1: plymesh \"fuzz.ply\": no \"vertex\" element"), std::string::npos)
        << r.message;
}

// What each fixed finding must now do, beyond "no crash".
TEST(FuzzFindings, ToStringQuotesParameterNames) {
    // fuzz/regressions/parser/tostring-quote-in-name.pbrt: a name holding '"' printed unescaped.
    HarnessResult r = exerciseParser("LightSource \"\" \"spectrum \\\"\" \"stdillum-A\"");
    EXPECT_FALSE(r.sceneError) << r.message;
    EXPECT_EQ(r.directives, 1);
}

TEST(FuzzFindings, BlackbodyScaleMustNotBeNegative) {
    // fuzz/regressions/parser/blackbody-negative-scale.pbrt: [temperature scale] with scale -1 gave a negative
    // emission although params.h promises colors >= 0.
    HarnessResult r = exerciseParser("Shape \"x\" \"blackbody b\" [ 5500 -1 ]");
    EXPECT_FALSE(r.sceneError) << r.message;  // the lookups fail; the parse itself is fine
    ParsedParameter p;
    p.type = "blackbody";
    p.name = "L";
    p.floats = {5500, -1};
    ParameterDictionary d({p}, {});
    try {
        d.getOneRGB("L", SpectrumType::Illuminant);
        ADD_FAILURE() << "a negative blackbody scale was accepted";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("scale"), std::string::npos) << e.what();
    }
    p.floats = {5500, 2};
    d = ParameterDictionary({p}, {});
    RGB c = d.getOneRGB("L", RGB(), SpectrumType::Illuminant);
    EXPECT_NEAR(c.luminance(), 2.f, 0.05f);  // unit luminance times the scale
}

TEST(FuzzFindings, SpectrumThatOverflowsIsASceneError) {
    // fuzz/regressions/parser/spectrum-overflows-to-inf.pbrt: finite values near FLT_MAX integrate to inf.
    ParsedParameter p;
    p.type = "spectrum";
    p.name = "L";
    p.floats = {300, 3e38f, 800, 3e38f};
    ParameterDictionary d({p}, {});
    EXPECT_THROW(d.getOneRGB("L", SpectrumType::Illuminant), SceneError);
    p.floats = {300, 3.f, 800, 3.f};
    d = ParameterDictionary({p}, {});
    RGB c = d.getOneRGB("L", RGB(), SpectrumType::Illuminant);
    EXPECT_TRUE(c.isFinite());
    EXPECT_GT(c.luminance(), 0.f);
}

// The file guard the fuzz targets rely on: Include/Import and .spd names fail like missing files.
TEST(FuzzHarness, FileReadsAreRefused) {
    HarnessResult inc = exerciseParser("Include \"" LC_SOURCE_DIR "/scenes/cornell-box/scene-v4.pbrt\"");
    ASSERT_TRUE(inc.sceneError);
    EXPECT_NE(inc.message.find("cannot open scene file"), std::string::npos) << inc.message;
    HarnessResult spd = exerciseParser("WorldBegin Material \"conductor\" \"spectrum eta\" \"" LC_SOURCE_DIR
                                       "/scenes/killeroos/spds/Au.eta.spd\"");
    ASSERT_TRUE(spd.sceneError);
    EXPECT_NE(spd.message.find("cannot open spectrum file"), std::string::npos) << spd.message;
    HarnessResult img = exerciseSceneLoader(
        "WorldBegin Texture \"t\" \"spectrum\" \"imagemap\" \"string filename\" "
        "\"" LC_SOURCE_DIR "/scenes/killeroos/textures/lines.png\"");
    EXPECT_TRUE(img.skipped);
}

// The harness's checks are live: it throws HarnessInvariantError, not SceneError, when a promise breaks,
// and a plain scene loads.
TEST(FuzzHarness, GoodSceneLoadsAndBadInputIsASceneError) {
    HarnessResult ok = exerciseSceneLoader(readFile(LC_SOURCE_DIR "/fuzz/corpus/hand-minimal-scene.pbrt"));
    EXPECT_FALSE(ok.sceneError) << ok.message;
    EXPECT_FALSE(ok.skipped);
    HarnessResult bad = exerciseParser("Shape \"sphere\" \"float radius\" [ 1 \"two\" ]");
    EXPECT_TRUE(bad.sceneError);
    EXPECT_NE(bad.message.find("<fuzz>:1:"), std::string::npos) << bad.message;
}
