// The cut of multidimensional lightcuts (mdlc.h): a max-heap of pairs (gather cluster, light cluster) by error
// bound, refined one side at a time.
#include <algorithm>
#include <cmath>

#include "base/rng.h"
#include "integrator/mdlc.h"
#include "integrator/vpl_generator.h"

namespace lc {

std::optional<SettingError> MdlcSettings::validate() const {
    if (!(maxError > 0) || !std::isfinite(maxError))
        return SettingError{"maxerror", "\"maxerror\" must be a positive number"};
    if (maxCutSize < 1) return SettingError{"maxcutsize", "\"maxcutsize\" must be >= 1"};
    if (!(minError >= 0) || !std::isfinite(minError))
        return SettingError{"minerror", "\"minerror\" must be a finite number >= 0"};
    if (cubeResolution < 1 || cubeResolution > 64)
        return SettingError{"cuberesolution", "\"cuberesolution\" must be in [1, 64]"};
    return std::nullopt;
}

float pairErrorBound(const Bounds3& gatherBox, const RGB& gatherStrength, const float* gatherTexels,
                     const CubeMapGeometry& cube, const ClusterInfo& light, VPLKind kind, float minDist2) {
    float intensity = std::max(0.f, (gatherStrength * light.intensity).luminance());
    if (intensity == 0) return 0.f;
    if (kind == VPLKind::Directional) {
        // Light arrives from -travel direction.
        DirectionCone incident{-light.cone.axis, light.cone.cosHalfAngle};
        return cube.boundOverCone(gatherTexels, incident) * intensity;
    }
    // Every vector x - y from a light y to a gather point x lies in the Minkowski sum gatherBox + (-lightBox).
    Bounds3 lightToGather = vectorsBetween(gatherBox, light.box);
    float g;
    switch (kind) {
        case VPLKind::Omni: g = 1; break;
        case VPLKind::Oriented: g = cosineBoundCone(lightToGather, light.cone); break;
        default:  // Spot: emission <= 1 inside the cone of emission cones, 0 outside.
            g = light.cone.cosHalfAngle <= -1 || maxCosine(lightToGather, light.cone.axis) >= light.cone.cosHalfAngle
                    ? 1.f
                    : 0.f;
    }
    if (g == 0) return 0.f;
    float d2 = std::max(minSquaredLength(lightToGather), minDist2);
    if (!(d2 > 0)) return INFINITY;
    // The directions toward the lights are those of -(x - y).
    Bounds3 gatherToLight(-lightToGather.pMax, -lightToGather.pMin);
    float m = cube.boundOverVectors(gatherTexels, gatherToLight);
    if (m == 0) return 0.f;
    return m * g / d2 * intensity * (1 + 1e-5f);
}

namespace {

// A pair in the cut. Its estimate is the sum over the two children of the side it splits (`splitsGather`) of
// S_child I_child (M G V at the child's representative pair), as lightcuts' nodes take theirs from their two
// children (lightcut.h): two representative pairs, one of them the pair's own. childMGV: those M G V at unit
// strength and intensity, which the children reuse when the pair is refined.
struct PairNode {
    float bound;
    uint32_t gather, light;  // gather tree and light tree references (a node, or kLeafBit | index)
    uint8_t kind;
    uint8_t lightRun;  // light splits in a row that led to it (SplitRule::Alternate)
    bool splitsGather;
    RGB estimate;
    RGB childMGV[2];
    uint32_t childRepG[2];  // the gather representative of each child pair
};

// No gather representative known yet.
constexpr uint32_t kUnknown = ~0u;

struct HeapEntry {
    float bound;
    uint32_t node;
    bool operator<(const HeapEntry& o) const { return bound < o.bound; }
};

// What a thread's cuts reuse from pixel to pixel.
struct Scratch {
    GatherTree tree;
    std::vector<PairNode> nodes;
    std::vector<HeapEntry> heap;
};

// Refinements of SplitRule::Alternate before the gather side must split.
constexpr int kMaxLightRun = 4;

class ProductCut {
  public:
    ProductCut(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host, const MdlcSettings& s,
               const CubeMapGeometry& cube, const std::vector<GatherPoint>& points, float floor, uint64_t seed,
               Scratch& scratch)
        : vpls_(vpls), forest_(forest), host_(host), s_(s), cube_(cube), points_(points), floor_(floor),
          seed_(seed), tree_(scratch.tree), x_(scratch) {
        x_.nodes.clear();
        x_.heap.clear();
    }

