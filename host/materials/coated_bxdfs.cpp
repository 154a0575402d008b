// CoatedDiffuseBxDF and CoatedConductorBxDF: the analytic layered models of coated.h.
#include "base/sampling.h"
#include "host/materials/coated.h"
#include "host/materials/coated_util.h"
#include "host/materials/fresnel.h"

namespace lc {

using namespace coated;

namespace {
bool allowsReflection(BxDFReflTransFlags f) { return unsigned(f) & unsigned(BxDFReflTransFlags::Reflection); }

// Two-sided layers: a wo below the surface sees the same layer from its side.
struct Upper {
    Upper(const Vec3& wo, const Vec3& wi) : flip(wo.z < 0), wo(flip ? -wo : wo), wi(flip ? -wi : wi) {}
    bool flip;
    Vec3 wo, wi;
};
}  // namespace

// ---- CoatedDiffuseBxDF ----

CoatedDiffuseBxDF::CoatedDiffuseBxDF(const RGB& reflectance, const DielectricCoat& coat, float thickness,
                                     const RGB& albedo)
    : r_(rgbClamp(reflectance, 0, 1)), coat_(coat), sigma_(slabSigma(thickness, albedo)) {
    RGB t, r;
    coat_.diffuseTransport(sigma_, &t, &r);
    float eta = coat_.eta();
    for (int c = 0; c < 3; ++c) {
        float denom = 1 - r_[c] * r[c];
        k_[c] = denom > 0 ? r_[c] / (kPi * eta * eta * denom) : 0.f;
        escape_[c] = denom > 0 ? r_[c] * t[c] / denom : 0.f;
    }
}

unsigned CoatedDiffuseBxDF::flags() const {
    unsigned f = 0;
    if (coat_.hasReflection()) f |= coat_.smooth() ? kBxDFSpecular : kBxDFGlossy;
    if (!r_.isBlack()) f |= kBxDFDiffuse;
    return f ? (f | kBxDFReflection) : unsigned(kBxDFUnset);
}

RGB CoatedDiffuseBxDF::g(const Vec3& w) const {
    Vec3 wIn;
    if (!coat_.toInside(w, &wIn)) return {};
    return expNegative(sigma_, wIn.z) * (1 - coat_.albedo(w));
}

RGB CoatedDiffuseBxDF::baseAlbedo(const Vec3& wo) const { return g(wo.z < 0 ? -wo : wo) * escape_; }

float CoatedDiffuseBxDF::topProbability(const Vec3& wo) const {
    float top = coat_.albedo(wo), base = (g(wo) * escape_).average();
    return top + base > 0 ? top / (top + base) : -1.f;
}

RGB CoatedDiffuseBxDF::f(const Vec3& woIn, const Vec3& wiIn, TransportMode) const {
    Upper d(woIn, wiIn);
    if (d.wo.z == 0 || d.wi.z <= 0) return {};
    return RGB(coat_.f(d.wo, d.wi)) + k_ * g(d.wo) * g(d.wi);
}

float CoatedDiffuseBxDF::pdf(const Vec3& woIn, const Vec3& wiIn, TransportMode,
                             BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags)) return 0;
    Upper d(woIn, wiIn);
    if (d.wo.z == 0 || d.wi.z <= 0) return 0;
    float p = topProbability(d.wo);
    if (p < 0) return 0;
    return p * coat_.pdf(d.wo, d.wi) + (1 - p) * cosineHemispherePdf(d.wi.z);
}

std::optional<BSDFSample> CoatedDiffuseBxDF::sample(const Vec3& woIn, float uc, Point2 u, TransportMode mode,
                                                    BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags) || woIn.z == 0) return std::nullopt;
    Upper d(woIn, woIn);
    const Vec3& wo = d.wo;
    float p = topProbability(wo);
    if (p < 0) return std::nullopt;
    BSDFSample s;
    if (uc < p && coat_.smooth()) {
        s = specularSample(wo, RGB(coat_.albedo(wo)), p);
    } else {
        Vec3 wi;
        if (uc < p) {
            if (!coat_.sample(wo, u, &wi)) return std::nullopt;
            s.flags = kBxDFGlossyReflection;
        } else {
            wi = sampleCosineHemisphere(u);
            s.flags = kBxDFDiffuseReflection;
        }
        s.wi = wi;
        s.f = f(wo, wi, mode);
        s.pdf = pdf(wo, wi, mode, sampleFlags);
        if (s.pdf == 0) return std::nullopt;
    }
    if (d.flip) s.wi = -s.wi;
    return s;
}

// ---- CoatedConductorBxDF ----

