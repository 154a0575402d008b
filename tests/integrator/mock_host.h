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

// Visibility: a segment is blocked when it crosses the plane z = blockerZ inside |x| < blockerHalfWidth.
class MockHost : public ManyLightHost {
  public:
    float blockerZ = 1e9f, blockerHalfWidth = 0;
    size_t emitterCount() const override { return 0; }
    EmitterInfo emitter(size_t) const override { return {}; }
    std::optional<EmitterPoint> sampleEmitterPoint(size_t, Point2) const override { return std::nullopt; }
    std::optional<EmissionRay> sampleEmissionRay(size_t, Point2, Point2) const override { return std::nullopt; }
    float sceneRadius() const override { return 10; }
    int findShadingPoints(Point3, Vec3, Normal3, float, uint64_t, ShadingPoint*, RGB*, int, RGB*) const override {
        return 0;
    }
    RGB albedo(const ShadingPoint&) const override { return {}; }
    std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint&, float, Point2) const override {
        return std::nullopt;
    }
    bool visible(const ShadingPoint& sp, const Point3& q) const override { return !blocked(sp.p, q); }
    bool visibleToward(const ShadingPoint& sp, const Vec3& w) const override {
        return !blocked(sp.p, sp.p + w * 1e4f);
    }
    bool blocked(const Point3& a, const Point3& b) const {
        if ((a.z - blockerZ) * (b.z - blockerZ) >= 0) return false;
        float t = (blockerZ - a.z) / (b.z - a.z);
        return std::abs(a.x + t * (b.x - a.x)) < blockerHalfWidth;
    }
};

}  // namespace lc::test
