// A second host of the many-light module, in one file: a toy renderer that is not the bundled one (no host/
// code at all), to show that a port implements ManyLightHost and nothing else (docs/porting.md). Its scene is
// analytic: a floor, a back wall and a sphere, all Lambertian, lit by one square area light facing down, seen by
// a pinhole camera. Everything the interface asks for is here: emitters and emission rays, camera rays, gather
// points with their responses in the buffer's arena, albedo, scattering and transmittance.
#pragma once

#include <cmath>
#include <optional>

#include "base/sampling.h"
#include "integrator/many_light_host.h"

namespace lc::toy {

// Lambertian reflection about a normal on the viewer's side.
struct Lambert final : SurfaceResponse {
    Frame f;
    RGB rho;
    Vec3 wo;
    MaterialLobes lobeSet;
    Lambert(const Normal3& n, const RGB& albedo, const Vec3& w) : f(Frame::fromZ(n)), rho(albedo), wo(w) {
        lobeSet.diffuseReflectance = albedo.maxComponent();
    }
    RGB fCos(const Vec3& wi) const override { return rho * (kInvPi * std::max(0.f, dot(wi, f.z))); }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

class ToyHost final : public ManyLightHost {
  public:
    // The light: the square |x|, |y| <= kHalf at z = kLightZ, emitting Le downward.
    static constexpr float kHalf = 0.5f, kLightZ = 2.5f;
    RGB Le = RGB(5.f, 4.5f, 4.f);
    Point3 sphereCenter{0.3f, 0.2f, 0.6f};
    float sphereRadius = 0.4f;
    int width = 48, height = 48;

    size_t emitterCount() const override { return 1; }
    EmitterInfo emitter(size_t) const override { return {EmitterKind::Area, Le * (kPi * area())}; }
    std::optional<EmitterPoint> sampleEmitterPoint(size_t, Point2 u) const override {
        EmitterPoint ep;
        ep.p = lightPoint(u);
        ep.n = Normal3(0, 0, -1);
        ep.radiance = Le;
        ep.pdf = 1 / area();
        return ep;
    }
    std::optional<EmissionRay> sampleEmissionRay(size_t, Point2 uPos, Point2 uDir) const override {
        Vec3 local = sampleCosineHemisphere(uDir);  // cosine about -z: weight Le cos / (pdfPos cos / pi)
        EmissionRay r;
        r.o = lightPoint(uPos);
        r.d = Vec3(local.x, local.y, -local.z);
        r.n = Normal3(0, 0, -1);
        r.weight = Le * (kPi * area());
        return r;
    }
    float sceneRadius() const override { return 3.f; }

    // Pinhole at (0, -4, 2) looking at (0, 0, 0.5), 45 degrees vertical field of view.
    CameraRay cameraRay(Point2 u) const override {
        Point3 eye(0, -4, 2);
        Vec3 forward = normalize(Point3(0, 0, 0.5f) - eye);
        Vec3 right = normalize(cross(forward, Vec3(0, 0, 1)));
        Vec3 up = cross(right, forward);
        float t = std::tan(radians(22.5f)), aspect = float(width) / float(height);
        Vec3 d = forward + right * ((2 * u.x - 1) * t * aspect) + up * ((1 - 2 * u.y) * t);
        return {eye, normalize(d), 0.f};
    }

