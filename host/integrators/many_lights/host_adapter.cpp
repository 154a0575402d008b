#include "host/integrators/many_lights/host_adapter.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstring>

#include "base/memory.h"
#include "base/rng.h"
#include "base/sampling.h"
#include "host/lights/diffuse_area_light.h"
#include "host/lights/distant_light.h"
#include "host/lights/point_light.h"
#include "host/lights/spot_light.h"
#include "integrator/driver.h"

namespace lc {

namespace {

// A host BSDF seen through SurfaceResponse.
struct HostSurface final : SurfaceResponse {
    BSDF bsdf;
    Normal3 ns;
    Vec3 wo, wol;
    MaterialLobes lobeSet;
    bool diffuseOnly = false;
    RGB fCos(const Vec3& wi) const override { return bsdf.f(wo, wi) * absDot(wi, ns); }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return bsdf.frame(); }
    Vec3 woLocal() const override { return wol; }
};

}  // namespace

HostAdapter::HostAdapter(const Scene& scene) : scene_(scene) {
    Bounds3 b = scene.geometry.bounds();
    if (b.empty()) b = Bounds3(Point3(0, 0, 0));
    sceneCenter_ = b.center();
    sceneRadius_ = std::max(1e-6f, 0.5f * length(b.diagonal()));
    for (const auto& l : scene.lights) {
        EmitterKind kind;
        switch (l->type()) {
            case LightType::Area: kind = EmitterKind::Area; break;
            case LightType::Infinite: kind = EmitterKind::Infinite; break;
            case LightType::DeltaDirection: kind = EmitterKind::Distant; break;
            default: kind = dynamic_cast<const SpotLight*>(l.get()) ? EmitterKind::Spot : EmitterKind::Point;
        }
        emitters_.push_back({l.get(), {kind, l->phi()}});
    }
    if (!scene.hasMedia && !scene.geometry.hasAlpha() && !scene.geometry.hasInstances()) {
        std::vector<SceneGeometry::TopLevelShape> shapes = scene.geometry.topLevelShapes();
        for (size_t id = 0; id < shapes.size(); ++id) {
            auto* mesh = dynamic_cast<const TriangleMesh*>(shapes[id].shape);
            if (!mesh) continue;
            blockerMeshes_.resize(shapes.size(), nullptr);
            blockerMeshes_[id] = mesh;
            std::vector<std::array<uint32_t, 3>> triangles(mesh->primitiveCount());
            for (size_t t = 0; t < triangles.size(); ++t) {
                unsigned v[3];
                mesh->triangle(t, v);
                triangles[t] = {v[0], v[1], v[2]};
            }
            patches_.resize(shapes.size());
            patches_[id] = OccluderPatches::build(triangles, &mesh->position(0), kPatchRings);
        }
    }
}

std::optional<EmitterPoint> HostAdapter::sampleEmitterPoint(size_t i, Point2 u) const {
    const Light* light = emitters_[i].light;
    EmitterPoint ep;
    switch (emitters_[i].info.kind) {
        case EmitterKind::Area: {
            auto* area = static_cast<const DiffuseAreaLight*>(light);
            ShapeSample ss = area->shape().sampleArea(area->primitive(), u);
            if (!(ss.pdf > 0)) return std::nullopt;
            ep.p = ss.p;
            ep.n = ss.n;
            ep.radiance = area->L(ss.p, ss.n, ss.uv, ss.n);
            ep.pdf = ss.pdf;
            ep.twoSided = area->twoSided();
            return ep;
        }
        case EmitterKind::Point: {
            auto* pl = static_cast<const PointLight*>(light);
            ep.p = pl->position();
            ep.radiance = pl->intensity();
            ep.pdf = 1;
            return ep;
        }
        case EmitterKind::Spot: {
            auto* sl = static_cast<const SpotLight*>(light);
            ep.p = sl->position();
            ep.n = sl->axis();
            ep.radiance = sl->intensity(Vec3(0, 0, 1));
            ep.cosFalloffStart = sl->cosFalloffStart();
            ep.cosFalloffEnd = sl->cosFalloffEnd();
            ep.pdf = 1;
            return ep;
        }
        case EmitterKind::Distant: {
            auto* dl = static_cast<const DistantLight*>(light);
            ep.direction = -dl->direction();
            ep.radiance = dl->radiance();
            ep.pdf = 1;
            return ep;
        }
        case EmitterKind::Infinite: {
            // Environment directions are importance-sampled independently of the receiving point.
            LightSampleContext ctx{sceneCenter_, Normal3(0, 0, 0), 0};
            std::optional<LightLiSample> ls = light->sampleLi(ctx, u);
            if (!ls || !(ls->pdf > 0)) return std::nullopt;
            ep.direction = -ls->wi;
            ep.radiance = ls->L;
            ep.pdf = ls->pdf;
            return ep;
        }
    }
    return std::nullopt;
}

