// Issue 17: the pixel rectangles of glBitmap and glDrawPixels (ffshim/raster.h, draw_pixel_rect), as Mesa 22.3's
// state tracker draws them: a textured quad covering whole pixels, at the raster position's depth
// (docs/mesa-facts.md, "Raster position, bitmaps and pixel rectangles").
#include "rs_internal.h"
#include "rs_llvmpipe.h"

#include <algorithm>

#include <immintrin.h>

namespace ffshim {

using namespace raster;

void draw_pixel_rect(Framebuffer& fb, int x, int y, int width, int height, float window_z,
                     std::span<const glm::vec4> colors, std::span<const std::uint8_t> mask, const RasterState& state,
                     const Arithmetic& arithmetic) {
    if (fb.width() <= 0 || fb.height() <= 0 || width <= 0 || height <= 0) return;
    const bool softpipe = arithmetic.profile == Profile::softpipe;
    // The pixels of the rectangle inside the framebuffer and the scissor box (window, y up, exclusive max).
    long long x0 = std::max(x, 0), y0 = std::max(y, 0);
    long long x1 = std::min<long long>(static_cast<long long>(x) + width, fb.width());
    long long y1 = std::min<long long>(static_cast<long long>(y) + height, fb.height());
    if (state.scissor.enabled) {
        const Scissor& sc = state.scissor;
        x0 = std::max<long long>(x0, sc.x);
        y0 = std::max<long long>(y0, sc.y);
        x1 = std::min<long long>(x1, static_cast<long long>(sc.x) + sc.width);
        y1 = std::min<long long>(y1, static_cast<long long>(sc.y) + sc.height);
    }
    if (x1 <= x0 || y1 <= y0) return;
    // draw_bitmap_quad / draw_textured_quad: z * 2 - 1 as the quad's clip z (w = 1), then the viewport of
    // cso_set_viewport_dims (scale 0.5, translate 0.5); a constant plane evaluates to that value at every pixel.
    const float zc = window_z * 2.0f - 1.0f;
    const float zw = zc * 0.5f + 0.5f; // zc * 0.5 is exact: fused or not, the same float
    std::uint32_t z24;
    if (softpipe) {
        // sp_quad_depth_test's convert_quad_depth for triangles: clamped to [0, 2^24 - 1], then truncated.
        const float zs = std::clamp(zw * 16777215.0f, 0.0f, 16777215.0f);
        z24 = static_cast<std::uint32_t>(_mm_cvtt_ss2si(_mm_set_ss(zs)));
    } else {
        z24 = z24_from_z(zw);
    }
    DrawContext dc{fb, state, arithmetic, viewport_xform(state.viewport, fb.height()), softpipe, 0, 0,
                   fb.width(), fb.height(), fragment_ops(fb, state)};
    for (long long wy = y0; wy < y1; ++wy) {
        const std::size_t row = static_cast<std::size_t>(wy - y) * static_cast<std::size_t>(width);
        for (long long wx = x0; wx < x1; ++wx) {
            const std::size_t k = row + static_cast<std::size_t>(wx - x);
            if (!mask.empty() && !mask[k]) continue;
            write_fragment(dc, static_cast<int>(wx), fb.height() - 1 - static_cast<int>(wy), z24, colors[k]);
        }
    }
}

} // namespace ffshim
