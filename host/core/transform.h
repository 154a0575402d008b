// 4x4 affine/projective transforms with their inverses (pbrt-v4 conventions: left-handed, row-major, column vectors).
#pragma once

#include <string>

#include "base/vecmath.h"

namespace lc {

struct Matrix4 {
    float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    Matrix4() = default;
    explicit Matrix4(const float v[16]);  // row-major
    bool operator==(const Matrix4& o) const;
    bool isIdentity() const;
};
Matrix4 operator*(const Matrix4& a, const Matrix4& b);
Matrix4 transpose(const Matrix4& a);
// Returns false (and leaves *out untouched) when the matrix is singular.
bool invert(const Matrix4& a, Matrix4* out);

class Transform {
  public:
    Transform() = default;
    Transform(const Matrix4& m, const Matrix4& mInv) : m_(m), mInv_(mInv) {}
    // Throws std::invalid_argument for a singular matrix.
    explicit Transform(const Matrix4& m);
    const Matrix4& matrix() const { return m_; }
    const Matrix4& inverseMatrix() const { return mInv_; }
    bool isIdentity() const { return m_.isIdentity(); }
    bool operator==(const Transform& o) const { return m_ == o.m_; }
    bool operator!=(const Transform& o) const { return !(m_ == o.m_); }

    Point3 applyPoint(const Point3& p) const;
    Vec3 applyVector(const Vec3& v) const;
    // Normals transform by the inverse transpose.
    Normal3 applyNormal(const Normal3& n) const;
    Bounds3 applyBounds(const Bounds3& b) const;
    // True when the transform flips handedness (negative determinant of the upper 3x3).
    bool swapsHandedness() const;
    std::string toString() const;

  private:
    Matrix4 m_, mInv_;
};

Transform operator*(const Transform& a, const Transform& b);
Transform inverse(const Transform& t);
Transform translate(const Vec3& d);
Transform scale(float x, float y, float z);
Transform rotate(float thetaDegrees, const Vec3& axis);
// Throws std::invalid_argument when eye == look or up is parallel to the view direction.
Transform lookAt(const Point3& eye, const Point3& look, const Vec3& up);
Transform perspective(float fovDegrees, float zNear, float zFar);
Transform orthographic(float zNear, float zFar);

}  // namespace lc
