// Environment lights (pbrt-v4 section 12.5): a constant radiance from every direction, or an image over the
// sphere of directions in the light frame, importance-sampled by luminance.
#pragma once

#include <string>
#include <vector>

#include "base/sampling.h"
#include "host/image/image_io.h"
#include "host/lights/light.h"

namespace lc {

class UniformInfiniteLight : public Light {
  public:
    UniformInfiniteLight(const RGB& L, float scale);

    LightType type() const override { return LightType::Infinite; }
    void preprocess(const Bounds3& sceneBounds) override;
    RGB phi() const override;
    std::optional<LightLiSample> sampleLi(const LightSampleContext& ctx, Point2 u) const override;
    float pdfLi(const LightSampleContext& ctx, const Vec3& wi, const SurfaceInteraction* hit) const override;
    RGB Le(const Ray& ray) const override { return L_ * scale_; }
    std::optional<LightLeSample> sampleLe(Point2 u1, Point2 u2, float time) const override;
    std::string toString() const override;

  private:
    RGB L_;
    float scale_;
    Point3 sceneCenter_;
    float sceneRadius_ = 0;
};

enum class EnvMapping {
    EqualArea,  // square images: Clarberg's equal-area octahedral map (pbrt-v4)
    LatLong,    // 2:1 images: u = phi / 2pi, v = theta / pi, row 0 toward +z (pbrt-v3)
};

class ImageInfiniteLight : public Light {
  public:
    // `image` holds RGB in its first three channels (row 0 at the top). A square image is read as an equal-area
    // map, a 2:1 image as lat-long; other sizes, fewer than 3 channels, or non-finite pixels are a SceneError at
    // `loc` naming `name`. Negative values are clamped to zero. Directions are looked up in the light frame
    // (lightFromRender of the render-space direction).
    ImageInfiniteLight(const Transform& renderFromLight, const Image& image, float scale, const std::string& name,
                       const FileLoc& loc);

    LightType type() const override { return LightType::Infinite; }
    void preprocess(const Bounds3& sceneBounds) override;
    RGB phi() const override;
    std::optional<LightLiSample> sampleLi(const LightSampleContext& ctx, Point2 u) const override;
    float pdfLi(const LightSampleContext& ctx, const Vec3& wi, const SurfaceInteraction* hit) const override;
    RGB Le(const Ray& ray) const override;
    std::optional<LightLeSample> sampleLe(Point2 u1, Point2 u2, float time) const override;
    std::string toString() const override;

    EnvMapping mapping() const { return mapping_; }
    int width() const { return width_; }
    int height() const { return height_; }
    float scale() const { return scale_; }
    void setScale(float s) { scale_ = s; }
    // Light-frame direction of a map coordinate and back.
    Vec3 directionFromUV(Point2 uv) const;
    Point2 uvFromDirection(const Vec3& wLight) const;
    // Bilinear lookup of the map at uv (without scale), wrapping as the parametrization requires.
    RGB lookup(Point2 uv) const;
    // Unscaled map averages for the factory's normalizations: the solid-angle average radiance, and the
    // illuminance sum over the light frame's upper hemisphere of Y(L) cos(theta) d omega.
    RGB averageRadiance() const;
    float upperHemisphereIlluminance() const;

  private:
    RGB texel(int x, int y) const;
    // Solid angle density of a direction from the density over the unit square.
    float squareToSolidAnglePdf(float mapPdf, float sinTheta) const;

    Transform renderFromLight_, lightFromRender_;
    std::string name_;
    EnvMapping mapping_ = EnvMapping::EqualArea;
    int width_ = 0, height_ = 0;
    std::vector<RGB> pixels_;
    float scale_;
    Distribution2D distribution_;
    bool black_ = true;  // every pixel zero: nothing to sample
    Point3 sceneCenter_;
    float sceneRadius_ = 0;
};

}  // namespace lc
