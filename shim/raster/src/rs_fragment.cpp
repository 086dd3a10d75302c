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
    const std::size_t n = pixels();
    // Grown, never shrunk: a plane's storage is zeroed on access (fresh_), not here.
    const auto grow = [](auto& v, std::size_t size) {
        if (v.size() < size) v.resize(size);
    };
    if (format == ColorFormat::rgba8) grow(rgba8_, n * 4);
    else grow(rgba32f_, n * 4);
    grow(depth_, n);
    grow(stencil_, n);
    fresh_ = color | depth_plane | stencil_plane;
    tiles_stale_ = true;
    tiles_cleared_ = false;
}

// Issue 17, blending: softpipe's tiles reloaded from the unorm8 buffer where stale (util_format's ubyte_to_float).
std::span<float> Framebuffer::tile_color() noexcept {
    const std::size_t n = rgba8_size();
    if (tile_color_.size() < n) tile_color_.resize(n);
    if (tiles_cleared_) {
        for (std::size_t i = 0; i < n; ++i) tile_color_[i] = tile_clear_[i % 4];
        tiles_cleared_ = false;
    } else if (tiles_stale_) {
        const std::uint8_t* p = rgba8().data();
        for (std::size_t i = 0; i < n; ++i) tile_color_[i] = static_cast<float>(p[i]) * (1.0f / 255.0f);
        tiles_stale_ = false;
    }
    return {tile_color_.data(), n};
}

std::uint8_t unorm8_from_float_llvmpipe(float x) noexcept {
    // lp_build_conv float -> unorm8: mul 255, cvtps2dq (nearest even), packs with saturation;
    // the colour is clamped to [0,1] first (fragment colour clamp), NaN -> 0.
    return raster::unorm8_llvmpipe(x);
}

std::uint8_t unorm8_from_float_gallium(float f) noexcept {
    // u_math.h float_to_ubyte: the 2^15 magic-number rounding on f * 255/256.
    return raster::unorm8_gallium(f);
}

namespace {

// Fills count 32-bit words with `value` at the speed of memset (glibc's memset, or x86's `rep stosd`): a store
// loop was measured slower on planes that have left the cache since the last frame (ffconform bench's frames
// bind two buffers in turn).
void fill_words(void* dst, std::size_t count, std::uint32_t value) {
    if ((value & 0xffu) * 0x01010101u == value) {
        std::memset(dst, static_cast<int>(value & 0xffu), count * 4);
        return;
    }
#if defined(__x86_64__)
    asm volatile("rep stosl" : "+D"(dst), "+c"(count) : "a"(value) : "memory");
#else
    auto* p = static_cast<std::uint32_t*>(dst);
    std::fill_n(p, count, value);
#endif
}

// Fills count 16-byte elements with `pattern`: a word fill where the four words are equal, else the
// first elements by stores and the rest by copies of what is already filled, doubling.
void fill_quads(float* dst, std::size_t count, const float (&pattern)[4]) {
    std::uint32_t w[4];
    std::memcpy(w, pattern, sizeof w);
    if (w[0] == w[1] && w[0] == w[2] && w[0] == w[3]) return fill_words(dst, count * 4, w[0]);
    const std::size_t first = std::min<std::size_t>(count, 256);
    for (std::size_t i = 0; i < first; ++i) std::memcpy(dst + 4 * i, pattern, sizeof pattern);
    for (std::size_t done = first; done < count;) {
        const std::size_t n = std::min(done, count - done);
        std::memcpy(dst + 4 * done, dst, n * sizeof pattern);
        done += n;
    }
}

} // namespace

namespace {

// glClear inside the scissor box (issue 17): the same values as a whole clear, only the box's pixels (measured on both
// drivers: a scissored clear writes what the whole clear writes; docs/mesa-facts.md, "Scissor").
void clear_scissored(Framebuffer& fb, GLbitfield mask, const ClearValues& values, const RasterState& state) {
    const Scissor& sc = state.scissor;
    const int x0 = std::max(sc.x, 0), y0 = std::max(sc.y, 0);
    const int x1 = std::min<long long>(static_cast<long long>(sc.x) + sc.width, fb.width()) > x0
                       ? static_cast<int>(std::min<long long>(static_cast<long long>(sc.x) + sc.width, fb.width()))
                       : x0;
    const int y1 = std::min<long long>(static_cast<long long>(sc.y) + sc.height, fb.height()) > y0
                       ? static_cast<int>(std::min<long long>(static_cast<long long>(sc.y) + sc.height, fb.height()))
                       : y0;
    std::uint8_t c8[4];
    for (int i = 0; i < 4; ++i) c8[i] = unorm8_from_float_gallium(values.color[i]);
    const double zc = std::clamp(values.depth, 0.0, 1.0);
    const std::uint32_t z24 = zc == 1.0 ? 0xffffffu : static_cast<std::uint32_t>(std::lrint(zc * 16777215.0));
    const std::uint8_t wm = static_cast<std::uint8_t>(state.stencil.write_mask);
    const std::uint8_t sv = static_cast<std::uint8_t>(values.stencil);
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(fb.width()) + static_cast<std::size_t>(x);
            if (mask & GL_COLOR_BUFFER_BIT) {
                for (int k = 0; k < 4; ++k) {
                    if (!state.color_write[k]) continue;
                    if (fb.format() == ColorFormat::rgba8) fb.rgba8()[i * 4 + k] = c8[k];
                    else fb.rgba32f()[i * 4 + k] = values.color[k];
                }
            }
            if ((mask & GL_DEPTH_BUFFER_BIT) && state.depth.write) fb.depth()[i] = z24;
            if (mask & GL_STENCIL_BUFFER_BIT) {
                std::uint8_t& s = fb.stencil()[i];
                s = static_cast<std::uint8_t>((s & ~wm) | (sv & wm));
            }
        }
    }
}

} // namespace

