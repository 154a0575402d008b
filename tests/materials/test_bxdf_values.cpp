// Specific values of the BxDFs against closed forms: Fresnel terms, Lambert albedo, radiance scaling at
// refraction, thin-slab inter-reflection, and the analytic coated models in the limits where they must reduce
// to simpler BxDFs.
#include <gtest/gtest.h>

#include "base/rng.h"
#include "base/sampling.h"
#include "host/materials/bxdfs.h"
#include "host/materials/coated.h"
#include "host/materials/fresnel.h"
#include "tests/materials/bsdf_checks.h"

using namespace lc;
using namespace lc::test;

namespace {
const RGB kGoldEta(0.143f, 0.374f, 1.442f), kGoldK(3.983f, 2.385f, 1.603f);

// Weight f |cos| / pdf of one sample.
RGB weight(const BSDFSample& s) { return s.f * (std::abs(s.wi.z) / s.pdf); }
}  // namespace

TEST(Fresnel, DielectricKnownValues) {
    EXPECT_NEAR(frDielectric(1, 1.5f), 0.04f, 1e-6f);                  // ((1.5 - 1) / (1.5 + 1))^2
    EXPECT_NEAR(frDielectric(-1, 1.5f), 0.04f, 1e-6f);                 // same from inside
    EXPECT_EQ(frDielectric(-std::cos(radians(60)), 1.5f), 1.f);        // beyond the critical angle 41.8 deg
    EXPECT_LT(frDielectric(-std::cos(radians(40)), 1.5f), 1.f);
    EXPECT_NEAR(frDielectric(0, 1.5f), 1.f, 1e-6f);                     // grazing
    // At Brewster's angle the p-polarized reflectance vanishes: F = r_s^2 / 2.
    float thetaB = std::atan(1.5f), ci = std::cos(thetaB), ct = std::sqrt(1 - sqr(std::sin(thetaB) / 1.5f));
    float rs = (ci - 1.5f * ct) / (ci + 1.5f * ct);
    EXPECT_NEAR(frDielectric(ci, 1.5f), 0.5f * rs * rs, 1e-6f);
}

TEST(Fresnel, ConductorNormalIncidence) {
    for (auto [n, k] : {std::pair<float, float>{0.2f, 3.9f}, {1.4f, 1.6f}, {2.5f, 0.f}}) {
        float expected = (sqr(n - 1) + k * k) / (sqr(n + 1) + k * k);
        EXPECT_NEAR(frComplex(1, {n, k}), expected, 1e-5f) << n << " + " << k << "i";
    }
    // The real-arithmetic form agrees with the complex Fresnel equations at every angle.
    for (float c = 0; c <= 1; c += 0.05f)
        for (auto [n, k] : {std::pair<float, float>{0.143f, 3.98f}, {1.44f, 1.6f}, {0.05f, 0.2f}, {1.5f, 0.f}})
            EXPECT_NEAR(frConductor(c, n, k), frComplex(c, std::complex<float>(n, k)), 2e-5f) << c << " " << n;
    // k = 0 is a dielectric.
    for (float c : {0.2f, 0.5f, 0.9f}) EXPECT_NEAR(frComplex(c, {1.7f, 0.f}), frDielectric(c, 1.7f), 1e-5f);
}

TEST(Diffuse, ReflectanceHalfHasAlbedoHalf) {
    DiffuseBxDF d(RGB(0.5f));
    uint64_t seed = 3;
    for (float theta : {0.f, 30.f, 60.f, 85.f, 120.f}) {
        Vec3 wo = directionDeg(theta, 10);
        AlbedoEstimate s = albedoBySampling(d, wo, TransportMode::Radiance, 20000, seed++);
        EXPECT_NEAR(s.mean.g, 0.5f, 1e-5f);  // cosine sampling: every sample weighs exactly R
        AlbedoEstimate u = albedoByUniformSampling(d, wo, TransportMode::Radiance, 200000, seed++);
        EXPECT_LT(u.stdError.g, 0.003f);  // the check below has power
        EXPECT_NEAR(u.mean.g, 0.5f, 4 * u.stdError.g);
    }
}

