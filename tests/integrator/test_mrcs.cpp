// Matrix row-column sampling's clustering (integrator/mrcs.h): the cost identity against its pairwise definition,
// every nonzero column in exactly one cluster with a representative drawn from it, the degenerate inputs, and the
// estimator unbiased over the draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "base/rng.h"
#include "integrator/mrcs.h"
#include "integrator/near_lights.h"

using namespace lc;

namespace {

// A rows x lights matrix of lights in `groups` directions (each light a scaled, slightly perturbed copy of its
// group's column, as lights near each other are), with every `zeroEvery`-th column zero (0: none).
ReducedMatrix groupedMatrix(size_t rows, size_t lights, int groups, size_t zeroEvery, uint64_t seed) {
    RNG rng(seed);
    std::vector<std::vector<RGB>> base(size_t(groups), std::vector<RGB>(rows, RGB(0.f)));
    for (auto& g : base)
        for (RGB& v : g) {
            float r = rng.uniform(), gg = rng.uniform(), b = rng.uniform();
            v = RGB(r, gg, b);
        }
    ReducedMatrix m;
    m.rows = rows;
    m.lights = lights;
    m.values.resize(rows * lights);
    for (size_t i = 0; i < lights; ++i) {
        bool zero = zeroEvery && i % zeroEvery == 0;
        float scale = 0.1f + 2 * rng.uniform();
        const std::vector<RGB>& g = base[i % size_t(groups)];
        for (size_t k = 0; k < rows; ++k) {
            float jitter = 1 + 0.1f * (rng.uniform() - 0.5f);
            m.values[i * rows + k] = zero ? RGB(0.f) : g[k] * (scale * jitter);
        }
    }
    return m;
}

// Every nonzero column in exactly one cluster, none of the zero ones; representatives of their cluster with the
// scale that makes the estimate unbiased.
void expectValidClustering(const ReducedMatrix& m, const std::vector<ColumnCluster>& clusters, int budget) {
    EXPECT_LE(clusters.size(), size_t(budget));
    std::vector<int> seen(m.lights, 0);
    for (const ColumnCluster& c : clusters) {
        ASSERT_FALSE(c.lights.empty());
        double w = 0;
        bool repInside = false;
        for (uint32_t i : c.lights) {
            seen[i]++;
            w += columnNorm(m, i);
            repInside |= i == c.representative;
        }
        EXPECT_TRUE(repInside);
        EXPECT_GT(columnNorm(m, c.representative), 0);
        EXPECT_NEAR(c.scale, w / columnNorm(m, c.representative), 1e-4 * c.scale);
    }
    for (size_t i = 0; i < m.lights; ++i) EXPECT_EQ(seen[i], columnNorm(m, i) > 0 ? 1 : 0) << "column " << i;
}

}  // namespace

TEST(ColumnClustering, CostIdentityMatchesThePairwiseDefinition) {
    ReducedMatrix m = groupedMatrix(12, 60, 5, 7, 1);
    RNG rng(2);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<uint32_t> subset;
        for (uint32_t i = 0; i < m.lights; ++i)
            if (rng.uniform() < 0.3f) subset.push_back(i);
        double fast = clusterCost(m, subset), slow = pairwiseClusterCost(m, subset);
        EXPECT_NEAR(fast, slow, 1e-6 * slow + 1e-9) << "trial " << trial;
    }
    // Parallel columns cost nothing (the identity is clamped at 0 where rounding takes it below).
    ReducedMatrix parallel = groupedMatrix(8, 10, 1, 0, 3);
    for (size_t k = 0; k < parallel.values.size(); ++k) parallel.values[k] = parallel.values[k % 8];
    std::vector<uint32_t> all(10);
    std::iota(all.begin(), all.end(), 0u);
    EXPECT_GE(clusterCost(parallel, all), 0.0);
    EXPECT_LT(clusterCost(parallel, all), 1e-4 * pairwiseClusterCost(m, all) + 1e-6);
}

TEST(ColumnClustering, EveryNonzeroColumnOnceAndGroupsStayTogether) {
    ReducedMatrix m = groupedMatrix(20, 600, 6, 9, 4);
    for (int budget : {1, 6, 20, 100}) {
        std::vector<ColumnCluster> c = clusterColumns(m, budget, 5);
        expectValidClustering(m, c, budget);
        if (budget >= 6) {
            // Six directions and budget >= 6: the clustering's cost is far below that of one cluster of all.
            double cost = 0;
            for (const ColumnCluster& cl : c) cost += clusterCost(m, cl.lights);
            std::vector<uint32_t> all;
            for (const ColumnCluster& cl : c) all.insert(all.end(), cl.lights.begin(), cl.lights.end());
            EXPECT_LT(cost, 0.05 * clusterCost(m, all)) << "budget " << budget;
        }
    }
}

