// llvmpipe's triangle setup and rasterization (Mesa 22.3 lp_setup_tri.c, lp_state_setup.c,
// lp_bld_interp.c): 8-bit sub-pixel snapping, exact integer edge functions with the bottom-left
// fill rule, float plane equations for the attributes on the unsnapped positions.
#include "rs_internal.h"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace ffshim::raster {

namespace {

constexpr int kFixedOrder = 8; // FIXED_ORDER: sub-pixel bits
constexpr float kFixedOne = 256.0f;
constexpr std::int64_t kFixedOne32 = 256;

// calc_fixed_position: (v - pixel_offset) * FIXED_ONE, converted with cvtps2dq (round to nearest
// even in the default MXCSR mode).
std::int32_t snap(float v) { return _mm_cvtss_si32(_mm_set_ss((v - 0.5f) * kFixedOne)); }

struct Plane {
    // lp_rast_plane: inside when c + dcdy*y - dcdx*x > 0 at pixel (x, y) in fixed point.
    std::int64_t c, dcdx, dcdy;
};

struct Coef {
    float a0, dadx, dady;
};

// Four attributes' planes (a colour's channels), one per lane.
struct Coef4 {
    __m128 a0, dadx, dady;
};

struct Setup {
    // init_args() of lp_state_setup.c: shared terms of every attribute's plane equation.
    float x0_center, y0_center, dx01_ooa, dy01_ooa, dx20_ooa, dy20_ooa;

    // linear() of four attributes at once: the same operations lane by lane, so the same bits.
    Coef4 linear4(__m128 a0, __m128 a1, __m128 a2) const {
        const __m128 da01 = _mm_sub_ps(a0, a1);
        const __m128 da20 = _mm_sub_ps(a2, a0);
        Coef4 c;
        c.dadx = _mm_sub_ps(_mm_mul_ps(da01, _mm_set1_ps(dy20_ooa)), _mm_mul_ps(da20, _mm_set1_ps(dy01_ooa)));
        c.dady = _mm_sub_ps(_mm_mul_ps(da20, _mm_set1_ps(dx01_ooa)), _mm_mul_ps(_mm_set1_ps(dx20_ooa), da01));
        const __m128 dadx_x0 = _mm_mul_ps(c.dadx, _mm_set1_ps(x0_center));
        const __m128 dady_y0 = _mm_mul_ps(c.dady, _mm_set1_ps(y0_center));
        c.a0 = _mm_sub_ps(a0, _mm_add_ps(dadx_x0, dady_y0));
        return c;
    }

    Coef linear(float a0, float a1, float a2) const {
        // emit_linear_coef / calc_coef4: the operation order is llvmpipe's (no fusion).
        const float da01 = a0 - a1;
        const float da20 = a2 - a0;
        Coef c;
        c.dadx = da01 * dy20_ooa - da20 * dy01_ooa;
        c.dady = da20 * dx01_ooa - dx20_ooa * da01;
        const float dadx_x0 = c.dadx * x0_center;
        const float dady_y0 = c.dady * y0_center;
        c.a0 = a0 - (dadx_x0 + dady_y0);
        return c;
    }
};

// lp_bld_interp.c attribs_update_simple: a = fmuladd(dady, y, fmuladd(dadx, x, a0)). Fused is a
// template argument so that the per-pixel loops are compiled once with hardware FMA (vfmadd, in
// rasterize_fma's target) and once without; __builtin_fmaf is the correctly rounded fusion
// everywhere (a libm call where the target has no FMA).
template <bool Fused>
[[gnu::always_inline]] inline float eval(const Coef& c, float px, float py) {
    if constexpr (Fused) {
        return __builtin_fmaf(c.dady, py, __builtin_fmaf(c.dadx, px, c.a0));
    } else {
        const float a = c.a0 + c.dadx * px;
        return a + c.dady * py;
    }
}

// Everything the pixel loop reads, from setup_triangle_llvmpipe.
struct Triangle {
    Plane plane[3];
    int bx0, bx1, by0, by1; // pixel bounding box (inclusive), y down
    Coef cz, cw;
    Coef cc[2][4];
    glm::vec4 flat[2];
    Coef cv[kVaryings];
    int nsets;
    bool flatshade;
    bool front;
    bool convex; // no edge function value can wrap around int64 (every |coordinate| < 2^28 in fixed point)
    bool affine; // shim:fast: colours interpolated linearly in window space (cc holds colours, not colour/w)
};

constexpr int kChunk = 64; // pixels of one row span shaded together

// Depth: min(z, 1) in the interpolator (lp_bld_interp.c), then to unorm24 by
// iround(z * (2^24 - 1)) (lp_build_clamped_float_to_unsigned_norm, 24 = mantissa+1).
[[gnu::always_inline]] inline std::uint32_t z24_from_z(float z) {
    z = 1.0f < z ? 1.0f : z; // std::min(z, 1.0f): NaN stays NaN
    float zs = z * 16777215.0f;
    zs = zs > 0.0f ? zs : 0.0f; // NaN -> 0
    // Round to nearest even: below 2^23 by the magic-number add; from 2^23 up every float is an integer.
    // Both computed unconditionally (then selected) so that the loop vectorizes under -ftrapping-math.
    const float small = round_small_nonnegative(zs);
    const float r = zs < 8388608.0f ? small : zs;
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(r));
}

// The smooth-shaded span (no fragment shader, not flat) in SIMD lanes: depth to unorm24, the
// perspective-correct colours and, for rgba8, their unorm8 values, for pixels x0..x0+n-1 (lanes past
// n are computed and ignored; the arrays hold kChunk). Every lane does the scalar code's IEEE
// operations in the same order: maxps(a, b) is a > b ? a : b and minps(a, b) is a < b ? a : b (so
// minps(1, z) is std::min(z, 1.0f), NaN kept), cvtps2dq rounds to nearest even as llvmpipe does.
struct SpanOut {
    std::uint32_t z24[kChunk];
    float col[4][kChunk];
    std::uint8_t u8[4][kChunk];
};

// Unfused (llvmpipe without FMA, spec), SSE2: a = (a0 + dadx*x) + dady*y.
void smooth_span_sse2(const Triangle& t, int x0, int n, float fy, bool colors, bool rgba8, SpanOut& o) {
    const __m128 vfy = _mm_set1_ps(fy);
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    const __m128 k24 = _mm_set1_ps(16777215.0f), k255 = _mm_set1_ps(255.0f);
    auto ev = [&](const Coef& c, __m128 fx) {
        const __m128 a = _mm_add_ps(_mm_set1_ps(c.a0), _mm_mul_ps(_mm_set1_ps(c.dadx), fx));
        return _mm_add_ps(a, _mm_mul_ps(_mm_set1_ps(c.dady), vfy));
    };
    for (int j = 0; j < n; j += 4) {
        const __m128 fx = _mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(x0 + j), _mm_setr_epi32(0, 1, 2, 3)));
        __m128 z = _mm_min_ps(one, ev(t.cz, fx));
        z = _mm_max_ps(_mm_mul_ps(z, k24), zero);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o.z24 + j), _mm_cvtps_epi32(z));
        if (!colors) continue;
        const __m128 oow = _mm_div_ps(one, ev(t.cw, fx));
        __m128 c[4];
        for (int ch = 0; ch < 4; ++ch) c[ch] = _mm_mul_ps(ev(t.cc[0][ch], fx), oow);
        if (t.nsets > 1)
            for (int ch = 0; ch < 3; ++ch) c[ch] = _mm_add_ps(c[ch], _mm_mul_ps(ev(t.cc[1][ch], fx), oow));
        for (int ch = 0; ch < 4; ++ch) {
            _mm_storeu_ps(o.col[ch] + j, c[ch]);
            if (!rgba8) continue;
            const __m128 x = _mm_min_ps(one, _mm_max_ps(c[ch], zero));
            const __m128i u = _mm_cvtps_epi32(_mm_mul_ps(x, k255));
            const __m128i b = _mm_packus_epi16(_mm_packs_epi32(u, u), _mm_setzero_si128());
            const int bytes = _mm_cvtsi128_si32(b);
            __builtin_memcpy(o.u8[ch] + j, &bytes, 4);
        }
    }
}