TEST(DiffuseTransmission, LobesCarryReflectanceAndTransmittance) {
    DiffuseTransmissionBxDF d(RGB(0.3f, 0.2f, 0.1f), RGB(0.6f, 0.7f, 0.8f));
    Vec3 wo = directionDeg(40, 0);
    RNG rng(9);
    double refl[3] = {0, 0, 0}, trans[3] = {0, 0, 0};
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        Point2 u(rng.uniform(), rng.uniform());
        auto r = d.sample(wo, rng.uniform(), u, TransportMode::Radiance, BxDFReflTransFlags::Reflection);
        auto t = d.sample(wo, rng.uniform(), u, TransportMode::Radiance, BxDFReflTransFlags::Transmission);
        ASSERT_TRUE(r && t);
        EXPECT_GT(r->wi.z, 0);
        EXPECT_LT(t->wi.z, 0);
        for (int c = 0; c < 3; ++c) {
            refl[c] += weight(*r)[c] / double(n);
            trans[c] += weight(*t)[c] / double(n);
        }
    }
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(refl[c], RGB(0.3f, 0.2f, 0.1f)[c], 1e-4f);
        EXPECT_NEAR(trans[c], RGB(0.6f, 0.7f, 0.8f)[c], 1e-4f);
    }
}

TEST(Conductor, SmoothIsMirrorWithComplexFresnel) {
    ConductorBxDF c(TrowbridgeReitz(0, 0), kGoldEta, kGoldK);
    EXPECT_EQ(c.flags(), unsigned(kBxDFSpecularReflection));
    Vec3 wo = directionDeg(50, 120);
    auto s = c.sample(wo, 0.5f, {0.3f, 0.7f}, TransportMode::Radiance);
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
    EXPECT_NEAR(s->wi.y, -wo.y, 1e-6f);
    EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
    RGB expected = frComplex(wo.z, kGoldEta, kGoldK);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(weight(*s)[ch], expected[ch], 1e-5f);
    // Tiny roughness is still a mirror (pbrt-v4's effectively-smooth threshold 1e-3).
    EXPECT_EQ(ConductorBxDF(TrowbridgeReitz(5e-4f, 5e-4f), kGoldEta, kGoldK).flags(),
              unsigned(kBxDFSpecularReflection));
    EXPECT_EQ(ConductorBxDF(TrowbridgeReitz(0.01f, 5e-4f), kGoldEta, kGoldK).flags(),
              unsigned(kBxDFGlossyReflection));
}

TEST(Dielectric, SmoothWeightsAndRadianceScaling) {
    DielectricBxDF d(1.5f, TrowbridgeReitz(0, 0));
    Vec3 up(0, 0, 1), down(0, 0, -1);
    // From outside at normal incidence: R = 0.04 is sampled for uc < 0.04.
    auto r = d.sample(up, 0.01f, {0.5f, 0.5f}, TransportMode::Radiance);
    ASSERT_TRUE(r && r->isReflection());
    EXPECT_NEAR(r->pdf, 0.04f, 1e-6f);
    EXPECT_NEAR(weight(*r).g, 1.f, 1e-6f);  // f / pdf carries R / (R / (R + T))
    auto t = d.sample(up, 0.5f, {0.5f, 0.5f}, TransportMode::Radiance);
    ASSERT_TRUE(t && t->isTransmission());
    EXPECT_NEAR(t->wi.z, -1.f, 1e-6f);
    EXPECT_NEAR(t->eta, 1.5f, 1e-6f);
    EXPECT_NEAR(t->f.g * std::abs(t->wi.z), 0.96f / 2.25f, 1e-5f);  // T / eta^2 into the glass
    auto ti = d.sample(up, 0.5f, {0.5f, 0.5f}, TransportMode::Importance);
    EXPECT_NEAR(ti->f.g * std::abs(ti->wi.z), 0.96f, 1e-5f);  // no scaling for importance
    auto out = d.sample(down, 0.5f, {0.5f, 0.5f}, TransportMode::Radiance);
    ASSERT_TRUE(out && out->isTransmission());
    EXPECT_NEAR(out->f.g * std::abs(out->wi.z), 0.96f * 2.25f, 1e-4f);  // T eta^2 out of the glass
    // Beyond the critical angle inside: always total internal reflection.
    Vec3 wo = directionDeg(180 - 60, 0);
    for (float uc : {0.f, 0.5f, 0.999f}) {
        auto s = d.sample(wo, uc, {0.5f, 0.5f}, TransportMode::Radiance);
        ASSERT_TRUE(s && s->isReflection());
        EXPECT_NEAR(weight(*s).g, 1.f, 1e-6f);
    }
    // Restricting the lobes.
    auto only = d.sample(up, 0.01f, {0.5f, 0.5f}, TransportMode::Radiance, BxDFReflTransFlags::Transmission);
    ASSERT_TRUE(only && only->isTransmission());
    EXPECT_NEAR(only->pdf, 1.f, 1e-6f);
}

