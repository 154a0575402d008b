// Small vector math for the host renderer: float 3-vectors, 2-vectors, boxes and orthonormal frames.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lc {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInv2Pi = 0.15915494309189533577f;
constexpr float kInv4Pi = 0.07957747154594766788f;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

inline float clampf(float v, float lo, float hi) { return std::min(std::max(v, lo), hi); }
inline float lerpf(float t, float a, float b) { return (1 - t) * a + t * b; }
inline float sqr(float v) { return v * v; }
inline float safeSqrt(float v) { return std::sqrt(std::max(0.f, v)); }
inline float safeAcos(float v) { return std::acos(clampf(v, -1.f, 1.f)); }
inline float safeAsin(float v) { return std::asin(clampf(v, -1.f, 1.f)); }
inline float radians(float deg) { return deg * (kPi / 180.f); }
inline float degrees(float rad) { return rad * (180.f / kPi); }

struct Vec3 {
    float x = 0, y = 0, z = 0;
    constexpr Vec3() = default;
    constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Vec3(float v) : x(v), y(v), z(v) {}
    float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    Vec3 operator-() const { return {-x, -y, -z}; }
    Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
    Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
    Vec3& operator/=(float s) { return *this *= 1.f / s; }
    bool operator==(const Vec3& o) const { return x == o.x && y == o.y && z == o.z; }
    bool operator!=(const Vec3& o) const { return !(*this == o); }
};
// Points, vectors and normals share one type; names in interfaces say which is meant.
using Point3 = Vec3;
using Normal3 = Vec3;