#pragma GCC push_options
#pragma GCC target("avx2,fma")
// llvmpipe's depth of eight pixels, z24_from_z in lanes: z from the fused plane fma(dady, y, fma(dadx, x, a0)),
// minps(1, z) (NaN kept), times 2^24 - 1, maxps(., 0) (NaN -> 0), cvtps2dq (nearest even).
[[gnu::always_inline]] inline __m256i z24_lanes(const Coef& cz, __m256 fx, __m256 fy) {
    const __m256 z =
        _mm256_fmadd_ps(_mm256_set1_ps(cz.dady), fy, _mm256_fmadd_ps(_mm256_set1_ps(cz.dadx), fx, _mm256_set1_ps(cz.a0)));
    const __m256 scaled = _mm256_mul_ps(_mm256_min_ps(_mm256_set1_ps(1.0f), z), _mm256_set1_ps(16777215.0f));
    return _mm256_cvtps_epi32(_mm256_max_ps(scaled, _mm256_setzero_ps()));
}

// Fused (llvmpipe on FMA CPUs), AVX2: a = fma(dady, y, fma(dadx, x, a0)).
void smooth_span_avx2(const Triangle& t, int x0, int n, float fy, bool colors, bool rgba8, SpanOut& o) {
    const __m256 vfy = _mm256_set1_ps(fy);
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 k255 = _mm256_set1_ps(255.0f);
    auto ev = [&](const Coef& c, __m256 fx) {
        return _mm256_fmadd_ps(_mm256_set1_ps(c.dady), vfy,
                               _mm256_fmadd_ps(_mm256_set1_ps(c.dadx), fx, _mm256_set1_ps(c.a0)));
    };
    for (int j = 0; j < n; j += 8) {
        const __m256 fx = _mm256_cvtepi32_ps(
            _mm256_add_epi32(_mm256_set1_epi32(x0 + j), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o.z24 + j), z24_lanes(t.cz, fx, vfy));
        if (!colors) continue;
        __m256 c[4];
        if (t.affine) {
            for (int ch = 0; ch < 4; ++ch) c[ch] = ev(t.cc[0][ch], fx);
            if (t.nsets > 1)
                for (int ch = 0; ch < 3; ++ch) c[ch] = _mm256_add_ps(c[ch], ev(t.cc[1][ch], fx));
        } else {
            const __m256 oow = _mm256_div_ps(one, ev(t.cw, fx));
            for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_mul_ps(ev(t.cc[0][ch], fx), oow);
            if (t.nsets > 1)
                for (int ch = 0; ch < 3; ++ch) c[ch] = _mm256_add_ps(c[ch], _mm256_mul_ps(ev(t.cc[1][ch], fx), oow));
        }
        for (int ch = 0; ch < 4; ++ch) {
            _mm256_storeu_ps(o.col[ch] + j, c[ch]);
            if (!rgba8) continue;
            const __m256 x = _mm256_min_ps(one, _mm256_max_ps(c[ch], zero));
            const __m256i u = _mm256_cvtps_epi32(_mm256_mul_ps(x, k255));
            const __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(u), _mm256_extracti128_si256(u, 1));
            const __m128i b = _mm_packus_epi16(w, w);
            _mm_storel_epi64(reinterpret_cast<__m128i*>(o.u8[ch] + j), b);
        }
    }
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

// Four float planes (r, g, b, a of eight pixels) to eight RGBA pixels at out (a 4x8 transpose), two pixels per
// store, the lanes of pass only.
[[gnu::always_inline]] inline void store_float_pixels(float* out, __m256i pass, const __m256 (&v)[4]) {
    const __m256 rg_lo = _mm256_unpacklo_ps(v[0], v[1]), rg_hi = _mm256_unpackhi_ps(v[0], v[1]);
    const __m256 ba_lo = _mm256_unpacklo_ps(v[2], v[3]), ba_hi = _mm256_unpackhi_ps(v[2], v[3]);
    const __m256 p04 = _mm256_shuffle_ps(rg_lo, ba_lo, 0x44), p15 = _mm256_shuffle_ps(rg_lo, ba_lo, 0xee);
    const __m256 p26 = _mm256_shuffle_ps(rg_hi, ba_hi, 0x44), p37 = _mm256_shuffle_ps(rg_hi, ba_hi, 0xee);
    const __m256 pixels[4] = {_mm256_permute2f128_ps(p04, p15, 0x20), _mm256_permute2f128_ps(p26, p37, 0x20),
                              _mm256_permute2f128_ps(p04, p15, 0x31), _mm256_permute2f128_ps(p26, p37, 0x31)};
    for (int k = 0; k < 4; ++k) {
        const __m256i idx = _mm256_setr_epi32(2 * k, 2 * k, 2 * k, 2 * k, 2 * k + 1, 2 * k + 1, 2 * k + 1, 2 * k + 1);
        _mm256_maskstore_ps(out + 8 * k, _mm256_permutevar8x32_epi32(pass, idx), pixels[k]);
    }
}

// write_span's result for the span's first n & ~7 pixels, eight at a time: the depth test (LESS, LEQUAL, ALWAYS or
// none) and write, the stencil kept or replaced by ref under the write mask where the depth test passes (replay's
// coverage marking), and the colour of every channel (rgba8: the four unorm8 planes; else four float planes). Pixel
// by pixel the same as write_span. Returns how many pixels it wrote (0 in any other state): the rest go to write_span.
int write_span_avx2(const FragmentOps& f, std::size_t i0, int n, const std::uint32_t* z24, const std::uint8_t* const* u8,
                    const float* const* col) {
    if (!f.span_simd || n < 8) return 0;
    const GLenum func = f.depth ? f.depth_func : GL_ALWAYS;
    const bool replace_stencil = f.stencil && f.stencil_depth_pass == GL_REPLACE;
    const std::uint64_t keep = ~(std::uint64_t(0x0101010101010101) * f.write_mask);
    const std::uint64_t put = std::uint64_t(0x0101010101010101) * (f.ref & f.write_mask);
    const __m256i all = _mm256_set1_epi32(-1);
    const int blocks = n & ~7;
    for (int j = 0; j < blocks; j += 8) {
        const std::size_t i = i0 + static_cast<std::size_t>(j);
        const __m256i z = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(z24 + j));
        __m256i pass = all;
        if (func != GL_ALWAYS) { // unorm24 values: the signed compare is the unsigned one
            std::uint32_t* depth = f.depth_plane + i;
            const __m256i d = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(depth));
            pass = depth_passes(func, z, d);
            if (f.depth_write) _mm256_storeu_si256(reinterpret_cast<__m256i*>(depth), _mm256_blendv_epi8(d, z, pass));
        } else if (f.depth && f.depth_write) {
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(f.depth_plane + i), z);
        }
        const int bits = _mm256_movemask_ps(_mm256_castsi256_ps(pass));
        if (bits == 0) continue;
        if (replace_stencil) replace_stencil8(f.stencil_plane + i, bits, keep, put);
        if (f.rgba8) {
            auto plane = [&](int ch) {
                std::uint64_t v;
                __builtin_memcpy(&v, u8[ch] + j, 8);
                return _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(v)));
            };
            const __m256i rgba = _mm256_or_si256(_mm256_or_si256(plane(0), _mm256_slli_epi32(plane(1), 8)),
                                                 _mm256_or_si256(_mm256_slli_epi32(plane(2), 16), _mm256_slli_epi32(plane(3), 24)));
            _mm256_maskstore_epi32(reinterpret_cast<int*>(f.color8 + i * 4), pass, rgba);
            continue;
        }
        const __m256 planes[4] = {_mm256_loadu_ps(col[0] + j), _mm256_loadu_ps(col[1] + j), _mm256_loadu_ps(col[2] + j),
                                  _mm256_loadu_ps(col[3] + j)};
        store_float_pixels(f.color32f + i * 4, pass, planes);
    }
    return blocks;
}
#pragma GCC pop_options