TEST(Dielectric, IndexMatchedPassesThrough) {
    for (float alpha : {0.f, 0.4f}) {
        DielectricBxDF d(1.f, TrowbridgeReitz(alpha, alpha));
        EXPECT_EQ(d.flags(), unsigned(kBxDFSpecularTransmission));
        Vec3 wo = normalize(Vec3(0.3f, -0.5f, 0.8f));
        for (float uc : {0.f, 0.5f, 0.999f}) {
            auto s = d.sample(wo, uc, {0.2f, 0.9f}, TransportMode::Radiance);
            ASSERT_TRUE(s);
            EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
            EXPECT_NEAR(s->wi.y, -wo.y, 1e-6f);
            EXPECT_NEAR(s->wi.z, -wo.z, 1e-6f);
            EXPECT_NEAR(weight(*s).g, 1.f, 1e-6f);
        }
    }
}

TEST(Dielectric, RoughRestrictedLobes) {
    DielectricBxDF d(1.5f, TrowbridgeReitz(0.3f, 0.3f));
    Vec3 wo = directionDeg(30, 0), wr = directionDeg(35, 170), wt = directionDeg(160, 180);
    EXPECT_GT(d.pdf(wo, wr, TransportMode::Radiance, BxDFReflTransFlags::Reflection), 0);
    EXPECT_EQ(d.pdf(wo, wr, TransportMode::Radiance, BxDFReflTransFlags::Transmission), 0);
    EXPECT_GT(d.pdf(wo, wt, TransportMode::Radiance, BxDFReflTransFlags::Transmission), 0);
    EXPECT_EQ(d.pdf(wo, wt, TransportMode::Radiance, BxDFReflTransFlags::Reflection), 0);
    // Restricted to one lobe its pdf integrates to one when nothing is lost to invalid samples.
    EXPECT_GT(d.pdf(wo, wt, TransportMode::Radiance, BxDFReflTransFlags::Transmission),
              d.pdf(wo, wt, TransportMode::Radiance, BxDFReflTransFlags::All));
}

TEST(ThinDielectric, InterReflectionSeries) {
    ThinDielectricBxDF d(1.5f);
    Vec3 wo(0, 0, 1);
    auto r = d.sample(wo, 0.f, {0.5f, 0.5f}, TransportMode::Radiance);
    ASSERT_TRUE(r && r->isReflection());
    EXPECT_NEAR(r->pdf, 2 * 0.04f / 1.04f, 1e-6f);  // R + T^2 R / (1 - R^2) = 2R / (1 + R)
    auto t = d.sample(wo, 0.99f, {0.5f, 0.5f}, TransportMode::Radiance);
    ASSERT_TRUE(t && t->isTransmission());
    EXPECT_EQ(t->wi.z, -1.f);
    EXPECT_NEAR(t->pdf, 1 - 2 * 0.04f / 1.04f, 1e-6f);
    EXPECT_NEAR(weight(*t).g, 1.f, 1e-6f);
}

