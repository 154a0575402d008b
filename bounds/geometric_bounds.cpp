// Geometric-term bounds (Walter et al. 2005, "Lightcuts", section 4.1; Minkowski sums for gather clusters:
// Walter et al. 2006, "Multidimensional Lightcuts"). All arithmetic in double, results rounded outward to float
// (direction_math.h).
#include "bounds/geometric_bounds.h"

#include "bounds/direction_math.h"

namespace lc {
namespace bdetail {

double maxCosBox(const Box3d& b, const V3d& a) {
    if (b.empty()) return -2;
    if (b.containsOrigin()) return 1;
    // The ray {t a, t >= 0} meets the box: the direction a itself is attained (slab test).
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    bool hit = true;
    for (int k = 0; k < 3 && hit; ++k) {
        if (a[k] == 0) {
            hit = b.lo[k] <= 0 && b.hi[k] >= 0;
        } else {
            double ta = b.lo[k] / a[k], tb = b.hi[k] / a[k];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            hit = t0 <= t1;
        }
    }
    if (hit) return 1;
    // f(v) = dot(a, v) / |v| has convex cones as superlevel sets (for positive levels), so it has no local
    // maximum inside a face that the ray misses: the maximum lies on an edge. Along an edge parallel to axis k,
    // with u = v_k and the other two coordinates fixed, f(u) = (a_k u + c) / sqrt(u^2 + w2); f'(u) = 0 at
    // u* = a_k w2 / c, a maximum when c > 0, of value sqrt(a_k^2 + c^2 / w2). Else the maximum is at a corner
    // (for negative levels too: there the angle to -a is quasi-convex over the spherically convex image).
    // Candidates are compared as signed squared cosines n / l (cross-multiplied): one sqrt at the end.
    double prod[3][2], sq[3][2];
    for (int k = 0; k < 3; ++k) {
        prod[k][0] = a[k] * b.lo[k];
        prod[k][1] = a[k] * b.hi[k];
        sq[k][0] = b.lo[k] * b.lo[k];
        sq[k][1] = b.hi[k] * b.hi[k];
    }
    bool bestPos = false;
    double bn = 1, bl = 1;  // best = -1 so far: sign negative, n / l = 1
    auto better = [&](bool pos, double n, double l) {
        if (pos != bestPos) return pos;
        return pos ? n * bl > bn * l : n * bl < bn * l;
    };
    for (int i = 0; i < 8; ++i) {
        int ix = i & 1, iy = (i >> 1) & 1, iz = (i >> 2) & 1;
        double d = prod[0][ix] + prod[1][iy] + prod[2][iz];
        double l2 = sq[0][ix] + sq[1][iy] + sq[2][iz];
        if (!(l2 > 0)) continue;
        bool pos = d >= 0;
        if (better(pos, d * d, l2)) {
            bestPos = pos;
            bn = d * d;
            bl = l2;
        }
    }
    for (int k = 0; k < 3; ++k) {
        int j1 = (k + 1) % 3, j2 = (k + 2) % 3;
        for (int e = 0; e < 4; ++e) {
            int i1 = e & 1, i2 = (e >> 1) & 1;
            double c = prod[j1][i1] + prod[j2][i2], w2 = sq[j1][i1] + sq[j2][i2];
            if (!(c > 0) || !(w2 > 0)) continue;
            // u* inside (lo, hi), multiplied through by c > 0.
            double uc = a[k] * w2;
            if (!(uc > b.lo[k] * c && uc < b.hi[k] * c)) continue;
            double n = a[k] * a[k] * w2 + c * c;
            if (better(true, n, w2)) {
                bestPos = true;
                bn = n;
                bl = w2;
            }
        }
    }
    double cos = std::sqrt(bn / bl);
    return bestPos ? std::min(cos, 1.0) : -std::min(cos, 1.0);
}

double maxCosBoxAxis(const Box3d& b, int k, double sign) {
    if (b.empty()) return -2;
    if (b.containsOrigin()) return 1;
    int j1 = (k + 1) % 3, j2 = (k + 2) % 3;
    // z = sign * v_k over [zl, zh]; f = z / sqrt(r^2 + z^2) grows with z, and with r^2 shrinking when z > 0 and
    // growing when z < 0 (Lightcuts 4.1 for the axis-aligned case, extended to negative z).
    double zh = sign > 0 ? b.hi[k] : -b.lo[k];
    auto minSq = [&](int j) { return b.lo[j] > 0 ? b.lo[j] * b.lo[j] : (b.hi[j] < 0 ? b.hi[j] * b.hi[j] : 0.0); };
    auto maxSq = [&](int j) { return std::max(b.lo[j] * b.lo[j], b.hi[j] * b.hi[j]); };
    double r2 = zh > 0 ? minSq(j1) + minSq(j2) : maxSq(j1) + maxSq(j2);
    double l2 = r2 + zh * zh;
    return l2 > 0 ? zh / std::sqrt(l2) : 1.0;
}

MappedBox::MappedBox(const Box3d& b, const V3d& r0, const V3d& r1, const V3d& r2) : box(b) {
    empty = b.empty();
    holdsOrigin = !empty && b.containsOrigin();
    if (empty || holdsOrigin) return;
    auto apply = [&](const V3d& v) { return V3d(dot(r0, v), dot(r1, v), dot(r2, v)); };
    for (int i = 0; i < 8; ++i) {
        corner[i] = apply(V3d((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z));
        l2[i] = dot(corner[i], corner[i]);
    }
    for (int k = 0; k < 3; ++k) {
        V3d e;
        e[k] = b.hi[k] - b.lo[k];
        edge[k] = apply(e);
        e2[k] = dot(edge[k], edge[k]);
        for (int j = 0, i = 0; i < 8; ++i)
            if (!((i >> k) & 1)) q[k][j++] = dot(corner[i], edge[k]);
    }
    // M^-1 = adj(M) / det(M); its rows are the cross products of M's columns.
    V3d c0(r0.x, r1.x, r2.x), c1(r0.y, r1.y, r2.y), c2(r0.z, r1.z, r2.z);
    V3d a0 = cross(c1, c2), a1 = cross(c2, c0), a2 = cross(c0, c1);
    double det = dot(c0, a0);
    inv[0] = (1 / det) * a0;
    inv[1] = (1 / det) * a1;
    inv[2] = (1 / det) * a2;
}

double maxCosMapped(const MappedBox& m, const V3d& a) {
    if (m.empty) return -2;
    if (m.holdsOrigin) return 1;
    // The ray t a (t >= 0) meets M B iff t M^-1 a meets B (slab test).
    V3d w(dot(m.inv[0], a), dot(m.inv[1], a), dot(m.inv[2], a));
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    bool hit = true;
    for (int k = 0; k < 3 && hit; ++k) {
        if (w[k] == 0) {
            hit = m.box.lo[k] <= 0 && m.box.hi[k] >= 0;
        } else {
            double ta = m.box.lo[k] / w[k], tb = m.box.hi[k] / w[k];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            hit = t0 <= t1;
        }
    }
    if (hit) return 1;
    // As in maxCosBox, candidates compared as signed squared cosines n / l. Along the edge u(t) = p + t d,
    // f = (alpha + beta t) / sqrt(P + 2 Q t + R t^2) has its one critical point at
    // t* = (alpha Q - beta P) / (beta Q - alpha R), the maximum when f(t*) > 0.
    bool bestPos = false;
    double bn = 1, bl = 1;
    auto consider = [&](bool pos, double n, double l) {
        bool better = pos != bestPos ? pos : (pos ? n * bl > bn * l : n * bl < bn * l);
        if (better) {
            bestPos = pos;
            bn = n;
            bl = l;
        }
    };
    double d[8];
    for (int i = 0; i < 8; ++i) {
        d[i] = dot(a, m.corner[i]);
        if (m.l2[i] > 0) consider(d[i] >= 0, d[i] * d[i], m.l2[i]);
    }
    for (int k = 0; k < 3; ++k) {
        if (!(m.e2[k] > 0)) continue;
        double beta = dot(a, m.edge[k]), R = m.e2[k];
        for (int j = 0, i = 0; i < 8; ++i) {
            if ((i >> k) & 1) continue;
            double alpha = d[i], P = m.l2[i], Q = m.q[k][j++];
            // f'(t) has the sign of s(t) = (beta P - alpha Q) + t (beta Q - alpha R): an interior maximum needs
            // s(0) > 0 > s(1), then t* = s(0) / (s(0) - s(1)).
            double s0 = beta * P - alpha * Q, s1 = s0 + (beta * Q - alpha * R);
            if (!(s0 > 0 && s1 < 0)) continue;
            double t = s0 / (s0 - s1);
            double nv = alpha + beta * t, l = P + 2 * Q * t + R * t * t;
            if (nv > 0 && l > 0) consider(true, nv * nv, l);
        }
    }
    double c = std::sqrt(bn / bl);
    return bestPos ? std::min(c, 1.0) : -std::min(c, 1.0);
}

double maxCosCone(const V3d& axis, double cosHalf, const V3d& a) {
    if (cosHalf <= -1) return 1;
    cosHalf = std::min(cosHalf, 1.0);
    double cd = clampd(dot(axis, a), -1, 1);
    if (cd >= cosHalf) return 1;
    // cos(theta_d - beta) with theta_d > beta.
    return cd * cosHalf + std::sqrt(std::max(0.0, 1 - cd * cd)) * std::sqrt(std::max(0.0, 1 - cosHalf * cosHalf));
}

}  // namespace bdetail

using namespace bdetail;

namespace {
Bounds3 toBounds(const V3d& lo, const V3d& hi) {
    Bounds3 r;
    r.pMin = Vec3(roundDown(lo.x), roundDown(lo.y), roundDown(lo.z));
    r.pMax = Vec3(roundUp(hi.x), roundUp(hi.y), roundUp(hi.z));
    return r;
}
}  // namespace

Bounds3 vectorsToPoint(const Bounds3& lightBox, const Point3& p) {
    if (lightBox.empty()) return Bounds3();
    V3d pd(p);
    return toBounds(pd - V3d(lightBox.pMax), pd - V3d(lightBox.pMin));
}

Bounds3 vectorsBetween(const Bounds3& gatherBox, const Bounds3& lightBox) {
    if (gatherBox.empty() || lightBox.empty()) return Bounds3();
    return toBounds(V3d(gatherBox.pMin) - V3d(lightBox.pMax), V3d(gatherBox.pMax) - V3d(lightBox.pMin));
}

float minSquaredLength(const Bounds3& vectors) {
    if (vectors.empty()) return kInfinity;
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
        double lo = vectors.pMin[k], hi = vectors.pMax[k];
        double d = lo > 0 ? lo : (hi < 0 ? -hi : 0.0);
        d2 += d * d;
    }
    return roundDown(d2);
}

float maxCosine(const Bounds3& vectors, const Vec3& axis) {
    if (vectors.empty()) return -1;
    return roundUp(maxCosBox(Box3d(vectors), normalize(V3d(axis))));
}

float cosineBound(const Bounds3& vectors, const Vec3& axis) {
    if (vectors.empty()) return 0;
    return roundUp(std::max(0.0, maxCosBox(Box3d(vectors), normalize(V3d(axis)))));
}

float cosineBoundRotatedBox(const Bounds3& vectors, const Vec3& axis) {
    if (vectors.empty()) return 0;
    Box3d b(vectors);
    if (b.containsOrigin()) return 1;
    // Frame with z = axis; the rotated box is bounded by centre +- |R| * half-extent (= the rotated corners).
    Frame f = Frame::fromZ(normalize(axis));
    V3d c = 0.5 * (b.lo + b.hi), e = 0.5 * (b.hi - b.lo);
    V3d rows[3] = {V3d(f.x), V3d(f.y), V3d(f.z)};
    double lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
        double ci = dot(rows[i], c);
        double ei = std::abs(rows[i].x) * e.x + std::abs(rows[i].y) * e.y + std::abs(rows[i].z) * e.z;
        lo[i] = ci - ei;
        hi[i] = ci + ei;
    }
    double zmax = hi[2];
    if (zmax <= 0) return 0;
    auto minSq = [&](int i) { return lo[i] > 0 ? lo[i] * lo[i] : (hi[i] < 0 ? hi[i] * hi[i] : 0.0); };
    // The frame is orthonormal only up to float rounding: a relative 1e-6 of slack keeps the result an upper
    // bound of the exact value.
    double r = zmax / std::sqrt(minSq(0) + minSq(1) + zmax * zmax);
    return roundUp(std::min(1.0, r * (1 + 1e-6)));
}

