// Material types of pbrt-v4 (book section 10.5; parameter names and defaults as pbrt-v4's): each evaluates its
// textures at the hit and places its BxDF in the caller's ScratchBuffer.
//
//   diffuse             reflectance (0.5)
//   diffusetransmission reflectance (0.25), transmittance (0.25), float scale (1)
//   conductor           eta (metal-Cu-eta), k (metal-Cu-k) | reflectance; roughness (0) | uroughness, vroughness;
//                       bool remaproughness (true)
//   dielectric          eta (1.5; float or spectrum); roughness | uroughness, vroughness; remaproughness
//   thindielectric      eta (1.5)
//   coateddiffuse       reflectance (0.5), roughness | uroughness, vroughness (0), thickness (0.01), eta (1.5),
//                       albedo (0), g (0), maxdepth (10), nsamples (1), remaproughness   [analytic: coated.h]
//   coatedconductor     interface.roughness | interface.uroughness, interface.vroughness (0), interface.eta (1.5),
//                       thickness (0.01), conductor.eta, conductor.k | reflectance, conductor.roughness |
//                       conductor.uroughness, conductor.vroughness (0), albedo, g, maxdepth, nsamples,
//                       remaproughness
//   mix                 string materials [2 names], amount (0.5)
//   interface           (none): an empty BSDF marks a boundary between media
// Every type but interface also accepts "string normalmap" (normal_map.h; ignored with a warning on mix, whose
// materials shade with their own) and "displacement", which is ignored with a warning (no bump mapping).
#include <atomic>
#include <filesystem>
#include <functional>

#include "base/rng.h"
#include "host/core/error.h"
#include "host/materials/bxdfs.h"
#include "host/materials/coated.h"
#include "host/materials/material.h"
#include "host/materials/material_params.h"
#include "host/parser/spectra.h"

namespace lc {

namespace {

TextureEvalContext evalContext(const SurfaceInteraction& si) {
    TextureEvalContext ctx;
    ctx.p = si.p;
    ctx.n = si.ns;
    ctx.uv = si.uv;
    return ctx;
}

// A zero real part would make the complex Fresnel term 0/0.
RGB clampEta(const RGB& v) { return RGB(std::max(v.r, 1e-4f), std::max(v.g, 1e-4f), std::max(v.b, 1e-4f)); }
RGB clampPositive(const RGB& v) { return RGB(std::max(v.r, 0.f), std::max(v.g, 0.f), std::max(v.b, 0.f)); }

// A conductor given by its normal-incidence "reflectance": eta = 1 and k = 2 sqrt(r) / sqrt(1 - r), which
// reproduces r at normal incidence (as pbrt-v4 does).
void reflectanceToEtaK(const RGB& reflectance, RGB* eta, RGB* k) {
    RGB r = rgbClamp(reflectance, 0, 0.9999f);
    *eta = RGB(1.f);
    for (int c = 0; c < 3; ++c) (*k)[c] = 2 * std::sqrt(r[c]) / std::sqrt(1 - r[c]);
}

// The coat's tables, fetched on the first hit that needs them (smooth layers never do) and kept, so that hits
// do not go through the global table cache.
class LazyCoatTables {
  public:
    explicit LazyCoatTables(float eta) : eta_(eta) {}
    const CoatTables* get(bool needed) const {
        if (eta_ == 1 || !needed) return nullptr;
        const CoatTables* t = tables_.load(std::memory_order_acquire);
        if (!t) {
            t = &CoatTables::forEta(eta_);
            tables_.store(t, std::memory_order_release);
        }
        return t;
    }

  private:
    float eta_;
    mutable std::atomic<const CoatTables*> tables_{nullptr};
};

class DiffuseMaterial final : public Material {
  public:
    explicit DiffuseMaterial(std::shared_ptr<RGBTexture> r) : reflectance_(std::move(r)) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        RGB r = rgbClamp(reflectance_->evaluate(evalContext(si)), 0, 1);
        return makeBSDF(si, scratch.make<DiffuseBxDF>(r));
    }
    bool isDiffuseOnly() const override { return true; }
    bool constantDiffuseReflectance(RGB* r) const override {
        RGB v;
        if (hasNormalMap() || !reflectance_->isConstant(&v)) return false;
        *r = rgbClamp(v, 0, 1);
        return true;
    }
    std::string toString() const override { return "[ DiffuseMaterial ]"; }

