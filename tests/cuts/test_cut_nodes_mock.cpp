// Every node of real cuts held to its bound (cut_checker.h), on the mock host: slab VPLs of all four kinds above
// floor receivers of every mock material (Lambertian, conductor, near-mirror alpha = 1e-3, anisotropic, rough
// dielectric, coated), with the blocker, both tree builders and both estimators. Glossy receivers get wo
// mirrored about the normal from a random light, so that a lobe's peak sits on a light: a bound blind near
// the peak shows there.
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>

#include "tests/cuts/cut_checker.h"
#include "tests/stress/cut_stress_util.h"

using namespace lc;
using namespace lc::test;

namespace {

// Receivers whose glossy lobes peak on a light: wo is the mirror of the direction to a random light (of
// `peakKinds`, when given).
std::vector<Receiver> peakedReceivers(const VPLSet& vpls, std::vector<Receiver> rs, uint64_t seed,
                                      std::initializer_list<VPLKind> peakKinds = {}) {
    RNG rng(seed + 100);
    auto wanted = [&](VPLKind k) {
        return peakKinds.size() == 0 || std::find(peakKinds.begin(), peakKinds.end(), k) != peakKinds.end();
    };
    for (Receiver& r : rs) {
        if (!isGlossy(r.material)) continue;
        for (int tries = 0; tries < 200; ++tries) {
            const VPL& v = vpls.lights[size_t(rng.uniform() * float(vpls.lights.size())) % vpls.lights.size()];
            if (!wanted(v.kind)) continue;
            Vec3 toLight = v.kind == VPLKind::Directional ? -v.n : normalize(v.p - r.p);
            Vec3 wo = reflect(toLight, r.n);
            if (dot(wo, r.n) > 0.05f && dot(toLight, r.n) > 0.05f) {
                r.wo = wo;
                break;
            }
        }
    }
    return rs;
}

}  // namespace

class CutNodesMock : public ::testing::TestWithParam<TreeBuilder> {};

TEST_P(CutNodesMock, EveryVisitedNodeIsWithinItsBound) {
    VPLSet vpls = slabVPLs(6000, 31, [](size_t, RNG& rng) { return (0.1f + rng.uniform()) / 6000.f; });
    LightForest forest = LightForest::build(vpls, GetParam(), 5, RepresentativeChoice::Random);
    MockHost host;
    host.blockerZ = 1.f;
    host.blockerHalfWidth = 0.7f;
    std::vector<Receiver> rs = peakedReceivers(vpls, floorReceivers(120, 41), 41);
    CutCheckCounts perMaterial[kMockMaterialCount];
    for (int levels = 1; levels <= 2; ++levels) {
        LightcutSettings s;
        s.estimateLevels = levels;
        LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
        for (const Receiver& r : rs) {
            ReceiverShading shading(r);
            CutChecker check(vpls, forest, host, shading.sp, true);
            CutStats st;
            cuts.evaluate(shading.sp, &st, check);
            perMaterial[int(r.material)].add(check.counts);
        }
    }
    for (int m = 0; m < kMockMaterialCount; ++m) {
        const CutCheckCounts& c = perMaterial[m];
        std::printf("%-12s nodes %7ld  worst exact/bound %.4f  failures %ld\n", mockMaterialName(MockMaterial(m)),
                    c.nodes, c.worstExactOverBound, c.failures());
        EXPECT_GT(c.nodes, 1000) << mockMaterialName(MockMaterial(m));
        EXPECT_EQ(c.failures(), 0) << mockMaterialName(MockMaterial(m)) << ": "
                                   << (c.messages.empty() ? "" : c.messages[0]);
    }
}

INSTANTIATE_TEST_SUITE_P(Builders, CutNodesMock, ::testing::Values(TreeBuilder::TopDown, TreeBuilder::BottomUp),
                         [](const ::testing::TestParamInfo<TreeBuilder>& info) {
                             return std::string(info.param == TreeBuilder::TopDown ? "TopDown" : "BottomUp");
                         });

// A near-mirror lobe (alpha = 1e-3) peaking exactly on an omni or directional light, whose G the cluster bound
// matches closely, under lights whose intensities span three decades (so the peak light often carries most of
// its small clusters' intensity): a bound that misses the peak by a fraction of a milliradian shows in the nodes
// just above that light.
TEST(CutNodesMock, NearMirrorPeaksOnLights) {
    VPLSet vpls = slabVPLs(6000, 32, [](size_t, RNG& rng) { return std::pow(10.f, -3 * rng.uniform()) / 6000.f; });
    MockHost host;
    std::vector<Receiver> rs = floorReceivers(300, 43);
    for (Receiver& r : rs) r.material = MockMaterial::NearMirror;
    rs = peakedReceivers(vpls, rs, 43, {VPLKind::Omni, VPLKind::Directional});
    CutCheckCounts all;
    for (TreeBuilder builder : {TreeBuilder::TopDown, TreeBuilder::BottomUp}) {
        LightForest forest = LightForest::build(vpls, builder, 5, RepresentativeChoice::Random);
        LightcutEvaluator cuts(vpls, forest, host, LightcutSettings(), 0.f);
        for (const Receiver& r : rs) {
            ReceiverShading shading(r);
            CutChecker check(vpls, forest, host, shading.sp, false);
            CutStats st;
            cuts.evaluate(shading.sp, &st, check);
            all.add(check.counts);
        }
    }
    std::printf("near-mirror peaks: %ld nodes, worst exact/bound %.4f, failures %ld\n", all.nodes,
                all.worstExactOverBound, all.failures());
    EXPECT_GT(all.nodes, 10000);
    EXPECT_EQ(all.failures(), 0) << (all.messages.empty() ? "" : all.messages[0]);
}
