// Clustering of the reduced columns (mrcs.h; Hasan et al. 2007, section 4): sampling, then divide and conquer.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <queue>

#include "base/rng.h"
#include "integrator/mrcs.h"

namespace lc {

std::optional<SettingError> MrcsSettings::validate() const {
    if (rows < 1) return SettingError{"rows", "\"rows\" must be >= 1"};
    if (columns < 1) return SettingError{"columns", "\"columns\" must be >= 1"};
    if (nearLights < 0) return SettingError{"nearlights", "\"nearlights\" must be >= 0"};
    return std::nullopt;
}

namespace {

// A column as 3 x rows floats.
const float* flat(const ReducedMatrix& m, size_t light) { return &m.column(light)->r; }

double dot(const float* a, const float* b, size_t n) {
    double s = 0;
    for (size_t k = 0; k < n; ++k) s += double(a[k]) * double(b[k]);
    return s;
}

// 8 floats as one vector (GCC and Clang vector extensions): AVX where the CPU has it (dots4x2's AVX2 clone), two
// SSE registers otherwise.
// (Loaded by memcpy in place: a function returning one would change the ABI without AVX.)
typedef float Lanes __attribute__((vector_size(32)));

// The dot products of up to 4 columns with two centres x[0], x[1], in float: the sampling phase's inner loop
// (centres x columns x 3 rows multiply-adds), each load of a column serving two centres and each load of a
// centre four columns. Float is enough to pick the nearest centre; the costs themselves are summed in double.
// Cloned for AVX2 (chosen at load time), which halves the clustering's time on this machine.
__attribute__((target_clones("avx2", "default"))) void dots4x2(const ReducedMatrix& m, const uint32_t* lights,
                                                               size_t n, const float* const x[2], size_t n3,
                                                               float out[2][4]) {
    const float* c[4];
    for (size_t k = 0; k < 4; ++k) c[k] = flat(m, lights[std::min(k, n - 1)]);
    Lanes s[2][4] = {};
    size_t q = 0;
    for (; q + 8 <= n3; q += 8) {
        Lanes x0, x1, cv;
        std::memcpy(&x0, x[0] + q, sizeof(x0));
        std::memcpy(&x1, x[1] + q, sizeof(x1));
        for (size_t k = 0; k < 4; ++k) {
            std::memcpy(&cv, c[k] + q, sizeof(cv));
            s[0][k] += cv * x0;
            s[1][k] += cv * x1;
        }
    }
    for (size_t e = 0; e < 2; ++e)
        for (size_t k = 0; k < 4; ++k) {
            float sum = 0;
            for (int lane = 0; lane < 8; ++lane) sum += s[e][k][lane];
            for (size_t r = q; r < n3; ++r) sum += c[k][r] * x[e][r];
            out[e][k] = sum;
        }
}

// What the splits and costs of a set of columns need: sum of w and the summed column.
struct ClusterSums {
    double w = 0;
    std::vector<double> rho;
    double cost() const {
        double r2 = 0;
        for (double v : rho) r2 += v * v;
        return std::max(0.0, w * w - r2);
    }
};

ClusterSums sumsOf(const ReducedMatrix& m, const std::vector<uint32_t>& lights, const std::vector<double>& norms) {
    ClusterSums s;
    s.rho.assign(3 * m.rows, 0.0);
    for (uint32_t i : lights) {
        s.w += norms[i];
        const float* c = flat(m, i);
        for (size_t k = 0; k < s.rho.size(); ++k) s.rho[k] += c[k];
    }
    return s;
}

// Sampling (section 4.2): centres drawn with replacement in proportion to alpha_i, the cost of column i against
// all others, 2 (w_i W - rho_i . R); each column joins the centre c that costs it least, w_i (w_c / p_c)
// |x_i - x_c|^2: the centre stands for the columns it was drawn for (over its probability p_c), so a faint
// centre does not draw in columns of other directions just because it is faint.
std::vector<std::vector<uint32_t>> sampleClusters(const ReducedMatrix& m, const std::vector<uint32_t>& live,
                                                  const std::vector<double>& norms, int count, RNG& rng) {
    const size_t n3 = 3 * m.rows;
    ClusterSums all = sumsOf(m, live, norms);
    std::vector<double> alpha(live.size());
    std::vector<float> total(all.rho.begin(), all.rho.end());
    double alphaSum = 0;
    for (size_t j = 0; j < live.size(); ++j) {
        alpha[j] = std::max(0.0, 2 * (norms[live[j]] * all.w - dot(flat(m, live[j]), total.data(), n3)));
        alphaSum += alpha[j];
    }
    if (!(alphaSum > 0))  // every column parallel to the others: draw in proportion to norm instead
        for (size_t j = 0; j < live.size(); ++j) alphaSum += alpha[j] = norms[live[j]];
    std::vector<double> cdf(live.size());
    std::partial_sum(alpha.begin(), alpha.end(), cdf.begin());
    std::vector<uint32_t> centres;
    for (int k = 0; k < count; ++k) {
        double u = rng.uniform() * cdf.back();
        size_t j = size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
        centres.push_back(live[std::min(j, live.size() - 1)]);
    }
    std::sort(centres.begin(), centres.end());
    centres.erase(std::unique(centres.begin(), centres.end()), centres.end());
    std::vector<double> centreProbability;
    for (uint32_t c : centres) {
        size_t j = size_t(std::lower_bound(live.begin(), live.end(), c) - live.begin());
        centreProbability.push_back(std::max(alpha[j] / alphaSum, 1e-300));
    }
    std::vector<uint32_t> nearest(live.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, live.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<double> best(r.size(), INFINITY);
        for (size_t c = 0; c < centres.size(); c += 2) {
            const size_t c1 = std::min(c + 1, centres.size() - 1);  // an odd last centre goes twice
            const float* x[2] = {flat(m, centres[c]), flat(m, centres[c1])};
            for (size_t j = r.begin(); j < r.end(); j += 4) {
                const size_t n = std::min<size_t>(4, r.end() - j);
                float d[2][4];
                dots4x2(m, &live[j], n, x, n3, d);
                for (size_t e = 0; e < 2; ++e) {
                    const size_t centre = e == 0 ? c : c1;
                    const double wc = norms[centres[centre]], pc = centreProbability[centre];
                    for (size_t k = 0; k < n; ++k) {
                        double dist = (norms[live[j + k]] * wc - double(d[e][k])) / pc;
                        if (dist < best[j + k - r.begin()])
                            best[j + k - r.begin()] = dist, nearest[j + k] = uint32_t(centre);
                    }
                }
            }
        }
    });
    std::vector<std::vector<uint32_t>> clusters(centres.size());
    for (size_t j = 0; j < live.size(); ++j) clusters[nearest[j]].push_back(live[j]);
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(), [](const auto& c) { return c.empty(); }),
                   clusters.end());
    return clusters;
}