// Shades the covered pixels x0..x0+n-1 of row py (n <= kChunk) and writes them.
template <bool Fused, int Simd>
[[gnu::always_inline]] inline void shade_span(const DrawContext& dc, const Triangle& t, int x0, int n, int py) {
    const FragmentOps& ops = dc.ops;
    const FragmentShader* fragment = dc.state.fragment;
    const float fy = static_cast<float>(py);
    const std::size_t i0 = pixel_index(ops, x0, py);
    SpanOut o;
    std::uint32_t* z24 = o.z24;
    auto& col = o.col;
    auto& u8 = o.u8;
    const bool smooth = !fragment && !t.flatshade;
    if constexpr (Simd == 2) smooth_span_avx2(t, x0, n, fy, smooth, ops.rgba8, o);
    if constexpr (Simd == 1) smooth_span_sse2(t, x0, n, fy, smooth, ops.rgba8, o);
    const bool converted = Simd != 0 && smooth; // col (and u8 for rgba8) are done
    float fx[kChunk];
    // With a fragment shader the varyings fill whole groups of eight (shade_span's padding), so every lane it reads
    // is a value.
    const int lanes = fragment ? (n + 7) & ~7 : n;
    if (fragment || !converted)
        for (int j = 0; j < lanes; ++j) fx[j] = static_cast<float>(x0 + j);
    if constexpr (Simd == 0)
        for (int j = 0; j < n; ++j) z24[j] = z24_from_z(eval<Fused>(t.cz, fx[j], fy));

    if (fragment) {
        float oow[kChunk];
        for (int j = 0; j < lanes; ++j) oow[j] = 1.0f / eval<Fused>(t.cw, fx[j], fy);
        float var[kVaryings][kChunk];
        for (int k = 0; k < kVaryings; ++k)
            for (int j = 0; j < lanes; ++j) var[k][j] = eval<Fused>(t.cv[k], fx[j], fy) * oow[j];
        const float* varying[kVaryings];
        for (int k = 0; k < kVaryings; ++k) varying[k] = var[k];
        float* const rgba[4] = {col[0], col[1], col[2], col[3]};
        fragment->shade_span(varying, n, t.front, rgba); // arrays of kChunk, a multiple of 8
    } else if (t.flatshade) {
        glm::vec4 out = t.flat[0];
        if (t.nsets > 1) {
            out.r = out.r + t.flat[1].r;
            out.g = out.g + t.flat[1].g;
            out.b = out.b + t.flat[1].b;
        }
        for (int ch = 0; ch < 4; ++ch)
            for (int j = 0; j < n; ++j) col[ch][j] = out[ch];
    } else if (!converted) {
        float oow[kChunk];
        for (int j = 0; j < n; ++j) oow[j] = 1.0f / eval<Fused>(t.cw, fx[j], fy); // lp_build_rcp: a correctly rounded division
        for (int ch = 0; ch < 4; ++ch)
            for (int j = 0; j < n; ++j) col[ch][j] = eval<Fused>(t.cc[0][ch], fx[j], fy) * oow[j];
        if (t.nsets > 1) {
            // Fixed-function colour sum: primary + secondary, RGB only, unclamped.
            for (int ch = 0; ch < 3; ++ch)
                for (int j = 0; j < n; ++j) col[ch][j] = col[ch][j] + eval<Fused>(t.cc[1][ch], fx[j], fy) * oow[j];
        }
    }

    if (ops.rgba8 && !converted)
        for (int ch = 0; ch < 4; ++ch)
            for (int j = 0; j < n; ++j) u8[ch][j] = unorm8_llvmpipe(col[ch][j]);
    // Eight pixels at a time where the state allows (AVX2), pixels first..n-1 one by one.
    int first = 0;
    if constexpr (Simd == 2) {
        const std::uint8_t* const planes[4] = {u8[0], u8[1], u8[2], u8[3]};
        const float* const fplanes[4] = {col[0], col[1], col[2], col[3]};
        first = write_span_avx2(ops, i0, n, z24, planes, fplanes);
        if (first == n) return;
    }
    const std::size_t at = i0 + static_cast<std::size_t>(first);
    if (ops.rgba8) {
        const std::uint8_t* const planes[4] = {u8[0] + first, u8[1] + first, u8[2] + first, u8[3] + first};
        if (write_span_rgba8(ops, at, n - first, z24 + first, planes)) return;
        for (int j = first; j < n; ++j) {
            const std::size_t i = i0 + static_cast<std::size_t>(j);
            if (!fragment_tests(ops, i, z24[j])) continue;
            const std::uint8_t rgba[4] = {u8[0][j], u8[1][j], u8[2][j], u8[3][j]};
            store_rgba8(ops, i, rgba);
        }
    } else {
        const float* const planes[4] = {col[0] + first, col[1] + first, col[2] + first, col[3] + first};
        if (write_span_rgba32f(ops, at, n - first, z24 + first, planes)) return;
        for (int j = first; j < n; ++j) {
            const std::size_t i = i0 + static_cast<std::size_t>(j);
            if (!fragment_tests(ops, i, z24[j])) continue;
            const float rgba[4] = {col[0][j], col[1][j], col[2][j], col[3][j]};
            store_rgba32f(ops, i, rgba);
        }
    }
}

// The pixel loop: exact integer edge functions stepped per pixel (the same int64 values as
// c + (dcdy*y - dcdx*x) * FIXED_ONE, in wrapping arithmetic), covered runs shaded together.
template <bool Fused, int Simd>
[[gnu::always_inline]] inline void rasterize(const DrawContext& dc, const Triangle& t) {
    using U = std::uint64_t;
    U step[3];
    for (int e = 0; e < 3; ++e) step[e] = U(0) - (U(t.plane[e].dcdx) << kFixedOrder);
    for (int py = t.by0; py <= t.by1; ++py) {
        U v[3];
        for (int e = 0; e < 3; ++e)
            v[e] = U(t.plane[e].c) + ((U(t.plane[e].dcdy) * U(std::int64_t(py)) -
                                       U(t.plane[e].dcdx) * U(std::int64_t(t.bx0))) << kFixedOrder);
        if (t.convex) {
            // Without wrap-around every edge function is linear in x, so the covered pixels of a row
            // are one run: find its ends with the exact tests.
            int px = t.bx0;
            while (px <= t.bx1 && !(std::int64_t(v[0]) > 0 && std::int64_t(v[1]) > 0 && std::int64_t(v[2]) > 0)) {
                for (int e = 0; e < 3; ++e) v[e] += step[e];
                ++px;
            }
            const int run = px;
            while (px <= t.bx1 && std::int64_t(v[0]) > 0 && std::int64_t(v[1]) > 0 && std::int64_t(v[2]) > 0) {
                for (int e = 0; e < 3; ++e) v[e] += step[e];
                ++px;
            }
            for (int x0 = run; x0 < px; x0 += kChunk) shade_span<Fused, Simd>(dc, t, x0, std::min(kChunk, px - x0), py);
            continue;
        }
        int run = -1; // first pixel of the current covered run
        for (int px = t.bx0; px <= t.bx1; ++px) {
            const bool inside = std::int64_t(v[0]) > 0 && std::int64_t(v[1]) > 0 && std::int64_t(v[2]) > 0;
            for (int e = 0; e < 3; ++e) v[e] += step[e];
            if (inside) {
                if (run < 0) run = px;
                if (px - run + 1 == kChunk) {
                    shade_span<Fused, Simd>(dc, t, run, kChunk, py);
                    run = -1;
                }
            } else if (run >= 0) {
                shade_span<Fused, Simd>(dc, t, run, px - run, py);
                run = -1;
            }
        }
        if (run >= 0) shade_span<Fused, Simd>(dc, t, run, t.bx1 + 1 - run, py);
    }
}

