// The framebuffer, glClear, and the per-fragment operations after rasterization: stencil test,
// depth test, stencil update and the colour store (llvmpipe's and softpipe's float -> unorm8).
#include "rs_internal.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ffshim {

void Framebuffer::allocate(int width, int height, ColorFormat format) {
    width_ = std::max(width, 0);
    height_ = std::max(height, 0);
    format_ = format;
    const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    rgba8_.assign(format == ColorFormat::rgba8 ? n * 4 : 0, 0);
    rgba32f_.assign(format == ColorFormat::rgba32f ? n * 4 : 0, 0.0f);
    depth_.assign(n, 0);
    stencil_.assign(n, 0);
}

std::uint8_t unorm8_from_float_llvmpipe(float x) noexcept {
    // lp_build_conv float -> unorm8: mul 255, cvtps2dq (nearest even), packs with saturation;
    // the colour is clamped to [0,1] first (fragment colour clamp), NaN -> 0.
    if (!(x > 0.0f)) return 0;
    if (x > 1.0f) x = 1.0f;
    return static_cast<std::uint8_t>(std::nearbyint(x * 255.0f));
}

std::uint8_t unorm8_from_float_gallium(float f) noexcept {
    // u_math.h float_to_ubyte: the 2^15 magic-number rounding on f * 255/256.
    if (!(f > 0.0f)) return 0;
    if (f >= 1.0f) return 255;
    float t = f * (255.0f / 256.0f) + 32768.0f;
    std::uint32_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    return static_cast<std::uint8_t>(bits);
}

void clear(Framebuffer& fb, GLbitfield mask, const ClearValues& values, const RasterState& state,
           const Arithmetic& arithmetic) {
    (void)arithmetic;
    const std::size_t n = static_cast<std::size_t>(fb.width()) * static_cast<std::size_t>(fb.height());
    if (mask & GL_COLOR_BUFFER_BIT) {
        if (fb.format() == ColorFormat::rgba8) {
            std::uint8_t c[4];
            for (int i = 0; i < 4; ++i) c[i] = unorm8_from_float_gallium(values.color[i]);
            auto p = fb.rgba8();
            for (std::size_t i = 0; i < n; ++i)
                for (int k = 0; k < 4; ++k)
                    if (state.color_write[k]) p[i * 4 + k] = c[k];
        } else {
            auto p = fb.rgba32f();
            for (std::size_t i = 0; i < n; ++i)
                for (int k = 0; k < 4; ++k)
                    if (state.color_write[k]) p[i * 4 + k] = values.color[k];
        }
    }
    if ((mask & GL_DEPTH_BUFFER_BIT) && state.depth.write) {
        // util_pack_z for Z24: 1.0 -> 0xffffff, else lrint(z * 0xffffff) in double.
        const double z = std::clamp(values.depth, 0.0, 1.0);
        const std::uint32_t z24 = z == 1.0 ? 0xffffffu : static_cast<std::uint32_t>(std::lrint(z * 16777215.0));
        std::fill(fb.depth().begin(), fb.depth().end(), z24);
    }
    if (mask & GL_STENCIL_BUFFER_BIT) {
        const std::uint8_t wm = static_cast<std::uint8_t>(state.stencil.write_mask);
        const std::uint8_t v = static_cast<std::uint8_t>(values.stencil);
        for (auto& s : fb.stencil()) s = static_cast<std::uint8_t>((s & ~wm) | (v & wm));
    }
}

namespace raster {

namespace {

bool compare(GLenum func, std::uint32_t a, std::uint32_t b) {
    switch (func) {
    case GL_NEVER: return false;
    case GL_LESS: return a < b;
    case GL_EQUAL: return a == b;
    case GL_LEQUAL: return a <= b;
    case GL_GREATER: return a > b;
    case GL_NOTEQUAL: return a != b;
    case GL_GEQUAL: return a >= b;
    case GL_ALWAYS:
    default: return true;
    }
}

std::uint8_t stencil_op(GLenum op, std::uint8_t s, std::uint8_t ref) {
    switch (op) {
    case GL_ZERO: return 0;
    case GL_REPLACE: return ref;
    case GL_INCR: return s == 255 ? 255 : static_cast<std::uint8_t>(s + 1);
    case GL_DECR: return s == 0 ? 0 : static_cast<std::uint8_t>(s - 1);
    case GL_INVERT: return static_cast<std::uint8_t>(~s);
    case GL_INCR_WRAP: return static_cast<std::uint8_t>(s + 1);
    case GL_DECR_WRAP: return static_cast<std::uint8_t>(s - 1);
    case GL_KEEP:
    default: return s;
    }
}

} // namespace

void write_fragment(const DrawContext& dc, int x, int y_down, std::uint32_t z24, const glm::vec4& color) {
    Framebuffer& fb = dc.fb;
    const RasterState& st = dc.state;
    const int row = fb.height() - 1 - y_down; // storage is bottom-up
    const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(fb.width()) + static_cast<std::size_t>(x);

    std::uint8_t& s = fb.stencil()[i];
    const std::uint8_t ref = static_cast<std::uint8_t>(std::clamp(st.stencil.ref, 0, 255));
    const std::uint8_t wm = static_cast<std::uint8_t>(st.stencil.write_mask);
    auto update = [&](GLenum op) {
        const std::uint8_t nv = stencil_op(op, s, ref);
        s = static_cast<std::uint8_t>((s & ~wm) | (nv & wm));
    };
    if (st.stencil.enabled) {
        const std::uint32_t m = st.stencil.value_mask & 0xffu;
        if (!compare(st.stencil.func, ref & m, s & m)) {
            update(st.stencil.fail);
            return;
        }
    }
    if (st.depth.enabled) {
        std::uint32_t& d = fb.depth()[i];
        if (!compare(st.depth.func, z24, d)) {
            if (st.stencil.enabled) update(st.stencil.depth_fail);
            return;
        }
        if (st.depth.write) d = z24;
    }
    if (st.stencil.enabled) update(st.stencil.depth_pass);

    if (fb.format() == ColorFormat::rgba8) {
        std::uint8_t* p = &fb.rgba8()[i * 4];
        for (int k = 0; k < 4; ++k) {
            if (!st.color_write[k]) continue;
            p[k] = dc.softpipe ? unorm8_from_float_gallium(std::isnan(color[k]) ? 0.0f : std::clamp(color[k], 0.0f, 1.0f))
                               : unorm8_from_float_llvmpipe(color[k]);
        }
    } else {
        float* p = &fb.rgba32f()[i * 4];
        for (int k = 0; k < 4; ++k)
            if (st.color_write[k]) p[k] = color[k];
    }
}

} // namespace raster
} // namespace ffshim