TEST(CoatedDiffuse, IndexMatchedClearCoatIsLambertian) {
    // eta = 1 and no absorption: no interface and no slab, so the model must reduce to R / pi.
    RGB R(0.7f, 0.4f, 0.2f);
    CoatedDiffuseBxDF c(R, DielectricCoat(1.f, TrowbridgeReitz(0, 0)), 0.f, RGB(0.f));
    DiffuseBxDF d(R);
    RNG rng(4);
    for (int i = 0; i < 1000; ++i) {
        Vec3 wo = sampleUniformSphere({rng.uniform(), rng.uniform()});
        Vec3 wi = sampleUniformSphere({rng.uniform(), rng.uniform()});
        RGB a = c.f(wo, wi, TransportMode::Radiance), b = d.f(wo, wi, TransportMode::Radiance);
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(a[ch], b[ch], 2e-4f * b[ch] + 1e-7f);
        ASSERT_NEAR(c.pdf(wo, wi, TransportMode::Radiance), d.pdf(wo, wi, TransportMode::Radiance), 1e-5f);
    }
}

TEST(CoatedDiffuse, SmoothWhiteLosslessReturnsAllEnergy) {
    // The analytic albedo F + (1 - F) t / (1 - r) is 1 when t + r = 1; only the quadrature separates them.
    CoatedDiffuseBxDF c(RGB(1.f), DielectricCoat(1.5f, TrowbridgeReitz(0, 0)), 0.f, RGB(0.f));
    for (float theta = 0; theta <= 89; theta += 1) {
        Vec3 wo = directionDeg(theta, 0);
        float total = frDielectric(wo.z, 1.5f) + c.baseAlbedo(wo).g;
        EXPECT_LE(total, 1 + 1e-6f) << theta;
        EXPECT_GT(total, 0.999f) << theta;
    }
}

TEST(CoatedDiffuse, AnalyticAlbedoMatchesIntegratedF) {
    // baseAlbedo() is derived in closed form from f(); integrate f() numerically to confirm the derivation.
    CoatedDiffuseBxDF c(RGB(0.8f, 0.5f, 0.2f), DielectricCoat(1.5f, TrowbridgeReitz(0, 0)), 0.3f,
                        RGB(0.2f, 0.f, 0.6f));
    uint64_t seed = 77;
    for (float theta : {5.f, 45.f, 80.f}) {
        Vec3 wo = directionDeg(theta, 30);
        AlbedoEstimate u = albedoByUniformSampling(c, wo, TransportMode::Radiance, 200000, seed++);
        RGB a = c.baseAlbedo(wo);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(u.mean[ch], a[ch], 4 * u.stdError[ch] + 1e-4f) << theta;
    }
}

TEST(CoatedDiffuse, SlabAbsorptionAndAlbedo) {
    DielectricCoat coat(1.5f, TrowbridgeReitz(0, 0));
    Vec3 wo = directionDeg(20, 0);
    float thin = CoatedDiffuseBxDF(RGB(0.8f), coat, 0.01f, RGB(0.f)).baseAlbedo(wo).g;
    float thick = CoatedDiffuseBxDF(RGB(0.8f), coat, 1.f, RGB(0.f)).baseAlbedo(wo).g;
    float none = CoatedDiffuseBxDF(RGB(0.8f), coat, 0.f, RGB(0.f)).baseAlbedo(wo).g;
    float scattering = CoatedDiffuseBxDF(RGB(0.8f), coat, 1.f, RGB(1.f)).baseAlbedo(wo).g;
    EXPECT_LT(thick, thin);
    EXPECT_LT(thin, none);
    // Documented approximation: a non-absorbing (albedo 1) slab scatters forward only, i.e. is clear.
    EXPECT_NEAR(scattering, none, 1e-6f);
    // A very thick absorbing slab hides the base entirely.
    EXPECT_LT(CoatedDiffuseBxDF(RGB(0.8f), coat, 50.f, RGB(0.f)).baseAlbedo(wo).g, 1e-6f);
}

