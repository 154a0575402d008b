#include "host/lights/point_light.h"

#include "base/sampling.h"
#include "host/lights/light_util.h"

namespace lc {

PointLight::PointLight(const Transform& renderFromLight, const RGB& I, float scale)
    : pos_(renderFromLight.applyPoint(Point3(0.f))), I_(I), scale_(scale) {}

// Power of an isotropic source: intensity integrated over the sphere of directions.
RGB PointLight::phi() const { return 4 * kPi * scale_ * I_; }

std::optional<LightLiSample> PointLight::sampleLi(const LightSampleContext& ctx, Point2 u) const {
    float d2 = distanceSquared(pos_, ctx.p);
    if (!(d2 > 0)) return std::nullopt;
    LightLiSample s;
    s.wi = (pos_ - ctx.p) / std::sqrt(d2);
    s.L = intensity() / d2;  // inverse-square falloff of intensity to irradiance-like radiance
    s.pdf = 1;
    s.pLight = pos_;
    s.isDeltaLight = true;
    return s;
}

std::optional<LightLeSample> PointLight::sampleLe(Point2 u1, Point2 u2, float time) const {
    LightLeSample s;
    s.ray.o = pos_;
    s.ray.d = sampleUniformSphere(u1);
    s.ray.time = time;
    s.L = intensity();
    s.pdfPos = 1;
    s.pdfDir = uniformSpherePdf();
    return s;
}

std::string PointLight::toString() const {
    return "[ PointLight position: " + formatVec(pos_) + " I: " + formatRGB(I_) +
           " scale: " + formatFloat(scale_) + " ]";
}

}  // namespace lc
