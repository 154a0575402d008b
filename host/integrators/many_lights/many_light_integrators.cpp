#include "host/integrators/many_lights/many_light_integrators.h"

#include <cstring>

#include "base/rng.h"
#include "host/integrators/many_lights/host_adapter.h"
#include "host/integrators/many_lights/settings_reader.h"
#include "integrator/driver.h"

namespace lc {

namespace {

// The film's AOV channels of one pixel, as the module's AovSink.
class FilmAovs final : public AovSink {
  public:
    FilmAovs(Film& film, const std::vector<int>& channels, int x, int y)
        : film_(film), channels_(channels), x_(x), y_(y) {}
    void add(int channel, float value) override { film_.addAOV(x_, y_, channels_[size_t(channel)], value); }

  private:
    Film& film_;
    const std::vector<int>& channels_;
    int x_, y_;
};

// The run statistics, as the module's StatsSink.
class RunStats final : public StatsSink {
  public:
    explicit RunStats(Stats& stats) : stats_(stats) {}
    void number(const std::string& name, double value) override { stats_.set(name, value); }
    void array(const std::string& name, const std::vector<double>& values) override {
        stats_.setArray(name, values);
    }

  private:
    Stats& stats_;
};

// A many-light integrator of the module (integrator/driver.h) in the bundled host's camera-sample loop.
class ManyLightPixelIntegrator final : public PixelIntegrator {
  public:
    ManyLightPixelIntegrator(const Scene& scene, std::unique_ptr<ManyLightIntegrator> method)
        : host_(scene), method_(std::move(method)) {}
    std::string name() const override { return method_->name(); }
    std::string toString() const override { return method_->name() + " " + method_->settingsText(); }

    void preprocess(RenderContext& ctx) override {
        method_->preprocess(host_, ctx.nThreads);
        for (const AovDefinition& aov : method_->aovs()) channels_.push_back(ctx.film.addChannel(aov.name));
        film_ = &ctx.film;
    }

    RGB li(const Ray& ray, Sampler& sampler, ThreadState& ts, int x, int y) const override {
        // The seed of the delta lobes' choices: one sampler dimension, hashed with the pixel.
        uint32_t seedBits;
        float u = sampler.get1D();
        std::memcpy(&seedBits, &u, sizeof(u));
        FilmAovs aovs(*film_, channels_, x, y);
        return method_->li(host_, {ray.o, ray.d, ray.time}, hashValues(seedBits, x, y), ts.threadIndex, &aovs);
    }

    void reportStats(Stats& st) const override {
        RunStats sink(st);
        method_->reportStats(sink);
    }

  private:
    HostAdapter host_;
    std::unique_ptr<ManyLightIntegrator> method_;
    std::vector<int> channels_;  // the film's channel of each of the method's AOVs
    Film* film_ = nullptr;
};

}  // namespace

std::unique_ptr<Integrator> createVPLIntegrator(const ParameterDictionary& params, const Scene& scene) {
    return std::make_unique<ManyLightPixelIntegrator>(scene, makeVPLIntegrator(readSettings<VPLSettings>(params)));
}

std::unique_ptr<Integrator> createLightcutsIntegrator(const ParameterDictionary& params, const Scene& scene) {
    VPLSettings vs = readSettings<VPLSettings>(params);
    LightcutSettings ls = readSettings<LightcutSettings>(params);
    return std::make_unique<ManyLightPixelIntegrator>(scene, makeLightcutsIntegrator(vs, ls));
}

}  // namespace lc
