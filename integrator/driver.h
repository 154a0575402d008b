// The many-light integrators as a renderer drives them (`vpl`, `lightcuts`, and the methods to come). The
// module owns everything around the cut: VPL generation, light trees, the minerror pre-pass, seeds and their
// defaults, per-thread counters, statistics and AOV definitions. A renderer gives it a ManyLightHost (scene
// queries and camera rays), thread indices and camera samples; it gives back radiance and AOV values.
//
// A renderer's loop, per camera sample (docs/porting.md; per pixel and per image: gather, shadePixel, shadeImage):
//     integrator->preprocess(host, threads);                  // once
//     RGB L = integrator->li(host, ray, pathSeed, thread, aovs); // per camera sample, any thread
//     integrator->reportStats(sink);                           // after the image
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "integrator/lightcut.h"
#include "integrator/many_light_host.h"
#include "integrator/mdlc.h"
#include "integrator/mrcs.h"
#include "integrator/vpl_generator.h"

namespace lc {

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

// The pixels of an image as a host indexes them for shadeImage: pixel p = y * width + x of a width x height
// grid. A host whose indices form no grid passes {pixel count, 1}.
struct PixelGrid {
    int width = 0, height = 0;
};

class ManyLightIntegrator {
  public:
    virtual ~ManyLightIntegrator();
    virtual std::string name() const = 0;
    // The settings as "name value" text, for logs and image metadata.
    virtual std::string settingsText() const = 0;
    // What one shading call takes (GatherScope in vpl_generator.h): vpl and lightcuts follow "gatherscope".
    virtual GatherScope scope() const { return vplSettings_.gatherScope; }
    virtual const std::vector<AovDefinition>& aovs() const;

    // Before the first sample: VPLs, light trees, pre-passes (which ask the host for camera rays). `threads` is
    // the number of thread indices li() will see.
    void preprocess(const ManyLightHost& host, int threads);
    // Motion blur (after preprocess): the time instants, and the shutter fraction a camera sample of fraction u
    // in [0, 1) must be taken at: the middle of u's instant, where that instant's VPLs were made (u itself in a
    // static scene). A host that
    // moves calls it before making the camera ray; li() and gather() put every gather point on its ray's
    // instant whatever the host does, but a moving camera's ray only matches that time when the host asked.
    int timeInstants() const { return vpls_.instants; }
    float cameraSampleTime(float u) const;
    // Radiance arriving along one camera ray: emitters the path sees directly, plus the method's estimate at
    // every gather point it reaches (the host follows delta bounces), weighted by the points' strengths.
    // pathSeed picks the delta lobes; thread is in [0, threads). Safe to call from several threads at once.
    // Scope Sample.
    RGB li(const ManyLightHost& host, const CameraRay& ray, uint64_t pathSeed, int thread, AovSink* aovs) const;
    // Scopes Pixel and Image: the host gathers each camera sample's points into a buffer it keeps (the pixel's or
    // the image's), with the sample's film weight folded into their strengths, and adds the returned emitted
    // radiance to its film as that sample's own. pixel: any index the host uses for the pixel.
    RGB gather(const ManyLightHost& host, const CameraRay& ray, uint64_t pathSeed, int32_t pixel, float weight,
               GatherBuffer* out) const;
    // Scope Pixel: sum over one pixel's points of strength x estimate (the film adds it to the pixel's weighted
    // sum).
    virtual RGB shadePixel(const ManyLightHost& host, const GatherBuffer& pixel, int thread, AovSink* aovs) const;
    // Scope Image: the same sum for every pixel of the image at once, (*sums)[p] for the points with pixel p, from
    // buffers gathered by any number of threads, and the AOVs' sums in (*aovSums)[p * aovs().size() + channel].
    // `grid` says where the pixels are (mrcs draws its rows from 2-D blocks of it). Shades in parallel (TBB).
    virtual void shadeImage(const ManyLightHost& host, const std::vector<GatherBuffer>& buffers,
                            const PixelGrid& grid, std::vector<RGB>* sums, std::vector<float>* aovSums) const;
    void reportStats(StatsSink& out) const;

    const VPLSet& vpls() const { return vpls_; }

  protected:
    explicit ManyLightIntegrator(const VPLSettings& vplSettings) : vplSettings_(vplSettings) {}
    // What every method counts, per thread (padded so threads do not share a cache line).
    struct Counters {
        long long shadingPoints = 0, shadowRays = 0, shadowRaysSkipped = 0, nodesVisited = 0;
        long long cutSizeSum = 0, clustersCulled = 0, patchProofs = 0;
        long long pixels = 0, gatherSplits = 0, lightSplits = 0;  // per-pixel methods (mdlc)
        std::vector<long long> cutHistogram = std::vector<long long>(12, 0);  // cut sizes by power of two
        char pad[64];
        // Counts a cut of `size` nodes (or pairs) in its power-of-two bin of cutHistogram.
        void countCutSize(int size) {
            int bin = 0;
            while (bin + 1 < int(cutHistogram.size()) && (1 << (bin + 1)) <= size) ++bin;
            cutHistogram[size_t(bin)]++;
        }
    };
    // The method's estimate at one gather point (unit strength), counting into c and adding AOVs.
    virtual RGB shade(const ManyLightHost& host, const ShadingPoint& sp, Counters& c, AovSink* aovs) const = 0;
    virtual void preprocessMethod(const ManyLightHost& host) {}
    virtual void reportMethod(StatsSink& out, const Counters& total) const {}
    Counters totals() const;
    // The mean radiance, per `estimate` of each gather point (unit strength), over a 16x16 grid of camera rays
    // through the cells' centres at the first instant: what the absolute error floors (minerror) are relative to.
    float meanRadianceEstimate(const ManyLightHost& host,
                               const std::function<RGB(const ShadingPoint&)>& estimate) const;
    // The time instant of a camera ray's time, and the time the module traces it at.
    int instantOf(float time) const;

    VPLSettings vplSettings_;
    VPLSet vpls_;
    double vplSeconds_ = 0;
    float shutterOpen_ = 0, shutterClose_ = 0;
    bool snapsTime_ = false;  // gather points are put on their instant's time (a moving scene)
    mutable std::vector<Counters> counters_;
};

// `vpl`: every VPL at every gather point, one shadow ray each (the reference lightcuts approximates).
std::unique_ptr<ManyLightIntegrator> makeVPLIntegrator(const VPLSettings& vplSettings);
// `lightcuts` (Walter et al. 2005).
std::unique_ptr<ManyLightIntegrator> makeLightcutsIntegrator(const VPLSettings& vplSettings,
                                                             const LightcutSettings& settings);
// `mdlc`: multidimensional lightcuts (Walter et al. 2006), one cut per pixel over its gather points; always
// scope Pixel. mdlc_integrator.cpp.
std::unique_ptr<ManyLightIntegrator> makeMdlcIntegrator(const VPLSettings& vplSettings,
                                                        const MdlcSettings& settings);
// `mrcs`: matrix row-column sampling (Hasan et al. 2007) over the whole image's gather points; always scope
// Image. mrcs_integrator.cpp.
std::unique_ptr<ManyLightIntegrator> makeMrcsIntegrator(const VPLSettings& vplSettings,
                                                        const MrcsSettings& settings);

}  // namespace lc
