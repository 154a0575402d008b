// Multidimensional lightcuts (Walter, Arbree, Bala, Greenberg 2006): one cut per pixel in the implicit product
// of the pixel's gather tree (gather_tree.h) and the light trees. A node of the product is a pair
// (gather cluster G, light cluster L) whose estimate is S_G I_L M G V at its representative pair (one shadow
// ray), and whose error bound is |S_G I_L| M^u G^u (V^u = 1): G^u over the Minkowski sum of the two boxes
// (every vector from a gather point to a light lies in [l_min - g_max, l_max - g_min]), M^u from the gather
// cluster's cube map of material bounds over the directions of that set (bounds/cube_map_bounds.h). A gather
// leaf takes the per-point bounds of lightcuts (lightcut.h: clusterErrorBound), which are tighter. Refinement
// pops the pair of largest bound, splits one side (MdlcSettings::splitRule), and the child sharing its parent's
// representative pair reuses its value; it stops when every bound is below maxerror times the pixel's running
// estimate (or the absolute floor), or the cut holds maxcutsize pairs. Parameters: docs/mdlc.md.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "bounds/cube_map_bounds.h"
#include "integrator/gather_tree.h"
#include "integrator/lightcut.h"

namespace lc {

// Which side of a pair a refinement splits.
enum class SplitRule {
    LargerBox,  // the side with the larger box diagonal, the other when that one is a leaf (the paper's rule)
    Alternate,  // the larger box, but never more than 4 light splits in a row along a path when the gather side
                // can split (one public code's rule, kept for comparison)
    SmallerBound,  // the side whose two children have the smaller sum of error bounds (two more bounds per pair)
    LargerExtent,  // as LargerBox, with the gather cluster's size taken over its split coordinates (positions,
                   // and normals and mirror directions as lengths: gather_tree.h), so clusters of points on
                   // differently facing surfaces split first
    LargerAngle,   // the side across which the pair's term changes more, as angles seen across the clusters'
                   // distance: the light box's, against the gather box's plus its normals' spread, its glossy
                   // lobes' peaks' spread in lobe widths and its materials' relative spread (product_cut.cpp)
};

// How a gather cluster's representative point is chosen.
enum class GatherRepresentative {
    Fixed,     // one point per cluster, drawn at build time in proportion to strength (the paper's)
    PerLight,  // drawn in proportion to strength for each light cluster it is paired with (GatherTree::
               // representativeFor): the pairs' errors no longer share one point's
};

struct MdlcSettings {
    float maxError = 0.004f;
    int maxCutSize = 4000;
    float minError = 1e-4f;
    int cubeResolution = 4;
    SplitRule splitRule = SplitRule::LargerAngle;
    GatherRepresentative gatherRepresentative = GatherRepresentative::PerLight;
    TreeBuilder builder = TreeBuilder::BottomUp;
    RepresentativeChoice representatives = RepresentativeChoice::Central;

    template <class Self, class Visitor>
    static void describe(Self& s, Visitor& v) {
        v.real("maxerror", s.maxError, "relative error threshold against the pixel's running estimate (luminance)");
        v.integer("maxcutsize", s.maxCutSize, "largest cut per pixel, in (gather cluster, light cluster) pairs");
        v.real("minerror", s.minError,
               "absolute floor of the threshold, relative to the image's mean unshadowed estimate times the "
               "pixel's film weight");
        v.integer("cuberesolution", s.cubeResolution,
                  "texels per face side of the gather clusters' cube maps of material bounds (6 r^2 texels)");
        v.choice("splitrule", s.splitRule,
                 Choices<SplitRule>{{"largerbox", SplitRule::LargerBox},
                                    {"alternate", SplitRule::Alternate},
                                    {"smallerbound", SplitRule::SmallerBound},
                                    {"largerextent", SplitRule::LargerExtent},
                                    {"largerangle", SplitRule::LargerAngle}},
                 "which side of a pair a refinement splits: largerangle (the side across which the pair's term "
                 "changes more, docs/mdlc.md), largerbox (the paper's), largerextent, alternate, smallerbound");
        v.choice("gatherrepresentative", s.gatherRepresentative,
                 Choices<GatherRepresentative>{{"perlight", GatherRepresentative::PerLight},
                                               {"fixed", GatherRepresentative::Fixed}},
                 "a gather cluster's representative point: drawn in proportion to strength for each light "
                 "cluster it meets, or once per cluster (the paper's)");
        v.choice("treebuilder", s.builder, Choices<TreeBuilder>{{"bottomup", TreeBuilder::BottomUp},
                                                                {"topdown", TreeBuilder::TopDown}},
                 "light tree builder, as for lightcuts");
        v.choice("representative", s.representatives,
                 Choices<RepresentativeChoice>{{"central", RepresentativeChoice::Central},
                                               {"random", RepresentativeChoice::Random}},
                 "light tree representatives, as for lightcuts (the gather tree's are always drawn in proportion "
                 "to strength)");
    }
    std::optional<SettingError> validate() const;
};

// What one pixel's cut cost.
struct PairCutStats {
    int pairs = 0;          // pairs in the final cut
    int gatherPoints = 0;   // points in the pixel's gather tree
    int shadowRays = 0;
    int nodesVisited = 0;   // pairs evaluated
    int gatherSplits = 0, lightSplits = 0;  // refinements by the side they split
    float errorBound = 0;   // sum of the final cut's error bounds (luminance, in the pixel's weighted sum)
};

// The error bound of a pair (luminance): a gather cluster (box, strength, cube map) and a light cluster of
// `kind`. 0 when no light of the cluster can reach any point of it; +inf when minDist2 is 0 and the sets meet.
float pairErrorBound(const Bounds3& gatherBox, const RGB& gatherStrength, const float* gatherTexels,
                     const CubeMapGeometry& cube, const ClusterInfo& light, VPLKind kind, float minDist2);

// Time instants (section 5 of the paper; docs/mdlc.md): the sum over instants t of S_G(t) I_L(t) of gather cluster
// g and light cluster l (tree references), the intensity term of their pair's bound: exact in the instants, as a
// point meets only its instant's lights. With one instant, S_G I_L.
RGB instantPairWeight(const GatherTree& gather, uint32_t g, const LightTree& light, uint32_t l,
                      const VPLSet& vpls);

class ProductCutEvaluator {
  public:
    ProductCutEvaluator(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host,
                        const MdlcSettings& settings, float absoluteFloor);
    // The sum over `points` of strength x reflected radiance from all VPLs, approximated by one cut in the
    // product of their gather tree and the light trees. weightSum: the film weight of the pixel's samples (the
    // absolute floor is per unit weight); seed: the gather representatives' draw.
    RGB evaluate(const std::vector<GatherPoint>& points, double weightSum, uint64_t seed, PairCutStats* stats) const;
    const CubeMapGeometry& cube() const { return cube_; }

  private:
    const VPLSet& vpls_;
    const LightForest& forest_;
    const ManyLightHost& host_;
    MdlcSettings settings_;
    float absoluteFloor_;
    float directionScale_;
    CubeMapGeometry cube_;
};

}  // namespace lc
