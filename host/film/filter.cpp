#include "host/film/filter.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "host/parser/params.h"

namespace lc {

namespace {

// Inverse CDF of the tent (r - |x|) / r^2 on [-r, r], split at 0 so each half inverts a quadratic.
float sampleTent(float u, float r) {
    if (u < 0.5f) return -r + r * std::sqrt(2 * u);
    return r - r * std::sqrt(2 * (1 - u));
}

float gaussian1D(float x, float sigma) {
    return std::exp(-x * x / (2 * sigma * sigma)) / (std::sqrt(2 * kPi) * sigma);
}

std::string radiusText(Vec2 r) {
    std::ostringstream s;
    s << "radius=(" << r.x << ", " << r.y << ")";
    return s.str();
}

}  // namespace

float BoxFilter::evaluate(Point2 p) const {
    return (std::abs(p.x) <= radius_.x && std::abs(p.y) <= radius_.y) ? 1.f : 0.f;
}

FilterSample BoxFilter::sample(Point2 u) const {
    return {{lerpf(u.x, -radius_.x, radius_.x), lerpf(u.y, -radius_.y, radius_.y)}, 1.f};
}

std::string BoxFilter::toString() const { return "box " + radiusText(radius_); }

float TriangleFilter::evaluate(Point2 p) const {
    return std::max(0.f, radius_.x - std::abs(p.x)) * std::max(0.f, radius_.y - std::abs(p.y));
}

FilterSample TriangleFilter::sample(Point2 u) const {
    // The tent is separable and sampled exactly, so f / (pdf * integral) is 1 everywhere.
    return {{sampleTent(u.x, radius_.x), sampleTent(u.y, radius_.y)}, 1.f};
}

std::string TriangleFilter::toString() const { return "triangle " + radiusText(radius_); }

TabulatedFilterSampler::TabulatedFilterSampler(const Filter& filter) : radius_(filter.radius()) {
    // About 32 cells per unit of width, as pbrt-v4 uses; the cap bounds memory for huge radii.
    // Clamped in float: a huge radius must not overflow the int conversion.
    int nx = int(std::clamp(std::ceil(64 * radius_.x), 16.f, 1024.f));
    int ny = int(std::clamp(std::ceil(64 * radius_.y), 16.f, 1024.f));
    float dx = 2 * radius_.x / float(nx), dy = 2 * radius_.y / float(ny);
    std::vector<float> values(size_t(nx) * size_t(ny));
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
            // The largest |f| over the cell's center and corners: a cell that f touches gets a nonzero density
            // even when a zero crossing passes through its center, keeping f/pdf finite and unbiased.
            float x0 = -radius_.x + float(x) * dx, y0 = -radius_.y + float(y) * dy;
            float v = std::abs(filter.evaluate({x0 + dx / 2, y0 + dy / 2}));
            for (int c = 0; c < 4; ++c)
                v = std::max(v, std::abs(filter.evaluate({x0 + float(c & 1) * dx, y0 + float(c >> 1) * dy})));
            values[size_t(y) * size_t(nx) + size_t(x)] = v;
        }
    distrib_ = Distribution2D(values, nx, ny);
}

FilterSample TabulatedFilterSampler::sample(const Filter& filter, Point2 u) const {
    float pdf = 0;
    Point2 s = distrib_.sample(u, &pdf);
    Point2 p(lerpf(s.x, -radius_.x, radius_.x), lerpf(s.y, -radius_.y, radius_.y));
    // Density with respect to area in filter space: the unit square maps onto a 2rx x 2ry rectangle.
    float pdfArea = pdf / (4 * radius_.x * radius_.y);
    float integral = filter.integral();
    if (!(pdfArea > 0) || integral == 0) return {p, 0.f};
    return {p, filter.evaluate(p) / (pdfArea * integral)};
}

GaussianFilter::GaussianFilter(Vec2 radius, float sigma)
    : radius_(radius), sigma_(sigma), expX_(gaussian1D(radius.x, sigma)), expY_(gaussian1D(radius.y, sigma)) {
    sampler_ = TabulatedFilterSampler(*this);
}

