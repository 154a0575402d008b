// `mrcs` as a ManyLightIntegrator (driver.h): matrix row-column sampling (mrcs.h) over the whole image's gather
// points, scope Image. A matrix entry is a pixel's sum over its gather points of strength x M G V I (the film
// weights are in the strengths), so rows and columns cover anti-aliasing, depth of field and motion blur as `vpl`
// with gatherscope image does, pixel for pixel; a point meets only its time instant's lights.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "base/clock.h"
#include "base/rng.h"
#include "integrator/driver.h"
#include "integrator/mrcs.h"
#include "integrator/near_lights.h"

namespace lc {

namespace {

class MrcsIntegrator final : public ManyLightIntegrator {
  public:
    MrcsIntegrator(const VPLSettings& vs, const MrcsSettings& ms) : ManyLightIntegrator(vs), settings_(ms) {
        vplSettings_.gatherScope = GatherScope::Image;
    }
    std::string name() const override { return "mrcs"; }
    std::string settingsText() const override {
        return lc::settingsText(vplSettings_) + " " + lc::settingsText(settings_);
    }
    GatherScope scope() const override { return GatherScope::Image; }
    const std::vector<AovDefinition>& aovs() const override {
        static const std::vector<AovDefinition> aovs = {
            {"mrcs.shadowrays", "shadow rays the column pass cast per camera sample of the pixel"},
            {"mrcs.row", "the pixel's gather points per camera sample where the pixel was a row, else 0"},
            {"mrcs.nearlights", "VPLs within the near radius whose light was computed exactly, per camera sample"}};
        return aovs;
    }
    enum Aov { kShadowRays, kRow, kNearLights };

    void shadeImage(const ManyLightHost& host, const std::vector<GatherBuffer>& buffers, const PixelGrid& grid,
                    std::vector<RGB>* sums, std::vector<float>* aovSums) const override;

  private:
    // One gather point alone (a renderer driving mrcs per sample): a matrix of one row, every light.
    RGB shade(const ManyLightHost& host, const ShadingPoint& sp, Counters& c, AovSink*) const override {
        c.shadingPoints++;
        RGB L(0.f);
        for (size_t i = vpls_.instantBegin[sp.instant]; i < vpls_.instantBegin[sp.instant + 1u]; ++i)
            L += lightAt(host, vpls_.lights[i], sp, c);
        return L;
    }
    // M G V I of one light at a point (0 across instants), counting its shadow ray.
    RGB lightAt(const ManyLightHost& host, const VPL& v, const ShadingPoint& sp, Counters& c) const {
        if (v.instant != sp.instant) return RGB(0.f);
        RGB u = vplUnshadowed(v, sp, vpls_.minDist2);
        if (u.isBlack()) return u;
        c.shadowRays++;
        return u * vplTransmittance(v, sp, host);
    }
    Counters& threadCounters() const {
        return counters_[size_t(std::max(0, tbb::this_task_arena::current_thread_index()))];
    }
    std::vector<int32_t> sampleRows(const std::vector<std::vector<const GatherPoint*>>& byPixel,
                                    const PixelGrid& grid) const;
    ReducedMatrix reducedMatrix(const ManyLightHost& host, const std::vector<int32_t>& rows,
                                const std::vector<std::vector<const GatherPoint*>>& byPixel) const;
    void renderColumns(const ManyLightHost& host, const std::vector<const GatherPoint*>& points,
                       const std::vector<ColumnCluster>& clusters, std::vector<RGB>* values,
                       std::vector<float>* rays) const;
    void renderColumnsOfRun(const ManyLightHost& host, const std::vector<const GatherPoint*>& points,
                            const std::vector<ColumnCluster>& clusters, size_t begin, size_t end,
                            std::vector<RGB>* values, std::vector<float>* rays) const;
    float nearRadius(const std::vector<int32_t>& rows,
                     const std::vector<std::vector<const GatherPoint*>>& byPixel) const;
    void addNearLights(const ManyLightHost& host, const std::vector<const GatherPoint*>& points,
                       std::vector<RGB>* values, std::vector<float>* count) const;
    // The far part of a light at a point: its light with 1/d^2 clamped at the near radius (the whole of it
    // beyond that radius); what the rows and columns carry.
    RGB farUnshadowed(const VPL& v, const ShadingPoint& sp) const { return vplUnshadowed(v, sp, farMinDist2_); }
    void reportMethod(StatsSink& out, const Counters& t) const override;

