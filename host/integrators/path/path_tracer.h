// The unidirectional path tracer behind "path" and "volpath": next-event estimation with multiple importance
// sampling (power heuristic), Russian roulette, and, when media are enabled, scattering in homogeneous media.
//
// | parameter          | type    | default | meaning                                                     |
// |--------------------|---------|---------|-------------------------------------------------------------|
// | maxdepth           | integer | 5       | maximum number of scattering events (surface or medium)     |
// | regularize         | bool    | false   | accepted; not implemented (warns when true)                 |
// | lightsampler       | string  | "bvh"   | "power", "uniform" or "bvh" (bvh falls back to power)       |
// | diffusefastpath    | bool    | true    | lcrender's own: the fast path of diffuse_fast_path.h where   |
// |                    |         |         | the scene allows it (false: always the general path)        |
#pragma once

#include <memory>
#include <vector>

#include "host/integrators/integrator.h"
#include "host/integrators/path/diffuse_fast_path.h"

namespace lc {

struct PathSettings {
    int maxDepth = 5;
    bool uniformLightSampling = false;
    bool diffuseFastPath = true;  // use diffuse_fast_path.h where the scene allows it
    // Reads the table above from params; bad values are SceneErrors at the parameter.
    static PathSettings fromParams(const ParameterDictionary& params);
    std::string toString() const;
};

class PathTracer : public PixelIntegrator {
  public:
    PathTracer(const Scene& scene, PathSettings settings, bool withMedia);
    std::string name() const override { return withMedia_ ? "volpath" : "path"; }
    std::string toString() const override;
    RGB li(const Ray& ray, Sampler& sampler, ThreadState& ts, int x, int y) const override;
    void preprocess(RenderContext& ctx) override {
        counters_.assign(size_t(ctx.nThreads), Counters());
        hits_.assign(size_t(ctx.nThreads), HitRecord());
    }
    void reportStats(Stats& stats) const override;

  private:
    // Shadow rays end just short of the light (relative epsilon) so they do not hit the emitter itself.
    static constexpr float kShadowRayEnd = 1 - 1e-4f;
    // One light sample from ctx: MIS-weighted direct light. spawnTo(p) makes the shadow ray toward p;
    // eval(wi, &pdf) gives the BSDF times cosine (or the phase function) and its sampling density.
    template <typename SamplerT, typename SpawnTo, typename ScatterEval>
    RGB sampleDirect(const LightSampleContext& ctx, const SpawnTo& spawnTo, SamplerT& sampler, RNG& rng,
                     const ScatterEval& eval) const;
    // li for a sampler of static type SamplerT: li calls it with the concrete PaddedSobolSampler when that is
    // the sampler (its get1D/get2D then inline), else with Sampler.
    template <typename SamplerT>
    RGB liWith(const Ray& ray, SamplerT& sampler, ThreadState& ts) const;
    // liWith on the fast path (diffuse_fast_path.cpp), and its light sample.
    template <typename SamplerT>
    RGB liDiffuse(const Ray& ray, SamplerT& sampler, ThreadState& ts) const;
    template <typename SamplerT>
    RGB sampleDiffuseDirect(const DiffuseSceneTables& tables, const Point3& p, const Normal3& ng, const Normal3& n,
                            float woZ, const RGB& reflectance, float time, SamplerT& sampler) const;
    // Visibility (0 or 1) or, with media, the transmittance between a spawned ray's origin and pTo.
    RGB transmittance(const Ray& shadowRay, const Point3& pTo, RNG& rng) const;
    float lightPdf(const LightSampleContext& ctx, const Light* light, const Vec3& wi,
                   const SurfaceInteraction* hit) const;
    float pickPmf(const Light* light) const;

    // Per-thread counters (padded to a cache line) reported with --stats.
    struct alignas(64) Counters {
        long long cameraRays = 0, bounces = 0, lightSamples = 0, mediumEvents = 0;
    };
    const Scene& scene_;
    PathSettings settings_;
    bool withMedia_;
    std::unique_ptr<const DiffuseSceneTables> diffuse_;  // null: every sample takes liWith
    std::string whyNoFastPath_;  // what the scene needs that the fast path lacks (reported with --stats)
    mutable std::vector<Counters> counters_;
    // Per-thread hit record that li reuses (intersect() fills every field on a hit): a fresh local would be
    // zeroed for every camera sample. Cache-line aligned so that threads do not share lines.
    struct alignas(64) HitRecord {
        SurfaceInteraction si;
    };
    mutable std::vector<HitRecord> hits_;
};

}  // namespace lc
