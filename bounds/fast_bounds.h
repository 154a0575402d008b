// Float fast paths of the geometric and diffuse bounds for the cut's inner loop (integrator/lightcut.cpp).
// The double-precision functions of geometric_bounds.h are exact up to outward rounding; these compute the
// same maxima in float and add an absolute slack that covers float rounding, so each result is never below
// the exact value and at most about kFastCosineSlack above it (tests/bounds/test_fast_bounds.cpp checks both
// sides against the double versions over 10^6 random and degenerate configurations). Inline: the cut
// evaluates them a few hundred times per shading point.
#pragma once

#include <algorithm>
#include <cmath>

#include "bounds/geometric_bounds.h"
#include "bounds/simd4.h"

namespace lc {

// Upper bound of the float rounding error of the cosines below (absolute; the scaled inputs keep every
// product and square within a few ulps of its exact value: see CosineBox).
constexpr float kFastCosineSlack = 1e-5f;

// The vectors p - y for y in lightBox, padded outward by the rounding of the float subtraction (half an ulp
// of the larger operand per coordinate, taken as 2^-23 of |p| + |y|), so the box holds every exact vector.
inline Bounds3 vectorsToPointFast(const Bounds3& lightBox, const Point3& p) {
    Bounds3 r;
    for (int k = 0; k < 3; ++k) {
        float lo = p[k] - lightBox.pMax[k], hi = p[k] - lightBox.pMin[k];
        float pad = 1.2e-7f * (std::abs(p[k]) + std::max(std::abs(lightBox.pMin[k]), std::abs(lightBox.pMax[k])));
        r.pMin[k] = lo - pad;
        r.pMax[k] = hi + pad;
    }
    return r;
}

// Smallest |v|^2 over the box, rounded down (0 when the box holds the origin).
inline float minSquaredLengthFast(const Bounds3& v) {
    float d2 = 0;
    for (int k = 0; k < 3; ++k) {
        float d = v.pMin[k] > 0 ? v.pMin[k] : (v.pMax[k] < 0 ? -v.pMax[k] : 0.f);
        d2 += d * d;
    }
    return d2 * (1 - 1e-6f);
}

// maxCosine(vectors, axis) of geometric_bounds.h in float, for several axes against one box: the box's part
// (scaling, corner lengths, edge distances) is computed once. maxCos returns 1 when the box holds the origin or
// the ray along the axis meets it, else the best corner and edge critical point plus kFastCosineSlack (capped at
// 1); -1 for an empty box. The 8 corners and 12 edges go four at a time (simd4.h), each lane computing what the
// scalar expression would, so the result does not depend on the lane width.
class CosineBox {
  public:
    explicit CosineBox(const Bounds3& v) {
        if (v.empty()) {
            state_ = Empty;
            return;
        }
        for (int k = 0; k < 3; ++k) {
            lo_[k] = v.pMin[k];
            hi_[k] = v.pMax[k];
        }
        if (lo_[0] <= 0 && hi_[0] >= 0 && lo_[1] <= 0 && hi_[1] >= 0 && lo_[2] <= 0 && hi_[2] >= 0) {
            state_ = NoBound;
            return;
        }
        // Cosines are scale invariant: scale the box into [-1, 1]^3 so that squares and cross products stay far
        // from float overflow and underflow for any scene size.
        float m = std::max({std::abs(lo_[0]), std::abs(lo_[1]), std::abs(lo_[2]), std::abs(hi_[0]),
                            std::abs(hi_[1]), std::abs(hi_[2])});
        if (!(m < kInfinity)) {  // NaN or infinite input: no bound
            state_ = NoBound;
            return;
        }
        float s = 1 / m;
        float sq[3][2];
        for (int k = 0; k < 3; ++k) {
            lo_[k] *= s;
            hi_[k] *= s;
            sq[k][0] = lo_[k] * lo_[k];
            sq[k][1] = hi_[k] * hi_[k];
        }
        // Corner i takes x from bit 0, y from bit 1, z from bit 2 of i (0: lo, 1: hi); lanes hold corners
        // 0-3 (z lo) and 4-7 (z hi).
        F4 xy = F4(sq[0][0], sq[0][1], sq[0][0], sq[0][1]) + F4(sq[1][0], sq[1][0], sq[1][1], sq[1][1]);
        F4 l2Lo = xy + F4(sq[2][0]), l2Hi = xy + F4(sq[2][1]);
        float minL2 = std::min(horizontalMin(l2Lo), horizontalMin(l2Hi));
        // A corner within 1e-10 of the origin (at the unit scale): its cosine is ill-conditioned, and the box
        // nearly holds the origin anyway.
        if (!(minL2 > 1e-20f)) {
            state_ = NoBound;
            return;
        }
        invLenLo_ = F4(1.f) / sqrt(l2Lo);
        invLenHi_ = F4(1.f) / sqrt(l2Hi);
        // Edges along axis k: the other two axes j1 < j2 take lo/hi from bits 0 and 1 of the lane.
        for (int k = 0; k < 3; ++k) {
            int j1 = k == 0 ? 1 : 0, j2 = k == 2 ? 1 : 2;
            w2_[k] = F4(sq[j1][0], sq[j1][1], sq[j1][0], sq[j1][1]) +
                     F4(sq[j2][0], sq[j2][0], sq[j2][1], sq[j2][1]);
        }
        state_ = Finite;
    }

    bool empty() const { return state_ == Empty; }

