// Virtual point lights: what every many-light integrator evaluates (Lightcuts section 3; instant radiosity,
// Keller 1997). Three kinds as in the paper plus spot lights, which keep their cone.
#pragma once

#include <cstdint>
#include <vector>

#include "base/rgb.h"
#include "base/vecmath.h"

namespace lc {

enum class VPLKind : uint8_t {
    Omni,         // point light: I / d^2
    Oriented,     // cosine emitter (area-light samples, indirect VPLs): I max(0, cos phi) / d^2
    Spot,         // spot light: I falloff(cos phi) / d^2 inside its cone
    Directional,  // distant light or environment sample: I from direction -n
};
constexpr int kVPLKindCount = 4;

struct VPL {
    Point3 p;           // position (unused for Directional)
    Vec3 n;             // Oriented: emitting normal; Spot: cone axis; Directional: direction light travels
    RGB intensity;      // per kind: intensity (Omni, Oriented, Spot) or radiance scale (Directional)
    float cosFalloffStart = 1, cosFalloffEnd = 0;  // Spot only (pbrt-v4 smoothstep falloff)
    VPLKind kind = VPLKind::Omni;
    bool indirect = false;  // left by a light path (instant radiosity) rather than sampled on an emitter
    uint16_t instant = 0;   // the time instant whose scene made it (VPLSet::instants); lights only meet its points
};

// Emission profile of a VPL toward a unit direction w leaving the light (w = normalize(x - y)).
inline float vplEmission(const VPL& v, const Vec3& w) {
    switch (v.kind) {
        case VPLKind::Omni:
        case VPLKind::Directional:
            return 1.f;
        case VPLKind::Oriented:
            return std::max(0.f, dot(v.n, w));
        case VPLKind::Spot: {
            float c = dot(v.n, w);
            if (c <= v.cosFalloffEnd) return 0.f;
            if (c >= v.cosFalloffStart) return 1.f;
            float t = (c - v.cosFalloffEnd) / (v.cosFalloffStart - v.cosFalloffEnd);
            return t * t * (3 - 2 * t);
        }
    }
    return 0.f;
}

// The VPLs of a scene, with the settings that made them (for stats and reproducibility).
// Motion blur (Multidimensional lightcuts, section 5): the shutter is cut into `instants` discrete time instants;
// each has its own VPLs, made on the scene as it stands at that time and carrying the whole scene's light, and
// lit gather points of that instant only. They lie in instant order: instant k's are
// lights[instantBegin[k], instantBegin[k + 1]). A static scene has one instant.
struct VPLSet {
    std::vector<VPL> lights;
    size_t directCount = 0, indirectCount = 0;
    float minDist2 = 0;  // clamping: the 1/d^2 of every estimate and bound uses max(d^2, minDist2)
    float sceneRadius = 1;
    int instants = 1;
    std::vector<size_t> instantBegin = {0, 0};  // instants + 1 offsets into lights
    std::vector<float> instantTimes = {0.f};    // render time of each instant (the host's CameraRay::time)
};

}  // namespace lc