    // Lambertian surfaces have no delta lobes: at most one gather point per ray.
    RGB findGatherPoints(Point3 o, Vec3 d, Normal3 originNormal, float time, uint64_t, int maxPoints,
                         GatherBuffer* out) const override {
        Point3 start = lengthSquared(originNormal) > 0 ? o + Vec3(faceForward(originNormal, d)) * 1e-4f : o;
        Hit h = intersect(start, d, kInfinity, true);
        if (!h.found || maxPoints < 1) return RGB(0.f);
        if (h.light) return d.z > 0 ? Le : RGB(0.f);  // the emitter faces down
        Vec3 wo = -d;
        Normal3 n = faceForward(h.n, wo);
        GatherPoint g;
        g.sp.p = h.p;
        g.sp.ng = g.sp.ns = n;
        g.sp.wo = wo;
        g.sp.time = time;
        g.sp.surface = out->arena.make<Lambert>(n, h.albedo, wo);
        out->points.push_back(g);
        return RGB(0.f);
    }
    RGB albedo(const ShadingPoint& sp) const override { return static_cast<const Lambert*>(sp.surface)->rho; }
    std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint& sp, float, Point2 u) const override {
        Vec3 wi = Frame::fromZ(sp.ns).fromLocal(sampleCosineHemisphere(u));
        return std::make_pair(wi, albedo(sp));  // f cos / pdf of a cosine-sampled Lambertian lobe
    }

    RGB transmittance(const ShadingPoint& sp, const Point3& q) const override {
        Point3 o = offset(sp, q - sp.p);
        return RGB(intersect(o, q - o, 1 - 1e-4f, false).found ? 0.f : 1.f);
    }
    RGB transmittanceToward(const ShadingPoint& sp, const Vec3& w) const override {
        return RGB(intersect(offset(sp, w), w, kInfinity, false).found ? 0.f : 1.f);
    }

    // A closest hit along o + t d, t in (0, tMax): floor, back wall, sphere, and (withLight) the emitter.
    struct Hit {
        bool found = false, light = false;
        float t = kInfinity;
        Point3 p;
        Normal3 n;
        RGB albedo;
    };
    Hit intersect(const Point3& o, const Vec3& d, float tMax, bool withLight) const {
        Hit h;
        h.t = tMax;
        auto plane = [&](int axis, float at, Normal3 n, float lo0, float hi0, float lo1, float hi1, RGB rho,
                         bool light) {
            if (d[axis] == 0) return;
            float t = (at - o[axis]) / d[axis];
            if (!(t > 0 && t < h.t)) return;
            Point3 p = o + d * t;
            int a0 = (axis + 1) % 3, a1 = (axis + 2) % 3;
            if (p[a0] < lo0 || p[a0] > hi0 || p[a1] < lo1 || p[a1] > hi1) return;
            h = {true, light, t, p, n, rho};
        };
        plane(2, 0.f, Normal3(0, 0, 1), -2, 2, -2, 2, RGB(0.6f, 0.6f, 0.6f), false);        // floor (x, y)
        plane(1, 2.f, Normal3(0, -1, 0), 0, 3, -2, 2, RGB(0.7f, 0.4f, 0.3f), false);        // wall (z, x)
        if (withLight) plane(2, kLightZ, Normal3(0, 0, -1), -kHalf, kHalf, -kHalf, kHalf, RGB(0.f), true);
        Vec3 oc = o - sphereCenter;
        float a = dot(d, d), b = dot(oc, d), c = dot(oc, oc) - sphereRadius * sphereRadius;
        float disc = b * b - a * c;
        if (disc >= 0) {
            float t = (-b - std::sqrt(disc)) / a;
            if (t > 0 && t < h.t) {
                Point3 p = o + d * t;
                h = {true, false, t, p, Normal3(normalize(p - sphereCenter)), RGB(0.3f, 0.6f, 0.4f)};
            }
        }
        return h;
    }

  private:
    static float area() { return 4 * kHalf * kHalf; }
    static Point3 lightPoint(Point2 u) { return {(2 * u.x - 1) * kHalf, (2 * u.y - 1) * kHalf, kLightZ}; }
    // Shadow rays start off the surface on the side they leave toward, one origin per side (as the interface
    // asks of hosts that report blockers; this one reports none).
    static Point3 offset(const ShadingPoint& sp, const Vec3& w) {
        return sp.p + Vec3(dot(w, sp.ng) >= 0 ? sp.ng : -sp.ng) * 1e-4f;
    }
};

}  // namespace lc::toy
