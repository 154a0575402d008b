// Warping functions from [0,1)^2 to directions and shapes, with their densities (pbrt-v4 chapter A.5).
#pragma once

#include <vector>

#include "base/vecmath.h"

namespace lc {

// sin and cos of x in [-pi/4, pi/4] from their Taylor polynomials to x^9 and x^10 (truncation error below 2e-10;
// about 1 ulp from float rounding): the concentric map's angle stays in that range, and this is several times
// cheaper than the library's sincosf, which must reduce any argument.
inline void sinCosQuarterPi(float x, float* s, float* c) {
    float x2 = x * x;
    *s = x * (1 + x2 * (-1.f / 6 + x2 * (1.f / 120 + x2 * (-1.f / 5040 + x2 * (1.f / 362880)))));
    *c = 1 + x2 * (-0.5f + x2 * (1.f / 24 + x2 * (-1.f / 720 + x2 * (1.f / 40320 + x2 * (-1.f / 3628800)))));
}

// Shirley and Chiu's concentric map (pbrt-v4 A.5.1); in the second wedge cos(pi/2 - phi) = sin(phi) and
// sin(pi/2 - phi) = cos(phi), so both take the angle phi in [-pi/4, pi/4].
inline Point2 sampleUniformDiskConcentric(Point2 u) {
    Point2 o(2 * u.x - 1, 2 * u.y - 1);
    if (o.x == 0 && o.y == 0) return {0, 0};
    float s, c;
    if (std::abs(o.x) > std::abs(o.y)) {
        sinCosQuarterPi((kPi / 4) * (o.y / o.x), &s, &c);
        return {o.x * c, o.x * s};
    }
    sinCosQuarterPi((kPi / 4) * (o.x / o.y), &s, &c);
    return {o.y * s, o.y * c};
}

inline Vec3 sampleCosineHemisphere(Point2 u) {
    Point2 d = sampleUniformDiskConcentric(u);
    float z = safeSqrt(1 - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}
inline float cosineHemispherePdf(float cosTheta) { return cosTheta * kInvPi; }

inline Vec3 sampleUniformSphere(Point2 u) {
    float z = 1 - 2 * u.x;
    float r = safeSqrt(1 - z * z);
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniformSpherePdf() { return kInv4Pi; }

inline Vec3 sampleUniformHemisphere(Point2 u) {
    float z = u.x;
    float r = safeSqrt(1 - z * z);
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniformHemispherePdf() { return kInv2Pi; }

// Uniform direction inside a cone around +z with the given cos of its half-angle.
inline Vec3 sampleUniformCone(Point2 u, float cosThetaMax) {
    float cosT = (1 - u.x) + u.x * cosThetaMax;
    float sinT = safeSqrt(1 - cosT * cosT);
    float phi = u.y * 2 * kPi;
    return sphericalDirection(sinT, cosT, phi);
}
inline float uniformConePdf(float cosThetaMax) { return 1 / (2 * kPi * (1 - cosThetaMax)); }

// Barycentrics (b0, b1) uniform over a triangle (pbrt-v4's area-preserving square-to-triangle map).
inline void sampleUniformTriangle(Point2 u, float* b0, float* b1) {
    if (u.x < u.y) {
        *b0 = u.x / 2;
        *b1 = u.y - *b0;
    } else {
        *b1 = u.y / 2;
        *b0 = u.x - *b1;
    }
}

inline float powerHeuristic(float fPdf, float gPdf) {
    float f = fPdf * fPdf, g = gPdf * gPdf;
    if (std::isinf(f)) return 1.f;
    return (f + g) > 0 ? f / (f + g) : 0.f;
}

// Tabulated 1D distribution for sampling discrete items (lights, image rows) in proportion to weights.
class Distribution1D {
  public:
    Distribution1D() = default;
    explicit Distribution1D(const std::vector<float>& weights);
    size_t size() const { return func_.size(); }
    float integral() const { return funcInt_; }
    // Samples an index; *pmf is its probability, *uRemapped the reused uniform in [0,1).
    size_t sampleDiscrete(float u, float* pmf = nullptr, float* uRemapped = nullptr) const;
    // Samples a continuous offset in [0,1); *pdf is the density and *offset the bucket.
    float sampleContinuous(float u, float* pdf, size_t* offset = nullptr) const;
    float pmf(size_t i) const { return funcInt_ > 0 ? func_[i] / (funcInt_ * float(size())) : 0.f; }
    float func(size_t i) const { return func_[i]; }

  private:
    std::vector<float> func_, cdf_;
    float funcInt_ = 0;
};

// 2D distribution over a grid (rows × columns) for importance sampling images.
class Distribution2D {
  public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float>& values, int width, int height);
    // Returns (u, v) in [0,1)^2 and its density with respect to the unit square.
    Point2 sample(Point2 u, float* pdf) const;
    float pdf(Point2 p) const;

  private:
    std::vector<Distribution1D> conditional_;
    Distribution1D marginal_;
    int width_ = 0, height_ = 0;
};

}  // namespace lc