TEST(ColumnClustering, DegenerateInputs) {
    // Fewer lights than clusters: one cluster per nonzero column, scale 1 (exact).
    ReducedMatrix few = groupedMatrix(6, 8, 3, 4, 6);
    std::vector<ColumnCluster> c = clusterColumns(few, 50, 1);
    expectValidClustering(few, c, 50);
    EXPECT_EQ(c.size(), 6u);  // columns 0 and 4 are zero
    for (const ColumnCluster& cl : c) EXPECT_EQ(cl.scale, 1.f);
    // One light; every column zero (no sampled row sees any light); a single row.
    ReducedMatrix one = groupedMatrix(4, 1, 1, 0, 7);
    c = clusterColumns(one, 10, 1);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].representative, 0u);
    ReducedMatrix dark = groupedMatrix(5, 40, 2, 1, 8);
    EXPECT_TRUE(clusterColumns(dark, 10, 1).empty());
    ReducedMatrix row = groupedMatrix(1, 300, 4, 0, 9);
    expectValidClustering(row, clusterColumns(row, 30, 1), 30);
    // A column with a NaN entry is left out like a zero one (it would poison every cost).
    ReducedMatrix bad = groupedMatrix(5, 30, 2, 0, 10);
    bad.values[3 * 5 + 2] = RGB(NAN, 0.f, 0.f);
    c = clusterColumns(bad, 10, 1);
    for (const ColumnCluster& cl : c)
        for (uint32_t i : cl.lights) EXPECT_NE(i, 3u);
}

// Over many seeds (new clusters and representatives each time), the mean of each pixel's estimate, the sum over
// clusters of scale x the representative's full column, is the sum of every nonzero light's column.
TEST(ColumnClustering, EstimateIsUnbiasedOverTheDraws) {
    const size_t pixels = 40, lights = 200, rows = 8;
    ReducedMatrix full = groupedMatrix(pixels, lights, 5, 0, 11);  // the whole image's matrix
    ReducedMatrix reduced;
    reduced.rows = rows;
    reduced.lights = lights;
    for (size_t i = 0; i < lights; ++i)
        for (size_t k = 0; k < rows; ++k) reduced.values.push_back(full.values[i * pixels + k * (pixels / rows)]);
    std::vector<double> truth(pixels, 0.0), mean(pixels, 0.0), meanSq(pixels, 0.0);
    for (size_t i = 0; i < lights; ++i)
        for (size_t p = 0; p < pixels; ++p) truth[p] += full.values[i * pixels + p].luminance();
    const int draws = 3000;
    for (int d = 0; d < draws; ++d) {
        std::vector<ColumnCluster> c = clusterColumns(reduced, 12, uint64_t(d));
        for (size_t p = 0; p < pixels; ++p) {
            double est = 0;
            for (const ColumnCluster& cl : c)
                est += cl.scale * full.values[cl.representative * pixels + p].luminance();
            mean[p] += est / draws;
            meanSq[p] += est * est / draws;
        }
    }
    for (size_t p = 0; p < pixels; ++p) {
        double sigma = std::sqrt(std::max(0.0, meanSq[p] - mean[p] * mean[p]) / draws);
        EXPECT_NEAR(mean[p], truth[p], 5 * sigma + 1e-6 * truth[p]) << "pixel " << p;
    }
}

// The near-light grid (integrator/near_lights.h) finds exactly the positioned lights of the point's instant
// closer than the radius, each once, at every scale (lights spread over 1e5 radii: cells' keys wrap).
TEST(NearLightGrid, FindsExactlyTheLightsWithinTheRadius) {
    RNG rng(11);
    VPLSet set;
    set.instants = 2;
    const float radius = 0.05f;
    for (int i = 0; i < 4000; ++i) {
        VPL v;
        float spread = i % 4 == 0 ? 5000.f : 1.f;  // a quarter spread over 1e5 cells
        v.p = Point3(spread * rng.uniform(), spread * rng.uniform(), rng.uniform() * 0.3f);
        v.kind = i % 10 == 0 ? VPLKind::Directional : VPLKind::Omni;
        v.instant = uint16_t(i % 2);
        set.lights.push_back(v);
    }
    NearLightGrid grid(set, radius);
    int found = 0;
    for (int q = 0; q < 300; ++q) {
        Point3 p = set.lights[size_t(rng.uniform() * 3999)].p + Vec3(0.03f * rng.uniform(), 0.f, 0.f);
        uint16_t instant = uint16_t(q % 2);
        std::vector<uint32_t> near;
        grid.near(p, instant, &near);
        std::sort(near.begin(), near.end());
        std::vector<uint32_t> expected;
        for (uint32_t i = 0; i < set.lights.size(); ++i) {
            const VPL& v = set.lights[i];
            if (v.kind != VPLKind::Directional && v.instant == instant && lengthSquared(v.p - p) < radius * radius)
                expected.push_back(i);
        }
        EXPECT_EQ(near, expected) << "query " << q;
        found += int(near.size());
    }
    EXPECT_GT(found, 300);  // the queries do find lights
}
