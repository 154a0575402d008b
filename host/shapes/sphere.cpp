// Spheres (pbrt-v4 section 6.2), possibly clipped in z and phi.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "host/shapes/quadric.h"

namespace lc {

Sphere::Sphere(const Transform& renderFromObject, bool reverseOrientation, float radius, float zMin, float zMax,
               float phiMaxDegrees)
    : Quadric(renderFromObject, reverseOrientation), radius_(radius) {
    if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("sphere radius must be positive");
    zMin_ = clampf(std::min(zMin, zMax), -radius, radius);
    zMax_ = clampf(std::max(zMin, zMax), -radius, radius);
    thetaZMin_ = std::acos(clampf(zMin_ / radius, -1, 1));
    thetaZMax_ = std::acos(clampf(zMax_ / radius, -1, 1));
    phiMax_ = radians(clampf(phiMaxDegrees, 0, 360));
    full_ = zMin_ <= -radius && zMax_ >= radius && phiMaxDegrees >= 360;
    objectArea_ = double(phiMax_) * radius * (double(zMax_) - zMin_);

    bounds_ =
        renderFromObject.applyBounds(Bounds3(Point3(-radius, -radius, zMin_), Point3(radius, radius, zMax_)));
    center_ = renderFromObject.applyPoint(Point3(0, 0, 0));
    renderRadius_ = radius * scale_;
    if (similarity_) {
        area_ = float(objectArea_ * double(scale_) * scale_);
    } else {
        // Ellipsoid: integrate the area scale over the sphere (uniform in z and phi is uniform in area).
        const int nz = 128, nphi = 256;
        double sum = 0;
        for (int i = 0; i < nz; ++i)
            for (int j = 0; j < nphi; ++j) {
                float z = lerpf((i + 0.5f) / nz, zMin_, zMax_);
                float phi = (j + 0.5f) / nphi * phiMax_;
                float rz = safeSqrt(radius * radius - z * z);
                sum += areaScale(Normal3(rz * std::cos(phi), rz * std::sin(phi), z) / radius);
            }
        area_ = float(objectArea_ * sum / (double(nz) * nphi));
    }
}

bool Sphere::insideClip(const Vec3d& p) const {
    if (full_) return true;
    if (zMin_ > -radius_ && p.z < zMin_) return false;
    if (zMax_ < radius_ && p.z > zMax_) return false;
    if (phiMax_ < 2 * kPi) {
        double phi = std::atan2(p.y, p.x);
        if (phi < 0) phi += 2 * M_PI;
        if (phi > phiMax_) return false;
    }
    return true;
}

bool Sphere::intersectObject(const Vec3d& o, const Vec3d& d, double tMin, double tMax, double* tHit) const {
    double a = dot(d, d);
    if (!(a > 0)) return false;
    double b = 2 * dot(o, d);
    double r2 = double(radius_) * radius_;
    double c = dot(o, o) - r2;
    // Discriminant from the distance between the center and the ray's line, which stays accurate when the
    // ray passes far from the center or nearly tangentially (Haines et al., Ray Tracing Gems, chapter 7).
    Vec3d f = o - (b / (2 * a)) * d;
    double disc = 4 * a * (r2 - dot(f, f));
    if (disc < 0) return false;
    double root = std::sqrt(disc);
    double q = b < 0 ? -0.5 * (b - root) : -0.5 * (b + root);
    if (q == 0) return false;
    double t0 = q / a, t1 = c / q;
    if (t0 > t1) std::swap(t0, t1);
    for (double t : {t0, t1}) {
        if (!(t > tMin && t < tMax)) continue;
        if (!insideClip(o + t * d)) continue;
        *tHit = t;
        return true;
    }
    return false;
}

void Sphere::interactionAt(Point3 pObj, SurfaceInteraction* si) const {
    // Reproject onto the surface: the hit point computed from t carries rounding error.
    float len = length(pObj);
    pObj = len > 0 ? pObj * (radius_ / len) : Point3(0, 0, radius_);
    float phi = std::atan2(pObj.y, pObj.x);
    if (phi < 0) phi += 2 * kPi;
    float cosTheta = clampf(pObj.z / radius_, -1, 1);
    float theta = std::acos(cosTheta);
    float dTheta = thetaZMax_ - thetaZMin_;
    Point2 uv(phiMax_ > 0 ? phi / phiMax_ : 0.f, dTheta != 0 ? (theta - thetaZMin_) / dTheta : 0.f);
    float zRadius = std::sqrt(pObj.x * pObj.x + pObj.y * pObj.y);
    float cosPhi = zRadius > 0 ? pObj.x / zRadius : 1.f, sinPhi = zRadius > 0 ? pObj.y / zRadius : 0.f;
    float sinTheta = safeSqrt(1 - cosTheta * cosTheta);
    Vec3 dpdu(-phiMax_ * pObj.y, phiMax_ * pObj.x, 0);
    Vec3 dpdv = dTheta * Vec3(pObj.z * cosPhi, pObj.z * sinPhi, -radius_ * sinTheta);
    // At the poles dp/du vanishes: any tangent frame around the normal.
    if (!(lengthSquared(cross(dpdu, dpdv)) > 0)) coordinateSystem(pObj / radius_, &dpdu, &dpdv);
    fillInteraction(pObj, pObj / radius_, dpdu, dpdv, uv, si);
}

void Sphere::computeInteraction(unsigned /*primID*/, float /*u*/, float /*v*/, const Ray& ray, float tHit,
                                SurfaceInteraction* si) const {
    interactionAt(objectHit(ray, tHit), si);
}

ShapeSample Sphere::sampleArea(size_t /*prim*/, Point2 u) const {
    // Archimedes: z uniform in [zMin, zMax] and phi uniform is uniform by area on the sphere.
    float z = lerpf(u.x, zMin_, zMax_);
    float phi = u.y * phiMax_;
    float rz = safeSqrt(radius_ * radius_ - z * z);
    Point3 pObj(rz * std::cos(phi), rz * std::sin(phi), z);
    SurfaceInteraction si;
    interactionAt(pObj, &si);
    ShapeSample ss;
    ss.p = si.p;
    ss.n = si.ng;
    ss.uv = si.uv;
    ss.pdf = similarity_ ? 1 / area_ : float(1 / (objectArea_ * areaScale(pObj / radius_)));
    return ss;
}

float Sphere::pdfArea(size_t prim, const Point3& p) const {
    if (similarity_) return 1 / area_;
    return float(1 / (objectArea_ * areaScale(normalize(toObject(p)))));
}

bool Sphere::useConeSampling(const Point3& ref, float* sin2ThetaMax) const {
    if (!full_ || !similarity_) return false;
    float d2 = distanceSquared(ref, center_);
    float r2 = renderRadius_ * renderRadius_;
    if (!(d2 > r2)) return false;  // inside or on the sphere: area sampling
    *sin2ThetaMax = r2 / d2;
    return true;
}

static float oneMinusCosFromSin2(float sin2) {
    // 1 - cos = sin^2 / (1 + cos), without cancellation for small cones.
    return sin2 / (1 + safeSqrt(1 - sin2));
}

std::optional<ShapeSample> Sphere::sampleFrom(size_t prim, const Point3& ref, Point2 u) const {
    float sin2ThetaMax;
    if (!useConeSampling(ref, &sin2ThetaMax)) return Shape::sampleFrom(prim, ref, u);
    float oneMinusCosMax = oneMinusCosFromSin2(sin2ThetaMax);
    // Uniform direction in the cone (cos theta uniform in [cos theta_max, 1]), then the angle alpha at the
    // center between the axis toward ref and the first point the direction hits (pbrt-v4 section 6.2.4).
    float oneMinusCos = u.x * oneMinusCosMax;
    float cosTheta = 1 - oneMinusCos;
    float sin2Theta = oneMinusCos * (2 - oneMinusCos);
    float sinThetaMax = std::sqrt(sin2ThetaMax);
    float cosAlpha = sin2Theta / sinThetaMax + cosTheta * safeSqrt(1 - sin2Theta / sin2ThetaMax);
    cosAlpha = clampf(cosAlpha, -1, 1);
    float sinAlpha = safeSqrt(1 - cosAlpha * cosAlpha);
    Frame frame = Frame::fromZ(normalize(ref - center_));
    Vec3 w = frame.fromLocal(sphericalDirection(sinAlpha, cosAlpha, 2 * kPi * u.y));
    SurfaceInteraction si;
    interactionAt(toObject(center_ + renderRadius_ * w), &si);
    ShapeSample ss;
    ss.p = si.p;
    ss.n = si.ng;
    ss.uv = si.uv;
    ss.pdf = 1 / (2 * kPi * oneMinusCosMax);
    if (!std::isfinite(ss.pdf)) return std::nullopt;
    Vec3 d = ss.p - ref;
    float d2 = lengthSquared(d);
    if (!(d2 > 0)) return std::nullopt;
    ss.wi = d / std::sqrt(d2);
    return ss;
}

float Sphere::pdfFrom(size_t prim, const Point3& ref, const Point3& pHit, const Normal3& nHit) const {
    float sin2ThetaMax;
    if (!useConeSampling(ref, &sin2ThetaMax)) return Shape::pdfFrom(prim, ref, pHit, nHit);
    float pdf = 1 / (2 * kPi * oneMinusCosFromSin2(sin2ThetaMax));
    return std::isfinite(pdf) ? pdf : 0.f;
}

std::string Sphere::toString() const {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "Sphere[radius %g, z [%g, %g], phimax %g, area %g]", double(radius_),
                  double(zMin_), double(zMax_), double(degrees(phiMax_)), double(area_));
    return buf;
}

}  // namespace lc