std::optional<EmissionRay> HostAdapter::sampleEmissionRay(size_t i, Point2 uPos, Point2 uDir) const {
    std::optional<LightLeSample> le = emitters_[i].light->sampleLe(uPos, uDir, 0.f);
    if (!le || !(le->pdfPos > 0) || !(le->pdfDir > 0) || le->L.isBlack()) return std::nullopt;
    EmissionRay r;
    r.o = le->ray.o;
    r.d = normalize(le->ray.d);
    r.n = le->n;
    float cosTerm = lengthSquared(le->n) > 0 ? absDot(le->n, r.d) : 1.f;
    r.weight = le->L * (cosTerm / (le->pdfPos * le->pdfDir));
    r.time = le->ray.time;
    return r;
}

bool HostAdapter::sceneMoves() const { return scene_.camera->isAnimated() || scene_.geometry.hasMotion(); }

float HostAdapter::shutterTime(float u) const {
    return lerpf(u, scene_.camera->shutterOpen(), scene_.camera->shutterClose());
}

CameraRay HostAdapter::cameraRay(Point2 u) const {
    const PixelBounds& b = scene_.film->bounds();
    CameraSample cs;
    cs.pFilm = Point2(b.x0 + u.x * b.width(), b.y0 + u.y * b.height());
    Ray r = scene_.camera->generateRay(cs);
    return {r.o, r.d, r.time};
}

RGB HostAdapter::findGatherPoints(Point3 o, Vec3 d, Normal3 originNormal, float time, uint64_t pathSeed,
                                  int maxPoints, GatherBuffer* out) const {
    RGB emitted(0.f);
    RNG rng(pathSeed);
    Ray ray;
    ray.o = lengthSquared(originNormal) > 0 ? offsetRayOrigin(o, originNormal, d) : o;
    ray.d = d;
    ray.time = time;
    RGB beta(1.f);
    int count = 0;
    // Delta bounces and interface crossings are bounded so a hall of mirrors cannot loop forever.
    for (int bounce = 0; bounce < 64 && count < maxPoints; ++bounce) {
        SurfaceInteraction si;
        if (!scene_.geometry.intersect(ray, kInfinity, &si)) {
            for (const Light* l : scene_.infiniteLights) emitted += beta * l->Le(ray);
            break;
        }
        if (si.areaLight) emitted += beta * si.areaLight->L(si.p, si.ng, si.uv, si.wo);
        const Material* material = si.material ? si.material->resolve(si) : nullptr;
        // The BSDF lives in the buffer's arena, so the gather point's response stays valid as long as it does.
        BSDF bsdf = material ? material->getBSDF(si, out->arena) : BSDF();
        if (!bsdf) {
            ray = si.spawnRay(ray.d);
            continue;
        }
        if (bsdf.isNonSpecular()) {
            HostSurface& hs = *out->arena.make<HostSurface>();
            hs.bsdf = bsdf;
            hs.ns = bsdf.shadingNormal();  // si.ns, or the normal map's
            hs.wo = si.wo;
            hs.wol = bsdf.toLocal(si.wo);
            bsdf.bxdf()->describeLobes(hs.wol, &hs.lobeSet);
            hs.diffuseOnly = material->isDiffuseOnly();
            GatherPoint g;
            g.sp.p = si.p;
            g.sp.ng = si.ng;
            g.sp.ns = bsdf.shadingNormal();
            g.sp.wo = si.wo;
            g.sp.time = si.time;
            g.sp.surface = &hs;
            g.strength = beta;
            out->points.push_back(g);
            ++count;
            if (!(bsdf.flags() & kBxDFSpecular)) break;
        }
        // Follow the delta part: sample the BSDF; only a specular sample continues (its weight includes the
        // probability of picking that lobe), a non-delta sample was accounted for by the gather point above.
        // Named draws: a call's arguments are evaluated in an unspecified order (gcc and clang differ).
        Point2 uDir{rng.uniform(), rng.uniform()};
        float uLobe = rng.uniform();
        std::optional<BSDFSample> bs = bsdf.sample(si.wo, uLobe, uDir);
        if (!bs || !bs->isSpecular()) break;
        beta *= bs->f * absDot(bs->wi, bsdf.shadingNormal()) / bs->pdf;
        if (beta.isBlack() || !beta.isFinite()) break;
        ray = si.spawnRay(bs->wi);
    }
    return emitted;
}

