// The many-light settings as the module describes them (integrator/settings.h): the documentation's parameter
// tables agree with describe(), validate() names the parameter at fault, and the text lists every parameter.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "integrator/lightcut.h"
#include "integrator/mdlc.h"
#include "integrator/mrcs.h"
#include "integrator/vpl_generator.h"

using namespace lc;

namespace {

std::string trim(const std::string& s) {
    size_t a = s.find_first_not_of(" `"), b = s.find_last_not_of(" `");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The rows of a document's "| parameter | type | default | meaning |" tables (docs/lightcuts.md, docs/mdlc.md),
// by name: {type, default} with the backticks of code spans dropped.
std::map<std::string, std::pair<std::string, std::string>> documentedParameters(const std::string& doc) {
    std::ifstream in(std::string(LC_SOURCE_DIR) + "/" + doc);
    EXPECT_TRUE(in) << doc << " not found";
    std::map<std::string, std::pair<std::string, std::string>> rows;
    std::string line;
    bool inTable = false;
    while (std::getline(in, line)) {
        if (line.rfind("| parameter | type | default | meaning |", 0) == 0) {
            inTable = true;
            continue;
        }
        if (!inTable || line.rfind("|---", 0) == 0) continue;
        if (line.empty() || line[0] != '|') {
            inTable = false;
            continue;
        }
        std::vector<std::string> cells;
        std::stringstream ss(line.substr(1));
        std::string cell;
        while (std::getline(ss, cell, '|')) cells.push_back(trim(cell));
        EXPECT_GE(cells.size(), 4u) << line;
        if (cells.size() < 4) continue;
        EXPECT_EQ(rows.count(cells[0]), 0u) << "documented twice: " << cells[0];
        rows[cells[0]] = {cells[1], cells[2]};
    }
    return rows;
}

}  // namespace

// Every parameter of `rows` is documented in `doc` with its type and default, and nothing else is.
void expectDocumented(const std::string& doc, const std::vector<ParameterRow>& rows) {
    auto documented = documentedParameters(doc);
    for (const ParameterRow& r : rows) {
        auto it = documented.find(r.name);
        ASSERT_NE(it, documented.end()) << r.name << " is not in " << doc;
        EXPECT_EQ(it->second.first, r.type) << r.name;
        EXPECT_EQ(it->second.second, r.defaultText) << r.name;
        documented.erase(it);
    }
    for (const auto& [name, row] : documented) ADD_FAILURE() << name << " is documented in " << doc << " but no setting reads it";
}

TEST(Settings, DocumentationTablesMatchTheSettings) {
    std::vector<ParameterRow> rows = parameterTable<VPLSettings>();
    for (const ParameterRow& r : parameterTable<LightcutSettings>()) rows.push_back(r);
    expectDocumented("docs/lightcuts.md", rows);
    // mdlc's own parameters (its VPL parameters are those of docs/lightcuts.md).
    expectDocumented("docs/mdlc.md", parameterTable<MdlcSettings>());
    expectDocumented("docs/mrcs.md", parameterTable<MrcsSettings>());
}

TEST(Settings, DefaultsAreTheStructsInitialValues) {
    EXPECT_EQ(settingsText(VPLSettings{}),
              "vpls 10000 maxdepth 5 mindist 0.01 vplseed 0 timeinstants 0 gatherscope sample");
    EXPECT_EQ(settingsText(LightcutSettings{}),
              "maxerror 0.02 maxcutsize 1000 minerror 0.0001 treebuilder bottomup representative central treeseed "
              "vplseed adaptiveshadow 0 occlusionculling true penumbrascale 0.25 estimatelevels 1");
    EXPECT_EQ(settingsText(MrcsSettings{}), "rows 300 columns 4800 nearlights 64");
    EXPECT_FALSE(MrcsSettings{}.validate());
    EXPECT_FALSE(VPLSettings{}.validate());
    EXPECT_FALSE(LightcutSettings{}.validate());
    EXPECT_EQ(settingsText(MdlcSettings{}),
              "maxerror 0.004 maxcutsize 4000 minerror 0.0001 cuberesolution 4 splitrule largerangle "
              "gatherrepresentative perlight treebuilder bottomup representative central");
    EXPECT_FALSE(MdlcSettings{}.validate());
    EXPECT_EQ(LightcutSettings{}.treeSeedOr(12), 12u);
}

TEST(Settings, ValidateNamesTheParameterAtFault) {
    auto faultOf = [](auto s) { return s.validate() ? s.validate()->parameter : std::string(); };
    VPLSettings v;
    v.vplCount = 0;
    EXPECT_EQ(faultOf(v), "vpls");
    v = VPLSettings{};
    v.minDistance = std::nanf("");
    EXPECT_EQ(faultOf(v), "mindist");
    LightcutSettings l;
    l.maxError = -1;
    EXPECT_EQ(faultOf(l), "maxerror");
    l = LightcutSettings{};
    l.treeSeed = 3;  // without random representatives it would do nothing
    EXPECT_EQ(faultOf(l), "treeseed");
    l.representatives = RepresentativeChoice::Random;
    EXPECT_EQ(faultOf(l), "");
    l.estimateLevels = 3;
    EXPECT_EQ(faultOf(l), "estimatelevels");
    MdlcSettings m;
    m.cubeResolution = 65;
    EXPECT_EQ(faultOf(m), "cuberesolution");
    m = MdlcSettings{};
    m.maxError = std::nanf("");
    EXPECT_EQ(faultOf(m), "maxerror");
}
