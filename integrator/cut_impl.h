// One cut at one shading point (Lightcuts section 4.3), as an object whose steps are methods: seed() enters the
// roots of the light trees, refine() replaces the node of largest key by its children until every key is below
// the threshold or the cut is full, finish() totals the estimate and the error bound. LightcutEvaluator::evaluate
// (lightcut.h) runs one per shading point; the estimators, bounds and culling are described there.
//
// Private to the integrator: included by cut.cpp (the production cut, no observer) and cut_observed.cpp (the cut
// that reports to a CutObserver, for tests). Each file compiles its own copy, so the production cut is inlined
// as if the observed one did not exist (both in one file made it 2.5% slower on the Cornell box: the compiler
// stopped inlining helpers called from two instantiations).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "bounds/visibility_bounds.h"
#include "integrator/lightcut.h"
#include "integrator/vpl_generator.h"

namespace lc {

// The cut's types and the Cut class are local to each including file: the compiler then inlines its steps as it
// did the single function they were split from (with external linkage it kept them out of line: 2% slower).
namespace {

// A triangle that blocked one of the cut's shadow rays: its shadow volume from the ray's origin, and the side
// of the shading point's tangent plane the ray went to (the unit normal on that side). Only rays to that side
// start at that origin (ManyLightHost::transmittanceOrBlocker), so only clusters wholly on it can be culled.
// The triangle's patch (OccluderPatch) extends its volume to clusters that need several triangles to hide them;
// its PatchShadow is set up the first time a cluster is not hidden by the triangle alone.
struct Blocker {
    ShadowVolume volume;
    Vec3 side;
    OccluderPatch patch;
    Point3 origin;
    bool patchTried = false;
    std::optional<PatchShadow> patchShadow;
    bool hides(const Bounds3& box, int* patchProofs) {
        if (volume.blocksBox(box)) return true;
        if (!patchTried) {
            patchTried = true;
            patchShadow = PatchShadow::make(origin, patch);
        }
        bool hidden = patchShadow && patchShadow->blocksBox(box);
        *patchProofs += hidden;
        return hidden;
    }
};

// What the cut knows of one child of a node: its representative's M G V at unit intensity, and how its visibility
// came out. M G and V are kept as their product (20 bytes, not 32 for both: the cut copies these records).
struct ChildRep {
    RGB mgv;  // M G at unit intensity times V (the shadow ray's transmittance, or the adaptive ratio)
    int32_t blocker = -1;     // a triangle that blocked its ray (index into the cut's blockers), or -1
    bool visible = false;     // V is not 0
    bool estimatedV = false;  // V is the adaptive test's ratio, not a ray
    bool hidden = false;      // the child's whole box lies in a blocker's shadow volume: V = 0 for all its lights
    bool occluded = false;    // it could contribute, but its ray was blocked or it is hidden
};

// Generations of a refinement that stay penumbra nodes: the node whose representatives disagree on visibility
// and its children (a child whose two representatives agree can still straddle the shadow's edge).
constexpr uint8_t kPenumbraGenerations = 2;

// An inner node of the cut. Its estimate is the sum over its two children of I_child * M G V(child's
// representative): two representatives per cluster, each with its own shadow ray (four with estimatelevels 2;
// see lightcut.h).
struct CutNode {
    float bound;
    float key;  // the refinement order: the bound, divided by penumbrascale for penumbra nodes
    uint32_t ref;
    uint8_t kind;
    uint8_t penumbra;  // generations it and its descendants stay penumbra nodes (0: not one)
    RGB estimate;
    ChildRep child[2];
    int32_t grandchildren = -1;  // with estimatelevels 2: its GrandchildReps (index into the cut's), or -1
};

// With estimatelevels 2, for each inner child of a cut node: the representative of the child's child that is
// not the child's own, evaluated for the node's estimate and reused when the child enters the cut. Kept beside
// the cut's nodes so that estimatelevels 1 copies no more than before.
struct GrandchildReps {
    bool known[2] = {false, false};
    ChildRep rep[2];
};

// The heap holds only each node's key and its index among the cut's nodes: refinement moves these 8 bytes
// rather than the whole node (heap operations on whole nodes were 8% of the time in a profile of the Cornell box).
struct HeapEntry {
    float key;
    uint32_t node;
    bool operator<(const HeapEntry& o) const { return key < o.key; }
};
// The storage a cut reuses across the shading points of a thread.
struct CutScratch {
    std::vector<CutNode> nodes;          // the cut's inner nodes
    std::vector<HeapEntry> heap;         // a max-heap of them by key
    std::vector<GrandchildReps> grandchildren;
    std::vector<Blocker> blockers;       // triangles that blocked this cut's shadow rays
};

// What the cut reports to a CutObserver (tests/cuts/), or to nothing: the production cut takes NoObserver, whose
// empty calls leave no trace in its code (a pointer tested at every node cost 1-2% on the Cornell box).
struct NoObserver {
    void node(VPLKind, uint32_t, float, const RGB&) {}
    void culled(VPLKind, uint32_t) {}
};
struct ToObserver {
    CutObserver* observer;
    void node(VPLKind kind, uint32_t ref, float bound, const RGB& estimate) {
        observer->node(kind, ref, bound, estimate);
    }
    void culled(VPLKind kind, uint32_t ref) { observer->culled(kind, ref); }
};

template <class Obs>
class Cut {
  public:
    Cut(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host,
        const LightcutSettings& settings, float absoluteFloor, const ShadingPoint& sp, CutScratch& scratch,
        Obs observer);
    // The roots of the non-empty trees enter the cut.
    void seed();
    // Refines the node of largest key until every key is within the threshold or the cut reaches maxcutsize.
    void refine();
    // The cut's radiance (clamped at 0) and, in *stats, its counters and error bound.
    RGB finish(CutStats* stats);

