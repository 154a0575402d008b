#include "integrator/vpl_generator.h"

#include <unistd.h>

#include <algorithm>

#include "base/rng.h"
#include "base/sampling.h"

namespace lc {

std::optional<SettingError> VPLSettings::validate() const {
    if (vplCount < 1) return SettingError{"vpls", "\"vpls\" must be >= 1"};
    // Refuse up front what would not fit: a VPL and its share of a light tree take about 112 bytes (48 + 64).
    double needed = double(vplCount) * double(sizeof(VPL) + 64);
    double physical = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    if (physical > 0 && needed > 0.5 * physical)
        return SettingError{"vpls", "\"vpls\" " + std::to_string(vplCount) + " needs about " +
                                        std::to_string(int(needed / (1 << 20))) + " MiB, more than half of this "
                                        "machine's " + std::to_string(int(physical / (1 << 20))) + " MiB"};
    if (maxDepth < 1) return SettingError{"maxdepth", "\"maxdepth\" must be >= 1"};
    if (timeInstants < 0 || timeInstants > kMaxTimeInstants)
        return SettingError{"timeinstants", "\"timeinstants\" must be in [0, " + std::to_string(kMaxTimeInstants) +
                                                "] (0: automatic)"};
    if (timeInstants > vplCount)
        return SettingError{"timeinstants", "\"timeinstants\" " + std::to_string(timeInstants) +
                                                " leaves instants without VPLs: \"vpls\" is " +
                                                std::to_string(vplCount)};
    if (!(minDistance >= 0) || !std::isfinite(minDistance))
        return SettingError{"mindist", "\"mindist\" must be a finite number >= 0"};
    return std::nullopt;
}

int VPLSettings::instantsFor(const ManyLightHost& host) const {
    if (timeInstants > 0) return timeInstants;
    return host.sceneMoves() ? std::min(kDefaultMovingInstants, vplCount) : 1;
}

RGB vplUnshadowed(const VPL& v, const ShadingPoint& sp, float minDist2) {
    if (v.kind == VPLKind::Directional) return sp.surface->fCos(-v.n) * v.intensity;
    Vec3 toLight = v.p - sp.p;
    float d2 = lengthSquared(toLight);
    if (d2 == 0) return {};
    Vec3 wi = toLight / std::sqrt(d2);
    float e = vplEmission(v, -wi);
    if (e == 0) return {};
    return sp.surface->fCos(wi) * v.intensity * (e * clampedInverseSquare(d2, minDist2));
}

RGB vplTransmittance(const VPL& v, const ShadingPoint& sp, const ManyLightHost& host) {
    if (v.kind == VPLKind::Directional) return host.transmittanceToward(sp, -v.n);
    return host.transmittance(sp, v.p);
}

ShadowSegment vplShadowSegment(const VPL& v, const ShadingPoint& sp) {
    ShadowSegment s;
    s.sp = &sp;
    s.toward = v.kind == VPLKind::Directional;
    if (s.toward)
        s.w = -v.n;
    else
        s.q = v.p;
    return s;
}

namespace {

// VPLs at emitter points (area: oriented, cosine; infinite: directional) and the delta lights.
void addDirectVPLs(const ManyLightHost& host, size_t budget, uint64_t seed, VPLSet* out) {
    // (Emitters are static over the shutter: the instant's time does not change them.)
    std::vector<size_t> sampled;
    std::vector<float> power;
    for (size_t i = 0; i < host.emitterCount(); ++i) {
        EmitterInfo e = host.emitter(i);
        if (e.kind == EmitterKind::Area || e.kind == EmitterKind::Infinite) {
            sampled.push_back(i);
            power.push_back(std::max(0.f, e.power.average()));
            continue;
        }
        // Delta lights are exactly one VPL each.
        std::optional<EmitterPoint> ep = host.sampleEmitterPoint(i, Point2(0.5f, 0.5f));
        if (!ep || ep->radiance.isBlack()) continue;
        VPL v;
        v.intensity = ep->radiance;
        v.p = ep->p;
        if (e.kind == EmitterKind::Point) {
            v.kind = VPLKind::Omni;
        } else if (e.kind == EmitterKind::Spot) {
            v.kind = VPLKind::Spot;
            v.n = ep->n;
            v.cosFalloffStart = ep->cosFalloffStart;
            v.cosFalloffEnd = ep->cosFalloffEnd;
        } else {
            v.kind = VPLKind::Directional;
            v.n = ep->direction;
        }
        out->lights.push_back(v);
        out->directCount++;
    }
    if (sampled.empty() || budget == 0) return;
    auto addPoint = [&](size_t emitter, Point2 u, float samplesWeight) {
        std::optional<EmitterPoint> ep = host.sampleEmitterPoint(emitter, u);
        if (!ep || !(ep->pdf > 0) || ep->radiance.isBlack()) return;
        VPL v;
        v.intensity = ep->radiance / (ep->pdf * samplesWeight);
        if (host.emitter(emitter).kind == EmitterKind::Area) {
            v.kind = VPLKind::Oriented;
            v.p = ep->p;
            v.n = ep->n;
            out->lights.push_back(v);
            out->directCount++;
            if (ep->twoSided) {
                v.n = -v.n;  // two one-sided cosine emitters sum to |cos|
                out->lights.push_back(v);
                out->directCount++;
            }
        } else {
            v.kind = VPLKind::Directional;
            v.n = ep->direction;
            out->lights.push_back(v);
            out->directCount++;
        }
    };
    double total = 0;
    for (float p : power) total += p;
    if (sampled.size() * 4 <= budget && total > 0) {
        // Few emitters: each gets round(budget * share) stratified points (at least one), spread over [0,1)^2
        // with a shifted rank-1 lattice.
        for (size_t k = 0; k < sampled.size(); ++k) {
            size_t n = std::max<size_t>(1, size_t(double(budget) * power[k] / total + 0.5));
            RNG rng(hashValues(seed, sampled[k], 0x5eed));
            float shiftX = rng.uniform(), shiftY = rng.uniform();
            for (size_t j = 0; j < n; ++j)
                addPoint(sampled[k], Point2(std::fmod((float(j) + shiftX) / float(n), 1.f),
                                            std::fmod(float(j) * 0.6180339887f + shiftY, 1.f)),
                         float(n));
        }
        return;
    }
    // Many emitters (e.g. an emissive mesh of many triangles): each VPL picks its emitter in proportion to
    // power, which keeps the budget and stays unbiased (intensity / (pmf * budget)).
    Distribution1D pick(power);
    RNG rng(hashValues(seed, 0x5eed, sampled.size()));
    for (size_t j = 0; j < budget; ++j) {
        float pmf;
        size_t k = pick.sampleDiscrete(rng.uniform(), &pmf);
        if (pmf > 0) {
            // Named draws: the order of evaluation of a call's arguments is unspecified (gcc and clang differ),
            // and the VPLs must not depend on the compiler. This is the order gcc used: its images are unchanged.
            float v = rng.uniform(), u = rng.uniform();
            addPoint(sampled[k], Point2(u, v), pmf * float(budget));
        }
    }
}

// Instant radiosity: light paths from emitters chosen by power; a VPL at every non-delta hit.
void addIndirectVPLs(const ManyLightHost& host, size_t budget, int maxDepth, uint64_t seed, float time,
                     VPLSet* out) {
    if (budget == 0 || maxDepth < 2 || host.emitterCount() == 0) return;
    std::vector<float> power;
    for (size_t i = 0; i < host.emitterCount(); ++i) power.push_back(std::max(0.f, host.emitter(i).power.average()));
    Distribution1D pick(power);
    if (pick.integral() == 0) return;
    std::vector<VPL> vpls;
    GatherBuffer hit;  // the current vertex of the light path
    size_t paths = 0;
    // Enough paths to fill the budget; a cap guards against scenes where light never reaches a surface.
    const size_t maxPaths = budget * 64;
    while (vpls.size() < budget && paths < maxPaths) {
        RNG rng(hashValues(seed, paths, 0x11947));
        ++paths;
        float pmf;
        size_t e = pick.sampleDiscrete(rng.uniform(), &pmf);
        // Named draws, in a fixed order (see addDirectVPLs).
        Point2 uDir{rng.uniform(), rng.uniform()};
        Point2 uPos{rng.uniform(), rng.uniform()};
        std::optional<EmissionRay> er = host.sampleEmissionRay(e, uPos, uDir);
        if (!er || er->weight.isBlack()) continue;
        RGB beta = er->weight / pmf;
        Point3 o = er->o;
        Vec3 d = er->d;
        Normal3 originNormal = er->n;
        for (int depth = 1; depth < maxDepth; ++depth) {
            // Light paths take the first non-delta hit only; their own scattering samples every lobe.
            hit.clear();
            host.findGatherPoints(o, d, originNormal, time, hashValues(seed, paths, depth), 1, &hit);
            if (hit.points.empty()) break;
            const ShadingPoint& sp = hit.points[0].sp;
            beta *= hit.points[0].strength;
            // A diffuse-equivalent VPL: the surface's albedo toward where the light came from, spread as a
            // cosine lobe (Keller 1997). Exact for Lambertian surfaces. A vertex in a medium has no surface to
            // spread it from: its VPL would emit through the phase function, a kind VPLs do not have yet (the
            // grid-media issue), so it leaves none and the path goes on.
            RGB albedo = sp.inMedium() ? RGB(0.f) : host.albedo(sp);
            if (!albedo.isBlack()) {
                VPL v;
                v.kind = VPLKind::Oriented;
                v.indirect = true;
                v.p = sp.p;
                v.n = faceForward(sp.ng, sp.wo);
                v.intensity = beta * albedo * kInvPi;  // divided by the path count below
                if (v.intensity.isFinite()) vpls.push_back(v);
            }
            Point2 uScatter{rng.uniform(), rng.uniform()};  // named draws, in a fixed order
            float uLobe = rng.uniform();
            auto scatter = host.sampleScatter(sp, uLobe, uScatter);
            if (!scatter) break;
            beta *= scatter->second;
            // Russian roulette keeps paths short where little power remains.
            float q = std::max(0.f, 1.f - beta.maxComponent() / (er->weight / pmf).maxComponent());
            if (depth > 1 && q > 0) {
                if (rng.uniform() < q) break;
                beta /= 1 - q;
            }
            o = sp.p;
            d = scatter->first;
            originNormal = sp.ng;
        }
    }
    for (VPL& v : vpls) {
        v.intensity /= float(paths);
        out->lights.push_back(v);
    }
    out->indirectCount += vpls.size();
}

}  // namespace

VPLSet generateVPLs(const ManyLightHost& host, const VPLSettings& s) {
    VPLSet set;
    set.sceneRadius = host.sceneRadius();
    float minDist = s.minDistance * set.sceneRadius;
    set.minDist2 = minDist * minDist;
    set.instants = s.instantsFor(host);
    set.instantBegin.assign(1, 0);
    set.instantTimes.clear();
    size_t total = std::max<size_t>(1, size_t(s.vplCount) / size_t(set.instants));
    for (int k = 0; k < set.instants; ++k) {
        // Instant k at the middle of its share of the shutter (cameraSampleTime puts camera samples there too).
        float time = host.shutterTime((float(k) + 0.5f) / float(set.instants));
        // Instant 0 keeps the seed of a static scene's VPLs; the others draw their own.
        uint64_t seed = k == 0 ? uint64_t(s.seed) : hashValues(uint64_t(s.seed), uint64_t(k), 0x71e5);
        size_t first = set.lights.size();
        size_t directBudget = s.maxDepth >= 2 ? total / 2 : total;
        addDirectVPLs(host, directBudget, seed, &set);
        size_t used = set.lights.size() - first;
        addIndirectVPLs(host, total > used ? total - used : 0, s.maxDepth, seed, time, &set);
        for (size_t i = first; i < set.lights.size(); ++i) set.lights[i].instant = uint16_t(k);
        set.instantBegin.push_back(set.lights.size());
        set.instantTimes.push_back(time);
    }
    return set;
}

}  // namespace lc