    MrcsSettings settings_;
    mutable float farMinDist2_ = 0;  // max(minDist2, near radius^2), set per image
    // What the last image did (one shadeImage call per image).
    struct ImageStats {
        double rowsSeconds = 0, clusteringSeconds = 0, columnsSeconds = 0, nearSeconds = 0;
        float nearRadius = 0;
        size_t rows = 0, clusters = 0, zeroColumns = 0, matrixBytes = 0;
        long long rowRays = 0, nearRays = 0;
    };
    mutable ImageStats stats_;
};

// Sums over `segments` (all of one light) of unshadowed[k] x transmittance into (*into)[target[k]], the shadow
// rays traced as one batch; counts them.
struct SegmentBatch {
    std::vector<ShadowSegment> segments;
    std::vector<RGB> unshadowed, transmittance;
    std::vector<uint32_t> target;
    void clear() { segments.clear(), unshadowed.clear(), target.clear(); }
    void add(const ShadowSegment& s, const RGB& u, uint32_t t) {
        segments.push_back(s), unshadowed.push_back(u), target.push_back(t);
    }
    void trace(const ManyLightHost& host, RGB* into, long long* rays) {
        transmittance.resize(segments.size());
        host.transmittances(segments.data(), segments.size(), transmittance.data());
        for (size_t k = 0; k < segments.size(); ++k) into[target[k]] += unshadowed[k] * transmittance[k];
        *rays += (long long)segments.size();
    }
};

// One pixel drawn among the lit ones (those with gather points) of each of `rows` 2-D blocks of the grid: ny bands
// of rows, band j cut across into its share of the blocks, so that the blocks are about square. A block without
// lit pixels gives no row; with no more lit pixels than rows, every one is a row.
std::vector<int32_t> MrcsIntegrator::sampleRows(const std::vector<std::vector<const GatherPoint*>>& byPixel,
                                                const PixelGrid& grid) const {
    std::vector<int32_t> rows;
    size_t lit = 0;
    for (const auto& points : byPixel) lit += points.empty() ? 0 : 1;
    if (lit <= size_t(settings_.rows)) {
        for (size_t p = 0; p < byPixel.size(); ++p)
            if (!byPixel[p].empty()) rows.push_back(int32_t(p));
        return rows;
    }
    size_t width = size_t(grid.width), height = size_t(grid.height);
    if (width * height != byPixel.size()) width = byPixel.size(), height = 1;  // no grid: bands of indices
    const size_t n = size_t(settings_.rows);
    const size_t bands = std::clamp<size_t>(
        size_t(std::lround(std::sqrt(double(n) * double(height) / double(width)))), 1, std::min(n, height));
    RNG rng(hashValues(uint64_t(vplSettings_.seed), 0x520f5));
    std::vector<int32_t> candidates;
    for (size_t j = 0; j < bands; ++j) {
        const size_t y0 = j * height / bands, y1 = (j + 1) * height / bands;
        const size_t blocks = n * (j + 1) / bands - n * j / bands;
        for (size_t i = 0; i < blocks; ++i) {
            const size_t x0 = i * width / blocks, x1 = (i + 1) * width / blocks;
            candidates.clear();
            for (size_t y = y0; y < y1; ++y)
                for (size_t x = x0; x < x1; ++x)
                    if (!byPixel[y * width + x].empty()) candidates.push_back(int32_t(y * width + x));
            if (candidates.empty()) continue;
            size_t k = std::min(candidates.size() - 1, size_t(rng.uniform() * float(candidates.size())));
            rows.push_back(candidates[k]);
        }
    }
    return rows;
}

// Every row's gather points against every light, in parallel over the lights; each light's rays go as one batch.
ReducedMatrix MrcsIntegrator::reducedMatrix(const ManyLightHost& host, const std::vector<int32_t>& rows,
                                            const std::vector<std::vector<const GatherPoint*>>& byPixel) const {
    ReducedMatrix m;
    m.rows = rows.size();
    m.lights = vpls_.lights.size();
    m.values.assign(m.rows * m.lights, RGB(0.f));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m.lights), [&](const tbb::blocked_range<size_t>& r) {
        Counters& c = threadCounters();
        SegmentBatch batch;
        for (size_t i = r.begin(); i < r.end(); ++i) {
            const VPL& v = vpls_.lights[i];
            batch.clear();
            for (size_t k = 0; k < rows.size(); ++k)
                for (const GatherPoint* g : byPixel[size_t(rows[k])]) {
                    if (v.instant != g->sp.instant) continue;
                    RGB u = farUnshadowed(v, g->sp);
                    if (!u.isBlack()) batch.add(vplShadowSegment(v, g->sp), g->strength * u, uint32_t(k));
                }
            batch.trace(host, &m.values[i * m.rows], &c.shadowRays);
        }
    });
    return m;
}