float cosineBoundCone(const Bounds3& vectors, const DirectionCone& cone) {
    if (vectors.empty()) return 0;
    if (cone.cosHalfAngle <= -1) return 1;
    double m = maxCosBox(Box3d(vectors), normalize(V3d(cone.axis)));
    // maxCosCone of the cone seen from the box's closest direction: cos(max(0, theta_min - beta)).
    double c = maxCosCone(V3d(0, 0, 1), clampd(cone.cosHalfAngle, -1, 1),
                          V3d(std::sqrt(std::max(0.0, 1 - m * m)), 0, m));
    return roundUp(std::max(0.0, c));
}

float omniBound(const Bounds3& vectors, float minDist2) {
    if (vectors.empty()) return 0;
    double d2 = std::max(double(minSquaredLength(vectors)), double(minDist2));
    return d2 > 0 ? roundUp(1.0 / d2) : kInfinity;
}

float orientedBound(const Bounds3& vectors, const DirectionCone& normals, float minDist2) {
    float c = cosineBoundCone(vectors, normals);
    if (c == 0) return 0;
    double d2 = std::max(double(minSquaredLength(vectors)), double(minDist2));
    return d2 > 0 ? roundUp(double(c) / d2) : kInfinity;
}

DirectionCone directionsToBox(const Point3& p, const Bounds3& lightBox) {
    if (lightBox.empty()) return DirectionCone::sphere();
    V3d pd(p);
    return coneOfVectors(toBounds(V3d(lightBox.pMin) - pd, V3d(lightBox.pMax) - pd));
}

