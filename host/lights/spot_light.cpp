#include "host/lights/spot_light.h"

#include "base/sampling.h"
#include "host/lights/light_util.h"

namespace lc {

float spotPowerPerIntensity(float cosFalloffStart, float cosFalloffEnd) {
    return 2 * kPi * ((1 - cosFalloffStart) + (cosFalloffStart - cosFalloffEnd) / 2);
}

SpotLight::SpotLight(const Transform& renderFromLight, const RGB& I, float scale, float totalWidthDeg,
                     float falloffStartDeg)
    : renderFromLight_(renderFromLight),
      lightFromRender_(inverse(renderFromLight)),
      pos_(renderFromLight.applyPoint(Point3(0.f))),
      I_(I),
      scale_(scale),
      cosFalloffEnd_(std::cos(radians(totalWidthDeg))),
      cosFalloffStart_(std::cos(radians(falloffStartDeg))) {}

RGB SpotLight::intensity(const Vec3& wLight) const {
    float c = cosTheta(normalize(wLight));
    return smoothStep(c, cosFalloffEnd_, cosFalloffStart_) * scale_ * I_;
}

RGB SpotLight::phi() const { return scale_ * spotPowerPerIntensity(cosFalloffStart_, cosFalloffEnd_) * I_; }

std::optional<LightLiSample> SpotLight::sampleLi(const LightSampleContext& ctx, Point2 u) const {
    float d2 = distanceSquared(pos_, ctx.p);
    if (!(d2 > 0)) return std::nullopt;
    Vec3 wi = (pos_ - ctx.p) / std::sqrt(d2);
    RGB L = intensity(lightFromRender_.applyVector(-wi)) / d2;
    if (L.isBlack()) return std::nullopt;
    LightLiSample s;
    s.L = L;
    s.wi = wi;
    s.pdf = 1;
    s.pLight = pos_;
    s.isDeltaLight = true;
    return s;
}

std::optional<LightLeSample> SpotLight::sampleLe(Point2 u1, Point2 u2, float time) const {
    // Uniform over the whole cone (out to cosFalloffEnd); the falloff weights L.
    if (!(cosFalloffEnd_ < 1)) return std::nullopt;
    Vec3 wLight = sampleUniformCone(u1, cosFalloffEnd_);
    LightLeSample s;
    s.ray.o = pos_;
    s.ray.d = normalize(renderFromLight_.applyVector(wLight));
    s.ray.time = time;
    s.L = intensity(wLight);
    s.pdfPos = 1;
    s.pdfDir = uniformConePdf(cosFalloffEnd_);
    return s;
}

std::string SpotLight::toString() const {
    return "[ SpotLight position: " + formatVec(pos_) +
           " axis: " + formatVec(normalize(renderFromLight_.applyVector(Vec3(0, 0, 1)))) + " I: " + formatRGB(I_) +
           " scale: " + formatFloat(scale_) + " cosFalloffStart: " + formatFloat(cosFalloffStart_) +
           " cosFalloffEnd: " + formatFloat(cosFalloffEnd_) + " ]";
}

}  // namespace lc
