#include "integrator/light_tree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <numeric>
#include <tuple>

#include "base/rng.h"

namespace lc {

float clusterMetric(VPLKind kind, const Bounds3& box, const DirectionCone& cone, float intensity, float c) {
    float alpha2 = kind == VPLKind::Directional ? 0.f : lengthSquared(box.diagonal());
    float angular = kind == VPLKind::Omni ? 0.f : sqr(1 - std::max(-1.f, cone.cosHalfAngle));
    float cc = kind == VPLKind::Directional ? 1.f : c;
    return intensity * (alpha2 + cc * cc * angular);
}

static DirectionCone leafCone(const VPL& v) {
    switch (v.kind) {
        case VPLKind::Omni: return DirectionCone::sphere();
        case VPLKind::Spot: return {v.n, v.cosFalloffEnd};
        default: return {v.n, 1.f};
    }
}

ClusterInfo LightTree::info(uint32_t ref, const VPLSet& vpls) const {
    if (isLeaf(ref)) {
        const VPL& v = vpls.lights[leafLight(ref)];
        return {Bounds3(v.p), v.intensity, leafCone(v), leafLight(ref)};
    }
    const LightTreeNode& n = nodes_[ref];
    return {n.box, n.intensity, {n.coneAxis, n.coneCos}, n.representative};
}

// Shared by both builders: fills an inner node from its two children, choosing the representative of one
// child with probability proportional to its luminance (Lightcuts 4.2: unbiased over tree builds), or the one
// nearer the cluster's luminance-weighted mean (RepresentativeChoice::Central). Either way it is a child's
// representative, so a refinement needs only one new shadow ray.
class LightTreeBuilder {
  public:
    LightTreeBuilder(const VPLSet& vpls, LightTree& tree, uint64_t seed, RepresentativeChoice choice)
        : vpls_(vpls), tree_(tree), seed_(seed), choice_(choice) {
        if (choice_ == RepresentativeChoice::Central) moments_.resize(tree.nodes_.size());
    }

    // Sums of luminance-weighted positions and normals of a cluster (Central): its mean is what the
    // representative should be near.
    struct Moments {
        Vec3 p, n;
        float w = 0;
    };
    Moments moments(uint32_t ref) const {
        if (!isLeaf(ref)) return moments_[ref];
        const VPL& v = vpls_.lights[leafLight(ref)];
        float w = std::max(0.f, v.intensity.luminance());
        bool directional = tree_.kind_ == VPLKind::Directional;
        Vec3 n = tree_.kind_ == VPLKind::Omni ? Vec3(0.f) : v.n;
        return {directional ? Vec3(0.f) : v.p * w, n * w, w};
    }
    // Sets the scale that turns normal differences into distances (Central), as the top-down split keys do.
    void setNormalScale(float s) { normalScale_ = s; }

    void makeNode(uint32_t index, uint32_t a, uint32_t b) {
        ClusterInfo ia = tree_.info(a, vpls_), ib = tree_.info(b, vpls_);
        LightTreeNode& n = tree_.nodes_[index];
        n.box = unionBounds(ia.box, ib.box);
        n.intensity = ia.intensity + ib.intensity;
        DirectionCone cone = tree_.kind_ == VPLKind::Omni ? DirectionCone::sphere() : mergeCones(ia.cone, ib.cone);
        n.coneAxis = cone.axis;
        n.coneCos = cone.cosHalfAngle;
        n.representative = chooseRepresentative(index, a, b, ia, ib);
        n.child[0] = a;
        n.child[1] = b;
    }

    uint32_t chooseRepresentative(uint32_t index, uint32_t a, uint32_t b, const ClusterInfo& ia,
                                  const ClusterInfo& ib) {
        float la = std::max(0.f, ia.intensity.luminance()), lb = std::max(0.f, ib.intensity.luminance());
        if (choice_ == RepresentativeChoice::Central) {
            Moments ma = moments(a), mb = moments(b);
            Moments& m = moments_[index];
            m = {ma.p + mb.p, ma.n + mb.n, ma.w + mb.w};
            if (m.w > 0) {  // else (all dark) the draw below
                Vec3 meanP = m.p / m.w, meanN = m.n / m.w;
                bool directional = tree_.kind_ == VPLKind::Directional;
                auto distance2 = [&](uint32_t light) {
                    const VPL& v = vpls_.lights[light];
                    float d2 = directional ? 0.f : lengthSquared(v.p - meanP);
                    if (tree_.kind_ != VPLKind::Omni) d2 += sqr(normalScale_) * lengthSquared(v.n - meanN);
                    return d2;
                };
                float da = distance2(ia.representative), db = distance2(ib.representative);
                // Ties (one position) go to the brighter side, then to the first child.
                return da < db || (da == db && la >= lb) ? ia.representative : ib.representative;
            }
        }
        RNG rng(hashValues(seed_, index, a, b));
        float u = rng.uniform();
        return (la + lb > 0 ? u * (la + lb) < la : u < 0.5f) ? ia.representative : ib.representative;
    }

