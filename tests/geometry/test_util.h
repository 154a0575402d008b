// Helpers shared by the geometry tests.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "base/rng.h"
#include "host/accel/scene_geometry.h"

namespace lc::test {

inline Ray makeRay(Point3 o, Vec3 d, float time = 0) {
    Ray r;
    r.o = o;
    r.d = d;
    r.time = time;
    return r;
}

// A committed scene holding one render-space shape.
inline std::unique_ptr<SceneGeometry> sceneWith(std::shared_ptr<Shape> shape, PrimitiveAttributes attrs = {}) {
    auto scene = std::make_unique<SceneGeometry>();
    scene->addShape(std::move(shape), std::move(attrs));
    scene->commit();
    return scene;
}

inline void expectNear(const Vec3& a, const Vec3& b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// Solid angle of the triangle abc seen from the origin (Van Oosterom and Strackee 1983).
inline double triangleSolidAngle(Vec3 a, Vec3 b, Vec3 c) {
    double la = length(a), lb = length(b), lc = length(c);
    double num = std::abs(double(dot(a, cross(b, c))));
    double den = la * lb * lc + double(dot(a, b)) * lc + double(dot(a, c)) * lb + double(dot(b, c)) * la;
    double omega = 2 * std::atan2(num, den);
    return omega < 0 ? omega + 2 * M_PI : omega;
}

}  // namespace lc::test
