#include "integrator/lightcut.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "bounds/fast_bounds.h"
#include "bounds/material_bounds.h"

namespace lc {

std::optional<SettingError> validateCutThresholds(float maxError, int maxCutSize, float minError) {
    if (!(maxError > 0) || !std::isfinite(maxError))
        return SettingError{"maxerror", "\"maxerror\" must be a positive number"};
    if (maxCutSize < 1) return SettingError{"maxcutsize", "\"maxcutsize\" must be >= 1"};
    if (!(minError >= 0) || !std::isfinite(minError))
        return SettingError{"minerror", "\"minerror\" must be a finite number >= 0"};
    return std::nullopt;
}

std::optional<SettingError> LightcutSettings::validate() const {
    if (estimateLevels != 1 && estimateLevels != 2)
        return SettingError{"estimatelevels", "\"estimatelevels\" must be 1 or 2"};
    if (!(penumbraScale > 0 && penumbraScale <= 1))
        return SettingError{"penumbrascale", "\"penumbrascale\" must be in (0, 1] (1 turns it off)"};
    if (!(adaptiveShadow >= 0 && adaptiveShadow < 1))
        return SettingError{"adaptiveshadow", "\"adaptiveshadow\" must be in [0, 1) (0 turns it off)"};
    if (auto e = validateCutThresholds(maxError, maxCutSize, minError)) return e;
    if (treeSeed && *treeSeed < 0)
        return SettingError{"treeseed", "\"treeseed\" must be >= 0 (leave it out to use vplseed)"};
    if (treeSeed && representatives != RepresentativeChoice::Random)
        return SettingError{"treeseed", "\"treeseed\" only draws random representatives: add \"string "
                                        "representative\" \"random\""};
    return std::nullopt;
}

size_t LightForest::memoryBytes() const {
    size_t m = 0;
    for (const LightTree& t : trees) m += t.memoryBytes();
    return m;
}

LightForest LightForest::build(const VPLSet& vpls, TreeBuilder builder, uint64_t seed, RepresentativeChoice choice,
                               int instant) {
    auto t0 = std::chrono::steady_clock::now();
    LightForest f;
    for (int k = 0; k < kVPLKindCount; ++k)
        f.trees[size_t(k)] = LightTree::build(vpls, VPLKind(k), builder, seed, choice, instant);
    f.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return f;
}

float clusterErrorBound(const ClusterInfo& c, VPLKind kind, const ShadingPoint& sp, float minDist2) {
    const SurfaceResponse& s = *sp.surface;
    float intensity = std::max(0.f, c.intensity.luminance());
    if (intensity == 0) return 0.f;
    if (kind == VPLKind::Directional) {
        // Light arrives from -travel direction: the cone of incident directions is the negated cone.
        // Widened by ~1e-6 rad for the rounding of the frame change (bounds/README.md).
        float cosHalf = c.cone.cosHalfAngle > -1 ? c.cone.cosHalfAngle - 1e-6f : -1.f;
        DirectionCone incident{s.frame().toLocal(-c.cone.axis), cosHalf};
        return materialBound(s.lobes(), s.woLocal(), incident) * intensity;
    }
    // The float fast paths of bounds/fast_bounds.h: never below the exact double bounds, a few 1e-6 above.
    Bounds3 fromLights = vectorsToPointFast(c.box, sp.p);  // p - y
    CosineBox cosines(fromLights);
    float g;
    switch (kind) {
        case VPLKind::Omni: g = 1; break;
        case VPLKind::Oriented: g = cosineBoundConeFast(cosines, c.cone); break;
        default: {
            // Spot: emission <= 1 inside the cone of emission cones, 0 outside.
            bool reachable = c.cone.cosHalfAngle <= -1 || cosines.maxCos(c.cone.axis) >= c.cone.cosHalfAngle;
            g = reachable ? 1.f : 0.f;
        }
    }
    if (g == 0) return 0.f;
    float d2 = std::max(minSquaredLengthFast(fromLights), minDist2);
    if (!(d2 > 0)) return kInfinity;
    const MaterialLobes& lobes = s.lobes();
    float m;
    if (lobes.isDiffuseOnly()) {
        m = diffuseBoundFast(lobes.diffuseReflectance, lobes.diffuseTransmittance, s.woLocal().z, s.frame().z,
                             cosines);
    } else {
        // Glossy lobes: the exact bound over the box of directions in the shading frame (bounds/README.md: up
        // to 20x tighter at the 90th percentile than bounding the rotated box first), with float cosines.
        m = materialBoundFast(lobes, s.woLocal(), cosines, s.frame());
    }
    if (m == 0) return 0.f;  // (also where the intensity overflowed: no light of the cluster contributes)
    // 1e-5 relative covers the float rounding of the products.
    return m * g / d2 * intensity * (1 + 1e-5f);
}

}  // namespace lc
