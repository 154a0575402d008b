// The narrow interface through which the many-light integrators (VPL brute force, lightcuts, and later
// multidimensional lightcuts and matrix row-column sampling) see a renderer. A port to another pbrt-style
// renderer implements this one class; the bundled host's is host/integrators/many_lights/host_adapter.cpp.
// Only the base layer's types (base/: vectors, RGB) and the bounds' lobe descriptions cross it; no scene, shape
// or BSDF types.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "base/memory.h"
#include "base/rgb.h"
#include "base/vecmath.h"
#include "bounds/material_bounds.h"
#include "bounds/visibility_bounds.h"

namespace lc {

// How a shading point scatters light, as the integrators need it: a surface's BSDF, or in a participating medium
// its phase function (times the medium's albedo, if the host folds it in here rather than into the strength).
class SurfaceResponse {
  public:
    virtual ~SurfaceResponse() = default;
    // f(wo, wi) * |cos(theta_i)| with respect to the shading normal; wi is a unit world direction. In a medium:
    // the phase function p(wo, wi), with no cosine.
    virtual RGB fCos(const Vec3& wi) const = 0;
    // The non-delta lobes in the shading frame, for material bounds (bounds/material_bounds.h). In a medium:
    // no lobes but otherMax, an upper bound of the phase function over all directions.
    virtual const MaterialLobes& lobes() const = 0;
    // Shading frame (z = shading normal) in which lobes() and woLocal() are expressed.
    virtual const Frame& frame() const = 0;
    virtual Vec3 woLocal() const = 0;
};

// A non-specular point where lights are gathered: seen from the camera (after following delta lobes) or
// reached by a light path (where an indirect VPL is left). On a surface, or in a participating medium, where it
// has no normals (both zero): then no cosine bounds its material term and no blocker is reported for it.
struct ShadingPoint {
    Point3 p;
    Normal3 ng;          // geometric normal (unit); zero in a medium
    Normal3 ns;          // shading normal (unit); zero in a medium
    Vec3 wo;             // unit, toward the viewer / previous path vertex
    float time = 0;
    uint16_t instant = 0;  // the module's time instant of `time` (VPLSet::instants), set by the module
    const SurfaceResponse* surface = nullptr;
    bool inMedium() const { return ng.x == 0 && ng.y == 0 && ng.z == 0; }
};

// A gather point as a host hands it over: where and how it scatters, and the strength it carries (the throughput
// of the delta bounces that led to it).
struct GatherPoint {
    ShadingPoint sp;
    RGB strength{1.f};
    int32_t pixel = -1;  // which pixel it belongs to, for per-pixel and per-image methods (set by the driver)
};

// Gather points and the storage their surface responses live in. A host makes each point's response (and what
// the response refers to, such as its BSDF) in `arena`, so it stays valid until clear(): the integrators keep
// one buffer per camera sample, per pixel or per image, as long as their method needs the points.
class GatherBuffer {
  public:
    GatherBuffer() : arena(16 * 1024) {}
    std::vector<GatherPoint> points;
    ScratchBuffer arena;  // what is made here is never destroyed: trivially destructible, or not needing it
    // The camera samples gathered into the buffer and the sum of their film weights (ManyLightIntegrator::gather
    // counts them): per pixel, what turns the pixel's weighted sum into its value.
    int samples = 0;
    double weightSum = 0;
    void clear() {
        points.clear();
        arena.reset();
        samples = 0;
        weightSum = 0;
    }
};

// A ray leaving the camera (unit direction, render space), at a render time in the shutter interval (a host
// with motion asks ManyLightIntegrator::cameraSampleTime for the camera sample's time, so that it falls on one of
// the module's time instants).
struct CameraRay {
    Point3 o;
    Vec3 d;
    float time = 0;
};

// An emitter as the VPL generator sees it.
enum class EmitterKind { Area, Point, Spot, Distant, Infinite };

struct EmitterInfo {
    EmitterKind kind;
    RGB power;  // total emitted power, for distributing VPLs
};

// A point (or direction) on an emitter from which a direct VPL is made.
struct EmitterPoint {
    Point3 p;          // position (area, point, spot)
    Normal3 n;         // emitting normal (area); cone axis (spot)
    Vec3 direction;    // direction light travels (distant, infinite)
    RGB radiance;      // Le (area, infinite: radiance; point, spot: intensity; distant: radiance scale)
    float pdf = 0;     // area density (area), solid-angle density (infinite); 1 for point, spot, distant
    bool twoSided = false;           // area lights that emit on both sides
    float cosFalloffStart = 1, cosFalloffEnd = 0;  // spot cone (pbrt-v4 smoothstep falloff)
};

// One emitted ray for instant radiosity light paths.
struct EmissionRay {
    Point3 o;
    Vec3 d;            // unit
    Normal3 n;         // surface normal at o (area lights), zero otherwise
    RGB weight;        // Le * |cos| / (pdfPos * pdfDir): the path throughput carried by the ray
    float time = 0;
};

// One shadow segment of a batch (ManyLightHost::transmittances): from sp to the point q, or, when `toward`,
// from sp along the unit direction w to infinity.
struct ShadowSegment {
    const ShadingPoint* sp = nullptr;
    Point3 q;
    Vec3 w;
    bool toward = false;
};

class ManyLightHost {
  public:
    virtual ~ManyLightHost() = default;

