// Lambertian, diffuse-transmission, conductor and thin-dielectric BxDFs (pbrt-v4 book sections 9.2-9.6).
#include "host/materials/bxdfs.h"

#include "base/sampling.h"
#include "host/materials/fresnel.h"

namespace lc {

namespace {
bool allowsReflection(BxDFReflTransFlags f) { return unsigned(f) & unsigned(BxDFReflTransFlags::Reflection); }

// Cosine-distributed direction in the hemisphere on the given side (sign of z).
Vec3 cosineOnSide(Point2 u, bool upper) {
    Vec3 w = sampleCosineHemisphere(u);
    if (!upper) w.z = -w.z;
    return w;
}
}  // namespace

// ---- DiffuseBxDF ----

RGB DiffuseBxDF::f(const Vec3& wo, const Vec3& wi, TransportMode) const {
    return sameHemisphere(wo, wi) ? r_ * kInvPi : RGB();
}

std::optional<BSDFSample> DiffuseBxDF::sample(const Vec3& wo, float, Point2 u, TransportMode,
                                              BxDFReflTransFlags sampleFlags) const {
    // Built in the returned object (see BSDF::sample).
    std::optional<BSDFSample> s;
    if (!allowsReflection(sampleFlags) || wo.z == 0) return s;
    Vec3 wi = cosineOnSide(u, wo.z > 0);
    float pdf = cosineHemispherePdf(absCosTheta(wi));
    if (pdf == 0) return s;
    s.emplace();
    s->f = r_ * kInvPi;
    s->wi = wi;
    s->pdf = pdf;
    s->flags = kBxDFDiffuseReflection;
    return s;
}

float DiffuseBxDF::pdf(const Vec3& wo, const Vec3& wi, TransportMode, BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags) || !sameHemisphere(wo, wi)) return 0;
    return cosineHemispherePdf(absCosTheta(wi));
}

// ---- DiffuseTransmissionBxDF ----

RGB DiffuseTransmissionBxDF::f(const Vec3& wo, const Vec3& wi, TransportMode) const {
    if (wo.z == 0 || wi.z == 0) return {};
    return (sameHemisphere(wo, wi) ? r_ : t_) * kInvPi;
}

std::optional<BSDFSample> DiffuseTransmissionBxDF::sample(const Vec3& wo, float uc, Point2 u, TransportMode,
                                                          BxDFReflTransFlags sampleFlags) const {
    if (wo.z == 0) return std::nullopt;
    float pr = r_.maxComponent(), pt = t_.maxComponent();
    maskLobeProbabilities(sampleFlags, &pr, &pt);
    if (pr <= 0 && pt <= 0) return std::nullopt;
    BSDFSample s;
    if (uc < pr / (pr + pt)) {
        s.wi = cosineOnSide(u, wo.z > 0);
        s.f = r_ * kInvPi;
        s.pdf = cosineHemispherePdf(absCosTheta(s.wi)) * pr / (pr + pt);
        s.flags = kBxDFDiffuseReflection;
    } else {
        s.wi = cosineOnSide(u, wo.z < 0);
        s.f = t_ * kInvPi;
        s.pdf = cosineHemispherePdf(absCosTheta(s.wi)) * pt / (pr + pt);
        s.flags = kBxDFDiffuseTransmission;
    }
    if (s.pdf == 0) return std::nullopt;
    return s;
}

float DiffuseTransmissionBxDF::pdf(const Vec3& wo, const Vec3& wi, TransportMode,
                                   BxDFReflTransFlags sampleFlags) const {
    if (wo.z == 0 || wi.z == 0) return 0;
    float pr = r_.maxComponent(), pt = t_.maxComponent();
    maskLobeProbabilities(sampleFlags, &pr, &pt);
    if (pr <= 0 && pt <= 0) return 0;
    float lobe = sameHemisphere(wo, wi) ? pr : pt;
    return cosineHemispherePdf(absCosTheta(wi)) * lobe / (pr + pt);
}

// ---- ConductorBxDF ----

RGB ConductorBxDF::f(const Vec3& wo, const Vec3& wi, TransportMode) const {
    if (!sameHemisphere(wo, wi) || distrib_.effectivelySmooth()) return {};
    float cosO = absCosTheta(wo), cosI = absCosTheta(wi);
    if (cosO == 0 || cosI == 0) return {};
    Vec3 wm = wi + wo;
    if (lengthSquared(wm) == 0) return {};
    wm = normalize(wm);
    RGB F = frComplex(absDot(wo, wm), eta_, k_);
    return F * (distrib_.D(wm) * distrib_.G(wo, wi) / (4 * cosI * cosO));
}

std::optional<BSDFSample> ConductorBxDF::sample(const Vec3& wo, float, Point2 u, TransportMode mode,
                                                BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags) || wo.z == 0) return std::nullopt;
    BSDFSample s;
    if (distrib_.effectivelySmooth()) {
        // Mirror reflection: the delta's weight is carried as f = F / |cos|, pdf = 1.
        s.wi = Vec3(-wo.x, -wo.y, wo.z);
        float c = absCosTheta(s.wi);
        s.f = frComplex(c, eta_, k_) / c;
        s.pdf = 1;
        s.flags = kBxDFSpecularReflection;
        return s;
    }
    Vec3 wm = distrib_.sampleWm(wo, u);
    s.wi = reflect(wo, wm);
    if (!sameHemisphere(wo, s.wi)) return std::nullopt;
    s.f = f(wo, s.wi, mode);
    s.pdf = pdf(wo, s.wi, mode, sampleFlags);
    s.flags = kBxDFGlossyReflection;
    if (s.pdf == 0) return std::nullopt;
    return s;
}

float ConductorBxDF::pdf(const Vec3& wo, const Vec3& wi, TransportMode, BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags) || !sameHemisphere(wo, wi) || distrib_.effectivelySmooth()) return 0;
    Vec3 wm = wo + wi;
    if (lengthSquared(wm) == 0) return 0;
    wm = faceForward(normalize(wm), Vec3(0, 0, 1));
    float d = absDot(wo, wm);
    if (d == 0) return 0;
    // Reflection maps the visible-normal density to directions with the Jacobian 1 / (4 |wo . wm|).
    return distrib_.pdf(wo, wm) / (4 * d);
}

// ---- ThinDielectricBxDF ----

std::optional<BSDFSample> ThinDielectricBxDF::sample(const Vec3& wo, float uc, Point2, TransportMode,
                                                     BxDFReflTransFlags sampleFlags) const {
    if (wo.z == 0) return std::nullopt;
    float R = frDielectric(absCosTheta(wo), eta_), T = 1 - R;
    // Geometric series of the bounces inside the slab (both faces reflect R).
    if (R < 1) {
        R += T * T * R / (1 - R * R);
        T = 1 - R;
    }
    float pr = R, pt = T;
    maskLobeProbabilities(sampleFlags, &pr, &pt);
    if (pr <= 0 && pt <= 0) return std::nullopt;
    BSDFSample s;
    if (uc < pr / (pr + pt)) {
        s.wi = Vec3(-wo.x, -wo.y, wo.z);
        s.f = RGB(R / absCosTheta(s.wi));
        s.pdf = pr / (pr + pt);
        s.flags = kBxDFSpecularReflection;
    } else {
        s.wi = -wo;
        s.f = RGB(T / absCosTheta(s.wi));
        s.pdf = pt / (pr + pt);
        s.flags = kBxDFSpecularTransmission;
    }
    return s;
}

}  // namespace lc
