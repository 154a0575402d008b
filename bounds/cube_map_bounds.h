// Cube maps of material bounds (Walter et al. 2006, "Multidimensional Lightcuts": the material term of a gather
// cluster; no public implementation has them). A map has 6 faces of r x r texels over the directions of world
// space; texel t holds an upper bound of f(wo, wi) |cos theta_i| over every direction wi of the texel, taken
// analytically over the texel's bounding cone (materialBound), never from point samples, which miss lobes
// narrower than a texel. A gather cluster's map is the texel-wise maximum of its points' maps; the bound over a
// set of directions is the maximum over the texels the set touches (all of them when the set is not confined).
//
// CubeMapGeometry holds the texels' cones for one resolution and works on texel arrays the caller owns
// (texelCount() floats per map), so a gather tree keeps all its maps in one buffer.
#pragma once

#include <vector>

#include "bounds/geometric_bounds.h"
#include "bounds/material_bounds.h"

namespace lc {

class CubeMapGeometry {
  public:
    // resolution: texels per face side, >= 1.
    explicit CubeMapGeometry(int resolution);
    int resolution() const { return r_; }
    int texelCount() const { return 6 * r_ * r_; }
    // The texel of face f (0..5: +x, -x, +y, -y, +z, -z), column i and row j.
    int texelIndex(int face, int i, int j) const { return (face * r_ + j) * r_ + i; }
    // A cone containing every direction of texel t (its corners' directions span it; rounded outward).
    const DirectionCone& texelCone(int t) const { return cones_[size_t(t)]; }

    // The map of one shading point: texel t = materialBound over texelCone(t) brought into the shading frame
    // (widened for the rounding of the frame change); Lambertian-only lobes in closed form (the same terms).
    void fillFromLobes(const MaterialLobes& lobes, const Vec3& woLocal, const Frame& shadingFrame,
                       float* texels) const;
    // dst = max(dst, src), texel by texel.
    void maxInto(float* dst, const float* src) const;
    // Upper bound over the directions v / |v| of the vectors v in the box (world space): the maximum over the
    // texels of every face the box meets, or over all texels when the box holds the origin.
    float boundOverVectors(const float* texels, const Bounds3& vectors) const;
    // Upper bound over the directions of a cone (world space): the maximum over the texels whose cones meet it.
    float boundOverCone(const float* texels, const DirectionCone& directions) const;
    // The maximum over all texels: the bound over every direction.
    float boundOverAll(const float* texels) const;

  private:
    int r_;
    std::vector<DirectionCone> cones_;
    std::vector<float> halfAngles_;  // of cones_, radians, rounded up
    std::vector<float> sinHalf_;     // their sines, rounded up
};

}  // namespace lc
