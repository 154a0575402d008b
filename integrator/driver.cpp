#include "integrator/driver.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "base/clock.h"
#include "base/rng.h"

namespace lc {

namespace {

// Gather points per camera ray: the first non-delta hit and those its delta lobes lead to.
constexpr int kMaxPointsPerRay = 8;

}  // namespace

ManyLightIntegrator::~ManyLightIntegrator() = default;

const std::vector<AovDefinition>& ManyLightIntegrator::aovs() const {
    static const std::vector<AovDefinition> none;
    return none;
}

void ManyLightIntegrator::preprocess(const ManyLightHost& host, int threads) {
    auto t0 = std::chrono::steady_clock::now();
    vpls_ = generateVPLs(host, vplSettings_);
    vplSeconds_ = secondsSince(t0);
    shutterOpen_ = host.shutterTime(0.f);
    shutterClose_ = host.shutterTime(1.f);
    snapsTime_ = vpls_.instants > 1 || host.sceneMoves();
    // Per-image shading runs on TBB's threads, whose indices may reach its own concurrency.
    int indices = std::max({1, threads, tbb::this_task_arena::max_concurrency()});
    counters_.assign(size_t(indices), Counters());
    preprocessMethod(host);
}

RGB ManyLightIntegrator::li(const ManyLightHost& host, const CameraRay& ray, uint64_t pathSeed, int thread,
                            AovSink* aovs) const {
    thread_local GatherBuffer buffer;  // one camera sample's gather points, reused by the thread
    buffer.clear();
    RGB L = gather(host, ray, pathSeed, -1, 1.f, &buffer);
    Counters& c = counters_[size_t(thread)];
    for (const GatherPoint& g : buffer.points) L += g.strength * shade(host, g.sp, c, aovs);
    return L;
}

float ManyLightIntegrator::cameraSampleTime(float u) const {
    if (!snapsTime_) return u;  // a static scene: time changes nothing
    int n = vpls_.instants;
    int k = std::clamp(int(u * float(n)), 0, n - 1);
    return (float(k) + 0.5f) / float(n);
}

int ManyLightIntegrator::instantOf(float time) const {
    float span = shutterClose_ - shutterOpen_;
    if (vpls_.instants == 1 || !(span > 0)) return 0;
    return std::clamp(int((time - shutterOpen_) / span * float(vpls_.instants)), 0, vpls_.instants - 1);
}

RGB ManyLightIntegrator::gather(const ManyLightHost& host, const CameraRay& ray, uint64_t pathSeed, int32_t pixel,
                                float weight, GatherBuffer* out) const {
    size_t first = out->points.size();
    // A moving scene's points lie at their instant's time, where its VPLs were made (a pair meets only there).
    int instant = instantOf(ray.time);
    float time = snapsTime_ ? vpls_.instantTimes[size_t(instant)] : ray.time;
    RGB emitted = host.findGatherPoints(ray.o, ray.d, Normal3(0, 0, 0), time, pathSeed, kMaxPointsPerRay, out);
    for (size_t i = first; i < out->points.size(); ++i) {
        out->points[i].strength *= weight;
        out->points[i].pixel = pixel;
        out->points[i].sp.instant = uint16_t(instant);
    }
    out->samples++;
    out->weightSum += weight;
    return emitted;
}

RGB ManyLightIntegrator::shadePixel(const ManyLightHost& host, const GatherBuffer& pixel, int thread,
                                    AovSink* aovs) const {
    Counters& c = counters_[size_t(thread)];
    RGB sum(0.f);
    for (const GatherPoint& g : pixel.points) sum += g.strength * shade(host, g.sp, c, aovs);
    return sum;
}

namespace {
// One gather point's AOV values, summed into its own slots (no two threads share them).
struct PointAovs final : AovSink {
    float* values;
    explicit PointAovs(float* v) : values(v) {}
    void add(int channel, float value) override { values[channel] += value; }
};
}  // namespace

void ManyLightIntegrator::shadeImage(const ManyLightHost& host, const std::vector<GatherBuffer>& buffers,
                                     const PixelGrid&, std::vector<RGB>* sums, std::vector<float>* aovSums) const {
    const size_t nAovs = aovs().size();
    for (const GatherBuffer& b : buffers) {
        const size_t n = b.points.size();
        std::vector<RGB> values(n);
        std::vector<float> aovValues(n * nAovs, 0.f);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
            Counters& c = counters_[size_t(std::max(0, tbb::this_task_arena::current_thread_index()))];
            for (size_t i = r.begin(); i < r.end(); ++i) {
                PointAovs point(aovValues.data() + i * nAovs);
                values[i] = b.points[i].strength * shade(host, b.points[i].sp, c, &point);
            }
        });
        for (size_t i = 0; i < n; ++i) {
            size_t p = size_t(b.points[i].pixel);
            (*sums)[p] += values[i];
            for (size_t k = 0; k < nAovs; ++k) (*aovSums)[p * nAovs + k] += aovValues[i * nAovs + k];
        }
    }
}