TEST(CoatedDiffuse, TwoSided) {
    CoatedDiffuseBxDF c(RGB(0.6f), DielectricCoat(1.5f, TrowbridgeReitz(0.2f, 0.2f)), 0.01f, RGB(0.f));
    RNG rng(2);
    for (int i = 0; i < 200; ++i) {
        Vec3 wo = sampleUniformSphere({rng.uniform(), rng.uniform()});
        Vec3 wi = sampleUniformSphere({rng.uniform(), rng.uniform()});
        EXPECT_EQ(c.f(wo, wi, TransportMode::Radiance).g, c.f(-wo, -wi, TransportMode::Radiance).g);
        EXPECT_EQ(c.pdf(wo, wi, TransportMode::Radiance), c.pdf(-wo, -wi, TransportMode::Radiance));
    }
}

TEST(CoatTables, AlbedoMatchesNumericalIntegration) {
    const CoatTables& table = CoatTables::forEta(1.5f);
    EXPECT_EQ(&table, &CoatTables::forEta(1.5f));  // shared
    // Smooth limit: exactly the Fresnel term.
    for (float mu : {0.1f, 0.5f, 1.f}) EXPECT_NEAR(table.albedo(mu, 0), frDielectric(mu, 1.5f), 2e-3f);
    // Off the table's nodes: compare with a Monte-Carlo integral of the coat's reflection lobe.
    for (float alpha : {0.07f, 0.3f, 0.9f}) {
        DielectricCoat coat(1.5f, TrowbridgeReitz(alpha, alpha));
        for (float theta : {10.f, 55.f, 80.f}) {
            Vec3 wo = directionDeg(theta, 0);
            RNG rng(uint64_t(alpha * 1000 + theta));
            double sum = 0;
            const int n = 100000;
            for (int i = 0; i < n; ++i) {
                Vec3 wi;
                if (!coat.sample(wo, {rng.uniform(), rng.uniform()}, &wi)) continue;
                sum += coat.f(wo, wi) * wi.z / coat.pdf(wo, wi);
            }
            EXPECT_NEAR(table.albedo(wo.z, alpha), sum / n, 4e-3) << "alpha " << alpha << " theta " << theta;
        }
    }
}

TEST(CoatTables, TrappedFractionIsAccurateAndConservative) {
    // Reference: Monte-Carlo over the white GGX lobe leaving the inside direction, of the coat's internal
    // reflectance (1 beyond the critical angle, else the smooth Fresnel term at the outside angle).
    const float eta = 1.5f;
    const CoatTables& table = CoatTables::forEta(eta);
    for (float alpha : {0.05f, 0.2f, 0.6f}) {
        for (float muIn : {0.3f, 0.76f, 0.9f, 1.f}) {
            TrowbridgeReitz d(alpha, alpha);
            Vec3 w(std::sqrt(1 - muIn * muIn), 0, muIn);
            RNG rng(uint64_t(alpha * 100 + muIn * 10));
            double sum = 0;
            const int n = 100000;
            for (int i = 0; i < n; ++i) {
                Vec3 wr = reflect(w, d.sampleWm(w, {rng.uniform(), rng.uniform()}));
                if (wr.z <= 0) continue;
                float c2 = 1 - eta * eta * (1 - wr.z * wr.z);
                sum += d.G(w, wr) / d.G1(w) * (c2 <= 0 ? 1.f : frDielectric(std::sqrt(c2), eta));
            }
            double ref = sum / n, v = table.trapped(muIn, alpha, 0);
            // Never above the integral (beyond Monte-Carlo noise), and not much below it.
            EXPECT_LE(v, ref + 0.004) << "alpha " << alpha << " mu' " << muIn;
            EXPECT_GE(v, ref - 0.03) << "alpha " << alpha << " mu' " << muIn;
        }
    }
    // Beyond the critical angle a narrow lobe is trapped entirely.
    EXPECT_GT(table.trapped(0.5f, 0.01f, 0), 0.99f);
}