RGB HostAdapter::albedo(const ShadingPoint& sp) const {
    auto& hs = *static_cast<const HostSurface*>(sp.surface);
    // Lambertian: f toward the normal on wo's side (scene normals may face either way).
    if (hs.diffuseOnly) return hs.bsdf.f(sp.wo, faceForward(sp.ns, sp.wo)) * kPi;
    // Directional albedo of the non-delta lobes, by 16 stratified BSDF samples (deterministic).
    RGB sum(0.f);
    const int n = 4;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            Point2 u((i + 0.5f) / n, (j + 0.5f) / n);
            auto bs = hs.bsdf.sample(sp.wo, (i * n + j + 0.5f) / (n * n), u, TransportMode::Importance);
            if (bs && !bs->isSpecular() && !bs->pdfIsProportional) sum += bs->f * absDot(bs->wi, sp.ns) / bs->pdf;
        }
    return sum / float(n * n);
}

std::optional<std::pair<Vec3, RGB>> HostAdapter::sampleScatter(const ShadingPoint& sp, float uc, Point2 u) const {
    auto& hs = *static_cast<const HostSurface*>(sp.surface);
    auto bs = hs.bsdf.sample(sp.wo, uc, u, TransportMode::Importance);
    if (!bs) return std::nullopt;
    RGB w = bs->f * absDot(bs->wi, sp.ns) / bs->pdf;
    if (w.isBlack() || !w.isFinite()) return std::nullopt;
    return std::make_pair(bs->wi, w);
}

bool HostAdapter::unoccluded(Ray ray, float tMax) const {
    if (!scene_.hasMedia) return !scene_.geometry.occluded(ray, tMax);
    // Interfaces between media do not block (the many-light integrators do not attenuate in media yet).
    for (int crossings = 0; crossings < 64; ++crossings) {
        SurfaceInteraction si;
        if (!scene_.geometry.intersect(ray, tMax, &si)) return true;
        if (si.material) return false;
        Point3 end = ray.at(tMax);
        ray = si.spawnRayTo(end);
        tMax = 1 - 1e-4f;
    }
    return false;
}

Ray HostAdapter::shadowRay(const ShadingPoint& sp, const Point3& q) const {
    Ray r;
    r.o = offsetRayOrigin(sp.p, sp.ng, q - sp.p);
    r.d = q - r.o;
    r.time = sp.time;
    return r;
}

namespace {
RGB opaqueTransmittance(bool unoccluded) { return RGB(unoccluded ? 1.f : 0.f); }
}  // namespace

RGB HostAdapter::transmittance(const ShadingPoint& sp, const Point3& q) const {
    return opaqueTransmittance(unoccluded(shadowRay(sp, q), 1 - 1e-4f));
}

bool HostAdapter::unoccludedOrBlocker(const Ray& ray, float tMax, OccluderTriangle* blocker, bool* found) const {
    *found = false;
    if (blockerMeshes_.empty()) return unoccluded(ray, tMax);  // no triangle can be reported here
    // The closest hit instead of any hit: the nearest blocker covers the most of the clusters behind it.
    SceneGeometry::PrimitiveHit hit;
    if (!scene_.geometry.intersectPrimitive(ray, tMax, &hit)) return true;
    if (hit.geomID < blockerMeshes_.size() && blockerMeshes_[hit.geomID]) {
        const TriangleMesh& mesh = *blockerMeshes_[hit.geomID];
        unsigned v[3];
        mesh.triangle(hit.primID, v);
        for (int k = 0; k < 3; ++k) blocker->v[size_t(k)] = mesh.position(v[k]);
        blocker->rayOrigin = ray.o;  // offsetRayOrigin: the same for every direction on one side of ng
        blocker->patch = patches_[hit.geomID].patch(hit.primID);
        *found = true;
    }
    return false;
}

RGB HostAdapter::transmittanceOrBlocker(const ShadingPoint& sp, const Point3& q, OccluderTriangle* blocker,
                                        bool* found) const {
    return opaqueTransmittance(unoccludedOrBlocker(shadowRay(sp, q), 1 - 1e-4f, blocker, found));
}

