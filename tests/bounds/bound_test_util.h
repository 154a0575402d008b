// Test support for the bound tests: double-precision vectors, seeded sampling, an independent reference of the
// lobe formulas (written from pbrt-v4 book 9.6-9.7 and host/materials, sharing no code with bounds/), and
// tightness statistics. Nothing here calls into lc_bounds.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "base/rng.h"
#include "base/vecmath.h"

namespace lc {
namespace bt {

constexpr double kPiD = 3.14159265358979323846;

struct D3 {
    double x = 0, y = 0, z = 0;
    D3() = default;
    D3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
    explicit D3(const Vec3& v) : x(v.x), y(v.y), z(v.z) {}
    Vec3 f() const { return Vec3(float(x), float(y), float(z)); }
};
inline D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 operator*(double s, D3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dotd(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double lend(D3 a) { return std::sqrt(dotd(a, a)); }
inline D3 normd(D3 a) { return (1 / lend(a)) * a; }
inline D3 crossd(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
// Local coordinates in a frame given by its (float) rows, exactly as Frame::toLocal defines them.
inline D3 toLocalD(const Frame& f, D3 v) { return {dotd(D3(f.x), v), dotd(D3(f.y), v), dotd(D3(f.z), v)}; }

class TestRng {
  public:
    explicit TestRng(uint64_t seed) : r_(seed) {}
    // Uniform in (0, 1) with 32 random bits (plenty for test configurations; one PCG step).
    double u() { return (double(r_.nextUInt()) + 0.5) * 0x1p-32; }
    double uniform(double a, double b) { return a + (b - a) * u(); }
    double logUniform(double a, double b) { return a * std::pow(b / a, u()); }
    int index(int n) { return int(r_.nextUInt() % uint32_t(n)); }
    bool chance(double p) { return u() < p; }

  private:
    RNG r_;
};

// (cos phi, sin phi) for phi uniform in [0, 2 pi), by rejection from the square (no trigonometry).
inline void uniformCircle(TestRng& r, double* c, double* s) {
    for (;;) {
        double x = 2 * r.u() - 1, y = 2 * r.u() - 1, l2 = x * x + y * y;
        if (l2 > 1e-12 && l2 <= 1) {
            double inv = 1 / std::sqrt(l2);
            *c = x * inv;
            *s = y * inv;
            return;
        }
    }
}
inline D3 uniformSphere(TestRng& r) {
    double z = 1 - 2 * r.u(), s = std::sqrt(std::max(0.0, 1 - z * z)), cp, sp;
    uniformCircle(r, &cp, &sp);
    return {s * cp, s * sp, z};
}
// Any two unit vectors completing a (unit) to an orthonormal basis.
inline void basisD(D3 a, D3* t1, D3* t2) {
    D3 h = std::abs(a.x) < 0.6 ? D3(1, 0, 0) : (std::abs(a.y) < 0.6 ? D3(0, 1, 0) : D3(0, 0, 1));
    *t1 = normd(crossd(h, a));
    *t2 = crossd(a, *t1);
}
// Uniform direction in the cone dot(w, axis) >= cosHalf around a unit axis; on the boundary with probability
// pEdge.
inline D3 sampleConeBasis(TestRng& r, D3 axis, D3 t1, D3 t2, double cosHalf, double pEdge) {
    cosHalf = std::max(-1.0, std::min(1.0, cosHalf));
    double c = r.chance(pEdge) ? cosHalf : 1 - r.u() * (1 - cosHalf);
    double s = std::sqrt(std::max(0.0, 1 - c * c)), cp, sp;
    uniformCircle(r, &cp, &sp);
    D3 w = (s * cp) * t1 + (s * sp) * t2 + c * axis;
    // Renormalize; fall back to the axis if rounding pushed it out of the cone.
    w = normd(w);
    return dotd(w, axis) >= cosHalf ? w : axis;
}
inline D3 sampleCone(TestRng& r, D3 axis, double cosHalf, double pEdge = 0.1) {
    D3 t1, t2;
    basisD(axis, &t1, &t2);
    return sampleConeBasis(r, axis, t1, t2, cosHalf, pEdge);
}
inline Vec3 unitFloat(D3 v) { return normalize(normd(v).f()); }

// ---- Independent reference of the lobes (shading frame, z = normal; wo, wi unit) ----
struct RefLobes {
    double R = 0, T = 0;
    struct Mf {
        double ax = 1, ay = 1, scale = 1, eta = 1;
        bool transmission = false;
        double coatEta = 0;  // reflection under a coat of this relative IOR (> 1): the lobe at refracted directions
    };
    std::vector<Mf> mf;
};

// Trowbridge-Reitz distribution (pbrt-v4 eq. 9.16), D(m) for a unit m with m.z > 0.
inline double refD(const RefLobes::Mf& l, D3 m) {
    double c2 = m.z * m.z;
    if (c2 <= 0) return 0;
    double e = (m.x * m.x / (l.ax * l.ax) + m.y * m.y / (l.ay * l.ay)) / c2;
    return 1 / (kPiD * l.ax * l.ay * c2 * c2 * (1 + e) * (1 + e));
}
// Smith Lambda for GGX (pbrt-v4 eq. 9.22) and the height-correlated masking-shadowing (eq. 9.24).
inline double refLambda(const RefLobes::Mf& l, D3 w) {
    double c2 = w.z * w.z;
    if (c2 <= 0) return 0;
    return 0.5 * (std::sqrt(1 + (l.ax * l.ax * w.x * w.x + l.ay * l.ay * w.y * w.y) / c2) - 1);
}
inline double refG(const RefLobes::Mf& l, D3 wo, D3 wi) { return 1 / (1 + refLambda(l, wo) + refLambda(l, wi)); }
// GGX reflection f (no cosine) for wo, wi on the same side (+z after mirroring).
inline double refReflection(const RefLobes::Mf& l, D3 wo, D3 wi) {
    D3 h = normd(wo + wi);
    return l.scale * refD(l, h) * refG(l, wo, wi) / (4 * wo.z * wi.z);
}
// A direction above the surface refracted into a coat of relative IOR eta (Snell's law, z stays > 0).
inline D3 refIntoCoat(D3 w, double eta) {
    double s2 = (1 - w.z * w.z) / (eta * eta);
    return D3(w.x / eta, w.y / eta, std::sqrt(std::max(0.0, 1 - s2)));
}

// f(wo, wi) |cos theta_i| with F replaced by scale (reflection) and (1 - F) / eta^2 by scale (transmission in
// radiance transport; eta = relative IOR of wi's side over wo's side, as MaterialLobes defines it).
inline double refFCos(const RefLobes& L, D3 wo, D3 wi) {
    if (wo.z == 0 || wi.z == 0) return 0;
    bool same = wo.z * wi.z > 0;
    double cosI = std::abs(wi.z), cosO = std::abs(wo.z);
    double f = same ? L.R / kPiD : L.T / kPiD;
    for (const RefLobes::Mf& l : L.mf) {
        if (!l.transmission && same) {
            // Mirrored to +z (reflection is symmetric in z); a coated lobe sees the directions inside the coat
            // (MaterialLobes::Microfacet::coatEta: f = scale f_lobe(R(wo), R(wi)), times the outside cos_i).
            D3 o = wo.z > 0 ? wo : D3(wo.x, wo.y, -wo.z), i = wo.z > 0 ? wi : D3(wi.x, wi.y, -wi.z);
            if (l.coatEta > 1) {
                o = refIntoCoat(o, l.coatEta);
                i = refIntoCoat(i, l.coatEta);
            }
            f += refReflection(l, o, i);
        } else if (l.transmission && !same) {
            double etap = l.eta;  // relative IOR of wi's side over wo's side
            D3 H = wo + etap * wi;
            if (dotd(H, H) == 0) continue;
            D3 m = normd(H);
            if (m.z < 0) m = -1.0 * m;
            double dI = dotd(wi, m), dO = dotd(wo, m);
            if (dI * wi.z < 0 || dO * wo.z < 0) continue;
            double denom = (dI + dO / etap) * (dI + dO / etap) * cosI * cosO;
            f += l.scale * refD(l, m) * refG(l, wo, wi) * std::abs(dI * dO) / denom;
        }
    }
    return f * cosI;
}

// ---- Statistics ----
struct Ratios {
    std::vector<double> r;
    void add(double bound, double truth) {
        if (truth > 0 && std::isfinite(truth)) r.push_back(bound / truth);
    }
    double quantile(double q) {
        if (r.empty()) return 0;
        size_t k = std::min(r.size() - 1, size_t(q * double(r.size())));
        std::nth_element(r.begin(), r.begin() + long(k), r.end());
        return r[k];
    }
};

// Conservativeness: a bound may not fall below the true value by more than float rounding (relative 1e-4).
constexpr double kRelTol = 1e-4;
inline bool violates(double bound, double truth) { return bound < truth * (1 - kRelTol); }

}  // namespace bt
}  // namespace lc