  private:
    std::shared_ptr<RGBTexture> reflectance_;
};

class DiffuseTransmissionMaterial final : public Material {
  public:
    DiffuseTransmissionMaterial(std::shared_ptr<RGBTexture> r, std::shared_ptr<RGBTexture> t, float scale)
        : reflectance_(std::move(r)), transmittance_(std::move(t)), scale_(scale) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        TextureEvalContext ctx = evalContext(si);
        RGB r = rgbClamp(reflectance_->evaluate(ctx) * scale_, 0, 1);
        RGB t = rgbClamp(transmittance_->evaluate(ctx) * scale_, 0, 1);
        return makeBSDF(si, scratch.make<DiffuseTransmissionBxDF>(r, t));
    }
    bool isDiffuseOnly() const override { return true; }
    std::string toString() const override {
        return "[ DiffuseTransmissionMaterial scale: " + std::to_string(scale_) + " ]";
    }

  private:
    std::shared_ptr<RGBTexture> reflectance_, transmittance_;
    float scale_;
};

// eta/k or reflectance of a metal, shared by conductor and coatedconductor.
struct MetalTextures {
    std::shared_ptr<RGBTexture> eta, k, reflectance;
    void evaluate(const TextureEvalContext& ctx, RGB* e, RGB* kk) const {
        if (reflectance) {
            reflectanceToEtaK(reflectance->evaluate(ctx), e, kk);
        } else {
            *e = clampEta(eta->evaluate(ctx));
            *kk = clampPositive(k->evaluate(ctx));
        }
    }
};

MetalTextures readMetal(const ParameterDictionary& params, const std::string& etaName, const std::string& kName,
                        const NamedTextures& textures, const std::string& type) {
    MetalTextures m;
    m.eta = getRGBTexture(params, etaName, std::nullopt, SpectrumType::Unbounded, textures);
    m.k = getRGBTexture(params, kName, std::nullopt, SpectrumType::Unbounded, textures);
    m.reflectance = getRGBTexture(params, "reflectance", std::nullopt, SpectrumType::Albedo, textures);
    if (m.reflectance && (m.eta || m.k))
        errorAt(params.locationOf("reflectance"), "material \"" + type + "\": give either \"reflectance\" or \"" +
                                                      etaName + "\"/\"" + kName + "\", not both");
    if (!m.reflectance) {
        // pbrt-v4's default metal is copper.
        if (!m.eta) m.eta = makeConstantTexture(*namedSpectrumToRGB("metal-Cu-eta", SpectrumType::Unbounded));
        if (!m.k) m.k = makeConstantTexture(*namedSpectrumToRGB("metal-Cu-k", SpectrumType::Unbounded));
    }
    return m;
}

class ConductorMaterial final : public Material {
  public:
    ConductorMaterial(MetalTextures metal, RoughnessTextures roughness)
        : metal_(std::move(metal)), roughness_(std::move(roughness)) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        TextureEvalContext ctx = evalContext(si);
        RGB eta, k;
        metal_.evaluate(ctx, &eta, &k);
        return makeBSDF(si, scratch.make<ConductorBxDF>(roughness_.evaluate(ctx), eta, k));
    }
    std::string toString() const override {
        return std::string("[ ConductorMaterial ") + (metal_.reflectance ? "reflectance" : "eta/k") + " ]";
    }

  private:
    MetalTextures metal_;
    RoughnessTextures roughness_;
};

class DielectricMaterial final : public Material {
  public:
    DielectricMaterial(float eta, RoughnessTextures roughness) : eta_(eta), roughness_(std::move(roughness)) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        TrowbridgeReitz d = roughness_.evaluate(evalContext(si));
        return makeBSDF(si, scratch.make<DielectricBxDF>(eta_, d));
    }
    std::string toString() const override { return "[ DielectricMaterial eta: " + std::to_string(eta_) + " ]"; }

  private:
    float eta_;
    RoughnessTextures roughness_;
};