void clear(Framebuffer& fb, GLbitfield mask, const ClearValues& values, const RasterState& state,
           const Arithmetic& arithmetic) {
    // Issue 17, blending: softpipe's float tiles take the clear colour too.
    if (arithmetic.profile == Profile::softpipe && (mask & GL_COLOR_BUFFER_BIT) && fb.format() == ColorFormat::rgba8)
        [[unlikely]] {
        const bool whole = !state.scissor.enabled && state.color_write[0] && state.color_write[1] &&
                           state.color_write[2] && state.color_write[3];
        if (whole) fb.clear_tiles(values.color);
        else if (fb.keeps_tiles()) raster::clear_tiles(fb, values, state);
        else fb.flush_tiles();
    }
    if (state.scissor.enabled) return clear_scissored(fb, mask, values, state);
    const bool all_channels = state.color_write[0] && state.color_write[1] && state.color_write[2] && state.color_write[3];
    if (mask & GL_COLOR_BUFFER_BIT) {
        if (all_channels) fb.overwrite(Framebuffer::color);
        if (fb.format() == ColorFormat::rgba8) {
            std::uint8_t c[4];
            for (int i = 0; i < 4; ++i) c[i] = unorm8_from_float_gallium(values.color[i]);
            auto p = fb.rgba8();
            if (all_channels) {
                std::uint32_t pattern;
                std::memcpy(&pattern, c, sizeof pattern);
                fill_words(p.data(), p.size() / 4, pattern);
            } else {
                for (std::size_t i = 0; i < p.size(); i += 4)
                    for (int k = 0; k < 4; ++k)
                        if (state.color_write[k]) p[i + k] = c[k];
            }
        } else {
            auto p = fb.rgba32f();
            if (all_channels) {
                fill_quads(p.data(), p.size() / 4, values.color);
            } else {
                for (std::size_t i = 0; i < p.size(); i += 4)
                    for (int k = 0; k < 4; ++k)
                        if (state.color_write[k]) p[i + k] = values.color[k];
            }
        }
    }
    if ((mask & GL_DEPTH_BUFFER_BIT) && state.depth.write) {
        // util_pack_z for Z24: 1.0 -> 0xffffff, else lrint(z * 0xffffff) in double.
        const double z = std::clamp(values.depth, 0.0, 1.0);
        const std::uint32_t z24 = z == 1.0 ? 0xffffffu : static_cast<std::uint32_t>(std::lrint(z * 16777215.0));
        fb.overwrite(Framebuffer::depth_plane);
        fill_words(fb.depth().data(), fb.depth().size(), z24);
    }
    if (mask & GL_STENCIL_BUFFER_BIT) {
        const std::uint8_t wm = static_cast<std::uint8_t>(state.stencil.write_mask);
        const std::uint8_t v = static_cast<std::uint8_t>(values.stencil);
        if (wm == 0xff) {
            fb.overwrite(Framebuffer::stencil_plane);
            std::memset(fb.stencil().data(), v, fb.stencil().size());
        } else {
            for (auto& s : fb.stencil()) s = static_cast<std::uint8_t>((s & ~wm) | (v & wm));
        }
    }
}

namespace raster {

FragmentOps fragment_ops(Framebuffer& fb, const RasterState& st) {
    FragmentOps f;
    f.stencil = st.stencil.enabled;
    f.depth = st.depth.enabled;
    f.depth_write = st.depth.write;
    f.rgba8 = fb.format() == ColorFormat::rgba8;
    for (int k = 0; k < 4; ++k) f.color_write[k] = st.color_write[k];
    f.all_color_write = st.color_write[0] && st.color_write[1] && st.color_write[2] && st.color_write[3];
    f.stencil_func = st.stencil.func;
    f.depth_func = st.depth.func;
    f.stencil_fail = st.stencil.fail;
    f.stencil_depth_fail = st.stencil.depth_fail;
    f.stencil_depth_pass = st.stencil.depth_pass;
    f.ref = static_cast<std::uint8_t>(std::clamp(st.stencil.ref, 0, 255));
    f.value_mask = static_cast<std::uint8_t>(st.stencil.value_mask & 0xffu);
    f.masked_ref = static_cast<std::uint8_t>(f.ref & f.value_mask);
    f.write_mask = static_cast<std::uint8_t>(st.stencil.write_mask);
    f.width = fb.width();
    f.height = fb.height();
    f.color8 = f.rgba8 ? fb.rgba8().data() : nullptr;
    f.color32f = f.rgba8 ? nullptr : fb.rgba32f().data();
    f.depth_plane = fb.depth().data();
    f.stencil_plane = fb.stencil().data();
    f.span_writable = f.all_color_write &&
                      (!f.stencil || (f.stencil_func == GL_ALWAYS && !(f.depth && f.stencil_depth_fail != GL_KEEP)));
    const GLenum depth_func = f.depth ? f.depth_func : GL_ALWAYS;
    f.span_simd = f.span_writable &&
                  (!f.stencil || f.stencil_depth_pass == GL_KEEP || f.stencil_depth_pass == GL_REPLACE) &&
                  (depth_func == GL_LESS || depth_func == GL_LEQUAL || depth_func == GL_ALWAYS);
    return f;
}

} // namespace raster
} // namespace ffshim
