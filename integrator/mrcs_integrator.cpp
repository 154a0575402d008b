// `mrcs` as a ManyLightIntegrator (driver.h): matrix row-column sampling (mrcs.h) over the whole image's gather
// points, scope Image. A matrix entry is a pixel's sum over its gather points of strength x M G V I (the film
// weights are in the strengths), so rows and columns cover anti-aliasing, depth of field and motion blur as `vpl`
// with gatherscope image does, pixel for pixel; a point meets only its time instant's lights.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>

#include "base/rng.h"
#include "integrator/driver.h"
#include "integrator/mrcs.h"

namespace lc {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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
            {"mrcs.shadowrays", "shadow rays the column pass cast per camera sample of the pixel"}};
        return aovs;
    }
    enum Aov { kShadowRays };

    void shadeImage(const ManyLightHost& host, const std::vector<GatherBuffer>& buffers, std::vector<RGB>* sums,
                    std::vector<float>* aovSums) const override;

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
    std::vector<int32_t> sampleRows(const std::vector<std::vector<const GatherPoint*>>& byPixel) const;
    ReducedMatrix reducedMatrix(const ManyLightHost& host, const std::vector<int32_t>& rows,
                                const std::vector<std::vector<const GatherPoint*>>& byPixel) const;
    void reportMethod(StatsSink& out, const Counters& t) const override;

    MrcsSettings settings_;
    // What the last image did (one shadeImage call per image).
    struct ImageStats {
        double rowsSeconds = 0, clusteringSeconds = 0, columnsSeconds = 0;
        size_t rows = 0, clusters = 0, zeroColumns = 0, matrixBytes = 0;
        long long rowRays = 0;
    };
    mutable ImageStats stats_;
};

// One pixel per band of `rows` equal bands of the pixel indices (scanline order), among the pixels with gather
// points; a band without any gives no row.
std::vector<int32_t> MrcsIntegrator::sampleRows(
    const std::vector<std::vector<const GatherPoint*>>& byPixel) const {
    std::vector<int32_t> lit;
    for (size_t p = 0; p < byPixel.size(); ++p)
        if (!byPixel[p].empty()) lit.push_back(int32_t(p));
    const size_t n = std::min(lit.size(), size_t(settings_.rows));
    std::vector<int32_t> rows;
    RNG rng(hashValues(uint64_t(vplSettings_.seed), 0x520f5));
    for (size_t k = 0; k < n; ++k) {
        size_t first = k * lit.size() / n, last = (k + 1) * lit.size() / n;
        rows.push_back(lit[first + std::min(last - first - 1, size_t(rng.uniform() * float(last - first)))]);
    }
    return rows;
}

ReducedMatrix MrcsIntegrator::reducedMatrix(const ManyLightHost& host, const std::vector<int32_t>& rows,
                                            const std::vector<std::vector<const GatherPoint*>>& byPixel) const {
    ReducedMatrix m;
    m.rows = rows.size();
    m.lights = vpls_.lights.size();
    m.values.assign(m.rows * m.lights, RGB(0.f));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m.lights), [&](const tbb::blocked_range<size_t>& r) {
        Counters& c = threadCounters();
        for (size_t i = r.begin(); i < r.end(); ++i)
            for (size_t k = 0; k < rows.size(); ++k) {
                RGB sum(0.f);
                for (const GatherPoint* g : byPixel[size_t(rows[k])])
                    sum += g->strength * lightAt(host, vpls_.lights[i], g->sp, c);
                m.values[i * m.rows + k] = sum;
            }
    });
    return m;
}

void MrcsIntegrator::shadeImage(const ManyLightHost& host, const std::vector<GatherBuffer>& buffers,
                                std::vector<RGB>* sums, std::vector<float>* aovSums) const {
    const size_t nAovs = aovs().size();
    std::vector<std::vector<const GatherPoint*>> byPixel(sums->size());
    std::vector<const GatherPoint*> points;
    for (const GatherBuffer& b : buffers)
        for (const GatherPoint& g : b.points) {
            byPixel[size_t(g.pixel)].push_back(&g);
            points.push_back(&g);
        }
    stats_ = ImageStats();
    auto t0 = std::chrono::steady_clock::now();
    std::vector<int32_t> rows = sampleRows(byPixel);
    long long raysBefore = totals().shadowRays;
    ReducedMatrix m = reducedMatrix(host, rows, byPixel);
    stats_.rowRays = totals().shadowRays - raysBefore;
    stats_.rowsSeconds = secondsSince(t0);
    stats_.rows = rows.size();
    stats_.matrixBytes = m.values.size() * sizeof(RGB);
    t0 = std::chrono::steady_clock::now();
    std::vector<ColumnCluster> clusters = clusterColumns(m, settings_.columns, uint64_t(vplSettings_.seed));
    stats_.clusteringSeconds = secondsSince(t0);
    stats_.clusters = clusters.size();
    size_t clustered = 0;
    for (const ColumnCluster& c : clusters) clustered += c.lights.size();
    stats_.zeroColumns = m.lights - clustered;
    m = ReducedMatrix();  // (its memory is not needed by the column pass)
    // Columns: every point against each cluster's representative, scaled.
    t0 = std::chrono::steady_clock::now();
    std::vector<RGB> values(points.size());
    std::vector<float> rays(points.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size()), [&](const tbb::blocked_range<size_t>& r) {
        Counters& c = threadCounters();
        for (size_t j = r.begin(); j < r.end(); ++j) {
            long long before = c.shadowRays;
            RGB sum(0.f);
            for (const ColumnCluster& cl : clusters)
                sum += lightAt(host, vpls_.lights[cl.representative], points[j]->sp, c) * cl.scale;
            values[j] = points[j]->strength * sum;
            rays[j] = float(c.shadowRays - before);
            c.shadingPoints++;
        }
    });
    for (size_t j = 0; j < points.size(); ++j) {
        size_t p = size_t(points[j]->pixel);
        (*sums)[p] += values[j];
        (*aovSums)[p * nAovs + kShadowRays] += rays[j];
    }
    stats_.columnsSeconds = secondsSince(t0);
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
}

}  // namespace

std::unique_ptr<ManyLightIntegrator> makeMrcsIntegrator(const VPLSettings& vplSettings,
                                                        const MrcsSettings& settings) {
    return std::make_unique<MrcsIntegrator>(vplSettings, settings);
}

}  // namespace lc
