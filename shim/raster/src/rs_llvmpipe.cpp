// llvmpipe's triangle setup and rasterization (Mesa 22.3 lp_setup_tri.c, lp_state_setup.c,
// lp_bld_interp.c): 8-bit sub-pixel snapping, exact integer edge functions with the bottom-left
// fill rule, float plane equations for the attributes on the unsnapped positions.
#include "rs_fast.h"
#include "ffshim/target_avx2.h"
#include "rs_llvmpipe.h"

#include <immintrin.h>

#include <algorithm>
#include <climits>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

namespace ffshim::raster {

namespace {

constexpr int kChunk = 64; // pixels of one row span shaded together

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

// Per-pixel lighting: a triangle's covered runs gathered, their varyings interpolated as llvmpipe does (each
// fragment's eval(v) * (1 / eval(w)) at its own pixel), until the batch holds kMax fragments or the triangle ends;
// then shaded together (FragmentShader::shade_span: eight lanes at a time, full even where the runs are a few pixels
// long, as on finely tessellated meshes) and each run written in its order by shade_span. The fragment shader reads
// only its inputs, and a triangle's runs are distinct pixels, so deferring the writes within a triangle changes no
// result.
struct LitBatch {
    static constexpr int kMax = 2 * kChunk; // fragments; a multiple of eight (shade_span's padding)
    struct Run {
        int x0, n, py;
    };
    int count = 0, runs = 0;
    Run run[kMax];
    alignas(32) float var[kVaryings][kMax + 8]; // + 8: gather_lit_avx2 writes whole groups of eight
    alignas(32) float rgba[4][kMax];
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

} // namespace
} // namespace ffshim::raster

// llvmpipe's fused span (hardware FMA and AVX2), with the AVX2 helpers it shares with shim:fast's loop.
FFSHIM_BEGIN_AVX2_FMA
#include "rs_lanes_avx2.h"
#include "rs_blend_avx2.h" // issue 17
#include "rs_tex_env_avx2.h" // issue 20

namespace ffshim::raster {
namespace {

// eval<true> in lanes: fma(dady, y, fma(dadx, x, a0)).
[[gnu::always_inline]] inline __m256 eval_lanes(const Coef& c, __m256 fx, __m256 fy) {
    return _mm256_fmadd_ps(_mm256_set1_ps(c.dady), fy, _mm256_fmadd_ps(_mm256_set1_ps(c.dadx), fx, _mm256_set1_ps(c.a0)));
}
// The columns x .. x + 7 as floats, in lanes.
[[gnu::always_inline]] inline __m256 column_lanes(int x) {
    return _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
}

// Fused (llvmpipe on FMA CPUs), AVX2: a = fma(dady, y, fma(dadx, x, a0)).
void smooth_span_avx2(const Triangle& t, int x0, int n, float fy, bool colors, bool rgba8, SpanOut& o) {
    const __m256 vfy = _mm256_set1_ps(fy);
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 k255 = _mm256_set1_ps(255.0f);
    auto ev = [&](const Coef& c, __m256 fx) { return eval_lanes(c, fx, vfy); };
    for (int j = 0; j < n; j += 8) {
        const __m256 fx = column_lanes(x0 + j);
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

// write_span's result for the span's n pixels, eight at a time (the last group's lanes past n masked off): the depth
// test (LESS, LEQUAL, ALWAYS or none) and write, the stencil kept or replaced by ref under the write mask where the
// depth test passes (replay's coverage marking), and the colour of every channel (rgba8: the four unorm8 planes; else
// four float planes), blended where GL_BLEND is on (FragmentOps::blend_simd: rs_blend_avx2.h, blend_rgba8_llvmpipe's and
// blend_rgba32f's operations). Pixel by pixel the same as write_span and store_rgba8 / store_rgba32f. Returns how many
// pixels it wrote: n, or 0 in any other state (then write_span or the pixel loop). The planes hold kChunk values.
int write_span_avx2(const FragmentOps& f, std::size_t i0, int n, const std::uint32_t* z24, const std::uint8_t* const* u8,
                    const float* const* col) {
    const bool blend = f.blend;
    if (!(f.span_simd || f.blend_simd)) return 0;
    const GLenum func = f.depth ? f.depth_func : GL_ALWAYS;
    const bool replace_stencil = f.stencil && f.stencil_depth_pass == GL_REPLACE;
    const std::uint64_t keep = ~(std::uint64_t(0x0101010101010101) * f.write_mask);
    const std::uint64_t put = std::uint64_t(0x0101010101010101) * (f.ref & f.write_mask);
    const __m256i all = _mm256_set1_epi32(-1);
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const BlendOps& bo = f.blend_ops;
    const __m256 color2 = _mm256_setr_ps(bo.color[0], bo.color[1], bo.color[2], bo.color[3], bo.color[0], bo.color[1],
                                         bo.color[2], bo.color[3]);
    const __m256i color_u16 = constant_u16(bo);
    for (int j = 0; j < n; j += 8) {
        const std::size_t i = i0 + static_cast<std::size_t>(j);
        const bool whole = n - j >= 8;
        const __m256i live = whole ? all : _mm256_cmpgt_epi32(_mm256_set1_epi32(n - j), iota);
        const __m256i z = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(z24 + j));
        __m256i pass = live;
        if (func != GL_ALWAYS) { // unorm24 values: the signed compare is the unsigned one
            int* depth = reinterpret_cast<int*>(f.depth_plane + i);
            const __m256i d = _mm256_maskload_epi32(depth, live);
            pass = _mm256_and_si256(live, depth_passes(func, z, d));
            if (f.depth_write) _mm256_maskstore_epi32(depth, pass, z);
        } else if (f.depth && f.depth_write) {
            _mm256_maskstore_epi32(reinterpret_cast<int*>(f.depth_plane + i), live, z);
        }
        const int bits = _mm256_movemask_ps(_mm256_castsi256_ps(pass));
        if (bits == 0) continue;
        if (replace_stencil) {
            if (whole) {
                replace_stencil8(f.stencil_plane + i, bits, keep, put);
            } else { // byte by byte: the eight bytes may run past the plane
                std::uint8_t* s = f.stencil_plane + i;
                for (int k = 0; k < n - j; ++k)
                    if (bits & (1 << k)) s[k] = static_cast<std::uint8_t>((s[k] & keep) | put);
            }
        }
        if (f.rgba8) {
            auto plane = [&](int ch) {
                std::uint64_t v;
                __builtin_memcpy(&v, u8[ch] + j, 8);
                return _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(v)));
            };
            __m256i rgba = _mm256_or_si256(_mm256_or_si256(plane(0), _mm256_slli_epi32(plane(1), 8)),
                                           _mm256_or_si256(_mm256_slli_epi32(plane(2), 16), _mm256_slli_epi32(plane(3), 24)));
            int* out = reinterpret_cast<int*>(f.color8 + i * 4);
            if (blend) rgba = blend_rgba8_lanes(bo, rgba, _mm256_maskload_epi32(out, pass), color_u16);
            _mm256_maskstore_epi32(out, pass, rgba);
            continue;
        }
        const __m256 planes[4] = {_mm256_loadu_ps(col[0] + j), _mm256_loadu_ps(col[1] + j), _mm256_loadu_ps(col[2] + j),
                                  _mm256_loadu_ps(col[3] + j)};
        float* out = f.color32f + i * 4;
        if (!blend) {
            store_float_pixels(out, pass, planes);
            continue;
        }
        __m256 pixels[4], dst[4], blended[4];
        __m256i masks[4];
        float_pixels(planes, pixels);
        for (int k = 0; k < 4; ++k) masks[k] = pixel_mask(pass, k), dst[k] = _mm256_maskload_ps(out + 8 * k, masks[k]);
        blend_rgba32f_lanes<4>(bo, pixels, dst, color2, blended);
        for (int k = 0; k < 4; ++k) _mm256_maskstore_ps(out + 8 * k, masks[k], blended[k]);
    }
    return n;
}

// Issue 19: the texture coordinates of the eight fragments of a quad pair in rows (SamplerLlvmpipe::rows' order: lane
// i at (qx + (i & 3), qy + (i >> 2))), fused, each lane textured_span's scalar operations: s/w and q/w each times
// 1 / (1/w) interpolated, then times 1 / q.
void quad_coords_avx2(const Triangle& t, int qx, int qy, float s[8], float tc[8]) {
    const __m256 kx = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(qx), _mm256_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3)));
    const __m256 ky = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(qy), _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1)));
    auto ev = [&](const Coef& c) { return eval_lanes(c, kx, ky); };
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 oow = _mm256_div_ps(one, ev(t.cw));
    const __m256 rq = _mm256_div_ps(one, _mm256_mul_ps(ev(t.ct[2]), oow));
    _mm256_storeu_ps(s, _mm256_mul_ps(_mm256_mul_ps(ev(t.ct[0]), oow), rq));
    _mm256_storeu_ps(tc, _mm256_mul_ps(_mm256_mul_ps(ev(t.ct[1]), oow), rq));
}

