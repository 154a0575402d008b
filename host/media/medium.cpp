#include "host/media/medium.h"

#include <cmath>

#include "base/sampling.h"

namespace lc {

float HGPhaseFunction::p(const Vec3& wo, const Vec3& wi) const {
    // pbrt-v4 convention: both directions point away from the point, so forward scattering is dot = -1.
    float cosTheta = dot(wo, wi);
    float denom = 1 + g * g + 2 * g * cosTheta;
    return kInv4Pi * (1 - g * g) / (denom * safeSqrt(denom));
}

Vec3 HGPhaseFunction::sample(const Vec3& wo, Point2 u, float* pdf) const {
    float cosTheta;
    if (std::abs(g) < 1e-3f)
        cosTheta = 1 - 2 * u.x;
    else
        cosTheta = -1 / (2 * g) * (1 + g * g - sqr((1 - g * g) / (1 + g - 2 * g * u.x)));
    float sinTheta = safeSqrt(1 - cosTheta * cosTheta);
    float phi = 2 * kPi * u.y;
    Frame f = Frame::fromZ(wo);
    Vec3 wi = f.fromLocal(sphericalDirection(sinTheta, cosTheta, phi));
    *pdf = p(wo, wi);
    return wi;
}

std::optional<MediumScatter> HomogeneousMedium::sample(const Ray& ray, float tMax, RNG& rng, RGB* weight) const {
    float len = length(ray.d);
    float dMax = tMax * len;  // distance in render units
    // Pick a channel uniformly, sample its exponential; the pdf is the average over channels (MIS).
    int c = std::min(2, int(rng.uniform() * 3));
    float sc = sigmaT_[c];
    float d = sc > 0 ? -std::log(1 - rng.uniform()) / sc : kInfinity;
    if (d < dMax) {
        RGB tr = rgbExp(sigmaT_ * -d);
        float pdf = (sigmaT_ * tr).average();
        *weight = pdf > 0 ? sigmaS_ * tr / pdf : RGB(0.f);
        return MediumScatter{d / len, *weight, phase_};
    }
    RGB tr = std::isinf(dMax) ? RGB(sigmaT_.r > 0 ? 0.f : 1.f, sigmaT_.g > 0 ? 0.f : 1.f, sigmaT_.b > 0 ? 0.f : 1.f)
                              : rgbExp(sigmaT_ * -dMax);
    float pNone = tr.average();
    *weight = pNone > 0 ? tr / pNone : RGB(0.f);
    return std::nullopt;
}

RGB HomogeneousMedium::transmittance(const Ray& ray, float tMax, RNG&) const {
    float d = tMax * length(ray.d);
    if (std::isinf(d)) return RGB(sigmaT_.r > 0 ? 0.f : 1.f, sigmaT_.g > 0 ? 0.f : 1.f, sigmaT_.b > 0 ? 0.f : 1.f);
    return rgbExp(sigmaT_ * -d);
}

std::string HomogeneousMedium::toString() const {
    auto s = [](const RGB& c) {
        return "[" + std::to_string(c.r) + " " + std::to_string(c.g) + " " + std::to_string(c.b) + "]";
    };
    return "homogeneous sigma_a " + s(sigmaA_) + " sigma_s " + s(sigmaS_) + " g " + std::to_string(phase_.g);
}

std::shared_ptr<Medium> createMedium(const std::string& type, const ParameterDictionary& params,
                                     const Transform& renderFromMedium, const FileLoc& loc) {
    (void)renderFromMedium;  // a homogeneous medium does not depend on its placement
    if (type == "homogeneous") {
        if (params.has("preset"))
            errorAt(params.locationOf("preset"), "named medium presets are not supported; give sigma_a and sigma_s");
        RGB sigmaA = params.getOneRGB("sigma_a", RGB(1.f), SpectrumType::Unbounded);
        RGB sigmaS = params.getOneRGB("sigma_s", RGB(1.f), SpectrumType::Unbounded);
        float scale = params.getOneFloat("scale", 1.f);
        float g = params.getOneFloat("g", 0.f);
        if (!(scale >= 0) || !std::isfinite(scale)) errorAt(params.locationOf("scale"), "\"scale\" must be >= 0");
        if (!(g > -1 && g < 1)) errorAt(params.locationOf("g"), "\"g\" must lie in (-1, 1)");
        RGB le = params.getOneRGB("Le", RGB(0.f), SpectrumType::Illuminant);
        float leScale = params.getOneFloat("Lescale", 1.f);
        if (!(le * leScale).isBlack())
            errorAt(params.locationOf("Le"), "emissive media are not supported yet (\"Le\" must be 0)");
        return std::make_shared<HomogeneousMedium>(sigmaA * scale, sigmaS * scale, g);
    }
    if (type == "uniformgrid" || type == "rgbgrid" || type == "nanovdb" || type == "cloud")
        errorAt(loc, "medium type \"" + type + "\" is not supported yet (supported: homogeneous)");
    errorAt(loc, "unknown medium type \"" + type + "\" (supported: homogeneous)");
}

}  // namespace lc
