// Shapes: geometry in render (world) space, attached to Embree, with area sampling for emitters and VPLs.
#pragma once

#include <embree3/rtcore.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/core/interaction.h"
#include "host/core/transform.h"
#include "host/parser/params.h"

namespace lc {

struct ShapeSample {
    Point3 p;
    Normal3 n;     // oriented surface normal at p (the side that emits for one-sided area lights)
    Point2 uv;
    float pdf = 0; // area measure for sampleArea, solid angle for sampleFrom
    Vec3 wi;       // sampleFrom: unit direction from the reference point to p, or zero if not computed
};

// A shape is a set of primitives (triangles, patches, or one quadric) sharing material, emission and media.
class Shape {
  public:
    virtual ~Shape() = default;
    virtual size_t primitiveCount() const = 0;
    virtual Bounds3 bounds() const = 0;
    virtual float area(size_t prim) const = 0;
    // Uniform by area on one primitive; pdf is 1 / area(prim).
    virtual ShapeSample sampleArea(size_t prim, Point2 u) const = 0;
    // Sample seen from `ref` (solid-angle pdf); the default converts area sampling. nullopt if degenerate.
    virtual std::optional<ShapeSample> sampleFrom(size_t prim, const Point3& ref, Point2 u) const;
    // Solid-angle pdf of sampleFrom for the direction that hits this primitive at `pHit` with normal `nHit`.
    virtual float pdfFrom(size_t prim, const Point3& ref, const Point3& pHit, const Normal3& nHit) const;
    // Area density of sampleArea at the point p of the primitive: 1 / area(prim) except for shapes whose
    // render-space area element varies (a non-uniformly scaled sphere).
    virtual float pdfArea(size_t prim, const Point3& p) const;

    // Adds this shape's geometry to an Embree scene and returns its geometry ID (motion blur is done by
    // SceneGeometry with animated instances, so shapes are static).
    virtual unsigned attach(RTCDevice device, RTCScene scene) const = 0;
    // Completes a hit from Embree's primitive ID and barycentrics (u, v), and the geometric normal Embree gives.
    // Fills p, ng, ns, dpdu, dpdv, uv (ng, ns oriented per the shape's orientation). The caller sets the rest.
    virtual void computeInteraction(unsigned primID, float u, float v, const Ray& ray, float tHit,
                                    SurfaceInteraction* si) const = 0;
    virtual std::string toString() const = 0;

    // The default sampleFrom's conversion of an area sample seen from ref to solid angle (sets wi, scales pdf by
    // d^2 / |cos| at the sampled point); false if degenerate. Shared with the shapes that avoid the virtual
    // calls of the default, and with the path tracer's fast path, which samples its table's triangles.
    static bool toSolidAngle(const Point3& ref, ShapeSample* ss) {
        Vec3 wi = ss->p - ref;
        float d2 = lengthSquared(wi);
        if (!(d2 > 0)) return false;
        wi /= std::sqrt(d2);
        // dA = d^2 / |cos| dOmega, with the cosine at the sampled point (pbrt-v4 section 6.1.4).
        float cosTheta = absDot(ss->n, wi);
        if (!(cosTheta > 0)) return false;
        ss->pdf *= d2 / cosTheta;
        if (!std::isfinite(ss->pdf)) return false;
        ss->wi = wi;
        return true;
    }

  protected:
    // The default pdfFrom, given the area density at pHit.
    static float solidAnglePdf(float pdfArea, const Point3& ref, const Point3& pHit, const Normal3& nHit);
};

struct ShapeCreateContext {
    Transform renderFromObject;
    bool reverseOrientation = false;
    std::string baseDir;   // folder of the scene file, for plymesh "filename"
    FileLoc loc;           // the Shape directive
};

// Shape "name" ...: trianglemesh, plymesh, sphere, disk, bilinearmesh, loopsubdiv (and their parameters as in
// pbrt-v4). Bad input (missing P, out-of-range indices, NaN coordinates, truncated PLY) is a SceneError at the
// directive or parameter. Degenerate (zero-area) triangles are dropped with one warning.
std::vector<std::shared_ptr<Shape>> createShapes(const std::string& name, const ParameterDictionary& params,
                                                 const ShapeCreateContext& ctx);

}  // namespace lc
