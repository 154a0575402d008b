// The VPLs near a point: a uniform grid over the positioned VPLs (directional ones have no position), with cells
// of the query radius, so that a query looks at the 27 cells around the point. For mrcs's local lights
// (mrcs.h): each VPL's light within `radius` of a point is computed exactly there.
#pragma once

#include <cstdint>
#include <vector>

#include "integrator/vpl.h"

namespace lc {

class NearLightGrid {
  public:
    NearLightGrid() = default;
    // Over the VPLs of `set` that have a position; radius > 0.
    NearLightGrid(const VPLSet& set, float radius);
    // Appends to *out the indices of the lights of `instant` within the radius of p (closer than it).
    void near(const Point3& p, uint16_t instant, std::vector<uint32_t>* out) const;
    bool empty() const { return lights_.empty(); }

  private:
    uint64_t key(int64_t x, int64_t y, int64_t z, uint16_t instant) const;
    const VPLSet* set_ = nullptr;
    float radius_ = 0, radius2_ = 0;
    Point3 origin_;
    std::vector<uint64_t> keys_;    // sorted cell keys, one per light
    std::vector<uint32_t> lights_;  // the lights in the order of keys_
};

}  // namespace lc
