#include "integrator/gather_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "base/rng.h"

namespace lc {

namespace {

// The 11 coordinates a split compares: position, shading normal, mirror direction, the material's scale (its
// lobes' summed reflectances) and the time instant, the directions, the scale and time as lengths; the mirror
// direction counts in proportion to gloss (1 - the sharpest reflection lobe's roughness), 0 for diffuse points,
// so glossy points with different highlights part first, and points across a texture's edges part as soon as
// those across an edge of the geometry. Moving geometry already parts its instants by position; the time key only
// parts points the other keys cannot tell apart, as a tie-break: an instant counts as kInstantLength direction
// units (about a pixel's footprint at 512x512).
using SplitKey = std::array<float, 11>;
constexpr float kInstantLength = 1e-3f;

// The sum of a point's lobes' reflectances (and otherMax): how bright its material is, for the split.
float materialScale(const MaterialLobes& lobes) {
    float m = lobes.diffuseReflectance + lobes.diffuseTransmittance + lobes.otherMax;
    for (int i = 0; i < lobes.microfacetCount; ++i) m += lobes.microfacet[i].scale;
    return std::isfinite(m) ? m : 0.f;
}

// With it, what the spreads of GatherTreeNode take: the normal, the mirror direction over the sharpest
// reflection lobe's roughness (how far the lobe's peak moves, in lobe widths; 0 for diffuse points), the scale.
SplitKey splitKey(const GatherPoint& g, float directionScale, std::array<float, 7>* angular) {
    SplitKey k{};
    angular->fill(0.f);
    const ShadingPoint& sp = g.sp;
    k[0] = sp.p.x, k[1] = sp.p.y, k[2] = sp.p.z;
    k[3] = sp.ns.x * directionScale, k[4] = sp.ns.y * directionScale, k[5] = sp.ns.z * directionScale;
    (*angular)[0] = sp.ns.x, (*angular)[1] = sp.ns.y, (*angular)[2] = sp.ns.z;
    const MaterialLobes& lobes = sp.surface->lobes();
    float alpha = 1;
    for (int i = 0; i < lobes.microfacetCount; ++i)
        if (!lobes.microfacet[i].transmission)
            alpha = std::min({alpha, lobes.microfacet[i].alphaX, lobes.microfacet[i].alphaY});
    if (alpha < 1 && !sp.inMedium()) {
        Vec3 mirror = reflect(sp.wo, Vec3(sp.ns.x, sp.ns.y, sp.ns.z));
        float w = (1 - alpha) * directionScale;
        k[6] = mirror.x * w, k[7] = mirror.y * w, k[8] = mirror.z * w;
        float inv = 1 / std::max(alpha, 1e-3f);
        (*angular)[3] = mirror.x * inv, (*angular)[4] = mirror.y * inv, (*angular)[5] = mirror.z * inv;
    }
    (*angular)[6] = materialScale(lobes);
    k[9] = (*angular)[6] * directionScale;
    k[10] = float(sp.instant) * kInstantLength * directionScale;
    return k;
}

// The diagonal of coordinates [from, to) of the boxes lo..hi.
template <size_t N>
float diagonal(const std::array<float, N>& lo, const std::array<float, N>& hi, size_t from, size_t to) {
    double d2 = 0;
    for (size_t d = from; d < to; ++d) d2 += double(hi[d] - lo[d]) * double(hi[d] - lo[d]);
    return float(std::sqrt(d2));
}

}  // namespace

void GatherTree::build(const std::vector<GatherPoint>& points, const CubeMapGeometry* cube, float directionScale,
                       uint64_t seed) {
    points_ = &points;
    cube_ = cube;
    order_.clear();
    nodes_.clear();
    nodeTexels_.clear();
    for (uint32_t i = 0; i < uint32_t(points.size()); ++i)
        if (points[i].sp.surface && points[i].strength.luminance() > 0 && points[i].strength.isFinite())
            order_.push_back(i);
    leafCount_ = order_.size();
    instantRange_.clear();
    nodeInstants_.clear();
    multiInstant_ = false;
    if (order_.empty()) return;
    leafInstant_.resize(points.size());
    for (uint32_t i : order_) {
        leafInstant_[i] = {points[i].sp.instant, points[i].strength};
        multiInstant_ |= points[i].sp.instant != points[order_[0]].sp.instant;
    }
    keys_.resize(points.size());
    angular_.resize(points.size());
    for (uint32_t i : order_) keys_[i] = splitKey(points[i], directionScale, &angular_[i]);
    if (cube_) {
        const int n = cube_->texelCount();
        leafTexels_.resize(points.size() * size_t(n));
        for (uint32_t i : order_) {
            const SurfaceResponse& s = *points[i].sp.surface;
            cube_->fillFromLobes(s.lobes(), s.woLocal(), s.frame(), &leafTexels_[size_t(i) * size_t(n)]);
        }
        nodeTexels_.reserve(order_.size() * size_t(n));
    }
    nodes_.reserve(order_.size());
    root_ = buildRange(0, uint32_t(order_.size()), seed);
}

uint32_t GatherTree::buildRange(uint32_t begin, uint32_t end, uint64_t seed) {
    if (end - begin == 1) return makeLeafRef(order_[begin]);
    // The widest of the coordinates splits at its median.
    SplitKey lo, hi;
    std::array<float, 7> aLo, aHi;
    lo.fill(INFINITY), hi.fill(-INFINITY), aLo.fill(INFINITY), aHi.fill(-INFINITY);
    for (uint32_t i = begin; i < end; ++i) {
        const SplitKey& k = keys_[order_[i]];
        for (size_t d = 0; d < k.size(); ++d) lo[d] = std::min(lo[d], k[d]), hi[d] = std::max(hi[d], k[d]);
        const std::array<float, 7>& a = angular_[order_[i]];
        for (size_t d = 0; d < a.size(); ++d) aLo[d] = std::min(aLo[d], a[d]), aHi[d] = std::max(aHi[d], a[d]);
    }
    size_t axis = 0;
    for (size_t d = 1; d < lo.size(); ++d)
        if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
    uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](uint32_t a, uint32_t b) {
        return keys_[a][axis] < keys_[b][axis];
    });
    uint32_t c0 = buildRange(begin, mid, hashValues(seed, 1));
    uint32_t c1 = buildRange(mid, end, hashValues(seed, 2));
    GatherTreeNode n;
    n.child[0] = c0, n.child[1] = c1;
    n.box = unionBounds(box(c0), box(c1));
    RGB s0 = strength(c0), s1 = strength(c1);
    n.strength = s0 + s1;
    // The representative in proportion to strength (Multidimensional Lightcuts: unbiased; a 50/50 draw is not).
    float l0 = s0.luminance(), l1 = s1.luminance();
    RNG rng(seed);
    n.representative = rng.uniform() * (l0 + l1) < l0 ? representative(c0) : representative(c1);
    n.firstShare = l0 / (l0 + l1);
    n.extent = diagonal(lo, hi, 0, lo.size());
    n.normalSpread = diagonal(aLo, aHi, 0, 3);
    n.glossSpread = diagonal(aLo, aHi, 3, 6);
    n.materialSpread = aHi[6] > 0 ? (aHi[6] - aLo[6]) / aHi[6] : 0.f;
    uint32_t index = uint32_t(nodes_.size());
    nodes_.push_back(n);
    if (multiInstant_) mergeInstants(index, c0, c1);
    if (cube_) {
        // Grown first, then copied: the children's maps may live in this same buffer.
        const size_t t = size_t(cube_->texelCount());
        nodeTexels_.resize((size_t(index) + 1) * t);
        std::copy_n(texels(c0), t, &nodeTexels_[index * t]);
        cube_->maxInto(&nodeTexels_[index * t], texels(c1));
    }
    return index;
}