    float maxCos(const Vec3& a) const {
        if (state_ != Finite) return state_ == Empty ? -1.f : 1.f;
        // Does the ray {t a} meet the box? Slab test; each t carries a relative rounding error below 2e-7 (the
        // scaling, the reciprocal and the product), so the intervals are compared with a relative margin of
        // 1e-6: a ray that meets the exact box is never reported as missing it.
        float t0 = 0, t1 = kInfinity;
        bool hit = true;
        for (int k = 0; k < 3 && hit; ++k) {
            if (a[k] == 0) {
                hit = lo_[k] <= 0 && hi_[k] >= 0;
            } else {
                float inv = 1 / a[k];
                float ta = lo_[k] * inv, tb = hi_[k] * inv;
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
                hit = t0 <= t1 * (1 + 1e-6f);
            }
        }
        if (hit) return 1;
        float prod[3][2];
        for (int k = 0; k < 3; ++k) {
            prod[k][0] = a[k] * lo_[k];
            prod[k][1] = a[k] * hi_[k];
        }
        // Corners: dot(a, corner) / |corner|.
        F4 xy = F4(prod[0][0], prod[0][1], prod[0][0], prod[0][1]) +
                F4(prod[1][0], prod[1][0], prod[1][1], prod[1][1]);
        F4 best = maxIgnoringNaN(F4(-1.f), (xy + F4(prod[2][0])) * invLenLo_);
        best = maxIgnoringNaN(best, (xy + F4(prod[2][1])) * invLenHi_);
        // Edge along axis k with the other coordinates fixed: f(u) = (a_k u + c) / sqrt(u^2 + w2) is at most
        // sqrt(a_k^2 + c^2 / w2) on the whole line (Cauchy-Schwarz), attained at u* = a_k w2 / c when c > 0.
        // Taking it when u* lies in the edge's range (or within rounding of it) can only raise the result. The
        // squares are compared and one square root taken: the correctly rounded sqrt is monotone, so this is
        // the maximum of the edges' square roots exactly.
        F4 bestEdgeSq(-1.f);
        for (int k = 0; k < 3; ++k) {
            int j1 = k == 0 ? 1 : 0, j2 = k == 2 ? 1 : 2;
            F4 p1(prod[j1][0], prod[j1][1], prod[j1][0], prod[j1][1]);
            F4 p2(prod[j2][0], prod[j2][0], prod[j2][1], prod[j2][1]);
            F4 c = p1 + p2, w2 = w2_[k], ak(a[k]);
            // Margins for the rounding of each side of the range test (the products and the sum c).
            F4 uc = ak * w2, cAbs = abs(p1) + abs(p2), eps(1e-6f);
            F4 below = F4(lo_[k]) * c - eps * (abs(uc) + F4(std::abs(lo_[k])) * cAbs);
            F4 above = F4(hi_[k]) * c + eps * (abs(uc) + F4(std::abs(hi_[k])) * cAbs);
            M4 inRange = (c > F4(0.f)) && (w2 > F4(0.f)) && !(uc < below) && !(uc > above);
            F4 criticalSq = F4(a[k] * a[k]) + c * c / w2;
            bestEdgeSq = maxIgnoringNaN(bestEdgeSq, select(inRange, criticalSq, F4(-1.f)));
        }
        float edgeSq = horizontalMax(bestEdgeSq);
        float result = std::max(horizontalMax(best), edgeSq >= 0 ? std::sqrt(edgeSq) : -1.f);
        return std::min(1.f, result + kFastCosineSlack);
    }

  private:
    enum State { Empty, NoBound, Finite } state_ = Empty;
    float lo_[3], hi_[3];      // the box scaled into [-1, 1]^3
    F4 invLenLo_, invLenHi_;   // 1 / |corner| for corners 0-3 and 4-7
    F4 w2_[3];                 // squared distance from the origin of the lines of the edges along each axis
};

// cosineBoundCone of geometric_bounds.h from CosineBox::maxCos: max(0, cos(theta_min - beta)), 1 when the
// cone reaches the box's directions. Monotone in the cosine, so the slack carries through.
inline float cosineBoundConeFast(const CosineBox& box, const DirectionCone& cone) {
    float m = box.maxCos(cone.axis);
    if (m <= -1) return 0;  // empty box
    if (cone.cosHalfAngle <= -1) return 1;
    float cb = std::min(cone.cosHalfAngle, 1.f);
    if (m >= cb) return 1;
    float sb = std::sqrt(std::max(0.f, 1 - cb * cb)), sm = std::sqrt(std::max(0.f, 1 - m * m));
    return std::min(1.f, std::max(0.f, m * cb + sm * sb + kFastCosineSlack));
}

// The material bound of Lambertian lobes (Lightcuts 4.1, "material term"): rho / pi times the largest cosine
// between the shading normal and the directions y - p = -(p - y) toward the lights, the normal on wo's side for
// the reflection and on the other side for the transmission. `normal` is the shading normal, `woZ` the cosine
// of wo against it; the host's BSDFs are 0 for grazing wo (woZ == 0), and so is the bound. The float products
// may round ~1e-7 (relative) below the exact bound: the caller's margin (clusterErrorBound: 1 + 1e-5) covers it.
inline float diffuseBoundFast(float reflectance, float transmittance, float woZ, const Vec3& normal,
                              const CosineBox& pointMinusLights) {
    if (woZ == 0) return 0;
    Vec3 n = woZ > 0 ? normal : -normal;
    float m = 0;
    if (reflectance > 0) m += reflectance * kInvPi * std::max(0.f, pointMinusLights.maxCos(-n));
    if (transmittance > 0) m += transmittance * kInvPi * std::max(0.f, pointMinusLights.maxCos(n));
    return m;
}

}  // namespace lc