class ThinDielectricMaterial final : public Material {
  public:
    explicit ThinDielectricMaterial(float eta) : eta_(eta) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        return makeBSDF(si, scratch.make<ThinDielectricBxDF>(eta_));
    }
    std::string toString() const override {
        return "[ ThinDielectricMaterial eta: " + std::to_string(eta_) + " ]";
    }

  private:
    float eta_;
};

// The slab between coat and base, shared by both coated materials.
struct CoatLayer {
    std::shared_ptr<FloatTexture> thickness;
    std::shared_ptr<RGBTexture> albedo;
};

CoatLayer readCoatLayer(const ParameterDictionary& params, const NamedTextures& textures,
                        const std::string& type) {
    CoatLayer layer;
    layer.thickness = getFloatTexture(params, "thickness", 0.01f, textures);
    layer.albedo = getRGBTexture(params, "albedo", RGB(0.f), SpectrumType::Albedo, textures);
    if (params.has("albedo") || params.has("g")) {
        getFloatTexture(params, "g", 0.f, textures);
        warnOnce(params.locationOf(params.has("albedo") ? "albedo" : "g"),
                 "material \"" + type + "\": scattering inside the coating is approximated as forward scattering "
                 "(\"albedo\" reduces absorption, \"g\" is ignored); see host/materials/coated.h");
    }
    if (params.has("maxdepth") || params.has("nsamples")) {
        params.getOneInt("maxdepth", 10);
        params.getOneInt("nsamples", 1);
        warnOnce(params.locationOf(params.has("maxdepth") ? "maxdepth" : "nsamples"),
                 "material \"" + type + "\": \"maxdepth\" and \"nsamples\" have no effect: the layered BSDF is "
                 "evaluated analytically (see host/materials/coated.h)");
    }
    return layer;
}

class CoatedDiffuseMaterial final : public Material {
  public:
    CoatedDiffuseMaterial(std::shared_ptr<RGBTexture> reflectance, RoughnessTextures roughness, float eta,
                          CoatLayer layer)
        : reflectance_(std::move(reflectance)), roughness_(std::move(roughness)), eta_(eta),
          layer_(std::move(layer)), table_(eta) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        TextureEvalContext ctx = evalContext(si);
        TrowbridgeReitz d = roughness_.evaluate(ctx);
        DielectricCoat coat(eta_, d, table_.get(!d.effectivelySmooth()));
        RGB r = rgbClamp(reflectance_->evaluate(ctx), 0, 1);
        auto* bxdf = scratch.make<CoatedDiffuseBxDF>(r, coat, layer_.thickness->evaluate(ctx),
                                                     layer_.albedo->evaluate(ctx));
        return makeBSDF(si, bxdf);
    }
    std::string toString() const override { return "[ CoatedDiffuseMaterial eta: " + std::to_string(eta_) + " ]"; }

  private:
    std::shared_ptr<RGBTexture> reflectance_;
    RoughnessTextures roughness_;
    float eta_;
    CoatLayer layer_;
    LazyCoatTables table_;
};

class CoatedConductorMaterial final : public Material {
  public:
    CoatedConductorMaterial(RoughnessTextures interfaceRoughness, float interfaceEta, CoatLayer layer,
                            MetalTextures metal, RoughnessTextures conductorRoughness)
        : interface_(std::move(interfaceRoughness)), eta_(interfaceEta), layer_(std::move(layer)),
          metal_(std::move(metal)), conductor_(std::move(conductorRoughness)), table_(interfaceEta) {}
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        TextureEvalContext ctx = evalContext(si);
        TrowbridgeReitz d = interface_.evaluate(ctx), c = conductor_.evaluate(ctx);
        DielectricCoat coat(eta_, d, table_.get(!d.effectivelySmooth() || !c.effectivelySmooth()));
        RGB ce, ck;
        metal_.evaluate(ctx, &ce, &ck);
        float thickness = layer_.thickness->evaluate(ctx);
        auto* bxdf = scratch.make<CoatedConductorBxDF>(coat, c, ce, ck, thickness,
                                                       layer_.albedo->evaluate(ctx));
        return makeBSDF(si, bxdf);
    }
    std::string toString() const override {
        return "[ CoatedConductorMaterial interface.eta: " + std::to_string(eta_) + " ]";
    }

  private:
    RoughnessTextures interface_;
    float eta_;
    CoatLayer layer_;
    MetalTextures metal_;
    RoughnessTextures conductor_;
    LazyCoatTables table_;
};

