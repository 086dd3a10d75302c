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

// ---- unorm8: a pixel's four channels in four 16-bit lanes, four pixels per vector -----------------------------

// Each pixel's alpha in its four lanes.
[[gnu::always_inline]] inline __m256i alpha_u16(__m256i x) {
    return _mm256_shufflehi_epi16(_mm256_shufflelo_epi16(x, 0xff), 0xff);
}

// rs_blend.cpp's factor() on unorm8 lanes, channel k's formula in every lane (SRC_ALPHA_SATURATE: the RGB one).
[[gnu::always_inline]] inline __m256i factor_u16(std::uint8_t f, __m256i s, __m256i d, __m256i c) {
    using namespace blend_factor;
    const __m256i one = _mm256_set1_epi16(255);
    switch (f) {
    case kOne: return one;
    case kSrcColor: return s;
    case kSrcAlpha: return alpha_u16(s);
    case kDstAlpha: return alpha_u16(d);
    case kDstColor: return d;
    case kSrcAlphaSaturate: return _mm256_min_epi16(alpha_u16(s), _mm256_sub_epi16(one, alpha_u16(d)));
    case kConstColor: return c;
    case kConstAlpha: return alpha_u16(c);
    case kInvSrcColor: return _mm256_sub_epi16(one, s);
    case kInvSrcAlpha: return _mm256_sub_epi16(one, alpha_u16(s));
    case kInvDstAlpha: return _mm256_sub_epi16(one, alpha_u16(d));
    case kInvDstColor: return _mm256_sub_epi16(one, d);
    case kInvConstColor: return _mm256_sub_epi16(one, c);
    case kInvConstAlpha: return _mm256_sub_epi16(one, alpha_u16(c));
    case kZero:
    default: return _mm256_setzero_si256();
    }
}

// mul8: t = a * b (at most 255 * 255), (t + (t >> 8) + 128) >> 8 (at most 65407: no 16-bit overflow).
[[gnu::always_inline]] inline __m256i mul8_u16(__m256i a, __m256i b) {
    const __m256i t = _mm256_mullo_epi16(a, b);
    return _mm256_srli_epi16(_mm256_add_epi16(_mm256_add_epi16(t, _mm256_srli_epi16(t, 8)), _mm256_set1_epi16(128)), 8);
}

// equation8: min(ts + td, 255), max(ts - td, 0), max(td - ts, 0), min, max.
[[gnu::always_inline]] inline __m256i equation_u16(GLenum e, __m256i ts, __m256i td) {
    switch (e) {
    case GL_FUNC_SUBTRACT: return _mm256_subs_epu16(ts, td);
    case GL_FUNC_REVERSE_SUBTRACT: return _mm256_subs_epu16(td, ts);
    case GL_MIN: return _mm256_min_epu16(ts, td);
    case GL_MAX: return _mm256_max_epu16(ts, td);
    case GL_FUNC_ADD:
    default: return _mm256_min_epu16(_mm256_add_epi16(ts, td), _mm256_set1_epi16(255));
    }
}

// Four pixels' blend: the RGB channels' factors and equation, the alpha channel's in lanes 3 and 7 of each half.
[[gnu::always_inline]] inline __m256i blend_u16(const BlendOps& b, __m256i s, __m256i d, __m256i c) {
    __m256i fs = factor_u16(b.src_rgb, s, d, c), fd = factor_u16(b.dst_rgb, s, d, c);
    if (b.src_alpha != b.src_rgb) fs = _mm256_blend_epi16(fs, factor_u16(b.src_alpha, s, d, c), 0x88);
    if (b.dst_alpha != b.dst_rgb) fd = _mm256_blend_epi16(fd, factor_u16(b.dst_alpha, s, d, c), 0x88);
    const __m256i ts = mul8_u16(s, fs), td = mul8_u16(d, fd);
    const __m256i r = equation_u16(b.equation_rgb, ts, td);
    if (b.equation_alpha == b.equation_rgb) return r;
    return _mm256_blend_epi16(r, equation_u16(b.equation_alpha, ts, td), 0x88);
}

// blend_rgba8_llvmpipe of eight RGBA8 pixels: src over dst (as 32-bit words, r in the low byte).
[[gnu::always_inline]] inline __m256i blend_rgba8_lanes(const BlendOps& b, __m256i src, __m256i dst) {
    const __m256i zero = _mm256_setzero_si256();
    const std::uint64_t c64 = std::uint64_t(b.color8[0]) | std::uint64_t(b.color8[1]) << 16 |
                              std::uint64_t(b.color8[2]) << 32 | std::uint64_t(b.color8[3]) << 48;
    const __m256i c = _mm256_set1_epi64x(static_cast<long long>(c64));
    // unpacklo: pixels 0, 1 and 4, 5; unpackhi: 2, 3 and 6, 7; packus puts them back in order.
    const __m256i lo = blend_u16(b, _mm256_unpacklo_epi8(src, zero), _mm256_unpacklo_epi8(dst, zero), c);
    const __m256i hi = blend_u16(b, _mm256_unpackhi_epi8(src, zero), _mm256_unpackhi_epi8(dst, zero), c);
    return _mm256_packus_epi16(lo, hi);
}

