// The bundled host's adapter of the many-light module (integrator/): HostAdapter implements the module's host
// interface (integrator/many_light_host.h) on a Scene, SettingsReader fills the module's settings from the scene's
// tracked parameters, and createVPLIntegrator / createLightcutsIntegrator put the module's integrators into the
// host's camera-sample loop. docs/porting.md says what a port to another renderer writes in their place.
#pragma once

#include <vector>

#include "host/core/error.h"
#include "host/integrators/integrator.h"
#include "host/integrators/many_lights/occluder_patches.h"
#include "host/parser/params.h"
#include "host/scene/scene.h"
#include "host/shapes/triangle_mesh.h"
#include "integrator/many_light_host.h"
#include "integrator/settings.h"

namespace lc {

class HostAdapter : public ManyLightHost {
  public:
    explicit HostAdapter(const Scene& scene);

    size_t emitterCount() const override { return emitters_.size(); }
    EmitterInfo emitter(size_t i) const override { return emitters_[i].info; }
    std::optional<EmitterPoint> sampleEmitterPoint(size_t i, Point2 u) const override;
    std::optional<EmissionRay> sampleEmissionRay(size_t i, Point2 uPos, Point2 uDir) const override;
    float sceneRadius() const override { return sceneRadius_; }
    bool sceneMoves() const override;
    float shutterTime(float u) const override;

    CameraRay cameraRay(Point2 u) const override;
    RGB findGatherPoints(Point3 o, Vec3 d, Normal3 originNormal, float time, uint64_t pathSeed, int maxPoints,
                         GatherBuffer* out) const override;
    RGB albedo(const ShadingPoint& sp) const override;
    std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint& sp, float uc, Point2 u) const override;

    // 0 or 1: media do not attenuate the many-light integrators' rays yet (their interfaces do not block).
    RGB transmittance(const ShadingPoint& sp, const Point3& q) const override;
    RGB transmittanceToward(const ShadingPoint& sp, const Vec3& w) const override;
    // As an Embree ray stream flagged coherent where the scene has no media (bench/shadow_queries.cpp: 1.4-2.4x
    // the single rays' speed on the column rays of mrcs).
    void transmittances(const ShadowSegment* segments, size_t n, RGB* out) const override;
    RGB transmittanceOrBlocker(const ShadingPoint& sp, const Point3& q, OccluderTriangle* blocker,
                               bool* found) const override;
    RGB transmittanceTowardOrBlocker(const ShadingPoint& sp, const Vec3& w, OccluderTriangle* blocker,
                                     bool* found) const override;

  private:
    struct Emitter {
        const Light* light;
        EmitterInfo info;
    };
    bool unoccluded(Ray ray, float tMax) const;
    // unoccluded(ray, tMax), reporting the closest hit's triangle when it is an opaque blocker (see
    // blockerMeshes_).
    bool unoccludedOrBlocker(const Ray& ray, float tMax, OccluderTriangle* blocker, bool* found) const;
    Ray shadowRay(const ShadingPoint& sp, const Point3& q) const;
    Ray shadowRayToward(const ShadingPoint& sp, const Vec3& w) const;
    const Scene& scene_;
    std::vector<Emitter> emitters_;
    float sceneRadius_ = 1;
    Point3 sceneCenter_;
    // Triangle meshes by Embree geometry ID, for reporting blockers (empty: the scene has media, alpha masks,
    // instances or motion, where a closest hit need not be an opaque triangle at the ray's time).
    std::vector<const TriangleMesh*> blockerMeshes_;
    // Each blocker mesh's patches around its triangles, reported with them (bounds/visibility_bounds.h).
    // Three rings: on killeroo-simple (128x128, maxerror 0.03) 527 nodes per point against 692 without patches
    // (a prototype measured 555 and 542 with one and two rings; docs/lightcuts.md).
    static constexpr int kPatchRings = 3;
    std::vector<OccluderPatches> patches_;
};

// SettingsReader fills a settings struct of the many-light module (integrator/settings.h) from the scene's
// tracked parameter dictionary: each parameter the struct describes is looked up with the struct's own value as
// the default (so every lookup marks the parameter used, and checkUnused() still reports the rest), and a value
// the module refuses is an error at the line of the parameter that holds it.
class SettingsReader {
  public:
    explicit SettingsReader(const ParameterDictionary& params) : params_(params) {}

    void integer(const char* name, int& field, const char*) { field = params_.getOneInt(name, field); }
    void real(const char* name, float& field, const char*) { field = params_.getOneFloat(name, field); }
    void boolean(const char* name, bool& field, const char*) { field = params_.getOneBool(name, field); }
    template <class Enum>
    void choice(const char* name, Enum& field, const Choices<Enum>& options, const char*) {
        std::string text = params_.getOneString(name, valueText(field, options));
        for (const Choice<Enum>& c : options)
            if (text == c.text) {
                field = c.value;
                return;
            }
        errorAt(params_.locationOf(name),
                "unknown \"" + std::string(name) + "\" \"" + text + "\" (" + choiceList(options) + ")");
    }
    void optionalInteger(const char* name, std::optional<int>& field, const char*, const char*) {
        if (params_.has(name)) field = params_.getOneInt(name, 0);
    }

  private:
    const ParameterDictionary& params_;
};

// The settings of type S that the parameters give (defaults where absent); errors name the parameter's line.
template <class S>
S readSettings(const ParameterDictionary& params) {
    S s;
    SettingsReader reader(params);
    S::describe(s, reader);
    if (std::optional<SettingError> e = s.validate()) errorAt(params.locationOf(e->parameter), e->message);
    return s;
}


// Integrators "vpl" (brute force over every VPL: the reference lightcuts approximates) and "lightcuts"
// (Walter et al. 2005) for the host's registry (integrators/registry.cpp). Parameters: docs/lightcuts.md.
std::unique_ptr<Integrator> createVPLIntegrator(const ParameterDictionary& params, const Scene& scene);
std::unique_ptr<Integrator> createLightcutsIntegrator(const ParameterDictionary& params, const Scene& scene);
// Integrator "mdlc" (Walter et al. 2006): per pixel only, so "gatherscope" may only say "pixel".
std::unique_ptr<Integrator> createMdlcIntegrator(const ParameterDictionary& params, const Scene& scene);
// Integrator "mrcs" (Hasan et al. 2007): per image only, so "gatherscope" may only say "image".
std::unique_ptr<Integrator> createMrcsIntegrator(const ParameterDictionary& params, const Scene& scene);

}  // namespace lc
