// The gather tree of one pixel (Multidimensional Lightcuts, Walter et al. 2006): a binary tree over the pixel's
// gather points whose inner nodes are clusters with summed strength, the bounding box of their positions, the
// cube map of their material bounds (bounds/cube_map_bounds.h: the texel-wise maximum of their points') and a
// representative point drawn in proportion to strength (luminance), so that the estimate
// S_G I_L M G V(rep pair) is unbiased over the draws (fixed, as in the paper, or drawn per light cluster:
// representativeFor). Built top-down, splitting at the median of the widest of position, shading normal, (for
// glossy points) mirror direction, material scale and time instant, directions, scale and time as lengths of a
// fraction of the scene's size (public codes: the scene diagonal / 8).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/rng.h"
#include "bounds/cube_map_bounds.h"
#include "integrator/light_tree.h"
#include "integrator/many_light_host.h"

namespace lc {

struct GatherTreeNode {
    Bounds3 box;              // positions of the cluster's points
    RGB strength;             // sum of the points' strengths
    uint32_t representative;  // index into the points
    float firstShare;         // child[0]'s share of the strength (luminance): the odds of its side in a draw
    float extent;             // the diagonal of its points' split coordinates: positions, directions as lengths
    float normalSpread;       // the diagonal of the box of its points' shading normals
    float glossSpread;        // that of their mirror directions over their lobes' roughness (0: all diffuse)
    float materialSpread;     // (largest - smallest) / largest of their materials' scales (textures' edges)
    uint32_t child[2];        // a node index, or kLeafBit | point index (light_tree.h's encoding)
};

class GatherTree {
  public:
    // Builds the tree over the points of `points` with a nonzero strength and a surface (the others add nothing).
    // `directionScale`: the length a unit of direction counts as when choosing splits. `seed` draws the
    // representatives. The maps are those of `cube` (nullptr: no maps; the bounds then take every direction).
    void build(const std::vector<GatherPoint>& points, const CubeMapGeometry* cube, float directionScale,
               uint64_t seed);

    bool empty() const { return leafCount_ == 0; }
    size_t leafCount() const { return leafCount_; }
    // The root: a node, or a leaf when the tree has one point.
    uint32_t root() const { return root_; }
    const GatherTreeNode& node(uint32_t i) const { return nodes_[i]; }
    size_t nodeCount() const { return nodes_.size(); }
    // The cube map of a node or a leaf (texelCount() floats).
    const float* texels(uint32_t ref) const;
    // A node's or a leaf's box, strength and representative point.
    Bounds3 box(uint32_t ref) const;
    RGB strength(uint32_t ref) const;
    uint32_t representative(uint32_t ref) const { return isLeaf(ref) ? leafLight(ref) : nodes_[ref].representative; }
    // A representative drawn afresh for `key` (mdlc: the light cluster's representative): from the node down,
    // each child in proportion to its strength, with a coin that depends only on the key and the node. So for
    // every key it is drawn in proportion to strength (unbiased), and a child that holds its parent's draw draws
    // the same point (the refinement reuses the pair's ray), while pairs with different light clusters draw
    // different points: their errors do not add up as those of one fixed point do.
    uint32_t representativeFor(uint32_t ref, uint64_t key) const;
    // The child (0 or 1) of node `ref` that representativeFor(ref, key) descends into.
    int drawnChild(uint32_t ref, uint64_t key) const {
        return drawCoin(ref, key) < nodes_[ref].firstShare ? 0 : 1;
    }
    // Every point once, boxes and strengths add up, representatives in their subtree, maps dominate their
    // children's, per-instant strengths add up: "" or the first violation (tests).
    std::string validate() const;

    // --- Time instants (Multidimensional lightcuts, section 5) ---
    // Whether the points lie at more than one instant; if so every node keeps its strength per instant.
    bool multiInstant() const { return multiInstant_; }
    struct InstantStrength {
        uint32_t instant;
        RGB strength;
    };
    // A leaf's instant and strength, or in a multi-instant tree a node's strengths per instant present in it, in
    // instant order. (In a tree whose points share one instant, commonInstant() and strength() say it all.)
    std::pair<const InstantStrength*, size_t> instants(uint32_t ref) const;
    int commonInstant() const { return empty() ? 0 : int(leafInstant_[order_[0]].instant); }
    // representativeFor among the points of instant t only (in proportion to their strengths); the same as
    // representativeFor when the points share one instant. The node must hold points of instant t.
    uint32_t representativeForAt(uint32_t ref, uint64_t key, int t) const;

  private:
    RGB strengthAt(uint32_t ref, int t) const;
    void mergeInstants(uint32_t index, uint32_t c0, uint32_t c1);
    static float drawCoin(uint32_t ref, uint64_t key) {
        return float(mixBits(key ^ (uint64_t(ref) * 0x9E3779B97F4A7C15ULL)) >> 40) * 0x1p-24f;
    }
    uint32_t buildRange(uint32_t begin, uint32_t end, uint64_t seed);
    const std::vector<GatherPoint>* points_ = nullptr;
    const CubeMapGeometry* cube_ = nullptr;
    size_t leafCount_ = 0;
    uint32_t root_ = 0;
    std::vector<uint32_t> order_;        // the active points, reordered by the build
    std::vector<std::array<float, 11>> keys_;    // each point's split coordinates (gather_tree.cpp)
    std::vector<std::array<float, 7>> angular_;  // its normal, mirror direction / roughness and material scale
    std::vector<GatherTreeNode> nodes_;
    std::vector<float> leafTexels_;      // point i's map at i * texelCount() (points not in the tree: unused)
    std::vector<float> nodeTexels_;      // node i's map at i * texelCount()
    bool multiInstant_ = false;
    std::vector<InstantStrength> leafInstant_;                 // point i's instant and strength
    std::vector<std::pair<uint32_t, uint32_t>> instantRange_;  // node i's entries in nodeInstants_ (first, count)
    std::vector<InstantStrength> nodeInstants_;
    std::vector<InstantStrength> mergeScratch_;
};

}  // namespace lc
