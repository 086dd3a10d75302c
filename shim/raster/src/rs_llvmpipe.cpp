// llvmpipe's triangle setup and rasterization (Mesa 22.3 lp_setup_tri.c, lp_state_setup.c,
// lp_bld_interp.c): 8-bit sub-pixel snapping, exact integer edge functions with the bottom-left
// fill rule, float plane equations for the attributes on the unsnapped positions.
#include "rs_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ffshim::raster {

namespace {

constexpr int kFixedOrder = 8; // FIXED_ORDER: sub-pixel bits
constexpr float kFixedOne = 256.0f;

// calc_fixed_position: (v - pixel_offset) * FIXED_ONE, converted with cvtps2dq (round to nearest
// even in the default MXCSR mode).
std::int32_t snap(float v) { return static_cast<std::int32_t>(std::nearbyint((v - 0.5f) * kFixedOne)); }

struct Plane {
    // lp_rast_plane: inside when c + dcdy*y - dcdx*x > 0 at pixel (x, y) in fixed point.
    std::int64_t c, dcdx, dcdy;
};

struct Coef {
    float a0, dadx, dady;
};

struct Setup {
    // init_args() of lp_state_setup.c: shared terms of every attribute's plane equation.
    float x0_center, y0_center, dx01_ooa, dy01_ooa, dx20_ooa, dy20_ooa;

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

// lp_bld_interp.c attribs_update_simple: a = fmuladd(dady, y, fmuladd(dadx, x, a0)).
inline float eval(const Coef& c, float px, float py, bool fused) {
    if (fused) return std::fma(c.dady, py, std::fma(c.dadx, px, c.a0));
    const float a = c.a0 + c.dadx * px;
    return a + c.dady * py;
}

} // namespace

void setup_triangle_llvmpipe(const DrawContext& dc, const ClipVertex& in0, const ClipVertex& in1,
                             const ClipVertex& in2) {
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
    Plane plane[3];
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
    const int bx0 = std::max(dc.clip_x0, static_cast<int>((minx + 255) >> kFixedOrder));
    const int bx1 = std::min(dc.clip_x1 - 1, static_cast<int>((maxx + 255) >> kFixedOrder));
    const int by0 = std::max(dc.clip_y0, static_cast<int>((miny + 255) >> kFixedOrder));
    const int by1 = std::min(dc.clip_y1 - 1, static_cast<int>((maxy + 256) >> kFixedOrder));
    if (bx0 > bx1 || by0 > by1) return;

    // Attribute setup on the unsnapped float positions (lp_state_setup.c init_args).
    Setup s;
    s.x0_center = v0->win.x - 0.5f;
    s.y0_center = v0->win.y - 0.5f;
    const float dx01 = v0->win.x - v1->win.x, dy01 = v0->win.y - v1->win.y;
    const float dx20 = v2->win.x - v0->win.x, dy20 = v2->win.y - v0->win.y;
    const float e = dx01 * dy20, f = dy01 * dx20;
    const float ooa = 1.0f / (e - f);
    s.dy20_ooa = dy20 * ooa;
    s.dy01_ooa = dy01 * ooa;
    s.dx20_ooa = dx20 * ooa;
    s.dx01_ooa = dx01 * ooa;

    const Coef cz = s.linear(v0->win.z, v1->win.z, v2->win.z);
    const Coef cw = s.linear(v0->win.w, v1->win.w, v2->win.w);

    const int face = (dc.state.two_side && !front && !dc.state.fragment) ? 1 : 0;
    const int nsets = (dc.state.color_sum && !dc.state.fragment) ? 2 : 1;
    Coef cc[2][4];
    glm::vec4 flat[2];
    const bool flatshade = dc.state.flat && !dc.state.fragment;
    for (int k = 0; k < nsets && !dc.state.fragment; ++k) {
        if (flatshade) {
            flat[k] = v2->color[face][k]; // emit_constant_coef from the provoking vertex
            continue;
        }
        for (int ch = 0; ch < 4; ++ch) {
            // emit_perspective_coef: premultiply by 1/w (position w holds 1/w).
            const float a0 = v0->color[face][k][ch] * v0->win.w;
            const float a1 = v1->color[face][k][ch] * v1->win.w;
            const float a2 = v2->color[face][k][ch] * v2->win.w;
            cc[k][ch] = s.linear(a0, a1, a2);
        }
    }

    // Per-pixel lighting's varyings: perspective-correct like the colours (emit_perspective_coef).
    const FragmentShader* fragment = dc.state.fragment;
    Coef cv[kVaryings];
    if (fragment)
        for (int k = 0; k < kVaryings; ++k)
            cv[k] = s.linear(v0->varying[k] * v0->win.w, v1->varying[k] * v1->win.w, v2->varying[k] * v2->win.w);

    const bool fused = dc.arithmetic.fma && dc.arithmetic.profile != Profile::softpipe;
    for (int py = by0; py <= by1; ++py) {
        for (int px = bx0; px <= bx1; ++px) {
            bool inside = true;
            for (const Plane& p : plane) {
                const std::int64_t v = p.c + (p.dcdy * py - p.dcdx * px) * (std::int64_t(1) << kFixedOrder);
                if (v <= 0) {
                    inside = false;
                    break;
                }
            }
            if (!inside) continue;
            const float fx = static_cast<float>(px), fy = static_cast<float>(py);
            glm::vec4 color[2]{};
            if (fragment) {
                const float oow = 1.0f / eval(cw, fx, fy, fused);
                float var[kVaryings];
                for (int k = 0; k < kVaryings; ++k) var[k] = eval(cv[k], fx, fy, fused) * oow;
                color[0] = fragment->shade(fragment_in(var, front));
            } else if (flatshade) {
                color[0] = flat[0];
                if (nsets > 1) color[1] = flat[1];
            } else {
                const float w = eval(cw, fx, fy, fused);
                const float oow = 1.0f / w; // lp_build_rcp: a correctly rounded division
                for (int k = 0; k < nsets; ++k)
                    for (int ch = 0; ch < 4; ++ch) color[k][ch] = eval(cc[k][ch], fx, fy, fused) * oow;
            }
            glm::vec4 out = color[0];
            if (nsets > 1) {
                // Fixed-function colour sum: primary + secondary, RGB only, unclamped.
                out.r = out.r + color[1].r;
                out.g = out.g + color[1].g;
                out.b = out.b + color[1].b;
            }
            // Depth: min(z, 1) in the interpolator (lp_bld_interp.c), then to unorm24 by
            // iround(z * (2^24 - 1)) (lp_build_clamped_float_to_unsigned_norm, 24 = mantissa+1).
            float z = eval(cz, fx, fy, fused);
            z = std::min(z, 1.0f);
            float zs = z * 16777215.0f;
            if (!(zs > 0.0f)) zs = 0.0f;
            const auto z24 = static_cast<std::uint32_t>(std::nearbyint(zs));
            write_fragment(dc, px, py, z24, out);
        }
    }
}

} // namespace ffshim::raster