// The fog coordinates of pixels x0..x0+n-1 of row fy, eight at a time (shade_span's scalar eval(cf) * (1 / eval(cw))
// in lanes; the lanes past n computed and ignored).
inline void fog_coords_avx2(const Triangle& t, int x0, int n, float fy, float* fogc) {
    const __m256 vfy = _mm256_set1_ps(fy);
    for (int j = 0; j < n; j += 8) {
        const __m256 fx = column_lanes(x0 + j);
        const __m256 oow = _mm256_div_ps(_mm256_set1_ps(1.0f), eval_lanes(t.cw, fx, vfy));
        _mm256_storeu_ps(fogc + j, _mm256_mul_ps(eval_lanes(t.cf, fx, vfy), oow));
    }
}

// A float plane's first n values (rounded up to eight) set to c.
inline void fill_plane_avx2(float* plane, int n, float c) {
    const __m256 v = _mm256_set1_ps(c);
    for (int j = 0; j < n; j += 8) _mm256_storeu_ps(plane + j, v);
}

// unorm8_llvmpipe of the four float planes into the unorm8 ones, eight pixels at a time (smooth_span_avx2's
// conversion: minps(1, maxps(c, 0)) * 255, cvtps2dq to nearest even; the lanes past n computed and ignored): after
// fog, and for a textured span's colours.
inline void unorm8_planes_avx2(const float (*col)[kChunk], int n, std::uint8_t (*u8)[kChunk]) {
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f), k255 = _mm256_set1_ps(255.0f);
    for (int ch = 0; ch < 4; ++ch)
        for (int j = 0; j < n; j += 8) {
            const __m256 x = _mm256_min_ps(one, _mm256_max_ps(_mm256_loadu_ps(col[ch] + j), zero));
            const __m256i u = _mm256_cvtps_epi32(_mm256_mul_ps(x, k255));
            const __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(u), _mm256_extracti128_si256(u, 1));
            _mm_storel_epi64(reinterpret_cast<__m128i*>(u8[ch] + j), _mm_packus_epi16(w, w));
        }
}

// The fused AVX2 gather: gather_lit's operations eight pixels at a time (fma(dady, y, fma(dadx, x, a0)), a correctly
// rounded 1 / w, a product), the lanes past n computed and overwritten by the next run or flush_lit's padding.
inline void gather_lit_avx2(const Triangle& t, LitBatch& b, int x0, int n, int py) {
    const __m256 fy = _mm256_set1_ps(static_cast<float>(py));
    for (int j = 0; j < n; j += 8) {
        const __m256 fx = column_lanes(x0 + j);
        const __m256 oow = _mm256_div_ps(_mm256_set1_ps(1.0f), eval_lanes(t.cw, fx, fy));
        for (int k = 0; k < kVaryings; ++k)
            _mm256_storeu_ps(b.var[k] + b.count + j, _mm256_mul_ps(eval_lanes(t.cv[k], fx, fy), oow));
    }
    b.run[b.runs++] = {x0, n, py};
    b.count += n;
}

// Issue 20: write_span_avx2's operations on eight pixels of one row in registers (no blending), for the one-pass
// loops below: the draw's constants once, then per group the depth test and write, the stencil, and the colour.
struct GroupWriter {
    // Locals: the stores through the planes could alias f, which would be read again per group.
    std::uint32_t* depth_plane;
    std::uint8_t* stencil_plane;
    std::uint8_t* color8;
    float* color32f;
    bool rgba8;
    GLenum func;
    bool write_z, replace_stencil;
    std::uint64_t keep, put;
    std::size_t pixels;
    explicit GroupWriter(const FragmentOps& f)
        : depth_plane(f.depth_plane), stencil_plane(f.stencil_plane), color8(f.color8), color32f(f.color32f),
          rgba8(f.rgba8), func(f.depth ? f.depth_func : GL_ALWAYS), write_z(f.depth && f.depth_write),
          replace_stencil(f.stencil && f.stencil_depth_pass == GL_REPLACE),
          keep(~(std::uint64_t(0x0101010101010101) * f.write_mask)),
          put(std::uint64_t(0x0101010101010101) * (f.ref & f.write_mask)),
          pixels(static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height)) {}

    // smooth_span_avx2's unorm8: minps(1, maxps(c, 0)) * 255 (NaN to 0), cvtps2dq.
    [[gnu::always_inline]] static __m256i unorm8(__m256 v) {
        const __m256 x = _mm256_min_ps(_mm256_set1_ps(1.0f), _mm256_max_ps(v, _mm256_setzero_ps()));
        return _mm256_cvtps_epi32(_mm256_mul_ps(x, _mm256_set1_ps(255.0f)));
    }
    // The depth test (LESS, LEQUAL or ALWAYS) and write of the unorm24 values z at storage index i.., then the stencil
    // where it passes: pass narrowed to those lanes; their bits (0: nothing more to write).
    [[gnu::always_inline]] int depth_stencil(std::size_t i, __m256i& pass, __m256i z) const {
        int* depth = reinterpret_cast<int*>(depth_plane + i);
        if (func != GL_ALWAYS) { // unorm24 values: the signed compare is the unsigned one
            pass = _mm256_and_si256(pass, depth_passes(func, z, _mm256_maskload_epi32(depth, pass)));
            if (write_z) _mm256_maskstore_epi32(depth, pass, z);
        } else if (write_z) {
            _mm256_maskstore_epi32(depth, pass, z);
        }
        const int bits = _mm256_movemask_ps(_mm256_castsi256_ps(pass));
        if (bits == 0 || !replace_stencil) return bits;
        if (i + 8 <= pixels) {
            replace_stencil8(stencil_plane + i, bits, keep, put);
        } else { // byte by byte: the eight bytes would run past the plane
            std::uint8_t* s = stencil_plane + i;
            for (int m = bits; m; m &= m - 1) {
                std::uint8_t& b = s[__builtin_ctz(m)];
                b = static_cast<std::uint8_t>((b & keep) | put);
            }
        }
        return bits;
    }
    // The colours c (four channel planes of eight pixels) into the lanes of pass: unorm8 (0..255, so the saturating
    // packs keep each value) or floats.
    [[gnu::always_inline]] void colour(std::size_t i, __m256i pass, const __m256 (&c)[4]) const {
        if (!rgba8) return store_float_pixels(color32f + i * 4, pass, c);
        // Bytes r0..r3 g0..g3 b0..b3 a0..a3 of each 128-bit half to four RGBA pixels.
        const __m256i to_pixels =
            _mm256_broadcastsi128_si256(_mm_setr_epi8(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15));
        const __m256i rg = _mm256_packs_epi32(unorm8(c[0]), unorm8(c[1]));
        const __m256i ba = _mm256_packs_epi32(unorm8(c[2]), unorm8(c[3]));
        const __m256i px = _mm256_shuffle_epi8(_mm256_packus_epi16(rg, ba), to_pixels);
        _mm256_maskstore_epi32(reinterpret_cast<int*>(color8 + i * 4), pass, px);
    }
};

