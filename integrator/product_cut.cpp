// The cut of multidimensional lightcuts (mdlc.h): a max-heap of pairs (gather cluster, light cluster) by error
// bound, refined one side at a time.
#include <algorithm>
#include <cmath>

#include "base/rng.h"
#include "integrator/mdlc.h"
#include "integrator/vpl_generator.h"

namespace lc {

std::optional<SettingError> MdlcSettings::validate() const {
    if (auto e = validateCutThresholds(maxError, maxCutSize, minError)) return e;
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

// Time (Multidimensional lightcuts, section 5): calls fn(t, S_G(t) I_L(t)) for each instant t at which both the
// gather cluster g and the light cluster l have points and lights (in instant order); a pair meets only within an
// instant.
template <class Fn>
void forEachInstant(const GatherTree& gt, uint32_t g, const LightTree& lt, uint32_t l, const VPLSet& vpls,
                    Fn&& fn) {
    if (!isLeaf(g) && !gt.multiInstant()) {
        int t = gt.commonInstant();
        RGB intensity = lt.intensityAt(l, t, vpls);
        if (!intensity.isBlack()) fn(t, gt.strength(g) * intensity);
        return;
    }
    auto [list, count] = gt.instants(g);
    if (isLeaf(l)) {  // the light's instant only
        const VPL& v = vpls.lights[leafLight(l)];
        for (size_t k = 0; k < count; ++k)
            if (list[k].instant == v.instant) return fn(int(v.instant), list[k].strength * v.intensity);
        return;
    }
    for (size_t k = 0; k < count; ++k) {
        RGB intensity = lt.intensityAt(l, int(list[k].instant), vpls);
        if (!intensity.isBlack()) fn(int(list[k].instant), list[k].strength * intensity);
    }
}

}  // namespace

RGB instantPairWeight(const GatherTree& gather, uint32_t g, const LightTree& light, uint32_t l,
                      const VPLSet& vpls) {
    RGB sum(0.f);
    forEachInstant(gather, g, light, l, vpls, [&](int, const RGB& w) { sum += w; });
    return sum;
}

namespace {

// A pair's representative pair: a gather point and a light (kNoLight: the pair adds nothing), and the weight their
// M G V is multiplied by: the pair's strength x intensity, over the probability of the instant it drew, if any.
struct RepPair {
    uint32_t point = 0, light = kNoLight;
    RGB weight{0.f};
};

// A pair in the cut. Its estimate is the sum over the two children of the side it splits (`splitsGather`) of
// weight x (M G V at the child's representative pair), as lightcuts' nodes take theirs from their two children
// (lightcut.h): two representative pairs, one of them usually the pair's own. childMGV: those M G V at unit
// strength and intensity, which the children reuse when the pair is refined.
struct PairNode {
    float bound;
    uint32_t gather, light;  // gather tree and light tree references (a node, or kLeafBit | index)
    uint8_t kind;
    uint8_t lightRun;  // light splits in a row that led to it (SplitRule::Alternate)
    bool splitsGather;
    RGB estimate;
    RGB childMGV[2];
    RepPair childRep[2];
};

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
            if (!t.empty()) consider(tree_.root(), t.root(), VPLKind(k), nullptr, nullptr, 0);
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
                consider(g, l, VPLKind(n.kind), &n.childMGV[k], &n.childRep[k], run);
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
    // The light cluster's representative over every instant: the key of its gather representatives' draw (a
    // light split's child that keeps it keeps the pair's gather representative).
    static uint32_t lightKey(const LightTree& t, uint32_t ref) {
        return isLeaf(ref) ? leafLight(ref) : t.node(ref).representative;
    }
    int instantOf(uint32_t point) const { return points_[point].sp.instant; }

    // The representative point of gather cluster g paired with a light cluster of key `light` (lightKey), among
    // its points of instant t.
    uint32_t gatherRep(uint32_t g, uint32_t light, int t) const {
        if (s_.gatherRepresentative == GatherRepresentative::Fixed)
            return timed_ ? tree_.representativeForAt(g, seed_, t) : tree_.representative(g);
        return tree_.representativeForAt(g, hashValues(seed_, light), t);
    }

    template <class Fn>
    void forEachInstant(uint32_t g, uint32_t l, const LightTree& lt, Fn&& fn) const {
        lc::forEachInstant(tree_, g, lt, l, vpls_, fn);
    }
    RGB pairWeight(uint32_t g, uint32_t l, const LightTree& lt) const {
        return instantPairWeight(tree_, g, lt, l, vpls_);
    }

