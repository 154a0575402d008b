// Light trees (Lightcuts section 4.2): a binary tree per VPL kind whose inner nodes are clusters with a
// summed intensity, bounds of their lights' positions and directions, and a representative light: one of the
// children's representatives, drawn in proportion to intensity (the paper) or the one nearer the cluster's
// mean. Leaves are the VPLs themselves (no node storage), so a tree of n lights keeps n - 1 nodes of 64 bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bounds/geometric_bounds.h"
#include "integrator/vpl.h"

namespace lc {

struct alignas(64) LightTreeNode {
    Bounds3 box;               // positions of the cluster's lights (unused for Directional)
    RGB intensity;             // sum of the lights' intensities
    Vec3 coneAxis;             // Oriented: normals; Spot: emission cones; Directional: travel directions
    float coneCos = 1;
    uint32_t representative;   // index into VPLSet::lights
    uint32_t child[2];         // a node index, or kLeafBit | light index
};
static_assert(sizeof(LightTreeNode) == 64, "a light tree node should fill one cache line");

constexpr uint32_t kLeafBit = 0x80000000u;
inline bool isLeaf(uint32_t ref) { return ref & kLeafBit; }
inline uint32_t leafLight(uint32_t ref) { return ref & ~kLeafBit; }
inline uint32_t makeLeafRef(uint32_t light) { return light | kLeafBit; }

// What the cut algorithm needs of a node or a leaf.
struct ClusterInfo {
    Bounds3 box;
    RGB intensity;
    DirectionCone cone;
    uint32_t representative;
};

// How an inner node's representative is chosen among its two children's representatives.
enum class RepresentativeChoice {
    Random,   // in proportion to luminance (Lightcuts 4.2): unbiased over tree builds (treeseed)
    Central,  // the one nearer the cluster's luminance-weighted mean position and normal: deterministic
};

enum class TreeBuilder {
    TopDown,   // median split on the longest axis of positions (and scaled normals)
    BottomUp,  // greedy agglomeration by the paper's metric, locally ordered (Meister & Bittner 2018)
};

// Light tree references (a node, or kLeafBit | light) with no light: a cluster without lights at an instant.
constexpr uint32_t kNoLight = ~0u;

class LightTree {
  public:
    LightTree() = default;
    // Builds the tree over the lights of `kind` in `vpls` (none: an empty tree) of time instant `instant`, or
    // of every instant for kAllInstants. `seed` drives the choice of representatives
    // (RepresentativeChoice::Random). Parallel over subtrees. A tree over all of several instants also keeps
    // per-instant clusters (below).
    static constexpr int kAllInstants = -1;
    static LightTree build(const VPLSet& vpls, VPLKind kind, TreeBuilder builder, uint64_t seed,
                           RepresentativeChoice choice, int instant = kAllInstants);

    VPLKind kind() const { return kind_; }
    bool empty() const { return lightCount_ == 0; }
    size_t lightCount() const { return lightCount_; }
    uint32_t root() const { return root_; }
    const LightTreeNode& node(uint32_t i) const { return nodes_[i]; }
    size_t nodeCount() const { return nodes_.size(); }
    ClusterInfo info(uint32_t ref, const VPLSet& vpls) const;
    size_t memoryBytes() const {
        return nodes_.size() * sizeof(LightTreeNode) + instantRange_.size() * sizeof(instantRange_[0]) +
               instantClusters_.size() * sizeof(InstantCluster) + maxInstantIntensity_.size() * sizeof(RGB);
    }
    int depth() const;
    // Checks the invariants (every light once, intensities add up, boxes and cones contain the children,
    // representatives are leaves of their subtree, per instant too); returns "" or the first violation.
    std::string validate(const VPLSet& vpls) const;

    // --- Per-instant clusters (Multidimensional lightcuts, section 5: time) ---
    // A tree over several instants' lights keeps, per node and instant t, the intensity of its lights of instant
    // t and a representative among them, drawn as the node's own is; a gather point of instant t meets only
    // those. Its bounds take the maximum over instants (the sum would over-refine about instants-fold). A tree
    // of one instant answers with the node itself. light_tree_instants.cpp.
    bool perInstant() const { return !instantRange_.empty(); }
    // The lights of instant t in cluster ref: their intensity, and their representative (kNoLight: none).
    RGB intensityAt(uint32_t ref, int t, const VPLSet& vpls) const;
    uint32_t representativeAt(uint32_t ref, int t, const VPLSet& vpls) const;
    // The per-channel maximum over instants of intensityAt: what bounds a pair whose points span instants.
    RGB maxInstantIntensity(uint32_t ref, const VPLSet& vpls) const;

  private:
    friend class LightTreeBuilder;
    struct InstantCluster {
        RGB intensity;
        uint32_t instant;
        uint32_t representative;
    };
    const InstantCluster* findInstant(uint32_t node, int t) const;
    void buildInstantClusters(const VPLSet& vpls, uint64_t seed, RepresentativeChoice choice);
    std::string validateInstants(const VPLSet& vpls) const;

    VPLKind kind_ = VPLKind::Omni;
    int instant_ = kAllInstants;  // the instant whose lights it holds, or all
    size_t lightCount_ = 0;
    uint32_t root_ = 0;
    std::vector<LightTreeNode> nodes_;
    // Per inner node i, its instants' clusters in instant order (first index into instantClusters_, count), and
    // the per-channel maximum of their intensities. Empty unless the tree spans several instants.
    std::vector<std::pair<uint32_t, uint32_t>> instantRange_;
    std::vector<InstantCluster> instantClusters_;
    std::vector<RGB> maxInstantIntensity_;
};

// The paper's cluster metric I_C (alpha_C^2 + c^2 (1 - cos beta_C)^2) (Lightcuts 4.2), with alpha_C the box
// diagonal, beta_C the normal cone's half-angle and c the scene scale (0 for Omni and Directional, where
// Directional uses the cone alone).
float clusterMetric(VPLKind kind, const Bounds3& box, const DirectionCone& cone, float intensity, float c);

}  // namespace lc