class MixMaterial final : public Material {
  public:
    MixMaterial(std::shared_ptr<Material> a, std::shared_ptr<Material> b, std::shared_ptr<FloatTexture> amount)
        : m0_(std::move(a)), m1_(std::move(b)), amount_(std::move(amount)) {}
    // Stochastic selection as pbrt-v4's MixMaterial: amount is the probability of the second material, decided
    // by a hash of the hit point and direction so that the choice is deterministic for a given hit.
    const Material* resolve(const SurfaceInteraction& si) const override {
        float amt = amount_->evaluate(evalContext(si));
        const Material* chosen;
        if (amt <= 0) {
            chosen = m0_.get();
        } else if (amt >= 1) {
            chosen = m1_.get();
        } else {
            uint64_t h = hashValues(floatBits(si.p.x) | floatBits(si.p.y) << 32,
                                    floatBits(si.p.z) | floatBits(si.wo.x) << 32,
                                    floatBits(si.wo.y) | floatBits(si.wo.z) << 32);
            float u = float(h >> 40) * 0x1p-24f;
            chosen = amt < u ? m0_.get() : m1_.get();
        }
        return chosen->resolve(si);
    }
    BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const override {
        return resolve(si)->getBSDF(si, scratch);
    }
    bool isDiffuseOnly() const override { return m0_->isDiffuseOnly() && m1_->isDiffuseOnly(); }
    std::string toString() const override {
        return "[ MixMaterial materials: " + m0_->toString() + " " + m1_->toString() + " ]";
    }

  private:
    std::shared_ptr<Material> m0_, m1_;
    std::shared_ptr<FloatTexture> amount_;
};

class InterfaceMaterial final : public Material {
  public:
    BSDF getBSDF(const SurfaceInteraction&, ScratchBuffer&) const override { return BSDF(); }
    std::string toString() const override { return "[ InterfaceMaterial ]"; }
};

using MaterialFactory = std::function<std::shared_ptr<Material>(const ParameterDictionary&, const NamedTextures&,
                                                                const NamedMaterials&, const FileLoc&)>;

