// The bound-tightness harness: random shading configurations with light clusters (tightness_configs.cpp), the
// bounds from lc_bounds (the double-precision functions and the float fast paths the cut uses), the true maxima
// over the whole cluster by search (true_maximum.h) of the independent lobe reference (bound_test_util.h),
// violation counts and tightness quantiles per case, regular and degenerate configurations apart, checked
// against tightness_thresholds.h.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <map>

#include "bounds/geometric_bounds.h"
#include "bounds/material_bounds.h"
#include "tests/bounds/bound_test_util.h"
#include "tests/bounds/lobe_material.h"

namespace lc {
namespace bt {

enum class LightType { Omni, Oriented, Directional };
inline const char* lightTypeName(LightType t) {
    return t == LightType::Omni ? "omni" : (t == LightType::Oriented ? "oriented" : "directional");
}

// One shading point and one light cluster.
struct Config {
    bool regular = true;
    Vec3 p;
    Frame frame;
    Vec3 wo;  // shading frame, unit
    // Omni / oriented: float positions inside `box`; oriented normals (double, exactly inside `normals`).
    std::vector<Vec3> y;
    std::vector<D3> n;
    Bounds3 box;
    DirectionCone normals = DirectionCone::sphere();
    float minDist2 = 0;
    // Directional: incident directions (toward the light, shading frame, exactly inside `dirCone`).
    DirectionCone dirCone = DirectionCone::sphere();
    std::vector<D3> dirs;
};

Config makeBoxConfig(TestRng& r, LightType type, bool degenerate);
Config makeDirectionalConfig(TestRng& r, bool degenerate);

struct MaterialFamily {
    const char* name;
    std::vector<std::string> cases;
    std::function<Material(TestRng&, int caseIndex)> make;
};

// The exact terms of one light at position y (double), the functions the search maximizes over the box.
struct BoxTerms {
    const Config& c;
    LightType type;
    const Material& mat;
    D3 p, wo, axis;
    double beta;  // the normal cone's half-angle (oriented lights)

    BoxTerms(const Config& c_, LightType t, const Material& m)
        : c(c_), type(t), mat(m), p(c_.p), wo(normd(D3(c_.wo))), axis(normd(D3(c_.normals.axis))),
          beta(std::acos(std::clamp(double(c_.normals.cosHalfAngle), -1.0, 1.0))) {}

    // G = max(0, cos phi) / max(d^2, minDist2), the cosine at the best normal of the cone (oriented), or
    // 1 / max(d^2, minDist2) (omni).
    double g(D3 y) const {
        D3 v = p - y;
        double d2 = dotd(v, v), md2 = c.minDist2;
        double inv = std::max(d2, md2) > 0 ? 1 / std::max(d2, md2) : kInfinity;
        if (type == LightType::Omni || d2 == 0) return inv;  // d = 0: any direction, the cone's best
        double theta = std::acos(std::clamp(dotd(v, axis) / std::sqrt(d2), -1.0, 1.0));
        double gap = theta - beta;
        if (gap >= kPiD / 2) return 0;
        return (gap <= 0 ? 1 : std::cos(gap)) * inv;
    }
    double m(D3 y) const {
        D3 v = y - p;
        if (dotd(v, v) == 0) return 0;
        return refFCos(mat.ref, wo, normd(toLocalD(c.frame, v)));
    }
    double mg(D3 y) const {
        double a = m(y);
        if (a == 0) return 0;
        double b = g(y);
        return b == 0 ? 0 : a * b;
    }
};

// The true maxima of G, M |cos| and their product over the whole box (true_maximum.h), searched from the
// cluster's lights, the box's centre and corners, the point nearest p and the box's points along the lobes'
// peak directions from p.
struct BoxTruth {
    double g, m, mg;
};
BoxTruth boxTruth(LightType type, const Config& c, const Material& mat, int* evaluations);

// Configurations per case (light type x material family x case): 10^5, or LC_TIGHTNESS_CONFIGS.
long tightnessConfigsPerCase();

// Runs configsPerCase configurations of each case of the family (one in five degenerate) for one light type,
// asserts zero violations, enough nonzero truths, and the tightness thresholds (both classes), and prints the
// tightness table. With LC_TIGHTNESS_REFERENCE=<file> it runs other seeds instead and appends the quantile
// tables to <file> (scripts/tightness_reference.sh turns them into tightness_thresholds.inc).
void runFamily(LightType type, const MaterialFamily& family, long configsPerCase, uint64_t seed);

// Asserts at least `minimum` ratios and the tightness thresholds (tightness_thresholds.h) of their median and 90th
// percentile under `key`; with LC_TIGHTNESS_REFERENCE=<file>, appends their quantiles to <file> instead.
void checkTightness(const std::string& key, Ratios& ratios, long minimum);

// The truth of one directional configuration's material term: the maximum of f |cos| over the whole cone.
double directionalTruth(const Config& c, const Material& mat, int* evaluations);

}  // namespace bt
}  // namespace lc
