// Conservative visibility of a whole cluster (an extension of Lightcuts, whose bounds take V^u = 1): when a
// shadow ray from the shading point p is blocked by an opaque triangle, every light in a box is blocked too if
// the box lies beyond the triangle's plane and inside the three planes through p and the triangle's edges. The
// box is convex and so is that region (the triangle's shadow volume from p), so testing the 8 corners
// suffices. Then the cluster's V is 0: its bound is 0 and it leaves the cut without further rays, exactly as
// the brute-force sum over its lights would find (each of their rays crosses the triangle). Directional
// lights' rays go to infinity: a cone of their directions is hidden when it lies inside the three edge planes.
//
// Pure function in double precision with margins, so a "blocked" answer holds for the float rays of the host:
// - every crossing lies at least kAngularMargin (radians) inside the triangle's edges, as seen from p;
// - every crossing lies before 1 - kEndMargin of its segment (shadow rays end short of the light by 1e-4 of
//   the segment), and p lies off the triangle's plane by a relative kPlaneMargin.
#pragma once

#include <array>
#include <optional>

#include "host/core/vecmath.h"

namespace lc {

// An opaque triangle that blocked a shadow ray, and where that ray started: hosts offset a shadow ray's origin
// from the shading point (the bundled one by 1e-4 of its largest coordinate), so the shadow volume that holds
// for the host's rays has its apex there, not at the shading point.
struct OccluderTriangle {
    std::array<Point3, 3> v;
    Point3 rayOrigin{};
};

constexpr double kAngularMargin = 1e-5;
constexpr double kEndMargin = 2e-4;
constexpr double kPlaneMargin = 1e-5;
// Widening (radians) of a cluster's cone of directions: covers the float rounding of the tree's cone and of
// the rays' unit directions, both of order 1e-7.
constexpr double kDirectionMargin = 1e-5;

// The region an opaque triangle hides from a point p (a ray's origin), set up once per (p, triangle) so that
// the cut can test many boxes against it: 8 corners times 4 dot products each, no square roots.
class ShadowVolume {
  public:
    // nullopt when the triangle is degenerate or not finite, or p lies (nearly) on its plane.
    static std::optional<ShadowVolume> make(const Point3& p, const OccluderTriangle& tri);
    // True only when every segment from p to a point of `box` crosses the interior of the triangle.
    bool blocksBox(const Bounds3& box) const;
    // True only when every ray from p along a direction within `cone` (toward the lights: the shadow rays of
    // directional lights, which go to infinity) crosses the interior of the triangle. The rays are infinite,
    // so only the three edge planes matter: the cone, widened by kDirectionMargin, must lie inside each of
    // them by kAngularMargin. A cone of half-angle >= 90 degrees never fits.
    bool blocksDirections(const Vec3& axis, float cosHalfAngle) const;

  private:
    double p_[3];
    double n_[3];     // unit plane normal, p on its negative side
    double sp_;       // distance from p to the plane
    double e_[3][3];  // unit normals of the planes through p and each edge, pointing into the volume
};

// Whether every point of `box` lies on the side `side` (a unit normal) of the plane through p, by a margin
// that covers the float sign test of dot(y - p, side) with which a host picks a shadow ray's origin (and this
// test's own rounding): a shadow volume from that origin applies to the box only then.
bool boxOnSide(const Bounds3& box, const Point3& p, const Vec3& side);
// The same for a cone of unit directions (unit axis, cosine of its half-angle): dot(w, side) > 1e-4 for every
// direction w of the cone.
bool coneOnSide(const Vec3& axis, float cosHalf, const Vec3& side);

inline bool triangleBlocksDirections(const Point3& p, const OccluderTriangle& tri, const Vec3& axis,
                                     float cosHalfAngle) {
    std::optional<ShadowVolume> v = ShadowVolume::make(p, tri);
    return v && v->blocksDirections(axis, cosHalfAngle);
}

inline bool triangleBlocksBox(const Point3& p, const OccluderTriangle& tri, const Bounds3& box) {
    std::optional<ShadowVolume> v = ShadowVolume::make(p, tri);
    return v && v->blocksBox(box);
}

}  // namespace lc