    void seed() {
        if (tree_.empty()) return;
        for (int k = 0; k < kVPLKindCount; ++k) {
            const LightTree& t = forest_.trees[size_t(k)];
            if (!t.empty()) consider(tree_.root(), t.root(), VPLKind(k), nullptr, kUnknown, 0);
        }
    }

    void refine() {
        while (!x_.heap.empty() && st_.pairs < s_.maxCutSize) {
            if (x_.heap.front().bound <= threshold()) break;
            std::pop_heap(x_.heap.begin(), x_.heap.end());
            PairNode n = x_.nodes[x_.heap.back().node];
            x_.heap.pop_back();
            total_ -= n.estimate;
            st_.pairs--;
            (n.splitsGather ? st_.gatherSplits : st_.lightSplits)++;
            uint8_t run = n.splitsGather ? 0 : uint8_t(std::min(255, n.lightRun + 1));
            for (int k = 0; k < 2; ++k) {
                uint32_t g = n.gather, l = n.light;
                (n.splitsGather ? g : l) = childOf(n, k);
                consider(g, l, VPLKind(n.kind), &n.childMGV[k], n.childRepG[k], run);
            }
        }
    }

    RGB finish(PairCutStats* stats) {
        for (const HeapEntry& e : x_.heap) st_.errorBound += e.bound;
        st_.gatherPoints = int(tree_.leafCount());
        *stats = st_;
        return RGB(std::max(0.f, total_.r), std::max(0.f, total_.g), std::max(0.f, total_.b));
    }

  private:
    float threshold() const { return s_.maxError * std::max(total_.luminance(), floor_); }
    static uint32_t lightRep(const LightTree& t, uint32_t ref) {
        return isLeaf(ref) ? leafLight(ref) : t.node(ref).representative;
    }

    // The representative point of gather cluster g paired with a light cluster of representative `light`.
    uint32_t gatherRep(uint32_t g, uint32_t light) const {
        if (s_.gatherRepresentative == GatherRepresentative::Fixed) return tree_.representative(g);
        return tree_.representativeFor(g, hashValues(seed_, light));
    }
    // The same for child k of gather node g, knowing g's (repG): the child holding g's draw keeps it, so only
    // the other one draws (one descent instead of two).
    uint32_t childGatherRep(uint32_t g, int k, uint32_t repG, uint32_t light) const {
        uint32_t c = tree_.node(g).child[k];
        if (s_.gatherRepresentative == GatherRepresentative::Fixed) return tree_.representative(c);
        uint64_t key = hashValues(seed_, light);
        return tree_.drawnChild(g, key) == k ? repG : tree_.representativeFor(c, key);
    }

