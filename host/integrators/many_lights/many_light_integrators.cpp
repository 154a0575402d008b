#include "host/integrators/many_lights/many_light_integrators.h"

#include <chrono>
#include <cstring>
#include <mutex>

#include "host/integrators/many_lights/host_adapter.h"
#include "host/integrators/many_lights/settings_reader.h"
#include "integrator/lightcut.h"
#include "integrator/vpl_generator.h"

namespace lc {

namespace {

constexpr int kMaxPoints = 8;

// What both VPL integrators share: VPL generation before the pixel loop, gather points from camera rays,
// per-thread counters.
class VPLIntegratorBase : public PixelIntegrator {
  public:
    VPLIntegratorBase(const Scene& scene, const VPLSettings& vs) : scene_(scene), vplSettings_(vs), host_(scene) {}

    void preprocess(RenderContext& ctx) override {
        auto t0 = std::chrono::steady_clock::now();
        vpls_ = generateVPLs(host_, vplSettings_);
        vplSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        counters_.assign(size_t(ctx.nThreads), Counters());
        preprocessMore(ctx);
    }

    RGB li(const Ray& ray, Sampler& sampler, ThreadState& ts, int x, int y) const override {
        ShadingPoint points[kMaxPoints];
        RGB weights[kMaxPoints];
        RGB emitted;
        uint32_t seedBits;
        float u = sampler.get1D();
        std::memcpy(&seedBits, &u, sizeof(u));
        int n = host_.findShadingPoints(ray.o, ray.d, Normal3(0, 0, 0), ray.time, hashValues(seedBits, x, y),
                                        points, weights, kMaxPoints, &emitted);
        RGB L = emitted;
        Counters& c = counters_[size_t(ts.threadIndex)];
        c.samples++;
        for (int i = 0; i < n; ++i) L += weights[i] * shade(points[i], c, x, y);
        return L;
    }

    void reportStats(Stats& st) const override {
        st.set("vpl_count", double(vpls_.lights.size()));
        st.set("vpl_direct_count", double(vpls_.directCount));
        st.set("vpl_indirect_count", double(vpls_.indirectCount));
        st.set("vpl_generation_seconds", vplSeconds_);
        st.set("vpl_min_distance", std::sqrt(vpls_.minDist2));
        Counters total = totals();
        st.set("shading_points", double(total.shadingPoints));
        st.set("shadow_rays", double(total.shadowRays));
        st.set("shadow_rays_per_shading_point",
               total.shadingPoints ? double(total.shadowRays) / double(total.shadingPoints) : 0.0);
        reportMore(st, total);
    }

  protected:
    struct Counters {
        long long samples = 0, shadingPoints = 0, shadowRays = 0, shadowRaysSkipped = 0, nodesVisited = 0, cutSizeSum = 0;
        long long clustersCulled = 0, patchProofs = 0;
        std::vector<long long> cutHistogram = std::vector<long long>(12, 0);  // cut sizes by power of two
        char pad[64];
    };
    virtual RGB shade(const ShadingPoint& sp, Counters& c, int x, int y) const = 0;
    virtual void preprocessMore(RenderContext& ctx) {}
    virtual void reportMore(Stats& st, const Counters& total) const {}
    Counters totals() const {
        Counters t;
        for (const Counters& c : counters_) {
            t.samples += c.samples;
            t.shadingPoints += c.shadingPoints;
            t.shadowRays += c.shadowRays;
            t.shadowRaysSkipped += c.shadowRaysSkipped;
            t.nodesVisited += c.nodesVisited;
            t.clustersCulled += c.clustersCulled;
            t.patchProofs += c.patchProofs;
            t.cutSizeSum += c.cutSizeSum;
            for (size_t i = 0; i < t.cutHistogram.size(); ++i) t.cutHistogram[i] += c.cutHistogram[i];
        }
        return t;
    }

    const Scene& scene_;
    VPLSettings vplSettings_;
    HostAdapter host_;
    VPLSet vpls_;
    double vplSeconds_ = 0;
    mutable std::vector<Counters> counters_;
};

class VPLIntegrator final : public VPLIntegratorBase {
  public:
    using VPLIntegratorBase::VPLIntegratorBase;
    std::string name() const override { return "vpl"; }
    std::string toString() const override { return "vpl " + settingsText(vplSettings_); }

  private:
    RGB shade(const ShadingPoint& sp, Counters& c, int, int) const override {
        c.shadingPoints++;
        RGB L(0.f);
        for (const VPL& v : vpls_.lights) {
            RGB u = vplUnshadowed(v, sp, vpls_.minDist2);
            if (u.isBlack()) continue;  // zero without a ray (behind the surface or the light)
            c.shadowRays++;
            RGB t = vplTransmittance(v, sp, host_);
            if (!t.isBlack()) L += u * t;
        }
        return L;
    }
};

class LightcutsIntegrator final : public VPLIntegratorBase {
  public:
    LightcutsIntegrator(const Scene& scene, const VPLSettings& vs, const LightcutSettings& ls)
        : VPLIntegratorBase(scene, vs), settings_(ls) {}
    std::string name() const override { return "lightcuts"; }
    std::string toString() const override {
        return "lightcuts " + settingsText(vplSettings_) + " " + settingsText(settings_);
    }

