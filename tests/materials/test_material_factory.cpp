// createMaterial: pbrt-v4 parameter names and defaults, tracked parameters (misspellings are reported by
// checkUnused), texture references, the mix material's deterministic choice, and errors.
#include <gtest/gtest.h>

#include "base/rng.h"
#include "host/core/error.h"
#include "host/materials/fresnel.h"
#include "host/materials/material.h"
#include "host/parser/spectra.h"
#include "tests/materials/param_helpers.h"

using namespace lc;
using namespace lc::test;

namespace {

SurfaceInteraction hitAt(Point3 p = Point3(0.1f, 0.2f, 0.3f), Vec3 wo = Vec3(0, 0, 1)) {
    SurfaceInteraction si;
    si.p = p;
    si.ng = si.ns = Normal3(0, 0, 1);
    si.dpdu = Vec3(1, 0, 0);
    si.dpdv = Vec3(0, 1, 0);
    si.uv = Point2(0.5f, 0.5f);
    si.wo = wo;
    return si;
}

std::shared_ptr<Material> make(const std::string& type, const ParameterDictionary& p,
                               const NamedTextures& tex = NamedTextures(), const NamedMaterials& named = {}) {
    auto m = createMaterial(type, p, tex, named, testLoc(50));
    p.checkUnused();
    return m;
}

// Weight f cos / pdf of the mirror sample at normal incidence.
RGB normalIncidenceWeight(const BSDF& bsdf) {
    auto s = bsdf.sample(Vec3(0, 0, 1), 0.01f, Point2(0.5f, 0.5f));
    EXPECT_TRUE(s);
    if (!s) return {};
    return s->f * (std::abs(s->wi.z) / s->pdf);
}

struct QuietWarnings {
    QuietWarnings() { setWarningsQuiet(true); }
    ~QuietWarnings() { setWarningsQuiet(false); }
};

}  // namespace

TEST(MaterialFactory, DiffuseDefaultsAndTextures) {
    ScratchBuffer scratch;
    auto m = make("diffuse", dict({}));
    EXPECT_TRUE(m->isDiffuseOnly());
    BSDF b = m->getBSDF(hitAt(), scratch);
    ASSERT_TRUE(b);
    EXPECT_NEAR(b.f(Vec3(0, 0, 1), normalize(Vec3(1, 0, 1))).g, 0.5f * kInvPi, 1e-6f);

    NamedTextures tex;
    tex.rgbs["wood"] = makeConstantTexture(RGB(0.2f, 0.3f, 0.4f));
    auto t = make("diffuse", dict({strings("texture", "reflectance", {"wood"})}), tex);
    EXPECT_NEAR(t->getBSDF(hitAt(), scratch).f(Vec3(0, 0, 1), Vec3(0, 0, 1)).b, 0.4f * kInvPi, 1e-6f);
    // Reflectances above 1 are clamped: the BSDF stays energy-conserving.
    auto hot = make("diffuse", dict({numbers("float", "reflectance", {3.f})}));
    EXPECT_NEAR(hot->getBSDF(hitAt(), scratch).f(Vec3(0, 0, 1), Vec3(0, 0, 1)).r, kInvPi, 1e-6f);
}

TEST(MaterialFactory, MisspelledOrUnknownParametersAreReported) {
    auto p = dict({numbers("rgb", "reflectanse", {0.1f, 0.2f, 0.3f}, 12)});
    createMaterial("diffuse", p, NamedTextures(), {}, testLoc(50));
    try {
        p.checkUnused();
        FAIL() << "misspelled parameter not reported";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().line, 12);
    }
    try {
        createMaterial("plastic", dict({}), NamedTextures(), {}, testLoc(50));
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().line, 50);
        EXPECT_NE(e.message().find("supported"), std::string::npos);
        EXPECT_NE(e.message().find("coatedconductor"), std::string::npos);
    }
    // A texture name nobody defined: error at the parameter.
    try {
        createMaterial("diffuse", dict({strings("texture", "reflectance", {"nothere"}, 33)}), NamedTextures(), {},
                       testLoc(50));
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().line, 33);
    }
}