    // The side to split: SplitRule's choice between two inner nodes, else the one that is not a leaf.
    bool splitGather(uint32_t g, uint32_t l, VPLKind kind, uint8_t lightRun) const {
        if (isLeaf(g)) return false;
        if (isLeaf(l)) return true;
        if (s_.splitRule == SplitRule::Alternate && lightRun >= kMaxLightRun) return true;
        if (s_.splitRule == SplitRule::SmallerBound) {
            const GatherTreeNode& gn = tree_.node(g);
            const LightTreeNode& ln = forest_.trees[size_t(kind)].node(l);
            float gatherSide = bound(gn.child[0], l, kind) + bound(gn.child[1], l, kind);
            float lightSide = bound(g, ln.child[0], kind) + bound(g, ln.child[1], kind);
            return gatherSide < lightSide;
        }
        const GatherTreeNode& gn = tree_.node(g);
        const LightTreeNode& ln = forest_.trees[size_t(kind)].node(l);
        if (s_.splitRule == SplitRule::LargerAngle) return gatherAngle(gn, ln, kind) > lightAngle(gn, ln, kind);
        float gatherSize = s_.splitRule == SplitRule::LargerExtent ? gn.extent : length(gn.box.diagonal());
        return gatherSize > lightSize(kind, ln);
    }
    // Child k of the side the pair splits.
    uint32_t childOf(const PairNode& n, int k) const {
        return n.splitsGather ? tree_.node(n.gather).child[k] : forest_.trees[n.kind].node(n.light).child[k];
    }
    // SplitRule::LargerAngle: how far the pair's term can change across each side, as angles seen across the
    // distance d between the clusters' centres: the light cluster's box subtends diag_L / d (directional lights:
    // the chord of their cone); across the gather cluster, the direction to the lights turns by diag_G / d, the
    // normal by its spread, and a glossy lobe's peak by its mirror directions' spread in lobe widths.
    float centreDistance(const GatherTreeNode& g, const LightTreeNode& l) const {
        return std::max(length(g.box.center() - l.box.center()), 1e-6f * vpls_.sceneRadius);
    }
    float gatherAngle(const GatherTreeNode& g, const LightTreeNode& l, VPLKind kind) const {
        float d = kind == VPLKind::Directional ? vpls_.sceneRadius : centreDistance(g, l);
        return length(g.box.diagonal()) / d + g.normalSpread + g.glossSpread + g.materialSpread;
    }
    float lightAngle(const GatherTreeNode& g, const LightTreeNode& l, VPLKind kind) const {
        if (kind == VPLKind::Directional) return lightSize(kind, l) / vpls_.sceneRadius;
        return length(l.box.diagonal()) / centreDistance(g, l);
    }
    // A light cluster's size: its box diagonal, or for directional lights the chord its cone of directions spans
    // at the scene's radius.
    float lightSize(VPLKind kind, const LightTreeNode& l) const {
        if (kind != VPLKind::Directional) return length(l.box.diagonal());
        float c = l.coneCos;
        float sine = c >= 0 ? std::sqrt(std::max(0.f, 1 - c * c)) : 1.f;
        return 2 * vpls_.sceneRadius * sine;
    }

    // M G V of a light at a gather point, at unit intensity (dividing an estimate by the light's intensity would
    // zero the channels it lacks); one shadow ray where M G is not 0.
    RGB unitMGV(uint32_t point, uint32_t light) {
        const VPL& v = vpls_.lights[light];
        if (v.intensity.isBlack()) return RGB(0.f);
        VPL unit = v;
        unit.intensity = RGB(1.f);
        const ShadingPoint& sp = points_[point].sp;
        RGB mg = vplUnshadowed(unit, sp, vpls_.minDist2);
        if (mg.isBlack()) return mg;
        st_.shadowRays++;
        return mg * vplTransmittance(v, sp, host_);
    }

    // The error bound of the pair (g, l): lightcuts' per-point bound for a single gather point (tighter), else
    // pairErrorBound. 0 for a single light at a single point (exact).
    float bound(uint32_t g, uint32_t l, VPLKind kind) const {
        return bound(g, isLeaf(l), forest_.trees[size_t(kind)].info(l, vpls_), kind);
    }
    // The same with the light cluster's ClusterInfo at hand (consider() has it).
    float bound(uint32_t g, bool lightIsLeaf, ClusterInfo light, VPLKind kind) const {
        if (isLeaf(g) && lightIsLeaf) return 0.f;
        RGB strength = tree_.strength(g);
        if (isLeaf(g)) {
            light.intensity = light.intensity * strength;
            return clusterErrorBound(light, kind, points_[leafLight(g)].sp, vpls_.minDist2);
        }
        return pairErrorBound(tree_.box(g), strength, tree_.texels(g), cube_, light, kind, vpls_.minDist2);
    }

