// Cut selection (Lightcuts section 4.3): start from the roots of the light trees, repeatedly refine the node
// with the largest error bound until every bound is below a fraction of the running estimate (Weber's law)
// or the cut reaches its maximum size. Parameters: LightcutSettings below (docs/lightcuts.md has the full table).
//
// A cluster's estimate is the sum over its two children of I_child * M G V(child's representative), one
// shadow ray per child: the paper's M G V I_C taken at two points of the cluster (Walter et al. 2005 use one).
// The node's own representative is one of the two, so its parent's ray is reused and a refinement still casts
// one new ray per inner child. The estimate stays within [0, bound], so the error bound holds as in the
// paper. On 128x128 whole images (100k VPLs, maxerror 0.02) it put 98.8% of the Cornell box's pixels within
// 2% of vpl, against 82.5% with one representative (docs/lightcuts.md). With estimatelevels 2 each inner
// child's share comes from its own two children's representatives instead; the new ray is the one that child
// casts on entering the cut, kept and reused then, so the estimate costs one more ray per node of the final cut.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "integrator/light_tree.h"
#include "integrator/many_light_host.h"
#include "integrator/settings.h"
#include "integrator/vpl.h"

namespace lc {

struct LightcutSettings {
    float maxError = 0.02f;
    int maxCutSize = 1000;
    float minError = 1e-4f;
    TreeBuilder builder = TreeBuilder::BottomUp;
    RepresentativeChoice representatives = RepresentativeChoice::Central;
    std::optional<int> treeSeed;  // absent: the VPL seed
    float adaptiveShadow = 0;
    bool occlusionCulling = true;
    float penumbraScale = 0.25f;  // (0, 1]: 1 refines penumbra nodes like any other
    int estimateLevels = 1;       // 1: a node's estimate from its children's representatives; 2: grandchildren's

    template <class Self, class Visitor>
    static void describe(Self& s, Visitor& v) {
        v.real("maxerror", s.maxError, "relative error threshold against the running estimate's luminance");
        v.integer("maxcutsize", s.maxCutSize, "largest cut per shading point");
        v.real("minerror", s.minError,
               "absolute floor of the threshold, relative to the image's mean unshadowed estimate (dark and "
               "shadowed points stop refining)");
        v.choice("treebuilder", s.builder, Choices<TreeBuilder>{{"bottomup", TreeBuilder::BottomUp},
                                                                {"topdown", TreeBuilder::TopDown}},
                 "light tree builder (light_tree.h); bottom-up gives ~40% smaller cuts on the benchmark scenes");
        v.choice("representative", s.representatives,
                 Choices<RepresentativeChoice>{{"central", RepresentativeChoice::Central},
                                               {"random", RepresentativeChoice::Random}},
                 "central: each node keeps the child representative nearer its luminance-weighted mean "
                 "(deterministic); random: drawn in proportion to luminance (the paper's; unbiased over tree "
                 "builds)");
        v.optionalInteger("treeseed", s.treeSeed, "vplseed",
                          "seed of the random representatives' draw (the VPLs stay those of vplseed)");
        v.real("adaptiveshadow", s.adaptiveShadow,
               "Ward-style adaptive shadow test (0: off): a representative whose cluster can add at most this "
               "fraction of the threshold gets the cut's visibility ratio so far instead of a shadow ray");
        v.boolean("occlusionculling", s.occlusionCulling,
                  "a cluster wholly inside the shadow volume of a triangle that blocked one of the cut's rays "
                  "(directional lights: its cone of directions) is occluded: V = 0, bound 0, no more rays");
        v.real("penumbrascale", s.penumbraScale,
               "a node whose representatives disagree on visibility, and its children, are refined to this "
               "fraction of the threshold (1: off)");
        v.integer("estimatelevels", s.estimateLevels,
                  "1: a node's estimate from its two children's representatives; 2: from its four "
                  "grandchildren's (more accurate; same bounds)");
    }
    std::optional<SettingError> validate() const;
    // The seed of the representatives' draw: treeseed, or the VPL seed when it is absent.
    uint64_t treeSeedOr(int vplSeed) const { return uint64_t(treeSeed ? *treeSeed : vplSeed); }
};

// The checks of the thresholds lightcuts and mdlc share: maxerror > 0, maxcutsize >= 1, minerror >= 0, finite.
std::optional<SettingError> validateCutThresholds(float maxError, int maxCutSize, float minError);

// What one cut cost and how good it is, per shading point.
struct CutStats {
    int cutSize = 0;        // nodes in the final cut
    int shadowRays = 0;     // visibility queries cast
    int shadowRaysSkipped = 0;  // representatives given the visibility ratio instead (adaptiveshadow)
    int nodesVisited = 0;   // nodes and leaves the cut evaluated (culled ones included)
    int clustersCulled = 0;  // clusters (or lights) found wholly behind a blocking triangle: V = 0, no ray
    int patchProofs = 0;     // clusters (or lights) proven hidden by a blocker's patch, not by the triangle alone
    float errorBound = 0;   // sum of the final cut's error bounds (luminance)
    float estimate = 0;     // luminance of the result
};

// The light trees of a VPL set, one per kind: over the lights of one time instant, or of all (mdlc).
struct LightForest {
    std::array<LightTree, kVPLKindCount> trees;
    double buildSeconds = 0;
    size_t memoryBytes() const;
    static LightForest build(const VPLSet& vpls, TreeBuilder builder, uint64_t seed, RepresentativeChoice choice,
                             int instant = LightTree::kAllInstants);
};

// The error bound M^u G^u |I_C| (luminance) of a cluster at a shading point; 0 when no light of the cluster
// can contribute (behind the surface, outside every cone). +inf when the point lies inside the cluster.
float clusterErrorBound(const ClusterInfo& cluster, VPLKind kind, const ShadingPoint& sp, float minDist2);

// What one cut did, node by node: for tests that hold every node to its bound and check every culled cluster
// against rays (tests/cuts/). Refs are a tree's node references (light_tree.h: isLeaf, leafLight).
class CutObserver {
  public:
    virtual ~CutObserver() = default;
    // An inner node entered the cut with this error bound (luminance) and estimate (before any refinement); a
    // node whose bound is 0 (no light of it can reach the point) is reported too, and dropped.
    virtual void node(VPLKind kind, uint32_t ref, float bound, const RGB& estimate) = 0;
    // A node, or a leaf, was proven hidden by occlusion culling: it adds nothing and no ray was cast for it.
    virtual void culled(VPLKind kind, uint32_t ref) = 0;
};

class LightcutEvaluator {
  public:
    LightcutEvaluator(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host,
                      const LightcutSettings& settings, float absoluteFloor)
        : vpls_(vpls), forest_(forest), host_(host), settings_(settings), absoluteFloor_(absoluteFloor) {}
    // Radiance reflected toward sp.wo from all VPLs, approximated by a cut.
    RGB evaluate(const ShadingPoint& sp, CutStats* stats) const;
    // The same cut, reporting its nodes and culled clusters to `observer` (tests; compiled apart, cut_impl.h).
    RGB evaluate(const ShadingPoint& sp, CutStats* stats, CutObserver& observer) const;

  private:
    const VPLSet& vpls_;
    const LightForest& forest_;
    const ManyLightHost& host_;
    LightcutSettings settings_;
    float absoluteFloor_;
};

}  // namespace lc
