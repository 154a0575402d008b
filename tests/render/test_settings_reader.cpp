// The bundled host's reading of the many-light settings (SettingsReader in
// host/integrators/many_lights/host_adapter.h): defaults, every parameter read, errors at the parameter's line.
#include <gtest/gtest.h>

#include "host/core/error.h"
#include "host/integrators/many_lights/host_adapter.h"
#include "integrator/lightcut.h"
#include "integrator/vpl_generator.h"

using namespace lc;

namespace {

ParsedParameter param(const std::string& type, const std::string& name, int line) {
    ParsedParameter p;
    p.type = type;
    p.name = name;
    p.loc = FileLoc{"scene.pbrt", line, 7};
    return p;
}
ParsedParameter stringParam(const std::string& name, const std::string& v, int line) {
    ParsedParameter p = param("string", name, line);
    p.strings = {v};
    return p;
}
ParsedParameter intParam(const std::string& name, int v, int line) {
    ParsedParameter p = param("integer", name, line);
    p.ints = {v};
    return p;
}
ParsedParameter boolParam(const std::string& name, bool v, int line) {
    ParsedParameter p = param("bool", name, line);
    p.bools = {uint8_t(v)};
    return p;
}
ParsedParameter floatParam(const std::string& name, float v, int line) {
    ParsedParameter p = param("float", name, line);
    p.floats = {v};
    return p;
}

const FileLoc kLoc{"scene.pbrt", 2, 1};

// The error's line, or 0 when the parameters are accepted.
int errorLine(ParsedParameterVector params, std::string* message = nullptr) {
    ParameterDictionary dict(std::move(params), kLoc);
    try {
        readSettings<LightcutSettings>(dict);
    } catch (const SceneError& e) {
        if (message) *message = e.message();
        return e.location().line;
    }
    return 0;
}

}  // namespace

TEST(LightcutSettings, Defaults) {
    ParameterDictionary empty({}, kLoc);
    LightcutSettings s = readSettings<LightcutSettings>(empty);
    EXPECT_EQ(s.maxError, 0.02f);
    EXPECT_EQ(s.maxCutSize, 1000);
    EXPECT_EQ(s.minError, 1e-4f);
    EXPECT_EQ(s.builder, TreeBuilder::BottomUp);
    EXPECT_EQ(s.representatives, RepresentativeChoice::Central);
    EXPECT_FALSE(s.treeSeed.has_value());
    EXPECT_EQ(s.adaptiveShadow, 0.f);
    EXPECT_TRUE(s.occlusionCulling);
    EXPECT_EQ(s.penumbraScale, 0.25f);
    EXPECT_EQ(s.estimateLevels, 1);
}

TEST(LightcutSettings, ReadsEveryParameter) {
    ParameterDictionary dict({floatParam("maxerror", 0.01f, 3), intParam("maxcutsize", 50, 4),
                              floatParam("minerror", 0.f, 5), stringParam("treebuilder", "topdown", 6),
                              stringParam("representative", "random", 7), intParam("treeseed", 9, 8),
                              floatParam("adaptiveshadow", 0.25f, 9), boolParam("occlusionculling", false, 10),
                              floatParam("penumbrascale", 1.f, 11), intParam("estimatelevels", 2, 12)},
                             kLoc);
    LightcutSettings s = readSettings<LightcutSettings>(dict);
    EXPECT_EQ(s.maxError, 0.01f);
    EXPECT_EQ(s.maxCutSize, 50);
    EXPECT_EQ(s.minError, 0.f);
    EXPECT_EQ(s.builder, TreeBuilder::TopDown);
    EXPECT_EQ(s.representatives, RepresentativeChoice::Random);
    EXPECT_EQ(s.treeSeed, 9);
    EXPECT_EQ(s.treeSeedOr(4), 9u);
    EXPECT_EQ(s.adaptiveShadow, 0.25f);
    EXPECT_FALSE(s.occlusionCulling);
    EXPECT_EQ(s.penumbraScale, 1.f);
    EXPECT_EQ(s.estimateLevels, 2);
    EXPECT_EQ(settingsText(s),
              "maxerror 0.01 maxcutsize 50 minerror 0 treebuilder topdown representative random treeseed 9 "
              "adaptiveshadow 0.25 occlusionculling false penumbrascale 1 estimatelevels 2");
}