TEST(MaterialFactory, ConductorEtaKOrReflectance) {
    ScratchBuffer scratch;
    // Default: copper.
    auto cu = make("conductor", dict({}));
    RGB cuEta = *namedSpectrumToRGB("metal-Cu-eta", SpectrumType::Unbounded);
    RGB cuK = *namedSpectrumToRGB("metal-Cu-k", SpectrumType::Unbounded);
    RGB w = normalIncidenceWeight(cu->getBSDF(hitAt(), scratch));
    RGB expected = frComplex(1, cuEta, cuK);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w[c], expected[c], 1e-5f);
    // "reflectance" is reproduced exactly at normal incidence.
    auto r = make("conductor", dict({numbers("rgb", "reflectance", {0.5f, 0.6f, 0.7f})}));
    w = normalIncidenceWeight(r->getBSDF(hitAt(), scratch));
    EXPECT_NEAR(w.r, 0.5f, 1e-5f);
    EXPECT_NEAR(w.b, 0.7f, 1e-5f);
    EXPECT_THROW(createMaterial("conductor",
                                dict({numbers("rgb", "reflectance", {0.5f, 0.6f, 0.7f}),
                                      numbers("float", "eta", {1})}),
                                NamedTextures(), {}, testLoc(50)),
                 SceneError);
    // Roughness: remapped by default (sqrt), glossy; remaproughness false takes alpha as given.
    auto rough = make("conductor", dict({numbers("float", "roughness", {0.25f})}));
    EXPECT_EQ(rough->getBSDF(hitAt(), scratch).flags(), unsigned(kBxDFGlossyReflection));
    auto tiny =
        make("conductor", dict({numbers("float", "roughness", {1e-4f}), boolean("remaproughness", false)}));
    EXPECT_EQ(tiny->getBSDF(hitAt(), scratch).flags(), unsigned(kBxDFSpecularReflection));
    auto tinyRemapped = make("conductor", dict({numbers("float", "roughness", {1e-4f})}));  // alpha 0.01
    EXPECT_EQ(tinyRemapped->getBSDF(hitAt(), scratch).flags(), unsigned(kBxDFGlossyReflection));
    // With both uroughness and vroughness given, "roughness" is not read (as in pbrt-v4) and so reported.
    auto p = dict({numbers("float", "uroughness", {0.1f}), numbers("float", "vroughness", {0.2f}),
                   numbers("float", "roughness", {0.3f})});
    createMaterial("conductor", p, NamedTextures(), {}, testLoc(50));
    EXPECT_THROW(p.checkUnused(), SceneError);
}

TEST(MaterialFactory, BrassConductor) {
    ScratchBuffer scratch;
    auto brass =
        make("conductor",
             dict({strings("spectrum", "eta", {"metal-CuZn-eta"}), strings("spectrum", "k", {"metal-CuZn-k"})}));
    RGB w = normalIncidenceWeight(brass->getBSDF(hitAt(), scratch));
    RGB expected = frComplex(1, *namedSpectrumToRGB("metal-CuZn-eta", SpectrumType::Unbounded),
                             *namedSpectrumToRGB("metal-CuZn-k", SpectrumType::Unbounded));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w[c], expected[c], 1e-5f);
    EXPECT_GT(w.r, w.g);  // yellow
    EXPECT_GT(w.g, 1.5f * w.b);
}

