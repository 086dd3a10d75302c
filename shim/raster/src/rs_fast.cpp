// shim:fast's raster, the part compiled for the baseline: the per-draw choice of its loop and setup, and the hand-off
// of llvmpipe's general setup to its loop (rs_fast.h).
#include "rs_fast.h"

#include <cstdint>
#include <cstdlib>

namespace ffshim::raster {

FastLoop fast_loop_for(const DrawContext& dc) {
    const Arithmetic& a = dc.arithmetic;
    if (a.profile != Profile::fast || dc.state.fragment || dc.fog.enabled || dc.state.texture || !a.fma || !a.cpu.avx2_fma() || !dc.ops.span_simd)
        return nullptr;
    const bool avx512 = a.avx512 && a.cpu.avx512();
    return avx512 ? fast_loop_avx512(dc.ops) : fast_loop_avx2(dc.ops);
}

void setup_triangle_fast(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2) {
    // A small triangle (a fine mesh's) by shim:fast's own setup; any other by llvmpipe's, then its loop.
    if (!setup_small_fast(dc, v0, v1, v2)) setup_triangle_llvmpipe_fast(dc, v0, v1, v2);
}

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

} // namespace ffshim::raster
