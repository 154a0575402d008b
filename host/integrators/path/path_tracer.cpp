#include "host/integrators/path/path_tracer.h"

#include <cstring>
#include <typeinfo>

#include "host/integrators/path/path.h"
#include "host/samplers/sampler.h"

namespace lc {

PathSettings PathSettings::fromParams(const ParameterDictionary& params) {
    PathSettings s;
    s.maxDepth = params.getOneInt("maxdepth", 5);
    if (s.maxDepth < 0) errorAt(params.locationOf("maxdepth"), "\"maxdepth\" must be >= 0");
    if (params.getOneBool("regularize", false))
        warnOnce(params.locationOf("regularize"), "\"regularize\" is not implemented and has no effect");
    s.diffuseFastPath = params.getOneBool("diffusefastpath", true);
    std::string ls = params.getOneString("lightsampler", "bvh");
    if (ls == "uniform") {
        s.uniformLightSampling = true;
    } else if (ls == "bvh") {
        // pbrt-v4's default; only say so when the scene asked for it explicitly.
        if (params.has("lightsampler"))
            warnOnce(params.locationOf("lightsampler"), "light sampler \"bvh\" is rendered with \"power\"");
    } else if (ls != "power") {
        errorAt(params.locationOf("lightsampler"), "unknown light sampler \"" + ls + "\" (power, uniform, bvh)");
    }
    return s;
}

std::string PathSettings::toString() const {
    return "maxdepth " + std::to_string(maxDepth) + " lightsampler " + (uniformLightSampling ? "uniform" : "power");
}

PathTracer::PathTracer(const Scene& scene, PathSettings settings, bool withMedia)
    : scene_(scene), settings_(settings), withMedia_(withMedia && scene.hasMedia) {
    if (settings_.diffuseFastPath)
        diffuse_ = DiffuseSceneTables::build(scene, withMedia_, &whyNoFastPath_);
    else
        whyNoFastPath_ = "turned off";
}

std::string PathTracer::toString() const { return name() + " " + settings_.toString(); }

void PathTracer::reportStats(Stats& stats) const {
    Counters t;
    for (const Counters& c : counters_) {
        t.cameraRays += c.cameraRays;
        t.bounces += c.bounces;
        t.lightSamples += c.lightSamples;
        t.mediumEvents += c.mediumEvents;
    }
    stats.set("camera_rays", double(t.cameraRays));
    stats.set("path_vertices", double(t.bounces));
    stats.set("mean_path_vertices", t.cameraRays ? double(t.bounces) / double(t.cameraRays) : 0.0);
    stats.set("light_samples", double(t.lightSamples));  // next-event estimates attempted
    if (withMedia_) stats.set("medium_scattering_events", double(t.mediumEvents));
    // Which loop rendered (diffuse_fast_path.h), and if the general one, what in the scene needed it.
    stats.set("diffuse_fast_path", diffuse_ ? 1.0 : 0.0);
    if (!diffuse_) stats.set("diffuse_fast_path_unused_for", whyNoFastPath_);
}

float PathTracer::pickPmf(const Light* light) const {
    if (settings_.uniformLightSampling) return scene_.lights.empty() ? 0.f : 1.f / float(scene_.lights.size());
    return scene_.lightPmf(light);
}

float PathTracer::lightPdf(const LightSampleContext& ctx, const Light* light, const Vec3& wi,
                           const SurfaceInteraction* hit) const {
    return pickPmf(light) * light->pdfLi(ctx, wi, hit);
}

RGB PathTracer::transmittance(const Ray& shadowRay, const Point3& pTo, RNG& rng) const {
    const float tEnd = kShadowRayEnd;
    if (!withMedia_) return scene_.geometry.occluded(shadowRay, tEnd) ? RGB(0.f) : RGB(1.f);
    Ray ray = shadowRay;
    RGB tr(1.f);
    for (int crossings = 0; crossings < 256; ++crossings) {
        SurfaceInteraction si;
        bool hit = scene_.geometry.intersect(ray, tEnd, &si);
        if (hit && si.material) return RGB(0.f);  // an opaque or scattering surface blocks
        if (ray.medium) tr *= ray.medium->transmittance(ray, hit ? si.tHit : tEnd, rng);
        if (!hit || tr.isBlack()) return tr;
        ray = si.spawnRayTo(pTo);  // through the interface, into the medium on its other side
    }
    return RGB(0.f);
}

template <typename SamplerT, typename SpawnTo, typename ScatterEval>
RGB PathTracer::sampleDirect(const LightSampleContext& ctx, const SpawnTo& spawnTo, SamplerT& sampler, RNG& rng,
                             const ScatterEval& eval) const {
    float uLight = sampler.get1D();
    Point2 uDir = sampler.get2D();
    if (scene_.lights.empty()) return {};
    float pmf;
    const Light* light;
    if (settings_.uniformLightSampling) {
        size_t i = std::min(scene_.lights.size() - 1, size_t(uLight * float(scene_.lights.size())));
        light = scene_.lights[i].get();
        pmf = 1.f / float(scene_.lights.size());
    } else {
        light = scene_.sampleLight(uLight, &pmf);
    }
    if (!light || pmf == 0) return {};
    std::optional<LightLiSample> ls = light->sampleLi(ctx, uDir);
    if (!ls || ls->L.isBlack() || !(ls->pdf > 0)) return {};
    float scatterPdf;
    RGB f = eval(ls->wi, &scatterPdf);
    if (f.isBlack()) return {};
    RGB tr = transmittance(spawnTo(ls->pLight), ls->pLight, rng);
    if (tr.isBlack()) return {};
    float pl = pmf * ls->pdf;
    if (ls->isDeltaLight) return f * tr * ls->L / pl;
    float w = powerHeuristic(pl, scatterPdf);
    return f * tr * ls->L * (w / pl);
}

RGB PathTracer::li(const Ray& cameraRay, Sampler& sampler, ThreadState& ts, int, int) const {
    // The samplers of the benchmark scenes by their final types, so that their get1D/get2D inline.
    if (diffuse_) {
        if (typeid(sampler) == typeid(PaddedSobolSampler))
            return liDiffuse(cameraRay, static_cast<PaddedSobolSampler&>(sampler), ts);
        if (typeid(sampler) == typeid(IndependentSampler))
            return liDiffuse(cameraRay, static_cast<IndependentSampler&>(sampler), ts);
        return liDiffuse(cameraRay, sampler, ts);
    }
    if (typeid(sampler) == typeid(PaddedSobolSampler))
        return liWith(cameraRay, static_cast<PaddedSobolSampler&>(sampler), ts);
    if (typeid(sampler) == typeid(IndependentSampler))
        return liWith(cameraRay, static_cast<IndependentSampler&>(sampler), ts);
    return liWith(cameraRay, sampler, ts);
}

template <typename SamplerT>
RGB PathTracer::liWith(const Ray& cameraRay, SamplerT& sampler, ThreadState& ts) const {
    Counters& counters = counters_[size_t(ts.threadIndex)];
    counters.cameraRays++;
    RGB L(0.f), beta(1.f);
    Ray ray = cameraRay;
    bool specularBounce = false;
    float etaScale = 1, prevPdf = 1;
    LightSampleContext prevCtx;
    int depth = 0;
    // Medium sampling draws from a generator seeded by this camera sample (keeps the image deterministic).
    // Without media it is never used, but its two dimensions are consumed all the same.
    RNG rng;
    if (withMedia_) {
        uint32_t seedBits;
        float seedValue = sampler.get1D();
        std::memcpy(&seedBits, &seedValue, sizeof(seedBits));
        rng = RNG(hashValues(seedBits, uint64_t(sampler.get1D() * 4294967296.0)));
    } else {
        sampler.skip(2);
    }

    auto addEmitted = [&](const RGB& Le, const Light* light, const SurfaceInteraction* hit) {
        if (Le.isBlack()) return;
        if (depth == 0 || specularBounce) {
            L += beta * Le;
        } else {
            float pl = lightPdf(prevCtx, light, normalize(ray.d), hit);
            L += beta * Le * powerHeuristic(prevPdf, pl);
        }
    };

    SurfaceInteraction& si = hits_[size_t(ts.threadIndex)].si;  // filled by intersect() on a hit
    for (int interfaceCrossings = 0; interfaceCrossings < 1024;) {
        bool hit = scene_.geometry.intersect(ray, kInfinity, &si);

        if (withMedia_ && ray.medium) {
            RGB w;
            std::optional<MediumScatter> ms = ray.medium->sample(ray, hit ? si.tHit : kInfinity, rng, &w);
            beta *= w;
            if (beta.isBlack() || !beta.isFinite()) break;
            if (ms) {
                if (depth++ == settings_.maxDepth) break;
                counters.mediumEvents++;
                counters.lightSamples++;
                Point3 p = ray.at(ms->t);
                Vec3 wo = -normalize(ray.d);
                LightSampleContext ctx{p, Normal3(0, 0, 0), ray.time};
                const Medium* medium = ray.medium;
                auto spawnTo = [&](const Point3& pTo) { return Ray{p, pTo - p, ray.time, medium}; };
                L += beta * sampleDirect(ctx, spawnTo, sampler, rng, [&](const Vec3& wi, float* pdf) {
                    *pdf = ms->phase.p(wo, wi);
                    return RGB(*pdf);
                });
                float phasePdf;
                Vec3 wi = ms->phase.sample(wo, sampler.get2D(), &phasePdf);
                prevPdf = phasePdf;  // phase value / pdf == 1
                specularBounce = false;
                prevCtx = ctx;
                ray = Ray{p, wi, ray.time, ray.medium};
                continue;
            }
        }

        if (!hit) {
            for (const Light* light : scene_.infiniteLights) addEmitted(light->Le(ray), light, nullptr);
            break;
        }
        if (si.areaLight) addEmitted(si.areaLight->L(si.p, si.ng, si.uv, si.wo), si.areaLight, &si);

        const Material* material = si.material ? si.material->resolve(si) : nullptr;
        BSDF bsdf = material ? material->getBSDF(si, ts.scratch) : BSDF();
        if (!bsdf) {
            // Interface between media: continue straight through without counting a bounce.
            ray = si.spawnRay(ray.d);
            ++interfaceCrossings;
            continue;
        }
        if (depth++ == settings_.maxDepth) break;
        counters.bounces++;

        if (bsdf.isNonSpecular()) {
            counters.lightSamples++;
            LightSampleContext ctx{si.p, si.ng, si.time};
            auto spawnTo = [&](const Point3& pTo) { return si.spawnRayTo(pTo); };
            L += beta * sampleDirect(ctx, spawnTo, sampler, rng, [&](const Vec3& wi, float* pdf) {
                return bsdf.fAndPdf(si.wo, wi, pdf) * absDot(wi, bsdf.shadingNormal());
            });
        }

        float uc = sampler.get1D();
        Point2 u = sampler.get2D();
        std::optional<BSDFSample> bs = bsdf.sample(si.wo, uc, u);
        if (!bs) break;
        beta *= bs->f * absDot(bs->wi, bsdf.shadingNormal()) / bs->pdf;
        prevPdf = bs->pdfIsProportional ? bsdf.pdf(si.wo, bs->wi) : bs->pdf;
        specularBounce = bs->isSpecular();
        if (bs->isTransmission()) etaScale *= sqr(bs->eta);
        prevCtx.p = si.p;
        prevCtx.n = si.ng;
        prevCtx.time = si.time;
        si.spawnRay(bs->wi, &ray);

        if (beta.isBlack() || !beta.isFinite()) break;
        // Russian roulette (pbrt-v4 13.4.3), on throughput with the radiance scaling of refraction removed.
        RGB rrBeta = beta * etaScale;
        if (rrBeta.maxComponent() < 1 && depth > 1) {
            float q = std::max(0.f, 1 - rrBeta.maxComponent());
            if (sampler.get1D() < q) break;
            beta /= 1 - q;
        }
    }
    return L;
}

std::unique_ptr<Integrator> createPathIntegrator(const ParameterDictionary& params, const Scene& scene) {
    return std::make_unique<PathTracer>(scene, PathSettings::fromParams(params), false);
}

std::unique_ptr<Integrator> createVolPathIntegrator(const ParameterDictionary& params, const Scene& scene) {
    return std::make_unique<PathTracer>(scene, PathSettings::fromParams(params), true);
}

}  // namespace lc