    // The representative pair of (g, l), a function of the pair and the seed only, so a parent computes its
    // children's exactly. One instant: the gather representative drawn for the light cluster's key, the light
    // cluster's representative, and weight S_G I_L. Several: an instant drawn in proportion to S_G(t) I_L(t)
    // (luminance; the coin keyed by the light cluster, so its children often draw the same), then the gather
    // representative among that instant's points and the light cluster's representative of that instant: unbiased,
    // and its estimate stays below the pair's bound, which takes the same sum over instants.
    RepPair drawRepPair(uint32_t g, uint32_t l, VPLKind kind) const {
        const LightTree& lt = forest_.trees[size_t(kind)];
        const uint32_t key = lightKey(lt, l);
        RepPair r;
        if (!timed_) {
            r.point = gatherRep(g, key, 0);
            r.light = key;
            r.weight =
                tree_.strength(g) * (isLeaf(l) ? vpls_.lights[leafLight(l)].intensity : lt.node(l).intensity);
            return r;
        }
        float total = 0;
        forEachInstant(g, l, lt, [&](int, const RGB& w) { total += std::max(0.f, w.luminance()); });
        if (!(total > 0)) return r;
        float target = float(mixBits(hashValues(seed_, key, 0x1d57)) >> 40) * 0x1p-24f * total;
        int chosen = -1;
        RGB weight(0.f);
        float lum = 0;
        forEachInstant(g, l, lt, [&](int t, const RGB& w) {
            float lw = std::max(0.f, w.luminance());
            if (chosen >= 0 || lw <= 0) return;
            target -= lw;
            if (target < 0) chosen = t, weight = w, lum = lw;
        });
        if (chosen < 0) {  // rounding left the target past the last instant: take the last one with weight
            forEachInstant(g, l, lt, [&](int t, const RGB& w) {
                if (w.luminance() > 0) chosen = t, weight = w, lum = w.luminance();
            });
        }
        r.point = isLeaf(g) ? leafLight(g) : gatherRep(g, key, chosen);
        r.light = lt.representativeAt(l, chosen, vpls_);
        r.weight = weight * (total / lum);
        return r;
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

    // The error bound of the pair (g, l): lightcuts' per-point bound for a single gather point (tighter; with the
    // intensity of the point's instant), else pairErrorBound, with several instants over the sum of S_G(t) I_L(t).
    // 0 for a single light at a single point (exact).
    float bound(uint32_t g, uint32_t l, VPLKind kind) const {
        return bound(g, l, forest_.trees[size_t(kind)].info(l, vpls_), kind);
    }
    // The same with the light cluster's ClusterInfo at hand (consider() has it).
    float bound(uint32_t g, uint32_t l, ClusterInfo light, VPLKind kind) const {
        if (isLeaf(g) && isLeaf(l)) return 0.f;
        const LightTree& lt = forest_.trees[size_t(kind)];
        if (isLeaf(g)) {
            light.intensity = lt.intensityAt(l, instantOf(leafLight(g)), vpls_) * tree_.strength(g);
            return clusterErrorBound(light, kind, points_[leafLight(g)].sp, vpls_.minDist2);
        }
        RGB strength = tree_.strength(g);
        if (timed_) {
            strength = pairWeight(g, l, lt);
            light.intensity = RGB(1.f);
        }
        return pairErrorBound(tree_.box(g), strength, tree_.texels(g), cube_, light, kind, vpls_.minDist2);
    }

    // Enters the pair (g, l) into the cut; knownMGV: the M G V of its own representative pair, and knownRep that
    // pair, if known (its parent drew them).
    void consider(uint32_t g, uint32_t l, VPLKind kind, const RGB* knownMGV, const RepPair* knownRep,
                  uint8_t lightRun) {
        st_.nodesVisited++;
        const LightTree& lt = forest_.trees[size_t(kind)];
        ClusterInfo light = lt.info(l, vpls_);
        const RepPair rep = knownRep ? *knownRep : drawRepPair(g, l, kind);
        if (isLeaf(g) && isLeaf(l)) {  // a single light at a single point: exact, never refined
            if (rep.light == kNoLight) return;  // of another instant: they never meet
            RGB mgv = knownMGV ? *knownMGV : unitMGV(rep.point, rep.light);
            total_ += rep.weight * mgv;
            st_.pairs++;
            return;
        }
        PairNode n;
        n.gather = g, n.light = l, n.kind = uint8_t(kind), n.lightRun = lightRun;
        n.bound = bound(g, l, light, kind);  // (not both leaves: handled above)
        if (n.bound == 0) return;  // no light of L reaches any point of G
        n.splitsGather = splitGather(g, l, kind, lightRun);
        n.estimate = RGB(0.f);
        for (int k = 0; k < 2; ++k) {
            uint32_t c = childOf(n, k);
            RepPair cr = n.splitsGather ? drawRepPair(c, l, kind) : drawRepPair(g, c, kind);
            n.childRep[k] = cr;
            n.childMGV[k] = RGB(0.f);
            if (cr.light == kNoLight) continue;  // the child's points and lights share no instant: it adds 0
            bool own = cr.point == rep.point && cr.light == rep.light;
            n.childMGV[k] = own && knownMGV ? *knownMGV : unitMGV(cr.point, cr.light);
            n.estimate += cr.weight * n.childMGV[k];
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
    const bool timed_ = vpls_.instants > 1;  // several time instants: pairs meet within one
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
