// Diffuse area light (pbrt-v4 section 12.3): constant radiance scale * L leaving one primitive of a shape, from
// the side its normal points to (or both sides when two-sided), and nothing from the holes of the shape's alpha
// mask (alphaMasked keyed by a hash of the point, as pbrt-v4 does).
#pragma once

#include <memory>

#include "host/lights/light.h"
#include "host/shapes/shape.h"

namespace lc {

class DiffuseAreaLight : public Light {
  public:
    DiffuseAreaLight(std::shared_ptr<const Shape> shape, size_t primitive, const RGB& L, float scale,
                     bool twoSided, std::shared_ptr<const FloatTexture> alpha = nullptr);

    LightType type() const override { return LightType::Area; }
    RGB phi() const override;
    std::optional<LightLiSample> sampleLi(const LightSampleContext& ctx, Point2 u) const override;
    // Solid-angle density of sampleLi for the direction that hits this primitive at `hit` (0 without a hit).
    float pdfLi(const LightSampleContext& ctx, const Vec3& wi, const SurfaceInteraction* hit) const override;
    RGB L(const Point3& p, const Normal3& n, Point2 uv, const Vec3& w) const override;
    std::optional<LightLeSample> sampleLe(Point2 u1, Point2 u2, float time) const override;
    std::string toString() const override;

    const Shape& shape() const { return *shape_; }
    size_t primitive() const { return prim_; }
    float area() const { return area_; }
    bool twoSided() const { return twoSided_; }
    bool hasAlpha() const { return alpha_ != nullptr; }
    RGB radiance() const { return L_ * scale_; }

  private:
    RGB emitted(const Point3& p, const Normal3& n, Point2 uv, const Vec3& w) const;  // L(), inline here
    bool inHole(const Point3& p, const Normal3& n, Point2 uv) const;  // in a hole of alpha_ (not null)
    std::shared_ptr<const Shape> shape_;
    size_t prim_;
    float area_;
    RGB L_;
    float scale_;
    bool twoSided_;
    std::shared_ptr<const FloatTexture> alpha_;
};

}  // namespace lc