// Hardware FMA (the only variant that runs fused where the CPU has FMA and AVX2), and AVX2 for the
// edge functions: four pixels' values at once in int64 lanes (the same wrapping sums and signed tests
// as rasterize's scalar loop, stepped by x and, row to row, by y), each row's coverage as bit masks of
// up to 64 pixels whose runs are shaded.
[[gnu::target("avx2,fma")]] void rasterize_fma(const DrawContext& dc, const Triangle& t) {
    using U = std::uint64_t;
    __m256i row[3], step4[3], down[3];
    for (int e = 0; e < 3; ++e) {
        const U step = U(0) - (U(t.plane[e].dcdx) << kFixedOrder);
        const U v = U(t.plane[e].c) + ((U(t.plane[e].dcdy) * U(std::int64_t(t.by0)) -
                                        U(t.plane[e].dcdx) * U(std::int64_t(t.bx0))) << kFixedOrder);
        row[e] = _mm256_setr_epi64x(std::int64_t(v), std::int64_t(v + step), std::int64_t(v + 2 * step),
                                    std::int64_t(v + 3 * step));
        step4[e] = _mm256_set1_epi64x(std::int64_t(4 * step));
        down[e] = _mm256_set1_epi64x(std::int64_t(U(t.plane[e].dcdy) << kFixedOrder));
    }
    const __m256i zero = _mm256_setzero_si256();
    for (int py = t.by0; py <= t.by1; ++py) {
        __m256i ve[3] = {row[0], row[1], row[2]};
        for (int base = t.bx0; base <= t.bx1; base += 64) {
            const int count = std::min(64, t.bx1 + 1 - base);
            std::uint64_t mask = 0;
            for (int k = 0; k < count; k += 4) {
                const __m256i inside = _mm256_and_si256(
                    _mm256_and_si256(_mm256_cmpgt_epi64(ve[0], zero), _mm256_cmpgt_epi64(ve[1], zero)),
                    _mm256_cmpgt_epi64(ve[2], zero));
                mask |= std::uint64_t(_mm256_movemask_pd(_mm256_castsi256_pd(inside))) << k;
                for (int e = 0; e < 3; ++e) ve[e] = _mm256_add_epi64(ve[e], step4[e]);
            }
            if (count < 64) mask &= (std::uint64_t(1) << count) - 1;
            while (mask) {
                const int first = __builtin_ctzll(mask);
                const std::uint64_t gaps = ~(mask >> first);
                const int length = gaps ? __builtin_ctzll(gaps) : 64 - first;
                shade_span<true, 2>(dc, t, base + first, length, py);
                if (first + length >= 64) break;
                mask &= ~std::uint64_t(0) << (first + length);
            }
        }
        for (int e = 0; e < 3; ++e) row[e] = _mm256_add_epi64(row[e], down[e]);
    }
}
} // namespace

// shim:fast's triangle as its pixel loop reads it: the edge functions at the first pixel of the pixel rectangle
// (inclusive, y down) and their steps a pixel right and a row down, each an exact int32 whose every value over the
// rectangle padded to whole blocks of sixteen (and one step past) stays below 2^30 in magnitude; llvmpipe's depth
// plane; the colour planes, a channel per lane, the colour sum's two added into one, in the loop's units (255 for
// rgba8).
struct FastTriangle {
    std::int32_t base[4], step_x[4], step_y[4]; // three edges (lane 3: unused, for four-lane stores)
    int bx0, bx1, by0, by1;
    Coef cz;
    Coef4 color;
};

namespace {

#pragma GCC push_options
#pragma GCC target("avx2,fma") // the lambdas', too
// Eight lanes of AVX2 for walk_blocks: a mask is all ones in a covered lane.
struct Lanes8 {
    using Int = __m256i;
    using Float = __m256;
    using Mask = __m256i;
    static constexpr int kWidth = 8;
    static Int lane() { return _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7); }
    static Int splat(std::int32_t v) { return _mm256_set1_epi32(v); }
    static Int add(Int a, Int b) { return _mm256_add_epi32(a, b); }
    static Int lane_times(std::int32_t step) { return _mm256_mullo_epi32(lane(), splat(step)); }
    static Float columns(int x0) { return _mm256_cvtepi32_ps(add(splat(x0), lane())); }
    static Float splat_f(float v) { return _mm256_set1_ps(v); }
    static Float add_f(Float a, Float b) { return _mm256_add_ps(a, b); }
    static Float madd_f(Float a, Float b, Float c) { return _mm256_fmadd_ps(a, b, c); }
    static Mask inside(const Int (&ve)[3]) {
        const Int zero = _mm256_setzero_si256();
        const Int two = _mm256_and_si256(_mm256_cmpgt_epi32(ve[0], zero), _mm256_cmpgt_epi32(ve[1], zero));
        return _mm256_and_si256(two, _mm256_cmpgt_epi32(ve[2], zero));
    }
    static Mask first_lanes(int n) { return _mm256_cmpgt_epi32(splat(n), lane()); }
    static Mask both(Mask a, Mask b) { return _mm256_and_si256(a, b); }
    static bool none(Mask m) { return _mm256_testz_si256(m, m); }
};
namespace lanes8 {
#include "rs_fast_walk.h"
} // namespace lanes8