// Divide and conquer (section 4.3): the columns, projected on a random direction (normalised first), sorted, and
// cut where the two sides' costs add up to the least; running sums make every cut O(rows).
std::pair<std::vector<uint32_t>, std::vector<uint32_t>> splitCluster(const ReducedMatrix& m,
                                                                     const std::vector<uint32_t>& lights,
                                                                     const std::vector<double>& norms, RNG& rng) {
    const size_t n3 = 3 * m.rows;
    std::vector<float> dir(n3);
    for (float& d : dir) {  // Box-Muller: a Gaussian vector is a uniform direction
        float u1 = std::max(rng.uniform(), 1e-12f), u2 = rng.uniform();
        d = std::sqrt(-2 * std::log(u1)) * std::cos(6.2831853f * u2);
    }
    std::vector<std::pair<double, uint32_t>> order;
    for (uint32_t i : lights) order.push_back({dot(flat(m, i), dir.data(), n3) / norms[i], i});
    std::sort(order.begin(), order.end());
    ClusterSums total = sumsOf(m, lights, norms);
    double total2 = 0;
    for (double v : total.rho) total2 += v * v;
    // Prefix sums S: |S|^2 and T.S kept incrementally, so |T - S|^2 = |T|^2 - 2 T.S + |S|^2.
    std::vector<double> prefix(n3, 0.0);
    double prefixW = 0, prefix2 = 0, totalDotPrefix = 0, best = INFINITY;
    size_t bestCut = order.size() / 2;
    for (size_t k = 0; k + 1 < order.size(); ++k) {
        const float* c = flat(m, order[k].second);
        double sc = 0, tc = 0, cc = 0;
        for (size_t q = 0; q < n3; ++q)
            sc += prefix[q] * c[q], tc += total.rho[q] * c[q], cc += double(c[q]) * c[q];
        for (size_t q = 0; q < n3; ++q) prefix[q] += c[q];
        prefix2 += 2 * sc + cc;
        totalDotPrefix += tc;
        prefixW += norms[order[k].second];
        double left = std::max(0.0, prefixW * prefixW - prefix2);
        double restW = total.w - prefixW;
        double right = std::max(0.0, restW * restW - (total2 - 2 * totalDotPrefix + prefix2));
        if (left + right < best) best = left + right, bestCut = k + 1;
    }
    std::pair<std::vector<uint32_t>, std::vector<uint32_t>> halves;
    for (size_t k = 0; k < order.size(); ++k)
        (k < bestCut ? halves.first : halves.second).push_back(order[k].second);
    return halves;
}

}  // namespace