// Every gather point against each cluster's representative, scaled: one light at a time over a run of points
// that lie together in the image, so that its shadow rays are coherent and go as one batch.
void MrcsIntegrator::renderColumns(const ManyLightHost& host, const std::vector<const GatherPoint*>& points,
                                   const std::vector<ColumnCluster>& clusters, std::vector<RGB>* values,
                                   std::vector<float>* rays) const {
    values->assign(points.size(), RGB(0.f));
    rays->assign(points.size(), 0.f);
    constexpr size_t kRun = 256;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), kRun),
                      [&](const tbb::blocked_range<size_t>& r) {
                          renderColumnsOfRun(host, points, clusters, r.begin(), r.end(), values, rays);
                      });
}

// renderColumns over the points [begin, end).
void MrcsIntegrator::renderColumnsOfRun(const ManyLightHost& host, const std::vector<const GatherPoint*>& points,
                                        const std::vector<ColumnCluster>& clusters, size_t begin, size_t end,
                                        std::vector<RGB>* values, std::vector<float>* rays) const {
    Counters& c = threadCounters();
    SegmentBatch batch;
    std::vector<RGB> sums(end - begin, RGB(0.f));
    for (const ColumnCluster& cl : clusters) {
        const VPL& v = vpls_.lights[cl.representative];
        batch.clear();
        for (size_t j = begin; j < end; ++j) {
            const ShadingPoint& sp = points[j]->sp;
            if (v.instant != sp.instant) continue;
            RGB u = farUnshadowed(v, sp);
            if (u.isBlack()) continue;
            batch.add(vplShadowSegment(v, sp), u * cl.scale, uint32_t(j - begin));
            (*rays)[j] += 1;
        }
        batch.trace(host, sums.data(), &c.shadowRays);
    }
    for (size_t j = begin; j < end; ++j) (*values)[j] = points[j]->strength * sums[j - begin];
    c.shadingPoints += (long long)(end - begin);
}

