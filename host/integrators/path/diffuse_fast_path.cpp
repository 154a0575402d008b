// The fast path of diffuse_fast_path.h: the tables, and PathTracer::liDiffuse, which follows liWith step by step
// (keep the two in step: tests/render/test_diffuse_fast_path.cpp compares their images).
#include "host/integrators/path/diffuse_fast_path.h"

#include "base/sampling.h"
#include "host/integrators/path/path_tracer.h"
#include "host/lights/diffuse_area_light.h"
#include "host/materials/material.h"
#include "host/samplers/sampler.h"
#include "host/scene/scene.h"
#include "host/shapes/triangle_mesh.h"

namespace lc {

namespace {

// At most this many triangles in the flat tables (48 bytes each): larger scenes compute the frames per hit.
constexpr size_t kMaxFlatTriangles = size_t(1) << 20;

// The flat triangles of a mesh, or nothing when one of them is smooth (such meshes take the per-hit frame).
std::vector<DiffuseSceneTables::FlatTriangle> flatTriangles(const TriangleMesh& mesh) {
    std::vector<DiffuseSceneTables::FlatTriangle> flat(mesh.primitiveCount());
    for (unsigned prim = 0; prim < flat.size(); ++prim) {
        Normal3 ns;
        if (!mesh.flatNormals(prim, &flat[prim].ng, &ns)) return {};
        flat[prim].frame = Frame::fromNormalTangent(ns, mesh.shadingTangent(prim, flat[prim].ng));
    }
    return flat;
}

DiffuseSceneTables::LightEntry lightEntry(const Light* light) {
    DiffuseSceneTables::LightEntry entry;
    entry.light = light;
    auto* area = dynamic_cast<const DiffuseAreaLight*>(light);
    auto* mesh = area ? dynamic_cast<const TriangleMesh*>(&area->shape()) : nullptr;
    Normal3 ns;
    if (!mesh || area->hasAlpha() || !mesh->flatNormals(unsigned(area->primitive()), &entry.n, &ns)) return entry;
    unsigned v[3];
    mesh->triangle(area->primitive(), v);
    entry.flatTriangle = true;
    entry.p0 = mesh->position(v[0]);
    entry.p1 = mesh->position(v[1]);
    entry.p2 = mesh->position(v[2]);
    entry.invArea = 1 / mesh->area(area->primitive());
    entry.Le = area->radiance();
    entry.twoSided = area->twoSided();
    return entry;
}

}  // namespace

std::unique_ptr<DiffuseSceneTables> DiffuseSceneTables::build(const Scene& scene, bool withMedia,
                                                              std::string* whyNot) {
    auto no = [&](const std::string& why) {
        *whyNot = why;
        return nullptr;
    };
    if (withMedia) return no("participating media");
    const SceneGeometry& geometry = scene.geometry;
    if (geometry.hasInstances()) return no("object instances or motion blur");
    if (geometry.hasAlpha()) return no("alpha masks");
    auto tables = std::make_unique<DiffuseSceneTables>();
    size_t flatTotal = 0;
    for (const SceneGeometry::TopLevelShape& top : geometry.topLevelShapes()) {
        Surface surface;
        if (top.shape) {
            surface.mesh = dynamic_cast<const TriangleMesh*>(top.shape);
            if (!surface.mesh) return no("shapes other than triangle meshes");
            const PrimitiveAttributes& attrs = *top.attrs;
            if (attrs.hasMediumInterface) return no("medium interfaces");
            if (!attrs.material || !attrs.material->constantDiffuseReflectance(&surface.reflectance))
                return no("materials other than diffuse with a constant reflectance and no normal map");
            surface.black = surface.reflectance.isBlack();
            for (const Light* light : attrs.areaLights) {
                auto* area = dynamic_cast<const DiffuseAreaLight*>(light);
                if (light && (!area || area->hasAlpha() || &area->shape() != surface.mesh))
                    return no("area lights other than diffuse ones on their triangles");
            }
            if (!attrs.areaLights.empty()) surface.areaLights = &attrs.areaLights;
            if (flatTotal + surface.mesh->primitiveCount() <= kMaxFlatTriangles) {
                surface.flat = flatTriangles(*surface.mesh);
                flatTotal += surface.flat.size();
            }
        }
        tables->surfaces.push_back(std::move(surface));
    }
    for (const std::shared_ptr<Light>& light : scene.lights) tables->lights.push_back(lightEntry(light.get()));
    return tables;
}

template <typename SamplerT>
RGB PathTracer::liDiffuse(const Ray& cameraRay, SamplerT& sampler, ThreadState& ts) const {
    const DiffuseSceneTables& tables = *diffuse_;
    Counters& counters = counters_[size_t(ts.threadIndex)];
    counters.cameraRays++;
    RGB L(0.f), beta(1.f);
    Ray ray = cameraRay;
    float prevPdf = 1;
    LightSampleContext prevCtx;
    int depth = 0;
    sampler.skip(2);  // liWith's medium-generator seed, unused without media

    for (;;) {
        SceneGeometry::PrimitiveHit hit;
        if (!scene_.geometry.intersectPrimitive(ray, kInfinity, &hit)) {
            for (const Light* light : scene_.infiniteLights) {
                RGB Le = light->Le(ray);
                if (Le.isBlack()) continue;
                if (depth == 0)
                    L += beta * Le;
                else
                    L += beta * Le * powerHeuristic(prevPdf, lightPdf(prevCtx, light, normalize(ray.d), nullptr));
            }
            break;
        }
        // The shading point: position, oriented geometric normal and the diffuse lobe's frame.
        const DiffuseSceneTables::Surface& surface = tables.surfaces[hit.geomID];
        const TriangleMesh& mesh = *surface.mesh;
        Point3 p;
        Normal3 ng;
        Frame frame;
        if (!surface.flat.empty()) {
            p = mesh.hitPosition(hit.primID, hit.u, hit.v);
            ng = surface.flat[hit.primID].ng;
            frame = surface.flat[hit.primID].frame;
        } else {
            Normal3 ns;
            mesh.hitGeometry(hit.primID, hit.u, hit.v, &p, &ng, &ns);
            ns = faceForward(ns, ng);
            frame = Frame::fromNormalTangent(ns, mesh.shadingTangent(hit.primID, ng));
        }
        Vec3 wo = -normalize(ray.d);

        if (surface.areaLights && hit.primID < surface.areaLights->size()) {
            if (const Light* light = (*surface.areaLights)[hit.primID]) {
                RGB Le = static_cast<const DiffuseAreaLight*>(light)->DiffuseAreaLight::L(p, ng, Point2(), wo);
                if (!Le.isBlack()) {
                    if (depth == 0) {
                        L += beta * Le;
                    } else {
                        float pl = pickPmf(light) * mesh.TriangleMesh::pdfFrom(hit.primID, prevCtx.p, p, ng);
                        L += beta * Le * powerHeuristic(prevPdf, pl);
                    }
                }
            }
        }

        if (depth++ == settings_.maxDepth) break;
        counters.bounces++;
        // DiffuseBxDF through BSDF (bxdfs.cpp, bsdf.h), inline: only the local z = dot(w, frame.z) matters.
        const float woZ = dot(wo, frame.z);
        if (!surface.black) {
            counters.lightSamples++;
            L += beta * sampleDiffuseDirect(tables, p, ng, frame.z, woZ, surface.reflectance, ray.time, sampler);
        }

        sampler.skip(1);  // the BSDF's lobe choice (liWith's uc), unused by a single lobe
        Point2 u = sampler.get2D();
        if (surface.black || woZ == 0) break;
        Vec3 wiLocal = sampleCosineHemisphere(u);
        if (woZ < 0) wiLocal.z = -wiLocal.z;
        float pdf = cosineHemispherePdf(std::abs(wiLocal.z));
        if (pdf == 0 || wiLocal.z == 0) break;
        Vec3 wi = frame.fromLocal(wiLocal);
        // f cos / pdf = (R / pi) |cos| / (|cos| / pi) = R: liWith computes the quotient, equal to rounding.
        beta *= surface.reflectance;
        prevPdf = pdf;
        prevCtx.p = p;
        prevCtx.n = ng;
        prevCtx.time = ray.time;
        ray.o = offsetRayOrigin(p, ng, wi);  // as SurfaceInteraction::spawnRay (no media here)
        ray.d = wi;

        if (beta.isBlack() || !beta.isFinite()) break;
        // Russian roulette as in liWith (no refraction here, so no eta scaling).
        if (beta.maxComponent() < 1 && depth > 1) {
            float q = std::max(0.f, 1 - beta.maxComponent());
            if (sampler.get1D() < q) break;
            beta /= 1 - q;
        }
    }
    return L;
}

// sampleDirect's light sample at a diffuse point p (geometric normal ng, shading normal n, woZ = dot(wo, n) for
// the direction wo toward the viewer); flat triangle lights are sampled from their table entry as
// TriangleMesh::sampleFrom and DiffuseAreaLight::sampleLi would, other lights through sampleLi.
template <typename SamplerT>
RGB PathTracer::sampleDiffuseDirect(const DiffuseSceneTables& tables, const Point3& p, const Normal3& ng,
                                    const Normal3& n, float woZ, const RGB& reflectance, float time,
                                    SamplerT& sampler) const {
    float uLight = sampler.get1D();
    Point2 uDir = sampler.get2D();
    if (scene_.lights.empty()) return {};
    float pmf;
    size_t index;
    if (settings_.uniformLightSampling) {
        index = std::min(scene_.lights.size() - 1, size_t(uLight * float(scene_.lights.size())));
        pmf = 1.f / float(scene_.lights.size());
    } else {
        index = scene_.lightDistribution.sampleDiscrete(uLight, &pmf);
    }
    if (pmf == 0) return {};
    const DiffuseSceneTables::LightEntry& entry = tables.lights[index];
    Point3 pLight;
    Vec3 wi;
    RGB Le;
    float pdf;
    bool isDelta = false;
    if (entry.flatTriangle) {
        // TriangleMesh::sampleFrom with the table's vertices and normal.
        float b0, b1;
        sampleUniformTriangle(uDir, &b0, &b1);
        float b2 = 1 - b0 - b1;
        ShapeSample ss;
        ss.p = b0 * entry.p0 + b1 * entry.p1 + b2 * entry.p2;
        ss.n = entry.n;
        ss.pdf = entry.invArea;
        if (!Shape::toSolidAngle(p, &ss) || !(ss.pdf > 0)) return {};
        if (!entry.twoSided && !(dot(entry.n, -ss.wi) > 0)) return {};
        Le = entry.Le;
        pLight = ss.p;
        wi = ss.wi;
        pdf = ss.pdf;
    } else {
        std::optional<LightLiSample> ls = entry.light->sampleLi(LightSampleContext{p, ng, time}, uDir);
        if (!ls || ls->L.isBlack() || !(ls->pdf > 0)) return {};
        Le = ls->L;
        pLight = ls->pLight;
        wi = ls->wi;
        pdf = ls->pdf;
        isDelta = ls->isDeltaLight;
    }
    if (woZ == 0) return {};
    float wiZ = dot(wi, n);
    if (!(woZ * wiZ > 0)) return {};  // the other hemisphere: f = 0
    float scatterPdf = cosineHemispherePdf(std::abs(wiZ));
    RGB f = reflectance * kInvPi * std::abs(wiZ);
    Ray shadow;
    shadow.o = offsetRayOrigin(p, ng, pLight - p);
    shadow.d = pLight - shadow.o;
    shadow.time = time;
    if (scene_.geometry.occluded(shadow, kShadowRayEnd)) return {};
    float pl = pmf * pdf;
    if (isDelta) return f * Le / pl;
    // powerHeuristic(pl, scatterPdf) / pl = pl / (pl^2 + scatterPdf^2), with one division instead of two.
    float pl2 = pl * pl;
    if (std::isinf(pl2)) return f * Le / pl;
    return f * Le * (pl / (pl2 + scatterPdf * scatterPdf));
}

template RGB PathTracer::liDiffuse(const Ray&, PaddedSobolSampler&, ThreadState&) const;
template RGB PathTracer::liDiffuse(const Ray&, IndependentSampler&, ThreadState&) const;
template RGB PathTracer::liDiffuse(const Ray&, Sampler&, ThreadState&) const;

}  // namespace lc
