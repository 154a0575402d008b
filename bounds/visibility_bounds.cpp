#include "bounds/visibility_bounds.h"

#include <algorithm>
#include <cmath>

#include "bounds/direction_math.h"

namespace lc {

using bdetail::V3d;

namespace {
V3d sub(const Point3& a, const Point3& b) { return V3d(a) - V3d(b); }
}  // namespace

std::optional<ShadowVolume> ShadowVolume::make(const Point3& p, const OccluderTriangle& tri) {
    V3d a = sub(tri.v[0], p), b = sub(tri.v[1], p), c = sub(tri.v[2], p);  // vertices seen from p
    V3d n = cross(sub(tri.v[1], tri.v[0]), sub(tri.v[2], tri.v[0]));
    double nLen = length(n);
    if (!(nLen > 0) || !std::isfinite(nLen)) return std::nullopt;  // degenerate or not finite
    // Signed distance of p to the plane; orient n so that p is on its negative side.
    double sp = -dot(n, a) / nLen;
    double reach = std::max({length(a), length(b), length(c)});
    if (!(std::abs(sp) > kPlaneMargin * reach)) return std::nullopt;  // p (nearly) on the plane
    double sign = sp > 0 ? -1.0 : 1.0;
    ShadowVolume v;
    v.p_[0] = p.x, v.p_[1] = p.y, v.p_[2] = p.z;
    v.n_[0] = sign * n.x / nLen, v.n_[1] = sign * n.y / nLen, v.n_[2] = sign * n.z / nLen;
    v.sp_ = std::abs(sp);
    // Edge planes through p: with the triangle's orientation as seen from p, the interior is on the positive
    // side of all three.
    V3d e[3] = {cross(a, b), cross(b, c), cross(c, a)};
    double orient = dot(e[0], c) > 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) {
        double len = length(e[k]);
        if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
        v.e_[k][0] = orient * e[k].x / len, v.e_[k][1] = orient * e[k].y / len, v.e_[k][2] = orient * e[k].z / len;
    }
    return v;
}

bool ShadowVolume::blocksBox(const Bounds3& box) const {
    if (box.pMin.x > box.pMax.x || box.pMin.y > box.pMax.y || box.pMin.z > box.pMax.z) return false;
    const double lo[3] = {box.pMin.x - p_[0], box.pMin.y - p_[1], box.pMin.z - p_[2]};
    const double hi[3] = {box.pMax.x - p_[0], box.pMax.y - p_[1], box.pMax.z - p_[2]};
    constexpr double kAngular2 = kAngularMargin * kAngularMargin;
    for (int i = 0; i < 8; ++i) {
        double x[3] = {(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]};
        // Beyond the plane by sx, with the crossing at sp / (sp + sx) <= 1 - kEndMargin.
        double sx = n_[0] * x[0] + n_[1] * x[1] + n_[2] * x[2] - sp_;
        if (!(sx > 0) || !(kEndMargin * sp_ <= (1 - kEndMargin) * sx)) return false;
        // Inside each edge plane by at least kAngularMargin radians: d > margin |x| (unit normals).
        double x2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        for (int k = 0; k < 3; ++k) {
            double d = e_[k][0] * x[0] + e_[k][1] * x[1] + e_[k][2] * x[2];
            if (!(d > 0) || !(d * d > kAngular2 * x2)) return false;
        }
    }
    return true;
}

bool ShadowVolume::blocksDirections(const Vec3& axis, float cosHalfAngle) const {
    V3d u(axis);
    double len = length(u);
    if (!(len > 0) || !std::isfinite(len) || !(cosHalfAngle > 0)) return false;
    u = (1 / len) * u;
    // cos and sin of the half-angle plus the margin, by the angle-sum formulas (no trigonometric calls).
    double c = std::min(1.0, double(cosHalfAngle)), s = std::sqrt(1 - c * c);
    static const double cm = std::cos(kDirectionMargin), sm = std::sin(kDirectionMargin);
    double ct = c * cm - s * sm, st = s * cm + c * sm;
    // The smallest m . w over the unit directions w of the cone is cos(angle(m, u) + theta); when that sum
    // exceeds 90 degrees the expression below is <= 0, so the test fails as it should.
    auto insidePlane = [&](const double* m, double margin) {
        double d = m[0] * u.x + m[1] * u.y + m[2] * u.z;
        return d * ct - std::sqrt(std::max(0.0, 1 - d * d)) * st > margin;
    };
    // Toward the plane (implied by the edge planes for p off the plane; checked for safety), then the edges.
    if (!insidePlane(n_, 0)) return false;
    for (const double* e : e_)
        if (!insidePlane(e, kAngularMargin)) return false;
    return true;
}

namespace {
float maxAbs(const Point3& a) { return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}); }
}  // namespace

bool boxOnSide(const Bounds3& box, const Point3& p, const Vec3& side) {
    if (box.empty()) return false;
    Vec3 c = box.center() - p, h = 0.5f * box.diagonal();
    float minDot = dot(c, side) - (std::abs(h.x * side.x) + std::abs(h.y * side.y) + std::abs(h.z * side.z));
    float margin = 1e-4f * (length(c) + length(h)) + 1e-6f * (maxAbs(p) + maxAbs(box.pMin) + maxAbs(box.pMax));
    return minDot > margin;
}

bool coneOnSide(const Vec3& axis, float cosHalf, const Vec3& side) {
    if (!(cosHalf > 0)) return false;
    float d = dot(axis, side), s = std::sqrt(std::max(0.f, 1 - cosHalf * cosHalf));
    return d * cosHalf - std::sqrt(std::max(0.f, 1 - d * d)) * s > 1e-4f;
}

}  // namespace lc
