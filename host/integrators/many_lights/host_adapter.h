// The bundled host's implementation of the many-light integrators' interface (integrator/many_light_host.h):
// the one file a port of the lightcuts module to another renderer rewrites.
#pragma once

#include <vector>

#include "host/integrators/many_lights/occluder_patches.h"
#include "host/scene/scene.h"
#include "host/shapes/triangle_mesh.h"
#include "integrator/many_light_host.h"

namespace lc {

class HostAdapter : public ManyLightHost {
  public:
    explicit HostAdapter(const Scene& scene);

    size_t emitterCount() const override { return emitters_.size(); }
    EmitterInfo emitter(size_t i) const override { return emitters_[i].info; }
    std::optional<EmitterPoint> sampleEmitterPoint(size_t i, Point2 u) const override;
    std::optional<EmissionRay> sampleEmissionRay(size_t i, Point2 uPos, Point2 uDir) const override;
    float sceneRadius() const override { return sceneRadius_; }

    CameraRay cameraRay(Point2 u) const override;
    RGB findGatherPoints(Point3 o, Vec3 d, Normal3 originNormal, float time, uint64_t pathSeed, int maxPoints,
                         GatherBuffer* out) const override;
    RGB albedo(const ShadingPoint& sp) const override;
    std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint& sp, float uc, Point2 u) const override;

    // 0 or 1: media do not attenuate the many-light integrators' rays yet (their interfaces do not block).
    RGB transmittance(const ShadingPoint& sp, const Point3& q) const override;
    RGB transmittanceToward(const ShadingPoint& sp, const Vec3& w) const override;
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

}  // namespace lc
