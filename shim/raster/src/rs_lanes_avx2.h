// AVX2 helpers shared by llvmpipe's fused span writer (rs_llvmpipe.cpp, inside its AVX2 target region) and
// shim:fast's eight-pixel loop (rs_fast_avx2.cpp, compiled for AVX2): llvmpipe's depth in lanes, the depth test,
// stencil replacement and float pixel stores. Include only where AVX2 and FMA code is compiled; an unnamed
// namespace keeps each file's copy its own.
#pragma once

#include "rs_llvmpipe.h"

#include <immintrin.h>

#include <array>
#include <cstdint>

namespace ffshim::raster {
namespace {

// llvmpipe's depth of eight pixels, z24_from_z in lanes: z from the fused plane fma(dady, y, fma(dadx, x, a0)),
// minps(1, z) (NaN kept), times 2^24 - 1, maxps(., 0) (NaN -> 0), cvtps2dq (nearest even).
[[gnu::always_inline]] inline __m256i z24_lanes(const Coef& cz, __m256 fx, __m256 fy) {
    const __m256 z =
        _mm256_fmadd_ps(_mm256_set1_ps(cz.dady), fy, _mm256_fmadd_ps(_mm256_set1_ps(cz.dadx), fx, _mm256_set1_ps(cz.a0)));
    const __m256 scaled = _mm256_mul_ps(_mm256_min_ps(_mm256_set1_ps(1.0f), z), _mm256_set1_ps(16777215.0f));
    return _mm256_cvtps_epi32(_mm256_max_ps(scaled, _mm256_setzero_ps()));
}

// Byte j of kByteMask[m] is 0xff where bit j of m is set.
constexpr std::array<std::uint64_t, 256> byte_masks() {
    std::array<std::uint64_t, 256> t{};
    for (int m = 0; m < 256; ++m)
        for (int j = 0; j < 8; ++j)
            if (m & (1 << j)) t[std::size_t(m)] |= std::uint64_t(0xff) << (8 * j);
    return t;
}
constexpr std::array<std::uint64_t, 256> kByteMask = byte_masks();

// The depth test of eight unorm24 values z against the stored d: GL_LESS, else GL_LEQUAL (unorm24 values: the signed
// compare is the unsigned one). All ones where it passes.
[[gnu::always_inline]] inline __m256i depth_passes(GLenum func, __m256i z, __m256i d) {
    return func == GL_LESS ? _mm256_cmpgt_epi32(d, z) : _mm256_andnot_si256(_mm256_cmpgt_epi32(z, d), _mm256_set1_epi32(-1));
}

// Stencil bytes s[0..7] where bit j of bits is set: the bits of keep kept, those of put set (ref under the write
// mask, each byte).
[[gnu::always_inline]] inline void replace_stencil8(std::uint8_t* s, int bits, std::uint64_t keep, std::uint64_t put) {
    std::uint64_t v;
    __builtin_memcpy(&v, s, 8);
    const std::uint64_t lanes = kByteMask[std::size_t(bits)];
    v = (v & ~lanes) | (((v & keep) | put) & lanes);
    __builtin_memcpy(s, &v, 8);
}

// Four float planes (r, g, b, a of eight pixels) as eight RGBA pixels (a 4x8 transpose), two pixels per vector:
// pixels[k] holds pixels 2k and 2k + 1.
[[gnu::always_inline]] inline void float_pixels(const __m256 (&v)[4], __m256 (&pixels)[4]) {
    const __m256 rg_lo = _mm256_unpacklo_ps(v[0], v[1]), rg_hi = _mm256_unpackhi_ps(v[0], v[1]);
    const __m256 ba_lo = _mm256_unpacklo_ps(v[2], v[3]), ba_hi = _mm256_unpackhi_ps(v[2], v[3]);
    const __m256 p04 = _mm256_shuffle_ps(rg_lo, ba_lo, 0x44), p15 = _mm256_shuffle_ps(rg_lo, ba_lo, 0xee);
    const __m256 p26 = _mm256_shuffle_ps(rg_hi, ba_hi, 0x44), p37 = _mm256_shuffle_ps(rg_hi, ba_hi, 0xee);
    pixels[0] = _mm256_permute2f128_ps(p04, p15, 0x20), pixels[1] = _mm256_permute2f128_ps(p26, p37, 0x20);
    pixels[2] = _mm256_permute2f128_ps(p04, p15, 0x31), pixels[3] = _mm256_permute2f128_ps(p26, p37, 0x31);
}

// The lanes of float_pixels' vector k that belong to the pixels of pass.
[[gnu::always_inline]] inline __m256i pixel_mask(__m256i pass, int k) {
    const __m256i idx = _mm256_setr_epi32(2 * k, 2 * k, 2 * k, 2 * k, 2 * k + 1, 2 * k + 1, 2 * k + 1, 2 * k + 1);
    return _mm256_permutevar8x32_epi32(pass, idx);
}

// Four float planes (r, g, b, a of eight pixels) to eight RGBA pixels at out, two pixels per store, the lanes of
// pass only.
[[gnu::always_inline]] inline void store_float_pixels(float* out, __m256i pass, const __m256 (&v)[4]) {
    __m256 pixels[4];
    float_pixels(v, pixels);
    for (int k = 0; k < 4; ++k) _mm256_maskstore_ps(out + 8 * k, pixel_mask(pass, k), pixels[k]);
}

} // namespace
} // namespace ffshim::raster