TEST(CoatedConductor, TrappedLightReturnsToTheSurface) {
    // A white mirror under a clear coat loses almost nothing; the trapped-light term carries what the first
    // bounce's total internal reflection would otherwise drop.
    CoatedConductorBxDF c(DielectricCoat(1.5f, TrowbridgeReitz(0, 0)), TrowbridgeReitz(0.3f, 0.3f), RGB(0.01f),
                          RGB(20.f), 0.f, RGB(0.f));
    Vec3 wo = directionDeg(20, 0);
    EXPECT_GT(c.trappedAlbedo(wo).g, 0.15f);  // a GGX lobe with alpha 0.3 sends ~35% beyond the critical angle
    AlbedoEstimate a = albedoBySampling(c, wo, TransportMode::Radiance, 50000, 3);
    EXPECT_GT(a.mean.g, 0.8f);
    EXPECT_LE(a.mean.g, 1 + 4 * a.stdError.g);
    // No trapped light without a coat that reflects, or with a mirror base (the exact series covers it).
    CoatedConductorBxDF clear(DielectricCoat(1.f, TrowbridgeReitz(0, 0)), TrowbridgeReitz(0.3f, 0.3f), RGB(0.01f),
                              RGB(20.f), 0.f, RGB(0.f));
    EXPECT_EQ(clear.trappedAlbedo(wo).g, 0.f);
}

TEST(CoatedConductor, SmoothLayersSumTheExactSeries) {
    float eta = 1.5f, tau = 0.2f;
    CoatedConductorBxDF c(DielectricCoat(eta, TrowbridgeReitz(0, 0)), TrowbridgeReitz(0, 0), kGoldEta, kGoldK,
                          tau, RGB(0.f));
    Vec3 wo = directionDeg(30, 45);
    auto s = c.sample(wo, 0.5f, {0.5f, 0.5f}, TransportMode::Radiance);
    ASSERT_TRUE(s && s->isSpecular());
    EXPECT_EQ(s->pdf, 1.f);
    // Independent closed form: F + (1 - F)^2 Fc A^2 / (1 - F Fc A^2) with Fc at the refracted angle.
    float F = frDielectric(wo.z, eta);
    float cosIn = std::sqrt(1 - sqr(std::sin(radians(30))) / (eta * eta));
    float A = std::exp(-tau / cosIn);
    RGB Fc = frComplex(cosIn, kGoldEta / eta, kGoldK / eta);
    for (int ch = 0; ch < 3; ++ch) {
        float expected = F + sqr(1 - F) * Fc[ch] * A * A / (1 - F * Fc[ch] * A * A);
        EXPECT_NEAR(weight(*s)[ch], expected, 1e-5f);
    }
}

TEST(CoatedConductor, IndexMatchedClearCoatIsTheConductor) {
    TrowbridgeReitz rough(0.3f, 0.15f);
    CoatedConductorBxDF c(DielectricCoat(1.f, TrowbridgeReitz(0.2f, 0.2f)), rough, kGoldEta, kGoldK, 0.f,
                          RGB(0.f));
    ConductorBxDF m(rough, kGoldEta, kGoldK);
    RNG rng(8);
    for (int i = 0; i < 2000; ++i) {
        Vec3 wo = sampleUniformSphere({rng.uniform(), rng.uniform()});
        Vec3 wi = sampleUniformSphere({rng.uniform(), rng.uniform()});
        RGB a = c.f(wo, wi, TransportMode::Radiance), b = m.f(wo, wi, TransportMode::Radiance);
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(a[ch], b[ch], 1e-4f * b[ch] + 1e-6f);
        float pa = c.pdf(wo, wi, TransportMode::Radiance), pb = m.pdf(wo, wi, TransportMode::Radiance);
        ASSERT_NEAR(pa, pb, 1e-4f * pb + 1e-6f);
    }
}

TEST(CoatedConductor, RoughCoatBlursTheBase) {
    CoatedConductorBxDF c(DielectricCoat(1.5f, TrowbridgeReitz(0.4f, 0.2f)), TrowbridgeReitz(0, 0), kGoldEta,
                          kGoldK, 0.01f, RGB(0.f));
    // alpha_base^2 = 0 + (alpha_coat (1 - 1/eta))^2 / 2 per axis.
    EXPECT_NEAR(c.baseDistribution().alphaX(), 0.4f / 3 / std::sqrt(2.f), 1e-6f);
    EXPECT_NEAR(c.baseDistribution().alphaY(), 0.2f / 3 / std::sqrt(2.f), 1e-6f);
    EXPECT_FALSE(c.flags() & kBxDFSpecular);
}

