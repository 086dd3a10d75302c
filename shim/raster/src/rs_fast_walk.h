// shim:fast's walk over a triangle's pixel rectangle in blocks of L::kWidth pixels, shared by its AVX2 loop (eight
// lanes, rs_fast_avx2.cpp) and its AVX-512 loop (sixteen, rs_fast_avx512.cpp). Each of those files is compiled for its
// own instruction set, and the walk is always inlined into its loop, in an unnamed namespace: each file's copy is
// compiled for that file's instructions and shared with no other.
//
// L gives the lanes: Int, Float and Mask (covered lanes), kWidth, and splat, add, lane_times (lane k: k * step),
// columns (lane k: x0 + k as float), splat_f, add_f, madd_f (a * b + c, fused), inside (every edge function > 0),
// first_lanes (lanes below n), both (and), none. shade(i, inside, fx, fy, row) shades the block at storage index i:
// its covered lanes, columns fx, row fy, and the colours' row (a0 + dady * fy per channel, fused) it starts from.
// A triangle no wider than a block takes one block per row, its colours' row formed only where a pixel is covered.
#pragma once

#include "rs_fast.h"

namespace ffshim::raster {
namespace {

template <typename L, typename Shade>
[[gnu::always_inline]] inline void walk_blocks(const FragmentOps& f, const FastTriangle& t, Shade shade) {
    using Int = typename L::Int;
    using Float = typename L::Float;
    using Mask = typename L::Mask;
    constexpr int kWidth = L::kWidth;
    const int width = t.bx1 - t.bx0 + 1;
    const int padded = (width + kWidth - 1) & ~(kWidth - 1);
    const Mask tail = L::first_lanes(width - (padded - kWidth)); // the last block's columns
    Int row_e[3], down_e[3]; // row_e: the edge functions at the row's first block, stepped down a row at a time
    for (int e = 0; e < 3; ++e) {
        row_e[e] = L::add(L::splat(t.base[e]), L::lane_times(t.step_x[e]));
        down_e[e] = L::splat(t.step_y[e]);
    }
    const Float fx0 = L::columns(t.bx0);
    const auto color_row = [&](Float fy, Float (&row)[4]) [[gnu::always_inline]] {
        for (int ch = 0; ch < 4; ++ch) row[ch] = L::madd_f(L::splat_f(t.color.dady[ch]), fy, L::splat_f(t.color.a0[ch]));
    };
    if (padded == kWidth) {
        for (int py = t.by0; py <= t.by1; ++py) {
            const Mask inside = L::both(L::inside(row_e), tail);
            for (int e = 0; e < 3; ++e) row_e[e] = L::add(row_e[e], down_e[e]);
            if (L::none(inside)) continue;
            const Float fy = L::splat_f(static_cast<float>(py));
            Float row[4];
            color_row(fy, row);
            shade(pixel_index(f, t.bx0, py), inside, fx0, fy, row);
        }
        return;
    }
    Int block_x[3];
    for (int e = 0; e < 3; ++e) block_x[e] = L::splat(t.step_x[e] * kWidth);
    for (int py = t.by0; py <= t.by1; ++py) {
        Int ve[3] = {row_e[0], row_e[1], row_e[2]};
        for (int e = 0; e < 3; ++e) row_e[e] = L::add(row_e[e], down_e[e]);
        const Float fy = L::splat_f(static_cast<float>(py));
        Float row[4];
        color_row(fy, row);
        const std::size_t i_row = pixel_index(f, t.bx0, py);
        Float fx = fx0;
        for (int b = 0; b < padded; b += kWidth, fx = L::add_f(fx, L::splat_f(static_cast<float>(kWidth)))) {
            Mask inside = L::inside(ve);
            for (int e = 0; e < 3; ++e) ve[e] = L::add(ve[e], block_x[e]);
            if (b + kWidth == padded) inside = L::both(inside, tail);
            if (L::none(inside)) continue;
            shade(i_row + static_cast<std::size_t>(b), inside, fx, fy, row);
        }
    }
}

} // namespace
} // namespace ffshim::raster
