// Rays and surface hits shared by shapes, materials, lights and integrators.
#pragma once

#include "base/vecmath.h"

namespace lc {

class Material;
class Light;
class Medium;

struct Ray {
    Point3 o;
    Vec3 d;
    float time = 0;
    const Medium* medium = nullptr;  // the medium the ray starts in (nullptr: vacuum)
    Point3 at(float t) const { return o + d * t; }
};

struct MediumInterface {
    const Medium* inside = nullptr;
    const Medium* outside = nullptr;
    bool isTransition() const { return inside != outside; }
};

// The smallest coordinate scale the ray offset assumes: 1, or the scene's extent in render space when that is
// smaller. renderScene sets it from Scene::rayOffsetFloor before each render (written only between renders):
// float hit points carry errors relative to the vertices' magnitudes, which are at most the extent, so a scene
// of size 1e-6 gets offsets of its own size instead of an absolute 1e-4 (found by the stress suite).
inline float& rayOffsetFloor() {
    static float floor = 1;
    return floor;
}

// Offsets a ray origin along the geometric normal to escape self-intersection; the offset scales with |p|
// (a relative epsilon; render space is centred on the camera, so scenes far from the origin keep small
// coordinates) with the floor above.
inline Point3 offsetRayOrigin(const Point3& p, const Normal3& ng, const Vec3& w) {
    float scaleP = std::max(maxComponent(vabs(p)), rayOffsetFloor());
    float eps = 1e-4f * scaleP;
    Vec3 off = ng * eps;
    return dot(w, ng) < 0 ? p - off : p + off;
}

struct SurfaceInteraction {
    Point3 p;
    Normal3 ng;  // geometric normal, unit; oriented by the shape's winding, ReverseOrientation and handedness
    Normal3 ns;  // shading normal, unit, in the same hemisphere as ng
    Vec3 dpdu, dpdv;
    Point2 uv;
    Vec3 wo;  // unit vector toward where the ray came from
    float time = 0;
    float tHit = 0;
    const Material* material = nullptr;       // nullptr: interface surface between media
    const Light* areaLight = nullptr;         // emitter at this primitive, if any
    MediumInterface mediumInterface;          // valid when hasMediumInterface
    bool hasMediumInterface = false;
    const Medium* rayMedium = nullptr;        // the medium the incoming ray travelled through

    // Medium a ray leaving in direction w travels through.
    const Medium* mediumToward(const Vec3& w) const {
        if (!hasMediumInterface) return rayMedium;
        return dot(w, ng) > 0 ? mediumInterface.outside : mediumInterface.inside;
    }
    Ray spawnRay(const Vec3& d) const {
        Ray r;
        spawnRay(d, &r);
        return r;
    }
    // The same, written field by field into *r (a hot loop reusing its ray: copying a returned temporary into
    // it stalls on store forwarding).
    void spawnRay(const Vec3& d, Ray* r) const {
        r->o = offsetRayOrigin(p, ng, d);
        r->d = d;
        r->time = time;
        r->medium = mediumToward(d);
    }
    // Ray toward p2 whose d is p2 - o, so that t in (0, 1 - shadow epsilon) spans the segment.
    Ray spawnRayTo(const Point3& p2) const {
        Ray r;
        r.o = offsetRayOrigin(p, ng, p2 - p);
        r.d = p2 - r.o;
        r.time = time;
        r.medium = mediumToward(r.d);
        return r;
    }
};

}  // namespace lc
