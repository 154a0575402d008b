// Per-instant clusters of a light tree over several time instants (light_tree.h; Multidimensional lightcuts,
// section 5): built after the tree, children before parents, each node's list merged from its children's.
#include <algorithm>

#include "base/rng.h"
#include "integrator/light_tree.h"

namespace lc {

namespace {

// Luminance-weighted sums of positions and normals (RepresentativeChoice::Central), as the builder keeps them.
struct Moments {
    Vec3 p, n;
    float w = 0;
};

}  // namespace

void LightTree::buildInstantClusters(const VPLSet& vpls, uint64_t seed, RepresentativeChoice choice) {
    instantRange_.assign(nodes_.size(), {0u, 0u});
    maxInstantIntensity_.assign(nodes_.size(), RGB(0.f));
    instantClusters_.clear();
    if (nodes_.empty()) return;
    const bool directional = kind_ == VPLKind::Directional, omni = kind_ == VPLKind::Omni;
    const float normalScale = directional ? 1.f : 0.25f * length(nodes_[root_].box.diagonal());
    std::vector<Moments> moments(nodes_.size());
    auto momentsOf = [&](uint32_t ref) -> Moments {
        if (!isLeaf(ref)) return moments[ref];
        const VPL& v = vpls.lights[leafLight(ref)];
        float w = std::max(0.f, v.intensity.luminance());
        return {directional ? Vec3(0.f) : v.p * w, omni ? Vec3(0.f) : v.n * w, w};
    };
    auto listOf = [&](uint32_t ref, std::vector<InstantCluster>* out) {
        out->clear();
        if (isLeaf(ref)) {
            const VPL& v = vpls.lights[leafLight(ref)];
            out->push_back({v.intensity, v.instant, leafLight(ref)});
        } else {
            auto [first, count] = instantRange_[ref];
            out->assign(instantClusters_.begin() + first, instantClusters_.begin() + first + count);
        }
    };
    // The representative of instant t's lights of node `ref`, between its children's of instant t: the one
    // nearer the node's luminance-weighted mean (Central; the mean over every instant, a proxy of instant t's),
    // else drawn in proportion to luminance, as the builder chooses the node's own.
    auto choose = [&](uint32_t ref, uint32_t t, const InstantCluster& a, const InstantCluster& b) {
        float la = std::max(0.f, a.intensity.luminance()), lb = std::max(0.f, b.intensity.luminance());
        const Moments& m = moments[ref];
        if (choice == RepresentativeChoice::Central && m.w > 0) {
            Vec3 meanP = m.p / m.w, meanN = m.n / m.w;
            auto distance2 = [&](uint32_t light) {
                const VPL& v = vpls.lights[light];
                float d2 = directional ? 0.f : lengthSquared(v.p - meanP);
                if (!omni) d2 += sqr(normalScale) * lengthSquared(v.n - meanN);
                return d2;
            };
            float da = distance2(a.representative), db = distance2(b.representative);
            return da < db || (da == db && la >= lb) ? a.representative : b.representative;
        }
        RNG rng(hashValues(seed, ref, t));
        float u = rng.uniform();
        return (la + lb > 0 ? u * (la + lb) < la : u < 0.5f) ? a.representative : b.representative;
    };
    std::vector<InstantCluster> a, b;
    std::vector<std::pair<uint32_t, bool>> stack = {{root_, false}};  // (node, children done)
    while (!stack.empty()) {
        auto [ref, childrenDone] = stack.back();
        stack.pop_back();
        const LightTreeNode& n = nodes_[ref];
        if (!childrenDone) {
            stack.push_back({ref, true});
            for (uint32_t c : n.child)
                if (!isLeaf(c)) stack.push_back({c, false});
            continue;
        }
        Moments ma = momentsOf(n.child[0]), mb = momentsOf(n.child[1]);
        moments[ref] = {ma.p + mb.p, ma.n + mb.n, ma.w + mb.w};
        listOf(n.child[0], &a);
        listOf(n.child[1], &b);
        uint32_t first = uint32_t(instantClusters_.size());
        RGB maxIntensity(0.f);
        for (size_t i = 0, j = 0; i < a.size() || j < b.size();) {
            InstantCluster c;
            if (j == b.size() || (i < a.size() && a[i].instant < b[j].instant)) {
                c = a[i++];
            } else if (i == a.size() || b[j].instant < a[i].instant) {
                c = b[j++];
            } else {
                c = {a[i].intensity + b[j].intensity, a[i].instant, choose(ref, a[i].instant, a[i], b[j])};
                ++i, ++j;
            }
            for (int k = 0; k < 3; ++k) maxIntensity[k] = std::max(maxIntensity[k], c.intensity[k]);
            instantClusters_.push_back(c);
        }
        instantRange_[ref] = {first, uint32_t(instantClusters_.size()) - first};
        maxInstantIntensity_[ref] = maxIntensity;
    }
}

const LightTree::InstantCluster* LightTree::findInstant(uint32_t node, int t) const {
    auto [first, count] = instantRange_[node];
    const InstantCluster* begin = instantClusters_.data() + first;
    const InstantCluster* end = begin + count;
    const InstantCluster* it = std::lower_bound(begin, end, uint32_t(t),
                                                [](const InstantCluster& c, uint32_t v) { return c.instant < v; });
    return it != end && it->instant == uint32_t(t) ? it : nullptr;
}

RGB LightTree::intensityAt(uint32_t ref, int t, const VPLSet& vpls) const {
    if (isLeaf(ref)) {
        const VPL& v = vpls.lights[leafLight(ref)];
        return v.instant == t ? v.intensity : RGB(0.f);
    }
    if (!perInstant()) return nodes_[ref].intensity;
    const InstantCluster* c = findInstant(ref, t);
    return c ? c->intensity : RGB(0.f);
}

uint32_t LightTree::representativeAt(uint32_t ref, int t, const VPLSet& vpls) const {
    if (isLeaf(ref)) return vpls.lights[leafLight(ref)].instant == t ? leafLight(ref) : kNoLight;
    if (!perInstant()) return nodes_[ref].representative;
    const InstantCluster* c = findInstant(ref, t);
    return c ? c->representative : kNoLight;
}

RGB LightTree::maxInstantIntensity(uint32_t ref, const VPLSet& vpls) const {
    if (isLeaf(ref)) return vpls.lights[leafLight(ref)].intensity;
    return perInstant() ? maxInstantIntensity_[ref] : nodes_[ref].intensity;
}

std::string LightTree::validateInstants(const VPLSet& vpls) const {
    auto close = [](const RGB& x, const RGB& y) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(x[c] - y[c]) > 1e-4f * std::max(1.f, std::abs(y[c]))) return false;
        return true;
    };
    for (uint32_t i = 0; i < nodes_.size(); ++i) {
        const LightTreeNode& n = nodes_[i];
        auto [first, count] = instantRange_[i];
        RGB sum(0.f), maxIntensity(0.f);
        for (uint32_t k = first; k < first + count; ++k) {
            const InstantCluster& c = instantClusters_[k];
            if (k > first && c.instant <= instantClusters_[k - 1].instant) return "instants out of order";
            if (c.representative >= vpls.lights.size() || vpls.lights[c.representative].instant != c.instant)
                return "an instant's representative is of another instant";
            RGB children =
                intensityAt(n.child[0], int(c.instant), vpls) + intensityAt(n.child[1], int(c.instant), vpls);
            if (!close(children, c.intensity)) return "an instant's intensities do not add up";
            if (representativeAt(n.child[0], int(c.instant), vpls) != c.representative &&
                representativeAt(n.child[1], int(c.instant), vpls) != c.representative)
                return "an instant's representative is not a child's";
            sum += c.intensity;
            for (int ch = 0; ch < 3; ++ch) maxIntensity[ch] = std::max(maxIntensity[ch], c.intensity[ch]);
        }
        if (!close(sum, n.intensity)) return "the instants' intensities do not add up to the node's";
        if (!(maxIntensity == maxInstantIntensity_[i])) return "wrong maximum over instants";
    }
    return "";
}

}  // namespace lc
