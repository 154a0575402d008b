// Internal to lc_bounds: double-precision helpers shared by the geometric and material bounds. The public
// functions take float boxes and cones; inside they compute in double (float inputs are exact in double) and
// round the result outward to float, so rounding never makes a bound smaller than the exact value.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "bounds/geometric_bounds.h"

namespace lc {
namespace bdetail {

struct V3d {
    double x = 0, y = 0, z = 0;
    V3d() = default;
    V3d(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
    explicit V3d(const Vec3& v) : x(v.x), y(v.y), z(v.z) {}
    double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};
inline V3d operator+(const V3d& a, const V3d& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3d operator-(const V3d& a, const V3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3d operator-(const V3d& a) { return {-a.x, -a.y, -a.z}; }
inline V3d operator*(double s, const V3d& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const V3d& a, const V3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double length(const V3d& a) { return std::sqrt(dot(a, a)); }
inline V3d cross(const V3d& a, const V3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3d normalize(const V3d& a) {
    double l = length(a);
    return l > 0 ? (1 / l) * a : V3d();
}

// An axis-aligned box in double; empty when lo > hi on some axis.
struct Box3d {
    V3d lo, hi;
    Box3d() = default;
    Box3d(const V3d& l, const V3d& h) : lo(l), hi(h) {}
    explicit Box3d(const Bounds3& b) : lo(b.pMin), hi(b.pMax) {}
    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    bool containsOrigin() const {
        return lo.x <= 0 && hi.x >= 0 && lo.y <= 0 && hi.y >= 0 && lo.z <= 0 && hi.z >= 0;
    }
};

// Nearest float not below / not above x (one float step by bit increment; NaN passes through).
inline float stepFloat(float f, bool up) {
    if (f == 0) return up ? std::numeric_limits<float>::denorm_min() : -std::numeric_limits<float>::denorm_min();
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    u = ((f > 0) == up) ? u + 1 : u - 1;
    std::memcpy(&f, &u, sizeof f);
    return f;
}
inline float roundUp(double x) {
    float f = float(x);
    return double(f) < x ? stepFloat(f, true) : f;
}
inline float roundDown(double x) {
    float f = float(x);
    return double(f) > x ? stepFloat(f, false) : f;
}
inline double clampd(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// Exact max of dot(a, v) / |v| over the nonzero v of the box, for a unit axis a (signed, in [-1, 1]);
// 1 when the box holds the origin, -2 when it is empty.
double maxCosBox(const Box3d& b, const V3d& a);
// The same for the axis sign * e_k (closed form).
double maxCosBoxAxis(const Box3d& b, int k, double sign);
// The image M B of a box B under a linear map M (given by its rows), e.g. a world box in a shading frame's
// local coordinates M v: corners, edges and M^-1, for exact cosine maxima in the mapped coordinates.
struct MappedBox {
    bool empty = false, holdsOrigin = false;
    Box3d box;
    V3d corner[8];
    double l2[8];
    V3d edge[3];      // image of the box edge along world axis k
    double e2[3];     // |edge k|^2
    double q[3][4];   // corner . edge for the 4 edges along k (starting at the corners with bit k clear)
    V3d inv[3];       // rows of M^-1
    MappedBox() = default;
    MappedBox(const Box3d& b, const V3d& r0, const V3d& r1, const V3d& r2);
};
// Exact max of dot(a, u) / |u| over the nonzero u of M B (a unit): 1 if M B holds the origin or the ray along a
// meets it, else the best corner or edge critical point (the maximum of this quasi-concave function over a
// convex polytope lies on its 1-skeleton); -2 if empty.
double maxCosMapped(const MappedBox& m, const V3d& a);

// Exact max of dot(a, w) over unit w in the cone (a unit).
double maxCosCone(const V3d& coneAxisUnit, double cosHalfAngle, const V3d& a);

}  // namespace bdetail
}  // namespace lc
