// Square <-> sphere parametrizations of environment maps: Clarberg's equal-area octahedral mapping (pbrt-v4's
// format for "infinite" images, pbrt-v4 section 3.8.3) and the latitude-longitude mapping of pbrt-v3.
#pragma once

#include "base/vecmath.h"

namespace lc {

// Clarberg, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD" (JGT 2008): [0,1]^2 -> unit sphere. The
// inner diamond |u'|+|v'| <= 1 (u' = 2u-1, v' = 2v-1) covers z >= 0, the four corners z < 0. Area preserving:
// a region of the square with area a maps to solid angle 4 pi a.
Vec3 equalAreaSquareToSphere(Point2 p);
// Inverse of equalAreaSquareToSphere for a unit vector.
Point2 equalAreaSphereToSquare(const Vec3& d);
// Neighbour lookup across the square's border for an N x N equal-area image: the border folds onto itself
// mirrored about each edge's midpoint, so (-1, y) is (0, N-1-y) and so on. Maps (x, y) at most one pixel outside
// back inside.
void wrapEqualAreaPixel(int n, int* x, int* y);

// Latitude-longitude (pbrt-v3's InfiniteAreaLight convention): u = phi / 2pi with phi = atan2(y, x) in [0, 2pi),
// v = theta / pi with theta = acos(z); image row 0 (v = 0) looks along +z, the light frame's "up".
Vec3 latLongSquareToSphere(Point2 p);
Point2 latLongSphereToSquare(const Vec3& d);

}  // namespace lc
