// The dielectric coat shared by the analytic coated BxDFs (coated.h), and their quadrature helpers. The tables
// are in coat_tables.cpp, the two BxDFs in coated_bxdfs.cpp.
#include "host/materials/coated.h"

#include <vector>

#include "base/sampling.h"
#include "host/materials/coated_util.h"
#include "host/materials/fresnel.h"

namespace lc {

namespace coated {

GaussLegendre::GaussLegendre(int n) : x(size_t(n)), w(size_t(n)) {
    // Nodes by Newton's method on the Legendre polynomial P_n, mapped from [-1, 1] to [0, 1].
    for (int i = 0; i < n; ++i) {
        double z = std::cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int iter = 0; iter < 100; ++iter) {
            double p1 = 1, p0 = 0;
            for (int j = 1; j <= n; ++j) {
                double pm = p0;
                p0 = p1;
                p1 = ((2 * j - 1) * z * p0 - (j - 1) * pm) / j;
            }
            dp = n * (z * p1 - p0) / (z * z - 1);
            double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-14) break;
        }
        x[size_t(i)] = float(0.5 * (1 + z));
        w[size_t(i)] = float(1 / ((1 - z * z) * dp * dp));  // 2 / ((1 - z^2) P'^2), halved for [0, 1]
    }
}

const GaussLegendre& gaussLegendre16() {
    static const GaussLegendre rule(16);
    return rule;
}

RGB expNegative(const RGB& sigma, float mu) {
    if (mu <= 0) return RGB(0.f);
    if (sigma.isBlack()) return RGB(1.f);
    return rgbExp(sigma * (-1 / mu));
}

RGB slabSigma(float thickness, const RGB& albedo) {
    RGB a = rgbClamp(albedo, 0, 1);
    return RGB(1 - a.r, 1 - a.g, 1 - a.b) * std::max(thickness, 0.f);
}

BSDFSample specularSample(const Vec3& w, const RGB& weight, float pdf) {
    BSDFSample s;
    s.wi = Vec3(-w.x, -w.y, w.z);
    s.f = weight / absCosTheta(s.wi);
    s.pdf = pdf;
    s.flags = kBxDFSpecularReflection;
    return s;
}

}  // namespace coated

using namespace coated;

// ---- DielectricCoat ----

DielectricCoat::DielectricCoat(float eta, const TrowbridgeReitz& distrib, const CoatTables* tables)
    : eta_(eta), distrib_(distrib) {
    smooth_ = eta == 1 || distrib.effectivelySmooth();
    if (tables && tables->eta() == eta) tables_ = tables;
}

const CoatTables& DielectricCoat::tables() const {
    if (!tables_) tables_ = &CoatTables::forEta(eta_);
    return *tables_;
}

float DielectricCoat::albedo(const Vec3& w) const {
    if (!hasReflection()) return 0;
    if (smooth_) return frDielectric(w.z, eta_);
    float ax = distrib_.alphaX(), ay = distrib_.alphaY();
    if (ax == ay) return tables().albedo(w.z, ax);
    // Anisotropic: the largest of the isotropic albedos of the two roughnesses and the smooth Fresnel term, an
    // upper bound of the lobe's albedo (checked numerically; near grazing incidence along the smoother axis the
    // anisotropic lobe reflects more than either isotropic one) so that energy stays conserved.
    float rho = std::max(tables().albedo(w.z, ax), tables().albedo(w.z, ay));
    return std::max(rho, frDielectric(w.z, eta_));
}

float DielectricCoat::f(const Vec3& wo, const Vec3& wi) const {
    if (smooth_ || wo.z <= 0 || wi.z <= 0) return 0;
    Vec3 wm = normalize(wo + wi);
    float F = frDielectric(dot(wo, wm), eta_);
    return distrib_.D(wm) * distrib_.G(wo, wi) * F / (4 * wo.z * wi.z);
}

float DielectricCoat::pdf(const Vec3& wo, const Vec3& wi) const {
    if (smooth_ || wo.z <= 0 || wi.z <= 0) return 0;
    Vec3 wm = normalize(wo + wi);
    return distrib_.pdf(wo, wm) / (4 * absDot(wo, wm));
}

bool DielectricCoat::sample(const Vec3& wo, Point2 u, Vec3* wi) const {
    if (smooth_) return false;
    *wi = reflect(wo, distrib_.sampleWm(wo, u));
    return wi->z > 0;
}

// Snell's law for unit vectors, with cos^2 written as (eta^2 - 1 + cos_out^2) / eta^2 so that near-grazing
// directions keep their precision (1 - sin^2 would cancel).
bool DielectricCoat::toInside(const Vec3& w, Vec3* wIn) const {
    if (eta_ == 1) {
        *wIn = w;
        return true;
    }
    float e2 = eta_ * eta_, c2 = (e2 - 1 + w.z * w.z) / e2;
    if (c2 <= 0) return false;
    *wIn = Vec3(w.x / eta_, w.y / eta_, std::sqrt(c2));
    return true;
}

bool DielectricCoat::toOutside(const Vec3& wIn, Vec3* w) const {
    if (eta_ == 1) {
        *w = wIn;
        return true;
    }
    float e2 = eta_ * eta_, c2 = 1 - e2 * (1 - wIn.z * wIn.z);
    if (c2 <= 0) return false;
    *w = Vec3(wIn.x * eta_, wIn.y * eta_, std::sqrt(c2));
    return true;
}

void DielectricCoat::diffuseTransport(const RGB& sigma, RGB* t, RGB* r) const {
    float inv2 = 1 / (eta_ * eta_);
    *t = cosineAverage(*this, [&](const Vec3& w) {
             Vec3 wIn;
             if (!toInside(w, &wIn)) return RGB();
             return expNegative(sigma, wIn.z) * (1 - albedo(w));
         }) * inv2;
    *r = cosineAverage(*this, [&](const Vec3& w) {
             Vec3 wIn;
             if (!toInside(w, &wIn)) return RGB();
             RGB A = expNegative(sigma, wIn.z);
             return A * A * albedo(w);
         }) * inv2;
    if (eta_ > 1) {
        // Inside directions beyond the critical angle are totally reflected back to the base.
        const GaussLegendre& gl = gaussLegendre16();
        float muC = std::sqrt(1 - inv2);
        for (size_t i = 0; i < gl.x.size(); ++i) {
            float nu = muC * gl.x[i];
            RGB A = expNegative(sigma, nu);
            *r += A * A * (2 * nu * muC * gl.w[i]);
        }
    }
    // t + r <= 1 holds exactly (the fractions of one unit of light); guard against quadrature rounding.
    for (int c = 0; c < 3; ++c) (*r)[c] = std::min((*r)[c], 1 - (*t)[c]);
}

}  // namespace lc