  private:
    float threshold() const { return settings_.maxError * std::max(total_.luminance(), absoluteFloor_); }
    RGB intensityOf(const LightTree& tree, uint32_t ref) const;
    bool blocks(int32_t blocker, VPLKind kind, const LightTreeNode* node, uint32_t light);
    RGB unitMG(uint32_t light) const;
    RGB visibility(uint32_t light, float limit, bool wantBlocker);
    ChildRep evalChild(uint32_t light, const RGB& intensity, VPLKind kind, const LightTreeNode* inner, float limit,
                       int32_t knownBlocker);
    void consider(uint32_t ref, VPLKind kind, const LightTree& tree, const ChildRep* known,
                  const ChildRep* knownOther, uint8_t parentPenumbra);
    void considerLeaf(uint32_t light, VPLKind kind, const ChildRep* known);
    void estimateFromGrandchildren(const LightTreeNode& node, const LightTree& tree, VPLKind kind, float bound,
                                   const RGB share[2], CutNode* n, bool* anyVisible, bool* anyOccluded);
    void push(const CutNode& n);
    void culled(VPLKind kind, uint32_t ref) {
        st_.clustersCulled++;
        observer_.culled(kind, ref);
    }

    const VPLSet& vpls_;
    const LightForest& forest_;
    const ManyLightHost& host_;
    const LightcutSettings& settings_;
    const float absoluteFloor_;
    const ShadingPoint& sp_;
    CutScratch& s_;
    Obs observer_;
    CutStats st_;
    RGB total_{0.f};
    RGB transmittanceSum_;        // of the shadow rays cast so far (their count where there are no media)
    float skippedLeafBound_ = 0;  // the unshadowed contributions of leaves whose ray was skipped
    bool lastEstimated_ = false;  // of the last visibility(): the ratio, not a ray
    int32_t lastBlocker_ = -1;    // of the last visibility(): the blocker it kept, or -1
};

// Ward-style adaptive shadow testing (Ward 1994, as in many-lights.md) starts once this many rays were cast.
constexpr int kMinTested = 4;

// A subcluster of intensity I contributes at most its node's bound times its share of the node's intensity.
float boundShare(float bound, float nodeLum, const RGB& intensity) {
    float lum = std::max(0.f, intensity.luminance());
    return nodeLum > 0 ? bound * std::min(1.f, lum / nodeLum) : bound;
}

template <class Obs>
Cut<Obs>::Cut(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host,
         const LightcutSettings& settings, float absoluteFloor, const ShadingPoint& sp, CutScratch& scratch,
         Obs observer)
    : vpls_(vpls), forest_(forest), host_(host), settings_(settings), absoluteFloor_(absoluteFloor), sp_(sp),
      s_(scratch), observer_(observer) {
    s_.nodes.clear();
    s_.heap.clear();
    s_.grandchildren.clear();
    s_.blockers.clear();
}

template <class Obs>
void Cut<Obs>::push(const CutNode& n) {
    s_.heap.push_back({n.key, uint32_t(s_.nodes.size())});
    s_.nodes.push_back(n);
    std::push_heap(s_.heap.begin(), s_.heap.end());
}

template <class Obs>
RGB Cut<Obs>::intensityOf(const LightTree& tree, uint32_t ref) const {
    return isLeaf(ref) ? vpls_.lights[leafLight(ref)].intensity : tree.node(ref).intensity;
}

// Whether a blocker hides a tree node (or, with node null, one light): its box of positions, or for directional
// lights its cone of directions toward the lights (the negated travel directions).
template <class Obs>
bool Cut<Obs>::blocks(int32_t blocker, VPLKind kind, const LightTreeNode* node, uint32_t light) {
    if (blocker < 0) return false;
    Blocker& b = s_.blockers[size_t(blocker)];
    if (kind == VPLKind::Directional) {
        Vec3 axis = node ? -node->coneAxis : -vpls_.lights[light].n;
        float cosHalf = node ? node->coneCos : 1.f;
        return coneOnSide(axis, cosHalf, b.side) && b.volume.blocksDirections(axis, cosHalf);
    }
    Bounds3 box = node ? node->box : Bounds3(vpls_.lights[light].p);
    return boxOnSide(box, sp_.p, b.side) && b.hides(box, &st_.patchProofs);
}

// M G of a light at unit intensity: dividing an estimate by the light's intensity would zero every channel the
// light lacks for the whole cluster (found by the stress suite).
template <class Obs>
RGB Cut<Obs>::unitMG(uint32_t light) const {
    const VPL& v = vpls_.lights[light];
    if (v.intensity.isBlack()) return RGB(0.f);
    VPL unit = v;
    unit.intensity = RGB(1.f);
    return vplUnshadowed(unit, sp_, vpls_.minDist2);
}

// The visibility of `light` (one shadow ray's transmittance, or the adaptive test's ratio); `limit` bounds what
// depends on it.
// With `wantBlocker`, a triangle that blocks the ray is kept in the cut's blockers (its index in lastBlocker_):
// a cluster behind it, inside its shadow volume from the ray's origin, is then occluded as a whole
// (bounds/visibility_bounds.h).
template <class Obs>
RGB Cut<Obs>::visibility(uint32_t light, float limit, bool wantBlocker) {
    lastEstimated_ = false;
    lastBlocker_ = -1;
    // A representative whose cluster can contribute at most `adaptiveShadow` times the current threshold gets the
    // mean transmittance of the rays so far in this cut (without media: the share of visible rays) instead of its
    // own ray. Its error stays within its bound.
    if (settings_.adaptiveShadow > 0 && st_.shadowRays >= kMinTested &&
        limit <= settings_.adaptiveShadow * threshold()) {
        st_.shadowRaysSkipped++;
        lastEstimated_ = true;
        float n = float(st_.shadowRays);
        return RGB(transmittanceSum_.r / n, transmittanceSum_.g / n, transmittanceSum_.b / n);
    }
    st_.shadowRays++;
    const VPL& v = vpls_.lights[light];
    RGB t;
    if (wantBlocker && settings_.occlusionCulling) {
        bool found = false;
        OccluderTriangle tri;
        t = v.kind == VPLKind::Directional ? host_.transmittanceTowardOrBlocker(sp_, -v.n, &tri, &found)
                                           : host_.transmittanceOrBlocker(sp_, v.p, &tri, &found);
        // The side of the tangent plane the ray went to (an origin is only shared on one side), where the host's
        // float test of that side cannot have come out the other way.
        Vec3 toLight = v.kind == VPLKind::Directional ? -v.n : v.p - sp_.p;
        float side = dot(toLight, sp_.ng);
        std::optional<ShadowVolume> volume;
        if (found && std::abs(side) > 1e-5f * length(toLight)) volume = ShadowVolume::make(tri.rayOrigin, tri);
        if (volume) {
            lastBlocker_ = int32_t(s_.blockers.size());
            s_.blockers.push_back({*volume, side > 0 ? sp_.ng : -sp_.ng, tri.patch, tri.rayOrigin, false, {}});
        }
    } else {
        t = vplTransmittance(v, sp_, host_);
    }
    transmittanceSum_ += t;
    return t;
}

// M G and V of a child's representative `light`; `inner` is the child's node (null for a leaf). A child behind
// `knownBlocker` (its parent's representative's blocker) needs no ray; an inner child's ray reports its blocker
// for the culling of its subtree.
template <class Obs>
ChildRep Cut<Obs>::evalChild(uint32_t light, const RGB& intensity, VPLKind kind, const LightTreeNode* inner,
                        float limit, int32_t knownBlocker) {
    ChildRep c;
    RGB mg = unitMG(light);
    if ((mg * intensity).isBlack()) return c;  // contributes nothing: no ray
    if (blocks(knownBlocker, kind, inner, light)) {
        c.blocker = knownBlocker;
        c.hidden = c.occluded = true;
        return c;
    }
    RGB v = visibility(light, limit, inner != nullptr);
    c.mgv = mg * v;
    c.visible = !v.isBlack();
    c.estimatedV = lastEstimated_;
    c.blocker = lastBlocker_;
    c.hidden = inner && blocks(c.blocker, kind, inner, light);
    c.occluded = !c.visible || c.hidden;
    return c;
}

template <class Obs>
void Cut<Obs>::seed() {
    for (int k = 0; k < kVPLKindCount; ++k) {
        const LightTree& t = forest_.trees[size_t(k)];
        if (!t.empty()) consider(t.root(), VPLKind(k), t, nullptr, nullptr, 0);
    }
}

// A leaf entering the cut: its own estimate, exact (its error bound is 0).
template <class Obs>
void Cut<Obs>::considerLeaf(uint32_t light, VPLKind kind, const ChildRep* known) {
    const VPL& v = vpls_.lights[light];
    ChildRep c = known ? *known : evalChild(light, v.intensity, kind, nullptr, kInfinity, -1);
    st_.cutSize++;
    if (c.hidden) observer_.culled(kind, makeLeafRef(light));
    if (!c.estimatedV) {
        total_ += c.mgv * v.intensity;
        return;
    }
    // A leaf's estimate must be its own: its ray, or the ratio counted in the error bound.
    RGB unshadowed = unitMG(light) * v.intensity;
    RGB vis = visibility(light, unshadowed.luminance(), false);
    if (lastEstimated_) skippedLeafBound_ += unshadowed.luminance();
    total_ += unshadowed * vis;
}

// A node entering the cut; `known` is what its parent found for its representative (null for a root),
// `knownOther` (estimatelevels 2) what the parent found for its other child's representative, and
// `parentPenumbra` the parent's penumbra generations.
template <class Obs>
void Cut<Obs>::consider(uint32_t ref, VPLKind kind, const LightTree& tree, const ChildRep* known,
                   const ChildRep* knownOther, uint8_t parentPenumbra) {
    st_.nodesVisited++;
    if (isLeaf(ref)) return considerLeaf(leafLight(ref), kind, known);
    if (known && known->hidden) return culled(kind, ref);  // proven occluded when its parent was evaluated
    const LightTreeNode& node = tree.node(ref);
    // The children's records are needed below, after the bound: start loading them now (they are the cut's cache
    // misses: trees and VPLs are megabytes, visited in no memory order).
    for (uint32_t child : node.child)
        __builtin_prefetch(isLeaf(child) ? static_cast<const void*>(&vpls_.lights[leafLight(child)])
                                         : static_cast<const void*>(&tree.node(child)));
    ClusterInfo info{node.box, node.intensity, {node.coneAxis, node.coneCos}, node.representative};
    float bound = clusterErrorBound(info, kind, sp_, vpls_.minDist2);
    if (bound == 0) {  // no light of the cluster reaches sp: dropped without a ray
        observer_.node(kind, ref, 0.f, RGB(0.f));
        return;
    }
    int32_t knownBlocker = known ? known->blocker : -1;
    if (blocks(knownBlocker, kind, &node, 0)) return culled(kind, ref);
    CutNode n{bound, bound, ref, uint8_t(kind), 0, RGB(0.f), {}};
    float nodeLum = node.intensity.luminance();
    RGB share[2];  // each child's part of the estimate
    for (int k = 0; k < 2; ++k) {
        uint32_t child = node.child[k];
        const LightTreeNode* inner = isLeaf(child) ? nullptr : &tree.node(child);
        uint32_t rep = inner ? inner->representative : leafLight(child);
        RGB intensity = intensityOf(tree, child);
        if (known && rep == node.representative) {
            n.child[k] = *known;
            n.child[k].hidden = inner && blocks(knownBlocker, kind, inner, 0);
            n.child[k].occluded = n.child[k].occluded || n.child[k].hidden;
        } else {
            // With knownOther, evaluated for the parent's estimate with the same known blocker.
            n.child[k] = knownOther ? *knownOther
                                    : evalChild(rep, intensity, kind, inner, boundShare(bound, nodeLum, intensity),
                                                knownBlocker);
            // A new blocker that hides the whole cluster: it leaves the cut.
            if (n.child[k].blocker != knownBlocker && blocks(n.child[k].blocker, kind, &node, 0))
                return culled(kind, ref);
        }
        share[k] = n.child[k].mgv * intensity;
        n.estimate += share[k];
    }
    if (n.child[0].hidden && n.child[1].hidden) return culled(kind, ref);  // both halves, by different blockers
    // Whether some representative's light is visible and another's occluded (a representative's ray that reaches
    // its light never has a blocker, so these are two different representatives).
    bool anyVisible = n.child[0].visible || n.child[1].visible;
    bool anyOccluded = n.child[0].occluded || n.child[1].occluded;
    if (settings_.estimateLevels == 2)
        estimateFromGrandchildren(node, tree, kind, bound, share, &n, &anyVisible, &anyOccluded);
    total_ += n.estimate;
    // Penumbra refinement: one representative visible and another occluded means the cluster straddles a shadow's
    // edge, where its visibility is the least certain part of its estimate; it and its children are refined down
    // to penumbrascale times the threshold (the bound criterion still holds for all).
    bool straddles = anyVisible && anyOccluded;
    n.penumbra = straddles ? kPenumbraGenerations : uint8_t(parentPenumbra > 0 ? parentPenumbra - 1 : 0);
    if (n.penumbra > 0) n.key = bound / settings_.penumbraScale;
    observer_.node(kind, ref, bound, n.estimate);
    push(n);
}

// estimatelevels 2: each inner child's share from its own two children's representatives instead (four in all).
// The new ray is the one the child would cast on entering the cut, so only nodes that stay in the final cut pay
// for it. Every term is still I M G V of a light of the cluster: the bound holds as it is.
template <class Obs>
void Cut<Obs>::estimateFromGrandchildren(const LightTreeNode& node, const LightTree& tree, VPLKind kind, float bound,
                                    const RGB share[2], CutNode* n, bool* anyVisible, bool* anyOccluded) {
    GrandchildReps grand;
    float nodeLum = node.intensity.luminance();
    n->estimate = RGB(0.f);
    for (int k = 0; k < 2; ++k) {
        uint32_t child = node.child[k];
        if (isLeaf(child) || n->child[k].hidden) {
            n->estimate += share[k];
            continue;
        }
        const LightTreeNode& c = tree.node(child);
        for (uint32_t g : c.child) {
            const LightTreeNode* gin = isLeaf(g) ? nullptr : &tree.node(g);
            uint32_t rep = gin ? gin->representative : leafLight(g);
            RGB intensity = intensityOf(tree, g);
            if (rep == c.representative) {
                n->estimate += n->child[k].mgv * intensity;
                continue;
            }
            grand.rep[k] = evalChild(rep, intensity, kind, gin, boundShare(bound, nodeLum, intensity),
                                     n->child[k].blocker);
            grand.known[k] = true;
            n->estimate += grand.rep[k].mgv * intensity;
            *anyVisible |= grand.rep[k].visible;
            *anyOccluded |= grand.rep[k].occluded;
        }
    }
    n->grandchildren = int32_t(s_.grandchildren.size());
    s_.grandchildren.push_back(grand);
}

template <class Obs>
void Cut<Obs>::refine() {
    while (!s_.heap.empty()) {
        const HeapEntry& top = s_.heap.front();
        if (top.key <= threshold() || st_.cutSize + int(s_.heap.size()) >= settings_.maxCutSize) break;
        CutNode n = s_.nodes[top.node];  // a copy: consider() appends to the nodes
        std::pop_heap(s_.heap.begin(), s_.heap.end());
        s_.heap.pop_back();
        total_ -= n.estimate;
        const LightTree& t = forest_.trees[n.kind];
        const LightTreeNode& node = t.node(n.ref);
        // A copy, as for the node: consider() appends to the grandchildren.
        GrandchildReps g = n.grandchildren >= 0 ? s_.grandchildren[size_t(n.grandchildren)] : GrandchildReps{};
        for (int k = 0; k < 2; ++k)
            consider(node.child[k], VPLKind(n.kind), t, &n.child[k], g.known[k] ? &g.rep[k] : nullptr, n.penumbra);
    }
}

template <class Obs>
RGB Cut<Obs>::finish(CutStats* stats) {
    st_.cutSize += int(s_.heap.size());
    st_.errorBound = skippedLeafBound_;
    for (const HeapEntry& e : s_.heap) st_.errorBound += s_.nodes[e.node].bound;
    // Refinement subtracts and re-adds estimates: clamp the rounding residue.
    RGB total(std::max(0.f, total_.r), std::max(0.f, total_.g), std::max(0.f, total_.b));
    st_.estimate = total.luminance();
    if (stats) *stats = st_;
    return total;
}

template <class Obs>
RGB runCut(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host, const LightcutSettings& settings,
           float absoluteFloor, const ShadingPoint& sp, CutStats* stats, Obs observer) {
    thread_local CutScratch scratch;  // reused across the shading points of a thread
    Cut<Obs> cut(vpls, forest, host, settings, absoluteFloor, sp, scratch, observer);
    cut.seed();
    cut.refine();
    return cut.finish(stats);
}

}  // namespace
}  // namespace lc