// ---- float: two RGBA pixels per vector -------------------------------------------------------------------------

[[gnu::always_inline]] inline __m256 alpha_f32(__m256 x) { return _mm256_permute_ps(x, 0xff); }

// factor() on float lanes (SRC_ALPHA_SATURATE: std::min(s.a, 1 - d.a), minps(1 - d.a, s.a)).
[[gnu::always_inline]] inline __m256 factor_f32(std::uint8_t f, __m256 s, __m256 d, __m256 c) {
    using namespace blend_factor;
    const __m256 one = _mm256_set1_ps(1.0f);
    switch (f) {
    case kOne: return one;
    case kSrcColor: return s;
    case kSrcAlpha: return alpha_f32(s);
    case kDstAlpha: return alpha_f32(d);
    case kDstColor: return d;
    case kSrcAlphaSaturate: return _mm256_min_ps(_mm256_sub_ps(one, alpha_f32(d)), alpha_f32(s));
    case kConstColor: return c;
    case kConstAlpha: return alpha_f32(c);
    case kInvSrcColor: return _mm256_sub_ps(one, s);
    case kInvSrcAlpha: return _mm256_sub_ps(one, alpha_f32(s));
    case kInvDstAlpha: return _mm256_sub_ps(one, alpha_f32(d));
    case kInvDstColor: return _mm256_sub_ps(one, d);
    case kInvConstColor: return _mm256_sub_ps(one, c);
    case kInvConstAlpha: return _mm256_sub_ps(one, alpha_f32(c));
    case kZero:
    default: return _mm256_setzero_ps();
    }
}

// equationf: std::min(ts, td) is td < ts ? td : ts, minps(td, ts); std::max(ts, td) is ts < td ? td : ts, maxps(td, ts).
[[gnu::always_inline]] inline __m256 equation_f32(GLenum e, __m256 ts, __m256 td) {
    switch (e) {
    case GL_FUNC_SUBTRACT: return _mm256_sub_ps(ts, td);
    case GL_FUNC_REVERSE_SUBTRACT: return _mm256_sub_ps(td, ts);
    case GL_MIN: return _mm256_min_ps(td, ts);
    case GL_MAX: return _mm256_max_ps(td, ts);
    case GL_FUNC_ADD:
    default: return _mm256_add_ps(ts, td);
    }
}

// One channel group's term: a ONE factor passes the colour through, a ZERO one gives 0, else the product.
[[gnu::always_inline]] inline __m256 term_f32(std::uint8_t f, __m256 v, __m256 s, __m256 d, __m256 c) {
    using namespace blend_factor;
    if (f == kOne) return v;
    if (f == kZero) return _mm256_setzero_ps();
    return _mm256_mul_ps(v, factor_f32(f, s, d, c));
}

// blend_rgba32f (llvmpipe: not softpipe) of two pixels s over d, c the constant colour twice.
[[gnu::always_inline]] inline __m256 blend_rgba32f_lanes(const BlendOps& b, __m256 s, __m256 d, __m256 c) {
    using namespace blend_factor;
    if (b.same_rgb_alpha) {
        // An ADD of two equal factors, distributed: (s + d) * f.
        if (b.equation_rgb == GL_FUNC_ADD && b.src_rgb == b.dst_rgb) {
            if (b.src_rgb == kOne) return _mm256_add_ps(s, d);
            if (b.src_rgb == kZero) return _mm256_setzero_ps();
            return _mm256_mul_ps(_mm256_add_ps(s, d), factor_f32(b.src_rgb, s, d, c));
        }
        return equation_f32(b.equation_rgb, term_f32(b.src_rgb, s, s, d, c), term_f32(b.dst_rgb, d, s, d, c));
    }
    const __m256 rgb = equation_f32(b.equation_rgb, term_f32(b.src_rgb, s, s, d, c), term_f32(b.dst_rgb, d, s, d, c));
    const __m256 a =
        equation_f32(b.equation_alpha, term_f32(b.src_alpha, s, s, d, c), term_f32(b.dst_alpha, d, s, d, c));
    return _mm256_blend_ps(rgb, a, 0x88);
}

} // namespace
} // namespace ffshim::raster
