// Issue 17: blending (GL_BLEND, glBlendFuncSeparate, glBlendEquationSeparate, glBlendColor) as Mesa 22.3's drivers
// compute it (docs/mesa-facts.md, "Blending"):
// - llvmpipe into a unorm8 buffer blends the unorm8 source (the colour converted as without blending) with the unorm8
//   destination in 8-bit integer arithmetic (lp_bld_blend.c, lp_bld_arit.c): each term is a product of two unorm8
//   values, (t + (t >> 8) + 128) >> 8 of t = a * b (lp_build_mul_norm), and sums and differences saturate; measured:
//   complementary factors (SRC_ALPHA with ONE_MINUS_SRC_ALPHA, ...) take the same two products, no interpolation;
// - llvmpipe into a float buffer blends in float, unclamped, each term a product and the two added; an ADD of two
//   equal factors is distributed, (s + d) * f (measured);
// - softpipe (sp_quad_blend.c) blends in float: the source clamped to [0,1] for a unorm8 buffer, the destination
//   unorm8 * (1/255), the products and sum unfused, the result clamped and stored as float_to_ubyte.
#include "rs_internal.h"

#include <algorithm>

namespace ffshim::raster {

namespace {

using namespace blend_factor;

std::uint8_t pipe_factor(GLenum f) {
    switch (f) {
    case GL_ONE: return kOne;
    case GL_SRC_COLOR: return kSrcColor;
    case GL_SRC_ALPHA: return kSrcAlpha;
    case GL_DST_ALPHA: return kDstAlpha;
    case GL_DST_COLOR: return kDstColor;
    case GL_SRC_ALPHA_SATURATE: return kSrcAlphaSaturate;
    case GL_CONSTANT_COLOR: return kConstColor;
    case GL_CONSTANT_ALPHA: return kConstAlpha;
    case GL_ONE_MINUS_SRC_COLOR: return kInvSrcColor;
    case GL_ONE_MINUS_SRC_ALPHA: return kInvSrcAlpha;
    case GL_ONE_MINUS_DST_ALPHA: return kInvDstAlpha;
    case GL_ONE_MINUS_DST_COLOR: return kInvDstColor;
    case GL_ONE_MINUS_CONSTANT_COLOR: return kInvConstColor;
    case GL_ONE_MINUS_CONSTANT_ALPHA: return kInvConstAlpha;
    case GL_ZERO:
    default: return kZero;
    }
}

// MIN and MAX ignore the factors: gallium's state tracker gives them ONE and ONE (st_atom_blend.c).
void equation_factors(GLenum equation, std::uint8_t& src, std::uint8_t& dst) {
    if (equation == GL_MIN || equation == GL_MAX) src = dst = kOne;
}


// The value of factor f for channel k (alpha: k == 3), in T's unit `one`, with comp(x) = one - x.
template <typename T>
T factor(std::uint8_t f, int k, const T* s, const T* d, const T* c, T one) {
    switch (f) {
    case kOne: return one;
    case kSrcColor: return s[k];
    case kSrcAlpha: return s[3];
    case kDstAlpha: return d[3];
    case kDstColor: return d[k];
    case kSrcAlphaSaturate: return k == 3 ? one : std::min<T>(s[3], static_cast<T>(one - d[3]));
    case kConstColor: return c[k];
    case kConstAlpha: return c[3];
    case kInvSrcColor: return static_cast<T>(one - s[k]);
    case kInvSrcAlpha: return static_cast<T>(one - s[3]);
    case kInvDstAlpha: return static_cast<T>(one - d[3]);
    case kInvDstColor: return static_cast<T>(one - d[k]);
    case kInvConstColor: return static_cast<T>(one - c[k]);
    case kInvConstAlpha: return static_cast<T>(one - c[3]);
    case kZero:
    default: return T(0);
    }
}

// lp_build_mul_norm for unorm8: a * b / 255 as (t + (t >> 8) + 128) >> 8.
int mul8(int a, int b) {
    const int t = a * b;
    return (t + (t >> 8) + 128) >> 8;
}

int equation8(GLenum equation, int ts, int td) {
    switch (equation) {
    case GL_FUNC_SUBTRACT: return std::max(ts - td, 0);
    case GL_FUNC_REVERSE_SUBTRACT: return std::max(td - ts, 0);
    case GL_MIN: return std::min(ts, td);
    case GL_MAX: return std::max(ts, td);
    case GL_FUNC_ADD:
    default: return std::min(ts + td, 255);
    }
}

float equationf(GLenum equation, float ts, float td) {
    switch (equation) {
    case GL_FUNC_SUBTRACT: return ts - td;
    case GL_FUNC_REVERSE_SUBTRACT: return td - ts;
    case GL_MIN: return std::min(ts, td);
    case GL_MAX: return std::max(ts, td);
    case GL_FUNC_ADD:
    default: return ts + td;
    }
}

float clamp01(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); } // NaN stays NaN, as Mesa's CLAMP

} // namespace

