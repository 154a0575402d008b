#include "integrator/lightcut.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "bounds/fast_bounds.h"
#include "bounds/material_bounds.h"
#include "integrator/vpl_generator.h"

namespace lc {

std::optional<SettingError> LightcutSettings::validate() const {
    if (estimateLevels != 1 && estimateLevels != 2)
        return SettingError{"estimatelevels", "\"estimatelevels\" must be 1 or 2"};
    if (!(penumbraScale > 0 && penumbraScale <= 1))
        return SettingError{"penumbrascale", "\"penumbrascale\" must be in (0, 1] (1 turns it off)"};
    if (!(adaptiveShadow >= 0 && adaptiveShadow < 1))
        return SettingError{"adaptiveshadow", "\"adaptiveshadow\" must be in [0, 1) (0 turns it off)"};
    if (!(maxError > 0) || !std::isfinite(maxError))
        return SettingError{"maxerror", "\"maxerror\" must be a positive number"};
    if (maxCutSize < 1) return SettingError{"maxcutsize", "\"maxcutsize\" must be >= 1"};
    if (!(minError >= 0) || !std::isfinite(minError))
        return SettingError{"minerror", "\"minerror\" must be a finite number >= 0"};
    if (treeSeed && *treeSeed < 0)
        return SettingError{"treeseed", "\"treeseed\" must be >= 0 (leave it out to use vplseed)"};
    if (treeSeed && representatives != RepresentativeChoice::Random)
        return SettingError{"treeseed", "\"treeseed\" only draws random representatives: add \"string "
                                        "representative\" \"random\""};
    return std::nullopt;
}

size_t LightForest::memoryBytes() const {
    size_t m = 0;
    for (const LightTree& t : trees) m += t.memoryBytes();
    return m;
}

LightForest LightForest::build(const VPLSet& vpls, TreeBuilder builder, uint64_t seed,
                               RepresentativeChoice choice) {
    auto t0 = std::chrono::steady_clock::now();
    LightForest f;
    for (int k = 0; k < kVPLKindCount; ++k)
        f.trees[size_t(k)] = LightTree::build(vpls, VPLKind(k), builder, seed, choice);
    f.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return f;
}

float clusterErrorBound(const ClusterInfo& c, VPLKind kind, const ShadingPoint& sp, float minDist2) {
    const SurfaceResponse& s = *sp.surface;
    float intensity = std::max(0.f, c.intensity.luminance());
    if (intensity == 0) return 0.f;
    if (kind == VPLKind::Directional) {
        // Light arrives from -travel direction: the cone of incident directions is the negated cone.
        // Widened by ~1e-6 rad for the rounding of the frame change (bounds/README.md).
        float cosHalf = c.cone.cosHalfAngle > -1 ? c.cone.cosHalfAngle - 1e-6f : -1.f;
        DirectionCone incident{s.frame().toLocal(-c.cone.axis), cosHalf};
        return materialBound(s.lobes(), s.woLocal(), incident) * intensity;
    }
    // The float fast paths of bounds/fast_bounds.h: never below the exact double bounds, a few 1e-6 above.
    Bounds3 fromLights = vectorsToPointFast(c.box, sp.p);  // p - y
    CosineBox cosines(fromLights);
    float g;
    switch (kind) {
        case VPLKind::Omni: g = 1; break;
        case VPLKind::Oriented: g = cosineBoundConeFast(cosines, c.cone); break;
        default: {
            // Spot: emission <= 1 inside the cone of emission cones, 0 outside.
            bool reachable = c.cone.cosHalfAngle <= -1 || cosines.maxCos(c.cone.axis) >= c.cone.cosHalfAngle;
            g = reachable ? 1.f : 0.f;
        }
    }
    if (g == 0) return 0.f;
    float d2 = std::max(minSquaredLengthFast(fromLights), minDist2);
    if (!(d2 > 0)) return kInfinity;
    const MaterialLobes& lobes = s.lobes();
    float m;
    if (lobes.isDiffuseOnly()) {
        // Lambertian: rho / pi times the largest cosine between the shading normal (on wo's side for the
        // reflection, the other side for the transmission) and the directions y - p = -(p - y).
        float woZ = s.woLocal().z;
        if (woZ == 0) return 0.f;  // the host's BSDFs are 0 for grazing wo
        Vec3 n = woZ > 0 ? s.frame().z : -s.frame().z;
        m = 0;
        if (lobes.diffuseReflectance > 0)
            m += lobes.diffuseReflectance * kInvPi * std::max(0.f, cosines.maxCos(-n));
        if (lobes.diffuseTransmittance > 0)
            m += lobes.diffuseTransmittance * kInvPi * std::max(0.f, cosines.maxCos(n));
    } else {
        // Glossy lobes: the exact bound over the box of directions in the shading frame (bounds/README.md: up
        // to 20x tighter at the 90th percentile than bounding the rotated box first), with float cosines.
        m = materialBoundFast(lobes, s.woLocal(), cosines, s.frame());
    }
    // 1e-5 relative covers the float rounding of the products.
    return m * g / d2 * intensity * (1 + 1e-5f);
}

namespace {
// A triangle that blocked one of the cut's shadow rays: its shadow volume from the ray's origin, and the side
// of the shading point's tangent plane the ray went to (the unit normal on that side). Only rays to that side
// start at that origin (ManyLightHost::visibleOrBlocker), so only clusters wholly on it can be culled.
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

// What the cut knows of one child of a node: its representative's unshadowed M G and visibility.
struct ChildRep {
    RGB mg;                   // M G at unit intensity of the child's representative
    float v = 0;              // its visibility: 1 or 0 from a shadow ray, or the adaptive test's ratio
    bool estimatedV = false;  // v is the ratio, not a ray
    int32_t blocker = -1;     // a triangle that blocked its ray (index into the cut's blockers), or -1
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
}  // namespace

RGB LightcutEvaluator::evaluate(const ShadingPoint& sp, CutStats* stats) const {
    CutStats st;
    // The cut's inner nodes, and a max-heap of them by key; both reuse their storage across shading points of
    // a thread.
    thread_local std::vector<CutNode> nodes;
    thread_local std::vector<HeapEntry> heap;
    thread_local std::vector<GrandchildReps> grandchildren;
    nodes.clear();
    heap.clear();
    grandchildren.clear();
    auto push = [&](const CutNode& n) {
        heap.push_back({n.key, uint32_t(nodes.size())});
        nodes.push_back(n);
        std::push_heap(heap.begin(), heap.end());
    };
    RGB total(0.f);
    float minDist2 = vpls_.minDist2;
    // Ward-style adaptive shadow testing (Ward 1994, as in many-lights.md): a representative whose cluster can
    // contribute at most `adaptiveShadow` times the current threshold gets the share of visible rays so far in
    // this cut instead of its own ray, once a few rays have been cast. Its error stays within its bound.
    constexpr int kMinTested = 4;
    int visibleRays = 0;
    float skippedLeafBound = 0;  // the unshadowed contributions of leaves whose ray was skipped
    auto threshold = [&] { return settings_.maxError * std::max(total.luminance(), absoluteFloor_); };
    // Triangles that blocked this cut's shadow rays: a cluster behind one of them, inside its shadow volume
    // from the ray's origin, is occluded as a whole (bounds/visibility_bounds.h) and leaves the cut with bound 0.
    thread_local std::vector<Blocker> blockers;
    blockers.clear();
    // Whether a blocker hides a tree node (or, with node null, one light): its box of positions, or for
    // directional lights its cone of directions toward the lights (the negated travel directions).
    auto blocks = [&](int32_t blocker, VPLKind kind, const LightTreeNode* node, uint32_t light) {
        if (blocker < 0) return false;
        Blocker& b = blockers[size_t(blocker)];
        if (kind == VPLKind::Directional) {
            Vec3 axis = node ? -node->coneAxis : -vpls_.lights[light].n;
            float cosHalf = node ? node->coneCos : 1.f;
            return coneOnSide(axis, cosHalf, b.side) && b.volume.blocksDirections(axis, cosHalf);
        }
        Bounds3 box = node ? node->box : Bounds3(vpls_.lights[light].p);
        return boxOnSide(box, sp.p, b.side) && b.hides(box, &st.patchProofs);
    };
    // M G of a light at unit intensity: dividing an estimate by the light's intensity would zero every channel
    // the light lacks for the whole cluster (found by the stress suite).
    auto unitMG = [&](uint32_t light) {
        const VPL& v = vpls_.lights[light];
        if (v.intensity.isBlack()) return RGB(0.f);
        VPL unit = v;
        unit.intensity = RGB(1.f);
        return vplUnshadowed(unit, sp, minDist2);
    };
    // The visibility of `light` (one shadow ray, or the ratio); `limit` bounds what depends on it. With
    // `wantBlocker`, a triangle that blocks the ray is kept in `blockers` (index in lastBlocker).
    bool lastEstimated = false;
    int32_t lastBlocker = -1;
    auto visibility = [&](uint32_t light, float limit, bool wantBlocker) {
        lastEstimated = false;
        lastBlocker = -1;
        if (settings_.adaptiveShadow > 0 && st.shadowRays >= kMinTested &&
            limit <= settings_.adaptiveShadow * threshold()) {
            st.shadowRaysSkipped++;
            lastEstimated = true;
            return float(visibleRays) / float(st.shadowRays);
        }
        st.shadowRays++;
        const VPL& v = vpls_.lights[light];
        bool visible;
        if (wantBlocker && settings_.occlusionCulling) {
            bool found = false;
            OccluderTriangle tri;
            visible = v.kind == VPLKind::Directional ? host_.visibleTowardOrBlocker(sp, -v.n, &tri, &found)
                                                     : host_.visibleOrBlocker(sp, v.p, &tri, &found);
            // The side of the tangent plane the ray went to (an origin is only shared on one side), where the
            // host's float test of that side cannot have come out the other way.
            Vec3 toLight = v.kind == VPLKind::Directional ? -v.n : v.p - sp.p;
            float side = dot(toLight, sp.ng);
            std::optional<ShadowVolume> volume;
            if (found && std::abs(side) > 1e-5f * length(toLight)) volume = ShadowVolume::make(tri.rayOrigin, tri);
            if (volume) {
                lastBlocker = int32_t(blockers.size());
                blockers.push_back({*volume, side > 0 ? sp.ng : -sp.ng, tri.patch, tri.rayOrigin, false, {}});
            }
        } else {
            visible = vplVisible(v, sp, host_);
        }
        visibleRays += visible;
        return visible ? 1.f : 0.f;
    };
    // M G and V of a child's representative `light`; `inner` is the child's node (null for a leaf). A child
    // behind `knownBlocker` (its parent's representative's blocker) needs no ray; an inner child's ray reports
    // its blocker for the culling of its subtree.
    auto evalChild = [&](uint32_t light, const RGB& intensity, VPLKind kind, const LightTreeNode* inner,
                         float limit, int32_t knownBlocker) {
        ChildRep c;
        c.mg = unitMG(light);
        if ((c.mg * intensity).isBlack()) return c;  // contributes nothing: no ray
        if (blocks(knownBlocker, kind, inner, light)) {
            c.blocker = knownBlocker;
            c.hidden = c.occluded = true;
            return c;
        }
        c.v = visibility(light, limit, inner != nullptr);
        c.estimatedV = lastEstimated;
        c.blocker = lastBlocker;
        c.hidden = inner && blocks(c.blocker, kind, inner, light);
        c.occluded = c.v == 0 || c.hidden;
        return c;
    };
    // A node entering the cut; `known` is what its parent found for its representative (null for a root),
    // `knownOther` (estimatelevels 2) what the parent found for its other child's representative, and
    // `parentPenumbra` the parent's penumbra generations.
    auto consider = [&](uint32_t ref, VPLKind kind, const LightTree& tree, const ChildRep* known,
                        const ChildRep* knownOther, uint8_t parentPenumbra) {
        st.nodesVisited++;
        if (isLeaf(ref)) {
            uint32_t light = leafLight(ref);
            const VPL& v = vpls_.lights[light];
            ChildRep c = known ? *known : evalChild(light, v.intensity, kind, nullptr, kInfinity, -1);
            RGB unshadowed = c.mg * v.intensity;
            float vis = c.v;
            if (c.estimatedV) {
                // A leaf's estimate must be its own (its error bound is 0): its ray, or the ratio counted in
                // the error bound.
                vis = visibility(light, unshadowed.luminance(), false);
                if (lastEstimated) skippedLeafBound += unshadowed.luminance();
            }
            total += unshadowed * vis;
            st.cutSize++;
            return;
        }
        if (known && known->hidden) {  // proven occluded when its parent was evaluated
            st.clustersCulled++;
            return;
        }
        const LightTreeNode& node = tree.node(ref);
        // The children's records are needed below, after the bound: start loading them now (they are the
        // cut's cache misses: trees and VPLs are megabytes, visited in no memory order).
        for (uint32_t child : node.child)
            __builtin_prefetch(isLeaf(child) ? static_cast<const void*>(&vpls_.lights[leafLight(child)])
                                             : static_cast<const void*>(&tree.node(child)));
        ClusterInfo info{node.box, node.intensity, {node.coneAxis, node.coneCos}, node.representative};
        float bound = clusterErrorBound(info, kind, sp, minDist2);
        if (bound == 0) return;  // no light of the cluster reaches sp: dropped without a ray
        int32_t knownBlocker = known ? known->blocker : -1;
        if (blocks(knownBlocker, kind, &node, 0)) {
            st.clustersCulled++;
            return;
        }
        CutNode n{bound, bound, ref, uint8_t(kind), 0, RGB(0.f), {}};
        float nodeLum = node.intensity.luminance();
        auto intensityOf = [&](uint32_t r) {
            return isLeaf(r) ? vpls_.lights[leafLight(r)].intensity : tree.node(r).intensity;
        };
        // A subcluster of intensity I contributes at most the node's bound times its share of the intensity.
        auto boundShare = [&](const RGB& intensity) {
            float lum = std::max(0.f, intensity.luminance());
            return nodeLum > 0 ? bound * std::min(1.f, lum / nodeLum) : bound;
        };
        RGB share[2];  // each child's part of the estimate
        for (int k = 0; k < 2; ++k) {
            uint32_t child = node.child[k];
            const LightTreeNode* inner = isLeaf(child) ? nullptr : &tree.node(child);
            uint32_t rep = inner ? inner->representative : leafLight(child);
            RGB intensity = intensityOf(child);
            if (known && rep == node.representative) {
                n.child[k] = *known;
                n.child[k].hidden = inner && blocks(knownBlocker, kind, inner, 0);
                n.child[k].occluded = n.child[k].occluded || n.child[k].hidden;
            } else {
                // With knownOther, evaluated for the parent's estimate with the same known blocker.
                n.child[k] = knownOther
                                 ? *knownOther
                                 : evalChild(rep, intensity, kind, inner, boundShare(intensity), knownBlocker);
                // A new blocker that hides the whole cluster: it leaves the cut.
                if (n.child[k].blocker != knownBlocker && blocks(n.child[k].blocker, kind, &node, 0)) {
                    st.clustersCulled++;
                    return;
                }
            }
            share[k] = n.child[k].mg * intensity * n.child[k].v;
            n.estimate += share[k];
        }
        if (n.child[0].hidden && n.child[1].hidden) {  // both halves proven occluded, by different blockers
            st.clustersCulled++;
            return;
        }
        // Whether some representative's light is visible and another's occluded (a representative's ray that
        // reaches its light never has a blocker, so these are two different representatives).
        bool anyVisible = n.child[0].v > 0 || n.child[1].v > 0;
        bool anyOccluded = n.child[0].occluded || n.child[1].occluded;
        if (settings_.estimateLevels == 2) {
            // Each inner child's share from its own two children's representatives instead (four in all). The
            // new ray is the one the child would cast on entering the cut, so only nodes that stay in the final
            // cut pay for it. Every term is still I M G V of a light of the cluster: the bound holds as it is.
            GrandchildReps grand;
            n.estimate = RGB(0.f);
            for (int k = 0; k < 2; ++k) {
                uint32_t child = node.child[k];
                if (isLeaf(child) || n.child[k].hidden) {
                    n.estimate += share[k];
                    continue;
                }
                const LightTreeNode& c = tree.node(child);
                for (uint32_t g : c.child) {
                    const LightTreeNode* gin = isLeaf(g) ? nullptr : &tree.node(g);
                    uint32_t rep = gin ? gin->representative : leafLight(g);
                    RGB intensity = intensityOf(g);
                    if (rep == c.representative) {
                        n.estimate += n.child[k].mg * intensity * n.child[k].v;
                        continue;
                    }
                    grand.rep[k] = evalChild(rep, intensity, kind, gin, boundShare(intensity), n.child[k].blocker);
                    grand.known[k] = true;
                    n.estimate += grand.rep[k].mg * intensity * grand.rep[k].v;
                    anyVisible |= grand.rep[k].v > 0;
                    anyOccluded |= grand.rep[k].occluded;
                }
            }
            n.grandchildren = int32_t(grandchildren.size());
            grandchildren.push_back(grand);
        }
        total += n.estimate;
        // Penumbra refinement: one representative visible and another occluded means the cluster straddles a
        // shadow's edge, where its visibility is the least certain part of its estimate; it and its children
        // are refined down to penumbrascale times the threshold (the bound criterion still holds for all).
        bool straddles = anyVisible && anyOccluded;
        n.penumbra = straddles ? kPenumbraGenerations : uint8_t(parentPenumbra > 0 ? parentPenumbra - 1 : 0);
        if (n.penumbra > 0) n.key = bound / settings_.penumbraScale;
        push(n);
    };
    for (int k = 0; k < kVPLKindCount; ++k) {
        const LightTree& t = forest_.trees[size_t(k)];
        if (!t.empty()) consider(t.root(), VPLKind(k), t, nullptr, nullptr, 0);
    }
    while (!heap.empty()) {
        const HeapEntry& top = heap.front();
        if (top.key <= threshold() || st.cutSize + int(heap.size()) >= settings_.maxCutSize) break;
        CutNode n = nodes[top.node];  // a copy: consider() appends to `nodes`
        std::pop_heap(heap.begin(), heap.end());
        heap.pop_back();
        total -= n.estimate;
        const LightTree& t = forest_.trees[n.kind];
        const LightTreeNode& node = t.node(n.ref);
        // A copy, as for the node: consider() appends to `grandchildren`.
        GrandchildReps g = n.grandchildren >= 0 ? grandchildren[size_t(n.grandchildren)] : GrandchildReps{};
        for (int k = 0; k < 2; ++k)
            consider(node.child[k], VPLKind(n.kind), t, &n.child[k], g.known[k] ? &g.rep[k] : nullptr, n.penumbra);
    }
    st.cutSize += int(heap.size());
    st.errorBound = skippedLeafBound;
    for (const HeapEntry& e : heap) st.errorBound += nodes[e.node].bound;
    // Refinement subtracts and re-adds estimates: clamp the rounding residue.
    total = RGB(std::max(0.f, total.r), std::max(0.f, total.g), std::max(0.f, total.b));
    st.estimate = total.luminance();
    if (stats) *stats = st;
    return total;
}

}  // namespace lc