// shim:fast's raster, for a triangle whose colours are planes, in a state the AVX2 span writer handles. The coverage
// is llvmpipe's, bit for bit: the same edge functions, in int32 lanes. So is the depth: llvmpipe's fused plane and
// unorm24 rounding. The colours trade: one fma per channel and eight pixels from a per-row base; into rgba8 the
// planes are of 255 * colour, rounded by cvtps2dq and saturated by the packs (NaN to 0 as llvmpipe). Eight pixels per
// step from the triangle's first column, covered or not (walk_blocks; no run search, no span buffers). Compiled per
// depth function (Func: GL_LESS, GL_LEQUAL, or GL_ALWAYS for any state without a depth test) and for the stencil
// replaced where the depth test passes (ReplaceStencil) or kept.
template <bool Rgba8, GLenum Func, bool ReplaceStencil>
void fast_loop(const FragmentOps& f, const FastTriangle& t) {
    // Locals: stores through the planes could alias f, which would be read again per block.
    std::uint32_t* const depth_plane = f.depth_plane;
    std::uint8_t* const stencil_plane = f.stencil_plane;
    std::uint8_t* const color8 = f.color8;
    float* const color32f = f.color32f;
    const bool write_z = f.depth && f.depth_write;
    const std::size_t pixels = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
    // The eight pixels from storage index i whose lanes `inside` sets, at columns fx, of colours row + dadx * fx (row:
    // the colour planes' a0 + dady * y): depth, stencil and colour.
    const auto shade_block = [&](std::size_t i, __m256i inside, __m256 fx, __m256 fy, const __m256 (&row)[4])
        [[gnu::always_inline]] {
        const __m256i z24 = z24_lanes(t.cz, fx, fy);
        int* depth = reinterpret_cast<int*>(depth_plane + i);
        __m256i pass = inside;
        if constexpr (Func != GL_ALWAYS) { // unorm24 values: the signed compare is the unsigned one
            pass = _mm256_and_si256(pass, depth_passes(Func, z24, _mm256_maskload_epi32(depth, inside)));
        }
        if (write_z) _mm256_maskstore_epi32(depth, pass, z24);
        const int bits = _mm256_movemask_ps(_mm256_castsi256_ps(pass));
        if (bits == 0) return;
        if constexpr (ReplaceStencil) {
            const auto keep = static_cast<std::uint8_t>(~f.write_mask);
            const auto put = static_cast<std::uint8_t>(f.ref & f.write_mask);
            std::uint8_t* stencil = stencil_plane + i;
            if (i + 8 <= pixels) { // eight bytes at once
                const std::uint64_t bytes = 0x0101010101010101;
                replace_stencil8(stencil, bits, bytes * keep, bytes * put);
            } else {
                for (int m = bits; m; m &= m - 1) {
                    std::uint8_t& s1 = stencil[__builtin_ctz(m)];
                    s1 = static_cast<std::uint8_t>((s1 & keep) | put);
                }
            }
        }
        __m256 v[4];
        for (int ch = 0; ch < 4; ++ch) v[ch] = _mm256_fmadd_ps(_mm256_set1_ps(t.color.dadx[ch]), fx, row[ch]);
        if constexpr (Rgba8) {
            __m256i u[4];
            // minps(255, NaN) is NaN, which cvtps2dq makes INT32_MIN and the packs 0 (llvmpipe's NaN to 0).
            for (int ch = 0; ch < 4; ++ch) u[ch] = _mm256_cvtps_epi32(_mm256_min_ps(_mm256_set1_ps(255.0f), v[ch]));
            const __m256i rg = _mm256_packs_epi32(u[0], u[1]), ba = _mm256_packs_epi32(u[2], u[3]);
            // Bytes r0..r3 g0..g3 b0..b3 a0..a3 of each 128-bit half to four RGBA pixels.
            const __m256i to_pixels =
                _mm256_broadcastsi128_si256(_mm_setr_epi8(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15));
            const __m256i bytes = _mm256_shuffle_epi8(_mm256_packus_epi16(rg, ba), to_pixels);
            _mm256_maskstore_epi32(reinterpret_cast<int*>(color8 + i * 4), pass, bytes);
        } else {
            store_float_pixels(color32f + i * 4, pass, v);
        }
    };
    lanes8::walk_blocks<Lanes8>(f, t, shade_block);
}
#pragma GCC pop_options

// fast_loop sixteen pixels per step, on CPUs with AVX-512 (Arithmetic::avx512): the same edge functions, depth,
// colours and stores pixel for pixel, in 512-bit lanes under mask registers (masked loads and stores of whole
// blocks; the stencil's bytes, too, so no bound on the plane's end is needed). One block per row for triangles up to
// sixteen pixels wide.
#pragma GCC push_options
#pragma GCC target("avx2,fma,bmi2,avx512f,avx512vl,avx512bw,avx512dq")
// GCC 12's AVX-512 intrinsics pass an undefined vector as their merge source (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Sixteen lanes of AVX-512 for walk_blocks: a mask register's bit per covered lane.
struct Lanes16 {
    using Int = __m512i;
    using Float = __m512;
    using Mask = __mmask16;
    static constexpr int kWidth = 16;
    static Int lane() { return _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }
    static Int splat(std::int32_t v) { return _mm512_set1_epi32(v); }
    static Int add(Int a, Int b) { return _mm512_add_epi32(a, b); }
    static Int lane_times(std::int32_t step) { return _mm512_mullo_epi32(lane(), splat(step)); }
    static Float columns(int x0) { return _mm512_cvtepi32_ps(add(splat(x0), lane())); }
    static Float splat_f(float v) { return _mm512_set1_ps(v); }
    static Float add_f(Float a, Float b) { return _mm512_add_ps(a, b); }
    static Float madd_f(Float a, Float b, Float c) { return _mm512_fmadd_ps(a, b, c); }
    static Mask inside(const Int (&ve)[3]) {
        const Int zero = _mm512_setzero_si512();
        const Mask k = _mm512_mask_cmpgt_epi32_mask(_mm512_cmpgt_epi32_mask(ve[0], zero), ve[1], zero);
        return _mm512_mask_cmpgt_epi32_mask(k, ve[2], zero);
    }
    static Mask first_lanes(int n) { return static_cast<Mask>((1u << n) - 1); } // 1 <= n <= 16
    static Mask both(Mask a, Mask b) { return static_cast<Mask>(a & b); }
    static bool none(Mask m) { return m == 0; }
};
namespace lanes16 {
#include "rs_fast_walk.h"
} // namespace lanes16

template <bool Rgba8, GLenum Func, bool ReplaceStencil>
void fast_loop16(const FragmentOps& f, const FastTriangle& t) {
    std::uint32_t* const depth_plane = f.depth_plane;
    std::uint8_t* const stencil_plane = f.stencil_plane;
    std::uint8_t* const color8 = f.color8;
    float* const color32f = f.color32f;
    const bool write_z = f.depth && f.depth_write;
    const auto shade_block = [&](std::size_t i, __mmask16 inside, __m512 fx, __m512 fy, const __m512 (&row)[4]) {
        // z24_lanes in sixteen lanes: the same operations.
        const __m512 z = _mm512_fmadd_ps(_mm512_set1_ps(t.cz.dady), fy,
                                         _mm512_fmadd_ps(_mm512_set1_ps(t.cz.dadx), fx, _mm512_set1_ps(t.cz.a0)));
        const __m512 scaled = _mm512_mul_ps(_mm512_min_ps(_mm512_set1_ps(1.0f), z), _mm512_set1_ps(16777215.0f));
        const __m512i z24 = _mm512_cvtps_epi32(_mm512_max_ps(scaled, _mm512_setzero_ps()));
        std::uint32_t* depth = depth_plane + i;
        __mmask16 pass = inside;
        if constexpr (Func != GL_ALWAYS) { // unorm24 values: the signed compare is the unsigned one
            const __m512i d = _mm512_maskz_loadu_epi32(inside, depth);
            pass = Func == GL_LESS ? _mm512_mask_cmpgt_epi32_mask(inside, d, z24)
                                   : _mm512_mask_cmpge_epi32_mask(inside, d, z24);
        }
        if (write_z) _mm512_mask_storeu_epi32(depth, pass, z24);
        if (pass == 0) return;
        if constexpr (ReplaceStencil) {
            const __m128i s = _mm_maskz_loadu_epi8(pass, stencil_plane + i);
            const __m128i keep = _mm_set1_epi8(static_cast<char>(~f.write_mask));
            const __m128i put = _mm_set1_epi8(static_cast<char>(f.ref & f.write_mask));
            _mm_mask_storeu_epi8(stencil_plane + i, pass, _mm_or_si128(_mm_and_si128(s, keep), put));
        }
        __m512 v[4];
        for (int ch = 0; ch < 4; ++ch) v[ch] = _mm512_fmadd_ps(_mm512_set1_ps(t.color.dadx[ch]), fx, row[ch]);
        if constexpr (Rgba8) {
            __m512i u[4];
            for (int ch = 0; ch < 4; ++ch) u[ch] = _mm512_cvtps_epi32(_mm512_min_ps(_mm512_set1_ps(255.0f), v[ch]));
            const __m512i rg = _mm512_packs_epi32(u[0], u[1]), ba = _mm512_packs_epi32(u[2], u[3]);
            const __m512i to_pixels =
                _mm512_broadcast_i32x4(_mm_setr_epi8(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15));
            const __m512i bytes = _mm512_shuffle_epi8(_mm512_packus_epi16(rg, ba), to_pixels);
            _mm512_mask_storeu_epi32(color8 + i * 4, pass, bytes);
        } else {
            // Per 128-bit lane j: pixel 4j + k in p[k]; then a 4x4 transpose of the lanes to pixels 4m..4m+3 per store.
            const __m512 rg_lo = _mm512_unpacklo_ps(v[0], v[1]), rg_hi = _mm512_unpackhi_ps(v[0], v[1]);
            const __m512 ba_lo = _mm512_unpacklo_ps(v[2], v[3]), ba_hi = _mm512_unpackhi_ps(v[2], v[3]);
            const __m512 p0 = _mm512_shuffle_ps(rg_lo, ba_lo, 0x44), p1 = _mm512_shuffle_ps(rg_lo, ba_lo, 0xee);
            const __m512 p2 = _mm512_shuffle_ps(rg_hi, ba_hi, 0x44), p3 = _mm512_shuffle_ps(rg_hi, ba_hi, 0xee);
            const __m512 t0 = _mm512_shuffle_f32x4(p0, p1, 0x44), t1 = _mm512_shuffle_f32x4(p2, p3, 0x44);
            const __m512 t2 = _mm512_shuffle_f32x4(p0, p1, 0xee), t3 = _mm512_shuffle_f32x4(p2, p3, 0xee);
            const __m512 pixels[4] = {_mm512_shuffle_f32x4(t0, t1, 0x88), _mm512_shuffle_f32x4(t0, t1, 0xdd),
                                      _mm512_shuffle_f32x4(t2, t3, 0x88), _mm512_shuffle_f32x4(t2, t3, 0xdd)};
            for (int m = 0; m < 4; ++m) {
                // The four pixels' bits, each to its four floats.
                const unsigned bits = (pass >> (4 * m)) & 15u;
                const auto k = static_cast<__mmask16>(_pdep_u32(bits, 0x1111u) * 15u);
                _mm512_mask_storeu_ps(color32f + (i + 4 * m) * 4, k, pixels[m]);
            }
        }
    };
    lanes16::walk_blocks<Lanes16>(f, t, shade_block);
}
#pragma GCC diagnostic pop
#pragma GCC pop_options

