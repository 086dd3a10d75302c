// llvmpipe's triangle setup as the raster files share it (rs_llvmpipe.cpp, and shim:fast's rs_fast*.cpp, which
// keep llvmpipe's coverage and depth): fixed-point constants, edge planes, attribute planes and the triangle the
// general pixel loop reads.
#pragma once

#include "rs_internal.h"

#include <immintrin.h>

#include <cstdint>

namespace ffshim::raster {

inline constexpr int kFixedOrder = 8; // FIXED_ORDER: sub-pixel bits
inline constexpr float kFixedOne = 256.0f;
inline constexpr std::int64_t kFixedOne32 = 256;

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

// Everything the pixel loop reads, from setup_triangle_llvmpipe.
struct Triangle {
    Plane plane[3];
    int bx0, bx1, by0, by1; // pixel bounding box (inclusive), y down
    Coef cz, cw;
    Coef cc[2][4];
    glm::vec4 flat[2];
    Coef cv[kVaryings];
    Coef cf; // issue 17: the fog coordinate times 1/w (DrawContext::fog enabled)
    Coef ct[3]; // issue 19: the texture coordinate's s, t and q times 1/w (RasterState::texture set)
    int nsets;
    bool flatshade;
    bool front;
    bool convex; // no edge function value can wrap around int64 (every |coordinate| < 2^28 in fixed point)
    bool affine; // shim:fast: colours interpolated linearly in window space (cc holds colours, not colour/w)
    // Issue 17: llvmpipe's polygon offset of a filled triangle (lp_do_offset_tri), added to each fragment's
    // interpolated z; offset says whether there is one (GL_POLYGON_OFFSET_FILL with a nonzero factor or units).
    bool offset = false;
    float zoffset = 0.0f;
    // A number of its own per thread, set by llvmpipe's setup (1, 2, ...): a textured span keeps the sampler and the
    // even row's texels for the triangle's next spans (textured_span's TexturedRun). 0 (lines' and points' runs,
    // whose planes and box are unset): nothing kept.
    std::uint64_t serial = 0;
};

// Issue 20: lines and points (rs_lines.cpp), whose coverage is not a triangle's, shaded by the triangles' pixel loop:
// each run (pixels x0..x0+n-1 of row py, y down) shaded and written in order as a triangle's span of the same
// attribute planes is (its planes and box are not read: serial 0), its variant chosen as for a triangle.
struct SpanRun {
    int x0, n, py;
};
void shade_runs_llvmpipe(const DrawContext& dc, const Triangle& t, const SpanRun* runs, int count);

// Its member functions are always inlined, so each file compiles them with its own instruction set.
struct Setup {
    // init_args() of lp_state_setup.c: shared terms of every attribute's plane equation.
    float x0_center, y0_center, dx01_ooa, dy01_ooa, dx20_ooa, dy20_ooa;

    // linear() of four attributes at once: the same operations lane by lane, so the same bits.
    [[gnu::always_inline]] Coef4 linear4(__m128 a0, __m128 a1, __m128 a2) const {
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

    [[gnu::always_inline]] Coef linear(float a0, float a1, float a2) const {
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

// The functions below are compiled into each file that calls them with that file's instruction set (an
// unnamed namespace: no shared out-of-line copy that one file's AVX could leak into another's).
namespace {

// Two's complement int32 arithmetic on fixed-point positions, as llvmpipe's SSE does it (calc_fixed_position's
// _mm_sub_epi32 for dx01, dy01 ...; the bounding box's int sums): a position that overflowed the conversion
// (cvtps2dq gives INT_MIN for NaN and for |v| * 256 >= 2^31) wraps, as in Mesa, instead of being undefined.
inline std::int32_t wrap_sub(std::int32_t a, std::int32_t b) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}
inline std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}

// calc_fixed_position: (v - pixel_offset) * FIXED_ONE, converted with cvtps2dq (round to nearest
// even in the default MXCSR mode).
inline std::int32_t snap(float v) { return _mm_cvtss_si32(_mm_set_ss((v - 0.5f) * kFixedOne)); }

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

// Which colours a triangle reads: the back face's under two-sided lighting, and how many sets (colour sum: 2).
inline int color_face(const RasterState& st, bool front) { return (st.two_side && !front && !st.fragment) ? 1 : 0; }
inline int color_sets(const RasterState& st) { return (st.color_sum && !st.fragment) ? 2 : 1; }

} // namespace

} // namespace ffshim::raster
