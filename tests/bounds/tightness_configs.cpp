// Random shading configurations of the bound-tightness harness: a shading point, a frame, wo, and a light cluster
// (8 lights in a box, or 8 directions in a cone); one in five degenerate (tightness_harness.h).
#include "tests/bounds/tightness_harness.h"

namespace lc {
namespace bt {

namespace {

Bounds3 boundsOf(const std::vector<Vec3>& pts) {
    Bounds3 b;
    for (const Vec3& y : pts) b.expand(y);
    return b;
}

Vec3 randomInBox(TestRng& r, const Bounds3& b) {
    return Vec3(float(r.uniform(b.pMin.x, b.pMax.x)), float(r.uniform(b.pMin.y, b.pMax.y)),
                float(r.uniform(b.pMin.z, b.pMax.z)));
}

DirectionCone randomCone(TestRng& r, D3 axis, double half) {
    DirectionCone c;
    c.axis = unitFloat(axis);
    c.cosHalfAngle = half >= kPiD ? -1.f : float(std::cos(half));
    return c;
}

void sampleNormals(TestRng& r, Config& c) {
    c.n.clear();
    D3 axis = normd(D3(c.normals.axis)), t1, t2;
    basisD(axis, &t1, &t2);
    for (size_t i = 0; i < c.y.size(); ++i)
        c.n.push_back(sampleConeBasis(r, axis, t1, t2, c.normals.cosHalfAngle, 0.1));
}

Vec3 grazingWo(TestRng& r) {
    double z = (r.chance(0.5) ? 1 : -1) * r.logUniform(1e-7, 1e-2), phi = 2 * kPiD * r.u();
    double s = std::sqrt(1 - z * z);
    return normalize(Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(z)));
}

}  // namespace

Config makeBoxConfig(TestRng& r, LightType type, bool degenerate) {
    Config c;
    c.regular = !degenerate;
    double dist = 1;
    do {
        c.p = D3(r.uniform(-10, 10), r.uniform(-10, 10), r.uniform(-10, 10)).f();
        c.frame = Frame::fromZ(unitFloat(uniformSphere(r)));
        c.wo = unitFloat(uniformSphere(r));
        dist = r.logUniform(0.3, 30);
        D3 centre = D3(c.p) + dist * uniformSphere(r);
        double size = dist * r.logUniform(0.003, 1.5);
        D3 ext(size * r.uniform(0.1, 1), size * r.uniform(0.1, 1), size * r.uniform(0.1, 1));
        if (r.chance(0.2)) {  // flat clusters (lights on a plane, as VPLs on a wall)
            int k = r.index(3);
            (k == 0 ? ext.x : (k == 1 ? ext.y : ext.z)) = 0;
        }
        const int count = 8;
        c.y.clear();
        for (int i = 0; i < count; ++i)
            c.y.push_back(D3(centre.x + ext.x * r.uniform(-1, 1), centre.y + ext.y * r.uniform(-1, 1),
                             centre.z + ext.z * r.uniform(-1, 1))
                              .f());
        c.box = boundsOf(c.y);
    } while (c.box.inside(c.p));
    if (type == LightType::Oriented) {
        c.normals = randomCone(r, uniformSphere(r), r.chance(0.2) ? 0.0 : r.uniform(0, kPiD));
        sampleNormals(r, c);
    }
    c.minDist2 = r.chance(0.5) ? 0.f : float(sqr(float(dist * r.logUniform(1e-3, 0.3))));
    if (!degenerate) return c;

    // Degenerate variants, one to three at a time.
    int mods = 0;
    while (mods == 0) {
        for (int m = 0; m < 10; ++m) {
            if (!r.chance(0.18)) continue;
            ++mods;
            switch (m) {
                case 0:  // zero-size cluster
                    for (Vec3& y : c.y) y = c.y[0];
                    c.box = Bounds3(c.y[0]);
                    break;
                case 1: {  // shading point on the box surface
                    int k = r.index(3);
                    Vec3 q = randomInBox(r, c.box);
                    q[k] = r.chance(0.5) ? c.box.pMin[k] : c.box.pMax[k];
                    c.p = q;
                    break;
                }
                case 2: c.p = randomInBox(r, c.box); break;  // shading point inside the box
                case 3: c.wo = grazingWo(r); break;
                case 4: c.frame = Frame::fromZ(Vec3(0, 0, r.chance(0.5) ? 1.f : -1.f)); break;
                case 5: {  // cone axis along +-z or +-the shading normal
                    D3 a = r.chance(0.5) ? D3(0, 0, 1) : D3(c.frame.z);
                    if (r.chance(0.5)) a = -1.0 * a;
                    c.normals.axis = unitFloat(a);
                    break;
                }
                case 6: {  // exact half-angles 0, 90, 120, 180 degrees
                    const float cs[4] = {1.f, 0.f, -0.5f, -1.f};
                    c.normals.cosHalfAngle = cs[r.index(4)];
                    break;
                }
                case 7:  // lights exactly at box corners
                    for (size_t i = 0; i < c.y.size(); i += 2) c.y[i] = c.box.corner(r.index(8));
                    break;
                case 8: {  // the cluster lies in the tangent plane: cos_i = 0 for every light
                    c.frame = Frame();
                    for (Vec3& y : c.y) y.z = c.p.z;
                    c.box = boundsOf(c.y);
                    if (c.box.inside(c.p)) c.p.x = c.box.pMin.x - 1;
                    break;
                }
                case 9: {  // the cluster straddles the tangent plane
                    c.frame = Frame();
                    float dz = c.p.z - 0.5f * (c.box.pMin.z + c.box.pMax.z);
                    for (Vec3& y : c.y) y.z += dz;
                    c.box = boundsOf(c.y);
                    break;
                }
            }
        }
    }
    if (type == LightType::Oriented) sampleNormals(r, c);
    return c;
}

Config makeDirectionalConfig(TestRng& r, bool degenerate) {
    Config c;
    c.regular = !degenerate;
    c.wo = unitFloat(uniformSphere(r));
    D3 axis = uniformSphere(r);
    double half = r.chance(0.1) ? kPiD : r.logUniform(1e-3, kPiD);
    bool horizon = false;
    if (degenerate) {
        int mods = 0;
        while (mods == 0) {
            for (int m = 0; m < 5; ++m) {
                if (!r.chance(0.3)) continue;
                ++mods;
                switch (m) {
                    case 0: half = 0; break;
                    case 1: axis = D3(0, 0, r.chance(0.5) ? 1 : -1); break;
                    case 2: c.wo = grazingWo(r); break;
                    case 3: {
                        const double hs[3] = {0, kPiD / 2, kPiD};
                        half = hs[r.index(3)];
                        break;
                    }
                    case 4: horizon = true; break;
                }
            }
        }
    }
    if (horizon) {  // incident directions on and around the horizon
        double phi = 2 * kPiD * r.u();
        axis = D3(std::cos(phi), std::sin(phi), 0);
        half = std::min(half, 0.3);
    }
    c.dirCone = randomCone(r, axis, half);
    D3 a = normd(D3(c.dirCone.axis));
    D3 t1, t2;
    basisD(a, &t1, &t2);
    for (int i = 0; i < 8; ++i) {
        D3 w = sampleConeBasis(r, a, t1, t2, c.dirCone.cosHalfAngle, 0.1);
        if (horizon && r.chance(0.3) && c.dirCone.cosHalfAngle <= std::sqrt(1 - a.z * a.z)) {
            // exactly horizontal and inside the cone (the axis itself is horizontal up to float rounding)
            D3 h = normd(D3(a.x, a.y, 0));
            if (dotd(h, a) >= c.dirCone.cosHalfAngle) w = h;
        }
        c.dirs.push_back(w);
    }
    return c;
}

}  // namespace bt
}  // namespace lc