// Issue 20: per-pixel lighting's shaded batch (flush_lit) written run by run in the same eight-pixel groups, where
// no step of issue 17 applies and the span writer's state allows: each run's depth (smooth_span_avx2's), then
// GroupWriter's writes of the shaded colours, lane for lane shade_span's and write_span_avx2's (lanes past a run's
// end masked off, their colours not read).
void lit_runs_avx2(const DrawContext& dc, const Triangle& t, const LitBatch& b) {
    const GroupWriter w(dc.ops);
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    int first = 0;
    for (int r = 0; r < b.runs; ++r) {
        const LitBatch::Run& run = b.run[r];
        const __m256 fy = _mm256_set1_ps(static_cast<float>(run.py));
        const std::size_t i0 = pixel_index(dc.ops, run.x0, run.py);
        for (int j = 0; j < run.n; j += 8) {
            const std::size_t i = i0 + static_cast<std::size_t>(j);
            const __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(run.n - j), iota);
            __m256i pass = live;
            if (w.depth_stencil(i, pass, z24_lanes(t.cz, column_lanes(run.x0 + j), fy)) == 0) continue;
            __m256 c[4];
            for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_maskload_ps(b.rgba[ch] + first + j, live);
            w.colour(i, pass, c);
        }
        first += run.n;
    }
}

// The three edge values of the box's first row at its first four pixels, and their steps four pixels right and one
// row down, in int64 lanes that wrap as the scalar loop's uint64 arithmetic does (rasterize_fma_steps and
// triangle_rows_avx2 walk a triangle's rows from these).
inline void edge_rows_avx2(const Triangle& t, __m256i (&row)[3], __m256i (&step4)[3], __m256i (&down)[3]) {
    using U = std::uint64_t;
    for (int e = 0; e < 3; ++e) {
        const U step = U(0) - (U(t.plane[e].dcdx) << kFixedOrder);
        const U v = U(t.plane[e].c) + ((U(t.plane[e].dcdy) * U(std::int64_t(t.by0)) -
                                        U(t.plane[e].dcdx) * U(std::int64_t(t.bx0))) << kFixedOrder);
        row[e] = _mm256_setr_epi64x(std::int64_t(v), std::int64_t(v + step), std::int64_t(v + 2 * step),
                                    std::int64_t(v + 3 * step));
        step4[e] = _mm256_set1_epi64x(std::int64_t(4 * step));
        down[e] = _mm256_set1_epi64x(std::int64_t(U(t.plane[e].dcdy) << kFixedOrder));
    }
}

// Issue 20: an untextured, unlit triangle without issue 17's steps, in a state the AVX2 span writer handles
// (FragmentOps::span_simd; no blending), in one pass: each row's coverage as rasterize_fma_steps finds it, then
// eight pixels at a time from the first covered one, their depth, depth test and write, stencil and colour in
// registers, the uncovered lanes masked off. Pixel by pixel the operations of shade_span (smooth_span_avx2's
// depth and colours, the flat span's constants) and write_span_avx2, without the span's planes in between: a pixel's
// result depends on its own column and row alone, and a triangle's pixels are distinct, so neither grouping them by
// eight instead of by run nor the order of their writes within the triangle changes a bit.
// With FragmentOps::alpha_simd, the draw's alpha test (its one step of issue 17 here) kills lanes before the depth
// test, as fragment_survives does before fragment_tests: the unorm8 alpha against the unorm8 ref into rgba8 (the
// colour's own conversion), else the floats.
void triangle_rows_avx2(const DrawContext& dc, const Triangle& t) {
    using U = std::uint64_t;
    const FragmentOps& f = dc.ops;
    __m256i row[3], step4[3], down[3];
    edge_rows_avx2(t, row, step4, down);
    const GroupWriter w(f);
    const bool flat = t.flatshade, two = t.nsets > 1, affine = t.affine;
    const bool alpha = f.alpha_simd;
    const GLenum alpha_func = f.alpha_func;
    const __m256i ref8 = _mm256_set1_epi32(f.alpha_ref8);
    const __m256 ref = _mm256_set1_ps(f.alpha_ref);
    // alpha_passes in lanes (all ones where it passes): a8 the unorm8 alphas (int32 lanes), a the float ones; the
    // float compares ordered, as C++'s, but for != (true where either is NaN).
    const auto alpha_passes = [&](__m256i a8, __m256 a) {
        const __m256i all = _mm256_set1_epi32(-1);
        if (f.alpha_unorm8) {
            switch (alpha_func) {
            case GL_NEVER: return _mm256_setzero_si256();
            case GL_LESS: return _mm256_cmpgt_epi32(ref8, a8);
            case GL_EQUAL: return _mm256_cmpeq_epi32(a8, ref8);
            case GL_LEQUAL: return _mm256_andnot_si256(_mm256_cmpgt_epi32(a8, ref8), all);
            case GL_GREATER: return _mm256_cmpgt_epi32(a8, ref8);
            case GL_NOTEQUAL: return _mm256_andnot_si256(_mm256_cmpeq_epi32(a8, ref8), all);
            case GL_GEQUAL: return _mm256_andnot_si256(_mm256_cmpgt_epi32(ref8, a8), all);
            default: return all;
            }
        }
        switch (alpha_func) {
        case GL_NEVER: return _mm256_setzero_si256();
        case GL_LESS: return _mm256_castps_si256(_mm256_cmp_ps(a, ref, _CMP_LT_OQ));
        case GL_EQUAL: return _mm256_castps_si256(_mm256_cmp_ps(a, ref, _CMP_EQ_OQ));
        case GL_LEQUAL: return _mm256_castps_si256(_mm256_cmp_ps(a, ref, _CMP_LE_OQ));
        case GL_GREATER: return _mm256_castps_si256(_mm256_cmp_ps(a, ref, _CMP_GT_OQ));
        case GL_NOTEQUAL: return _mm256_castps_si256(_mm256_cmp_ps(a, ref, _CMP_NEQ_UQ));
        case GL_GEQUAL: return _mm256_castps_si256(_mm256_cmp_ps(a, ref, _CMP_GE_OQ));
        default: return all;
        }
    };
    const __m256 zero_ps = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256i lane_bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    // The flat span's colour: flat[0] (+ flat[1]'s RGB with two sets), as floats and as its unorm8 pixel.
    __m256 flat_c[4] = {zero_ps, zero_ps, zero_ps, zero_ps};
    __m256i flat_px = _mm256_setzero_si256();
    if (flat) {
        glm::vec4 out = t.flat[0];
        if (two) {
            out.r = out.r + t.flat[1].r;
            out.g = out.g + t.flat[1].g;
            out.b = out.b + t.flat[1].b;
        }
        std::uint32_t px = 0;
        for (int ch = 0; ch < 4; ++ch) {
            flat_c[ch] = _mm256_set1_ps(out[ch]);
            px |= std::uint32_t(unorm8_llvmpipe(out[ch])) << (8 * ch);
        }
        flat_px = _mm256_set1_epi32(static_cast<int>(px));
    }
    const __m256i zero = _mm256_setzero_si256();
    for (int py = t.by0; py <= t.by1; ++py) {
        __m256i ve[3] = {row[0], row[1], row[2]};
        for (int e = 0; e < 3; ++e) row[e] = _mm256_add_epi64(row[e], down[e]);
        const __m256 fy = _mm256_set1_ps(static_cast<float>(py));
        const std::size_t row_i = pixel_index(f, 0, py);
        for (int base = t.bx0; base <= t.bx1; base += 64) {
            const int count = std::min(64, t.bx1 + 1 - base);
            U mask = 0;
            for (int k = 0; k < count; k += 4) {
                const __m256i inside = _mm256_and_si256(
                    _mm256_and_si256(_mm256_cmpgt_epi64(ve[0], zero), _mm256_cmpgt_epi64(ve[1], zero)),
                    _mm256_cmpgt_epi64(ve[2], zero));
                mask |= U(_mm256_movemask_pd(_mm256_castsi256_pd(inside))) << k;
                for (int e = 0; e < 3; ++e) ve[e] = _mm256_add_epi64(ve[e], step4[e]);
            }
            if (count < 64) mask &= (U(1) << count) - 1;
            while (mask) {
                const int j = __builtin_ctzll(mask);
                const int x = base + j;
                const std::size_t i = row_i + static_cast<std::size_t>(x);
                const __m256i live =
                    _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(mask >> j & 0xff)), lane_bit),
                                       lane_bit);
                mask = j + 8 >= 64 ? 0 : mask & (~U(0) << (j + 8));
                const __m256 fx = column_lanes(x);
                __m256 c[4];
                const auto colours = [&] {
                    if (flat) {
                        for (int ch = 0; ch < 4; ++ch) c[ch] = flat_c[ch];
                    } else if (affine) {
                        for (int ch = 0; ch < 4; ++ch) c[ch] = eval_lanes(t.cc[0][ch], fx, fy);
                        if (two)
                            for (int ch = 0; ch < 3; ++ch) c[ch] = _mm256_add_ps(c[ch], eval_lanes(t.cc[1][ch], fx, fy));
                    } else {
                        const __m256 oow = _mm256_div_ps(one, eval_lanes(t.cw, fx, fy));
                        for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_mul_ps(eval_lanes(t.cc[0][ch], fx, fy), oow);
                        if (two)
                            for (int ch = 0; ch < 3; ++ch)
                                c[ch] = _mm256_add_ps(c[ch], _mm256_mul_ps(eval_lanes(t.cc[1][ch], fx, fy), oow));
                    }
                };
                __m256i pass = live;
                if (alpha) {
                    colours();
                    pass = _mm256_and_si256(pass, alpha_passes(GroupWriter::unorm8(c[3]), c[3]));
                    if (_mm256_testz_si256(pass, pass)) continue;
                }
                if (w.depth_stencil(i, pass, z24_lanes(t.cz, fx, fy)) == 0) continue;
                if (flat && w.rgba8) {
                    _mm256_maskstore_epi32(reinterpret_cast<int*>(w.color8 + i * 4), pass, flat_px);
                    continue;
                }
                if (!alpha) colours();
                w.colour(i, pass, c);
            }
        }
    }
}
FFSHIM_END_AVX2_FMA