CoatedConductorBxDF::CoatedConductorBxDF(const DielectricCoat& coat, const TrowbridgeReitz& conductor,
                                         const RGB& conductorEta, const RGB& conductorK, float thickness,
                                         const RGB& albedo)
    : coat_(coat), sigma_(slabSigma(thickness, albedo)) {
    float eta = coat_.eta();
    eta_ = conductorEta / eta;
    k_ = conductorK / eta;
    // Blur of the two passes through a rough coat, added to the base's slope variance (see coated.h).
    float spread = coat_.smooth() ? 0.f : 0.5f * sqr(1 - 1 / eta);
    float ax = std::sqrt(sqr(conductor.alphaX()) + spread * sqr(coat_.distrib().alphaX()));
    float ay = std::sqrt(sqr(conductor.alphaY()) + spread * sqr(coat_.distrib().alphaY()));
    base_ = TrowbridgeReitz(ax, ay);
    baseAlphaIso_ = std::sqrt(ax * ay);
    coatAlphaIso_ = coat_.smooth() ? 0.f : std::sqrt(coat_.distrib().alphaX() * coat_.distrib().alphaY());

    // Trapped light: only a glossy base under a reflecting coat sends light back that a delta would not.
    hasTrap_ = !base_.effectivelySmooth() && coat_.hasReflection();
    if (!hasTrap_) return;
    RGB H = cosineAverage(coat_, [&](const Vec3& w) { return h(w); }) * kPi;
    RGB t, r;
    coat_.diffuseTransport(sigma_, &t, &r);
    RGB a2, fbar;  // cosine-weighted averages inside: A^2 (down and up again) and the metal's Fresnel
    const GaussLegendre& gl = gaussLegendre16();
    for (size_t i = 0; i < gl.x.size(); ++i) {
        float nu = gl.x[i], w = 2 * nu * gl.w[i];
        RGB A = attenuation(nu);
        a2 += A * A * w;
        fbar += frComplex(nu, eta_, k_) * w;
    }
    for (int c = 0; c < 3; ++c) {
        float denom = 1 - fbar[c] * r[c];
        float e = denom > 0 ? a2[c] * fbar[c] * t[c] / denom : 0.f;
        trapEscape_[c] = H[c] > 0 ? e : 0.f;
        trapScale_[c] = H[c] > 0 ? e / H[c] : 0.f;
    }
}

unsigned CoatedConductorBxDF::flags() const {
    bool topRough = coat_.hasReflection() && !coat_.smooth();
    bool topDelta = coat_.hasReflection() && coat_.smooth();
    bool baseDelta = base_.effectivelySmooth();
    unsigned f = kBxDFReflection;
    if (topDelta || baseDelta) f |= kBxDFSpecular;
    if (topRough || !baseDelta) f |= kBxDFGlossy;
    return f;
}

RGB CoatedConductorBxDF::attenuation(float muIn) const { return expNegative(sigma_, muIn); }

RGB CoatedConductorBxDF::specularBase(const Vec3& wo) const {
    Vec3 wIn;
    if (!coat_.toInside(wo, &wIn)) return {};
    float rho = coat_.albedo(wo);
    RGB A = attenuation(wIn.z), Fc = frComplex(wIn.z, eta_, k_);
    RGB out;
    for (int c = 0; c < 3; ++c) {
        float a2f = A[c] * A[c] * Fc[c];
        out[c] = sqr(1 - rho) * a2f / (1 - rho * a2f);
    }
    return out;
}

RGB CoatedConductorBxDF::glossyBase(const Vec3& wo, const Vec3& wi) const {
    Vec3 woIn, wiIn;
    if (!coat_.toInside(wo, &woIn) || !coat_.toInside(wi, &wiIn)) return {};
    Vec3 wm = normalize(woIn + wiIn);
    RGB Fc = frComplex(dot(woIn, wm), eta_, k_);
    float fc = base_.D(wm) * base_.G(woIn, wiIn) / (4 * woIn.z * wiIn.z);
    float eta = coat_.eta();
    float transmit = (1 - coat_.albedo(wo)) * (1 - coat_.albedo(wi)) / (eta * eta);
    return Fc * attenuation(woIn.z) * attenuation(wiIn.z) * (fc * transmit);
}

float CoatedConductorBxDF::glossyBasePdf(const Vec3& wo, const Vec3& wi) const {
    Vec3 woIn, wiIn;
    if (!coat_.toInside(wo, &woIn) || !coat_.toInside(wi, &wiIn)) return 0;
    Vec3 wm = normalize(woIn + wiIn);
    float pdfIn = base_.pdf(woIn, wm) / (4 * absDot(woIn, wm));
    // Solid angle inside vs outside: mu dw = eta^2 mu' dw'.
    float eta = coat_.eta();
    return pdfIn * wi.z / (eta * eta * wiIn.z);
}

