// Small helpers shared by the light implementations (not part of the public light API).
#pragma once

#include <cstdio>
#include <string>

#include "base/rgb.h"
#include "base/sampling.h"
#include "base/vecmath.h"

namespace lc {

inline std::string formatVec(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "(%g, %g, %g)", v.x, v.y, v.z);
    return buf;
}

inline std::string formatRGB(const RGB& c) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "rgb(%g, %g, %g)", c.r, c.g, c.b);
    return buf;
}

inline std::string formatFloat(float v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
}

// Bounding sphere of a box (pbrt-v4 section 3.7): center of the box, radius to its far corner; an empty box gives
// radius 0.
inline void boundingSphere(const Bounds3& b, Point3* center, float* radius) {
    if (b.empty()) {
        *center = Point3(0.f);
        *radius = 0;
        return;
    }
    *center = b.center();
    *radius = distance(*center, b.pMax);
}

// Hermite smoothstep of x between a and b (0 below a, 1 above b).
inline float smoothStep(float x, float a, float b) {
    if (a == b) return x < a ? 0.f : 1.f;
    float t = clampf((x - a) / (b - a), 0.f, 1.f);
    return t * t * (3 - 2 * t);
}

// A ray leaving the scene's bounding sphere toward direction w from a disk perpendicular to w (pbrt-v4 section
// 12.5.1): the disk has radius r through the center, shifted back by r along -w. Position pdf is 1 / (pi r^2).
inline Point3 diskRayOrigin(const Point3& center, float radius, const Vec3& w, Point2 u) {
    Frame f = Frame::fromZ(w);
    Point2 d = sampleUniformDiskConcentric(u);
    return center + radius * (f.x * d.x + f.y * d.y) - radius * w;
}

}  // namespace lc