// Shades the covered pixels x0..x0+n-1 of row py (n <= kChunk) and writes them. Extra: the triangle's draw has one
// of issue 17's per-fragment steps (polygon offset, fog, alpha test or stipple, blending; extra_steps); without them
// the span is compiled as before they existed, none of their tests in the per-span and per-pixel code.
// Issue 19: the colours of a textured span before fog (rs_texture_*.cpp): per fragment the primary and secondary
// colours as the untextured paths interpolate them, the texture coordinate of each fragment of its 2x2 quad (quads
// at even x and even rows y down, as llvmpipe shades them) divided by its q, the quad sampled by the profile's
// sampler, the texel combined with the primary colour by the texture environment, then the secondary colour added.
// shim:spec samples one fragment with the exact derivatives of s/q and t/q at its centre, in double.
// The llvmpipe profile's sampler is prepared once for the span (SamplerLlvmpipe), or with Simd 2 (fused, AVX2) and
// 8-wide vectors once for the triangle, whose spans take textured_planes (the quad pairs in lanes, channel planes).
// Fragments whose colour no later step can read are not sampled (their texels zeros, their colours computed and
// never stored): those the depth test will reject (z24 against the depth plane now; a span's pixels are distinct,
// so nothing else changes them first), unless the stencil is on and the alpha test or stipple may kill them (then
// whether the stencil takes its depth-fail operation depends on the colour). textured_planes samples whole quad
// pairs (the texels of a pair's dead fragments are never read either).
// A triangle's textured spans in the AVX2 path, from one to the next: its sampler (prepared once), and the texels of
// the bottom rows of the quads its even row sampled, kept for the next row's spans (a quad covers both rows; its
// texels depend on its coordinates, the pair's and the draw's texture state alone). A span continues the last one's
// triangle where both have the same Triangle::serial (the pixel loop takes a triangle's rows top to bottom); a line's
// or point's run (serial 0) keeps nothing.
struct TexturedRun {
    std::uint64_t serial = 0; // the triangle of the last span
    std::optional<SamplerLlvmpipe> sampler;
    int row = INT_MIN;      // the even row whose quads' bottom rows are kept
    int base = 0;           // vector v at columns base + 4 v .. base + 4 v + 3
    std::uint32_t gen = 0;  // the entries of this row: stamp[v] == gen
    std::vector<std::uint32_t> stamp;
    std::vector<float> kept; // vector v's bottom row: channel c of column base + 4 v + j at kept[16 v + 4 c + j]

    // Whether this span continues the last one's triangle; else starts it (with its sampler).
    bool next_span(const DrawContext& dc, const Triangle& t) {
        if (t.serial != 0 && t.serial == serial) return true;
        serial = t.serial;
        sampler.emplace(*dc.state.texture, dc.state.tex_env, dc.arithmetic.fma);
        row = INT_MIN;
        return false;
    }
    // The even row py's entries start empty, for columns first..last.
    void start_row(int first, int last, int py) {
        row = py;
        base = first & -4;
        const std::size_t n = static_cast<std::size_t>((last - base) / 4 + 1);
        if (stamp.size() < n) stamp.resize(n, 0), kept.resize(16 * n);
        if (++gen == 0) { // wrapped: no stale stamp may match
            std::fill(stamp.begin(), stamp.end(), 0u);
            gen = 1;
        }
    }
};
// One per thread, made on first use (and freed with the thread); textured_run the same one, read without a call.
thread_local std::unique_ptr<TexturedRun> textured_run_owner;
[[gnu::tls_model("initial-exec")]] constinit thread_local TexturedRun* textured_run = nullptr;

} // namespace
} // namespace ffshim::raster

FFSHIM_BEGIN_AVX2_FMA
namespace ffshim::raster {
namespace {

// Issue 20: whether the environment leaves the texel out (tex_env_llvmpipe): GL_DECAL of a format without colours
// (alpha, luminance, luminance-alpha, intensity) keeps the fragment's colour, so nothing needs sampling.
inline bool texel_unused(const TextureEnv& env, GLenum base_format) {
    return env.mode == GL_DECAL && base_format != GL_RGB && base_format != GL_RGBA;
}

// Issue 20: bit j set where pixel x0 + j of the span (j < n) passes the depth test against the depth plane now, eight
// at a time for GL_LESS and GL_LEQUAL (unorm24 values: the signed compare is the unsigned one), else one by one.
inline std::uint64_t depth_live_avx2(const FragmentOps& ops, const std::uint32_t* z24, std::size_t i0, int n) {
    const std::uint32_t* const d = ops.depth_plane + i0;
    std::uint64_t live = 0;
    if (ops.depth_func == GL_LESS || ops.depth_func == GL_LEQUAL) {
        const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        for (int j = 0; j < n; j += 8) {
            const __m256i z = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(z24 + j));
            if (n - j >= 8) { // the span's eight pixels
                const __m256i stored = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(d + j));
                const __m256i pass = depth_passes(ops.depth_func, z, stored);
                live |= std::uint64_t(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(pass)))) << j;
                continue;
            }
            const __m256i lanes = _mm256_cmpgt_epi32(_mm256_set1_epi32(n - j), iota);
            const __m256i stored = _mm256_maskload_epi32(reinterpret_cast<const int*>(d + j), lanes);
            const __m256i pass = _mm256_and_si256(lanes, depth_passes(ops.depth_func, z, stored));
            live |= std::uint64_t(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(pass)))) << j;
        }
        return live;
    }
    for (int j = 0; j < n; ++j)
        if (compare_func(ops.depth_func, z24[j], d[j])) live |= std::uint64_t(1) << j;
    return live;
}

