// A tiny ManyLightHost for unit tests: Lambertian or glossy-free shading points, and an optional occluding
// half-plane, so cuts can be compared with the exact sum over all VPLs.
#pragma once

#include "base/rng.h"
#include "integrator/many_light_host.h"

namespace lc::test {

struct LambertSurface final : SurfaceResponse {
    Frame f;
    RGB reflectance;
    Vec3 wo;
    MaterialLobes lobeSet;
    LambertSurface(const Normal3& n, const RGB& r, const Vec3& w) : f(Frame::fromZ(n)), reflectance(r), wo(w) {
        lobeSet.diffuseReflectance = r.maxComponent();
    }
    RGB fCos(const Vec3& wi) const override {
        float c = dot(wi, f.z);
        return (c > 0 && dot(wo, f.z) > 0) ? reflectance * (kInvPi * c) : RGB(0.f);
    }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

// A point in a participating medium: an isotropic phase function 1 / (4 pi) times an albedo, no normal.
struct IsotropicMedium final : SurfaceResponse {
    Frame f = Frame::fromZ(Vec3(0, 0, 1));  // any orthonormal frame: nothing is bounded by a cosine
    RGB albedo;
    Vec3 wo;
    MaterialLobes lobeSet;
    IsotropicMedium(const RGB& a, const Vec3& w) : albedo(a), wo(w) {
        lobeSet.otherMax = a.maxComponent() / (4 * kPi);
    }
    RGB fCos(const Vec3&) const override { return albedo / (4 * kPi); }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

// Visibility: a segment is blocked when it crosses the plane z = blockerZ inside |x| < blockerHalfWidth; with
// fogSigma, the whole space is a homogeneous medium of that extinction per channel (transmittance exp(-sigma d)).
class MockHost : public ManyLightHost {
  public:
    float blockerZ = 1e9f, blockerHalfWidth = 0;
    RGB fogSigma;
    size_t emitterCount() const override { return 0; }
    EmitterInfo emitter(size_t) const override { return {}; }
    std::optional<EmitterPoint> sampleEmitterPoint(size_t, Point2) const override { return std::nullopt; }
    std::optional<EmissionRay> sampleEmissionRay(size_t, Point2, Point2) const override { return std::nullopt; }
    float sceneRadius() const override { return 10; }
    CameraRay cameraRay(Point2) const override { return {}; }
    RGB findGatherPoints(Point3, Vec3, Normal3, float, uint64_t, int, GatherBuffer*) const override { return {}; }
    RGB albedo(const ShadingPoint&) const override { return {}; }
    std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint&, float, Point2) const override {
        return std::nullopt;
    }
    RGB transmittance(const ShadingPoint& sp, const Point3& q) const override {
        return blocked(sp.p, q) ? RGB(0.f) : rgbExp(fogSigma * -length(q - sp.p));
    }
    RGB transmittanceToward(const ShadingPoint& sp, const Vec3& w) const override {
        return blocked(sp.p, sp.p + w * 1e4f) ? RGB(0.f) : (fogSigma.isBlack() ? RGB(1.f) : RGB(0.f));
    }
    bool blocked(const Point3& a, const Point3& b) const {
        if ((a.z - blockerZ) * (b.z - blockerZ) >= 0) return false;
        float t = (blockerZ - a.z) / (b.z - a.z);
        return std::abs(a.x + t * (b.x - a.x)) < blockerHalfWidth;
    }
};

}  // namespace lc::test