// The radius within which the rows' gather points have `nearlights` lights facing them on average (positioned
// lights of their instant that emit toward the point, on the side its shading normal faces; transmission is not
// counted): from a histogram of their distances, 8 bins an octave of distance (a bin's upper edge).
float MrcsIntegrator::nearRadius(const std::vector<int32_t>& rows,
                                 const std::vector<std::vector<const GatherPoint*>>& byPixel) const {
    if (settings_.nearLights == 0) return 0;
    constexpr int kBinsPerOctave = 8, kOctaves = 40;  // down to 2^-39 of the scene's diameter
    const float top = 2 * vpls_.sceneRadius;
    std::vector<double> histogram(kBinsPerOctave * kOctaves, 0.0);
    size_t points = 0;
    for (int32_t row : rows)
        for (const GatherPoint* g : byPixel[size_t(row)]) {
            ++points;
            for (size_t i = vpls_.instantBegin[g->sp.instant]; i < vpls_.instantBegin[g->sp.instant + 1u]; ++i) {
                const VPL& v = vpls_.lights[i];
                if (v.kind == VPLKind::Directional) continue;
                Vec3 w = v.p - g->sp.p;
                if (!(dot(w, Vec3(g->sp.ns)) > 0) && !g->sp.inMedium()) continue;
                if (vplEmission(v, -normalize(w)) == 0) continue;
                float d = length(w) / top;  // octaves below the diameter: -log2(d)
                int bin = d >= 1 ? 0 : int(-std::log2(std::max(d, 1e-30f)) * kBinsPerOctave);
                histogram[size_t(std::min(bin, kBinsPerOctave * kOctaves - 1))] += 1;
            }
        }
    if (points == 0) return 0;
    // From the smallest distances up: the first bin whose upper edge holds nearlights lights on average.
    double within = 0;
    for (int bin = kBinsPerOctave * kOctaves - 1; bin >= 0; --bin) {
        within += histogram[size_t(bin)] / double(points);
        if (within >= double(settings_.nearLights)) return top * std::exp2(-float(bin) / kBinsPerOctave);
    }
    return top;
}

// Local lights (the near part, exact): every gather point against each light within the near radius of it, the
// light's whole 1/d^2 less the far part the columns estimate. A run of points' rays go as one batch.
void MrcsIntegrator::addNearLights(const ManyLightHost& host, const std::vector<const GatherPoint*>& points,
                                   std::vector<RGB>* values, std::vector<float>* count) const {
    if (!(farMinDist2_ > vpls_.minDist2)) return;
    NearLightGrid grid(vpls_, std::sqrt(farMinDist2_));
    if (grid.empty()) return;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        Counters& c = threadCounters();
        SegmentBatch batch;
        std::vector<uint32_t> near;
        std::vector<RGB> sums(r.size(), RGB(0.f));
        for (size_t j = r.begin(); j < r.end(); ++j) {
            const ShadingPoint& sp = points[j]->sp;
            near.clear();
            grid.near(sp.p, sp.instant, &near);
            for (uint32_t i : near) {
                const VPL& v = vpls_.lights[i];
                // The whole light less its far part: the same BSDF value times the difference of the two
                // clamped 1/d^2, 1/max(d^2, minDist^2) - 1/max(d^2, R^2) (a point in the grid has no direction).
                const float d2 = lengthSquared(v.p - sp.p);
                const float share = 1 - std::max(d2, vpls_.minDist2) / std::max(d2, farMinDist2_);
                if (!(share > 0)) continue;
                RGB u = vplUnshadowed(v, sp, vpls_.minDist2) * share;
                if (u.isBlack()) continue;
                batch.add(vplShadowSegment(v, sp), u, uint32_t(j - r.begin()));
                (*count)[j] += 1;
            }
        }
        batch.trace(host, sums.data(), &c.shadowRays);
        for (size_t j = r.begin(); j < r.end(); ++j) (*values)[j] += points[j]->strength * sums[j - r.begin()];
    });
}

// The gather points in 8x8 tiles of the grid (scanline order within a tile): runs of neighbours, for
// renderColumns.
std::vector<const GatherPoint*> tiledPoints(const std::vector<GatherBuffer>& buffers, const PixelGrid& grid) {
    std::vector<std::pair<uint64_t, const GatherPoint*>> keyed;
    const uint64_t width = uint64_t(std::max(1, grid.width)), tilesAcross = (width + 7) / 8;
    for (const GatherBuffer& b : buffers)
        for (const GatherPoint& g : b.points) {
            uint64_t x = uint64_t(g.pixel) % width, y = uint64_t(g.pixel) / width;
            uint64_t tile = (y / 8) * tilesAcross + x / 8;
            keyed.push_back({(tile << 6 | (y % 8) << 3 | (x % 8)), &g});
        }
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<const GatherPoint*> points;
    for (const auto& k : keyed) points.push_back(k.second);
    return points;
}