// Issue 20: textured_span on llvmpipe's profile, fused AVX2, 8-wide vectors: each quad pair's texels sampled in lanes
// straight into the span's channel planes (its top row's, or where this row is the quads' bottom one and the span
// before sampled them, the kept ones), then eight pixels at a time the colours as textured_span's scalar path interpolates
// them (eval(c) * (1 / eval(w)), fused), the environment (tex_env_lanes8) and the colour sum. Every fragment's texel is textured_span's scalar one
// (the pair's coordinates, the sampler's plans); lanes past n, and the vectors that no live fragment reads, hold zero
// texels, every fragment of a sampled vector its own (dead ones included: their colours are never stored).
void textured_planes(const DrawContext& dc, const Triangle& t, int x0, int n, int py, float (*col)[kChunk],
                     const std::uint32_t* z24, std::size_t i0, TexturedRun& rows, bool continues) {
    const TextureObject& tex = *dc.state.texture;
    const TextureEnv& env = dc.state.tex_env;
    const FragmentOps& ops = dc.ops;
    const bool unused = texel_unused(env, tex.base_format);
    // Column c's texel at planes[ch][c - qx0]: the span's first vector at 0.
    const int qx0 = x0 & -4, end = x0 + n;
    alignas(32) float planes[4][kChunk + 16];
    if (!unused) {
        std::uint64_t live = n == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1;
        if (ops.depth && !(ops.stencil && ops.kills)) live &= depth_live_avx2(ops, z24, i0, n);
        const int qy = py & ~1;
        const bool odd = py & 1;
        if (!odd && (!continues || rows.row != py)) {
            if (t.serial) rows.start_row(t.bx0, t.bx1, py);
            else rows.start_row(x0, end - 1, py);
        }
        const bool reuse = odd && continues && rows.row == py - 1;
        const SamplerLlvmpipe& sampler = *rows.sampler;
        const __m128 zero = _mm_setzero_ps();
        for (int qx = qx0; qx < end; qx += 4) {
            const int a = std::max(qx, x0), b = std::min(qx + 4, end); // the span's columns of this vector
            float* const here[4] = {planes[0] + (qx - qx0), planes[1] + (qx - qx0), planes[2] + (qx - qx0),
                                    planes[3] + (qx - qx0)};
            if (!(live >> (a - x0) & ((std::uint64_t(1) << (b - a)) - 1))) {
                for (int ch = 0; ch < 4; ++ch) _mm_storeu_ps(here[ch], zero);
                continue;
            }
            const std::size_t v = static_cast<std::size_t>((qx - rows.base) / 4);
            if (reuse && rows.stamp[v] == rows.gen) {
                const float* const k = rows.kept.data() + 16 * v;
                for (int ch = 0; ch < 4; ++ch) _mm_storeu_ps(here[ch], _mm_loadu_ps(k + 4 * ch));
                continue;
            }
            float s[8], tc[8];
            quad_coords_avx2(t, qx, qy, s, tc);
            if (odd) {
                sampler.rows(s, tc, nullptr, here);
                continue;
            }
            float* const k = rows.kept.data() + 16 * v;
            float* const bottom[4] = {k, k + 4, k + 8, k + 12};
            sampler.rows(s, tc, here, bottom);
            rows.stamp[v] = rows.gen;
        }
        // Zeros from the last vector on to the last lane read below.
        for (int j = ((end + 3) & -4) - qx0; j < x0 - qx0 + ((n + 7) & ~7); j += 4)
            for (int ch = 0; ch < 4; ++ch) _mm_storeu_ps(planes[ch] + j, zero);
    }
    const __m256 vfy = _mm256_set1_ps(static_cast<float>(py)), one = _mm256_set1_ps(1.0f);
    const bool two = t.nsets > 1;
    const glm::vec4 second = two ? t.flat[1] : glm::vec4(0.0f); // set only with two colours
    for (int j = 0; j < n; j += 8) {
        __m256 c[4], sec[3], r[4];
        if (!t.flatshade) {
            const __m256 fx = column_lanes(x0 + j);
            const __m256 oow = _mm256_div_ps(one, eval_lanes(t.cw, fx, vfy));
            for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_mul_ps(eval_lanes(t.cc[0][ch], fx, vfy), oow);
            for (int ch = 0; ch < 3; ++ch)
                sec[ch] = two ? _mm256_mul_ps(eval_lanes(t.cc[1][ch], fx, vfy), oow) : _mm256_setzero_ps();
        } else {
            for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_set1_ps(t.flat[0][ch]);
            for (int ch = 0; ch < 3; ++ch) sec[ch] = _mm256_set1_ps(second[ch]);
        }
        if (unused) {
            for (int ch = 0; ch < 4; ++ch) r[ch] = c[ch];
        } else {
            __m256 tx[4];
            for (int ch = 0; ch < 4; ++ch) tx[ch] = _mm256_loadu_ps(planes[ch] + (x0 - qx0) + j);
            tex_env_lanes8(env, tex.base_format, c, tx, r);
        }
        // The colour sum, + 0 without a secondary colour (as the scalar path: -0 becomes +0).
        for (int ch = 0; ch < 3; ++ch) r[ch] = _mm256_add_ps(r[ch], sec[ch]);
        for (int ch = 0; ch < 4; ++ch) _mm256_storeu_ps(col[ch] + j, r[ch]);
    }
}

} // namespace
} // namespace ffshim::raster
FFSHIM_END_AVX2_FMA

