// Fresnel reflectance and Snell refraction (pbrt-v4 book, 4th ed., section 9.3 and 9.4; the Fresnel equations
// for dielectrics and for conductors with a complex index of refraction eta + i k).
#pragma once

#include <complex>

#include "base/rgb.h"
#include "base/vecmath.h"

namespace lc {

// Unpolarized Fresnel reflectance at a dielectric interface. eta = n_inside / n_outside, where "inside" is
// the side the normal points away from; cosThetaI < 0 means the light arrives from inside.
inline float frDielectric(float cosThetaI, float eta) {
    cosThetaI = clampf(cosThetaI, -1, 1);
    if (cosThetaI < 0) {
        eta = 1 / eta;
        cosThetaI = -cosThetaI;
    }
    float sin2ThetaT = (1 - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2ThetaT >= 1) return 1.f;  // total internal reflection
    float cosThetaT = safeSqrt(1 - sin2ThetaT);
    float rParallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    float rPerpendicular = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return 0.5f * (rParallel * rParallel + rPerpendicular * rPerpendicular);
}

// Fresnel reflectance of a conductor with complex relative IOR eta + i k, light arriving from outside.
inline float frComplex(float cosThetaI, std::complex<float> eta) {
    using C = std::complex<float>;
    cosThetaI = clampf(cosThetaI, 0, 1);
    float sin2ThetaI = 1 - cosThetaI * cosThetaI;
    C sin2ThetaT = sin2ThetaI / (eta * eta);
    C cosThetaT = std::sqrt(C(1) - sin2ThetaT);
    C rParallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    C rPerpendicular = (C(cosThetaI) - eta * cosThetaT) / (C(cosThetaI) + eta * cosThetaT);
    return 0.5f * (std::norm(rParallel) + std::norm(rPerpendicular));
}

// The same reflectance in real arithmetic (the classic form with a^2 + b^2 = |eta^2 - sin^2 theta| for the
// complex eta^2 = (n + ik)^2), several times faster than complex division and square roots.
inline float frConductor(float cosThetaI, float n, float k) {
    float c = clampf(cosThetaI, 0, 1), c2 = c * c, s2 = 1 - c2;
    float t0 = n * n - k * k - s2;
    float a2b2 = std::sqrt(std::max(0.f, t0 * t0 + 4 * n * n * k * k));
    float a = safeSqrt(0.5f * (a2b2 + t0));
    float t1 = a2b2 + c2, t2 = 2 * a * c;
    float rs = (t1 - t2) / std::max(t1 + t2, 1e-30f);
    float t3 = c2 * a2b2 + s2 * s2, t4 = t2 * s2;
    float rp = rs * (t3 - t4) / std::max(t3 + t4, 1e-30f);
    return 0.5f * (rs + rp);
}

// Per RGB channel: the renderer's stand-in for pbrt-v4's per-wavelength evaluation.
inline RGB frComplex(float cosThetaI, const RGB& eta, const RGB& k) {
    return {frConductor(cosThetaI, eta.r, k.r), frConductor(cosThetaI, eta.g, k.g),
            frConductor(cosThetaI, eta.b, k.b)};
}

// Refracts wi (pointing away from the surface) through the interface with normal n and relative IOR eta
// (as for frDielectric). Returns false on total internal reflection; *etap is the eta actually used
// (1/eta when wi is on the side n points away from).
inline bool refract(const Vec3& wi, Normal3 n, float eta, float* etap, Vec3* wt) {
    float cosThetaI = dot(n, wi);
    if (cosThetaI < 0) {
        eta = 1 / eta;
        cosThetaI = -cosThetaI;
        n = -n;
    }
    float sin2ThetaT = std::max(0.f, 1 - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2ThetaT >= 1) return false;
    float cosThetaT = safeSqrt(1 - sin2ThetaT);
    *wt = -wi / eta + (cosThetaI / eta - cosThetaT) * n;
    if (etap) *etap = eta;
    return true;
}

}  // namespace lc
