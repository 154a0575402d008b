// The many-light integrators as a renderer drives them (`vpl`, `lightcuts`, and the methods to come). The
// module owns everything around the cut: VPL generation, light trees, the minerror pre-pass, seeds and their
// defaults, per-thread counters, statistics and AOV definitions. A renderer gives it a ManyLightHost (scene
// queries and camera rays), thread indices and camera samples; it gives back radiance and AOV values.
//
// A renderer's loop, per camera sample (docs/porting.md):
//     integrator->preprocess(host, threads);                  // once
//     RGB L = integrator->li(host, ray, pathSeed, thread, aovs); // per camera sample, any thread
//     integrator->reportStats(sink);                           // after the image
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "integrator/lightcut.h"
#include "integrator/many_light_host.h"
#include "integrator/vpl_generator.h"

namespace lc {

// What one call shades: the gather points of one camera sample (`vpl`, `lightcuts`), of a whole pixel
// (multidimensional lightcuts) or of the whole image (matrix row-column sampling).
enum class GatherScope { Sample, Pixel, Image };

// An image channel besides RGB that a method fills, per camera sample (summed over its gather points).
struct AovDefinition {
    std::string name;
    std::string meaning;
};

// Where li() puts the AOV values of a sample, one add per gather point (channel: index into aovs()).
class AovSink {
  public:
    virtual ~AovSink() = default;
    virtual void add(int channel, float value) = 0;
};

// Where reportStats() puts the counters (the bundled host: --stats JSON).
class StatsSink {
  public:
    virtual ~StatsSink() = default;
    virtual void number(const std::string& name, double value) = 0;
    virtual void array(const std::string& name, const std::vector<double>& values) = 0;
};

class ManyLightIntegrator {
  public:
    virtual ~ManyLightIntegrator();
    virtual std::string name() const = 0;
    // The settings as "name value" text, for logs and image metadata.
    virtual std::string settingsText() const = 0;
    virtual GatherScope scope() const { return GatherScope::Sample; }
    virtual const std::vector<AovDefinition>& aovs() const;

    // Before the first sample: VPLs, light trees, pre-passes (which ask the host for camera rays). `threads` is
    // the number of thread indices li() will see.
    void preprocess(const ManyLightHost& host, int threads);
    // Radiance arriving along one camera ray: emitters the path sees directly, plus the method's estimate at
    // every gather point it reaches (the host follows delta bounces), weighted by the points' strengths.
    // pathSeed picks the delta lobes; thread is in [0, threads). Safe to call from several threads at once.
    RGB li(const ManyLightHost& host, const CameraRay& ray, uint64_t pathSeed, int thread, AovSink* aovs) const;
    void reportStats(StatsSink& out) const;

    const VPLSet& vpls() const { return vpls_; }

  protected:
    explicit ManyLightIntegrator(const VPLSettings& vplSettings) : vplSettings_(vplSettings) {}
    // What every method counts, per thread (padded so threads do not share a cache line).
    struct Counters {
        long long samples = 0, shadingPoints = 0, shadowRays = 0, shadowRaysSkipped = 0, nodesVisited = 0;
        long long cutSizeSum = 0, clustersCulled = 0, patchProofs = 0;
        std::vector<long long> cutHistogram = std::vector<long long>(12, 0);  // cut sizes by power of two
        char pad[64];
    };
    // The method's estimate at one gather point (unit strength), counting into c and adding AOVs.
    virtual RGB shade(const ManyLightHost& host, const ShadingPoint& sp, Counters& c, AovSink* aovs) const = 0;
    virtual void preprocessMethod(const ManyLightHost& host) {}
    virtual void reportMethod(StatsSink& out, const Counters& total) const {}
    Counters totals() const;

    VPLSettings vplSettings_;
    VPLSet vpls_;
    double vplSeconds_ = 0;
    mutable std::vector<Counters> counters_;
};

// `vpl`: every VPL at every gather point, one shadow ray each (the reference lightcuts approximates).
std::unique_ptr<ManyLightIntegrator> makeVPLIntegrator(const VPLSettings& vplSettings);
// `lightcuts` (Walter et al. 2005).
std::unique_ptr<ManyLightIntegrator> makeLightcutsIntegrator(const VPLSettings& vplSettings,
                                                             const LightcutSettings& settings);

}  // namespace lc