RGB HostAdapter::transmittanceTowardOrBlocker(const ShadingPoint& sp, const Vec3& w, OccluderTriangle* blocker,
                                              bool* found) const {
    return opaqueTransmittance(unoccludedOrBlocker(shadowRayToward(sp, w), kInfinity, blocker, found));
}

Ray HostAdapter::shadowRayToward(const ShadingPoint& sp, const Vec3& w) const {
    Ray r;
    r.o = offsetRayOrigin(sp.p, sp.ng, w);
    r.d = w;
    r.time = sp.time;
    return r;
}

RGB HostAdapter::transmittanceToward(const ShadingPoint& sp, const Vec3& w) const {
    return opaqueTransmittance(unoccluded(shadowRayToward(sp, w), kInfinity));
}

void HostAdapter::transmittances(const ShadowSegment* segments, size_t n, RGB* out) const {
    if (scene_.hasMedia) return ManyLightHost::transmittances(segments, n, out);
    constexpr size_t kBatch = 64;
    Ray rays[kBatch];
    float tMax[kBatch];
    bool hit[kBatch];
    for (size_t b = 0; b < n; b += kBatch) {
        const size_t m = std::min(kBatch, n - b);
        for (size_t k = 0; k < m; ++k) {
            const ShadowSegment& s = segments[b + k];
            rays[k] = s.toward ? shadowRayToward(*s.sp, s.w) : shadowRay(*s.sp, s.q);
            tMax[k] = s.toward ? kInfinity : 1 - 1e-4f;
        }
        scene_.geometry.occludedMany(rays, tMax, m, hit);
        for (size_t k = 0; k < m; ++k) out[b + k] = opaqueTransmittance(!hit[k]);
    }
}

// --- The module's integrators in the host's camera-sample loop ---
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
        : host_(scene), method_(std::move(method)) {
        // Until the media issue lands, say so rather than render a medium as vacuum without a word.
        if (scene.hasMedia)
            warn(scene.mediaLoc, "Integrator \"" + method_->name() +
                                     "\" does not simulate participating media yet: every medium of the scene is "
                                     "rendered as vacuum (interfaces pass light unchanged); use \"volpath\" for "
                                     "media");
    }
    std::string name() const override { return method_->name(); }
    std::string toString() const override { return method_->name() + " " + method_->settingsText(); }

    void preprocess(RenderContext& ctx) override {
        method_->preprocess(host_, ctx.nThreads);
        for (const AovDefinition& aov : method_->aovs()) channels_.push_back(ctx.film.addChannel(aov.name));
        film_ = &ctx.film;
    }

    // Scope Sample: the host's camera-sample loop calls li(). Pixel and Image: the loops below gather the same
    // camera samples (same rays, same seeds) and shade them a pixel or the image at a time.
    void render(RenderContext& ctx) override {
        switch (method_->scope()) {
            case GatherScope::Sample: return PixelIntegrator::render(ctx);
            case GatherScope::Pixel: return renderPixels(ctx);
            case GatherScope::Image: return renderImage(ctx);
        }
    }

    // The camera samples' times fall on the method's time instants (ManyLightIntegrator::cameraSampleTime).
    CameraTimeMap timeMap() const override {
        return [m = method_.get()](float u) { return m->cameraSampleTime(u); };
    }

    RGB li(const Ray& ray, Sampler& sampler, ThreadState& ts, int x, int y) const override {
        FilmAovs aovs(*film_, channels_, x, y);
        return method_->li(host_, {ray.o, ray.d, ray.time}, pathSeed(sampler, x, y), ts.threadIndex, &aovs);
    }

    void reportStats(Stats& st) const override {
        RunStats sink(st);
        method_->reportStats(sink);
    }

  private:
    // The seed of the delta lobes' choices: one sampler dimension, hashed with the pixel.
    static uint64_t pathSeed(Sampler& sampler, int x, int y) {
        uint32_t seedBits;
        float u = sampler.get1D();
        std::memcpy(&seedBits, &u, sizeof(u));
        return hashValues(seedBits, x, y);
    }

    // Every camera sample of pixel (x, y) gathered into *out (their emitted light straight to the film).
    void gatherPixel(RenderContext& ctx, int x, int y, Sampler& sampler, GatherBuffer* out) const {
        const int spp = ctx.sampler.samplesPerPixel();
        const PixelBounds& b = ctx.film.bounds();
        int32_t pixel = int32_t((y - b.y0) * b.width() + (x - b.x0));
        const CameraTimeMap times = timeMap();
        for (int s = 0; s < spp; ++s) {
            FilmSample fs = generateFilmSample(*ctx.scene.camera, ctx.film.filter(), sampler, x, y, s, times);
            CameraRay ray{fs.ray.o, fs.ray.d, fs.ray.time};
            RGB emitted = method_->gather(host_, ray, pathSeed(sampler, x, y), pixel, fs.weight, out);
            ctx.film.addSample(x, y, emitted, fs.weight);
        }
    }

    void renderPixels(RenderContext& ctx) {
        preprocess(ctx);
        forEachPixel(ctx, [&](int x, int y, Sampler& sampler, ThreadState& ts) {
            thread_local GatherBuffer buffer;  // one pixel's gather points
            buffer.clear();
            gatherPixel(ctx, x, y, sampler, &buffer);
            FilmAovs aovs(ctx.film, channels_, x, y);
            ctx.film.addWeightedSum(x, y, method_->shadePixel(host_, buffer, ts.threadIndex, &aovs));
        });
    }

    void renderImage(RenderContext& ctx) {
        preprocess(ctx);
        std::vector<GatherBuffer> buffers(size_t(std::max(1, ctx.nThreads)));  // one per gathering thread
        forEachPixel(ctx, [&](int x, int y, Sampler& sampler, ThreadState& ts) {
            gatherPixel(ctx, x, y, sampler, &buffers[size_t(ts.threadIndex)]);
        });
        if (ctx.cancel && ctx.cancel->load()) return;  // the film keeps what was gathered: emitted light only
        const PixelBounds& b = ctx.film.bounds();
        std::vector<RGB> sums(size_t(b.area()));
        std::vector<float> aovSums(sums.size() * channels_.size());
        method_->shadeImage(host_, buffers, PixelGrid{b.width(), b.height()}, &sums, &aovSums);
        for (int y = b.y0; y < b.y1; ++y)
            for (int x = b.x0; x < b.x1; ++x) {
                size_t p = size_t((y - b.y0) * b.width() + (x - b.x0));
                ctx.film.addWeightedSum(x, y, sums[p]);
                for (size_t k = 0; k < channels_.size(); ++k)
                    ctx.film.addAOV(x, y, channels_[k], aovSums[p * channels_.size() + k]);
            }
    }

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

