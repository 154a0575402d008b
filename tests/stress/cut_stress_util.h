// Helpers of the integrator-level stress tests: VPL sets that break naive code, fixed-seed shading points on
// the mock host, the brute-force sum in double, and the check of a cut against it with both tree builders.
#pragma once

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "integrator/lightcut.h"
#include "integrator/vpl_generator.h"
#include "tests/integrator/mock_host.h"

namespace lc::test {

// 10^6 lights per case; LC_STRESS_LIGHTS overrides the count (CI's sanitizer run uses 2.5x10^5, where ASan
// makes a 10^6-light bottom-up case take up to ~80 s against the 120 s timeout).
inline size_t stressLightCount() {
    const char* e = std::getenv("LC_STRESS_LIGHTS");
    return e ? std::max<size_t>(size_t(std::atoll(e)), 8192) : 1000000;
}
inline const size_t kStressLights = stressLightCount();

// Lights spread over a ceiling-like slab above receivers at z = 0 (as tests/integrator/test_lightcut.cpp), all
// four kinds; `intensityOf(i, rng)` gives each light's scalar intensity.
inline VPLSet slabVPLs(size_t n, uint64_t seed, const std::function<float(size_t, RNG&)>& intensityOf) {
    VPLSet s;
    s.minDist2 = 1e-4f;
    s.lights.resize(n);
    RNG rng(seed);
    for (size_t i = 0; i < n; ++i) {
        VPL& v = s.lights[i];
        int k = int(i % 10);
        v.kind = k < 6   ? VPLKind::Oriented
                 : k < 8 ? VPLKind::Omni
                 : k < 9 ? VPLKind::Spot
                         : VPLKind::Directional;
        v.p = Point3(rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, 2 + rng.uniform());
        v.n = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, -1));
        float scale = intensityOf(i, rng);
        v.intensity = RGB(0.5f + rng.uniform(), 0.5f + rng.uniform(), 0.5f + rng.uniform()) * scale;
        if (v.kind == VPLKind::Spot) {
            v.cosFalloffEnd = std::cos(radians(40));
            v.cosFalloffStart = std::cos(radians(30));
        }
    }
    return s;
}

// A receiver: position, normal, direction toward the viewer, and its surface (mock_host.h).
struct Receiver {
    Point3 p;
    Normal3 n;
    Vec3 wo;
    MockMaterial material = MockMaterial::Lambert;
};

// A receiver as the cut sees it: its surface and the shading point that points at it (so neither is copied).
struct ReceiverShading {
    std::unique_ptr<SurfaceResponse> surface;
    ShadingPoint sp;
    explicit ReceiverShading(const Receiver& r) : surface(makeMockSurface(r.material, r.n, r.wo)) {
        sp.p = r.p;
        sp.ng = sp.ns = r.n;
        sp.wo = r.wo;
        sp.surface = surface.get();
    }
    ReceiverShading(const ReceiverShading&) = delete;
    ReceiverShading& operator=(const ReceiverShading&) = delete;
};

// Receivers on the floor z = 0 under the slab, normals tilted up to ~45 degrees, wo on the normal's side; their
// surfaces cycle through the mock materials (Lambertian, conductor, near-mirror, anisotropic, dielectric, coated).
inline std::vector<Receiver> floorReceivers(int count, uint64_t seed) {
    std::vector<Receiver> r;
    RNG rng(seed);
    for (int i = 0; i < count; ++i) {
        Normal3 n = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, 1.f));
        Vec3 wo = normalize(n + Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, 0.2f));
        r.push_back({Point3(rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, 0), n, wo, MockMaterial(i % kMockMaterialCount)});
    }
    return r;
}

inline bool finiteNonNegative(const RGB& c) {
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(c[k]) || c[k] < 0) return false;
    return true;
}

// What one case measured, over both builders and all receivers.
struct CutCaseResult {
    double worstRatio = 0;   // max |cut - brute| / errorBound over points with a nonzero bound
    double meanCutSize = 0;
    double meanBrute = 0;    // mean brute-force luminance (to see the case is not trivially dark)
    int points = 0, violations = 0;
};

// Brute force in double: every VPL, its visibility through the mock host.
inline std::vector<std::array<double, 3>> bruteForce(const VPLSet& vpls, const std::vector<Receiver>& rs,
                                                     const ManyLightHost& host) {
    std::vector<std::array<double, 3>> out(rs.size());
    tbb::parallel_for(size_t(0), rs.size(), [&](size_t i) {
        ReceiverShading shading(rs[i]);
        const ShadingPoint& sp = shading.sp;
        double s[3] = {0, 0, 0};
        for (const VPL& v : vpls.lights) {
            RGB u = vplUnshadowed(v, sp, vpls.minDist2);
            if (u.isBlack() || vplTransmittance(v, sp, host).isBlack()) continue;
            for (int k = 0; k < 3; ++k) s[k] += u[k];
        }
        out[i] = {s[0], s[1], s[2]};
    });
    return out;
}

