// Material-term bounds (Walter et al. 2005, "Lightcuts", section 4.1) for Lambertian and Trowbridge-Reitz
// microfacet lobes (pbrt-v4 book sections 9.6 and 9.7). Notation: after mirroring z so that wo is above the
// surface (the lobes are symmetric under z -> -z; the transmission eta is already relative to wo's side), n = +z,
// cos_o = wo.z > 0, eta' = the lobe's eta.
//
// Reflection: f |cos_i| = s D(h) G / (4 cos_o) (the cos_i cancels), bounded by
//   - D: for unit h, D(h) = 1 / (pi ax ay (1 + kx hx^2 + ky hy^2)^2), k = 1/alpha^2 - 1 (ggxDBound), so it is
//     bounded by lower bounds of hx^2, hy^2 and theta_h. theta_h is bounded below twice: (a) wi = R_h R_n r
//     with r = reflect(wo, n) and R_x the half-turn about x; two half-turns compose to a rotation by
//     2 angle(h, n), which moves r by at most that angle, so theta_h >= angle(r, wi) / 2; (b) h ~ wo + wi lies in
//     the box wo + B, B the bounding box of the unit directions (clipped to wi.z >= 0), whose cosines to the
//     axes are closed-form (they also give the ranges of hx^2, hy^2).
//   - G = 1 / (1 + Lambda(wo) + Lambda(wi)) <= 1 / (1 + Lambda(wo) + Lambda_min(wi)), Lambda exact for the one
//     wo, Lambda(wi) >= its isotropic value for amin at the largest cos_i of the set. G <= G1(wo) keeps the
//     bound finite at grazing wo: G1(wo) / cos_o -> 2 / (alpha sin_o).
// Transmission (wi below, pbrt-v4 9.7.5): H = wo + eta' wi, microfacet normal m = sigma H / |H| with sigma =
// sign(1 - eta') for every valid pair (the tangential parts of wo and eta' wi cancel, so H = (c_o - eta' c_i) m,
// c_o = wo.m, c_i = -wi.m, and c_o^2 - eta'^2 c_i^2 = 1 - eta'^2). With x = -wo.wi: |H|^2 = 1 + eta'^2 - 2 eta' x,
// c_o = sigma (1 - eta' x) / |H|, c_i = sigma (eta' - x) / |H|, so the pair is valid only for
// x >= min(eta', 1/eta') (the refraction cone around -wo), and with (wi.m + wo.m / eta')^2 = |H|^2 / eta'^2
//   f |cos_i| = s eta'^2 D(m) G c_o c_i / (cos_o |H|^2) = s eta'^2 D(m) G K(x) / cos_o,
//   K(x) = (eta' x - 1)(eta' - x) / |H|^4,
// which grows with x: K <= K(max x), exact for the set. K(1) = 1 / (eta' - 1)^2: unbounded as eta' -> 1.
// (s includes the transport's 1/eta'^2 for radiance, as the host's describeLobes sets it.)
// theta_m is bounded below by the box wo + eta' B (B clipped to wi.z <= 0 and to the refraction cone) and by
// a Lipschitz argument on refraction (transmissionBound).
#include "bounds/material_bounds.h"

#include "bounds/direction_math.h"
#include "bounds/fast_bounds.h"

namespace lc {

using namespace bdetail;

namespace {

// A set of unit directions in the shading frame, optionally mirrored in z.
class DirSet {
  public:
    enum class Kind { LocalBox, Cone, WorldBox, FastNegatedWorldBox };
    static DirSet localBox(const Bounds3& b) { return localBox(Box3d(b)); }
    static DirSet localBox(const Box3d& b) {
        DirSet s(Kind::LocalBox);
        s.box_ = b;
        return s;
    }
    static DirSet cone(const DirectionCone& c) {
        DirSet s(Kind::Cone);
        s.axis_ = normalize(V3d(c.axis));
        s.cosHalf_ = c.cosHalfAngle;
        return s;
    }
    static DirSet worldBox(const Bounds3& b, const Frame& f) {
        // Local coordinates M v exactly as Frame::toLocal defines them (rows f.x, f.y, f.z), without assuming
        // the float frame orthonormal: the set is the parallelepiped M B.
        DirSet s(Kind::WorldBox);
        s.box_ = Box3d(b);
        s.mapped_ = MappedBox(s.box_, V3d(f.x), V3d(f.y), V3d(f.z));
        return s;
    }
    // The directions -v / |v| for v in a world box given as a CosineBox (float, within kFastCosineSlack above
    // the exact values), in a frame that the caller has checked orthonormal to float rounding.
    static DirSet fastNegatedWorldBox(const CosineBox& b, const Frame& f) {
        DirSet s(Kind::FastNegatedWorldBox);
        s.fast_ = &b;
        s.frame_ = f;
        return s;
    }
    bool empty() const {
        if (kind_ == Kind::FastNegatedWorldBox) return fast_->empty();
        return kind_ != Kind::Cone && box_.empty();
    }
    void mirror() { mirrored_ = !mirrored_; }

