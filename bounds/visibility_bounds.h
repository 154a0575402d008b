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
#include <cstdint>
#include <optional>

#include "base/vecmath.h"

namespace lc {

// A disc of triangles of the blocker's mesh around it (a few rings of neighbours), for clusters that no single
// triangle hides (PatchShadow): its boundary loop, in order, as indices into the host's vertex positions (not
// copied), and a sphere that holds every vertex of the patch. loopSize 0: no patch.
struct OccluderPatch {
    const Point3* positions = nullptr;
    const uint32_t* loop = nullptr;
    int loopSize = 0;
    Point3 center{};
    float radius = 0;
};

// The longest boundary loop a patch may have.
constexpr int kMaxPatchLoop = 24;

// An opaque triangle that blocked a shadow ray, and where that ray started: hosts offset a shadow ray's origin
// from the shading point (the bundled one by 1e-4 of its largest coordinate), so the shadow volume that holds
// for the host's rays has its apex there, not at the shading point.
struct OccluderTriangle {
    std::array<Point3, 3> v;
    Point3 rayOrigin{};
    OccluderPatch patch{};  // the disc around it, when the host has one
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

// The region a disc of triangles (OccluderPatch) hides from a point p (a ray's origin): the extension of the
// triangle's shadow volume to a patch of its mesh, for clusters whose shadow rays cross several triangles.
// - Coverage: seen from p, the patch covers every direction around which its boundary loop winds a non-zero
//   number of times (a continuous map of a disc covers every point its boundary winds around). This holds
//   however the patch folds, as long as every point of it lies in front of p.
// - The test works in the gnomonic projection from p onto the plane at unit depth along d (from p toward the
//   patch's sphere). The box's 8 corners project into a circle (the projection of the box is the hull of its
//   corners' projections). The circle must keep clear of every projected loop edge by kAngularMargin (scaled
//   to the plane) and be wound around by the loop.
// - Depth: every corner must lie beyond the patch's sphere along d, with the crossing before 1 - kEndMargin of
//   its segment. Each ray from p into the box then crosses the patch before it reaches the box.
// - Crossings can fall on the patch's interior edges, shared by two triangles. A host whose ray-triangle test
//   is not watertight can let a ray slip between them (the brute-force sum would then see that light through a
//   crack); the bundled Embree host can, in principle, on a set of rays of measure zero.
class PatchShadow {
  public:
    // nullopt when the patch is missing, too short or too long, not finite, has a loop vertex outside its
    // sphere, or when the sphere's near side is not in front of p by more than 1e-3 of the sphere's distance
    // (the projection needs every patch point well in front of p).
    static std::optional<PatchShadow> make(const Point3& p, const OccluderPatch& patch);
    // True only when every segment from p to a point of `box` crosses the patch.
    bool blocksBox(const Bounds3& box) const;

  private:
    double p_[3], d_[3], u_[3], w_[3];  // origin, projection axis, and the plane's frame
    double maxDepth_ = 0;               // the deepest a patch point can lie along d
    double loopQ2_ = 0;                 // the largest squared projected distance of a loop vertex from the axis
    int n_ = 0;
    double qx_[kMaxPatchLoop], qy_[kMaxPatchLoop];  // the projected loop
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