template <bool Rgba8, GLenum Func> FastLoop fast_loop_stencil(const FragmentOps& ops, bool avx512) {
    const bool replace = ops.stencil && ops.stencil_depth_pass == GL_REPLACE;
    if (avx512) return replace ? fast_loop16<Rgba8, Func, true> : fast_loop16<Rgba8, Func, false>;
    return replace ? fast_loop<Rgba8, Func, true> : fast_loop<Rgba8, Func, false>;
}
template <bool Rgba8> FastLoop fast_loop_depth(const FragmentOps& ops, bool avx512) {
    switch (ops.depth ? ops.depth_func : GL_ALWAYS) {
    case GL_LESS: return fast_loop_stencil<Rgba8, GL_LESS>(ops, avx512);
    case GL_LEQUAL: return fast_loop_stencil<Rgba8, GL_LEQUAL>(ops, avx512);
    default: return fast_loop_stencil<Rgba8, GL_ALWAYS>(ops, avx512);
    }
}

// The shared terms of the attributes' planes (lp_state_setup.c init_args), on the unsnapped float positions.
[[gnu::always_inline]] inline Setup attribute_setup(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2) {
    // The scalar operations in lanes x and y: d01 = v0 - v1, d20 = v2 - v0, e - f = dx01 * dy20 - dy01 * dx20,
    // ooa = 1 / (e - f), then d01 * ooa, d20 * ooa and v0 - 0.5.
    const __m128 w0 = _mm_loadu_ps(&v0.win.x), w1 = _mm_loadu_ps(&v1.win.x), w2 = _mm_loadu_ps(&v2.win.x);
    const __m128 d01 = _mm_sub_ps(w0, w1), d20 = _mm_sub_ps(w2, w0);
    const __m128 ef = _mm_mul_ps(d01, _mm_shuffle_ps(d20, d20, _MM_SHUFFLE(3, 2, 0, 1))); // (e, f)
    const __m128 ooa = _mm_div_ss(_mm_set_ss(1.0f), _mm_sub_ss(ef, _mm_shuffle_ps(ef, ef, _MM_SHUFFLE(1, 1, 1, 1))));
    const __m128 ooa4 = _mm_shuffle_ps(ooa, ooa, 0);
    alignas(16) float c0[4], o01[4], o20[4];
    _mm_store_ps(c0, _mm_sub_ps(w0, _mm_set1_ps(0.5f)));
    _mm_store_ps(o01, _mm_mul_ps(d01, ooa4));
    _mm_store_ps(o20, _mm_mul_ps(d20, ooa4));
    Setup s;
    s.x0_center = c0[0], s.y0_center = c0[1];
    s.dx01_ooa = o01[0], s.dy01_ooa = o01[1], s.dx20_ooa = o20[0], s.dy20_ooa = o20[1];
    return s;
}

// shim:fast's colour planes (FastTriangle::color) from the vertices' colours of `face`, four channels at once: nsets
// colour sets (2: primary and secondary), constant from the provoking vertex v2 when flat.
[[gnu::always_inline]] inline Coef4 fast_color_planes(const DrawContext& dc, const Setup& s, const ClipVertex& v0,
                                                     const ClipVertex& v1, const ClipVertex& v2, int face, int nsets,
                                                     bool flat) {
    const auto planes = [&](int k) -> Coef4 {
        const __m128 c2 = _mm_loadu_ps(&v2.color[face][k][0]);
        if (flat) return {c2, _mm_setzero_ps(), _mm_setzero_ps()}; // emit_constant_coef from the provoking vertex
        return s.linear4(_mm_loadu_ps(&v0.color[face][k][0]), _mm_loadu_ps(&v1.color[face][k][0]), c2);
    };
    Coef4 p = planes(0);
    if (nsets > 1) { // the secondary colour added to red, green and blue (alpha kept as it is, not plus 0)
        const Coef4 secondary = planes(1);
        const __m128 rgb = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
        const auto plus = [&](__m128 a, __m128 b) {
            return _mm_or_ps(_mm_and_ps(rgb, _mm_add_ps(a, b)), _mm_andnot_ps(rgb, a));
        };
        p = {plus(p.a0, secondary.a0), plus(p.dadx, secondary.dadx), plus(p.dady, secondary.dady)};
    }
    const __m128 unit = _mm_set1_ps(dc.ops.rgba8 ? 255.0f : 1.0f); // rgba8: planes of 255 * colour
    return {_mm_mul_ps(p.a0, unit), _mm_mul_ps(p.dadx, unit), _mm_mul_ps(p.dady, unit)};
}

// Which colours a triangle reads: the back face's under two-sided lighting, and how many sets (colour sum: 2).
int color_face(const RasterState& st, bool front) { return (st.two_side && !front && !st.fragment) ? 1 : 0; }
int color_sets(const RasterState& st) { return (st.color_sum && !st.fragment) ? 2 : 1; }