BlendOps blend_ops(const Blend& b, bool rgba8, bool softpipe, bool fused) {
    BlendOps o;
    o.src_rgb = pipe_factor(b.src_rgb);
    o.dst_rgb = pipe_factor(b.dst_rgb);
    o.src_alpha = pipe_factor(b.src_alpha);
    o.dst_alpha = pipe_factor(b.dst_alpha);
    // The alpha channel's SRC_ALPHA_SATURATE is ONE (GL's table).
    if (o.src_alpha == kSrcAlphaSaturate) o.src_alpha = kOne;
    if (o.dst_alpha == kSrcAlphaSaturate) o.dst_alpha = kOne;
    o.equation_rgb = b.equation_rgb;
    o.equation_alpha = b.equation_alpha;
    equation_factors(o.equation_rgb, o.src_rgb, o.dst_rgb);
    equation_factors(o.equation_alpha, o.src_alpha, o.dst_alpha);
    o.same_rgb_alpha = o.src_rgb == o.src_alpha && o.dst_rgb == o.dst_alpha && o.equation_rgb == o.equation_alpha;
    o.softpipe = softpipe;
    o.fused = fused;
    for (int k = 0; k < 4; ++k) {
        // A unorm8 buffer clamps the constant (Mesa's _ClampFragmentColor: BlendColor, not BlendColorUnclamped).
        o.color[k] = rgba8 ? clamp01(b.color[k]) : b.color[k];
        o.color8[k] = unorm8_gallium(o.color[k]); // lp_setup.c: float_to_ubyte of the constant
        o.color_unorm8[k] = static_cast<float>(o.color8[k]) * (1.0f / 255.0f);
    }
    return o;
}

void blend_rgba8_llvmpipe(const FragmentOps& f, std::size_t i, const std::uint8_t src[4]) {
    const BlendOps& b = f.blend_ops;
    std::uint8_t* p = f.color8 + i * 4;
    const int s[4] = {src[0], src[1], src[2], src[3]}, d[4] = {p[0], p[1], p[2], p[3]};
    const int c[4] = {b.color8[0], b.color8[1], b.color8[2], b.color8[3]};
    for (int k = 0; k < 4; ++k) {
        if (!f.color_write[k]) continue;
        const std::uint8_t fs = k == 3 ? b.src_alpha : b.src_rgb, fd = k == 3 ? b.dst_alpha : b.dst_rgb;
        const GLenum eq = k == 3 ? b.equation_alpha : b.equation_rgb;
        const int r = equation8(eq, mul8(s[k], factor(fs, k, s, d, c, 255)), mul8(d[k], factor(fd, k, s, d, c, 255)));
        p[k] = static_cast<std::uint8_t>(r);
    }
}