    // --- Top-down: median split on the widest axis of the split keys ---
    struct Key {
        float v[6];
        uint32_t light;
    };

    // A node over keys [first, first + count) gets index first + count / 2 - 1: unique (each inner node has a
    // distinct split position) and independent of thread scheduling, so builds are deterministic.
    uint32_t buildTopDown(Key* keys, size_t first, size_t count, int dims) {
        Key* k = keys + first;
        if (count == 1) return kLeafBit | k[0].light;
        float lo[6], hi[6];
        for (int d = 0; d < dims; ++d) lo[d] = hi[d] = k[0].v[d];
        for (size_t i = 1; i < count; ++i)
            for (int d = 0; d < dims; ++d) {
                lo[d] = std::min(lo[d], k[i].v[d]);
                hi[d] = std::max(hi[d], k[i].v[d]);
            }
        int axis = 0;
        for (int d = 1; d < dims; ++d)
            if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
        size_t mid = count / 2;
        std::nth_element(k, k + mid, k + count, [axis](const Key& a, const Key& b) {
            return a.v[axis] < b.v[axis] || (a.v[axis] == b.v[axis] && a.light < b.light);
        });
        uint32_t index = uint32_t(first + mid - 1);
        uint32_t left = 0, right = 0;
        if (count > 4096)
            tbb::parallel_invoke([&] { left = buildTopDown(keys, first, mid, dims); },
                                 [&] { right = buildTopDown(keys, first + mid, count - mid, dims); });
        else {
            left = buildTopDown(keys, first, mid, dims);
            right = buildTopDown(keys, first + mid, count - mid, dims);
        }
        makeNode(index, left, right);
        return index;
    }

    void topDown(const std::vector<uint32_t>& lights) {
        // Oriented and spot lights also split by direction: normals scaled to a fraction of the scene's
        // extent so both kinds of similarity count (Lightcuts 4.2; see docs/lightcuts.md for the scale).
        Bounds3 all;
        for (uint32_t i : lights) all.expand(vpls_.lights[i].p);
        float normalScale = 0.25f * length(all.diagonal());
        VPLKind kind = tree_.kind_;
        int dims = kind == VPLKind::Omni || kind == VPLKind::Directional ? 3 : 6;
        std::vector<Key> keys(lights.size());
        for (size_t i = 0; i < lights.size(); ++i) {
            const VPL& v = vpls_.lights[lights[i]];
            Key& k = keys[i];
            k.light = lights[i];
            Vec3 pos = kind == VPLKind::Directional ? v.n : v.p;
            for (int d = 0; d < 3; ++d) k.v[d] = pos[d];
            for (int d = 0; d < 3; ++d) k.v[3 + d] = v.n[d] * normalScale;
        }
        tree_.root_ = buildTopDown(keys.data(), 0, keys.size(), dims);
    }