    // Largest dot(a, w) over the set (a unit, shading frame).
    double maxCos(V3d a) const {
        if (mirrored_) a.z = -a.z;
        switch (kind_) {
            case Kind::LocalBox: return maxCosBox(box_, a);
            case Kind::Cone: return maxCosCone(axis_, cosHalf_, a);
            case Kind::WorldBox: return maxCosMapped(mapped_, a);
            case Kind::FastNegatedWorldBox: {
                // dot(a, M u) = dot(M^T a, u) for the orthonormal frame M; u = -v, so the axis is negated.
                Vec3 w = -(float(a.x) * frame_.x + float(a.y) * frame_.y + float(a.z) * frame_.z);
                return fast_->maxCos(normalize(w));
            }
        }
        return 1;
    }
    // Largest sign * w_k.
    double maxCosAxis(int k, double sign) const {
        if (kind_ == Kind::LocalBox) return maxCosBoxAxis(box_, k, (mirrored_ && k == 2) ? -sign : sign);
        V3d a;
        a[k] = sign;
        return maxCos(a);
    }
    // The bounding box of the set's unit directions, given its largest +z and -z components.
    Box3d unitBox(double upZ, double downZ) const {
        Box3d b;
        for (int k = 0; k < 2; ++k) {
            b.hi[k] = std::min(1.0, maxCosAxis(k, 1));
            b.lo[k] = std::max(-1.0, -maxCosAxis(k, -1));
        }
        b.hi.z = std::min(1.0, upZ);
        b.lo.z = std::max(-1.0, -downZ);
        return b;
    }

