// Scalar density grids for the grid media to come (pbrt-v4's "nanovdb" medium): read from a NanoVDB file
// (.nvdb, what pbrt-v4 reads) or an OpenVDB file (.vdb, converted to NanoVDB on load), then sampled trilinearly
// from the NanoVDB grid, whose flat layout is what a per-sample lookup wants. The OpenVDB and NanoVDB headers stay
// in density_grid.cpp.
#pragma once

#include <memory>
#include <string>

#include "base/vecmath.h"
#include "host/core/error.h"

namespace lc {

class DensityGrid {
  public:
    // Reads the float grid `gridName` of `filename` ("": the file's only grid, or its "density" grid). Errors
    // (missing or unreadable file, no such grid, a grid that is not float, negative or non-finite values) are
    // thrown at loc and name the file and the grid.
    static DensityGrid load(const std::string& filename, const std::string& gridName, const FileLoc& loc);
    DensityGrid(DensityGrid&&) noexcept;
    DensityGrid& operator=(DensityGrid&&) noexcept;
    ~DensityGrid();

    const std::string& name() const;
    // Trilinear interpolation at a point of the grid's world space (voxel centres at integer index coordinates;
    // the grid's background value, normally 0, outside worldBounds()).
    float density(const Point3& pWorld) const;
    // The world-space bounds of where density() can differ from the background (the active voxels grown by the
    // interpolation's reach; empty for a grid without active voxels), and the largest value, background included
    // (a majorant for tracking).
    Bounds3 worldBounds() const;
    float maxDensity() const;
    size_t activeVoxels() const;

  private:
    struct Impl;
    explicit DensityGrid(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace lc
