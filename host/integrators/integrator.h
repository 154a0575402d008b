// Integrators: a per-image entry point (render) that every integrator has, and a per-pixel one (li) for
// those that shade camera samples independently. Many-light methods that need the whole image (VPL
// generation, matrix row-column sampling) override render() or preprocess().
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/memory.h"
#include "host/core/stats.h"
#include "host/scene/scene.h"

namespace lc {

class ProgressReporter;

struct RenderContext {
    const Scene& scene;
    Film& film;
    const Sampler& sampler;  // prototype: each thread clones it
    int nThreads = 1;
    ProgressReporter* progress = nullptr;
    const std::atomic<bool>* cancel = nullptr;  // set by SIGINT: stop soon, leave the image partial
    Stats* stats = nullptr;
};

class Integrator {
  public:
    virtual ~Integrator() = default;
    virtual std::string name() const = 0;
    // Settings as text (pbrt-v4's ToString), for logs and image metadata.
    virtual std::string toString() const = 0;
    virtual void render(RenderContext& ctx) = 0;
    // Counters after render(), for --stats.
    virtual void reportStats(Stats& stats) const { (void)stats; }
};

// Per-thread state a pixel integrator can use.
struct ThreadState {
    ScratchBuffer scratch;
    int threadIndex = 0;
};

// One camera sample of pixel (x, y) with the filter weight it carries (filter importance sampling, pbrt-v4
// 8.8.1: the offset follows the filter, so each sample touches one pixel only). Starts the sampler's sample s.
struct FilmSample {
    Ray ray;
    float weight;
};
// Maps the sampler's shutter fraction u in [0, 1) to the one the camera takes (an integrator with discrete time
// instants); empty: u itself.
using CameraTimeMap = std::function<float(float)>;
FilmSample generateFilmSample(const Camera& camera, const Filter& filter, Sampler& sampler, int x, int y, int s,
                              const CameraTimeMap& timeMap = {});

// The tiled, multi-threaded pixel loop every image integrator shares (integrators/pixel_loop.cpp): 16x16 tiles handed
// to threads from an atomic counter, each thread with its own sampler clone; fn(x, y, sampler, thread state) is
// called once per pixel, and returns early when the render is cancelled.
void forEachPixel(RenderContext& ctx, const std::function<void(int x, int y, Sampler&, ThreadState&)>& fn);

class PixelIntegrator : public Integrator {
  public:
    // Radiance arriving along a camera ray (render space, unit direction). The sampler is positioned after the
    // camera's dimensions; (x, y) is the pixel, for AOVs.
    virtual RGB li(const Ray& ray, Sampler& sampler, ThreadState& ts, int x, int y) const = 0;
    // Once before the pixel loop (e.g. registering AOV channels with ctx.film).
    virtual void preprocess(RenderContext& ctx) { (void)ctx; }
    // How camera samples' times are taken (after preprocess): continuous unless the integrator says otherwise.
    virtual CameraTimeMap timeMap() const { return {}; }
    // The tiled, multi-threaded camera-sample loop (integrators/pixel_loop.cpp).
    void render(RenderContext& ctx) override;
};

// Name -> factory table, filled by explicit registration (integrators/registry.cpp: one line each).
using IntegratorFactory =
    std::function<std::unique_ptr<Integrator>(const ParameterDictionary& params, const Scene& scene)>;

struct IntegratorInfo {
    std::string name;
    std::string description;
    IntegratorFactory create;
};

const std::vector<IntegratorInfo>& integratorRegistry();
// Creates the scene's integrator; an unknown name is a SceneError listing the available ones and hinting at
// --integrator. Unused parameters are errors.
std::unique_ptr<Integrator> createIntegrator(const SceneEntity& entity, const Scene& scene);

}  // namespace lc