float GaussianFilter::evaluate(Point2 p) const {
    // pbrt-v4's Gaussian: shifted down by its value at the radius so it reaches zero at the support's edge.
    if (std::abs(p.x) > radius_.x || std::abs(p.y) > radius_.y) return 0.f;
    return std::max(0.f, gaussian1D(p.x, sigma_) - expX_) * std::max(0.f, gaussian1D(p.y, sigma_) - expY_);
}

float GaussianFilter::integral() const {
    // Per axis: the normalized Gaussian over [-r, r] is erf(r / (sigma sqrt 2)); minus the shift over 2r.
    auto axis = [&](float r, float e) { return std::erf(r / (sigma_ * std::sqrt(2.f))) - 2 * r * e; };
    return axis(radius_.x, expX_) * axis(radius_.y, expY_);
}

std::string GaussianFilter::toString() const {
    std::ostringstream s;
    s << "gaussian " << radiusText(radius_) << " sigma=" << sigma_;
    return s.str();
}

MitchellFilter::MitchellFilter(Vec2 radius, float b, float c) : radius_(radius), b_(b), c_(c) {
    sampler_ = TabulatedFilterSampler(*this);
}

float MitchellFilter::mitchell1D(float x) const {
    // Mitchell & Netravali 1988, eq. 8: piecewise cubic in |x| on [0, 1) and [1, 2).
    x = std::abs(x);
    float b = b_, c = c_;
    if (x < 1)
        return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) / 6;
    if (x < 2)
        return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) /
               6;
    return 0.f;
}

float MitchellFilter::evaluate(Point2 p) const {
    // The [-2, 2] cubic stretched over [-radius, radius] (pbrt-v4).
    return mitchell1D(2 * p.x / radius_.x) * mitchell1D(2 * p.y / radius_.y);
}

std::string MitchellFilter::toString() const {
    std::ostringstream s;
    s << "mitchell " << radiusText(radius_) << " B=" << b_ << " C=" << c_;
    return s.str();
}

namespace {

Vec2 readRadius(const ParameterDictionary& params, float def) {
    Vec2 r(params.getOneFloat("xradius", def), params.getOneFloat("yradius", def));
    const char* names[2] = {"xradius", "yradius"};
    for (int i = 0; i < 2; ++i)
        if (!(r[i] > 0) || !std::isfinite(r[i]))
            errorAt(params.locationOf(names[i]), std::string("filter \"") + names[i] + "\" must be positive");
    return r;
}

}  // namespace

std::unique_ptr<Filter> createFilter(const std::string& name, const ParameterDictionary& params,
                                     const FileLoc& loc) {
    if (name == "box") return std::make_unique<BoxFilter>(readRadius(params, 0.5f));
    if (name == "triangle") return std::make_unique<TriangleFilter>(readRadius(params, 2.f));
    if (name == "gaussian") {
        Vec2 r = readRadius(params, 1.5f);
        float sigma = params.getOneFloat("sigma", 0.5f);
        if (!(sigma > 0) || !std::isfinite(sigma))
            errorAt(params.locationOf("sigma"), "gaussian filter \"sigma\" must be positive");
        return std::make_unique<GaussianFilter>(r, sigma);
    }
    if (name == "mitchell") {
        Vec2 r = readRadius(params, 2.f);
        float b = params.getOneFloat("B", 1.f / 3.f), c = params.getOneFloat("C", 1.f / 3.f);
        if (!std::isfinite(b) || !std::isfinite(c))
            errorAt(params.locationOf(std::isfinite(b) ? "C" : "B"),
                    "mitchell filter \"B\" and \"C\" must be finite");
        return std::make_unique<MitchellFilter>(r, b, c);
    }
    if (name == "sinc" || name == "lanczos") {
        // Its parameters are accepted so the scene still loads, but they do not carry over to the substitute.
        for (const char* p : {"xradius", "yradius", "tau"}) params.markUsed(p);
        warnOnce(loc, "pixel filter \"" + name + "\" is not supported; using the default gaussian filter");
        return std::make_unique<GaussianFilter>();
    }
    errorAt(loc, "unknown pixel filter \"" + name + "\" (supported: box, triangle, gaussian, mitchell)");
}

}  // namespace lc