ManyLightIntegrator::Counters ManyLightIntegrator::totals() const {
    Counters t;
    for (const Counters& c : counters_) {
        t.shadingPoints += c.shadingPoints;
        t.shadowRays += c.shadowRays;
        t.shadowRaysSkipped += c.shadowRaysSkipped;
        t.nodesVisited += c.nodesVisited;
        t.clustersCulled += c.clustersCulled;
        t.patchProofs += c.patchProofs;
        t.cutSizeSum += c.cutSizeSum;
        t.pixels += c.pixels;
        t.gatherSplits += c.gatherSplits;
        t.lightSplits += c.lightSplits;
        for (size_t i = 0; i < t.cutHistogram.size(); ++i) t.cutHistogram[i] += c.cutHistogram[i];
    }
    return t;
}

float ManyLightIntegrator::meanRadianceEstimate(const ManyLightHost& host,
                                                const std::function<RGB(const ShadingPoint&)>& estimate) const {
    double sum = 0;
    int count = 0;
    const int grid = 16;
    GatherBuffer buffer;
    for (int j = 0; j < grid; ++j)
        for (int i = 0; i < grid; ++i) {
            CameraRay r = host.cameraRay(Point2((i + 0.5f) / grid, (j + 0.5f) / grid));
            buffer.clear();
            float time = snapsTime_ ? vpls_.instantTimes[0] : r.time;
            host.findGatherPoints(r.o, r.d, Normal3(0, 0, 0), time, hashValues(i, j, 77), kMaxPointsPerRay,
                                  &buffer);
            for (const GatherPoint& g : buffer.points) sum += (g.strength * estimate(g.sp)).luminance();
            ++count;
        }
    return count ? float(sum / count) : 0.f;
}

void ManyLightIntegrator::reportStats(StatsSink& out) const {
    out.number("vpl_count", double(vpls_.lights.size()));
    out.number("vpl_direct_count", double(vpls_.directCount));
    out.number("vpl_indirect_count", double(vpls_.indirectCount));
    out.number("vpl_generation_seconds", vplSeconds_);
    out.number("vpl_min_distance", std::sqrt(vpls_.minDist2));
    out.number("time_instants", double(vpls_.instants));
    Counters total = totals();
    out.number("shading_points", double(total.shadingPoints));
    out.number("shadow_rays", double(total.shadowRays));
    out.number("shadow_rays_per_shading_point",
               total.shadingPoints ? double(total.shadowRays) / double(total.shadingPoints) : 0.0);
    reportMethod(out, total);
}

namespace {

class VPLIntegrator final : public ManyLightIntegrator {
  public:
    explicit VPLIntegrator(const VPLSettings& vs) : ManyLightIntegrator(vs) {}
    std::string name() const override { return "vpl"; }
    std::string settingsText() const override { return lc::settingsText(vplSettings_); }

  private:
    RGB shade(const ManyLightHost& host, const ShadingPoint& sp, Counters& c, AovSink*) const override {
        c.shadingPoints++;
        RGB L(0.f);
        // The lights of the point's instant only.
        size_t first = vpls_.instantBegin[sp.instant], last = vpls_.instantBegin[size_t(sp.instant) + 1];
        for (size_t i = first; i < last; ++i) {
            const VPL& v = vpls_.lights[i];
            RGB u = vplUnshadowed(v, sp, vpls_.minDist2);
            if (u.isBlack()) continue;  // zero without a ray (behind the surface or the light)
            c.shadowRays++;
            RGB t = vplTransmittance(v, sp, host);
            if (!t.isBlack()) L += u * t;
        }
        return L;
    }
};

class LightcutsIntegrator final : public ManyLightIntegrator {
  public:
    LightcutsIntegrator(const VPLSettings& vs, const LightcutSettings& ls)
        : ManyLightIntegrator(vs), settings_(ls) {}
    std::string name() const override { return "lightcuts"; }
    std::string settingsText() const override {
        return lc::settingsText(vplSettings_) + " " + lc::settingsText(settings_);
    }
    const std::vector<AovDefinition>& aovs() const override {
        static const std::vector<AovDefinition> aovs = {
            {"lightcuts.cutsize", "nodes in the final cut, averaged over the pixel's samples"},
            {"lightcuts.shadowrays", "shadow rays cast"},
            {"lightcuts.errorbound", "sum of the final cut's error bounds (luminance): an upper bound of the "
                                     "cut's error against the brute-force sum"}};
        return aovs;
    }
    enum Aov { kCutSize, kShadowRays, kErrorBound };

