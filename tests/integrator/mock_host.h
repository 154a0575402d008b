// A tiny ManyLightHost for unit tests: Lambertian and glossy shading points (conductor, near-mirror, rough
// dielectric, coated and anisotropic lobes, evaluated by the bound tests' independent reference), and an
// optional occluding half-plane, so cuts can be compared with the exact sum over all VPLs.
#pragma once

#include <memory>

#include "base/rng.h"
#include "integrator/many_light_host.h"
#include "integrator/vpl.h"
#include "tests/bounds/lobe_material.h"

namespace lc::test {

struct LambertSurface final : SurfaceResponse {
    Frame f;
    RGB reflectance;
    Vec3 wo;
    MaterialLobes lobeSet;
    LambertSurface(const Normal3& n, const RGB& r, const Vec3& w) : f(Frame::fromZ(n)), reflectance(r), wo(w) {
        lobeSet.diffuseReflectance = r.maxComponent();
    }
    RGB fCos(const Vec3& wi) const override {
        float c = dot(wi, f.z);
        return (c > 0 && dot(wo, f.z) > 0) ? reflectance * (kInvPi * c) : RGB(0.f);
    }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

// A glossy surface: f |cos| from the reference lobes (tests/bounds/bound_test_util.h) times a tint <= 1, and
// the lobe description the bounds take for the same lobes.
struct LobeSurface final : SurfaceResponse {
    Frame f;
    Vec3 wo;
    bt::Material material;
    RGB tint;
    LobeSurface(const Normal3& n, const Vec3& w, const bt::Material& m, const RGB& t)
        : f(Frame::fromZ(n)), wo(w), material(m), tint(t) {}
    RGB fCos(const Vec3& wi) const override {
        double v = bt::refFCos(material.ref, bt::normd(bt::D3(f.toLocal(wo))), bt::normd(bt::D3(f.toLocal(wi))));
        return tint * float(v);
    }
    const MaterialLobes& lobes() const override { return material.lobes; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

// The mock surfaces the cut tests run over.
enum class MockMaterial { Lambert, Conductor, NearMirror, Anisotropic, Dielectric, Coated };
constexpr int kMockMaterialCount = 6;
inline const char* mockMaterialName(MockMaterial m) {
    const char* names[] = {"lambert", "conductor", "nearmirror", "anisotropic", "dielectric", "coated"};
    return names[int(m)];
}
inline bool isGlossy(MockMaterial m) { return m != MockMaterial::Lambert; }

inline std::unique_ptr<SurfaceResponse> makeMockSurface(MockMaterial kind, const Normal3& n, const Vec3& wo);

// A point in a participating medium: an isotropic phase function 1 / (4 pi) times an albedo, no normal.
struct IsotropicMedium final : SurfaceResponse {
    Frame f = Frame::fromZ(Vec3(0, 0, 1));  // any orthonormal frame: nothing is bounded by a cosine
    RGB albedo;
    Vec3 wo;
    MaterialLobes lobeSet;
    IsotropicMedium(const RGB& a, const Vec3& w) : albedo(a), wo(w) {
        lobeSet.otherMax = a.maxComponent() / (4 * kPi);
    }
    RGB fCos(const Vec3&) const override { return albedo / (4 * kPi); }
    const MaterialLobes& lobes() const override { return lobeSet; }
    const Frame& frame() const override { return f; }
    Vec3 woLocal() const override { return f.toLocal(wo); }
};

inline std::unique_ptr<SurfaceResponse> makeMockSurface(MockMaterial kind, const Normal3& n, const Vec3& wo) {
    if (kind == MockMaterial::Lambert) return std::make_unique<LambertSurface>(n, RGB(0.7f, 0.5f, 0.3f), wo);
    bt::Material m;
    switch (kind) {
        case MockMaterial::Conductor: m.addGGX(0.05, 0.05, 1, false, 1); break;
        case MockMaterial::NearMirror: m.addGGX(1e-3, 1e-3, 1, false, 1); break;
        case MockMaterial::Anisotropic: m.addGGX(0.05, 0.4, 1, false, 1); break;
        case MockMaterial::Dielectric: {  // glass (IOR 1.5) seen from the side wo is on
            double eta = dot(wo, n) >= 0 ? 1.5 : 1 / 1.5;
            m.addGGX(0.2, 0.2, 1, false, 1);
            m.addGGX(0.2, 0.2, 1 / (eta * eta), true, eta);
            break;
        }
        default:  // a rough metal under a rougher clear coat
            m.addCoatedGGX(0.05, 0.05, 0.4 / (1.5 * 1.5), 1.5);
            m.addGGX(0.1, 0.1, 1, false, 1);
    }
    return std::make_unique<LobeSurface>(n, wo, m, RGB(0.9f, 0.7f, 0.5f));
}

// n VPLs of every kind (6 in 10 oriented, 2 omni, 1 spot, 1 directional) on a slab z in [zLow, zHigh] above
// receivers at z = 0 (positions in [-2, 2]^2), facing down with some spread; intensities sum to about 1.
inline VPLSet slabVPLs(size_t n, uint64_t seed, float zLow, float zHigh) {
    VPLSet s;
    s.minDist2 = 1e-4f;
    RNG rng(seed);
    for (size_t i = 0; i < n; ++i) {
        VPL v;
        int k = int(i % 10);
        v.kind = k < 6 ? VPLKind::Oriented : (k < 8 ? VPLKind::Omni : (k < 9 ? VPLKind::Spot : VPLKind::Directional));
        float x = rng.uniform() * 4 - 2, y = rng.uniform() * 4 - 2;  // named draws, in a fixed order
        v.p = Point3(x, y, zLow + (zHigh - zLow) * rng.uniform());
        float nx = rng.uniform() - 0.5f, ny = rng.uniform() - 0.5f;
        v.n = normalize(Vec3(nx, ny, -1));
        float r = rng.uniform(), g = rng.uniform(), b = rng.uniform();
        v.intensity = RGB(0.5f + r, 0.5f + g, 0.5f + b) / float(n);
        if (v.kind == VPLKind::Spot) {
            v.cosFalloffEnd = std::cos(radians(40));
            v.cosFalloffStart = std::cos(radians(30));
        }
        s.lights.push_back(v);
    }
    return s;
}

// Visibility: a segment is blocked when it crosses the plane z = blockerZ inside |x| < blockerHalfWidth; with
// fogSigma, the whole space is a homogeneous medium of that extinction per channel (transmittance exp(-sigma d)).
class MockHost : public ManyLightHost {
  public:
    float blockerZ = 1e9f, blockerHalfWidth = 0;
    RGB fogSigma;
    size_t emitterCount() const override { return 0; }
    EmitterInfo emitter(size_t) const override { return {}; }
    std::optional<EmitterPoint> sampleEmitterPoint(size_t, Point2) const override { return std::nullopt; }
    std::optional<EmissionRay> sampleEmissionRay(size_t, Point2, Point2) const override { return std::nullopt; }
    float sceneRadius() const override { return 10; }
    CameraRay cameraRay(Point2) const override { return {}; }
    RGB findGatherPoints(Point3, Vec3, Normal3, float, uint64_t, int, GatherBuffer*) const override { return {}; }
    RGB albedo(const ShadingPoint&) const override { return {}; }
    std::optional<std::pair<Vec3, RGB>> sampleScatter(const ShadingPoint&, float, Point2) const override {
        return std::nullopt;
    }
    RGB transmittance(const ShadingPoint& sp, const Point3& q) const override {
        return blocked(sp.p, q) ? RGB(0.f) : rgbExp(fogSigma * -length(q - sp.p));
    }
    RGB transmittanceToward(const ShadingPoint& sp, const Vec3& w) const override {
        return blocked(sp.p, sp.p + w * 1e4f) ? RGB(0.f) : (fogSigma.isBlack() ? RGB(1.f) : RGB(0.f));
    }
    bool blocked(const Point3& a, const Point3& b) const {
        if ((a.z - blockerZ) * (b.z - blockerZ) >= 0) return false;
        float t = (blockerZ - a.z) / (b.z - a.z);
        return std::abs(a.x + t * (b.x - a.x)) < blockerHalfWidth;
    }
};

}  // namespace lc::test