    // Enters the pair (g, l) into the cut; knownMGV: the M G V of its own representative pair, if known.
    // knownRepG: its gather representative, if known (kUnknown: not).
    void consider(uint32_t g, uint32_t l, VPLKind kind, const RGB* knownMGV, uint32_t knownRepG, uint8_t lightRun) {
        st_.nodesVisited++;
        const LightTree& lt = forest_.trees[size_t(kind)];
        ClusterInfo light = lt.info(l, vpls_);
        RGB strength = tree_.strength(g);
        uint32_t repG = knownRepG != kUnknown ? knownRepG : gatherRep(g, light.representative);
        if (isLeaf(g) && isLeaf(l)) {  // a single light at a single point: exact, never refined
            RGB mgv = knownMGV ? *knownMGV : unitMGV(repG, light.representative);
            total_ += strength * light.intensity * mgv;
            st_.pairs++;
            return;
        }
        PairNode n;
        n.gather = g, n.light = l, n.kind = uint8_t(kind), n.lightRun = lightRun;
        n.bound = bound(g, false, light, kind);  // (not both leaves: handled above)
        if (n.bound == 0) return;  // no light of L reaches any point of G
        n.splitsGather = splitGather(g, l, kind, lightRun);
        n.estimate = RGB(0.f);
        for (int k = 0; k < 2; ++k) {
            uint32_t c = childOf(n, k);
            uint32_t cg = n.splitsGather ? c : g, cl = n.splitsGather ? l : c;
            uint32_t cRepL = lightRep(lt, cl);
            uint32_t cRepG = n.splitsGather ? childGatherRep(g, k, repG, cRepL)
                                            : (cRepL == light.representative ? repG : gatherRep(g, cRepL));
            n.childRepG[k] = cRepG;
            bool own = cRepG == repG && cRepL == light.representative;
            n.childMGV[k] = own && knownMGV ? *knownMGV : unitMGV(cRepG, cRepL);
            RGB cIntensity = isLeaf(cl) ? vpls_.lights[leafLight(cl)].intensity : lt.node(cl).intensity;
            n.estimate += tree_.strength(cg) * cIntensity * n.childMGV[k];
        }
        total_ += n.estimate;
        st_.pairs++;
        x_.heap.push_back({n.bound, uint32_t(x_.nodes.size())});
        x_.nodes.push_back(n);
        std::push_heap(x_.heap.begin(), x_.heap.end());
    }

    const VPLSet& vpls_;
    const LightForest& forest_;
    const ManyLightHost& host_;
    const MdlcSettings& s_;
    const CubeMapGeometry& cube_;
    const std::vector<GatherPoint>& points_;
    const float floor_;
    const uint64_t seed_;
    GatherTree& tree_;
    Scratch& x_;
    PairCutStats st_;
    RGB total_{0.f};
};

}  // namespace

ProductCutEvaluator::ProductCutEvaluator(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host,
                                         const MdlcSettings& settings, float absoluteFloor)
    : vpls_(vpls), forest_(forest), host_(host), settings_(settings), absoluteFloor_(absoluteFloor),
      // Directions count as lengths of a quarter of the scene's radius (the scene diagonal / 8 of public codes).
      directionScale_(vpls.sceneRadius * 0.25f), cube_(settings.cubeResolution) {}

RGB ProductCutEvaluator::evaluate(const std::vector<GatherPoint>& points, double weightSum, uint64_t seed,
                                  PairCutStats* stats) const {
    thread_local Scratch scratch;
    scratch.tree.build(points, &cube_, directionScale_, seed);
    ProductCut cut(vpls_, forest_, host_, settings_, cube_, points, float(absoluteFloor_ * weightSum), seed,
                   scratch);
    cut.seed();
    cut.refine();
    return cut.finish(stats);
}

}  // namespace lc
