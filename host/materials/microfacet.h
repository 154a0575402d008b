// Anisotropic Trowbridge-Reitz (GGX) microfacet distribution with the height-correlated Smith masking term
// and visible-normal sampling (pbrt-v4 book section 9.6; Heitz 2018, "Sampling the GGX Distribution of
// Visible Normals", JCGT 7(4)). Directions are in the shading frame (z = macro normal).
#pragma once

#include "base/vecmath.h"

namespace lc {

class TrowbridgeReitz {
  public:
    TrowbridgeReitz() = default;
    TrowbridgeReitz(float alphaX, float alphaY) : alphaX_(alphaX), alphaY_(alphaY) {}

    float alphaX() const { return alphaX_; }
    float alphaY() const { return alphaY_; }
    // Below this the lobe is treated as a perfect specular (delta) reflection/refraction, as in pbrt-v4.
    bool effectivelySmooth() const { return std::max(alphaX_, alphaY_) < 1e-3f; }
    // pbrt-v4's "remaproughness" mapping from the user's roughness to alpha.
    static float roughnessToAlpha(float roughness) { return std::sqrt(std::max(0.f, roughness)); }

    // Distribution of microfacet normals, normalized so that integral D(wm) cos(theta_m) dwm = 1.
    float D(const Vec3& wm) const {
        float t2 = tan2Theta(wm);
        if (std::isinf(t2) || std::isnan(t2)) return 0;
        float cos4 = sqr(cos2Theta(wm));
        if (cos4 < 1e-16f) return 0;
        float e = t2 * (sqr(cosPhi(wm) / alphaX_) + sqr(sinPhi(wm) / alphaY_));
        return 1 / (kPi * alphaX_ * alphaY_ * cos4 * sqr(1 + e));
    }
    // Smith's auxiliary function for the GGX profile.
    float lambda(const Vec3& w) const {
        float t2 = tan2Theta(w);
        if (std::isinf(t2) || std::isnan(t2)) return 0;
        float alpha2 = sqr(cosPhi(w) * alphaX_) + sqr(sinPhi(w) * alphaY_);
        return (std::sqrt(1 + alpha2 * t2) - 1) / 2;
    }
    float G1(const Vec3& w) const { return 1 / (1 + lambda(w)); }
    // Height-correlated masking-shadowing.
    float G(const Vec3& wo, const Vec3& wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    // Distribution of normals visible from w (a density over wm).
    float D(const Vec3& w, const Vec3& wm) const {
        float c = absCosTheta(w);
        if (c == 0) return 0;
        return G1(w) / c * D(wm) * absDot(w, wm);
    }
    float pdf(const Vec3& w, const Vec3& wm) const { return D(w, wm); }

    // Samples a visible normal (always in the upper hemisphere) for w from either side.
    Vec3 sampleWm(const Vec3& w, Point2 u) const {
        // Stretch to the configuration where the distribution is the unit-roughness hemisphere.
        Vec3 wh = normalize(Vec3(alphaX_ * w.x, alphaY_ * w.y, w.z));
        if (wh.z < 0) wh = -wh;
        Vec3 t1 = wh.z < 0.99999f ? normalize(cross(Vec3(0, 0, 1), wh)) : Vec3(1, 0, 0);
        Vec3 t2 = cross(wh, t1);
        // Uniform point on the disk, warped toward the part of the hemisphere visible from wh.
        float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
        float px = r * std::cos(phi), py = r * std::sin(phi);
        float h = std::sqrt(std::max(0.f, 1 - px * px));
        py = lerpf((1 + wh.z) / 2, h, py);
        float pz = safeSqrt(1 - px * px - py * py);
        Vec3 nh = px * t1 + py * t2 + pz * wh;
        // Back to the ellipsoid configuration.
        return normalize(Vec3(alphaX_ * nh.x, alphaY_ * nh.y, std::max(1e-6f, nh.z)));
    }

  private:
    float alphaX_ = 0, alphaY_ = 0;
};

}  // namespace lc
