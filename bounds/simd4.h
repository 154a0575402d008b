// Four floats at once, for the branch-free parts of the fast bounds (bounds/fast_bounds.h). SSE2 (every x86-64
// CPU) when available, plain loops otherwise. Every operation is the correctly rounded IEEE one on each lane, so
// a lane computes bit for bit what the same scalar expression would.
#pragma once

#include <cmath>

#if defined(__SSE2__) && !defined(LC_SIMD_PORTABLE)
#include <emmintrin.h>
#endif

namespace lc {

#if defined(__SSE2__) && !defined(LC_SIMD_PORTABLE)

struct F4 {
    __m128 v;
    F4() = default;
    explicit F4(__m128 x) : v(x) {}
    explicit F4(float s) : v(_mm_set1_ps(s)) {}
    F4(float a, float b, float c, float d) : v(_mm_setr_ps(a, b, c, d)) {}
};
struct M4 {  // lane masks: all ones where a comparison held (never for NaN)
    __m128 v;
};
inline F4 operator+(F4 a, F4 b) { return F4(_mm_add_ps(a.v, b.v)); }
inline F4 operator-(F4 a, F4 b) { return F4(_mm_sub_ps(a.v, b.v)); }
inline F4 operator*(F4 a, F4 b) { return F4(_mm_mul_ps(a.v, b.v)); }
inline F4 operator/(F4 a, F4 b) { return F4(_mm_div_ps(a.v, b.v)); }
inline F4 sqrt(F4 a) { return F4(_mm_sqrt_ps(a.v)); }
inline F4 abs(F4 a) { return F4(_mm_andnot_ps(_mm_set1_ps(-0.f), a.v)); }
// std::max(keep, x) per lane: x only where it is greater, so a NaN x leaves `keep`.
inline F4 maxIgnoringNaN(F4 keep, F4 x) { return F4(_mm_max_ps(x.v, keep.v)); }
inline M4 operator<(F4 a, F4 b) { return {_mm_cmplt_ps(a.v, b.v)}; }
inline M4 operator>(F4 a, F4 b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline M4 operator&&(M4 a, M4 b) { return {_mm_and_ps(a.v, b.v)}; }
inline M4 operator!(M4 a) { return {_mm_xor_ps(a.v, _mm_castsi128_ps(_mm_set1_epi32(-1)))}; }
inline F4 select(M4 mask, F4 a, F4 b) {
    return F4(_mm_or_ps(_mm_and_ps(mask.v, a.v), _mm_andnot_ps(mask.v, b.v)));
}
inline float horizontalMax(F4 a) {
    __m128 m = _mm_max_ps(a.v, _mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(2, 3, 0, 1)));
    m = _mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm_cvtss_f32(m);
}
inline float horizontalMin(F4 a) {
    __m128 m = _mm_min_ps(a.v, _mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(2, 3, 0, 1)));
    m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm_cvtss_f32(m);
}

#else  // portable lanes (other CPUs; LC_SIMD_PORTABLE forces them, for the tests)

struct F4 {
    float v[4];
    F4() = default;
    explicit F4(float s) : v{s, s, s, s} {}
    F4(float a, float b, float c, float d) : v{a, b, c, d} {}
};
struct M4 {
    bool v[4];
};
template <typename Op>
inline F4 lanes(F4 a, F4 b, Op op) {
    return F4(op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3]));
}
template <typename Op>
inline M4 compare(F4 a, F4 b, Op op) {
    return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
}
inline F4 operator+(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x + y; }); }
inline F4 operator-(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x - y; }); }
inline F4 operator*(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x * y; }); }
inline F4 operator/(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x / y; }); }
inline F4 sqrt(F4 a) { return F4(std::sqrt(a.v[0]), std::sqrt(a.v[1]), std::sqrt(a.v[2]), std::sqrt(a.v[3])); }
inline F4 abs(F4 a) { return F4(std::abs(a.v[0]), std::abs(a.v[1]), std::abs(a.v[2]), std::abs(a.v[3])); }
inline F4 maxIgnoringNaN(F4 keep, F4 x) { return lanes(keep, x, [](float k, float y) { return k < y ? y : k; }); }
inline M4 operator<(F4 a, F4 b) { return compare(a, b, [](float x, float y) { return x < y; }); }
inline M4 operator>(F4 a, F4 b) { return compare(a, b, [](float x, float y) { return x > y; }); }
inline M4 operator&&(M4 a, M4 b) {
    return {{a.v[0] && b.v[0], a.v[1] && b.v[1], a.v[2] && b.v[2], a.v[3] && b.v[3]}};
}
inline M4 operator!(M4 a) { return {{!a.v[0], !a.v[1], !a.v[2], !a.v[3]}}; }
inline F4 select(M4 mask, F4 a, F4 b) {
    F4 r;
    for (int i = 0; i < 4; ++i) r.v[i] = mask.v[i] ? a.v[i] : b.v[i];
    return r;
}
inline float horizontalMax(F4 a) {
    float m = a.v[0];
    for (int i = 1; i < 4; ++i) m = a.v[i] > m ? a.v[i] : m;
    return m;
}
inline float horizontalMin(F4 a) {
    float m = a.v[0];
    for (int i = 1; i < 4; ++i) m = a.v[i] < m ? a.v[i] : m;
    return m;
}

#endif

}  // namespace lc