TEST(MaterialFactory, DielectricEtaForms) {
    ScratchBuffer scratch;
    QuietWarnings quiet;
    auto reflectanceAtNormal = [&](const std::shared_ptr<Material>& m) {
        BSDF b = m->getBSDF(hitAt(), scratch);
        auto s = b.sample(Vec3(0, 0, 1), 0.f, Point2(0.5f, 0.5f));  // uc = 0: the reflection lobe
        EXPECT_TRUE(s && s->isReflection());
        return s ? s->pdf : 0.f;  // pdf of choosing reflection = Fresnel R
    };
    auto fresnel0 = [](float eta) { return sqr((eta - 1) / (eta + 1)); };
    EXPECT_NEAR(reflectanceAtNormal(make("dielectric", dict({}))), fresnel0(1.5f), 1e-6f);
    EXPECT_NEAR(reflectanceAtNormal(make("dielectric", dict({numbers("float", "eta", {1.33f})}))), fresnel0(1.33f),
                1e-6f);
    int before = warningCount();
    float bk7 = *namedSpectrumEta("glass-BK7");
    EXPECT_NEAR(reflectanceAtNormal(make("dielectric", dict({strings("spectrum", "eta", {"glass-BK7"})}))),
                fresnel0(bk7), 1e-6f);
    // Sampled pairs: the value at 550 nm (linear between 500 and 600 nm), dispersion reported once.
    auto pairs = make("dielectric", dict({numbers("spectrum", "eta", {400, 1.6f, 500, 1.55f, 600, 1.45f})}));
    EXPECT_NEAR(reflectanceAtNormal(pairs), fresnel0(1.5f), 1e-5f);
    EXPECT_GT(warningCount(), before);
    // The crystals pbrt-v4 names "metal-MgO-eta" / "metal-TiO2-eta" are IORs like the glasses.
    float tio2 = *namedSpectrumEta("metal-TiO2-eta");
    EXPECT_NEAR(reflectanceAtNormal(make("dielectric", dict({strings("spectrum", "eta", {"metal-TiO2-eta"})}))),
                fresnel0(tio2), 1e-6f);
    EXPECT_THROW(createMaterial("dielectric", dict({strings("texture", "eta", {"x"})}), NamedTextures(), {},
                                testLoc(50)),
                 SceneError);
    EXPECT_THROW(createMaterial("dielectric", dict({numbers("float", "eta", {-1})}), NamedTextures(), {},
                                testLoc(50)),
                 SceneError);
    // eta = 1: a pass-through boundary.
    EXPECT_EQ(make("dielectric", dict({numbers("float", "eta", {1})}))->getBSDF(hitAt(), scratch).flags(),
              unsigned(kBxDFSpecularTransmission));
    auto thin = make("thindielectric", dict({numbers("float", "eta", {1.5f})}));
    EXPECT_EQ(thin->getBSDF(hitAt(), scratch).flags(),
              unsigned(kBxDFReflection | kBxDFTransmission | kBxDFSpecular));
}

TEST(MaterialFactory, CoatedMaterialsAcceptPbrtParameters) {
    ScratchBuffer scratch;
    QuietWarnings quiet;
    int before = warningCount();
    auto cd = make("coateddiffuse",
                   dict({numbers("rgb", "reflectance", {0.4f, 0.2f, 0.2f}),
                         numbers("float", "roughness", {0.025f}),
                         numbers("float", "thickness", {0.02f}), numbers("float", "eta", {1.4f}),
                         numbers("rgb", "albedo", {0.1f, 0.1f, 0.1f}), numbers("float", "g", {0.3f}),
                         numbers("integer", "maxdepth", {5}), numbers("integer", "nsamples", {2}),
                         boolean("remaproughness", false)}));
    EXPECT_GT(warningCount(), before);  // albedo/g and maxdepth/nsamples are noted as approximated
    BSDF b = cd->getBSDF(hitAt(), scratch);
    EXPECT_EQ(b.flags(), unsigned(kBxDFReflection | kBxDFGlossy | kBxDFDiffuse));
    EXPECT_FALSE(cd->isDiffuseOnly());
    // Smooth coat by default.
    EXPECT_TRUE(make("coateddiffuse", dict({}))->getBSDF(hitAt(), scratch).flags() & kBxDFSpecular);

    auto cc = make("coatedconductor",
                   dict({numbers("spectrum", "conductor.eta", {400, 0.2f, 700, 0.2f}),
                         numbers("spectrum", "conductor.k", {400, 3.f, 700, 3.f}),
                         numbers("float", "interface.roughness", {0.02f}),
                         numbers("float", "conductor.roughness", {0.002f}),
                         numbers("float", "interface.eta", {1.5f}),
                         numbers("float", "thickness", {0.01f})}));
    BSDF c = cc->getBSDF(hitAt(), scratch);
    EXPECT_TRUE(c.flags() & kBxDFGlossy);
    EXPECT_GT(c.f(Vec3(0, 0, 1), normalize(Vec3(0.01f, 0, 1))).g, 0);
    auto ccr = make("coatedconductor", dict({numbers("rgb", "reflectance", {0.9f, 0.8f, 0.3f}),
                                             numbers("float", "interface.uroughness", {0.1f}),
                                             numbers("float", "interface.vroughness", {0.2f})}));
    EXPECT_TRUE(ccr->getBSDF(hitAt(), scratch));
    EXPECT_THROW(createMaterial("coatedconductor",
                                dict({numbers("rgb", "reflectance", {0.5f, 0.5f, 0.5f}),
                                      numbers("rgb", "conductor.k", {1, 1, 1})}),
                                NamedTextures(), {}, testLoc(50)),
                 SceneError);
}