// The general setup's triangle through shim:fast's loop: its edge functions at the pixel rectangle's first pixel and
// their steps, if every value the loop forms is within 2^30 of 0 (they are linear, so a bound per function decides);
// false, drawing nothing, where one is not.
bool rasterize_fast_planes(const DrawContext& dc, const Triangle& t, const Setup& s, const ClipVertex& v0,
                           const ClipVertex& v1, const ClipVertex& v2, int face) {
    FastTriangle ft;
    const int padded = (t.bx1 - t.bx0 + 1 + 15) & ~15; // whole blocks of sixteen (fast_loop16), or of eight
    const std::int64_t rows = t.by1 - t.by0;
    for (int e = 0; e < 3; ++e) {
        const std::int64_t step_x = -(t.plane[e].dcdx * kFixedOne32), step_y = t.plane[e].dcdy * kFixedOne32;
        const std::int64_t base = t.plane[e].c + (t.plane[e].dcdy * t.by0 - t.plane[e].dcdx * t.bx0) * kFixedOne32;
        // Every value the loop forms (pixels of the padded rectangle, one step past its last block and row, the
        // lane offsets) is within this bound of 0: below 2^30, int32 sums of them are exact.
        const std::int64_t bound = std::abs(base) + std::abs(step_x) * padded + std::abs(step_y) * (rows + 1);
        if (bound >= (std::int64_t(1) << 30)) return false;
        ft.base[e] = static_cast<std::int32_t>(base);
        ft.step_x[e] = static_cast<std::int32_t>(step_x);
        ft.step_y[e] = static_cast<std::int32_t>(step_y);
    }
    ft.bx0 = t.bx0, ft.bx1 = t.bx1, ft.by0 = t.by0, ft.by1 = t.by1;
    ft.cz = t.cz;
    ft.color = fast_color_planes(dc, s, v0, v1, v2, face, t.nsets, t.flatshade);
    dc.fast_loop(dc.ops, ft);
    return true;
}

// Below this extent in fixed point (32 pixels) either way, every edge function over a triangle's pixel rectangle
// padded to blocks of sixteen is below 2^29 in magnitude: at most |dcdx| (2 x extent + 17 pixels) + |dcdy| (2 y extent
// + 2 pixels) in 1/256 px, each slope and extent below 2^13.
constexpr std::int64_t kSmallExtent = std::int64_t(32) << kFixedOrder;

// shim:fast's setup of a triangle under kSmallExtent each way (the fine meshes' triangles), branch-free in SSE lanes:
// the same snapping, area, facing, culling, pixel rectangle and fill rule as setup_triangle_llvmpipe, the edge
// functions formed in int32 straight from the vertices relative to the rectangle's first pixel (the same values as
// its int64 planes, with no bound to check), the same float operations for the depth and colour planes. False, doing
// nothing, for a larger triangle.
[[gnu::target("avx2,fma")]] bool setup_small_fast(const DrawContext& dc, const ClipVertex& in0, const ClipVertex& in1,
                                                  const ClipVertex& in2) {
    // Window positions (x, y, z, 1/w), and x, y snapped as snap() does: (v - 0.5) * 256, cvtps2dq.
    const __m128 w0 = _mm_loadu_ps(&in0.win.x), w1 = _mm_loadu_ps(&in1.win.x);
    const __m128 w2 = _mm_loadu_ps(&in2.win.x);
    const __m128 half = _mm_set1_ps(0.5f);
    const auto fixed = [&](__m128 w) {
        return _mm_cvtps_epi32(_mm_mul_ps(_mm_sub_ps(w, half), _mm_set1_ps(kFixedOne)));
    };
    __m128i s0 = fixed(w0), s1 = fixed(w1);
    const __m128i s2 = fixed(w2);
    // Lanes 0, 1: x and y of the rectangle's corners; their difference, wrapped, as unsigned below the extent.
    const __m128i lo = _mm_min_epi32(_mm_min_epi32(s0, s1), s2), hi = _mm_max_epi32(_mm_max_epi32(s0, s1), s2);
    const __m128i limit = _mm_set1_epi32(static_cast<std::int32_t>(kSmallExtent));
    const __m128i extent = _mm_sub_epi32(hi, lo);
    if (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_min_epu32(extent, limit), limit))) & 3) return false;
    // x0 x1 x2 and y0 y1 y2 in lanes 0..2, and the edges' differences (dcdy: x_i - x_i+1; dcdx: y_i - y_i+1).
    const auto coords = [](__m128i a, __m128i b, __m128i c, __m128i& x, __m128i& y) {
        const __m128i ab = _mm_unpacklo_epi32(a, b), cc = _mm_shuffle_epi32(c, _MM_SHUFFLE(1, 1, 0, 0));
        x = _mm_unpacklo_epi64(ab, cc);
        y = _mm_unpackhi_epi64(ab, cc);
    };
    const auto next = [](__m128i v) { return _mm_shuffle_epi32(v, _MM_SHUFFLE(3, 0, 2, 1)); };
    __m128i x, y;
    coords(s0, s1, s2, x, y);
    __m128i dcdy = _mm_sub_epi32(x, next(x)), dcdx = _mm_sub_epi32(y, next(y));
    // (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1): differences below 2^13, exact in int32.
    const __m128i products = _mm_mullo_epi32(dcdy, _mm_shuffle_epi32(dcdx, _MM_SHUFFLE(3, 0, 1, 2)));
    const std::int32_t area = _mm_cvtsi128_si32(products) - _mm_extract_epi32(products, 2);
    if (area == 0) return true;
    const bool front = is_front(dc.state, area > 0);
    if (is_culled(dc.state, front)) return true;
    const ClipVertex* v0 = &in0;
    const ClipVertex* v1 = &in1;
    if (area < 0) { // rotate_fixed_position_01, as setup_triangle_llvmpipe
        std::swap(v0, v1);
        std::swap(s0, s1);
        coords(s0, s1, s2, x, y);
        dcdy = _mm_sub_epi32(x, next(x));
        dcdx = _mm_sub_epi32(y, next(y));
    }
    // The pixel rectangle: ((min + 255) >> 8, (max + 255 | 256) >> 8) within the clip rectangle. A sum that wraps
    // (a coordinate within 256 of 2^31) leaves it empty, as the exact sums do.
    __m128i first = _mm_srai_epi32(_mm_add_epi32(lo, _mm_set1_epi32(255)), kFixedOrder);
    __m128i last = _mm_srai_epi32(_mm_add_epi32(hi, _mm_setr_epi32(255, 256, 0, 0)), kFixedOrder);
    first = _mm_max_epi32(first, _mm_setr_epi32(dc.clip_x0, dc.clip_y0, 0, 0));
    last = _mm_min_epi32(last, _mm_setr_epi32(dc.clip_x1 - 1, dc.clip_y1 - 1, 0, 0));
    if (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(first, last))) & 3) return true;
    FastTriangle t;
    t.bx0 = _mm_cvtsi128_si32(first), t.by0 = _mm_extract_epi32(first, 1);
    t.bx1 = _mm_cvtsi128_si32(last), t.by1 = _mm_extract_epi32(last, 1);
    // c + dcdy * y - dcdx * x at the first pixel, c = dcdx * x_i - dcdy * y_i, + 1 on the fill rule's own edges
    // (dcdx < 0, or dcdx == 0 and dcdy < 0); every vertex lies within the extent of the first pixel.
    const __m128i origin = _mm_slli_epi32(first, kFixedOrder);
    const __m128i ox = _mm_shuffle_epi32(origin, 0), oy = _mm_shuffle_epi32(origin, _MM_SHUFFLE(1, 1, 1, 1));
    const __m128i zero = _mm_setzero_si128();
    const __m128i own = _mm_or_si128(_mm_cmpgt_epi32(zero, dcdx),
                                     _mm_and_si128(_mm_cmpeq_epi32(dcdx, zero), _mm_cmpgt_epi32(zero, dcdy)));
    const __m128i base = _mm_sub_epi32(_mm_sub_epi32(_mm_mullo_epi32(dcdx, _mm_sub_epi32(x, ox)),
                                                     _mm_mullo_epi32(dcdy, _mm_sub_epi32(y, oy))), own);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(t.base), base);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(t.step_x), _mm_slli_epi32(_mm_sub_epi32(zero, dcdx), kFixedOrder));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(t.step_y), _mm_slli_epi32(dcdy, kFixedOrder));
    const Setup s = attribute_setup(*v0, *v1, in2);
    t.cz = s.linear(v0->win.z, v1->win.z, in2.win.z);
    t.color = fast_color_planes(dc, s, *v0, *v1, in2, color_face(dc.state, front), color_sets(dc.state),
                                dc.state.flat);
    dc.fast_loop(dc.ops, t);
    return true;
}

