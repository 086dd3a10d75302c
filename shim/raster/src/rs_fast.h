// shim:fast's raster (rs_fast.cpp: per-draw choice and the general triangles' hand-off; rs_fast_avx2.cpp: the
// small-triangle setup and the eight-pixel loop; rs_fast_avx512.cpp: the sixteen-pixel loop). It keeps llvmpipe's
// coverage and depth (rs_llvmpipe.h) and trades the colours: planes in window space, one fma per channel.
#pragma once

#include "rs_llvmpipe.h"

#include <immintrin.h>

#include <cstdint>

namespace ffshim::raster {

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

// The loop of each fragment state, per instruction set: Loop<Rgba8, Func, ReplaceStencil>::run, compiled per depth
// function (GL_LESS, GL_LEQUAL, or GL_ALWAYS for any state without a depth test) and for the stencil replaced where
// the depth test passes or kept. Called from the file that compiles the loops, so each picks among its own.
template <template <bool, GLenum, bool> class Loop, bool Rgba8> FastLoop fast_loop_of_depth(const FragmentOps& ops) {
    const bool replace = ops.stencil && ops.stencil_depth_pass == GL_REPLACE;
    switch (ops.depth ? ops.depth_func : GL_ALWAYS) {
    case GL_LESS: return replace ? &Loop<Rgba8, GL_LESS, true>::run : &Loop<Rgba8, GL_LESS, false>::run;
    case GL_LEQUAL: return replace ? &Loop<Rgba8, GL_LEQUAL, true>::run : &Loop<Rgba8, GL_LEQUAL, false>::run;
    default: return replace ? &Loop<Rgba8, GL_ALWAYS, true>::run : &Loop<Rgba8, GL_ALWAYS, false>::run;
    }
}
template <template <bool, GLenum, bool> class Loop> FastLoop fast_loop_of(const FragmentOps& ops) {
    return ops.rgba8 ? fast_loop_of_depth<Loop, true>(ops) : fast_loop_of_depth<Loop, false>(ops);
}

// rs_fast_avx2.cpp (AVX2 and FMA): the eight-pixel loop for this fragment state.
FastLoop fast_loop_avx2(const FragmentOps& ops);
// rs_fast_avx512.cpp (AVX-512 F, VL, BW, DQ and BMI2): the sixteen-pixel loop.
FastLoop fast_loop_avx512(const FragmentOps& ops);

// rs_fast_avx2.cpp: shim:fast's setup of a small triangle; false, doing nothing, for a larger one.
bool setup_small_fast(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2);

// rs_fast.cpp: llvmpipe's general setup's triangle through dc.fast_loop where its edge functions fit int32.
bool rasterize_fast_planes(const DrawContext& dc, const Triangle& t, const Setup& s, const ClipVertex& v0,
                           const ClipVertex& v1, const ClipVertex& v2, int face);

// rs_llvmpipe.cpp: llvmpipe's setup, handing convex triangles to rasterize_fast_planes.
void setup_triangle_llvmpipe_fast(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                                  const ClipVertex& v2);

namespace {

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

} // namespace

} // namespace ffshim::raster
