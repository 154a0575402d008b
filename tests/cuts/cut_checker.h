// Holds one cut to its bounds node by node (a CutObserver, integrator/lightcut.h). Before the cut, every light's
// exact unshadowed contribution I M G and its shadowed one I M G V (one shadow ray each, the host's own test)
// are computed, and summed over every subtree of the light trees. Then, for every node the cut visits:
//   - its bound is at least its exact unshadowed sum (what the bound claims: M^u G^u I_C >= sum I M G);
//   - its estimate is at most its bound (each representative's M G lies under the cluster's bound);
//   - |estimate - exact shadowed sum| <= bound (the error the cut accounts for);
// and every cluster (or light) the cut culls as hidden gets a shadow ray to each of its lights: the unblocked
// ones are counted (the claim was that none is). Relative slack 1e-4: the bounds are float, the sums double.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "integrator/lightcut.h"
#include "integrator/vpl_generator.h"

namespace lc::test {

struct CutCheckCounts {
    long nodes = 0, culledClusters = 0, culledLights = 0;
    long boundBelowExact = 0, estimateAboveBound = 0, errorAboveBound = 0;
    long unblockedCulled = 0, unblockedCulledContributing = 0;
    double worstExactOverBound = 0;  // max over nodes of exact unshadowed sum / bound
    std::vector<std::string> messages;  // the first few failures
    void add(const CutCheckCounts& o) {
        nodes += o.nodes;
        culledClusters += o.culledClusters;
        culledLights += o.culledLights;
        boundBelowExact += o.boundBelowExact;
        estimateAboveBound += o.estimateAboveBound;
        errorAboveBound += o.errorAboveBound;
        unblockedCulled += o.unblockedCulled;
        unblockedCulledContributing += o.unblockedCulledContributing;
        worstExactOverBound = std::max(worstExactOverBound, o.worstExactOverBound);
        for (const std::string& m : o.messages)
            if (messages.size() < 5) messages.push_back(m);
    }
    long failures() const { return boundBelowExact + estimateAboveBound + errorAboveBound + unblockedCulled; }
};

class CutChecker final : public CutObserver {
  public:
    // `rays`: also cast a ray to every light (the shadowed sums and the culling check); without, only the
    // unshadowed checks run.
    CutChecker(const VPLSet& vpls, const LightForest& forest, const ManyLightHost& host, const ShadingPoint& sp,
               bool rays)
        : vpls_(vpls), forest_(forest), host_(host), sp_(sp), rays_(rays) {
        unshadowed_.resize(vpls.lights.size());
        shadowed_.resize(vpls.lights.size());
        for (size_t i = 0; i < vpls.lights.size(); ++i) {
            const VPL& v = vpls.lights[i];
            RGB u = vplUnshadowed(v, sp, vpls.minDist2);
            unshadowed_[i] = std::max(0.0, double(u.luminance()));
            shadowed_[i] = rays && unshadowed_[i] > 0 ? double((u * vplTransmittance(v, sp, host)).luminance())
                                                      : (rays ? 0.0 : unshadowed_[i]);
        }
        for (int k = 0; k < kVPLKindCount; ++k) {
            const LightTree& t = forest.trees[size_t(k)];
            sums_[k].assign(t.nodeCount(), {0, 0});
            if (!t.empty() && !isLeaf(t.root())) sumSubtree(t, k, t.root());
        }
    }

    void node(VPLKind kind, uint32_t ref, float bound, const RGB& estimate) override {
        ++counts.nodes;
        Sum s = sumOf(int(kind), ref);
        double b = double(bound) * (1 + 1e-4) + 1e-30, est = std::max(0.0, double(estimate.luminance()));
        if (s.unshadowed > 0) counts.worstExactOverBound = std::max(counts.worstExactOverBound, s.unshadowed / bound);
        if (s.unshadowed > b) fail(&counts.boundBelowExact, "bound below the exact sum", kind, ref, bound, s.unshadowed);
        if (est > b) fail(&counts.estimateAboveBound, "estimate above the bound", kind, ref, bound, est);
        if (std::abs(est - s.shadowed) > b)
            fail(&counts.errorAboveBound, "|estimate - exact| above the bound", kind, ref, bound, s.shadowed);
    }

    void culled(VPLKind kind, uint32_t ref) override {
        ++counts.culledClusters;
        if (!rays_) return;
        const LightTree& t = forest_.trees[size_t(kind)];
        forEachLight(t, ref, [&](uint32_t light) {
            ++counts.culledLights;
            const VPL& v = vpls_.lights[light];
            if (vplTransmittance(v, sp_, host_).isBlack()) return;
            ++counts.unblockedCulled;
            if (unshadowed_[light] > 0) ++counts.unblockedCulledContributing;
            if (counts.messages.size() < 5)
                counts.messages.push_back("culled light " + std::to_string(light) + " is not blocked (its M G I " +
                                          std::to_string(unshadowed_[light]) + ")");
        });
    }

    CutCheckCounts counts;

  private:
    struct Sum {
        double unshadowed, shadowed;
    };
    Sum sumSubtree(const LightTree& t, int k, uint32_t ref) {
        if (isLeaf(ref)) return {unshadowed_[leafLight(ref)], shadowed_[leafLight(ref)]};
        const LightTreeNode& n = t.node(ref);
        Sum a = sumSubtree(t, k, n.child[0]), b = sumSubtree(t, k, n.child[1]);
        Sum s{a.unshadowed + b.unshadowed, a.shadowed + b.shadowed};
        sums_[k][ref] = s;
        return s;
    }
    Sum sumOf(int k, uint32_t ref) const {
        if (isLeaf(ref)) return {unshadowed_[leafLight(ref)], shadowed_[leafLight(ref)]};
        return sums_[k][ref];
    }
    template <class F>
    static void forEachLight(const LightTree& t, uint32_t ref, const F& f) {
        if (isLeaf(ref)) return f(leafLight(ref));
        for (uint32_t c : t.node(ref).child) forEachLight(t, c, f);
    }
    void fail(long* counter, const char* what, VPLKind kind, uint32_t ref, float bound, double value) {
        ++*counter;
        if (counts.messages.size() < 5)
            counts.messages.push_back(std::string(what) + ": kind " + std::to_string(int(kind)) + " node " +
                                      std::to_string(ref) + " bound " + std::to_string(bound) + " value " +
                                      std::to_string(value));
    }

    const VPLSet& vpls_;
    const LightForest& forest_;
    const ManyLightHost& host_;
    const ShadingPoint& sp_;
    bool rays_;
    std::vector<double> unshadowed_, shadowed_;
    std::vector<Sum> sums_[kVPLKindCount];
};

}  // namespace lc::test
