// Upper bounds of the geometric term G of light clusters (Walter et al. 2005, "Lightcuts", section 4.1), for a
// single shading point or, through the Minkowski difference of two boxes, for a gather cluster
// (Walter et al. 2006, "Multidimensional Lightcuts"; the section number was not checked). Pure functions on
// boxes and cones; computed in double and rounded outward, so float rounding never makes a bound too small.
//
// The 1/d^2 singularity is clamped the same way in estimates and bounds: G uses 1 / max(d^2, minDist2).
#pragma once

#include "base/vecmath.h"

namespace lc {

// A cone of unit directions: every direction v with dot(v, axis) >= cosHalfAngle. cosHalfAngle <= -1 is the
// whole sphere. Functions here accept an axis that is unit up to float rounding (they renormalize).
struct DirectionCone {
    Vec3 axis{0, 0, 1};
    float cosHalfAngle = -1;
    static DirectionCone sphere() { return {}; }
};

// The clamped inverse square used by every estimate: 1 / max(d2, minDist2).
inline float clampedInverseSquare(float d2, float minDist2) { return 1.f / std::max(d2, minDist2); }

// Vectors from light positions y in lightBox to a shading point p: the box [p - max, p - min].
Bounds3 vectorsToPoint(const Bounds3& lightBox, const Point3& p);
// Vectors x - y for x in gatherBox, y in lightBox: the Minkowski sum gatherBox + (-lightBox).
Bounds3 vectorsBetween(const Bounds3& gatherBox, const Bounds3& lightBox);

// Smallest |v|^2 over v in the box (0 when the box contains the origin).
float minSquaredLength(const Bounds3& vectors);
// The exact maximum of dot(axis, v / |v|) over the nonzero v of the box (signed, in [-1, 1]; axis need not be
// unit): 1 when the box holds the origin or the ray along axis meets the box, else the best of the 8 corners
// and of one closed-form interior critical point per edge (the maximum of this quasi-concave function lies on
// an edge). Empty box: -1.
float maxCosine(const Bounds3& vectors, const Vec3& axis);
// Upper bound of max(0, dot(axis, v / |v|)) over v in the box: max(0, maxCosine). This is the tightest
// possible value and never above the Lightcuts 4.1 box trick (cosineBoundRotatedBox). 1 when the box holds 0.
float cosineBound(const Bounds3& vectors, const Vec3& axis);
// The Lightcuts 4.1 trick itself, kept for comparison: the box is bounded in a frame whose z is `axis`
// (bounding box of the 8 rotated corners), then z_max / sqrt(min x^2 + min y^2 + z_max^2), 0 if z_max <= 0.
float cosineBoundRotatedBox(const Bounds3& vectors, const Vec3& axis);
// Upper bound of max(0, cos(angle between v and any direction of `cone`)) for v in the box: with theta_min the
// smallest angle between the cone axis and the box's directions (exact, from maxCosine) and beta the
// half-angle, 1 if theta_min <= beta, else cos(theta_min - beta) clamped at 0. Exact for every beta, so a
// half-angle >= 90 degrees still gives a bound below 1 when the box lies far enough behind the cone.
float cosineBoundCone(const Bounds3& vectors, const DirectionCone& cone);

// Omni lights: G = 1/d^2. Bound over lights in the box seen from the vectors (light to shading point).
float omniBound(const Bounds3& vectors, float minDist2);
// Oriented (cosine-emitting) lights with normals in `normals`: G = max(0, cos phi) / d^2.
float orientedBound(const Bounds3& vectors, const DirectionCone& normals, float minDist2);
// Directional lights have G = 1: their direction set enters through the material bound.

// A cone containing the directions from p toward every point of lightBox, v / |v| for v = y - p
// (the whole sphere when p is inside or on the box).
DirectionCone directionsToBox(const Point3& p, const Bounds3& lightBox);
// A cone containing every direction of the vectors in the box (the whole sphere when it holds the origin):
// axis = direction of the box centre, cosHalfAngle = the exact minimum of cos(axis, v) over the box (from
// maxCosine with -axis). Never wider than the bounding-sphere cone sin(half-angle) = radius / distance, and
// valid for boxes whose bounding sphere holds the origin.
DirectionCone coneOfVectors(const Bounds3& vectors);
// A cone containing both cones (for merging normal cones when building light trees): the smallest one for
// two cones given by axis and half-angle (the union formula: half-angle (theta_a + theta_d + theta_b) / 2),
// one of the inputs when it contains the other, the whole sphere when the union needs a half-angle >= 180.
DirectionCone mergeCones(const DirectionCone& a, const DirectionCone& b);

// The box of the vectors of `vectors` expressed in `frame` (frame.toLocal): the bounding box of the rotated box,
// rounded outward. Use it to hand materialBoundBox a box in the shading frame.
Bounds3 boxToFrame(const Bounds3& vectors, const Frame& frame);

}  // namespace lc