RGB CoatedConductorBxDF::h(const Vec3& w) const {
    Vec3 wIn;
    if (!coat_.toInside(w, &wIn)) return {};
    float trapped = coat_.tables().trapped(wIn.z, baseAlphaIso_, coatAlphaIso_);
    return attenuation(wIn.z) * frComplex(wIn.z, eta_, k_) * ((1 - coat_.albedo(w)) * trapped);
}

RGB CoatedConductorBxDF::trappedAlbedo(const Vec3& wo) const {
    if (!hasTrap_) return {};
    return trapEscape_ * h(wo.z < 0 ? -wo : wo);  // int (e / H) h(wo) h(wi) cos dwi = e h(wo)
}

CoatedConductorBxDF::LobeWeights CoatedConductorBxDF::lobeWeights(const Vec3& wo) const {
    LobeWeights lw;
    lw.top = coat_.albedo(wo);
    Vec3 wIn;
    if (coat_.toInside(wo, &wIn)) {
        RGB A = attenuation(wIn.z);
        lw.base = sqr(1 - coat_.albedo(wo)) * (A * A * frComplex(wIn.z, eta_, k_)).average();
        if (hasTrap_) lw.trap = (trapEscape_ * h(wo)).average();
    }
    float sum = lw.top + lw.base + lw.trap;
    if (!(sum > 0)) return LobeWeights();
    lw.top /= sum;
    lw.base /= sum;
    lw.trap /= sum;
    return lw;
}

RGB CoatedConductorBxDF::f(const Vec3& woIn, const Vec3& wiIn, TransportMode) const {
    Upper d(woIn, wiIn);
    if (d.wo.z == 0 || d.wi.z <= 0) return {};
    RGB result(coat_.f(d.wo, d.wi));
    if (!base_.effectivelySmooth()) result += glossyBase(d.wo, d.wi);
    if (hasTrap_) result += trapScale_ * h(d.wo) * h(d.wi);
    return result;
}

float CoatedConductorBxDF::pdf(const Vec3& woIn, const Vec3& wiIn, TransportMode,
                               BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags)) return 0;
    Upper d(woIn, wiIn);
    if (d.wo.z == 0 || d.wi.z <= 0) return 0;
    LobeWeights lw = lobeWeights(d.wo);
    float result = lw.top * coat_.pdf(d.wo, d.wi);
    if (!base_.effectivelySmooth()) result += lw.base * glossyBasePdf(d.wo, d.wi);
    if (hasTrap_) result += lw.trap * cosineHemispherePdf(d.wi.z);
    return result;
}

std::optional<BSDFSample> CoatedConductorBxDF::sample(const Vec3& woIn, float uc, Point2 u, TransportMode mode,
                                                      BxDFReflTransFlags sampleFlags) const {
    if (!allowsReflection(sampleFlags) || woIn.z == 0) return std::nullopt;
    Upper d(woIn, woIn);
    const Vec3& wo = d.wo;
    LobeWeights lw = lobeWeights(wo);
    if (lw.top + lw.base + lw.trap <= 0) return std::nullopt;
    bool topDelta = coat_.hasReflection() && coat_.smooth(), baseDelta = base_.effectivelySmooth();
    bool pickTop = uc < lw.top, pickBase = !pickTop && uc < lw.top + lw.base;
    BSDFSample s;
    if (topDelta && baseDelta) {
        // Both deltas point to the mirror direction: one lobe carrying their sum (no trapped light then).
        s = specularSample(wo, RGB(coat_.albedo(wo)) + specularBase(wo), 1);
    } else if (pickTop && topDelta) {
        s = specularSample(wo, RGB(coat_.albedo(wo)), lw.top);
    } else if (pickBase && baseDelta) {
        s = specularSample(wo, specularBase(wo), lw.base);
    } else {
        Vec3 wi;
        if (pickTop) {
            if (!coat_.sample(wo, u, &wi)) return std::nullopt;
        } else if (pickBase) {
            Vec3 woInside, wiInside;
            if (!coat_.toInside(wo, &woInside)) return std::nullopt;
            wiInside = reflect(woInside, base_.sampleWm(woInside, u));
            if (wiInside.z <= 0 || !coat_.toOutside(wiInside, &wi)) return std::nullopt;
        } else {
            wi = sampleCosineHemisphere(u);
        }
        s.wi = wi;
        s.f = f(wo, wi, mode);
        s.pdf = pdf(wo, wi, mode, sampleFlags);
        s.flags = kBxDFGlossyReflection;
        if (s.pdf == 0) return std::nullopt;
    }
    if (d.flip) s.wi = -s.wi;
    return s;
}

}  // namespace lc
