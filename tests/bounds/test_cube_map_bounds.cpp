// Cube maps of material bounds (bounds/cube_map_bounds.h): every texel's cone holds the texel's directions, the
// lookups over a box or a cone of directions take every texel a direction of the set falls in (and not far more),
// and every filled texel bounds its lobes' f |cos| over its whole cone, held against the searched maximum of
// tests/bounds/true_maximum.h (not against samples). The Lambertian closed form agrees with materialBound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "base/rng.h"
#include "bounds/cube_map_bounds.h"
#include "tests/bounds/lobe_material.h"
#include "tests/bounds/true_maximum.h"

using namespace lc;

namespace {

// The texel a direction falls in, computed independently of CubeMapGeometry: the face of the largest
// coordinate, then the coordinates divided by it.
int referenceTexel(const CubeMapGeometry& cube, Vec3 d) {
    float c[3] = {d.x, d.y, d.z};
    int m = 0;
    for (int k = 1; k < 3; ++k)
        if (std::abs(c[k]) > std::abs(c[m])) m = k;
    int face = 2 * m + (c[m] < 0 ? 1 : 0);
    float u = c[(m + 1) % 3] / std::abs(c[m]), v = c[(m + 2) % 3] / std::abs(c[m]);
    int r = cube.resolution();
    int i = std::clamp(int(std::floor((u + 1) * 0.5f * r)), 0, r - 1);
    int j = std::clamp(int(std::floor((v + 1) * 0.5f * r)), 0, r - 1);
    return cube.texelIndex(face, i, j);
}

Vec3 randomDirection(RNG& rng) {
    float z = 1 - 2 * rng.uniform(), phi = 2 * kPi * rng.uniform(), s = std::sqrt(std::max(0.f, 1 - z * z));
    return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// A box of vectors of one of several shapes: far and small, near and large, thin along an axis, straddling an
// axis plane, holding the origin.
Bounds3 randomBox(RNG& rng, int shape) {
    Vec3 centre = randomDirection(rng) * (shape == 0 ? 10.f : 1.f + 2 * rng.uniform());
    Vec3 half(rng.uniform(), rng.uniform(), rng.uniform());
    switch (shape) {
        case 0: half = half * 0.05f; break;
        case 1: half = half * 0.8f; break;
        case 2: half = Vec3(half.x * 0.5f, 0.f, half.z * 0.5f); break;
        case 3: centre.x = 0; half = half * 0.3f; break;
        default: centre = Vec3(0.f); half = half + Vec3(0.01f);
    }
    return Bounds3(Point3(centre - half), Point3(centre + half));
}

}  // namespace

TEST(CubeMap, TexelConesHoldTheirTexelsDirections) {
    RNG rng(5);
    for (int r : {1, 2, 3, 4, 8}) {
        CubeMapGeometry cube(r);
        EXPECT_EQ(cube.texelCount(), 6 * r * r);
        int outside = 0;
        for (int n = 0; n < 20000; ++n) {
            Vec3 d = randomDirection(rng);
            const DirectionCone& c = cube.texelCone(referenceTexel(cube, d));
            if (dot(d, c.axis) < c.cosHalfAngle) ++outside;
        }
        EXPECT_EQ(outside, 0) << "resolution " << r;
        // The cones are tight: no wider than the widest texel's, a face's centre texel with its corners at
        // atan(sqrt(2) / r) from its axis (the centre one for odd r; for even r the 4 around the centre are
        // narrower).
        for (int t = 0; t < cube.texelCount(); ++t)
            EXPECT_GT(cube.texelCone(t).cosHalfAngle, std::cos(std::atan(1.4143f / r)) - 1e-5f);
    }
}

// The lookups take at least every texel a direction of the set falls in: with random texel values, never below
// the largest value of the texels 400 directions of the set land in; and a set inside one texel far from the
// others reads none of the others.
TEST(CubeMap, LookupsCoverEveryDirectionOfTheSet) {
    RNG rng(11);
    for (int r : {1, 2, 4, 8}) {
        CubeMapGeometry cube(r);
        std::vector<float> texels(size_t(cube.texelCount()));
        int below = 0, checked = 0;
        for (int n = 0; n < 1500; ++n) {
            for (float& t : texels) t = rng.uniform();
            Bounds3 box = randomBox(rng, n % 5);
            float boxBound = cube.boundOverVectors(texels.data(), box);
            Vec3 axis = randomDirection(rng);
            DirectionCone cone{axis, std::cos(0.6f * rng.uniform() * rng.uniform() * kPi)};
            float coneBound = cube.boundOverCone(texels.data(), cone);
            float boxTruth = 0, coneTruth = 0;
            for (int s = 0; s < 400; ++s) {
                Vec3 v(box.pMin.x + rng.uniform() * (box.pMax.x - box.pMin.x),
                       box.pMin.y + rng.uniform() * (box.pMax.y - box.pMin.y),
                       box.pMin.z + rng.uniform() * (box.pMax.z - box.pMin.z));
                if (length(v) > 0) boxTruth = std::max(boxTruth, texels[size_t(referenceTexel(cube, v))]);
                Vec3 w = randomDirection(rng);
                if (dot(w, axis) >= cone.cosHalfAngle)
                    coneTruth = std::max(coneTruth, texels[size_t(referenceTexel(cube, w))]);
            }
            // Corners and the axis itself, where samples rarely land.
            for (int k = 0; k < 8; ++k) {
                Vec3 v(box.corner(k));
                if (length(v) > 0) boxTruth = std::max(boxTruth, texels[size_t(referenceTexel(cube, v))]);
            }
            coneTruth = std::max(coneTruth, texels[size_t(referenceTexel(cube, axis))]);
            below += boxBound < boxTruth;
            below += coneBound < coneTruth;
            checked += 2;
        }
        EXPECT_EQ(below, 0) << "resolution " << r << ", " << checked << " lookups";
    }
    // Tightness: a small far box around a texel's axis reads that texel alone; a narrow cone there reads it and
    // at most its 8 neighbours (the texels' bounding cones overlap a little).
    CubeMapGeometry cube(4);
    std::vector<float> texels(size_t(cube.texelCount()), 0.f);
    for (int t = 0; t < cube.texelCount(); ++t) {
        Vec3 a = cube.texelCone(t).axis * 20.f;
        Bounds3 box(Point3(a - Vec3(0.01f)), Point3(a + Vec3(0.01f)));
        DirectionCone narrow{cube.texelCone(t).axis, 0.99999f};
        int boxReads = 0, coneReads = 0;
        for (int u = 0; u < cube.texelCount(); ++u) {
            std::fill(texels.begin(), texels.end(), 0.f);
            texels[size_t(u)] = 1.f;
            bool boxRead = cube.boundOverVectors(texels.data(), box) > 0;
            bool coneRead = cube.boundOverCone(texels.data(), narrow) > 0;
            if (u == t) {
                EXPECT_TRUE(boxRead && coneRead) << "texel " << t;
            }
            boxReads += boxRead, coneReads += coneRead;
        }
        EXPECT_EQ(boxReads, 1) << "texel " << t;
        EXPECT_LE(coneReads, 9) << "texel " << t;
    }
    // A box that holds the origin reads every texel; an empty box none.
    texels.assign(texels.size(), 0.f);
    texels[7] = 3.f;
    EXPECT_EQ(cube.boundOverVectors(texels.data(), Bounds3(Point3(-1, -1, -1), Point3(1, 1, 1))), 3.f);
    EXPECT_EQ(cube.boundOverVectors(texels.data(), Bounds3()), 0.f);
}

// Every texel of a filled map bounds f |cos| over the texel's whole cone, for Lambertian, rough and near-mirror
// GGX, anisotropic, transmitting, coated and medium-like (otherMax) lobes, grazing and straight views, at
// resolutions 1-8: against the searched maximum over the cone (true_maximum.h), 0 violations.
TEST(CubeMap, FilledTexelsBoundTheirLobesOverTheirCones) {
    RNG rng(23);
    int violations = 0, texelsChecked = 0, evaluations = 0;
    std::vector<double> ratios[6];  // texel / searched maximum, per lobe family
    bt::SearchBudget budget;
    budget.starts = 2;
    for (int config = 0; config < 48; ++config) {
        bt::Material m;
        switch (config % 6) {
            case 0: m.setDiffuse(0.8, config % 12 == 0 ? 0.3 : 0); break;
            case 1: m.addGGX(0.3, 0.3, 1, false, 1); break;
            case 2: m.addGGX(2e-3, 2e-3, 1, false, 1); break;
            case 3: m.addGGX(0.05, 0.4, 0.8, false, 1); m.setDiffuse(0.2, 0); break;
            case 4: m.addGGX(0.2, 0.2, 0.9, false, 1); m.addGGX(0.2, 0.2, 0.4, true, 1.5); break;
            default: m.addCoatedGGX(0.05, 0.05, 0.4, 1.5); m.addGGX(0.1, 0.1, 1, false, 1);
        }
        Vec3 n = randomDirection(rng);
        Frame frame = Frame::fromZ(n);
        float cosO = config % 4 == 0 ? 0.02f : 0.2f + 0.8f * rng.uniform();
        float phi = 2 * kPi * rng.uniform();
        Vec3 woLocal(std::sqrt(1 - cosO * cosO) * std::cos(phi), std::sqrt(1 - cosO * cosO) * std::sin(phi),
                     config % 5 == 0 ? -cosO : cosO);
        CubeMapGeometry cube(1 << (config % 4));
        std::vector<float> texels(size_t(cube.texelCount()));
        cube.fillFromLobes(m.lobes, woLocal, frame, texels.data());
        bt::D3 wo = bt::normd(bt::D3(woLocal));
        auto f = [&](bt::D3 wWorld) { return bt::refFCos(m.ref, wo, bt::normd(bt::toLocalD(frame, wWorld))); };
        std::vector<bt::D3> peaks;
        for (const bt::D3& p : bt::lobePeaks(m.ref, wo))
            peaks.push_back(bt::D3(frame.fromLocal(Vec3(float(p.x), float(p.y), float(p.z)))));
        for (int t = 0; t < cube.texelCount(); ++t) {
            const DirectionCone& c = cube.texelCone(t);
            std::vector<bt::D3> seeds = peaks;
            seeds.push_back(bt::D3(c.axis));
            double truth = bt::maximizeOverCone(f, bt::D3(c.axis), c.cosHalfAngle, seeds, budget, &evaluations);
            ++texelsChecked;
            if (truth > 1e-6) ratios[config % 6].push_back(double(texels[size_t(t)]) / truth);
            if (!(truth <= double(texels[size_t(t)]) * (1 + 1e-5) + 1e-9) && ++violations <= 5)
                ADD_FAILURE() << "config " << config << " texel " << t << ": max " << truth << " > "
                              << texels[size_t(t)];
        }
    }
    EXPECT_EQ(violations, 0);
    EXPECT_GT(texelsChecked, 2000);
    // Tightness, texel over the searched maximum of its cone, per family (Lambertian, rough GGX, near-mirror,
    // anisotropic + diffuse, rough glass, coated): the limits are the measured medians and 90th percentiles
    // (1 / 1 / 1.04 / 1.29 / 1.26 / 2.5 / 1.03 / 1.89 / 1.16 / 2.65 / 1.17 / 1.77) with a quarter of slack, so a
    // looser fill fails (tests/mutations/M8).
    const double medianLimit[6] = {1.001, 1.3, 1.6, 1.3, 1.45, 1.45};
    const double p90Limit[6] = {1.001, 1.6, 3.1, 2.4, 3.3, 2.2};
    for (int f = 0; f < 6; ++f) {
        std::sort(ratios[f].begin(), ratios[f].end());
        ASSERT_GT(ratios[f].size(), 100u) << "family " << f;
        double median = ratios[f][ratios[f].size() / 2], p90 = ratios[f][ratios[f].size() * 9 / 10];
        printf("TIGHTNESS cube texel / max family %d: median %.3g p90 %.3g (%zu)\n", f, median, p90,
               ratios[f].size());
        EXPECT_LE(median, medianLimit[f]) << "family " << f;
        EXPECT_LE(p90, p90Limit[f]) << "family " << f;
    }
}

// The Lambertian closed form of fillFromLobes is materialBound's own diffuse terms: never below the generic bound
// over the same (widened) cone, and above it by at most the closed form's rounding slack.
TEST(CubeMap, LambertianClosedFormAgreesWithMaterialBound) {
    RNG rng(3);
    CubeMapGeometry cube(4);
    std::vector<float> texels(size_t(cube.texelCount()));
    for (int config = 0; config < 300; ++config) {
        MaterialLobes lobes;
        lobes.diffuseReflectance = rng.uniform();
        lobes.diffuseTransmittance = config % 3 == 0 ? rng.uniform() : 0.f;
        lobes.otherMax = config % 7 == 0 ? 0.1f : 0.f;
        Frame frame = Frame::fromZ(randomDirection(rng));
        Vec3 wo = randomDirection(rng);
        cube.fillFromLobes(lobes, wo, frame, texels.data());
        for (int t = 0; t < cube.texelCount(); ++t) {
            const DirectionCone& c = cube.texelCone(t);
            float generic = materialBound(lobes, wo, DirectionCone{frame.toLocal(c.axis), c.cosHalfAngle - 2e-6f});
            EXPECT_GE(texels[size_t(t)], generic * (1 - 1e-6f)) << config << " " << t;
            EXPECT_LE(texels[size_t(t)], generic * (1 + 1e-4f) + 1e-5f) << config << " " << t;
        }
    }
}