void GatherTree::mergeInstants(uint32_t index, uint32_t c0, uint32_t c1) {
    auto [a, na] = instants(c0);
    auto [b, nb] = instants(c1);
    mergeScratch_.clear();  // (nodeInstants_ may grow while a and b point into it)
    for (size_t i = 0, j = 0; i < na || j < nb;) {
        if (j == nb || (i < na && a[i].instant < b[j].instant)) {
            mergeScratch_.push_back(a[i++]);
        } else if (i == na || b[j].instant < a[i].instant) {
            mergeScratch_.push_back(b[j++]);
        } else {
            mergeScratch_.push_back({a[i].instant, a[i].strength + b[j].strength});
            ++i, ++j;
        }
    }
    if (instantRange_.size() <= index) instantRange_.resize(index + 1);
    instantRange_[index] = {uint32_t(nodeInstants_.size()), uint32_t(mergeScratch_.size())};
    nodeInstants_.insert(nodeInstants_.end(), mergeScratch_.begin(), mergeScratch_.end());
}

std::pair<const GatherTree::InstantStrength*, size_t> GatherTree::instants(uint32_t ref) const {
    if (isLeaf(ref)) return {&leafInstant_[leafLight(ref)], 1};
    if (!multiInstant_) return {nullptr, 0};  // (commonInstant() and strength() instead)
    auto [first, count] = instantRange_[ref];
    return {nodeInstants_.data() + first, count};
}