TEST(MaterialFactory, DiffuseTransmission) {
    ScratchBuffer scratch;
    auto d = make("diffusetransmission", dict({}));
    EXPECT_TRUE(d->isDiffuseOnly());
    BSDF b = d->getBSDF(hitAt(), scratch);
    EXPECT_NEAR(b.f(Vec3(0, 0, 1), Vec3(0, 0, 1)).g, 0.25f * kInvPi, 1e-6f);
    EXPECT_NEAR(b.f(Vec3(0, 0, 1), Vec3(0, 0, -1)).g, 0.25f * kInvPi, 1e-6f);
    auto s = make("diffusetransmission", dict({numbers("float", "scale", {2}), numbers("rgb", "transmittance",
                                                                                       {0.1f, 0.2f, 0.3f})}));
    BSDF bs = s->getBSDF(hitAt(), scratch);
    EXPECT_NEAR(bs.f(Vec3(0, 0, 1), Vec3(0, 0, -1)).b, 0.6f * kInvPi, 1e-6f);
    EXPECT_NEAR(bs.f(Vec3(0, 0, 1), Vec3(0, 0, 1)).b, 0.5f * kInvPi, 1e-6f);
}

TEST(MaterialFactory, MixChoosesDeterministicallyByAmount) {
    NamedMaterials named;
    named["red"] = make("diffuse", dict({numbers("rgb", "reflectance", {1, 0, 0})}));
    named["blue"] = make("diffuse", dict({numbers("rgb", "reflectance", {0, 0, 1})}));
    auto mix = make("mix",
                    dict({strings("string", "materials", {"red", "blue"}), numbers("float", "amount", {0.3f})}),
                    NamedTextures(), named);
    EXPECT_TRUE(mix->isDiffuseOnly());
    RNG rng(12);
    int second = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        SurfaceInteraction si = hitAt(Point3(rng.uniform(), rng.uniform(), rng.uniform()));
        const Material* m = mix->resolve(si);
        ASSERT_TRUE(m == named["red"].get() || m == named["blue"].get());
        ASSERT_EQ(m, mix->resolve(si));  // the same hit always picks the same material
        second += m == named["blue"].get();
    }
    // amount is the probability of the second material: binomial standard deviation sqrt(n p (1 - p)) ~ 65.
    EXPECT_NEAR(second, 0.3 * n, 5 * std::sqrt(n * 0.3 * 0.7));
    auto allFirst =
        make("mix", dict({strings("string", "materials", {"red", "blue"}), numbers("float", "amount", {0})}),
             NamedTextures(), named);
    EXPECT_EQ(allFirst->resolve(hitAt()), named["red"].get());
    ScratchBuffer scratch;
    EXPECT_TRUE(allFirst->getBSDF(hitAt(), scratch));
    EXPECT_THROW(createMaterial("mix", dict({strings("string", "materials", {"red", "green"})}), NamedTextures(),
                                named, testLoc(50)),
                 SceneError);
    EXPECT_THROW(createMaterial("mix", dict({strings("string", "materials", {"red"})}), NamedTextures(), named,
                                testLoc(50)),
                 SceneError);
}

TEST(MaterialFactory, InterfaceAndIgnoredShadingParameters) {
    ScratchBuffer scratch;
    EXPECT_FALSE(make("interface", dict({}))->getBSDF(hitAt(), scratch));
    EXPECT_FALSE(make("none", dict({}))->getBSDF(hitAt(), scratch));
    QuietWarnings quiet;
    int before = warningCount();
    auto m = make("diffuse", dict({numbers("float", "displacement", {0.1f})}));
    EXPECT_GT(warningCount(), before);
    EXPECT_TRUE(m->getBSDF(hitAt(), scratch));
    // Normal maps are read (tests/render/test_normal_map.cpp): a missing file is an error, not a warning.
    EXPECT_THROW(make("diffuse", dict({strings("string", "normalmap", {"no-such-normal-map.png"})})), SceneError);
}
