// NearLightGrid (near_lights.h): the lights sorted by cell key, each query an equal_range per neighbouring cell.
#include "integrator/near_lights.h"

#include <algorithm>
#include <cmath>

namespace lc {

namespace {
// Cell coordinates keep 16 bits each, the instant (< 4096) 12 more: cells 65,536 apart share a key, which costs
// candidates that the distance test then drops, never a missed or repeated light (the 27 cells around a point
// have distinct keys).
constexpr int64_t kCoordMask = (int64_t(1) << 16) - 1;
}  // namespace

uint64_t NearLightGrid::key(int64_t x, int64_t y, int64_t z, uint16_t instant) const {
    return uint64_t(instant) << 48 | uint64_t(x & kCoordMask) << 32 | uint64_t(y & kCoordMask) << 16 |
           uint64_t(z & kCoordMask);
}

NearLightGrid::NearLightGrid(const VPLSet& set, float radius)
    : set_(&set), radius_(radius), radius2_(radius * radius) {
    Bounds3 box;
    for (const VPL& v : set.lights)
        if (v.kind != VPLKind::Directional) box.expand(v.p);
    if (box.empty()) return;
    origin_ = box.pMin;
    std::vector<std::pair<uint64_t, uint32_t>> keyed;
    for (size_t i = 0; i < set.lights.size(); ++i) {
        const VPL& v = set.lights[i];
        if (v.kind == VPLKind::Directional) continue;
        Vec3 c = (v.p - origin_) / radius_;
        keyed.push_back(
            {key(int64_t(std::floor(c.x)), int64_t(std::floor(c.y)), int64_t(std::floor(c.z)), v.instant),
             uint32_t(i)});
    }
    std::sort(keyed.begin(), keyed.end());
    for (const auto& [k, i] : keyed) keys_.push_back(k), lights_.push_back(i);
}

void NearLightGrid::near(const Point3& p, uint16_t instant, std::vector<uint32_t>* out) const {
    if (lights_.empty()) return;
    Vec3 c = (p - origin_) / radius_;
    if (!(std::abs(c.x) < 1e9f && std::abs(c.y) < 1e9f && std::abs(c.z) < 1e9f)) return;
    const int64_t x = int64_t(std::floor(c.x)), y = int64_t(std::floor(c.y)), z = int64_t(std::floor(c.z));
    for (int64_t dx = -1; dx <= 1; ++dx)
        for (int64_t dy = -1; dy <= 1; ++dy)
            for (int64_t dz = -1; dz <= 1; ++dz) {
                auto [first, last] =
                    std::equal_range(keys_.begin(), keys_.end(), key(x + dx, y + dy, z + dz, instant));
                for (auto k = first; k != last; ++k) {
                    uint32_t i = lights_[size_t(k - keys_.begin())];
                    if (lengthSquared(set_->lights[i].p - p) < radius2_) out->push_back(i);
                }
            }
}

}  // namespace lc