    // --- Emitters (VPL generation) ---
    virtual size_t emitterCount() const = 0;
    virtual EmitterInfo emitter(size_t i) const = 0;
    // A point on emitter i from u in [0,1)^2 (area: uniform by area; infinite: importance-sampled direction).
    virtual std::optional<EmitterPoint> sampleEmitterPoint(size_t i, Point2 u) const = 0;
    // An emitted ray from emitter i (area: point and cosine direction; point/spot/distant/infinite as pbrt).
    virtual std::optional<EmissionRay> sampleEmissionRay(size_t i, Point2 uPos, Point2 uDir) const = 0;
    // Radius of a sphere enclosing the scene (for directional lights' shadow rays and VPL placement).
    virtual float sceneRadius() const = 0;

    // --- Time (motion blur) ---
    // Whether anything moves over the shutter (the camera or geometry). A host that says no gets one time
    // instant and pays nothing for time; emitters are taken as static (as pbrt-v4's lights are).
    virtual bool sceneMoves() const { return false; }
    // The render time at fraction u in [0, 1] of the shutter interval: what CameraRay::time and the times
    // passed to findGatherPoints are in.
    virtual float shutterTime(float u) const { return u; }

    // --- Camera ---
    // The ray through the point u in [0,1]^2 of the pixels being rendered (x to the right, y down), through the
    // lens centre at the shutter's opening: for pre-passes over the image (lightcuts' minerror floor).
    virtual CameraRay cameraRay(Point2 u) const = 0;

    // --- Paths ---
    // Follows the ray from o along unit d through delta lobes and media interfaces to non-delta surfaces.
    // `originNormal` is the surface normal at o when o lies on a surface (zero otherwise), for offsetting
    // the origin. Appends up to maxPoints gather points to *out, each with its path weight as strength: the
    // first non-delta hit, plus, where that surface also has delta lobes (e.g. a smooth coat), the hits the
    // sampled delta lobe leads to (an unbiased one-sample estimate of the delta part). Their responses are made
    // in out->arena. Returns the radiance of emitters the path sees directly (area lights, environment), times
    // the path weight.
    virtual RGB findGatherPoints(Point3 o, Vec3 d, Normal3 originNormal, float time, uint64_t pathSeed,
                                 int maxPoints, GatherBuffer* out) const = 0;
    // Directional albedo of sp's surface for light arriving from sp.wo: the reflectance an indirect VPL left
    // there carries (exact for Lambertian surfaces).
    virtual RGB albedo(const ShadingPoint& sp) const = 0;
    // Samples the BSDF at sp for continuing a light path: new direction and weight f |cos| / pdf, using
    // Importance transport. nullopt when the path ends.
    virtual std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint& sp, float uc,
                                                              Point2 u) const = 0;

    // --- Visibility: transmittance, per channel in [0, 1] (0 or 1 where there are no media) ---
    // Of the segment from sp to point q (ending short of q by a relative epsilon).
    virtual RGB transmittance(const ShadingPoint& sp, const Point3& q) const = 0;
    // Of the ray from sp toward direction w, to infinity.
    virtual RGB transmittanceToward(const ShadingPoint& sp, const Vec3& w) const = 0;
    // The transmittance of n segments at once, out[k] for segments[k]: what transmittance() and
    // transmittanceToward() give, for callers with many coherent rays (mrcs's columns: one light against
    // neighbouring points), which a host may trace as packets or streams. The default asks one by one.
    virtual void transmittances(const ShadowSegment* segments, size_t n, RGB* out) const {
        for (size_t k = 0; k < n; ++k) {
            const ShadowSegment& s = segments[k];
            out[k] = s.toward ? transmittanceToward(*s.sp, s.w) : transmittance(*s.sp, s.q);
        }
    }
    // transmittance(sp, q), and when the segment is blocked by an opaque triangle, that triangle and the origin
    // of the ray it blocked (true in *found): lightcuts then tests whole clusters against it
    // (bounds/visibility_bounds.h), optionally with the disc of the triangle's mesh around it (blocker->patch,
    // whose positions must stay valid while the host lives). The host must start every shadow ray from sp
    // toward points on the same side of sp's geometric tangent plane (the sign of dot(q - sp.p, sp.ng)) at that
    // same origin, as an offset that depends only on that sign does. A triangle inside a medium still blocks; a
    // medium itself never does (its transmittance is > 0). A host that cannot tell keeps this default, which
    // reports no triangle; the bundled one reports them in static scenes without alpha masks or media.
    virtual RGB transmittanceOrBlocker(const ShadingPoint& sp, const Point3& q, OccluderTriangle* blocker,
                                       bool* found) const {
        *found = false;
        (void)blocker;
        return transmittance(sp, q);
    }
    // transmittanceToward(sp, w) with the blocking triangle reported in the same way (the side: the sign of
    // dot(w, sp.ng)), for directional lights.
    virtual RGB transmittanceTowardOrBlocker(const ShadingPoint& sp, const Vec3& w, OccluderTriangle* blocker,
                                             bool* found) const {
        *found = false;
        (void)blocker;
        return transmittanceToward(sp, w);
    }
};

}  // namespace lc