namespace ffshim::raster {
namespace {

template <bool Fused, int Simd>
void textured_span(const DrawContext& dc, const Triangle& t, int x0, int n, int py, float (*col)[kChunk],
                   const std::uint32_t* z24, std::size_t i0) {
    const TextureObject& tex = *dc.state.texture;
    const TextureEnv& env = dc.state.tex_env;
    const bool spec = dc.arithmetic.profile == Profile::spec;
    const bool pair = dc.arithmetic.vector8; // see quad_texels
    if constexpr (Simd == 2)
        if (!spec && pair) { // llvmpipe's profile, fused AVX2, 8-wide vectors
            if (!textured_run) [[unlikely]] {
                textured_run_owner = std::make_unique<TexturedRun>();
                textured_run = textured_run_owner.get();
            }
            TexturedRun& run = *textured_run;
            const bool continues = run.next_span(dc, t);
            return textured_planes(dc, t, x0, n, py, col, z24, i0, run, continues);
        }
    std::optional<SamplerLlvmpipe> own;
    if (!spec) own.emplace(tex, env, dc.arithmetic.fma);
    const FragmentOps& ops = dc.ops;
    std::uint64_t live = n == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1;
    if (!spec && ops.depth && !(ops.stencil && ops.kills)) {
        const std::uint32_t* const d = ops.depth_plane + i0;
        auto reject = [&](auto passes) { // the depth function's test, chosen once for the span
            for (int j = 0; j < n; ++j)
                if (!passes(z24[j], d[j])) live &= ~(std::uint64_t(1) << j);
        };
        switch (ops.depth_func) {
        case GL_LESS: reject([](std::uint32_t z, std::uint32_t b) { return z < b; }); break;
        case GL_LEQUAL: reject([](std::uint32_t z, std::uint32_t b) { return z <= b; }); break;
        default: reject([&](std::uint32_t z, std::uint32_t b) { return compare_func(ops.depth_func, z, b); }); break;
        }
    }
    const float zero_texel[4] = {0, 0, 0, 0};
    float texels[8][4];
    // The coordinates of the quad (or with `pair` the two quads of a vector) at qx and their texels (quads: which of a
    // pair's to sample). With 8-wide vectors (AVX: not under GALLIUM_OVERRIDE_CPU_CAPS=sse4.1) the fragment shader
    // samples the quad with its neighbour in the 4x4 block (sample_quad_pair_llvmpipe).
    auto quad_texels = [&](int qx, unsigned quads, float (*into)[4]) {
        const int qy = py & ~1;
        float s4[8], t4[8];
        for (int k = 0; k < (pair ? 8 : 4); ++k) {
            const float kx = static_cast<float>(qx + (k & 1) + (k >> 2) * 2);
            const float ky = static_cast<float>(qy + ((k >> 1) & 1));
            const float oow = 1.0f / eval<Fused>(t.cw, kx, ky);
            const float q = eval<Fused>(t.ct[2], kx, ky) * oow;
            const float rq = 1.0f / q; // the projector: coordinates times 1/q
            s4[k] = eval<Fused>(t.ct[0], kx, ky) * oow * rq;
            t4[k] = eval<Fused>(t.ct[1], kx, ky) * oow * rq;
        }
        if (pair) own->quad_pair(s4, t4, into, quads);
        else own->quad(s4, t4, into);
    };
    // Fragment at column c (of the vector at qx) of row py: its texel's index in texels.
    auto texel_at = [&](int c, int qx) { return ((c - qx) & 1) + 2 * (py & 1) + (((c - qx) >> 1) & 1) * 4; };

    // The quad (or the two quads of a vector) last sampled: the span's next fragment in it reuses its texels.
    int sampled_qx = INT_MIN;
    for (int j = 0; j < n; ++j) {
        const int x = x0 + j;
        const float fx = static_cast<float>(x), fy = static_cast<float>(py);
        float prim[4], sec[4] = {0, 0, 0, 0};
        if (t.flatshade) {
            for (int ch = 0; ch < 4; ++ch) prim[ch] = t.flat[0][ch], sec[ch] = t.nsets > 1 ? t.flat[1][ch] : 0.0f;
        } else {
            const float oow = 1.0f / eval<Fused>(t.cw, fx, fy);
            for (int ch = 0; ch < 4; ++ch) prim[ch] = eval<Fused>(t.cc[0][ch], fx, fy) * oow;
            if (t.nsets > 1)
                for (int ch = 0; ch < 3; ++ch) sec[ch] = eval<Fused>(t.cc[1][ch], fx, fy) * oow;
        }
        float out[4];
        if (spec) {
            // s/q = S/Q with S, Q the planes of s/w and q/w: exact derivatives (S_x Q - S Q_x) / Q^2.
            auto plane = [&](const Coef& c) { return double(c.a0) + double(c.dadx) * fx + double(c.dady) * fy; };
            const double S = plane(t.ct[0]), T = plane(t.ct[1]), Q = plane(t.ct[2]);
            const double s = S / Q, tt = T / Q;
            const double dsdx = (double(t.ct[0].dadx) * Q - S * t.ct[2].dadx) / (Q * Q);
            const double dsdy = (double(t.ct[0].dady) * Q - S * t.ct[2].dady) / (Q * Q);
            const double dtdx = (double(t.ct[1].dadx) * Q - T * t.ct[2].dadx) / (Q * Q);
            const double dtdy = (double(t.ct[1].dady) * Q - T * t.ct[2].dady) / (Q * Q);
            double texel[4], color[4], result[4];
            sample_spec(tex, env, s, tt, dsdx, dtdx, dsdy, dtdy, texel);
            for (int ch = 0; ch < 4; ++ch) color[ch] = prim[ch];
            tex_env_spec(env, tex.base_format, color, texel, result);
            for (int ch = 0; ch < 4; ++ch) out[ch] = static_cast<float>(result[ch]);
        } else {
            const int qx = pair ? x & ~3 : x & ~1;
            const bool sampled = live >> j & 1;
            if (sampled && qx != sampled_qx) {
                // Only the quads with live fragments of the span from x on (a pair's first: columns qx, qx + 1; its
                // second: qx + 2, qx + 3).
                auto reached = [&](int c0) {
                    unsigned any = 0;
                    for (int c = c0; c < c0 + 2; ++c)
                        if (c >= x && c < x0 + n) any |= static_cast<unsigned>(live >> (c - x0) & 1);
                    return any;
                };
                quad_texels(qx, reached(qx) | reached(qx + 2) << 1, texels);
                sampled_qx = qx;
            }
            const float* const texel = sampled ? texels[texel_at(x, qx)] : zero_texel;
            tex_env_llvmpipe(env, tex.base_format, prim, texel, out, dc.arithmetic.fma);
        }
        for (int ch = 0; ch < 3; ++ch) out[ch] = out[ch] + sec[ch];
        for (int ch = 0; ch < 4; ++ch) col[ch][j] = out[ch];
    }
}

// lit: with a fragment shader, the span's colours, shaded by flush_lit (rgba[c][j] for pixel x0 + j).
template <bool Fused, int Simd, bool Extra>
[[gnu::always_inline]] inline void shade_span(const DrawContext& dc, const Triangle& t, int x0, int n, int py,
                                              const float* const* lit = nullptr) {
    const FragmentOps& ops = dc.ops;
    const bool fog = Extra && dc.fog.enabled;
    const FragmentShader* fragment = dc.state.fragment;
    const float fy = static_cast<float>(py);
    const std::size_t i0 = pixel_index(ops, x0, py);
    SpanOut o;
    std::uint32_t* z24 = o.z24;
    auto& col = o.col;
    auto& u8 = o.u8;
    const bool textured = Extra && dc.state.texture && !fragment; // issue 19
    // Fogged colours: the lanes' float planes, fogged below, then converted (AVX2), else the scalar path below.
    const bool smooth = !fragment && !t.flatshade && !(fog && Simd != 2) && !textured;
    if constexpr (Simd == 2) smooth_span_avx2(t, x0, n, fy, smooth, ops.rgba8 && !fog, o);
    if constexpr (Simd == 1) smooth_span_sse2(t, x0, n, fy, smooth, ops.rgba8, o);
    const bool colored = Simd != 0 && smooth; // col is done
    bool converted = colored && !fog;        // col (and u8 for rgba8) are done
    // The pixels' x as floats, for the scalar evaluations below only (the lanes, the textured, lit and flat spans
    // make their own or need none).
    float fx[kChunk];
    const bool scalar_x = Simd == 0 || (fog && Simd != 2) || (!fragment && !textured && !t.flatshade && !colored);
    if (scalar_x)
        for (int j = 0; j < n; ++j) fx[j] = static_cast<float>(x0 + j);
    if constexpr (Simd == 0)
        for (int j = 0; j < n; ++j) z24[j] = z24_from_z(eval<Fused>(t.cz, fx[j], fy));
    // Issue 17: polygon offset (lp_bld_interp.c: the offset added to the interpolated z, before the depth test's
    // clamp and conversion); the depth again with it, where a triangle has one.
    if (Extra && t.offset) [[unlikely]]
        for (int j = 0; j < n; ++j)
            z24[j] = z24_from_z(eval<Fused>(t.cz, static_cast<float>(x0 + j), fy) + t.zoffset);

    if (fragment) {
        for (int ch = 0; ch < 4; ++ch) std::memcpy(col[ch], lit[ch], sizeof(float) * static_cast<std::size_t>(n));
    } else if (textured) [[unlikely]] {
        textured_span<Fused, Simd>(dc, t, x0, n, py, col, z24, i0);
        converted = false;
        if constexpr (Simd == 2)
            if (ops.rgba8 && !fog && dc.arithmetic.profile != Profile::spec) { // lanes past n: the padded planes
                unorm8_planes_avx2(col, n, u8);
                converted = true;
            }
    } else if (t.flatshade) {
        glm::vec4 out = t.flat[0];
        if (t.nsets > 1) {
            out.r = out.r + t.flat[1].r;
            out.g = out.g + t.flat[1].g;
            out.b = out.b + t.flat[1].b;
        }
        // One colour for the span (flat shading, or an unlit uniform colour): converted to unorm8 once, unless fog
        // changes it per fragment below. Into rgba8 without issue 17's steps only the unorm8 planes are read (the
        // float planes are for float buffers, fog and the alpha test).
        const bool floats = !ops.rgba8 || Extra;
        for (int ch = 0; ch < 4; ++ch) {
            const float c = out[ch];
            if (floats) {
                if constexpr (Simd == 2) fill_plane_avx2(col[ch], n, c); // whole groups of eight (the planes hold kChunk)
                else
                    for (int j = 0; j < n; ++j) col[ch][j] = c;
            }
            if (ops.rgba8 && !fog) std::memset(u8[ch], unorm8_llvmpipe(c), kChunk); // whole plane: two stores
        }
        converted = !fog;
    } else if (!colored) {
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

    // Issue 17: fog, on the final fragment colour (before any later fragment operation); rs_fog.cpp.
    if (fog) [[unlikely]] {
        alignas(32) float fogc[kChunk];
        float* const rgb[3] = {col[0], col[1], col[2]};
        if constexpr (Simd == 2) {
            // In lanes, whole groups of eight (the planes hold kChunk; the lanes past n are ignored).
            fog_coords_avx2(t, x0, n, fy, fogc);
            apply_fog(dc.fog, fogc, (n + 7) & ~7, rgb);
        } else {
            for (int j = 0; j < n; ++j) fogc[j] = eval<Fused>(t.cf, fx[j], fy) * (1.0f / eval<Fused>(t.cw, fx[j], fy));
            apply_fog(dc.fog, fogc, n, rgb);
        }
    }
    if (ops.rgba8 && !converted) {
        if constexpr (Simd == 2) unorm8_planes_avx2(col, n, u8);
        else
            for (int ch = 0; ch < 4; ++ch)
                for (int j = 0; j < n; ++j) u8[ch][j] = unorm8_llvmpipe(col[ch][j]);
    }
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
            if (Extra && ops.kills && !fragment_survives(ops, x0 + j, py, col[3][j])) continue; // issue 17
            if (!fragment_tests(ops, i, z24[j])) continue;
            const std::uint8_t rgba[4] = {u8[0][j], u8[1][j], u8[2][j], u8[3][j]};
            store_rgba8<Extra>(ops, i, rgba);
        }
    } else {
        const float* const planes[4] = {col[0] + first, col[1] + first, col[2] + first, col[3] + first};
        if (write_span_rgba32f(ops, at, n - first, z24 + first, planes)) return;
        for (int j = first; j < n; ++j) {
            const std::size_t i = i0 + static_cast<std::size_t>(j);
            if (Extra && ops.kills && !fragment_survives(ops, x0 + j, py, col[3][j])) continue; // issue 17
            if (!fragment_tests(ops, i, z24[j])) continue;
            const float rgba[4] = {col[0][j], col[1][j], col[2][j], col[3][j]};
            store_rgba32f<Extra>(ops, i, rgba);
        }
    }
}

template <bool Fused>
[[gnu::always_inline]] inline void gather_lit(const Triangle& t, LitBatch& b, int x0, int n, int py) {
    const float fy = static_cast<float>(py);
    float fx[kChunk], oow[kChunk];
    for (int j = 0; j < n; ++j) fx[j] = static_cast<float>(x0 + j);
    for (int j = 0; j < n; ++j) oow[j] = 1.0f / eval<Fused>(t.cw, fx[j], fy);
    for (int k = 0; k < kVaryings; ++k) {
        float* const v = b.var[k] + b.count;
        for (int j = 0; j < n; ++j) v[j] = eval<Fused>(t.cv[k], fx[j], fy) * oow[j];
    }
    b.run[b.runs++] = {x0, n, py};
    b.count += n;
}

template <bool Fused, int Simd, bool Extra>
[[gnu::always_inline]] inline void flush_lit_body(const DrawContext& dc, const Triangle& t, LitBatch& b) {
    const int padded = (b.count + 7) & ~7; // the lanes past count read the last fragment again
    for (int k = 0; k < kVaryings; ++k)
        for (int j = b.count; j < padded; ++j) b.var[k][j] = b.var[k][b.count - 1];
    const float* varying[kVaryings];
    for (int k = 0; k < kVaryings; ++k) varying[k] = b.var[k];
    float* const rgba[4] = {b.rgba[0], b.rgba[1], b.rgba[2], b.rgba[3]};
    dc.state.fragment->shade_span(varying, b.count, t.front, rgba);
    if constexpr (Simd == 2 && !Extra)
        if (dc.ops.span_simd) { // issue 20: the runs written in one pass
            lit_runs_avx2(dc, t, b);
            b.count = b.runs = 0;
            return;
        }
    int first = 0;
    for (int r = 0; r < b.runs; ++r) {
        const LitBatch::Run& run = b.run[r];
        const float* const lit[4] = {b.rgba[0] + first, b.rgba[1] + first, b.rgba[2] + first, b.rgba[3] + first};
        shade_span<Fused, Simd, Extra>(dc, t, run.x0, run.n, run.py, lit);
        first += run.n;
    }
    b.count = b.runs = 0;
}
// Out of line (one copy of shade_span per variant, not one per run site); the fused AVX2 one compiled as
// rasterize_fma_steps is.
template <bool Fused, int Simd, bool Extra>
[[gnu::noinline]] void flush_lit(const DrawContext& dc, const Triangle& t, LitBatch& b) {
    flush_lit_body<Fused, Simd, Extra>(dc, t, b);
}
template <bool Extra>
[[gnu::target("avx2,fma"), gnu::flatten, gnu::noinline]] void flush_lit_fma(const DrawContext& dc, const Triangle& t,
                                                                            LitBatch& b) {
    flush_lit_body<true, 2, Extra>(dc, t, b);
}

template <bool Fused, int Simd, bool Extra>
[[gnu::always_inline]] inline void finish_lit(const DrawContext& dc, const Triangle& t, LitBatch& b) {
    if (b.count == 0) return;
    if constexpr (Simd == 2) flush_lit_fma<Extra>(dc, t, b);
    else flush_lit<Fused, Simd, Extra>(dc, t, b);
}

// One covered run (at most kChunk pixels): shaded now, or with a fragment shader gathered into `lit`.
template <bool Fused, int Simd, bool Extra>
[[gnu::always_inline]] inline void cover_run(const DrawContext& dc, const Triangle& t, LitBatch* lit, int x0, int n,
                                             int py) {
    if (!lit) return shade_span<Fused, Simd, Extra>(dc, t, x0, n, py);
    if (lit->count + n > LitBatch::kMax) finish_lit<Fused, Simd, Extra>(dc, t, *lit);
    if constexpr (Simd == 2) gather_lit_avx2(t, *lit, x0, n, py);
    else gather_lit<Fused>(t, *lit, x0, n, py);
}

// The pixel loop: exact integer edge functions stepped per pixel (the same int64 values as
// c + (dcdy*y - dcdx*x) * FIXED_ONE, in wrapping arithmetic), covered runs shaded together.
template <bool Fused, int Simd, bool Extra>
[[gnu::always_inline]] inline void rasterize(const DrawContext& dc, const Triangle& t) {
    using U = std::uint64_t;
    LitBatch batch;
    LitBatch* const lit = dc.state.fragment ? &batch : nullptr;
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
            for (int x0 = run; x0 < px; x0 += kChunk)
                cover_run<Fused, Simd, Extra>(dc, t, lit, x0, std::min(kChunk, px - x0), py);
            continue;
        }
        int run = -1; // first pixel of the current covered run
        for (int px = t.bx0; px <= t.bx1; ++px) {
            const bool inside = std::int64_t(v[0]) > 0 && std::int64_t(v[1]) > 0 && std::int64_t(v[2]) > 0;
            for (int e = 0; e < 3; ++e) v[e] += step[e];
            if (inside) {
                if (run < 0) run = px;
                if (px - run + 1 == kChunk) {
                    cover_run<Fused, Simd, Extra>(dc, t, lit, run, kChunk, py);
                    run = -1;
                }
            } else if (run >= 0) {
                cover_run<Fused, Simd, Extra>(dc, t, lit, run, px - run, py);
                run = -1;
            }
        }
        if (run >= 0) cover_run<Fused, Simd, Extra>(dc, t, lit, run, t.bx1 + 1 - run, py);
    }
    if (lit) finish_lit<Fused, Simd, Extra>(dc, t, *lit);
}

