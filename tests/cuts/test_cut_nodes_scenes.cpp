// Every node of real cuts held to its bound, and every culled cluster checked against rays (cut_checker.h), over
// real VPL trees: the Cornell box and killeroo-gold (their meshes, their VPLs, both tree builders), and two
// occluder scenes: a welded 12x12 grid (occluder patches) and a non-manifold blocker (three triangles on one
// edge, two touching at a vertex). The gather points come from camera rays through random pixels, shaded with
// their own materials and, at the same points, with host BxDFs swapped in (rough, anisotropic and coated
// conductors, rough glass, coated diffuse; half of them with wo mirrored from a VPL, so a lobe's peak sits on a
// light). Each culled light gets the host's own shadow ray: the count of unblocked ones must be 0.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <mutex>

#include "host/integrators/many_lights/host_adapter.h"
#include "host/render/render_job.h"
#include "tests/cuts/cut_checker.h"
#include "tests/materials/bxdf_cases.h"
#include "tests/render/occluder_scene.h"

using namespace lc;
using namespace lc::test;

namespace {

// A host BxDF at a gather point's position and shading normal, with a wo of the test's choice.
struct BxDFResponse final : SurfaceResponse {
    std::unique_ptr<BxDF> bxdf;
    Frame f;
    Vec3 wo;
    MaterialLobes lobeSet;
    BxDFResponse(std::unique_ptr<BxDF> b, const Normal3& n, const Vec3& w)
        : bxdf(std::move(b)), f(Frame::fromZ(n)), wo(w) {
        bxdf->describeLobes(f.toLocal(wo), &lobeSet);
    }
    RGB fCos(const Vec3& wi) const override {
        return bxdf->f(f.toLocal(wo), f.toLocal(wi), TransportMode::Radiance) * std::abs(dot(wi, f.z));
    }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

const char* const kSwapped[] = {"ConductorRough0.05", "ConductorAniso0.1x0.5", "DielectricRough0.2",
                                "CoatedConductorRoughRough", "CoatedDiffuseRough0.3"};

std::unique_ptr<BxDF> makeCase(const std::string& name) {
    for (const BxDFCase& c : bxdfCases())
        if (c.name == name) return c.make();
    ADD_FAILURE() << "no BxDF case " << name;
    return nullptr;
}

struct SceneCounts {
    CutCheckCounts own, swapped;
    long points = 0, lights = 0;
};

// Cuts at `points` gather points of `scene` with each builder; `rays` per light (shadowed sums, culling).
SceneCounts checkScene(const Scene& scene, int vplCount, int points, uint64_t seed) {
    HostAdapter host(scene);
    VPLSettings vs;
    vs.vplCount = vplCount;
    VPLSet vpls = generateVPLs(host, vs);
    EXPECT_GT(vpls.lights.size(), size_t(vplCount) / 2);
    SceneCounts out;
    out.lights = long(vpls.lights.size());
    std::mutex m;
    for (TreeBuilder builder : {TreeBuilder::BottomUp, TreeBuilder::TopDown}) {
        LightForest forest = LightForest::build(vpls, builder, 3, RepresentativeChoice::Central);
        LightcutSettings s;
        s.builder = builder;
        LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
        tbb::parallel_for(0, points, [&](int i) {
            RNG rng(hashValues(seed, uint64_t(i), uint64_t(builder)));
            CameraRay ray = host.cameraRay(Point2(rng.uniform(), rng.uniform()));
            GatherBuffer buffer;
            host.findGatherPoints(ray.o, ray.d, Normal3(0, 0, 0), ray.time, rng.nextUInt(), 1, &buffer);
            for (const GatherPoint& g : buffer.points) {
                CutCheckCounts own, swapped;
                {
                    CutChecker check(vpls, forest, host, g.sp, true);
                    cuts.evaluate(g.sp, nullptr, check);
                    own = check.counts;
                }
                if (g.sp.inMedium()) continue;
                for (int k = 0; k < 2; ++k) {  // two host BxDFs swapped in, one of them aimed at a light
                    ShadingPoint sp = g.sp;
                    Vec3 wo = sp.wo;
                    if (k == 1) {
                        const VPL& v = vpls.lights[rng.nextUInt() % vpls.lights.size()];
                        Vec3 toLight = v.kind == VPLKind::Directional ? -v.n : normalize(v.p - sp.p);
                        Vec3 mirror = reflect(toLight, sp.ns);
                        if (dot(mirror, sp.ns) > 0.02f && dot(mirror, sp.ng) > 0.02f) wo = mirror;
                    }
                    BxDFResponse r(makeCase(kSwapped[(i * 2 + k) % 5]), sp.ns, wo);
                    sp.wo = wo;
                    sp.surface = &r;
                    CutChecker check(vpls, forest, host, sp, true);
                    cuts.evaluate(sp, nullptr, check);
                    swapped.add(check.counts);
                }
                std::lock_guard<std::mutex> lock(m);
                out.own.add(own);
                out.swapped.add(swapped);
                ++out.points;
            }
        });
    }
    return out;
}

void expectClean(const SceneCounts& c, const char* label, bool expectCulling) {
    for (const auto& [what, k] : {std::pair<const char*, const CutCheckCounts*>{"own", &c.own}, {"swapped", &c.swapped}}) {
        std::printf("[%s, %s materials] %ld VPLs, %ld points: %ld nodes (worst exact/bound %.4f), %ld culled clusters with %ld "
                    "lights, %ld of them unblocked (%ld contributing); failures %ld\n",
                    label, what, c.lights, c.points, k->nodes, k->worstExactOverBound, k->culledClusters, k->culledLights,
                    k->unblockedCulled, k->unblockedCulledContributing, k->failures());
        EXPECT_GT(k->nodes, 100) << label << " " << what;
        EXPECT_EQ(k->boundBelowExact, 0) << label << " " << what << ": " << (k->messages.empty() ? "" : k->messages[0]);
        EXPECT_EQ(k->estimateAboveBound, 0) << label << " " << what;
        EXPECT_EQ(k->errorAboveBound, 0) << label << " " << what;
        EXPECT_EQ(k->unblockedCulled, 0) << label << " " << what << ": " << (k->messages.empty() ? "" : k->messages[0]);
    }
    if (expectCulling) {
        EXPECT_GT(c.own.culledLights, 1000) << label << ": the check needs culled clusters";
    }
}

std::unique_ptr<Scene> load(const std::string& file) { return loadScene(file, SceneOverrides{}); }

// The render tests' occluder scene (a floor, a wall, an area light above a blocker) with `blocker` as the
// blocker's trianglemesh parameters.
std::unique_ptr<Scene> occluderScene(const std::string& blocker) {
    return loadSceneFromString(occluderSceneText(blocker), SceneOverrides{});
}

}  // namespace

TEST(CutNodesScenes, CornellBox) {
    SceneCounts c = checkScene(*load("scenes/cornell-box/scene-v4.pbrt"), 100000, 32, 1);
    expectClean(c, "cornell box", true);
}

TEST(CutNodesScenes, KillerooGold) {
    SceneCounts c = checkScene(*load("scenes/killeroos/killeroo-gold.pbrt"), 100000, 32, 2);
    expectClean(c, "killeroo-gold", true);
}

TEST(CutNodesScenes, WeldedGridBlocker) {
    SceneCounts c = checkScene(*occluderScene(gridBlockerParams(12, true)), 8000, 24, 3);
    expectClean(c, "welded grid", true);
}

// Three triangles on the edge (-0.5, 1, 0)-(0.5, 1, 0): two in the blocker's plane and a fin hanging below it;
// and two triangles touching only at the vertex (0.5, 1, 0.5) (a bow-tie). No patch spans these (their rings
// are not discs), so only single triangles prove clusters hidden.
TEST(CutNodesScenes, NonManifoldBlocker) {
    std::string blocker =
        "\"point3 P\" [-0.5 1 0  0.5 1 0  0 1 -0.6  0 1 0.5  0 0.6 0.1  0.5 1 0.5  0.9 1 0.9  0.9 1 0.5  "
        "0.1 1 0.9  0.1 1 0.5] \"integer indices\" [0 1 2  1 0 3  0 1 4  5 6 7  5 8 9]";
    SceneCounts c = checkScene(*occluderScene(blocker), 8000, 24, 4);
    expectClean(c, "non-manifold blocker", true);
}
