// shim:fast's AVX2 raster: the small-triangle setup and the eight-pixel loop. This file is compiled for AVX2 and FMA
// (CMakeLists.txt) and runs only where Arithmetic::cpu has them (fast_loop_for, rs_fast.cpp).
#include "rs_fast.h"
#include "rs_fast_walk.h"
#include "rs_lanes_avx2.h"

#include <immintrin.h>

#include <cstdint>

namespace ffshim::raster {
namespace {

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
    walk_blocks<Lanes8>(f, t, shade_block);
}

template <bool Rgba8, GLenum Func, bool ReplaceStencil> struct Loop8 {
    static void run(const FragmentOps& f, const FastTriangle& t) { fast_loop<Rgba8, Func, ReplaceStencil>(f, t); }
};

// Below this extent in fixed point (32 pixels) either way, every edge function over a triangle's pixel rectangle
// padded to blocks of sixteen is below 2^29 in magnitude: at most |dcdx| (2 x extent + 17 pixels) + |dcdy| (2 y extent
// + 2 pixels) in 1/256 px, each slope and extent below 2^13.
constexpr std::int64_t kSmallExtent = std::int64_t(32) << kFixedOrder;

// shim:fast's setup of a triangle under kSmallExtent each way (the fine meshes' triangles), branch-free in SSE lanes:
// the same snapping, area, facing, culling, pixel rectangle and fill rule as setup_triangle_llvmpipe, the edge
// functions formed in int32 straight from the vertices relative to the rectangle's first pixel (the same values as
// its int64 planes, with no bound to check), the same float operations for the depth and colour planes. False, doing
// nothing, for a larger triangle.
} // namespace

bool setup_small_fast(const DrawContext& dc, const ClipVertex& in0, const ClipVertex& in1,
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
                                constant_color(dc.state));
    dc.fast_loop(dc.ops, t);
    return true;
}

FastLoop fast_loop_avx2(const FragmentOps& ops) { return fast_loop_of<Loop8>(ops); }

} // namespace ffshim::raster