inline double luminance(const std::array<double, 3>& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

// Builds the forest with `builder`, validates every tree, and evaluates a cut at every receiver, with
// estimatelevels 1 and 2 (`base` gives the other settings): finite, >= 0, and |lum(cut) - lum(brute)| <=
// errorBound (the estimate and the truth of every cluster of the cut lie in [0, its bound]) plus float
// tolerance: 0.1% of the bound (the bound is rounded outward, but the estimate is a float sum) and 1e-5 of the
// brute-force value (float accumulation over a cut of <= 1000 terms).
inline CutCaseResult checkCuts(const VPLSet& vpls, const std::vector<Receiver>& rs, const ManyLightHost& host,
                               TreeBuilder builder, const LightcutSettings& base = LightcutSettings()) {
    CutCaseResult res;
    if (builder == TreeBuilder::BottomUp && vpls.lights.size() > 4096) {
        // Fail fast where the full build would not finish: on the first 4096 lights (the same configuration) a
        // bottom-up tree is at most ~33 deep (measured over these cases); one that merges a pair per round
        // (StressCutsBottomUp.TiedMetricsGiveABalancedTree) is ~2000 deep and would need hours at full size.
        VPLSet prefix = vpls;
        prefix.lights.resize(4096);
        LightForest small = LightForest::build(prefix, builder, 7, RepresentativeChoice::Random);
        bool balanced = true;
        for (int k = 0; k < kVPLKindCount; ++k) {
            int depth = small.trees[size_t(k)].depth();
            balanced &= depth <= 64;
            EXPECT_LE(depth, 64) << "bottom-up tree of kind " << k << " over 4096 lights: skipping the full build";
        }
        if (!balanced) return res;
    }
    std::vector<std::array<double, 3>> brute = bruteForce(vpls, rs, host);
    LightForest forest = LightForest::build(vpls, builder, 7, RepresentativeChoice::Random);
    for (int k = 0; k < kVPLKindCount; ++k) EXPECT_EQ(forest.trees[size_t(k)].validate(vpls), "") << "kind " << k;
    // Both estimators (two and four representatives per node) must stay within the same bounds.
    for (int levels = 1; levels <= 2; ++levels) {
        LightcutSettings s = base;
        s.builder = builder;
        s.estimateLevels = levels;
        LightcutEvaluator cuts(vpls, forest, host, s, 0.f);
        SCOPED_TRACE("estimatelevels " + std::to_string(levels));
        double cutSum = 0, bruteSum = 0;
        for (size_t i = 0; i < rs.size(); ++i) {
            ReceiverShading shading(rs[i]);
            const ShadingPoint& sp = shading.sp;
            CutStats st;
            RGB est = cuts.evaluate(sp, &st);
            EXPECT_TRUE(finiteNonNegative(est)) << "point " << i << ": " << est.r << " " << est.g << " " << est.b;
            EXPECT_TRUE(std::isfinite(st.errorBound) && st.errorBound >= 0)
                << "point " << i << ": bound " << st.errorBound;
            EXPECT_LE(st.cutSize, s.maxCutSize) << "point " << i;
            double truth = luminance(brute[i]);
            double err = std::abs(double(est.luminance()) - truth);
            double allowed = double(st.errorBound) * 1.001 + 1e-5 * truth;
            bool ok = err <= allowed;
            res.violations += !ok;
            EXPECT_TRUE(ok) << "point " << i << " (" << rs[i].p.x << ", " << rs[i].p.y << ", " << rs[i].p.z
                            << "): cut " << est.luminance() << ", brute " << truth << ", error " << err
                            << " > bound " << st.errorBound << " (cut size " << st.cutSize << ")";
            if (st.errorBound > 0) res.worstRatio = std::max(res.worstRatio, err / st.errorBound);
            cutSum += st.cutSize;
            bruteSum += truth;
            ++res.points;
        }
        if (levels == 1) {  // the default estimator's figures
            res.meanCutSize = cutSum / std::max<size_t>(1, rs.size());
            res.meanBrute = bruteSum / std::max<size_t>(1, rs.size());
        }
    }
    ::testing::Test::RecordProperty("worst_error_over_bound", std::to_string(res.worstRatio));
    ::testing::Test::RecordProperty("mean_cut_size", std::to_string(res.meanCutSize));
    std::printf("[stress] worst |cut - brute| / bound %.4g, mean cut size %.1f, mean brute luminance %.4g, "
                "%d points, %d violations\n",
                res.worstRatio, res.meanCutSize, res.meanBrute, res.points, res.violations);
    return res;
}

}  // namespace lc::test