void MrcsIntegrator::shadeImage(const ManyLightHost& host, const std::vector<GatherBuffer>& buffers,
                                const PixelGrid& grid, std::vector<RGB>* sums, std::vector<float>* aovSums) const {
    const size_t nAovs = aovs().size();
    std::vector<std::vector<const GatherPoint*>> byPixel(sums->size());
    for (const GatherBuffer& b : buffers)
        for (const GatherPoint& g : b.points) byPixel[size_t(g.pixel)].push_back(&g);
    stats_ = ImageStats();
    auto t0 = std::chrono::steady_clock::now();
    std::vector<int32_t> rows = sampleRows(byPixel, grid);
    stats_.nearRadius = nearRadius(rows, byPixel);
    farMinDist2_ = std::max(vpls_.minDist2, stats_.nearRadius * stats_.nearRadius);
    long long raysBefore = totals().shadowRays;
    ReducedMatrix m = reducedMatrix(host, rows, byPixel);
    stats_.rowRays = totals().shadowRays - raysBefore;
    stats_.rowsSeconds = secondsSince(t0);
    stats_.rows = rows.size();
    for (int32_t p : rows) (*aovSums)[size_t(p) * nAovs + kRow] += float(byPixel[size_t(p)].size());
    stats_.matrixBytes = m.values.size() * sizeof(RGB);
    t0 = std::chrono::steady_clock::now();
    std::vector<ColumnCluster> clusters = clusterColumns(m, settings_.columns, uint64_t(vplSettings_.seed));
    stats_.clusteringSeconds = secondsSince(t0);
    stats_.clusters = clusters.size();
    size_t clustered = 0;
    for (const ColumnCluster& c : clusters) clustered += c.lights.size();
    stats_.zeroColumns = m.lights - clustered;
    m = ReducedMatrix();  // (its memory is not needed by the column pass)
    t0 = std::chrono::steady_clock::now();
    std::vector<const GatherPoint*> points = tiledPoints(buffers, grid);
    std::vector<RGB> values;
    std::vector<float> rays;
    renderColumns(host, points, clusters, &values, &rays);
    stats_.columnsSeconds = secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    raysBefore = totals().shadowRays;
    std::vector<float> nearLights(points.size(), 0.f);
    addNearLights(host, points, &values, &nearLights);
    stats_.nearRays = totals().shadowRays - raysBefore;
    stats_.nearSeconds = secondsSince(t0);
    for (size_t j = 0; j < points.size(); ++j) {
        size_t p = size_t(points[j]->pixel);
        (*sums)[p] += values[j];
        (*aovSums)[p * nAovs + kShadowRays] += rays[j];
        (*aovSums)[p * nAovs + kNearLights] += nearLights[j];
    }
}

void MrcsIntegrator::reportMethod(StatsSink& out, const Counters&) const {
    out.number("rows", double(stats_.rows));
    out.number("columns", double(stats_.clusters));
    out.number("zero_columns", double(stats_.zeroColumns));
    out.number("reduced_matrix_bytes", double(stats_.matrixBytes));
    out.number("reduced_matrix_seconds", stats_.rowsSeconds);
    out.number("reduced_matrix_shadow_rays", double(stats_.rowRays));
    out.number("clustering_seconds", stats_.clusteringSeconds);
    out.number("columns_seconds", stats_.columnsSeconds);
    out.number("near_light_radius", stats_.nearRadius);
    out.number("near_light_seconds", stats_.nearSeconds);
    out.number("near_light_shadow_rays", double(stats_.nearRays));
}

}  // namespace

std::unique_ptr<ManyLightIntegrator> makeMrcsIntegrator(const VPLSettings& vplSettings,
                                                        const MrcsSettings& settings) {
    return std::make_unique<MrcsIntegrator>(vplSettings, settings);
}

}  // namespace lc
