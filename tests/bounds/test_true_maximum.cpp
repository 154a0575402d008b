// The search that gives the bound tests their truth (true_maximum.h), checked against what it replaces and
// against slower searches: it must find narrow peaks anywhere in the cluster, and never fall below a dense grid.
#include <gtest/gtest.h>

#include "tests/bounds/tightness_harness.h"
#include "tests/bounds/true_maximum.h"

using namespace lc;
using namespace lc::bt;

namespace {

// A dense grid over the box (n^3 points), then `zooms` rounds of a finer grid around the best point: slow, but
// with no assumption about where maxima sit.
template <class F>
double zoomingGridMax(const F& f, const Bounds3& box, int n, int zooms) {
    D3 lo(box.pMin), hi(box.pMax), best = lo;
    double bestV = -1;
    for (int z = 0; z <= zooms; ++z) {
        D3 step = (1.0 / (n - 1)) * (hi - lo);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) {
                    D3 y(lo.x + i * step.x, lo.y + j * step.y, lo.z + k * step.z);
                    double v = f(y);
                    if (v > bestV) {
                        bestV = v;
                        best = y;
                    }
                }
        // The next grid: two steps around the best point, inside the box.
        D3 a = best - 2.0 * step, b = best + 2.0 * step;
        lo = D3(std::max(a.x, double(box.pMin.x)), std::max(a.y, double(box.pMin.y)), std::max(a.z, double(box.pMin.z)));
        hi = D3(std::min(b.x, double(box.pMax.x)), std::min(b.y, double(box.pMax.y)), std::min(b.z, double(box.pMax.z)));
    }
    return bestV;
}

// Glossy lobes, from a nearly specular 1e-3 to 1: reflection (anisotropic), transmission, a coated base.
Material glossy(TestRng& r, int kind) {
    Material m;
    double a = r.logUniform(1e-3, 1), eta = r.chance(0.5) ? 1.5 : 1 / 1.5;
    if (kind == 0) m.addGGX(a, r.logUniform(1e-3, 1), 1, false, 1);
    if (kind == 1) m.addGGX(a, a, 1 / (eta * eta), true, eta);
    if (kind == 2) m.addCoatedGGX(a, a, 0.5, 1.5);
    return m;
}

}  // namespace

// Over random clusters (omni and oriented, regular and degenerate) and glossy lobes, the harness's truths of G,
// M |cos| and M G are never below a 24^3 grid zoomed 5 times (to ~1e-7 of the box) by more than 1e-4.
TEST(TrueMaximum, SearchIsNeverBelowAZoomingGrid) {
    TestRng r(77);
    int below = 0, configs = 600, evaluations = 0;
    double worst = 1;
    for (int i = 0; i < configs; ++i) {
        Material mat = glossy(r, i % 3);
        LightType type = i % 2 ? LightType::Oriented : LightType::Omni;
        Config c = makeBoxConfig(r, type, i % 5 == 4);
        BoxTerms t(c, type, mat);
        BoxTruth searched = boxTruth(type, c, mat, &evaluations);
        const double grid[3] = {zoomingGridMax([&](D3 y) { return t.g(y); }, c.box, 24, 5),
                                zoomingGridMax([&](D3 y) { return t.m(y); }, c.box, 24, 5),
                                zoomingGridMax([&](D3 y) { return t.mg(y); }, c.box, 24, 5)};
        const double found[3] = {searched.g, searched.m, searched.mg};
        for (int k = 0; k < 3; ++k) {
            if (!(found[k] < grid[k] * (1 - 1e-4))) continue;
            ++below;
            worst = std::min(worst, found[k] / grid[k]);
            if (below <= 3)
                ADD_FAILURE() << "config " << i << " term " << k << ": search " << found[k] << ", grid " << grid[k];
        }
    }
    std::printf("search below the grid in %d of %d terms (worst %.6g), %.0f evaluations per configuration\n", below,
                3 * configs, worst, double(evaluations) / configs);
    EXPECT_EQ(below, 0) << "worst search / grid " << worst;
}

// A lobe narrower than any sampling would find (alpha = 1e-4), its peak direction inside a large cluster: the
// search reaches the peak's value from the seeds, in boxes and in cones.
TEST(TrueMaximum, FindsNarrowPeaksInsideLargeClusters) {
    TestRng r(78);
    for (int i = 0; i < 200; ++i) {
        Material mat;
        mat.addGGX(1e-4, 1e-4, 1, false, 1);
        D3 wo = uniformSphere(r);
        if (wo.z < 0.05) wo.z = 0.05 + r.u() * 0.9;
        wo = normd(wo);
        D3 mirror(-wo.x, -wo.y, wo.z);
        double peak = refFCos(mat.ref, wo, mirror);
        // A box around a point along the mirror direction, offset so that no seed of the box sits on it.
        D3 centre = 5.0 * mirror + D3(r.uniform(-0.5, 0.5), r.uniform(-0.5, 0.5), r.uniform(-0.5, 0.5));
        Bounds3 box((centre - D3(1, 1, 1)).f(), (centre + D3(1, 1, 1)).f());
        int evals = 0;
        auto m = [&](D3 y) { return dotd(y, y) > 0 ? refFCos(mat.ref, wo, normd(y)) : 0.0; };
        std::vector<D3> seeds = {D3(box.pMin), D3(box.pMax)};
        for (const D3& d : lobePeaks(mat.ref, wo)) seeds.push_back(5.0 * d);
        double searched = maximizeOverBox(m, box, D3(0, 0, 0), seeds, SearchBudget(), &evals);
        EXPECT_GE(searched, peak * (1 - 1e-3)) << "box " << i;
        // A cone of half-angle 0.3 rad whose axis is 0.2 rad off the peak, seeded as the harness seeds cones:
        // the axis and the lobes' peaks, here outside the cone (projected onto its rim).
        D3 t1, t2;
        basisD(mirror, &t1, &t2);
        D3 axis = normd(std::cos(0.2) * mirror + std::sin(0.2) * t1);
        std::vector<D3> coneSeeds = lobePeaks(mat.ref, wo);
        coneSeeds.push_back(axis);
        D3 outside = normd(std::cos(0.6) * mirror + std::sin(0.6) * t1);  // the peak moved out of the cone
        coneSeeds[2] = outside;
        double cone = maximizeOverCone([&](D3 w) { return refFCos(mat.ref, wo, w); }, axis, std::cos(0.3), coneSeeds,
                                       SearchBudget(), &evals);
        EXPECT_GE(cone, peak * (1 - 1e-3)) << "cone " << i;
    }
}
