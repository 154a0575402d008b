#include "bounds/cube_map_bounds.h"

#include <algorithm>
#include <cmath>

namespace lc {

namespace {

// Face f's major axis m (f / 2) and its sign; a point (u, v) of the face in [-1, 1]^2 is the direction
// sign e_m + u e_a + v e_b with a = (m + 1) % 3, b = (m + 2) % 3.
struct Face {
    int m, a, b;
    double sign;
    explicit Face(int f) : m(f / 2), a((f / 2 + 1) % 3), b((f / 2 + 2) % 3), sign(f % 2 ? -1.0 : 1.0) {}
    void direction(double u, double v, double out[3]) const {
        out[m] = sign;
        out[a] = u;
        out[b] = v;
        double l = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
        for (int k = 0; k < 3; ++k) out[k] /= l;
    }
};

double component(const Point3& p, int k) { return k == 0 ? p.x : (k == 1 ? p.y : p.z); }

// Smallest |x| over [lo, hi].
double minAbs(double lo, double hi) { return lo <= 0 && hi >= 0 ? 0.0 : std::min(std::abs(lo), std::abs(hi)); }

// Texel column (or row) of face coordinate u in [-1, 1], clamped to the face.
int texelOf(double u, int r) { return std::clamp(int(std::floor((u + 1) * 0.5 * r)), 0, r - 1); }

}  // namespace

CubeMapGeometry::CubeMapGeometry(int resolution) : r_(std::max(1, resolution)) {
    cones_.resize(size_t(texelCount()));
    halfAngles_.resize(cones_.size());
    sinHalf_.resize(cones_.size());
    for (int f = 0; f < 6; ++f) {
        Face face(f);
        for (int j = 0; j < r_; ++j)
            for (int i = 0; i < r_; ++i) {
                // The texel's directions are the convex cone of its 4 corners' (the face is a plane), and
                // {v : cos(axis, v) >= c} is convex for c > 0, so the smallest corner cosine bounds them all.
                double corner[4][3], axis[3] = {0, 0, 0};
                for (int k = 0; k < 4; ++k) {
                    double u = -1 + 2.0 * (i + (k & 1)) / r_, v = -1 + 2.0 * (j + (k >> 1)) / r_;
                    face.direction(u, v, corner[k]);
                }
                face.direction(-1 + (2.0 * i + 1) / r_, -1 + (2.0 * j + 1) / r_, axis);
                double cosMin = 1;
                for (int k = 0; k < 4; ++k)
                    cosMin = std::min(cosMin, axis[0] * corner[k][0] + axis[1] * corner[k][1] +
                                                  axis[2] * corner[k][2]);
                // Rounded outward by 1e-6 for the float axis.
                DirectionCone& c = cones_[size_t(texelIndex(f, i, j))];
                c.axis = Vec3(float(axis[0]), float(axis[1]), float(axis[2]));
                c.cosHalfAngle = float(cosMin - 1e-6);
                halfAngles_[size_t(texelIndex(f, i, j))] = float(std::acos(std::clamp(cosMin - 1e-6, -1.0, 1.0)));
                double c2 = std::clamp(cosMin - 1e-6, -1.0, 1.0);
                sinHalf_[size_t(texelIndex(f, i, j))] = float(std::sqrt(1 - c2 * c2) + 1e-7);
            }
    }
}

namespace {
// The largest cosine between direction d (unit) and the directions of a cone (axis a, half-angle beta):
// 1 inside, else cos(theta - beta) = cos theta cos beta + sin theta sin beta.
float maxCosToCone(const Vec3& d, const DirectionCone& c, float sinHalf) {
    float cosTheta = std::clamp(dot(d, c.axis), -1.f, 1.f);
    if (cosTheta >= c.cosHalfAngle) return 1.f;
    return cosTheta * c.cosHalfAngle + std::sqrt(std::max(0.f, 1 - cosTheta * cosTheta)) * sinHalf;
}
}  // namespace

void CubeMapGeometry::fillFromLobes(const MaterialLobes& lobes, const Vec3& woLocal, const Frame& shadingFrame,
                                    float* texels) const {
    if (lobes.microfacetCount == 0) {
        // Lambertian parts only: materialBound's diffuse terms (rho / pi times the largest |cos| on each side),
        // in closed form per texel; the cosines are raised by 1e-5 for the float frame and products (never below
        // materialBound: CubeMap.LambertianClosedFormAgreesWithMaterialBound).
        if (woLocal.z == 0) {
            for (int t = 0; t < texelCount(); ++t) texels[t] = lobes.otherMax;
            return;
        }
        Vec3 up = normalize(woLocal.z > 0 ? shadingFrame.z : -shadingFrame.z);
        float r = lobes.diffuseReflectance * kInvPi, tr = lobes.diffuseTransmittance * kInvPi;
        for (int t = 0; t < texelCount(); ++t) {
            const DirectionCone& c = cones_[size_t(t)];
            float sinHalf = sinHalf_[size_t(t)];
            float v = lobes.otherMax;
            if (r > 0) v += r * std::min(1.f, std::max(0.f, maxCosToCone(up, c, sinHalf)) + 1e-5f);
            if (tr > 0) v += tr * std::min(1.f, std::max(0.f, maxCosToCone(-up, c, sinHalf)) + 1e-5f);
            texels[t] = v * (1 + 1e-5f);
        }
        return;
    }
    for (int t = 0; t < texelCount(); ++t) {
        const DirectionCone& c = cones_[size_t(t)];
        // Widened by ~1e-6 rad more for the rounding of the frame change (as the lightcut's directional bound).
        DirectionCone local{shadingFrame.toLocal(c.axis), c.cosHalfAngle - 2e-6f};
        texels[t] = materialBound(lobes, woLocal, local);
    }
}

void CubeMapGeometry::maxInto(float* dst, const float* src) const {
    for (int t = 0; t < texelCount(); ++t) dst[t] = std::max(dst[t], src[t]);
}

float CubeMapGeometry::boundOverAll(const float* texels) const {
    float m = 0;
    for (int t = 0; t < texelCount(); ++t) m = std::max(m, texels[t]);
    return m;
}

float CubeMapGeometry::boundOverVectors(const float* texels, const Bounds3& vectors) const {
    if (vectors.empty()) return 0.f;
    bool holdsOrigin = vectors.pMin.x <= 0 && vectors.pMax.x >= 0 && vectors.pMin.y <= 0 &&
                       vectors.pMax.y >= 0 && vectors.pMin.z <= 0 && vectors.pMax.z >= 0;
    if (holdsOrigin) return boundOverAll(texels);
    float best = 0;
    for (int f = 0; f < 6; ++f) {
        Face face(f);
        // The major coordinate t = sign v_m over the box; the face holds the directions with t >= |v_a|, |v_b|.
        double t0 = face.sign * component(face.sign > 0 ? vectors.pMin : vectors.pMax, face.m);
        double t1 = face.sign * component(face.sign > 0 ? vectors.pMax : vectors.pMin, face.m);
        if (t1 <= 0) continue;
        double aLo = component(vectors.pMin, face.a), aHi = component(vectors.pMax, face.a);
        double bLo = component(vectors.pMin, face.b), bHi = component(vectors.pMax, face.b);
        // On the face t >= |v_a| and t >= |v_b|: the box's part there has t in [tMin, t1].
        double tMin = std::max({t0, minAbs(aLo, aHi), minAbs(bLo, bHi)});
        if (!(tMin > 0)) return boundOverAll(texels);  // (only when the box holds the origin)
        if (tMin > t1) continue;
        // u = v_a / t over [aLo, aHi] x [tMin, t1]: extremes at the corners; widened by 1e-6 for rounding.
        double uLo = (aLo < 0 ? aLo / tMin : aLo / t1) - 1e-6, uHi = (aHi > 0 ? aHi / tMin : aHi / t1) + 1e-6;
        double vLo = (bLo < 0 ? bLo / tMin : bLo / t1) - 1e-6, vHi = (bHi > 0 ? bHi / tMin : bHi / t1) + 1e-6;
        if (uLo > 1 || uHi < -1 || vLo > 1 || vHi < -1) continue;
        int i0 = texelOf(uLo, r_), i1 = texelOf(uHi, r_), j0 = texelOf(vLo, r_), j1 = texelOf(vHi, r_);
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) best = std::max(best, texels[texelIndex(f, i, j)]);
    }
    return best;
}

float CubeMapGeometry::boundOverCone(const float* texels, const DirectionCone& directions) const {
    if (directions.cosHalfAngle <= -1) return boundOverAll(texels);
    Vec3 axis = normalize(directions.axis);
    float half = std::acos(std::clamp(directions.cosHalfAngle, -1.f, 1.f));
    float best = 0;
    for (int t = 0; t < texelCount(); ++t) {
        // Two cones meet when the angle between their axes is at most the sum of their half-angles
        // (1e-5 rad of slack for the float acos).
        float between = std::acos(std::clamp(dot(axis, cones_[size_t(t)].axis), -1.f, 1.f));
        if (between <= half + halfAngles_[size_t(t)] + 1e-5f) best = std::max(best, texels[t]);
    }
    return best;
}

}  // namespace lc