  private:
    explicit DirSet(Kind k) : kind_(k) {}
    Kind kind_;
    Box3d box_;
    V3d axis_{0, 0, 1};
    double cosHalf_ = -1;
    MappedBox mapped_;
    const CosineBox* fast_ = nullptr;
    Frame frame_;
    bool mirrored_ = false;
};

// Smith Lambda of the height-correlated GGX G, for alpha^2 and tan^2 theta.
double lambda(double alpha2, double tan2) { return 0.5 * (std::sqrt(1 + alpha2 * tan2) - 1); }

// Upper bound of G(wo, wi) for unit wo (z > 0) and every wi with |cos_i| <= cosIMax.
double smithGBound(const MaterialLobes::Microfacet& m, const V3d& wo, const Vec3& woFloat, double cosIMax) {
    double ax = m.alphaX, ay = m.alphaY, amin = std::min(ax, ay);
    double lo = 0;
    // The host computes tan^2(wo) in float and takes Lambda = 0 when it overflows: do the same.
    float t2f = tan2Theta(woFloat);
    if (std::isfinite(t2f)) lo = lambda(1, (ax * ax * wo.x * wo.x + ay * ay * wo.y * wo.y) / (wo.z * wo.z));
    double li = cosIMax >= 1 ? 0 : lambda(amin * amin, (1 - cosIMax * cosIMax) / (cosIMax * cosIMax));
    // 1e-5 of slack for the host's float evaluation of Lambda.
    return 1 / (1 + (lo + li) * (1 - 1e-5));
}

// Ranges of the unit microfacet normal h = sigma H / |H| over H in a box: the largest h.z and the ranges of
// h.x^2 and h.y^2 (closed-form axis-aligned cosines).
struct NormalRange {
    double cosMax = 1;
    double x2lo = 0, x2hi = 1, y2lo = 0, y2hi = 1;
};

NormalRange normalRange(const Box3d& hb, double sigma) {
    NormalRange r;
    r.cosMax = std::min(1.0, maxCosBoxAxis(hb, 2, sigma));
    auto squares = [&](int k, double* lo2, double* hi2) {
        double hi = std::min(1.0, maxCosBoxAxis(hb, k, sigma)), lo = std::max(-1.0, -maxCosBoxAxis(hb, k, -sigma));
        *lo2 = lo > 0 ? lo * lo : (hi < 0 ? hi * hi : 0.0);
        *hi2 = std::max(lo * lo, hi * hi);
    };
    squares(0, &r.x2lo, &r.x2hi);
    squares(1, &r.y2lo, &r.y2hi);
    return r;
}

// Upper bound of D(h) over the normals of the range. For unit h, hz^2 = 1 - hx^2 - hy^2 turns pbrt-v4 eq. 9.16
// into D(h) = 1 / (pi ax ay (1 + kx hx^2 + ky hy^2)^2), k = 1 / alpha^2 - 1: the bound takes the smallest
// Q = kx X + ky Y over X = hx^2, Y = hy^2 in their ranges with 1 - cosMax^2 <= X + Y <= 1, attained at a vertex
// of that polygon. Isotropic lobes reduce to D decreasing in theta_h; anisotropic ones keep their narrow axis.
double ggxDBound(const MaterialLobes::Microfacet& m, const NormalRange& r) {
    double ax = m.alphaX, ay = m.alphaY, amax = std::max(ax, ay);
    double kx = 1 / (ax * ax) - 1, ky = 1 / (ay * ay) - 1;
    double sLo = 1 - r.cosMax * r.cosMax, sHi = 1;
    double q = std::numeric_limits<double>::infinity();
    // Points just outside the polygon only lower the minimum: the 1e-12 slack is conservative.
    auto consider = [&](double X, double Y) {
        if (X + Y >= sLo - 1e-12 && X + Y <= sHi + 1e-12) q = std::min(q, kx * X + ky * Y);
    };
    const double xs[2] = {r.x2lo, r.x2hi}, ys[2] = {r.y2lo, r.y2hi};
    for (double X : xs)
        for (double Y : ys) consider(X, Y);
    for (double sum : {sLo, sHi}) {
        for (double X : xs)
            if (sum - X >= r.y2lo && sum - X <= r.y2hi) consider(X, sum - X);
        for (double Y : ys)
            if (sum - Y >= r.x2lo && sum - Y <= r.x2hi) consider(sum - Y, Y);
    }
    if (std::isinf(q))  // empty polygon (rounding): the rectangle alone is a relaxation
        for (double X : xs)
            for (double Y : ys) q = std::min(q, kx * X + ky * Y);
    // For any unit h, 1 + Q >= min(1, 1 / amax^2).
    double den = std::max(1 + q, std::min(1.0, 1 / (amax * amax)));
    return 1 / (kPi * ax * ay * den * den);
}

double reflectionBound(const MaterialLobes::Microfacet& m, const V3d& wo, const Vec3& woFloat, const DirSet& s,
                       double cosUp, const Box3d& unitUp) {
    if (!(cosUp > 0)) return 0;
    // (b) h ~ wo + wi inside the box wo + B.
    NormalRange nr = normalRange(Box3d(wo + unitUp.lo, wo + unitUp.hi), 1);
    // (a) theta_h >= angle(r, wi) / 2, so cos theta_h <= cos(angle / 2) = sqrt((1 + cos angle) / 2).
    double cr = clampd(s.maxCos(V3d(-wo.x, -wo.y, wo.z)), -1, 1);
    nr.cosMax = std::min(nr.cosMax, std::sqrt(0.5 * (1 + cr)));
    if (!(nr.cosMax > 0)) return 0;
    return m.scale * ggxDBound(m, nr) * smithGBound(m, wo, woFloat, cosUp) / (4 * wo.z);
}

// The lobe under a coat of relative IOR eta > 1 (Microfacet::coatEta). Inside directions are
// R(w) = (w_x / eta, w_y / eta, sqrt(1 - (1 - w_z^2) / eta^2)), with cos theta' >= cos theta, so
// f cos_i <= f_lobe(R(wo), R(wi)) cos_i': the lobe's reflection bound over R(S), S the upper part of the set.
// R(S) lies in the box of the images of the bounds of S's unit box: each coordinate of R(w) is monotone in the
// same coordinate of w (z' increases with z >= 0). (Before, a cone: R is 1-Lipschitz on the upper hemisphere, so a
// cone of half-angle beta around an upper axis a maps into the cone of half-angle beta around R(a). That keeps
// the half-angle R shrinks by up to 1 / eta, which cost glossy lobes orders of magnitude: median 3.6x, p90 up to
// 1e8 at alpha = 1e-3, docs/bound-tests.md. Taking the smaller of both changed no quantile in the third digit;
// the cone is left for an empty box only.)
// Every R(w) also has z >= sqrt(1 - 1 / eta^2). The bound of f_lobe cos_i' then carries the factor
// max cos_i / cos_i' over the set, which increases with cos_i (d/dz z / z'(z) = (1 - 1 / eta^2) / z'^3 > 0): its
// value at the set's largest cos_i, 1 when the set reaches the normal, small for light near the horizon.
double coatedReflectionBound(const MaterialLobes::Microfacet& m, const V3d& wo, const DirSet& s, double cosUp,
                             const Box3d& unitUp) {
    if (!(cosUp > 0)) return 0;
    double eta = m.coatEta;
    auto refractZ = [eta](double z) { return std::sqrt(std::max(0.0, 1 - (1 - z * z) / (eta * eta))); };
    auto refractUp = [eta, &refractZ](const V3d& w) { return V3d(w.x / eta, w.y / eta, refractZ(w.z)); };
    double zMinIn = std::sqrt(1 - 1 / (eta * eta));
    V3d woIn = refractUp(wo);
    Vec3 woInFloat(float(woIn.x), float(woIn.y), float(woIn.z));
    MaterialLobes::Microfacet lobe = m;
    lobe.coatEta = 0;
    auto boundInside = [&](const DirSet& in) {
        double cosUpIn = std::min(1.0, in.maxCosAxis(2, 1));
        if (!(cosUpIn > 0)) return 0.0;
        Box3d unitIn = in.unitBox(cosUpIn, 1);
        unitIn.lo.z = std::max(unitIn.lo.z, zMinIn * (1 - 1e-9));
        if (unitIn.empty()) return 0.0;
        return reflectionBound(lobe, woIn, woInFloat, in, cosUpIn, unitIn);
    };
    // The box of R(unitUp), padded by 1e-12 for the double rounding of R.
    constexpr double kPad = 1e-12;
    Box3d refracted(V3d(unitUp.lo.x / eta - kPad, unitUp.lo.y / eta - kPad, refractZ(std::max(0.0, unitUp.lo.z)) - kPad),
                    V3d(unitUp.hi.x / eta + kPad, unitUp.hi.y / eta + kPad, refractZ(std::min(1.0, unitUp.hi.z)) + kPad));
    double bound;
    if (!refracted.empty()) {
        bound = boundInside(DirSet::localBox(refracted));
    } else {
        // The cone around the middle of the set's upper directions; when that middle is not above the surface
        // (or the set reaches its opposite), the cone of every inside direction.
        V3d mid = 0.5 * (unitUp.lo + unitUp.hi);
        DirectionCone inside{Vec3(0, 0, 1), roundDown(zMinIn)};
        if (mid.z > 0) {
            V3d a = normalize(mid);
            double cosBeta = clampd(-s.maxCos(-a), -1, 1);  // the smallest cos(a, w) over the set
            V3d ra = normalize(refractUp(a));
            // Rounded outward: the cone is used in float and its half-angle widened by ~1e-6 rad.
            if (cosBeta > -1)
                inside = {Vec3(float(ra.x), float(ra.y), float(ra.z)), float(std::max(-1.0, cosBeta - 1e-6))};
        }
        bound = boundInside(DirSet::cone(inside));
    }
    double cosRatio = std::min(1.0, cosUp / std::max(refractZ(cosUp), zMinIn)) * (1 + 1e-12);
    return bound * cosRatio;
}

double transmissionBound(const MaterialLobes::Microfacet& m, double etap, const V3d& wo, const Vec3& woFloat,
                         const DirSet& s, double cosDown, Box3d unitDown) {
    if (!(cosDown > 0)) return 0;
    if (etap == 1) return std::numeric_limits<double>::infinity();
    // A pair is valid only inside the refraction cone around -wo: x = -wo.wi >= kappa = min(eta', 1/eta')
    // (c_o >= 0 and c_i >= 0 with c_o = sigma (1 - eta' x) / |H|, c_i = sigma (eta' - x) / |H|).
    double kappa = std::min(etap, 1 / etap);
    double xMax = std::min(1.0, s.maxCos(-wo));
    if (!(xMax > kappa)) return 0;
    // Clip the unit box to the bounding box of that cone.
    for (int k = 0; k < 3; ++k) {
        V3d e;
        e[k] = 1;
        unitDown.hi[k] = std::min(unitDown.hi[k], maxCosCone(-wo, kappa, e));
        unitDown.lo[k] = std::max(unitDown.lo[k], -maxCosCone(-wo, kappa, -e));
    }
    if (unitDown.empty()) return 0;
    double sigma = etap < 1 ? 1 : -1, e2 = etap * etap;
    Box3d hb(wo + etap * unitDown.lo, wo + etap * unitDown.hi);
    NormalRange nr = normalRange(hb, sigma);
    if (etap > 1) {
        // Into the denser side, wi(m) = -wo / eta' + mu(c) m with c = wo.m, mu = c / eta' - c_i; along the
        // great circle from n to m, c > 0, |mu| <= sqrt(1 - 1/eta'^2) and |dmu/dc| <= 1/eta', so
        // |dwi| <= sqrt(mu^2 + (dmu/dc)^2 (1 - c^2)) |dm| <= |dm|: theta_m >= angle(wi, t), t = refract(wo, n).
        double sin2 = (1 - wo.z * wo.z) / e2;
        V3d t(-wo.x / etap, -wo.y / etap, -std::sqrt(std::max(0.0, 1 - sin2)));
        nr.cosMax = std::min(nr.cosMax, clampd(s.maxCos(normalize(t)), -1, 1));
    } else {
        // Out of the denser side the roles swap: wo = refract(wi, -m) into the denser side (ratio 1/eta' > 1),
        // so the same argument gives theta_m >= angle(wo, T(wi)), T(wi) = refract(wi, -n) = (-eta' wi_xy,
        // sqrt(1 - eta'^2 |wi_xy|^2)). T maps the unit box into the box tb.
        double z2lo = std::min(unitDown.lo.z * unitDown.lo.z, unitDown.hi.z * unitDown.hi.z);
        double z2hi = std::max(unitDown.lo.z * unitDown.lo.z, unitDown.hi.z * unitDown.hi.z);
        if (unitDown.lo.z <= 0 && unitDown.hi.z >= 0) z2lo = 0;
        double r2lo = std::max(0.0, 1 - std::min(1.0, z2hi)), r2hi = std::min(1.0, 1 - z2lo);
        Box3d tb(V3d(-etap * unitDown.hi.x, -etap * unitDown.hi.y, std::sqrt(std::max(0.0, 1 - e2 * r2hi))),
                 V3d(-etap * unitDown.lo.x, -etap * unitDown.lo.y, std::sqrt(std::max(0.0, 1 - e2 * r2lo))));
        nr.cosMax = std::min(nr.cosMax, clampd(maxCosBox(tb, wo), -1, 1));
    }
    if (!(nr.cosMax > 0)) return 0;
    // K = c_o c_i / |H|^2 = (eta' x - 1)(eta' - x) / |H|^4 depends on x = -wo.wi alone; on the valid range the
    // numerator is >= 0 with derivative |H|^2 > 0 and |H|^2 falls with x, so K <= K(xMax).
    double num = (etap * xMax - 1) * (etap - xMax), h2 = 1 + e2 - 2 * etap * xMax;
    // f carries no 1/eta'^2 here (MaterialLobes puts the transport's factor into scale): f |cos_i| =
    // s eta'^2 D G K / cos_o.
    double k = e2 * num / (h2 * h2);
    return m.scale * ggxDBound(m, nr) * smithGBound(m, wo, woFloat, cosDown) * k / wo.z;
}

float boundImpl(const MaterialLobes& lobes, const Vec3& woLocal, DirSet s) {
    double total = lobes.otherMax;
    if (woLocal.z == 0 || s.empty()) return roundUp(total);
    V3d wo = normalize(V3d(woLocal));
    if (wo.z < 0) {
        wo.z = -wo.z;
        s.mirror();
    }
    double cosUp = s.maxCosAxis(2, 1), cosDown = s.maxCosAxis(2, -1);
    if (lobes.diffuseReflectance > 0 && cosUp > 0) total += lobes.diffuseReflectance * kInvPi * cosUp;
    if (lobes.diffuseTransmittance > 0 && cosDown > 0) total += lobes.diffuseTransmittance * kInvPi * cosDown;
    if (lobes.microfacetCount > 0) {
        Box3d unit = s.unitBox(cosUp, cosDown), unitUp = unit, unitDown = unit;
        unitUp.lo.z = std::max(unitUp.lo.z, 0.0);
        unitDown.hi.z = std::min(unitDown.hi.z, 0.0);
        for (int i = 0; i < lobes.microfacetCount; ++i) {
            const MaterialLobes::Microfacet& m = lobes.microfacet[i];
            if (!(m.scale > 0)) continue;
            if (m.transmission) {
                // eta is already relative to wo's side, so the mirroring leaves it unchanged.
                total += transmissionBound(m, m.eta, wo, woLocal, s, cosDown, unitDown);
            } else if (m.coatEta > 1) {
                total += coatedReflectionBound(m, wo, s, cosUp, unitUp);
            } else {
                total += reflectionBound(m, wo, woLocal, s, cosUp, unitUp);
            }
        }
    }
    return roundUp(total);
}

}  // namespace

void MaterialLobes::addMicrofacet(const Microfacet& m) {
    if (microfacetCount < kMaxMicrofacet) {
        microfacet[microfacetCount++] = m;
        return;
    }
    for (int i = 0; i < microfacetCount; ++i) {
        Microfacet& o = microfacet[i];
        if (o.transmission != m.transmission || (m.transmission && o.eta != m.eta) || o.coatEta != m.coatEta)
            continue;
        // One isotropic lobe with alpha' <= every alpha dominates both: D_(ax,ay) <= amax^4 / (ax ay a'^2)
        // D_iso(a') (the anisotropic majorant, then D_a <= (a / a')^2 D_a' for a' <= a, as D_a = a^2 / (pi
        // (a^2 c^2 + s^2)^2)), and Lambda only shrinks with alpha, so G grows: the bound stays an upper bound.
        float a = std::min(std::min(o.alphaX, o.alphaY), std::min(m.alphaX, m.alphaY));
        auto grow = [a](const Microfacet& l) {
            double amax = std::max(l.alphaX, l.alphaY);
            return double(l.scale) * amax * amax * amax * amax / (double(l.alphaX) * l.alphaY * a * a);
        };
        float s = roundUp(grow(o) + grow(m));
        o.alphaX = o.alphaY = a;
        o.scale = s;
        return;
    }
    otherMax = kInfinity;
}

float materialBound(const MaterialLobes& lobes, const Vec3& woLocal, const DirectionCone& directions) {
    return boundImpl(lobes, woLocal, DirSet::cone(directions));
}

float materialBoundBox(const MaterialLobes& lobes, const Vec3& woLocal, const Bounds3& vectorsLocal) {
    return boundImpl(lobes, woLocal, DirSet::localBox(vectorsLocal));
}

float materialBoundBox(const MaterialLobes& lobes, const Vec3& woLocal, const Bounds3& vectorsWorld,
                       const Frame& shadingFrame) {
    return boundImpl(lobes, woLocal, DirSet::worldBox(vectorsWorld, shadingFrame));
}

bool isOrthonormalForFastBounds(const Frame& f) {
    // Unit and orthogonal to 1e-6: the frame change then moves a cosine by less than a tenth of the slack.
    auto near = [](float v, float target) { return std::abs(v - target) <= 1e-6f; };
    return near(dot(f.x, f.x), 1) && near(dot(f.y, f.y), 1) && near(dot(f.z, f.z), 1) && near(dot(f.x, f.y), 0) &&
           near(dot(f.x, f.z), 0) && near(dot(f.y, f.z), 0);
}

float materialBoundFast(const MaterialLobes& lobes, const Vec3& woLocal, const CosineBox& pointMinusLights,
                        const Frame& shadingFrame) {
    if (!isOrthonormalForFastBounds(shadingFrame)) {
        // Not orthonormal enough for the fast path's slack: answer for every direction (conservative).
        return boundImpl(lobes, woLocal, DirSet::cone(DirectionCone::sphere()));
    }
    // The fast cosines carry up to kFastCosineSlack; the lobes' bounds grow with every cosine they are given,
    // so the result stays an upper bound. 1e-5 relative covers the float frame change.
    return roundUp(double(boundImpl(lobes, woLocal, DirSet::fastNegatedWorldBox(pointMinusLights, shadingFrame))) *
                   (1 + 1e-5));
}

}  // namespace lc