double columnNorm(const ReducedMatrix& m, size_t light) {
    const float* c = flat(m, light);
    return std::sqrt(dot(c, c, 3 * m.rows));
}

double clusterCost(const ReducedMatrix& m, const std::vector<uint32_t>& lights) {
    std::vector<double> norms(m.lights, 0.0);
    for (uint32_t i : lights) norms[i] = columnNorm(m, i);
    return sumsOf(m, lights, norms).cost();
}

double pairwiseClusterCost(const ReducedMatrix& m, const std::vector<uint32_t>& lights) {
    double sum = 0;
    const size_t n3 = 3 * m.rows;
    for (uint32_t i : lights)
        for (uint32_t j : lights) {
            double wi = columnNorm(m, i), wj = columnNorm(m, j);
            if (wi == 0 || wj == 0) continue;
            double d2 = 0;
            for (size_t q = 0; q < n3; ++q) {
                double d = flat(m, i)[q] / wi - flat(m, j)[q] / wj;
                d2 += d * d;
            }
            sum += wi * wj * d2;
        }
    return sum / 2;
}

std::vector<ColumnCluster> clusterColumns(const ReducedMatrix& m, int clusters, uint64_t seed) {
    std::vector<double> norms(m.lights);
    std::vector<uint32_t> live;  // the nonzero columns
    for (size_t i = 0; i < m.lights; ++i)
        if ((norms[i] = columnNorm(m, i)) > 0 && std::isfinite(norms[i])) live.push_back(uint32_t(i));
    std::vector<std::vector<uint32_t>> groups;
    RNG rng(hashValues(seed, 0x3c5));
    if (live.size() <= size_t(clusters)) {
        for (uint32_t i : live) groups.push_back({i});  // a column each: exact
    } else if (!live.empty()) {
        groups = sampleClusters(m, live, norms, std::max(1, 2 * clusters / 3), rng);
        // The costliest splittable cluster splits until the budget is spent.
        auto cost = [&](const std::vector<uint32_t>& g) {
            return g.size() < 2 ? -1.0 : sumsOf(m, g, norms).cost();
        };
        std::priority_queue<std::pair<double, size_t>> heap;
        for (size_t k = 0; k < groups.size(); ++k) heap.push({cost(groups[k]), k});
        while (groups.size() < size_t(clusters) && !heap.empty() && heap.top().first > 0) {
            size_t k = heap.top().second;
            heap.pop();
            auto [a, b] = splitCluster(m, groups[k], norms, rng);
            if (a.empty() || b.empty()) continue;
            groups[k] = std::move(a);
            groups.push_back(std::move(b));
            heap.push({cost(groups[k]), k});
            heap.push({cost(groups.back()), groups.size() - 1});
        }
    }
    // Representatives in proportion to norm, scaled so that each cluster's estimate is unbiased.
    std::vector<ColumnCluster> out;
    for (auto& g : groups) {
        ColumnCluster c;
        double w = 0;
        for (uint32_t i : g) w += norms[i];
        double u = rng.uniform() * w, run = 0;
        c.representative = g.back();
        for (uint32_t i : g)
            if ((run += norms[i]) > u) {
                c.representative = i;
                break;
            }
        c.scale = float(w / norms[c.representative]);
        c.lights = std::move(g);
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace lc