  private:
    void preprocessMethod(const ManyLightHost& host) override {
        // One forest per time instant: a point's cut runs over its instant's lights only.
        auto t0 = std::chrono::steady_clock::now();
        forests_.clear();
        for (int k = 0; k < vpls_.instants; ++k)
            forests_.push_back(
                LightForest::build(vpls_, settings_.builder, settings_.treeSeedOr(vplSettings_.seed),
                                   settings_.representatives, vpls_.instants > 1 ? k : LightTree::kAllInstants));
        buildSeconds_ = secondsSince(t0);
        // The absolute floor: minerror times the mean radiance of a coarse pass over the image (without a
        // floor), so that dark and shadowed points stop refining at an error nobody can see.
        makeEvaluators(host, 0.f);
        absoluteFloor_ = settings_.minError * meanRadianceEstimate(host, [&](const ShadingPoint& sp) {
                             CutStats st;
                             return evaluators_[0]->evaluate(sp, &st);
                         });
        makeEvaluators(host, absoluteFloor_);
    }
    void makeEvaluators(const ManyLightHost& host, float floor) {
        evaluators_.clear();
        for (const LightForest& f : forests_)
            evaluators_.push_back(std::make_unique<LightcutEvaluator>(vpls_, f, host, settings_, floor));
    }

    RGB shade(const ManyLightHost&, const ShadingPoint& sp, Counters& c, AovSink* aovs) const override {
        CutStats st;
        RGB L = evaluators_[sp.instant]->evaluate(sp, &st);
        c.shadingPoints++;
        c.shadowRays += st.shadowRays;
        c.shadowRaysSkipped += st.shadowRaysSkipped;
        c.nodesVisited += st.nodesVisited;
        c.clustersCulled += st.clustersCulled;
        c.patchProofs += st.patchProofs;
        c.cutSizeSum += st.cutSize;
        c.countCutSize(st.cutSize);
        if (aovs) {
            aovs->add(kCutSize, float(st.cutSize));
            aovs->add(kShadowRays, float(st.shadowRays));
            aovs->add(kErrorBound, st.errorBound);
        }
        return L;
    }

    void reportMethod(StatsSink& out, const Counters& t) const override {
        double n = double(std::max(1LL, t.shadingPoints));
        out.number("mean_cut_size", double(t.cutSizeSum) / n);
        out.number("nodes_visited", double(t.nodesVisited));
        out.number("shadow_rays_skipped", double(t.shadowRaysSkipped));
        out.number("clusters_culled_by_blockers", double(t.clustersCulled));
        out.number("occluder_patch_proofs", double(t.patchProofs));
        out.number("nodes_visited_per_shading_point", double(t.nodesVisited) / n);
        out.array("cut_size_histogram_pow2", std::vector<double>(t.cutHistogram.begin(), t.cutHistogram.end()));
        size_t memory = 0;
        for (const LightForest& f : forests_) memory += f.memoryBytes();
        out.number("tree_build_seconds", buildSeconds_);
        out.number("tree_memory_bytes", double(memory));
        out.number("tree_bytes_per_light",
                   vpls_.lights.empty() ? 0.0 : double(memory) / double(vpls_.lights.size()));
        out.number("absolute_error_floor", absoluteFloor_);
    }

    LightcutSettings settings_;
    std::vector<LightForest> forests_;  // per time instant
    std::vector<std::unique_ptr<LightcutEvaluator>> evaluators_;
    double buildSeconds_ = 0;
    float absoluteFloor_ = 0;
};

}  // namespace

std::unique_ptr<ManyLightIntegrator> makeVPLIntegrator(const VPLSettings& vplSettings) {
    return std::make_unique<VPLIntegrator>(vplSettings);
}

std::unique_ptr<ManyLightIntegrator> makeLightcutsIntegrator(const VPLSettings& vplSettings,
                                                             const LightcutSettings& settings) {
    return std::make_unique<LightcutsIntegrator>(vplSettings, settings);
}

}  // namespace lc
