#include "host/lights/diffuse_area_light.h"

#include <cmath>
#include <utility>

#include "base/sampling.h"
#include "host/lights/light_util.h"

namespace lc {

DiffuseAreaLight::DiffuseAreaLight(std::shared_ptr<const Shape> shape, size_t primitive, const RGB& L, float scale,
                                   bool twoSided, std::shared_ptr<const FloatTexture> alpha)
    : shape_(std::move(shape)),
      prim_(primitive),
      L_(L),
      scale_(scale),
      twoSided_(twoSided),
      alpha_(std::move(alpha)) {
    area_ = shape_->area(prim_);
}

inline RGB DiffuseAreaLight::emitted(const Point3& p, const Normal3& n, Point2 uv, const Vec3& w) const {
    if (!twoSided_ && !(dot(n, w) > 0)) return {};
    if (alpha_ && inHole(p, n, uv)) return {};
    return L_ * scale_;
}

RGB DiffuseAreaLight::L(const Point3& p, const Normal3& n, Point2 uv, const Vec3& w) const {
    return emitted(p, n, uv, w);
}

// Out of line, so that L() stays small enough to inline where no mask is set.
bool DiffuseAreaLight::inHole(const Point3& p, const Normal3& n, Point2 uv) const {
    return alphaMasked(alpha_->evaluate(TextureEvalContext{p, n, uv}), alphaPointKey(p));
}

// A Lambertian emitter's exitance is pi L per unit area and side.
RGB DiffuseAreaLight::phi() const { return kPi * (twoSided_ ? 2.f : 1.f) * area_ * scale_ * L_; }

// The sample is built in the returned object and every path returns that object: copying a returned
// temporary into the optional would store it in 16-byte pieces that straddle the fields, which the caller's
// field loads then wait on (store-forwarding stalls).
std::optional<LightLiSample> DiffuseAreaLight::sampleLi(const LightSampleContext& ctx, Point2 u) const {
    std::optional<LightLiSample> s;
    std::optional<ShapeSample> ss = shape_->sampleFrom(prim_, ctx.p, u);
    if (!ss || !(ss->pdf > 0)) return s;
    Vec3 wi = ss->wi;  // the library's shapes give it; others may leave it zero
    if (wi == Vec3(0.f)) {
        Vec3 d = ss->p - ctx.p;
        float d2 = lengthSquared(d);
        if (!(d2 > 0)) return s;
        wi = d / std::sqrt(d2);
    }
    RGB Le = emitted(ss->p, ss->n, ss->uv, -wi);
    if (Le.isBlack()) return s;
    s.emplace();
    s->L = Le;
    s->wi = wi;
    s->pdf = ss->pdf;
    s->pLight = ss->p;
    s->nLight = ss->n;
    return s;
}

float DiffuseAreaLight::pdfLi(const LightSampleContext& ctx, const Vec3& wi, const SurfaceInteraction* hit) const {
    if (!hit) return 0;
    return shape_->pdfFrom(prim_, ctx.p, hit->p, hit->ng);
}

std::optional<LightLeSample> DiffuseAreaLight::sampleLe(Point2 u1, Point2 u2, float time) const {
    ShapeSample ss = shape_->sampleArea(prim_, u1);
    if (!(ss.pdf > 0)) return std::nullopt;
    // Cosine-weighted about the normal; two-sided lights first pick a side with probability 1/2 and reuse u2.x.
    Vec3 wLocal;
    float pdfDir;
    if (twoSided_) {
        bool front = u2.x < 0.5f;
        u2.x = std::min(front ? 2 * u2.x : 2 * (u2.x - 0.5f), 0x1.fffffep-1f);
        wLocal = sampleCosineHemisphere(u2);
        if (!front) wLocal.z = -wLocal.z;
        pdfDir = cosineHemispherePdf(std::abs(wLocal.z)) / 2;
    } else {
        wLocal = sampleCosineHemisphere(u2);
        pdfDir = cosineHemispherePdf(wLocal.z);
    }
    if (!(pdfDir > 0)) return std::nullopt;
    Vec3 w = Frame::fromZ(ss.n).fromLocal(wLocal);
    LightLeSample s;
    s.ray.o = offsetRayOrigin(ss.p, ss.n, w);
    s.ray.d = w;
    s.ray.time = time;
    s.L = L(ss.p, ss.n, ss.uv, w);
    s.n = ss.n;
    s.pdfPos = ss.pdf;
    s.pdfDir = pdfDir;
    return s;
}

std::string DiffuseAreaLight::toString() const {
    return "[ DiffuseAreaLight L: " + formatRGB(L_) + " scale: " + formatFloat(scale_) +
           " twosided: " + (twoSided_ ? "true" : "false") + " area: " + formatFloat(area_) +
           " primitive: " + std::to_string(prim_) + " shape: " + shape_->toString() + " ]";
}

}  // namespace lc