const std::map<std::string, MaterialFactory>& materialFactories() {
    static const std::map<std::string, MaterialFactory> factories = {
        {"diffuse",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials&, const FileLoc&) {
             return std::make_shared<DiffuseMaterial>(
                 getRGBTexture(p, "reflectance", RGB(0.5f), SpectrumType::Albedo, t));
         }},
        {"diffusetransmission",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials&, const FileLoc&) {
             auto r = getRGBTexture(p, "reflectance", RGB(0.25f), SpectrumType::Albedo, t);
             auto tr = getRGBTexture(p, "transmittance", RGB(0.25f), SpectrumType::Albedo, t);
             return std::make_shared<DiffuseTransmissionMaterial>(r, tr, p.getOneFloat("scale", 1));
         }},
        {"conductor",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials&, const FileLoc&) {
             MetalTextures metal = readMetal(p, "eta", "k", t, "conductor");
             bool remap = p.getOneBool("remaproughness", true);
             return std::make_shared<ConductorMaterial>(metal, readRoughness(p, "", t, remap));
         }},
        {"dielectric",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials&, const FileLoc&) {
             float eta = readEta(p, "eta", 1.5f);
             bool remap = p.getOneBool("remaproughness", true);
             return std::make_shared<DielectricMaterial>(eta, readRoughness(p, "", t, remap));
         }},
        {"thindielectric",
         [](const ParameterDictionary& p, const NamedTextures&, const NamedMaterials&, const FileLoc&) {
             return std::make_shared<ThinDielectricMaterial>(readEta(p, "eta", 1.5f));
         }},
        {"coateddiffuse",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials&, const FileLoc&) {
             auto r = getRGBTexture(p, "reflectance", RGB(0.5f), SpectrumType::Albedo, t);
             bool remap = p.getOneBool("remaproughness", true);
             RoughnessTextures rough = readRoughness(p, "", t, remap);
             float eta = readEta(p, "eta", 1.5f);
             return std::make_shared<CoatedDiffuseMaterial>(r, rough, eta, readCoatLayer(p, t, "coateddiffuse"));
         }},
        {"coatedconductor",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials&, const FileLoc&) {
             bool remap = p.getOneBool("remaproughness", true);
             RoughnessTextures iface = readRoughness(p, "interface.", t, remap);
             float eta = readEta(p, "interface.eta", 1.5f);
             CoatLayer layer = readCoatLayer(p, t, "coatedconductor");
             MetalTextures metal = readMetal(p, "conductor.eta", "conductor.k", t, "coatedconductor");
             RoughnessTextures cond = readRoughness(p, "conductor.", t, remap);
             return std::make_shared<CoatedConductorMaterial>(iface, eta, layer, metal, cond);
         }},
        {"mix",
         [](const ParameterDictionary& p, const NamedTextures& t, const NamedMaterials& named,
            const FileLoc& loc) {
             std::vector<std::string> names = p.getStringArray("materials");
             if (names.size() != 2)
                 errorAt(p.has("materials") ? p.locationOf("materials") : loc,
                         "material \"mix\" needs \"string materials\" with exactly two material names");
             std::shared_ptr<Material> m[2];
             for (int i = 0; i < 2; ++i) {
                 auto it = named.find(names[i]);
                 if (it == named.end() || !it->second)
                     errorAt(p.locationOf("materials"), "mix: named material \"" + names[i] + "\" not found");
                 m[i] = it->second;
             }
             return std::make_shared<MixMaterial>(m[0], m[1], getFloatTexture(p, "amount", 0.5f, t));
         }},
        {"interface",
         [](const ParameterDictionary&, const NamedTextures&, const NamedMaterials&, const FileLoc&) {
             return std::make_shared<InterfaceMaterial>();
         }},
    };
    return factories;
}

}  // namespace

std::shared_ptr<Material> createMaterial(const std::string& type, const ParameterDictionary& params,
                                         const NamedTextures& textures, const NamedMaterials& named,
                                         const FileLoc& loc, const std::string& baseDir) {
    // pbrt-v4 treats an empty or "none" type as no material, which is what "interface" means here.
    std::string t = (type.empty() || type == "none") ? "interface" : type;
    const auto& factories = materialFactories();
    auto it = factories.find(t);
    if (it == factories.end()) {
        std::string names;
        for (const auto& f : factories) names += (names.empty() ? "" : ", ") + f.first;
        errorAt(loc, "unsupported material type \"" + type + "\" (supported: " + names + ")");
    }
    if (t != "interface") acceptIgnoredShadingParams(params, t);
    std::shared_ptr<Material> m = it->second(params, textures, named, loc);
    // "mix" shades with the materials it names, and so with their normal maps (pbrt-v4 gives it none).
    if (t != "interface" && t != "mix" && params.has("normalmap")) {
        std::string file = params.getOneString("normalmap", "");
        if (file.empty()) errorAt(params.locationOf("normalmap"), "\"normalmap\" names no file");
        std::filesystem::path path(file);
        if (path.is_relative() && !baseDir.empty()) path = std::filesystem::path(baseDir) / path;
        m->setNormalMap(NormalMap::load(path.string(), params.locationOf("normalmap")));
    }
    return m;
}

}  // namespace lc
