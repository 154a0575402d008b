#include "base/sampling.h"

#include <algorithm>
#include <cstddef>

namespace lc {

Distribution1D::Distribution1D(const std::vector<float>& weights) : func_(weights), cdf_(weights.size() + 1) {
    size_t n = func_.size();
    cdf_[0] = 0;
    for (size_t i = 0; i < n; ++i) {
        func_[i] = std::isfinite(func_[i]) ? std::max(0.f, func_[i]) : 0.f;
        cdf_[i + 1] = cdf_[i] + func_[i] / float(n);
    }
    funcInt_ = cdf_[n];
    if (funcInt_ == 0) {
        for (size_t i = 1; i < n + 1; ++i) cdf_[i] = float(i) / float(n);
    } else {
        for (size_t i = 1; i < n + 1; ++i) cdf_[i] /= funcInt_;
    }
}

static size_t findInterval(const std::vector<float>& cdf, float u) {
    // Largest index i with cdf[i] <= u, clamped to [0, n-1].
    auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    size_t i = size_t(std::max<std::ptrdiff_t>(0, (it - cdf.begin()) - 1));
    return std::min(i, cdf.size() - 2);
}

size_t Distribution1D::sampleDiscrete(float u, float* pmfOut, float* uRemapped) const {
    size_t i = findInterval(cdf_, u);
    // Skip zero-weight buckets that a u exactly on a boundary can land in.
    while (funcInt_ > 0 && func_[i] == 0 && i + 1 < func_.size()) ++i;
    if (pmfOut) *pmfOut = funcInt_ > 0 ? func_[i] / (funcInt_ * float(size())) : 1.f / float(size());
    if (uRemapped) {
        float w = cdf_[i + 1] - cdf_[i];
        *uRemapped = w > 0 ? std::min((u - cdf_[i]) / w, 0x1.fffffep-1f) : 0.f;
    }
    return i;
}

float Distribution1D::sampleContinuous(float u, float* pdf, size_t* offset) const {
    size_t i = findInterval(cdf_, u);
    if (offset) *offset = i;
    float du = u - cdf_[i];
    float w = cdf_[i + 1] - cdf_[i];
    if (w > 0) du /= w;
    if (pdf) *pdf = funcInt_ > 0 ? func_[i] / funcInt_ : 1.f;
    return std::min((float(i) + du) / float(size()), 0x1.fffffep-1f);
}

Distribution2D::Distribution2D(const std::vector<float>& values, int width, int height)
    : width_(width), height_(height) {
    conditional_.reserve(size_t(height));
    std::vector<float> marginal(static_cast<size_t>(height));
    for (int y = 0; y < height; ++y) {
        std::vector<float> row(values.begin() + std::ptrdiff_t(y) * width, values.begin() + std::ptrdiff_t(y + 1) * width);
        conditional_.emplace_back(row);
        marginal[size_t(y)] = conditional_.back().integral();
    }
    marginal_ = Distribution1D(marginal);
}

Point2 Distribution2D::sample(Point2 u, float* pdf) const {
    float pdfs[2];
    size_t v;
    float d1 = marginal_.sampleContinuous(u.y, &pdfs[1], &v);
    float d0 = conditional_[v].sampleContinuous(u.x, &pdfs[0]);
    *pdf = pdfs[0] * pdfs[1];
    return {d0, d1};
}

float Distribution2D::pdf(Point2 p) const {
    int iu = std::clamp(int(p.x * float(width_)), 0, width_ - 1);
    int iv = std::clamp(int(p.y * float(height_)), 0, height_ - 1);
    if (marginal_.integral() == 0) return 0.f;
    return conditional_[size_t(iv)].func(size_t(iu)) / marginal_.integral();
}

}  // namespace lc