    // --- Bottom-up: locally-ordered greedy agglomeration (PLOC) with the paper's metric ---
    void bottomUp(const std::vector<uint32_t>& lights) {
        VPLKind kind = tree_.kind_;
        Bounds3 all;
        for (uint32_t i : lights) all.expand(kind == VPLKind::Directional ? vpls_.lights[i].n : vpls_.lights[i].p);
        float c = length(all.diagonal());
        // Order clusters along a Morton curve so that spatial neighbours are near in the array.
        std::vector<std::pair<uint64_t, uint32_t>> order(lights.size());
        Vec3 ext = vmax(all.diagonal(), Vec3(1e-20f));
        for (size_t i = 0; i < lights.size(); ++i) {
            const VPL& v = vpls_.lights[lights[i]];
            Vec3 q = mul((kind == VPLKind::Directional ? v.n : v.p) - all.pMin, Vec3(1 / ext.x, 1 / ext.y, 1 / ext.z));
            order[i] = {morton3(q), kLeafBit | lights[i]};
        }
        std::sort(order.begin(), order.end());
        std::vector<uint32_t> clusters(order.size());
        for (size_t i = 0; i < order.size(); ++i) clusters[i] = order[i].second;

        // Each cluster looks for its nearest neighbour (smallest merged metric) among the `window` clusters on
        // either side in Morton order. The metric is symmetric, so each pair is evaluated once, in parallel,
        // into a band: metric[i * window + d] is the pair (i, i + 1 + d).
        const int window = 8;
        uint32_t nextNode = 0;
        std::vector<int> nearest;
        std::vector<MetricInfo> infos;
        std::vector<float> metric;
        while (clusters.size() > 1) {
            size_t n = clusters.size();
            infos.resize(n);
            metric.assign(n * size_t(window), kInfinity);
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i < r.end(); ++i) infos[i] = metricInfo(tree_.info(clusters[i], vpls_));
            });
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i < r.end(); ++i)
                    for (size_t d = 0; d < size_t(window) && i + 1 + d < n; ++d)
                        metric[i * window + d] = mergedMetric(infos[i], infos[i + 1 + d], c);
            });
            nearest.assign(n, -1);
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i < r.end(); ++i) {
                    // Ties are broken by a key of the pair alone, (|i - j|, min(i, j) & 1, min(i, j)), so all
                    // pairs are strictly ordered: the smallest pair is always mutual (at least one merge per
                    // round, even if every metric is +inf) and equal metrics (lights at one point, dark lights,
                    // one direction) pair up as (0,1), (2,3), ... instead of all choosing the same neighbour,
                    // which made the build quadratic (found by the stress suite).
                    float best = kInfinity;
                    auto key = [i](size_t j) {
                        size_t lo = std::min(i, j);
                        return std::make_tuple(std::max(i, j) - lo, lo & 1, lo);
                    };
                    auto consider = [&](float m, size_t j) {
                        if (m < best || (m == best && (nearest[i] < 0 || key(j) < key(size_t(nearest[i]))))) {
                            best = m;
                            nearest[i] = int(j);
                        }
                    };
                    for (size_t d = 0; d < size_t(window); ++d) {
                        if (i >= d + 1) consider(metric[(i - d - 1) * window + d], i - d - 1);
                        if (i + 1 + d < n) consider(metric[i * window + d], i + 1 + d);
                    }
                }
            });
            // Merge mutual nearest neighbours; the rest carry over.
            std::vector<uint32_t> next;
            next.reserve(n);
            for (size_t i = 0; i < n; ++i) {
                int j = nearest[i];
                if (j >= 0 && nearest[size_t(j)] == int(i)) {
                    if (int(i) < j) {
                        uint32_t index = nextNode++;
                        makeNode(index, clusters[i], clusters[size_t(j)]);
                        next.push_back(index);
                    }
                } else {
                    next.push_back(clusters[i]);
                }
            }
            clusters.swap(next);
        }
        tree_.root_ = clusters[0];
    }

  private:
    // What the metric needs of a cluster: its info plus the normal cone's half-angle, computed once per round.
    struct MetricInfo {
        ClusterInfo info;
        float theta;  // half-angle of the cone; pi for the whole sphere
    };
    static MetricInfo metricInfo(const ClusterInfo& i) {
        float c = i.cone.cosHalfAngle;
        return {i, c <= -1 ? kPi : std::acos(std::min(1.f, c))};
    }
    // The metric of the merged cluster. The merged cone's half-angle follows mergeCones (the cone union) without
    // forming its axis: only (1 - cos beta) enters the metric.
    float mergedMetric(const MetricInfo& a, const MetricInfo& b, float c) const {
        VPLKind kind = tree_.kind_;
        float cosMerged = -1;
        if (kind != VPLKind::Omni && a.theta < kPi && b.theta < kPi) {
            float thetaD = std::acos(clampf(dot(a.info.cone.axis, b.info.cone.axis), -1, 1));
            float theta = thetaD + b.theta <= a.theta   ? a.theta
                          : thetaD + a.theta <= b.theta ? b.theta
                                                        : 0.5f * (a.theta + thetaD + b.theta);
            cosMerged = theta >= kPi ? -1.f : std::cos(theta);
        }
        return clusterMetric(kind, unionBounds(a.info.box, b.info.box), {Vec3(0, 0, 1), cosMerged},
                             (a.info.intensity + b.info.intensity).luminance(), c);
    }
    static uint64_t expandBits(uint64_t v) {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    }
    static uint64_t morton3(const Vec3& q) {
        auto quant = [](float x) { return uint64_t(clampf(x, 0, 1) * 2097151.f); };
        return expandBits(quant(q.x)) | expandBits(quant(q.y)) << 1 | expandBits(quant(q.z)) << 2;
    }

    const VPLSet& vpls_;
    LightTree& tree_;
    uint64_t seed_;
    RepresentativeChoice choice_;
    std::vector<Moments> moments_;  // per inner node (Central only)
    float normalScale_ = 1;
};