void blend_rgba8_softpipe(const FragmentOps& f, std::size_t i, const float src[4]) {
    const BlendOps& b = f.blend_ops;
    std::uint8_t* p = f.color8 + i * 4;
    float* t = f.tile + i * 4;
    float s[4], d[4];
    for (int k = 0; k < 4; ++k) {
        s[k] = clamp01(src[k]);
        d[k] = t[k]; // the tile's float (Framebuffer::tile_color())
    }
    for (int k = 0; k < 4; ++k) {
        if (!f.color_write[k]) continue;
        const std::uint8_t fs = k == 3 ? b.src_alpha : b.src_rgb, fd = k == 3 ? b.dst_alpha : b.dst_rgb;
        const GLenum eq = k == 3 ? b.equation_alpha : b.equation_rgb;
        const float ts = s[k] * factor(fs, k, s, d, b.color, 1.0f), td = d[k] * factor(fd, k, s, d, b.color, 1.0f);
        const float r = clamp01(equationf(eq, ts, td));
        t[k] = r;
        p[k] = unorm8_gallium(r);
    }
}

void store_tile_softpipe(const FragmentOps& f, std::size_t i, const float src[4]) {
    std::uint8_t* p = f.color8 + i * 4;
    float* t = f.tile + i * 4;
    for (int k = 0; k < 4; ++k) {
        if (!f.color_write[k]) continue;
        const float c = src[k] != src[k] ? 0.0f : clamp01(src[k]); // as write_fragment: NaN -> 0
        t[k] = c;
        p[k] = unorm8_gallium(c);
    }
}

void clear_tiles(Framebuffer& fb, const ClearValues& values, const RasterState& state) {
    const std::span<float> t = fb.tile_color();
    int x0 = 0, y0 = 0, x1 = fb.width(), y1 = fb.height();
    if (state.scissor.enabled) {
        const Scissor& sc = state.scissor;
        x0 = std::max(sc.x, 0), y0 = std::max(sc.y, 0);
        x1 = static_cast<int>(std::clamp<long long>(static_cast<long long>(sc.x) + sc.width, x0, x1));
        y1 = static_cast<int>(std::clamp<long long>(static_cast<long long>(sc.y) + sc.height, y0, y1));
    }
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            float* p = t.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(fb.width()) + static_cast<std::size_t>(x)) * 4;
            for (int k = 0; k < 4; ++k)
                if (state.color_write[k]) p[k] = values.color[k];
        }
}

void blend_rgba32f(const FragmentOps& f, std::size_t i, const float src[4]) {
    const BlendOps& b = f.blend_ops;
    float* p = f.color32f + i * 4;
    const float d[4] = {p[0], p[1], p[2], p[3]};
    for (int k = 0; k < 4; ++k) {
        if (!f.color_write[k]) continue;
        const std::uint8_t fs = k == 3 ? b.src_alpha : b.src_rgb, fd = k == 3 ? b.dst_alpha : b.dst_rgb;
        const GLenum eq = k == 3 ? b.equation_alpha : b.equation_rgb;
        // llvmpipe distributes an ADD of two equal factors: (s + d) * f, one product (measured; no such rewrite for
        // unorm8 or in softpipe).
        if (!b.softpipe && eq == GL_FUNC_ADD && fs == fd && b.same_rgb_alpha) {
            p[k] = fs == kOne ? src[k] + d[k] : fs == kZero ? 0.0f : (src[k] + d[k]) * factor(fs, k, src, d, b.color, 1.0f);
            continue;
        }
        // A ONE factor passes its colour through and a ZERO one gives 0 (gallivm folds both constants).
        auto term = [&](std::uint8_t fac, float v) {
            if (fac == kOne) return v;
            if (fac == kZero && !b.softpipe) return 0.0f;
            return v * factor(fac, k, src, d, b.color, 1.0f);
        };
        p[k] = equationf(eq, term(fs, src[k]), term(fd, d[k]));
    }
}

} // namespace ffshim::raster