// Hardware FMA (the only variant that runs fused where the CPU has FMA and AVX2), and AVX2 for the
// edge functions: four pixels' values at once in int64 lanes (the same wrapping sums and signed tests
// as rasterize's scalar loop, stepped by x and, row to row, by y), each row's coverage as bit masks of
// up to 64 pixels whose runs are shaded.
// flatten: the AVX2 span helpers inlined into both variants (as into the one loop there was before Extra).
template <bool Extra>
[[gnu::target("avx2,fma"), gnu::flatten]] void rasterize_fma_steps(const DrawContext& dc, const Triangle& t) {
    __m256i row[3], step4[3], down[3];
    edge_rows_avx2(t, row, step4, down);
    const __m256i zero = _mm256_setzero_si256();
    LitBatch batch;
    LitBatch* const lit = dc.state.fragment ? &batch : nullptr;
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
                cover_run<true, 2, Extra>(dc, t, lit, base + first, length, py);
                if (first + length >= 64) break;
                mask &= ~std::uint64_t(0) << (first + length);
            }
        }
        for (int e = 0; e < 3; ++e) row[e] = _mm256_add_epi64(row[e], down[e]);
    }
    if (lit) finish_lit<true, 2, Extra>(dc, t, *lit);
}

// Whether a triangle takes one of issue 17's per-fragment steps (shade_span's Extra).
bool extra_steps(const DrawContext& dc, const Triangle& t) {
    return t.offset || dc.fog.enabled || dc.ops.kills || dc.ops.blend || dc.state.texture;
}

[[gnu::target("avx2,fma")]] void rasterize_fma(const DrawContext& dc, const Triangle& t) {
    // Issue 20: the alpha test alone of issue 17's steps, where the span writer's state allows the rest.
    const bool alpha_only = dc.ops.alpha_simd && !t.offset && !dc.fog.enabled && !dc.ops.blend && !dc.state.texture;
    if (alpha_only && !dc.state.fragment) triangle_rows_avx2(dc, t);
    else if (extra_steps(dc, t)) rasterize_fma_steps<true>(dc, t);
    else if (!dc.state.fragment && dc.ops.span_simd) triangle_rows_avx2(dc, t); // issue 20: one pass
    else rasterize_fma_steps<false>(dc, t);
}