TEST(LightcutSettings, BadValuesFailAtTheirLine) {
    std::string msg;
    EXPECT_EQ(errorLine({stringParam("representative", "median", 5)}, &msg), 5);
    EXPECT_NE(msg.find("central, random"), std::string::npos) << msg;
    EXPECT_EQ(errorLine({stringParam("treebuilder", "sah", 6)}), 6);
    EXPECT_EQ(errorLine({floatParam("maxerror", 0.f, 7)}), 7);
    EXPECT_EQ(errorLine({intParam("maxcutsize", 0, 8)}), 8);
    EXPECT_EQ(errorLine({floatParam("minerror", -1.f, 9)}), 9);
    EXPECT_EQ(errorLine({floatParam("adaptiveshadow", 1.f, 10)}), 10);
    EXPECT_EQ(errorLine({floatParam("penumbrascale", 0.f, 12)}), 12);
    EXPECT_EQ(errorLine({floatParam("penumbrascale", 1.5f, 13)}), 13);
    EXPECT_EQ(errorLine({intParam("estimatelevels", 0, 14)}), 14);
    EXPECT_EQ(errorLine({intParam("estimatelevels", 3, 15)}, &msg), 15);
    EXPECT_NE(msg.find("1 or 2"), std::string::npos) << msg;
    EXPECT_EQ(errorLine({stringParam("representative", "random", 3), intParam("treeseed", -2, 11)}), 11);
}

// treeseed only draws random representatives: with the default central ones it would silently do nothing.
TEST(LightcutSettings, TreeSeedNeedsRandomRepresentatives) {
    std::string msg;
    EXPECT_EQ(errorLine({intParam("treeseed", 3, 4)}, &msg), 4);
    EXPECT_NE(msg.find("representative"), std::string::npos) << msg;
    EXPECT_EQ(errorLine({intParam("treeseed", 3, 4), stringParam("representative", "random", 5)}), 0);
}

TEST(VPLSettings, DefaultsAndEveryParameter) {
    VPLSettings d = readSettings<VPLSettings>(ParameterDictionary({}, kLoc));
    EXPECT_EQ(d.vplCount, 10000);
    EXPECT_EQ(d.maxDepth, 5);
    EXPECT_EQ(d.minDistance, 0.01f);
    EXPECT_EQ(d.seed, 0);
    EXPECT_EQ(d.timeInstants, 0);
    ParsedParameterVector params = {intParam("vpls", 500, 3), intParam("maxdepth", 1, 4),
                                    floatParam("mindist", 0.f, 5), intParam("vplseed", 7, 6),
                                    intParam("timeinstants", 8, 7)};
    VPLSettings s = readSettings<VPLSettings>(ParameterDictionary(params, kLoc));
    EXPECT_EQ(settingsText(s), "vpls 500 maxdepth 1 mindist 0 vplseed 7 timeinstants 8 gatherscope sample");
}

TEST(VPLSettings, BadValuesFailAtTheirLine) {
    auto line = [](ParsedParameterVector params) {
        try {
            readSettings<VPLSettings>(ParameterDictionary(std::move(params), kLoc));
        } catch (const SceneError& e) {
            return e.location().line;
        }
        return 0;
    };
    EXPECT_EQ(line({intParam("vpls", 0, 3)}), 3);
    EXPECT_EQ(line({intParam("vpls", 2000000000, 4)}), 4);  // refused up front: more than half the memory
    EXPECT_EQ(line({intParam("maxdepth", 0, 5)}), 5);
    EXPECT_EQ(line({floatParam("mindist", -1.f, 6)}), 6);
    EXPECT_EQ(line({floatParam("vpls", 1.5f, 7)}), 7);  // the wrong type
    EXPECT_EQ(line({stringParam("gatherscope", "tile", 8)}), 8);
    EXPECT_EQ(line({intParam("timeinstants", -1, 9)}), 9);
    EXPECT_EQ(line({intParam("timeinstants", 5000, 10)}), 10);
    EXPECT_EQ(line({intParam("vpls", 100, 11), intParam("timeinstants", 200, 12)}), 12);  // instants without VPLs
}