  private:
    void preprocessMore(RenderContext& ctx) override {
        forest_ = LightForest::build(vpls_, settings_.builder, settings_.treeSeedOr(vplSettings_.seed),
                                     settings_.representatives);
        // The absolute floor: minerror times the mean radiance of a coarse pass over the image (without a
        // floor), so that dark and shadowed points stop refining at an error nobody can see.
        evaluator_ = std::make_unique<LightcutEvaluator>(vpls_, forest_, host_, settings_, 0.f);
        absoluteFloor_ = settings_.minError * meanRadianceEstimate(ctx);
        evaluator_ = std::make_unique<LightcutEvaluator>(vpls_, forest_, host_, settings_, absoluteFloor_);
        aovCut_ = ctx.film.addChannel("lightcuts.cutsize");
        aovRays_ = ctx.film.addChannel("lightcuts.shadowrays");
        aovError_ = ctx.film.addChannel("lightcuts.errorbound");
        film_ = &ctx.film;
    }

    float meanRadianceEstimate(RenderContext& ctx) const {
        const Camera& camera = *scene_.camera;
        const PixelBounds& b = ctx.film.bounds();
        double sum = 0;
        int count = 0;
        const int grid = 16;
        for (int j = 0; j < grid; ++j)
            for (int i = 0; i < grid; ++i) {
                CameraSample cs;
                cs.pFilm = Point2(b.x0 + (i + 0.5f) * b.width() / grid, b.y0 + (j + 0.5f) * b.height() / grid);
                Ray r = camera.generateRay(cs);
                ShadingPoint pts[kMaxPoints];
                RGB w[kMaxPoints], emitted;
                int n = host_.findShadingPoints(r.o, r.d, Normal3(0, 0, 0), r.time, hashValues(i, j, 77), pts, w,
                                                kMaxPoints, &emitted);
                for (int k = 0; k < n; ++k) {
                    CutStats st;
                    sum += (w[k] * evaluator_->evaluate(pts[k], &st)).luminance();
                }
                ++count;
            }
        return count ? float(sum / count) : 0.f;
    }

    RGB shade(const ShadingPoint& sp, Counters& c, int x, int y) const override {
        CutStats st;
        RGB L = evaluator_->evaluate(sp, &st);
        c.shadingPoints++;
        c.shadowRays += st.shadowRays;
        c.shadowRaysSkipped += st.shadowRaysSkipped;
        c.nodesVisited += st.nodesVisited;
        c.clustersCulled += st.clustersCulled;
        c.patchProofs += st.patchProofs;
        c.cutSizeSum += st.cutSize;
        int bin = 0;
        while (bin + 1 < int(c.cutHistogram.size()) && (1 << (bin + 1)) <= st.cutSize) ++bin;
        c.cutHistogram[size_t(bin)]++;
        film_->addAOV(x, y, aovCut_, float(st.cutSize));
        film_->addAOV(x, y, aovRays_, float(st.shadowRays));
        film_->addAOV(x, y, aovError_, st.errorBound);
        return L;
    }

    void reportMore(Stats& st, const Counters& t) const override {
        double n = double(std::max(1LL, t.shadingPoints));
        st.set("mean_cut_size", double(t.cutSizeSum) / n);
        st.set("nodes_visited", double(t.nodesVisited));
        st.set("shadow_rays_skipped", double(t.shadowRaysSkipped));
        st.set("clusters_culled_by_blockers", double(t.clustersCulled));
        st.set("occluder_patch_proofs", double(t.patchProofs));
        st.set("nodes_visited_per_shading_point", double(t.nodesVisited) / n);
        std::vector<double> hist(t.cutHistogram.begin(), t.cutHistogram.end());
        st.setArray("cut_size_histogram_pow2", hist);
        st.set("tree_build_seconds", forest_.buildSeconds);
        st.set("tree_memory_bytes", double(forest_.memoryBytes()));
        st.set("tree_bytes_per_light", vpls_.lights.empty() ? 0.0 : double(forest_.memoryBytes()) / vpls_.lights.size());
        st.set("absolute_error_floor", absoluteFloor_);
    }

    LightcutSettings settings_;
    LightForest forest_;
    std::unique_ptr<LightcutEvaluator> evaluator_;
    float absoluteFloor_ = 0;
    int aovCut_ = -1, aovRays_ = -1, aovError_ = -1;
    Film* film_ = nullptr;
};

}  // namespace

std::unique_ptr<Integrator> createVPLIntegrator(const ParameterDictionary& params, const Scene& scene) {
    return std::make_unique<VPLIntegrator>(scene, readSettings<VPLSettings>(params));
}

std::unique_ptr<Integrator> createLightcutsIntegrator(const ParameterDictionary& params, const Scene& scene) {
    VPLSettings vs = readSettings<VPLSettings>(params);
    LightcutSettings ls = readSettings<LightcutSettings>(params);
    return std::make_unique<LightcutsIntegrator>(scene, vs, ls);
}

}  // namespace lc