// Fused through libm's fmaf, where the CPU lacks FMA.
void rasterize_fused_libm(const DrawContext& dc, const Triangle& t) { rasterize<true, 0>(dc, t); }
void rasterize_unfused(const DrawContext& dc, const Triangle& t) { rasterize<false, 1>(dc, t); }

} // namespace

FastLoop fast_loop_for(const DrawContext& dc) {
    const Arithmetic& a = dc.arithmetic;
    if (a.profile != Profile::fast || dc.state.fragment || !a.fma || !a.cpu.avx2_fma() || !dc.ops.span_simd)
        return nullptr;
    const bool avx512 = a.avx512 && a.cpu.avx512();
    return dc.ops.rgba8 ? fast_loop_depth<true>(dc.ops, avx512) : fast_loop_depth<false>(dc.ops, avx512);
}

void setup_triangle_llvmpipe(const DrawContext& dc, const ClipVertex& in0, const ClipVertex& in1,
                             const ClipVertex& in2) {
    if (dc.fast_loop && setup_small_fast(dc, in0, in1, in2)) return;
    const ClipVertex* v0 = &in0;
    const ClipVertex* v1 = &in1;
    const ClipVertex* v2 = &in2;
    std::int32_t x[3] = {snap(v0->win.x), snap(v1->win.x), snap(v2->win.x)};
    std::int32_t y[3] = {snap(v0->win.y), snap(v1->win.y), snap(v2->win.y)};
    std::int64_t area = std::int64_t(x[0] - x[1]) * (y[2] - y[0]) - std::int64_t(x[2] - x[0]) * (y[0] - y[1]);
    if (area == 0) return; // zero area in fixed point: dropped

    // In window y-down coordinates a positive fixed-point area is counter-clockwise in GL's y-up
    // window space.
    const bool ccw = area > 0;
    const bool front = is_front(dc.state, ccw);
    if (is_culled(dc.state, front)) return;
    if (area < 0) {
        // triangle_both with the last vertex provoking: rotate_fixed_position_01, (v1, v0, v2).
        std::swap(v0, v1);
        std::swap(x[0], x[1]);
        std::swap(y[0], y[1]);
    }

    // Edge planes (do_triangle_ccw), in window y-down fixed point.
    Triangle t;
    Plane* plane = t.plane;
    const std::int32_t dcdy_[3] = {x[0] - x[1], x[1] - x[2], x[2] - x[0]};
    const std::int32_t dcdx_[3] = {y[0] - y[1], y[1] - y[2], y[2] - y[0]};
    for (int i = 0; i < 3; ++i) {
        Plane& p = plane[i];
        p.dcdx = dcdx_[i];
        p.dcdy = dcdy_[i];
        p.c = p.dcdx * x[i] - p.dcdy * y[i];
        // Fill rule: GL's window-system framebuffers rasterize with the bottom-left convention
        // in y-down space (bottom_edge_rule): left edges (dcdx < 0) and, for horizontal edges,
        // bottom edges (dcdy < 0) own the pixels exactly on them.
        if (p.dcdx < 0 || (p.dcdx == 0 && p.dcdy < 0)) p.c += 1;
    }

    // Pixel bounding box (inclusive), clipped to the framebuffer/scissor rectangle.
    const std::int32_t minx = std::min({x[0], x[1], x[2]}), maxx = std::max({x[0], x[1], x[2]});
    const std::int32_t miny = std::min({y[0], y[1], y[2]}), maxy = std::max({y[0], y[1], y[2]});
    t.bx0 = std::max(dc.clip_x0, static_cast<int>((minx + 255) >> kFixedOrder));
    t.bx1 = std::min(dc.clip_x1 - 1, static_cast<int>((maxx + 255) >> kFixedOrder));
    t.by0 = std::max(dc.clip_y0, static_cast<int>((miny + 255) >> kFixedOrder));
    t.by1 = std::min(dc.clip_y1 - 1, static_cast<int>((maxy + 256) >> kFixedOrder));
    if (t.bx0 > t.bx1 || t.by0 > t.by1) return;
    t.convex = minx > -(1 << 28) && maxx < (1 << 28) && miny > -(1 << 28) && maxy < (1 << 28); // every vertex
    // ... and the pixel rectangle below 2^20 pixels, so (dcdy*y - dcdx*x) * 256 < 2^58.
    t.convex = t.convex && t.bx0 > -(1 << 20) && t.bx1 < (1 << 20) && t.by0 > -(1 << 20) && t.by1 < (1 << 20);

    const Setup s = attribute_setup(*v0, *v1, *v2);

    const bool fused = dc.arithmetic.fma && dc.arithmetic.profile != Profile::softpipe;
    // shim:fast trades perspective-correct colours for a plane per colour (its AVX2 span only).
    t.affine = dc.arithmetic.profile == Profile::fast && !dc.state.fragment && fused && dc.arithmetic.cpu.avx2_fma();
    t.cz = s.linear(v0->win.z, v1->win.z, v2->win.z);
    if (!t.affine) t.cw = s.linear(v0->win.w, v1->win.w, v2->win.w);

    const int face = color_face(dc.state, front);
    t.nsets = color_sets(dc.state);
    t.flatshade = dc.state.flat && !dc.state.fragment;
    t.front = front;
    // shim:fast's own pixel loop where it applies (else the ones below, colours still planes).
    if (dc.fast_loop && t.convex && rasterize_fast_planes(dc, t, s, *v0, *v1, *v2, face)) return;
    for (int k = 0; k < t.nsets && !dc.state.fragment; ++k) {
        if (t.flatshade) {
            t.flat[k] = v2->color[face][k]; // emit_constant_coef from the provoking vertex
            continue;
        }
        for (int ch = 0; ch < 4; ++ch) {
            if (t.affine) {
                t.cc[k][ch] = s.linear(v0->color[face][k][ch], v1->color[face][k][ch], v2->color[face][k][ch]);
                continue;
            }
            // emit_perspective_coef: premultiply by 1/w (position w holds 1/w).
            const float a0 = v0->color[face][k][ch] * v0->win.w;
            const float a1 = v1->color[face][k][ch] * v1->win.w;
            const float a2 = v2->color[face][k][ch] * v2->win.w;
            t.cc[k][ch] = s.linear(a0, a1, a2);
        }
    }

    // Per-pixel lighting's varyings: perspective-correct like the colours (emit_perspective_coef).
    if (dc.state.fragment)
        for (int k = 0; k < kVaryings; ++k)
            t.cv[k] = s.linear(v0->varying[k] * v0->win.w, v1->varying[k] * v1->win.w, v2->varying[k] * v2->win.w);

    if (!fused)
        rasterize_unfused(dc, t);
    else if (dc.arithmetic.cpu.avx2_fma())
        rasterize_fma(dc, t);
    else
        rasterize_fused_libm(dc, t);
}

} // namespace ffshim::raster
