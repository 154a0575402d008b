#include "bounds/visibility_bounds.h"

#include <cmath>

namespace lc {

namespace {
struct D3 {
    double x, y, z;
};
D3 sub(const Point3& a, const Point3& b) { return {double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z}; }
D3 cross(const D3& a, const D3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double length(const D3& a) { return std::sqrt(dot(a, a)); }
}  // namespace

bool triangleBlocksBox(const Point3& p, const OccluderTriangle& tri, const Bounds3& box) {
    if (box.pMin.x > box.pMax.x || box.pMin.y > box.pMax.y || box.pMin.z > box.pMax.z) return false;
    D3 a = sub(tri.v[0], p), b = sub(tri.v[1], p), c = sub(tri.v[2], p);  // vertices seen from p
    D3 n = cross(sub(tri.v[1], tri.v[0]), sub(tri.v[2], tri.v[0]));
    double nLen = length(n);
    if (!(nLen > 0) || !std::isfinite(nLen)) return false;  // degenerate triangle
    // Signed distance of p to the plane; orient n so that p is on its negative side.
    double sp = -dot(n, a) / nLen;
    double reach = std::max({length(a), length(b), length(c)});
    if (!(std::abs(sp) > kPlaneMargin * reach)) return false;  // p (nearly) on the plane
    if (sp > 0) n = {-n.x, -n.y, -n.z};
    sp = std::abs(sp);
    // Edge planes through p: normals pointing into the triangle's wedge.
    D3 e[3] = {cross(a, b), cross(b, c), cross(c, a)};
    double orient = dot(e[0], c) > 0 ? 1.0 : -1.0;
    double eLen[3];
    for (int k = 0; k < 3; ++k) {
        e[k] = {orient * e[k].x, orient * e[k].y, orient * e[k].z};
        eLen[k] = length(e[k]);
        if (!(eLen[k] > 0)) return false;
    }
    for (int i = 0; i < 8; ++i) {
        Point3 corner((i & 1) ? box.pMax.x : box.pMin.x, (i & 2) ? box.pMax.y : box.pMin.y,
                      (i & 4) ? box.pMax.z : box.pMin.z);
        D3 x = sub(corner, p);
        double xLen = length(x);
        if (!(xLen > 0)) return false;
        // Beyond the plane: distance past it sx, with the crossing at sp / (sp + sx) <= 1 - kEndMargin.
        double sx = dot(n, x) / nLen - sp;
        if (!(sx > 0) || !(kEndMargin * sp <= (1 - kEndMargin) * sx)) return false;
        for (int k = 0; k < 3; ++k)
            if (!(dot(e[k], x) > kAngularMargin * eLen[k] * xLen)) return false;
    }
    return true;
}

}  // namespace lc