LightTree LightTree::build(const VPLSet& vpls, VPLKind kind, TreeBuilder builder, uint64_t seed,
                           RepresentativeChoice choice, int instant) {
    LightTree tree;
    tree.kind_ = kind;
    tree.instant_ = vpls.instants > 1 ? instant : kAllInstants;
    std::vector<uint32_t> lights;
    for (size_t i = 0; i < vpls.lights.size(); ++i)
        if (vpls.lights[i].kind == kind && (tree.instant_ == kAllInstants || vpls.lights[i].instant == instant))
            lights.push_back(uint32_t(i));
    tree.lightCount_ = lights.size();
    if (lights.empty()) return tree;
    tree.nodes_.resize(lights.size() - 1);
    LightTreeBuilder b(vpls, tree, hashValues(seed, uint64_t(kind)), choice);
    if (choice == RepresentativeChoice::Central) {
        Bounds3 all;
        for (uint32_t i : lights) all.expand(vpls.lights[i].p);
        b.setNormalScale(kind == VPLKind::Directional ? 1.f : 0.25f * length(all.diagonal()));
    }
    if (builder == TreeBuilder::TopDown)
        b.topDown(lights);
    else
        b.bottomUp(lights);
    if (tree.instant_ == kAllInstants && vpls.instants > 1)
        tree.buildInstantClusters(vpls, hashValues(seed, uint64_t(kind), 0x1257), choice);
    return tree;
}

int LightTree::depth() const {
    if (empty()) return 0;
    int best = 0;
    std::vector<std::pair<uint32_t, int>> stack = {{root_, 1}};
    while (!stack.empty()) {
        auto [ref, d] = stack.back();
        stack.pop_back();
        best = std::max(best, d);
        if (!isLeaf(ref))
            for (uint32_t c : nodes_[ref].child) stack.push_back({c, d + 1});
    }
    return best;
}

std::string LightTree::validate(const VPLSet& vpls) const {
    if (empty()) return "";
    std::vector<int> seen(vpls.lights.size(), 0);
    // Returns the set of lights below ref through `seen`; checks containment on the way up.
    std::string error;
    std::vector<uint32_t> stack = {root_};
    while (!stack.empty() && error.empty()) {
        uint32_t ref = stack.back();
        stack.pop_back();
        if (isLeaf(ref)) {
            if (leafLight(ref) >= vpls.lights.size()) return "leaf index out of range";
            if (seen[leafLight(ref)]++) return "light " + std::to_string(leafLight(ref)) + " appears twice";
            if (vpls.lights[leafLight(ref)].kind != kind_) return "light of another kind in the tree";
            if (instant_ != kAllInstants && vpls.lights[leafLight(ref)].instant != instant_)
                return "light of another instant in the tree";
            continue;
        }
        const LightTreeNode& n = nodes_[ref];
        RGB sum(0.f);
        for (uint32_t c : n.child) {
            ClusterInfo ci = info(c, vpls);
            sum += ci.intensity;
            if (kind_ != VPLKind::Directional) {
                Bounds3 u = unionBounds(n.box, ci.box);
                if (u.pMin != n.box.pMin || u.pMax != n.box.pMax) error = "box does not contain a child";
            }
            if (kind_ != VPLKind::Omni && n.coneCos > -1) {
                // The child's cone axis must lie in the parent's cone, and the angles add up.
                float angle = safeAcos(dot(n.coneAxis, ci.cone.axis)) + safeAcos(ci.cone.cosHalfAngle);
                if (angle > safeAcos(n.coneCos) + 1e-3f) error = "cone does not contain a child's cone";
            }
            stack.push_back(c);
        }
        for (int c = 0; c < 3; ++c)
            if (std::abs(sum[c] - n.intensity[c]) > 1e-4f * std::max(1.f, std::abs(n.intensity[c])))
                error = "intensities do not add up";
        // The representative must be one of this subtree's lights.
        std::vector<uint32_t> sub = {ref};
        bool found = false;
        while (!sub.empty() && !found) {
            uint32_t r = sub.back();
            sub.pop_back();
            if (isLeaf(r))
                found = leafLight(r) == n.representative;
            else
                for (uint32_t c : nodes_[r].child) sub.push_back(c);
        }
        if (!found) error = "representative is not in its subtree";
    }
    if (!error.empty()) return error;
    size_t count = 0;
    for (size_t i = 0; i < seen.size(); ++i)
        if (vpls.lights[i].kind == kind_ && (instant_ == kAllInstants || vpls.lights[i].instant == instant_)) {
            if (seen[i] != 1) return "light " + std::to_string(i) + " is missing";
            ++count;
        }
    if (count != lightCount_) return "light count mismatch";
    return perInstant() ? validateInstants(vpls) : "";
}

}  // namespace lc