// Fused through libm's fmaf, where the CPU lacks FMA, and unfused: compiled once each, with the steps tested per
// span (two copies each would triple this file's compile time for paths that run only without FMA or AVX2).
void rasterize_fused_libm(const DrawContext& dc, const Triangle& t) { rasterize<true, 0, true>(dc, t); }
void rasterize_unfused(const DrawContext& dc, const Triangle& t) { rasterize<false, 1, true>(dc, t); }

// Issue 20: the runs of a line or point (shade_runs_llvmpipe), in the variants of the triangles' loops above.
template <bool Fused, int Simd, bool Extra>
[[gnu::always_inline]] inline void shade_runs(const DrawContext& dc, const Triangle& t, const SpanRun* runs,
                                              int count) {
    LitBatch batch;
    LitBatch* const lit = dc.state.fragment ? &batch : nullptr;
    for (int r = 0; r < count; ++r)
        for (int x0 = runs[r].x0, end = runs[r].x0 + runs[r].n; x0 < end; x0 += kChunk)
            cover_run<Fused, Simd, Extra>(dc, t, lit, x0, std::min(kChunk, end - x0), runs[r].py);
    if (lit) finish_lit<Fused, Simd, Extra>(dc, t, *lit);
}
template <bool Extra>
[[gnu::target("avx2,fma"), gnu::flatten]] void shade_runs_fma(const DrawContext& dc, const Triangle& t,
                                                              const SpanRun* runs, int count) {
    shade_runs<true, 2, Extra>(dc, t, runs, count);
}

} // namespace

namespace {

// The last Triangle::serial this thread gave.
thread_local std::uint64_t triangle_serial = 0;

// llvmpipe's setup (lp_setup_tri.c do_triangle_ccw), then its pixel loop; with Fast (shim:fast, chosen per draw by
// DrawContext::setup), shim:fast's loop wherever the triangle's planes fit it.
template <bool Fast>
void setup_general(const DrawContext& dc, const ClipVertex& in0, const ClipVertex& in1, const ClipVertex& in2) {
    const ClipVertex* v0 = &in0;
    const ClipVertex* v1 = &in1;
    const ClipVertex* v2 = &in2;
    std::int32_t x[3] = {snap(v0->win.x), snap(v1->win.x), snap(v2->win.x)};
    std::int32_t y[3] = {snap(v0->win.y), snap(v1->win.y), snap(v2->win.y)};
    std::int64_t area = std::int64_t(wrap_sub(x[0], x[1])) * wrap_sub(y[2], y[0]) -
                        std::int64_t(wrap_sub(x[2], x[0])) * wrap_sub(y[0], y[1]);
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
    t.serial = ++triangle_serial;
    Plane* plane = t.plane;
    const std::int32_t dcdy_[3] = {wrap_sub(x[0], x[1]), wrap_sub(x[1], x[2]), wrap_sub(x[2], x[0])};
    const std::int32_t dcdx_[3] = {wrap_sub(y[0], y[1]), wrap_sub(y[1], y[2]), wrap_sub(y[2], y[0])};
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
    t.bx0 = std::max(dc.clip_x0, static_cast<int>(wrap_add(minx, 255) >> kFixedOrder));
    t.bx1 = std::min(dc.clip_x1 - 1, static_cast<int>(wrap_add(maxx, 255) >> kFixedOrder));
    t.by0 = std::max(dc.clip_y0, static_cast<int>(wrap_add(miny, 255) >> kFixedOrder));
    t.by1 = std::min(dc.clip_y1 - 1, static_cast<int>(wrap_add(maxy, 256) >> kFixedOrder));
    if (t.bx0 > t.bx1 || t.by0 > t.by1) return;
    t.convex = minx > -(1 << 28) && maxx < (1 << 28) && miny > -(1 << 28) && maxy < (1 << 28); // every vertex
    // ... and the pixel rectangle below 2^20 pixels, so (dcdy*y - dcdx*x) * 256 < 2^58.
    t.convex = t.convex && t.bx0 > -(1 << 20) && t.bx1 < (1 << 20) && t.by0 > -(1 << 20) && t.by1 < (1 << 20);

    const Setup s = attribute_setup(*v0, *v1, *v2);

    const bool fused = dc.arithmetic.fma && dc.arithmetic.profile != Profile::softpipe;
    // shim:fast trades perspective-correct colours for a plane per colour (its AVX2 span only).
    t.affine = dc.arithmetic.profile == Profile::fast && !dc.state.fragment && !dc.fog.enabled && !dc.state.texture && fused &&
               dc.arithmetic.cpu.avx2_fma();
    t.cz = s.linear(v0->win.z, v1->win.z, v2->win.z);
    // Issue 17: llvmpipe's own offset of filled triangles (lp_state_setup.c lp_do_offset_tri, on the setup's
    // vertex order): (res1, res2) = cross(d20, d01).xy-style products of d01 = v0 - v1 and d20 = v2 - v0, times
    // ooa = 1 / (dx01 dy20 - dy01 dx20), made absolute; the larger (unordered: the first) times the factor, plus the
    // units times twice the 24-bit resolvable difference (in double, then float).
    if (dc.state.offset_fill && !dc.softpipe && (dc.state.offset_factor != 0.0f || dc.state.offset_units != 0.0f)) {
        const float dx01 = v0->win.x - v1->win.x, dy01 = v0->win.y - v1->win.y, dz01 = v0->win.z - v1->win.z;
        const float dx20 = v2->win.x - v0->win.x, dy20 = v2->win.y - v0->win.y, dz20 = v2->win.z - v0->win.z;
        const float ooa = 1.0f / (dx01 * dy20 - dy01 * dx20);
        const float res1 = dz20 * dy01 - dy20 * dz01;
        const float res2 = dx20 * dz01 - dz20 * dx01;
        const float dzdx = std::fabs(res1 * ooa), dzdy = std::fabs(res2 * ooa);
        const float max = !(dzdx <= dzdy) ? dzdx : dzdy;
        const float mult = max * dc.state.offset_factor;
        const float units = static_cast<float>(static_cast<double>(dc.state.offset_units) * (1.0 / 16777215.0) * 2.0);
        t.offset = true;
        t.zoffset = units + mult;
    }
    if (!t.affine) t.cw = s.linear(v0->win.w, v1->win.w, v2->win.w);

    const int face = color_face(dc.state, front);
    t.nsets = color_sets(dc.state);
    t.flatshade = constant_color(dc.state);
    t.front = front;
    // shim:fast's own pixel loop where it applies (else the ones below, colours still planes).
    if constexpr (Fast)
        if (t.convex && !t.offset && rasterize_fast_planes(dc, t, s, *v0, *v1, *v2, face)) return;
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

    // Issue 17: the fog coordinate, perspective-correct like the colours (emit_perspective_coef).
    if (dc.fog.enabled) t.cf = s.linear(v0->fog * v0->win.w, v1->fog * v1->win.w, v2->fog * v2->win.w);
    // Issue 19: the texture coordinate's s, t and q, perspective-correct like the colours.
    if (dc.state.texture && !dc.state.fragment)
        for (int k = 0; k < 3; ++k) {
            const int c = k == 2 ? 3 : k;
            t.ct[k] = s.linear(v0->texcoord[c] * v0->win.w, v1->texcoord[c] * v1->win.w, v2->texcoord[c] * v2->win.w);
        }

    if (!fused)
        rasterize_unfused(dc, t);
    else if (dc.arithmetic.cpu.avx2_fma())
        rasterize_fma(dc, t);
    else
        rasterize_fused_libm(dc, t);
}

} // namespace

void shade_runs_llvmpipe(const DrawContext& dc, const Triangle& t, const SpanRun* runs, int count) {
    if (count == 0) return;
    const bool fused = dc.arithmetic.fma && dc.arithmetic.profile != Profile::softpipe;
    if (!fused) shade_runs<false, 1, true>(dc, t, runs, count);
    else if (!dc.arithmetic.cpu.avx2_fma()) shade_runs<true, 0, true>(dc, t, runs, count);
    else if (extra_steps(dc, t)) shade_runs_fma<true>(dc, t, runs, count);
    else shade_runs_fma<false>(dc, t, runs, count);
}

void setup_triangle_llvmpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2) {
    setup_general<false>(dc, v0, v1, v2);
}
void setup_triangle_llvmpipe_fast(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                                  const ClipVertex& v2) {
    setup_general<true>(dc, v0, v1, v2);
}

} // namespace ffshim::raster
