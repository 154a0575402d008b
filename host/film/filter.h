// Pixel reconstruction filters (pbrt-v4 section 8.8): box, triangle, gaussian, mitchell, with filter importance
// sampling (8.8.1): the film draws a sample's offset from the filter and weights the sample instead of splatting.
//
// Scene parameters (pbrt-v4 names and defaults):
//   all        "float xradius", "float yradius"   box 0.5, triangle 2, gaussian 1.5, mitchell 2
//   gaussian   "float sigma"                      0.5
//   mitchell   "float B", "float C"               1/3, 1/3
// "sinc" / "lanczos" are not implemented: they fall back to the default gaussian with a warning.
#pragma once

#include <memory>
#include <string>

#include "base/sampling.h"
#include "base/vecmath.h"
#include "host/core/error.h"

namespace lc {

class ParameterDictionary;

// Offset from the pixel sample position and its weight. The weight is f(p) / (pdf(p) * integral()), so its
// expectation over u is 1 for every filter and its sign is f's (negative in Mitchell's lobes).
struct FilterSample {
    Point2 p;
    float weight = 0;
};

class Filter {
  public:
    virtual ~Filter() = default;
    // Half-widths of the filter's support [-radius, radius].
    virtual Vec2 radius() const = 0;
    // The unnormalized filter value (as pbrt-v4 defines it); 0 outside the support.
    virtual float evaluate(Point2 p) const = 0;
    // Signed integral of evaluate() over the support.
    virtual float integral() const = 0;
    // u in [0,1)^2 -> an offset in [-radius, radius] with its weight.
    virtual FilterSample sample(Point2 u) const = 0;
    virtual std::string toString() const = 0;
};

class BoxFilter final : public Filter {
  public:
    explicit BoxFilter(Vec2 radius = {0.5f, 0.5f}) : radius_(radius) {}
    Vec2 radius() const override { return radius_; }
    float evaluate(Point2 p) const override;
    float integral() const override { return 4 * radius_.x * radius_.y; }
    FilterSample sample(Point2 u) const override;  // uniform, weight 1
    std::string toString() const override;

  private:
    Vec2 radius_;
};

class TriangleFilter final : public Filter {
  public:
    explicit TriangleFilter(Vec2 radius = {2, 2}) : radius_(radius) {}
    Vec2 radius() const override { return radius_; }
    float evaluate(Point2 p) const override;
    float integral() const override { return sqr(radius_.x) * sqr(radius_.y); }
    FilterSample sample(Point2 u) const override;  // exact tent sampling, weight 1
    std::string toString() const override;

  private:
    Vec2 radius_;
};

// Samples |f| tabulated on a grid over the support; the weight uses the exact f at the sampled point, so the
// estimate stays unbiased where the table is nonzero (pbrt-v4 8.8.1).
class TabulatedFilterSampler {
  public:
    TabulatedFilterSampler() = default;
    explicit TabulatedFilterSampler(const Filter& filter);
    FilterSample sample(const Filter& filter, Point2 u) const;

  private:
    Distribution2D distrib_;
    Vec2 radius_;
};

class GaussianFilter final : public Filter {
  public:
    explicit GaussianFilter(Vec2 radius = {1.5f, 1.5f}, float sigma = 0.5f);
    Vec2 radius() const override { return radius_; }
    float evaluate(Point2 p) const override;
    float integral() const override;
    FilterSample sample(Point2 u) const override { return sampler_.sample(*this, u); }
    std::string toString() const override;

  private:
    Vec2 radius_;
    float sigma_, expX_, expY_;
    TabulatedFilterSampler sampler_;
};

class MitchellFilter final : public Filter {
  public:
    explicit MitchellFilter(Vec2 radius = {2, 2}, float b = 1.f / 3.f, float c = 1.f / 3.f);
    Vec2 radius() const override { return radius_; }
    float evaluate(Point2 p) const override;
    float integral() const override { return radius_.x * radius_.y / 4; }
    FilterSample sample(Point2 u) const override { return sampler_.sample(*this, u); }
    std::string toString() const override;
    // Mitchell & Netravali (1988) cubic on [-2, 2], unit integral for every B, C.
    float mitchell1D(float x) const;

  private:
    Vec2 radius_;
    float b_, c_;
    TabulatedFilterSampler sampler_;
};

// Creates a filter from a scene's PixelFilter directive; unknown names are a SceneError at loc.
std::unique_ptr<Filter> createFilter(const std::string& name, const ParameterDictionary& params,
                                     const FileLoc& loc);

}  // namespace lc