inline Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
inline Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
inline Vec3 operator*(Vec3 a, float s) { return a *= s; }
inline Vec3 operator*(float s, Vec3 a) { return a *= s; }
inline Vec3 operator/(Vec3 a, float s) { return a /= s; }
inline Vec3 mul(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline float dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float absDot(const Vec3& a, const Vec3& b) { return std::abs(dot(a, b)); }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    // Double precision avoids catastrophic cancellation for nearly parallel inputs (as pbrt-v4 does).
    double ax = a.x, ay = a.y, az = a.z, bx = b.x, by = b.y, bz = b.z;
    return {float(ay * bz - az * by), float(az * bx - ax * bz), float(ax * by - ay * bx)};
}
inline float lengthSquared(const Vec3& v) { return dot(v, v); }
inline float length(const Vec3& v) { return std::sqrt(dot(v, v)); }
inline Vec3 normalize(const Vec3& v) {
    float l = length(v);
    return l > 0 ? v / l : Vec3(0, 0, 0);
}
inline float distance(const Point3& a, const Point3& b) { return length(a - b); }
inline float distanceSquared(const Point3& a, const Point3& b) { return lengthSquared(a - b); }
inline Vec3 vmin(const Vec3& a, const Vec3& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3 vmax(const Vec3& a, const Vec3& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
inline Vec3 vabs(const Vec3& a) { return {std::abs(a.x), std::abs(a.y), std::abs(a.z)}; }
inline float maxComponent(const Vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
inline int maxDimension(const Vec3& v) { return (v.x > v.y) ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2); }
inline bool isFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
// Flip n to lie in the hemisphere of v.
inline Vec3 faceForward(const Vec3& n, const Vec3& v) { return dot(n, v) < 0.f ? -n : n; }
inline Vec3 reflect(const Vec3& wo, const Vec3& n) { return -wo + 2 * dot(wo, n) * n; }

struct Point2 {
    float x = 0, y = 0;
    constexpr Point2() = default;
    constexpr Point2(float x_, float y_) : x(x_), y(y_) {}
    float operator[](int i) const { return i == 0 ? x : y; }
    float& operator[](int i) { return i == 0 ? x : y; }
};
inline Point2 operator+(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
inline Point2 operator-(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
inline Point2 operator*(float s, Point2 a) { return {s * a.x, s * a.y}; }
using Vec2 = Point2;

// Axis-aligned box; an empty box has min > max.
struct Bounds3 {
    Point3 pMin{kInfinity, kInfinity, kInfinity};
    Point3 pMax{-kInfinity, -kInfinity, -kInfinity};
    Bounds3() = default;
    explicit Bounds3(const Point3& p) : pMin(p), pMax(p) {}
    Bounds3(const Point3& a, const Point3& b) : pMin(vmin(a, b)), pMax(vmax(a, b)) {}
    bool empty() const { return pMin.x > pMax.x || pMin.y > pMax.y || pMin.z > pMax.z; }
    Vec3 diagonal() const { return empty() ? Vec3(0.f) : pMax - pMin; }
    Point3 center() const { return 0.5f * (pMin + pMax); }
    void expand(const Point3& p) { pMin = vmin(pMin, p); pMax = vmax(pMax, p); }
    void expand(const Bounds3& b) { pMin = vmin(pMin, b.pMin); pMax = vmax(pMax, b.pMax); }
    bool inside(const Point3& p) const {
        return p.x >= pMin.x && p.x <= pMax.x && p.y >= pMin.y && p.y <= pMax.y && p.z >= pMin.z && p.z <= pMax.z;
    }
    Point3 corner(int i) const {
        return {(i & 1) ? pMax.x : pMin.x, (i & 2) ? pMax.y : pMin.y, (i & 4) ? pMax.z : pMin.z};
    }
};
inline Bounds3 unionBounds(Bounds3 a, const Bounds3& b) { a.expand(b); return a; }

// Builds an orthonormal basis around a unit vector (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
inline void coordinateSystem(const Vec3& v1, Vec3* v2, Vec3* v3) {
    float sign = std::copysign(1.f, v1.z);
    float a = -1.f / (sign + v1.z);
    float b = v1.x * v1.y * a;
    *v2 = Vec3(1 + sign * v1.x * v1.x * a, sign * b, -sign * v1.x);
    *v3 = Vec3(b, sign + v1.y * v1.y * a, -v1.y);
}

// Orthonormal frame; local z is the frame's normal.
struct Frame {
    Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
    Frame() = default;
    Frame(const Vec3& x_, const Vec3& y_, const Vec3& z_) : x(x_), y(y_), z(z_) {}
    static Frame fromZ(const Vec3& n) {
        Frame f;
        f.z = n;
        coordinateSystem(n, &f.x, &f.y);
        return f;
    }
    // Shading frame from a normal and a tangent hint (Gram-Schmidt); falls back to fromZ if degenerate.
    static Frame fromNormalTangent(const Vec3& n, const Vec3& tangent) {
        Vec3 t = tangent - n * dot(n, tangent);
        float l = length(t);
        if (!(l > 1e-6f)) return fromZ(n);
        t /= l;
        return Frame(t, cross(n, t), n);
    }
    Vec3 toLocal(const Vec3& v) const { return {dot(v, x), dot(v, y), dot(v, z)}; }
    Vec3 fromLocal(const Vec3& v) const { return x * v.x + y * v.y + z * v.z; }
};

// Spherical helpers in a local frame where z is up.
inline float cosTheta(const Vec3& w) { return w.z; }
inline float absCosTheta(const Vec3& w) { return std::abs(w.z); }
inline float cos2Theta(const Vec3& w) { return w.z * w.z; }
inline float sin2Theta(const Vec3& w) { return std::max(0.f, 1.f - cos2Theta(w)); }
inline float sinTheta(const Vec3& w) { return std::sqrt(sin2Theta(w)); }
inline float tanTheta(const Vec3& w) { return sinTheta(w) / cosTheta(w); }
inline float tan2Theta(const Vec3& w) { return sin2Theta(w) / cos2Theta(w); }
inline float cosPhi(const Vec3& w) {
    float s = sinTheta(w);
    return s == 0 ? 1.f : clampf(w.x / s, -1, 1);
}
inline float sinPhi(const Vec3& w) {
    float s = sinTheta(w);
    return s == 0 ? 0.f : clampf(w.y / s, -1, 1);
}
inline bool sameHemisphere(const Vec3& a, const Vec3& b) { return a.z * b.z > 0; }
inline Vec3 sphericalDirection(float sinT, float cosT, float phi) {
    return {clampf(sinT, -1, 1) * std::cos(phi), clampf(sinT, -1, 1) * std::sin(phi), clampf(cosT, -1, 1)};
}

}  // namespace lc