RGB GatherTree::strengthAt(uint32_t ref, int t) const {
    auto [list, n] = instants(ref);
    const InstantStrength* end = list + n;
    const InstantStrength* it = std::lower_bound(
        list, end, uint32_t(t), [](const InstantStrength& c, uint32_t v) { return c.instant < v; });
    return it != end && it->instant == uint32_t(t) ? it->strength : RGB(0.f);
}

uint32_t GatherTree::representativeForAt(uint32_t ref, uint64_t key, int t) const {
    if (!multiInstant_) return representativeFor(ref, key);
    const uint64_t instantKey = hashValues(key, uint64_t(t), 0x7173);
    while (!isLeaf(ref)) {
        const GatherTreeNode& n = nodes_[ref];
        float l0 = strengthAt(n.child[0], t).luminance(), l1 = strengthAt(n.child[1], t).luminance();
        // In proportion to the children's strengths at t; a child without points of instant t is never taken.
        bool first = l1 <= 0 || (l0 > 0 && drawCoin(ref, instantKey) * (l0 + l1) < l0);
        ref = n.child[first ? 0 : 1];
    }
    return leafLight(ref);
}

uint32_t GatherTree::representativeFor(uint32_t ref, uint64_t key) const {
    while (!isLeaf(ref)) {
        ref = nodes_[ref].child[drawnChild(ref, key)];
    }
    return leafLight(ref);
}

const float* GatherTree::texels(uint32_t ref) const {
    const size_t t = size_t(cube_->texelCount());
    return isLeaf(ref) ? &leafTexels_[leafLight(ref) * t] : &nodeTexels_[ref * t];
}

Bounds3 GatherTree::box(uint32_t ref) const {
    return isLeaf(ref) ? Bounds3((*points_)[leafLight(ref)].sp.p) : nodes_[ref].box;
}

RGB GatherTree::strength(uint32_t ref) const {
    return isLeaf(ref) ? (*points_)[leafLight(ref)].strength : nodes_[ref].strength;
}

std::string GatherTree::validate() const {
    if (empty()) return "";
    std::vector<int> seen(points_->size(), 0);
    std::string error;
    // Returns the points of the subtree; checks the node against them.
    auto check = [&](auto&& self, uint32_t ref, std::vector<uint32_t>* out) -> void {
        if (isLeaf(ref)) {
            seen[leafLight(ref)]++;
            out->push_back(leafLight(ref));
            return;
        }
        const GatherTreeNode& n = nodes_[ref];
        std::vector<uint32_t> mine;
        self(self, n.child[0], &mine);
        self(self, n.child[1], &mine);
        RGB sum(0.f);
        for (uint32_t p : mine) {
            sum += (*points_)[p].strength;
            if (!n.box.inside((*points_)[p].sp.p) && error.empty()) error = "node box misses a point";
            if (cube_)
                for (int t = 0; t < cube_->texelCount(); ++t)
                    if (texels(ref)[t] < texels(makeLeafRef(p))[t] && error.empty())
                        error = "node map below a point's map at texel " + std::to_string(t);
        }
        if (std::abs(sum.luminance() - n.strength.luminance()) > 1e-4f * sum.luminance() && error.empty())
            error = "node strength is not the sum of its points'";
        if (std::find(mine.begin(), mine.end(), n.representative) == mine.end() && error.empty())
            error = "representative outside its subtree";
        if (multiInstant_) {
            auto [list, count] = instants(ref);
            RGB instantSum(0.f);
            for (size_t k = 0; k < count; ++k) {
                instantSum += list[k].strength;
                RGB children =
                    strengthAt(n.child[0], int(list[k].instant)) + strengthAt(n.child[1], int(list[k].instant));
                bool ordered = k == 0 || list[k].instant > list[k - 1].instant;
                bool adds =
                    std::abs(children.luminance() - list[k].strength.luminance()) <= 1e-4f * children.luminance();
                if (!(ordered && adds) && error.empty())
                    error = "per-instant strengths out of order or not their children's sums";
            }
            if (std::abs(instantSum.luminance() - n.strength.luminance()) > 1e-4f * n.strength.luminance() &&
                error.empty())
                error = "per-instant strengths do not add up to the node's";
        }
        out->insert(out->end(), mine.begin(), mine.end());
    };
    std::vector<uint32_t> all;
    check(check, root_, &all);
    if (all.size() != leafCount_ && error.empty()) error = "tree holds a wrong number of points";
    for (size_t i = 0; i < seen.size(); ++i)
        if (seen[i] > 1 && error.empty()) error = "a point appears twice";
    return error;
}

}  // namespace lc
