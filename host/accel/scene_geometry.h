// All of a scene's geometry on Embree: world-space shapes, object instances and animated (motion-blurred)
// instances, with per-primitive material, emission and media. Thread-safe for queries after commit().
#pragma once

#include <embree3/rtcore.h>

#include <memory>
#include <string>
#include <vector>

#include "host/shapes/shape.h"
#include "host/textures/texture.h"

namespace lc {

struct PrimitiveAttributes {
    const Material* material = nullptr;        // nullptr: interface (no scattering)
    std::vector<const Light*> areaLights;      // empty, or one per primitive of the shape
    MediumInterface mediumInterface;
    bool hasMediumInterface = false;           // false: the shape does not change the medium
    std::shared_ptr<const FloatTexture> alpha;  // cutout mask ("alpha"); null: solid everywhere
};

// Transform over the shutter interval: start at time0, end at time1 (equal transforms: static).
struct AnimatedTransform {
    Transform start, end;
    float time0 = 0, time1 = 1;
    bool isAnimated() const { return start != end; }
};

class SceneGeometry {
  public:
    SceneGeometry();   // creates the Embree device, with an error callback that records the message
    ~SceneGeometry();
    SceneGeometry(const SceneGeometry&) = delete;
    SceneGeometry& operator=(const SceneGeometry&) = delete;

    // A shape already in render space.
    void addShape(std::shared_ptr<Shape> shape, PrimitiveAttributes attrs);
    // A shape given in object space, moving with `renderFromObject` over the shutter (Embree motion blur).
    void addAnimatedShape(std::shared_ptr<Shape> shape, PrimitiveAttributes attrs,
                          const AnimatedTransform& renderFromObject);
    // Object instancing: shapes of an object are given in the object's space (ObjectBegin's CTM applied).
    int createObject(const std::string& name);
    void addShapeToObject(int object, std::shared_ptr<Shape> shape, PrimitiveAttributes attrs);
    void addObjectInstance(int object, const AnimatedTransform& renderFromInstance);

    // Builds the BVHs. Throws std::runtime_error with Embree's message on failure.
    void commit();

    // Closest hit with t in (0, tMax); fills every field of *si, including material, areaLight, media and
    // rayMedium (= ray.medium). Interaction fields are in render space at ray.time. Hits in the holes of an
    // alpha-masked shape (alphaMasked with a hash of the ray and the hit) are passed through.
    bool intersect(const Ray& ray, float tMax, SurfaceInteraction* si) const;
    // Any hit with t in (0, tMax), ignoring nothing but alpha holes (interface surfaces included: callers skip
    // them). Scenes with alpha-masked shapes answer it with intersect(), the others with Embree's any-hit query.
    bool occluded(const Ray& ray, float tMax) const;
    // occluded() for n rays at once, (*hit)[k] for rays[k] up to tMax[k]: for many coherent rays, such as the
    // shadow rays of one light toward neighbouring points (mrcs's columns). How they are traced: one by one,
    // as Embree packets of 8 or 16 (16 where the CPU has it, else 8), or as an Embree ray stream flagged
    // coherent; bench/shadow_queries.cpp measures them against each other. Scenes with alpha masks trace them
    // one by one.
    enum class RayBatch { Single, Packet8, Packet16, Stream };
    void occludedMany(const Ray* rays, const float* tMax, size_t n, bool* hit,
                      RayBatch how = RayBatch::Stream) const;
    Bounds3 bounds() const;
    size_t primitiveCount() const;

    // For integrators with a faster path for simple scenes (no instances, no motion, no alpha): the closest hit
    // as Embree reports it, with no interaction built. Not for scenes with alpha masks, whose holes it ignores.
    struct PrimitiveHit {
        unsigned geomID, primID;
        float u, v;  // Embree's barycentrics
        float tHit;
    };
    bool intersectPrimitive(const Ray& ray, float tMax, PrimitiveHit* hit) const;
    // The top-level shape and attributes of Embree geometry geomID (shape null for unused IDs and instances).
    struct TopLevelShape {
        const Shape* shape = nullptr;
        const PrimitiveAttributes* attrs = nullptr;
    };
    std::vector<TopLevelShape> topLevelShapes() const;
    bool hasInstances() const;  // object instances or animated shapes (which are instances too)
    bool hasMotion() const;     // animated shapes or instances: something moves over the shutter
    bool hasAlpha() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace lc