// A method of one gather scope: a "gatherscope" that names another is an error at its line ("of " + why).
static void requireScope(const ParameterDictionary& params, const VPLSettings& vs, GatherScope only,
                         const std::string& why) {
    if (params.has("gatherscope") && vs.gatherScope != only)
        errorAt(params.locationOf("gatherscope"), "\"gatherscope\" of " + why);
}

std::unique_ptr<Integrator> createMdlcIntegrator(const ParameterDictionary& params, const Scene& scene) {
    VPLSettings vs = readSettings<VPLSettings>(params);
    requireScope(params, vs, GatherScope::Pixel,
                 "mdlc can only be \"pixel\": its cut spans a pixel's gather points");
    MdlcSettings ms = readSettings<MdlcSettings>(params);
    return std::make_unique<ManyLightPixelIntegrator>(scene, makeMdlcIntegrator(vs, ms));
}

std::unique_ptr<Integrator> createMrcsIntegrator(const ParameterDictionary& params, const Scene& scene) {
    VPLSettings vs = readSettings<VPLSettings>(params);
    requireScope(params, vs, GatherScope::Image,
                 "mrcs can only be \"image\": its rows and columns span the image");
    MrcsSettings ms = readSettings<MrcsSettings>(params);
    // The reduced matrix (rows x VPLs, RGB) must fit: refused up front, at the rows.
    double bytes = double(ms.rows) * double(vs.vplCount) * double(sizeof(RGB));
    double physical = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    if (physical > 0 && bytes > 0.5 * physical)
        errorAt(params.has("rows") ? params.locationOf("rows") : params.locationOf("vpls"),
                "mrcs's reduced matrix of " + std::to_string(ms.rows) + " rows x " + std::to_string(vs.vplCount) +
                    " VPLs needs " + std::to_string((long long)(bytes / (1 << 20))) + " MiB, more than half of " +
                    "this machine's " + std::to_string((long long)(physical / (1 << 20))) + " MiB");
    return std::make_unique<ManyLightPixelIntegrator>(scene, makeMrcsIntegrator(vs, ms));
}

}  // namespace lc
