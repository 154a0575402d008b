// Linear RGB in the scene's color space: the host renders in RGB (see docs/support.md).
#pragma once

#include <algorithm>
#include <cmath>

namespace lc {

struct RGB {
    float r = 0, g = 0, b = 0;
    constexpr RGB() = default;
    constexpr RGB(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit RGB(float v) : r(v), g(v), b(v) {}
    float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    RGB& operator+=(const RGB& o) { r += o.r; g += o.g; b += o.b; return *this; }
    RGB& operator-=(const RGB& o) { r -= o.r; g -= o.g; b -= o.b; return *this; }
    RGB& operator*=(const RGB& o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
    RGB& operator*=(float s) { r *= s; g *= s; b *= s; return *this; }
    RGB& operator/=(float s) { return *this *= 1.f / s; }
    bool operator==(const RGB& o) const { return r == o.r && g == o.g && b == o.b; }
    bool operator!=(const RGB& o) const { return !(*this == o); }
    bool isBlack() const { return r == 0 && g == 0 && b == 0; }
    float maxComponent() const { return std::max(r, std::max(g, b)); }
    float minComponent() const { return std::min(r, std::min(g, b)); }
    float average() const { return (r + g + b) * (1.f / 3.f); }
    // Rec. 709 / sRGB luminance weights.
    float luminance() const { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }
    bool isFinite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
};

inline RGB operator+(RGB a, const RGB& b) { return a += b; }
inline RGB operator-(RGB a, const RGB& b) { return a -= b; }
inline RGB operator*(RGB a, const RGB& b) { return a *= b; }
inline RGB operator*(RGB a, float s) { return a *= s; }
inline RGB operator*(float s, RGB a) { return a *= s; }
inline RGB operator/(RGB a, float s) { return a /= s; }
inline RGB operator/(const RGB& a, const RGB& b) {
    return {b.r != 0 ? a.r / b.r : 0.f, b.g != 0 ? a.g / b.g : 0.f, b.b != 0 ? a.b / b.b : 0.f};
}
inline RGB rgbSqrt(const RGB& a) { return {std::sqrt(a.r), std::sqrt(a.g), std::sqrt(a.b)}; }
inline RGB rgbExp(const RGB& a) { return {std::exp(a.r), std::exp(a.g), std::exp(a.b)}; }
inline RGB rgbClamp(const RGB& a, float lo, float hi) {
    return {std::clamp(a.r, lo, hi), std::clamp(a.g, lo, hi), std::clamp(a.b, lo, hi)};
}

}  // namespace lc