TEST(CoatedDiffuse, SmoothCoatMatchesARandomWalk) {
    // For a smooth coat the analytic model is exact: compare it with a direct simulation of the same layer
    // (enter with 1 - F, cross the slab, Lambertian base, escape with 1 - F_internal or bounce back down).
    const float eta = 1.5f, tau = 0.25f;
    const RGB R(0.9f, 0.6f, 0.3f), albedo(0.f, 0.5f, 0.f);
    CoatedDiffuseBxDF c(R, DielectricCoat(eta, TrowbridgeReitz(0, 0)), tau, albedo);
    RGB sigma = RGB(1 - albedo.r, 1 - albedo.g, 1 - albedo.b) * tau;
    auto A = [&](float mu) { return rgbExp(sigma * (-1 / mu)); };
    const Vec3 wo = directionDeg(35, 0);
    const float woIn = std::sqrt(1 - sqr(std::sin(radians(35))) / (eta * eta));
    const int nBins = 4, walks = 200000;
    double bins[nBins][3] = {}, bins2[nBins][3] = {};  // mean and second moment per walk
    RNG rng(31);
    for (int i = 0; i < walks; ++i) {
        double walk[nBins][3] = {};
        RGB w = A(woIn) * (1 - frDielectric(wo.z, eta));
        for (int bounce = 0; bounce < 200 && w.maxComponent() > 1e-7f; ++bounce) {
            Vec3 d = sampleCosineHemisphere({rng.uniform(), rng.uniform()});  // Lambertian: weight R
            w = w * R * A(d.z);
            float Fin = frDielectric(-d.z, eta);  // from inside; 1 beyond the critical angle
            if (Fin < 1) {
                float muOut = std::sqrt(1 - eta * eta * (1 - d.z * d.z));
                int b = std::min(nBins - 1, int(muOut * nBins));
                for (int ch = 0; ch < 3; ++ch) walk[b][ch] += w[ch] * (1 - Fin);
            }
            w = w * Fin * A(d.z);
        }
        for (int b = 0; b < nBins; ++b)
            for (int ch = 0; ch < 3; ++ch) {
                bins[b][ch] += walk[b][ch] / walks;
                bins2[b][ch] += walk[b][ch] * walk[b][ch] / walks;
            }
    }
    // The model's exitant energy per cos-theta bin: integral of f cos over the bin (f excludes the delta).
    RNG q(5);
    for (int b = 0; b < nBins; ++b) {
        double model[3] = {0, 0, 0};
        const int n = 100000;
        for (int i = 0; i < n; ++i) {
            float mu = (b + (i + q.uniform()) / n) / nBins, phi = 2 * kPi * q.uniform();
            Vec3 wi(std::sqrt(1 - mu * mu) * std::cos(phi), std::sqrt(1 - mu * mu) * std::sin(phi), mu);
            RGB f = c.f(wo, wi, TransportMode::Radiance);
            for (int ch = 0; ch < 3; ++ch) model[ch] += f[ch] * mu * (2 * kPi / nBins) / n;
        }
        for (int ch = 0; ch < 3; ++ch) {
            double stdError = std::sqrt(std::max(0.0, bins2[b][ch] - bins[b][ch] * bins[b][ch]) / walks);
            EXPECT_NEAR(bins[b][ch], model[ch], 4 * stdError + 1e-3 * model[ch])
                << "bin " << b << " channel " << ch;
        }
    }
    RGB total = c.baseAlbedo(wo);
    for (int ch = 0; ch < 3; ++ch) {
        double sum = 0;
        for (int b = 0; b < nBins; ++b) sum += bins[b][ch];
        EXPECT_NEAR(sum, total[ch], 0.005 * total[ch]) << "channel " << ch;
    }
}