DirectionCone coneOfVectors(const Bounds3& vectors) {
    Box3d b(vectors);
    if (b.empty() || b.containsOrigin()) return DirectionCone::sphere();
    V3d c = 0.5 * (b.lo + b.hi);
    DirectionCone cone;
    V3d ad = normalize(c);
    cone.axis = Vec3(float(ad.x), float(ad.y), float(ad.z));
    // The half-angle is measured against the float axis actually stored.
    V3d a = normalize(V3d(cone.axis));
    double minCos = -maxCosBox(b, -a);
    cone.cosHalfAngle = minCos <= -1 ? -1.f : roundDown(minCos);
    return cone;
}

DirectionCone mergeCones(const DirectionCone& a, const DirectionCone& b) {
    if (a.cosHalfAngle <= -1 || b.cosHalfAngle <= -1) return DirectionCone::sphere();
    V3d A = normalize(V3d(a.axis)), B = normalize(V3d(b.axis));
    double thetaA = std::acos(clampd(a.cosHalfAngle, -1, 1)), thetaB = std::acos(clampd(b.cosHalfAngle, -1, 1));
    double cosD = clampd(dot(A, B), -1, 1), thetaD = std::acos(cosD);
    if (thetaD + thetaB <= thetaA) return a;
    if (thetaD + thetaA <= thetaB) return b;
    // The merged cone spans from A's far edge to B's far edge along the great circle through A and B (the cone
    // union of Conty Estevez & Kulla 2018).
    double thetaO = 0.5 * (thetaA + thetaD + thetaB);
    if (thetaO >= kPi) return DirectionCone::sphere();
    double thetaR = thetaO - thetaA;  // rotation of A toward B
    // The unit direction orthogonal to A in the plane of A and B; when A and B are (anti)parallel any
    // perpendicular serves (the union is then symmetric about every such plane).
    V3d w = B - cosD * A;
    double wl = length(w);
    if (wl < 1e-9) {
        Vec3 t1, t2;
        coordinateSystem(Vec3(float(A.x), float(A.y), float(A.z)), &t1, &t2);
        V3d t(t1);
        w = normalize(t - dot(t, A) * A);
    } else {
        w = (1 / wl) * w;
    }
    V3d axis = normalize(std::cos(thetaR) * A + std::sin(thetaR) * w);
    DirectionCone r;
    r.axis = Vec3(float(axis.x), float(axis.y), float(axis.z));
    // Pad by 1e-6 rad for the rounding of the stored float axis and of the trigonometry above.
    double angle = thetaO + 1e-6;
    r.cosHalfAngle = angle >= kPi ? -1.f : roundDown(std::cos(angle));
    return r;
}

Bounds3 boxToFrame(const Bounds3& vectors, const Frame& frame) {
    if (vectors.empty()) return Bounds3();
    Box3d b(vectors);
    V3d c = 0.5 * (b.lo + b.hi), e = 0.5 * (b.hi - b.lo);
    V3d rows[3] = {V3d(frame.x), V3d(frame.y), V3d(frame.z)};
    V3d lo, hi;
    for (int i = 0; i < 3; ++i) {
        double ci = dot(rows[i], c);
        double ei = std::abs(rows[i].x) * e.x + std::abs(rows[i].y) * e.y + std::abs(rows[i].z) * e.z;
        // The centre/extent split is exact in double up to one rounding each; a relative 1e-12 covers it.
        double pad = 1e-12 * (std::abs(ci) + ei);
        lo[i] = ci - ei - pad;
        hi[i] = ci + ei + pad;
    }
    return toBounds(lo, hi);
}

}  // namespace lc
