// Turns a scene's emitters into VPLs (Lightcuts section 3) and leaves indirect VPLs along light paths
// (instant radiosity). Deterministic for a seed; the same settings give the same VPLs in every integrator.
#pragma once

#include <optional>
#include <string>

#include "integrator/many_light_host.h"
#include "integrator/settings.h"
#include "integrator/vpl.h"

namespace lc {

// The parameters every VPL integrator reads (settings.h; docs/lightcuts.md has the full table).
// What one shading call of a method takes: the gather points of one camera sample, of a whole pixel, or of the
// whole image (driver.h).
enum class GatherScope { Sample, Pixel, Image };

struct VPLSettings {
    int vplCount = 10000;
    int maxDepth = 5;
    float minDistance = 0.01f;  // relative to the scene radius
    int seed = 0;
    int timeInstants = 0;  // 0: automatic (1 for a static scene, kDefaultMovingInstants when something moves)
    GatherScope gatherScope = GatherScope::Sample;
    template <class Self, class Visitor>
    static void describe(Self& s, Visitor& v) {
        v.integer("vpls", s.vplCount, "total VPL count target (direct + indirect; delta lights take one each)");
        v.integer("maxdepth", s.maxDepth, "longest path a VPL image accounts for (1: direct light only)");
        v.real("mindist", s.minDistance,
               "clamping: 1/d^2 uses max(d, mindist * scene radius)^2 in every estimate and bound");
        v.integer("vplseed", s.seed, "seed of VPL sampling");
        v.integer("timeinstants", s.timeInstants,
                  "motion blur: discrete time instants over the shutter, each with its own vpls / timeinstants "
                  "VPLs and its share of each pixel's camera samples (0: 1 for a static scene, 16 when the camera "
                  "or geometry moves)");
        v.choice("gatherscope", s.gatherScope,
                 Choices<GatherScope>{{"sample", GatherScope::Sample},
                                      {"pixel", GatherScope::Pixel},
                                      {"image", GatherScope::Image}},
                 "how the renderer hands over gather points: per camera sample, per pixel or per image (the same "
                 "image up to float rounding: per pixel and per image shade the gather points mdlc and mrcs use)");
    }
    std::optional<SettingError> validate() const;
    // The instants a scene gets: timeinstants, or for 0 the automatic choice.
    int instantsFor(const ManyLightHost& host) const;
};

// Time instants of a moving scene when "timeinstants" is left at 0 (docs/lightcuts.md: more instants blur more
// smoothly, each with fewer VPLs).
constexpr int kDefaultMovingInstants = 16;
constexpr int kMaxTimeInstants = 4096;

// Half of the budget (after one VPL per delta light) goes to points on area and environment emitters in
// proportion to their power; light paths fill the rest, each path's VPLs weighted by 1 / (number of paths).
// With several time instants each gets budget / instants of its own, at the instant's time (light paths traced
// through the scene as it stands then), and delta lights one VPL per instant.
VPLSet generateVPLs(const ManyLightHost& host, const VPLSettings& settings);

// M G I of one VPL at a shading point, without visibility (what both brute force and lightcuts estimate).
RGB vplUnshadowed(const VPL& vpl, const ShadingPoint& sp, float minDist2);
// Transmittance from a shading point to one VPL (0 or 1 without media).
RGB vplTransmittance(const VPL& vpl, const ShadingPoint& sp, const ManyLightHost& host);
// The segment whose transmittance that is, for batches (ManyLightHost::transmittances).
ShadowSegment vplShadowSegment(const VPL& vpl, const ShadingPoint& sp);

}  // namespace lc
