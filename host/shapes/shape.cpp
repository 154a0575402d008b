// Default solid-angle sampling of shapes: area sampling converted to solid angle (pbrt-v4 section 6.1.4).
#include "host/shapes/shape.h"

#include <cmath>

namespace lc {

float Shape::pdfArea(size_t prim, const Point3& /*p*/) const {
    float a = area(prim);
    return a > 0 ? 1 / a : 0.f;
}

std::optional<ShapeSample> Shape::sampleFrom(size_t prim, const Point3& ref, Point2 u) const {
    ShapeSample ss = sampleArea(prim, u);
    if (!toSolidAngle(ref, &ss)) return std::nullopt;
    return ss;
}

float Shape::solidAnglePdf(float pdfArea, const Point3& ref, const Point3& pHit, const Normal3& nHit) {
    Vec3 wi = pHit - ref;
    float d2 = lengthSquared(wi);
    if (!(d2 > 0)) return 0.f;
    wi /= std::sqrt(d2);
    float cosTheta = absDot(nHit, wi);
    if (!(cosTheta > 0)) return 0.f;
    float pdf = pdfArea * d2 / cosTheta;
    return std::isfinite(pdf) ? pdf : 0.f;
}

float Shape::pdfFrom(size_t prim, const Point3& ref, const Point3& pHit, const Normal3& nHit) const {
    return solidAnglePdf(pdfArea(prim, pHit), ref, pHit, nHit);
}

}  // namespace lc
