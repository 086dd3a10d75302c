// Issue 17, blending in AVX2 lanes: llvmpipe's blend of eight pixels (rs_blend.cpp's blend_rgba8_llvmpipe and
// blend_rgba32f, the llvmpipe side, every channel written), for llvmpipe's span writer (rs_llvmpipe.cpp, inside its
// AVX2 target region). Each lane does the scalar code's operations on its channel: the unorm8 products
// (t + (t >> 8) + 128) >> 8 and saturating sums and differences in 16-bit lanes (every value below 2^16), the float
// products, sums and min/max as the scalar's IEEE operations and selects. Include only where AVX2 code is compiled.
#pragma once

#include "rs_internal.h"

#include <immintrin.h>

#include <cstdint>

namespace ffshim::raster {
namespace {

// Every function below takes N vectors at once (a span writer's eight pixels: two unorm8 vectors, four float
// ones), so that each switch on the draw's factors and equations runs once per eight pixels.

// ---- unorm8: a pixel's four channels in four 16-bit lanes, four pixels per vector -----------------------------

// Each pixel's alpha in its four lanes.
[[gnu::always_inline]] inline __m256i alpha_u16(__m256i x) {
    return _mm256_shufflehi_epi16(_mm256_shufflelo_epi16(x, 0xff), 0xff);
}

// rs_blend.cpp's factor() on unorm8 lanes, channel k's formula in every lane (SRC_ALPHA_SATURATE: the RGB one).
template <int N>
[[gnu::always_inline]] inline void factor_u16(std::uint8_t f, const __m256i (&s)[N], const __m256i (&d)[N], __m256i c,
                                              __m256i (&out)[N]) {
    using namespace blend_factor;
    const __m256i one = _mm256_set1_epi16(255);
    auto each = [&](auto fn) {
        for (int k = 0; k < N; ++k) out[k] = fn(k);
    };
    switch (f) {
    case kOne: return each([&](int) { return one; });
    case kSrcColor: return each([&](int k) { return s[k]; });
    case kSrcAlpha: return each([&](int k) { return alpha_u16(s[k]); });
    case kDstAlpha: return each([&](int k) { return alpha_u16(d[k]); });
    case kDstColor: return each([&](int k) { return d[k]; });
    case kSrcAlphaSaturate:
        return each([&](int k) { return _mm256_min_epi16(alpha_u16(s[k]), _mm256_sub_epi16(one, alpha_u16(d[k]))); });
    case kConstColor: return each([&](int) { return c; });
    case kConstAlpha: return each([&](int) { return alpha_u16(c); });
    case kInvSrcColor: return each([&](int k) { return _mm256_sub_epi16(one, s[k]); });
    case kInvSrcAlpha: return each([&](int k) { return _mm256_sub_epi16(one, alpha_u16(s[k])); });
    case kInvDstAlpha: return each([&](int k) { return _mm256_sub_epi16(one, alpha_u16(d[k])); });
    case kInvDstColor: return each([&](int k) { return _mm256_sub_epi16(one, d[k]); });
    case kInvConstColor: return each([&](int) { return _mm256_sub_epi16(one, c); });
    case kInvConstAlpha: return each([&](int) { return _mm256_sub_epi16(one, alpha_u16(c)); });
    case kZero:
    default: return each([&](int) { return _mm256_setzero_si256(); });
    }
}

// mul8: t = a * b (at most 255 * 255), (t + (t >> 8) + 128) >> 8 (at most 65407: no 16-bit overflow).
[[gnu::always_inline]] inline __m256i mul8_u16(__m256i a, __m256i b) {
    const __m256i t = _mm256_mullo_epi16(a, b);
    return _mm256_srli_epi16(_mm256_add_epi16(_mm256_add_epi16(t, _mm256_srli_epi16(t, 8)), _mm256_set1_epi16(128)), 8);
}

// equation8: min(ts + td, 255), max(ts - td, 0), max(td - ts, 0), min, max.
template <int N>
[[gnu::always_inline]] inline void equation_u16(GLenum e, const __m256i (&ts)[N], const __m256i (&td)[N],
                                                __m256i (&out)[N]) {
    auto each = [&](auto fn) {
        for (int k = 0; k < N; ++k) out[k] = fn(ts[k], td[k]);
    };
    switch (e) {
    case GL_FUNC_SUBTRACT: return each([&](__m256i a, __m256i b) { return _mm256_subs_epu16(a, b); });
    case GL_FUNC_REVERSE_SUBTRACT: return each([&](__m256i a, __m256i b) { return _mm256_subs_epu16(b, a); });
    case GL_MIN: return each([&](__m256i a, __m256i b) { return _mm256_min_epu16(a, b); });
    case GL_MAX: return each([&](__m256i a, __m256i b) { return _mm256_max_epu16(a, b); });
    case GL_FUNC_ADD:
    default:
        return each([&](__m256i a, __m256i b) { return _mm256_min_epu16(_mm256_add_epi16(a, b), _mm256_set1_epi16(255)); });
    }
}

// One side's terms mul8(v, factor): the RGB channels' factor fr, the alpha channel's fa in lanes 3 and 7 of each 128-bit
// half. A ONE factor (255) on every channel passes v through and a ZERO one gives 0: mul8(v, 255) is v and mul8(v, 0)
// is 0 for every unorm8 v ((255 v + (v - 1) + 128) >> 8 = v for v >= 1, 128 >> 8 = 0).
template <int N>
[[gnu::always_inline]] inline void terms_u16(std::uint8_t fr, std::uint8_t fa, const __m256i (&v)[N],
                                             const __m256i (&s)[N], const __m256i (&d)[N], __m256i c, __m256i (&t)[N]) {
    using namespace blend_factor;
    if (fr == fa && fr == kOne) {
        for (int k = 0; k < N; ++k) t[k] = v[k];
        return;
    }
    if (fr == fa && fr == kZero) {
        for (int k = 0; k < N; ++k) t[k] = _mm256_setzero_si256();
        return;
    }
    __m256i f[N];
    factor_u16<N>(fr, s, d, c, f);
    if (fa != fr) {
        __m256i alpha[N];
        factor_u16<N>(fa, s, d, c, alpha);
        for (int k = 0; k < N; ++k) f[k] = _mm256_blend_epi16(f[k], alpha[k], 0x88);
    }
    for (int k = 0; k < N; ++k) t[k] = mul8_u16(v[k], f[k]);
}

// The blend of N vectors of four pixels: the RGB channels' factors and equation, the alpha channel's in lanes 3 and 7
// of each 128-bit half.
template <int N>
[[gnu::always_inline]] inline void blend_u16(const BlendOps& b, const __m256i (&s)[N], const __m256i (&d)[N], __m256i c,
                                             __m256i (&r)[N]) {
    __m256i ts[N], td[N];
    terms_u16<N>(b.src_rgb, b.src_alpha, s, s, d, c, ts);
    terms_u16<N>(b.dst_rgb, b.dst_alpha, d, s, d, c, td);
    equation_u16<N>(b.equation_rgb, ts, td, r);
    if (b.equation_alpha == b.equation_rgb) return;
    __m256i alpha[N];
    equation_u16<N>(b.equation_alpha, ts, td, alpha);
    for (int k = 0; k < N; ++k) r[k] = _mm256_blend_epi16(r[k], alpha[k], 0x88);
}

// The constant colour as blend_u16 reads it: color8 in each pixel's four 16-bit lanes.
[[gnu::always_inline]] inline __m256i constant_u16(const BlendOps& b) {
    const std::uint64_t c64 = std::uint64_t(b.color8[0]) | std::uint64_t(b.color8[1]) << 16 |
                              std::uint64_t(b.color8[2]) << 32 | std::uint64_t(b.color8[3]) << 48;
    return _mm256_set1_epi64x(static_cast<long long>(c64));
}

// blend_rgba8_llvmpipe of eight RGBA8 pixels: src over dst (as 32-bit words, r in the low byte), c constant_u16(b).
[[gnu::always_inline]] inline __m256i blend_rgba8_lanes(const BlendOps& b, __m256i src, __m256i dst, __m256i c) {
    const __m256i zero = _mm256_setzero_si256();
    // unpacklo: pixels 0, 1 and 4, 5; unpackhi: 2, 3 and 6, 7; packus puts them back in order.
    const __m256i s[2] = {_mm256_unpacklo_epi8(src, zero), _mm256_unpackhi_epi8(src, zero)};
    const __m256i d[2] = {_mm256_unpacklo_epi8(dst, zero), _mm256_unpackhi_epi8(dst, zero)};
    __m256i r[2];
    blend_u16<2>(b, s, d, c, r);
    return _mm256_packus_epi16(r[0], r[1]);
}

// ---- float: two RGBA pixels per vector -------------------------------------------------------------------------

[[gnu::always_inline]] inline __m256 alpha_f32(__m256 x) { return _mm256_permute_ps(x, 0xff); }

// factor() on float lanes (SRC_ALPHA_SATURATE: std::min(s.a, 1 - d.a), minps(1 - d.a, s.a)).
template <int N>
[[gnu::always_inline]] inline void factor_f32(std::uint8_t f, const __m256 (&s)[N], const __m256 (&d)[N], __m256 c,
                                              __m256 (&out)[N]) {
    using namespace blend_factor;
    const __m256 one = _mm256_set1_ps(1.0f);
    auto each = [&](auto fn) {
        for (int k = 0; k < N; ++k) out[k] = fn(k);
    };
    switch (f) {
    case kOne: return each([&](int) { return one; });
    case kSrcColor: return each([&](int k) { return s[k]; });
    case kSrcAlpha: return each([&](int k) { return alpha_f32(s[k]); });
    case kDstAlpha: return each([&](int k) { return alpha_f32(d[k]); });
    case kDstColor: return each([&](int k) { return d[k]; });
    case kSrcAlphaSaturate:
        return each([&](int k) { return _mm256_min_ps(_mm256_sub_ps(one, alpha_f32(d[k])), alpha_f32(s[k])); });
    case kConstColor: return each([&](int) { return c; });
    case kConstAlpha: return each([&](int) { return alpha_f32(c); });
    case kInvSrcColor: return each([&](int k) { return _mm256_sub_ps(one, s[k]); });
    case kInvSrcAlpha: return each([&](int k) { return _mm256_sub_ps(one, alpha_f32(s[k])); });
    case kInvDstAlpha: return each([&](int k) { return _mm256_sub_ps(one, alpha_f32(d[k])); });
    case kInvDstColor: return each([&](int k) { return _mm256_sub_ps(one, d[k]); });
    case kInvConstColor: return each([&](int) { return _mm256_sub_ps(one, c); });
    case kInvConstAlpha: return each([&](int) { return _mm256_sub_ps(one, alpha_f32(c)); });
    case kZero:
    default: return each([&](int) { return _mm256_setzero_ps(); });
    }
}

// equationf: std::min(ts, td) is td < ts ? td : ts, minps(td, ts); std::max(ts, td) is ts < td ? td : ts, maxps(td, ts).
template <int N>
[[gnu::always_inline]] inline void equation_f32(GLenum e, const __m256 (&ts)[N], const __m256 (&td)[N], __m256 (&out)[N]) {
    auto each = [&](auto fn) {
        for (int k = 0; k < N; ++k) out[k] = fn(ts[k], td[k]);
    };
    switch (e) {
    case GL_FUNC_SUBTRACT: return each([&](__m256 a, __m256 b) { return _mm256_sub_ps(a, b); });
    case GL_FUNC_REVERSE_SUBTRACT: return each([&](__m256 a, __m256 b) { return _mm256_sub_ps(b, a); });
    case GL_MIN: return each([&](__m256 a, __m256 b) { return _mm256_min_ps(b, a); });
    case GL_MAX: return each([&](__m256 a, __m256 b) { return _mm256_max_ps(b, a); });
    case GL_FUNC_ADD:
    default: return each([&](__m256 a, __m256 b) { return _mm256_add_ps(a, b); });
    }
}

// One channel group's terms, v s or d: a ONE factor passes the colour through, a ZERO one gives 0, else the product.
template <int N>
[[gnu::always_inline]] inline void term_f32(std::uint8_t f, const __m256 (&v)[N], const __m256 (&s)[N],
                                            const __m256 (&d)[N], __m256 c, __m256 (&out)[N]) {
    using namespace blend_factor;
    if (f == kOne) {
        for (int k = 0; k < N; ++k) out[k] = v[k];
        return;
    }
    if (f == kZero) {
        for (int k = 0; k < N; ++k) out[k] = _mm256_setzero_ps();
        return;
    }
    factor_f32<N>(f, s, d, c, out);
    for (int k = 0; k < N; ++k) out[k] = _mm256_mul_ps(v[k], out[k]);
}

// blend_rgba32f (llvmpipe: not softpipe) of N pairs of pixels s over d, c the constant colour twice.
template <int N>
[[gnu::always_inline]] inline void blend_rgba32f_lanes(const BlendOps& b, const __m256 (&s)[N], const __m256 (&d)[N],
                                                       __m256 c, __m256 (&r)[N]) {
    using namespace blend_factor;
    __m256 ts[N], td[N];
    if (b.same_rgb_alpha && b.equation_rgb == GL_FUNC_ADD && b.src_rgb == b.dst_rgb) {
        // An ADD of two equal factors, distributed: (s + d) * f.
        if (b.src_rgb == kZero) {
            for (int k = 0; k < N; ++k) r[k] = _mm256_setzero_ps();
            return;
        }
        for (int k = 0; k < N; ++k) ts[k] = _mm256_add_ps(s[k], d[k]);
        if (b.src_rgb == kOne) {
            for (int k = 0; k < N; ++k) r[k] = ts[k];
            return;
        }
        factor_f32<N>(b.src_rgb, s, d, c, td);
        for (int k = 0; k < N; ++k) r[k] = _mm256_mul_ps(ts[k], td[k]);
        return;
    }
    term_f32<N>(b.src_rgb, s, s, d, c, ts);
    term_f32<N>(b.dst_rgb, d, s, d, c, td);
    equation_f32<N>(b.equation_rgb, ts, td, r);
    if (b.same_rgb_alpha) return;
    __m256 a[N];
    term_f32<N>(b.src_alpha, s, s, d, c, ts);
    term_f32<N>(b.dst_alpha, d, s, d, c, td);
    equation_f32<N>(b.equation_alpha, ts, td, a);
    for (int k = 0; k < N; ++k) r[k] = _mm256_blend_ps(r[k], a[k], 0x88);
}

} // namespace
} // namespace ffshim::raster
