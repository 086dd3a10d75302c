// Internal interfaces between the raster stage's files: clip-space vertices, the per-profile
// triangle setups and the fragment operations they share.
#pragma once

#include "ffshim/raster.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>

namespace ffshim::raster {

inline constexpr int kVaryings = 10;

// Every fragment takes the provoking vertex's colours: flat shading, or an unlit draw whose colour is a uniform
// (RasterState::uniform_color; its vertices all hold that colour). Per-pixel lighting computes its own.
inline bool constant_color(const RasterState& st) { return (st.flat || st.uniform_color) && !st.fragment; }

// A vertex between the vertex stage and triangle setup (draw module's vertex_header).
struct ClipVertex {
    glm::vec4 clip{0, 0, 0, 1};  // clip coordinates
    glm::vec4 win{0, 0, 0, 1};   // window x, y (y down, as llvmpipe's tiles), z, and 1/w
    glm::vec4 color[2][2]{};     // [face][primary, secondary], as VertexOut
    unsigned clipmask = 0;       // draw's bits: 0 x>w, 1 x<-w, 2 y>w, 3 y<-w, 4 z<-w, 5 z>w
    // Per-pixel lighting's varyings (RasterState::fragment set): eye position xyz, eye normal xyz, colour rgba.
    float varying[kVaryings]{};
    float fog = 0.0f; // issue 17: the fog coordinate (VertexOut::fog)
    glm::vec4 texcoord{0, 0, 0, 1}; // issue 19: VertexOut::texcoord
};

// The varyings in a fragment's interpolated form.
inline FragmentIn fragment_in(const float* v, bool front) {
    FragmentIn f;
    f.eye_position = {v[0], v[1], v[2]};
    f.eye_normal = {v[3], v[4], v[5]};
    f.color = {v[6], v[7], v[8], v[9]};
    f.front = front;
    return f;
}

// The viewport transform in gallium terms (st_atom_viewport.c with Y_0_TOP framebuffers).
struct ViewportXform {
    float scale[3];
    float translate[3];
};

ViewportXform viewport_xform(const Viewport& vp, int fb_height);

// gallium's PIPE_BLENDFACTOR_ codes (p_defines.h): an inverse factor is its factor's code with bit 4 set.
namespace blend_factor {
enum : std::uint8_t {
    kOne = 0x01, kSrcColor = 0x02, kSrcAlpha = 0x03, kDstAlpha = 0x04, kDstColor = 0x05, kSrcAlphaSaturate = 0x06,
    kConstColor = 0x07, kConstAlpha = 0x08, kZero = 0x11, kInvSrcColor = 0x12, kInvSrcAlpha = 0x13,
    kInvDstAlpha = 0x14, kInvDstColor = 0x15, kInvConstColor = 0x17, kInvConstAlpha = 0x18,
};
} // namespace blend_factor

// Issue 17, blending: one draw's blend state as the blend stores read it (blend_ops in rs_blend.cpp). Factors are
// gallium's PIPE_BLENDFACTOR_ codes (their numbering decides llvmpipe's complementary-factor path), equations GL's.
struct BlendOps {
    std::uint8_t src_rgb = 1, dst_rgb = 0x11, src_alpha = 1, dst_alpha = 0x11;
    GLenum equation_rgb = GL_FUNC_ADD, equation_alpha = GL_FUNC_ADD;
    bool fused = false;          // llvmpipe's multiply-adds fused (FMA); never for softpipe
    bool softpipe = false;
    bool same_rgb_alpha = true;  // the RGB channels' factors and equation are the alpha channel's
    float color[4]{};            // the constant colour as the draw's buffer type takes it
    std::uint8_t color8[4]{};    // llvmpipe's unorm8 constant colour
    float color_unorm8[4]{};     // softpipe's constant for a unorm8 buffer: color8 back to float
};

// Resolves RasterState::blend for one draw into a unorm8 (rgba8) or float buffer.
BlendOps blend_ops(const Blend& b, bool rgba8, bool softpipe, bool fused);

// The per-fragment state of one draw, resolved once per draw (lp_state_fs.c style) instead of per
// fragment: the stencil reference and masks narrowed to 8 bits, the planes' base pointers.
struct FragmentOps {
    bool stencil = false, depth = false, depth_write = false;
    bool rgba8 = true;
    bool all_color_write = true; // every channel of glColorMask set
    bool color_write[4] = {true, true, true, true};
    GLenum stencil_func = GL_ALWAYS, depth_func = GL_LESS;
    GLenum stencil_fail = GL_KEEP, stencil_depth_fail = GL_KEEP, stencil_depth_pass = GL_KEEP;
    std::uint8_t ref = 0;         // clamp(ref, 0, 255)
    std::uint8_t masked_ref = 0;  // ref & value_mask
    std::uint8_t value_mask = 0xff;
    std::uint8_t write_mask = 0xff;
    int width = 0, height = 0;
    std::uint8_t* color8 = nullptr;
    float* color32f = nullptr;
    std::uint32_t* depth_plane = nullptr;
    std::uint8_t* stencil_plane = nullptr;
    // Decided once per draw by fragment_ops: write_span handles this state (every colour channel written; no
    // stencil test, or one that always passes and keeps the stencil on a depth failure), and so does the AVX2 span
    // writer (also: depth LESS, LEQUAL, ALWAYS or off; the stencil kept or replaced where the depth test passes).
    bool span_writable = false;
    bool span_simd = false;
    // Issue 17: the alpha test and polygon stipple (rs_fragtests.cpp), decided per draw by set_fragment_kills. With
    // either on, `kills` is set, the span writers step aside, and each fragment asks fragment_survives first.
    bool kills = false;
    bool alpha_test = false;
    bool alpha_unorm8 = false;    // compare unorm8 alpha with unorm8 ref (llvmpipe into rgba8), else floats
    GLenum alpha_func = GL_ALWAYS;
    float alpha_ref = 0.0f;       // as glAlphaFunc gave it (float compares)
    std::uint8_t alpha_ref8 = 0;  // the unorm8 of the ref clamped to [0,1] (unorm8 compares)
    const std::uint32_t* stipple = nullptr; // RasterState::stipple_rows for a draw of polygons, else null
    // Issue 17, blending: set where GL_BLEND is on; blend_ops is then the draw's blend state resolved (rs_blend.cpp).
    bool blend = false;
    BlendOps blend_ops;
    // Issue 20: llvmpipe's AVX2 span writer blends this draw's spans (rs_llvmpipe.cpp write_span_avx2,
    // rs_blend_avx2.h): set by the draw where GL_BLEND clears span_simd, to span_simd's value before that (so no alpha
    // test or stipple, which clear it first), on llvmpipe's profiles only.
    bool blend_simd = false;
    // Issue 20: llvmpipe's one-pass AVX2 loop (rs_llvmpipe.cpp triangle_rows_avx2) applies this draw's alpha test in
    // lanes: set by the draw where the alpha test without the stipple clears span_simd, to span_simd's value before
    // that, on llvmpipe's profiles only.
    bool alpha_simd = false;
    // Issue 17, blending: softpipe over a unorm8 buffer, its float tiles (Framebuffer::tile_color()); else null.
    float* tile = nullptr;
};

FragmentOps fragment_ops(Framebuffer& fb, const RasterState& st);

// Issue 17 (rs_fragtests.cpp): the alpha test and polygon stipple of a draw of `mode` (stipple for polygons only).
void set_fragment_kills(FragmentOps& f, const RasterState& st, const Arithmetic& arithmetic, GLenum mode);
// Whether the fragment at (x, y_down) with the shaded alpha passes the stipple and the alpha test (f.kills set).
bool fragment_survives(const FragmentOps& f, int x, int y_down, float alpha);

// shim:fast's pixel loop (rs_fast_avx2.cpp, rs_fast_avx512.cpp), compiled per fragment state; FastTriangle
// (rs_fast.h) is what it reads.
struct FastTriangle;
using FastLoop = void (*)(const FragmentOps& ops, const FastTriangle& t);

// Issue 17: fog as one draw computes it (rs_fog.cpp): resolved from RasterState::fog once per draw.
struct FogProgram {
    bool enabled = false;
    GLenum mode = GL_EXP;
    Profile profile = Profile::llvmpipe;
    bool fma = false;       // llvmpipe: exp2's polynomial fused
    bool lanes = false;     // llvmpipe: the factor in AVX2 lanes (Arithmetic::cpu.avx2_fma(); the same bits)
    // Mesa's STATE_FOG_PARAMS_OPTIMIZED (prog_statevars.c): -1/(end - start) (1 where end == start),
    // end/(end - start), density/ln 2, density/sqrt(ln 2).
    float params[4] = {0, 0, 0, 0};
    float start = 0, end = 1, density = 1; // shim:spec's formula
    float color[3] = {0, 0, 0};            // STATE_FOG_COLOR: clamped to [0, 1] (for every buffer: measured)
};

FogProgram fog_program(const Fog& fog, const Arithmetic& arithmetic, ColorFormat format);

// Fogs n fragments: rgb[c][j] (channel c of fragment j) blended with the fog colour by the factor of fog coordinate
// fogc[j], as the profile's fragment shader does (alpha untouched).
void apply_fog(const FogProgram& fog, const float* fogc, int n, float* const* rgb);

struct DrawContext;
// A triangle setup (v2 the provoking vertex): llvmpipe's, softpipe's or shim:fast's, chosen once per draw.
using SetupTriangle = void (*)(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                               const ClipVertex& v2);

// Everything a triangle setup needs besides the vertices.
struct DrawContext {
    Framebuffer& fb;
    const RasterState& state;
    const Arithmetic& arithmetic;
    ViewportXform xform;
    bool softpipe;
    int clip_x0, clip_y0, clip_x1, clip_y1; // pixel rectangle (y down), exclusive max
    FragmentOps ops;
    FastLoop fast_loop = nullptr; // fast_loop_for(*this): shim:fast's loop for this draw, null where it does not apply
    SetupTriangle setup = nullptr; // setup_for(*this): the draw's triangle setup
    // Feedback only: the primary colours left in Mesa's clip stage's temporary vertices (FeedbackClipSlots).
    FeedbackClipSlots* clip_slots = nullptr;
    FogProgram fog{}; // issue 17: fog_program(state.fog, ...), once per draw
};

// shim:fast's pixel loop for the draw's state (rs_fast.cpp): its profile, no fragment shader, FMA and AVX2 on the
// CPU (Arithmetic::cpu), and a fragment state the AVX2 span writer handles (FragmentOps::span_simd); else null.
// Sixteen pixels per step where Arithmetic::avx512 is set and the CPU has AVX-512, else eight.
FastLoop fast_loop_for(const DrawContext& dc);

// Triangle setup and rasterization; v2 is the provoking vertex. setup_triangle_fast (rs_fast.cpp): shim:fast's
// setup where dc.fast_loop is set, llvmpipe's coverage through shim:fast's loop.
void setup_triangle_llvmpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                             const ClipVertex& v2);
void setup_triangle_softpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                             const ClipVertex& v2);
void setup_triangle_fast(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2);

[[gnu::always_inline]] inline bool compare_func(GLenum func, std::uint32_t a, std::uint32_t b) {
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

[[gnu::always_inline]] inline std::uint8_t stencil_op(GLenum op, std::uint8_t s, std::uint8_t ref) {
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

// Storage index of pixel (x, y_down): rows are bottom-up.
[[gnu::always_inline]] inline std::size_t pixel_index(const FragmentOps& f, int x, int y_down) {
    return static_cast<std::size_t>(f.height - 1 - y_down) * static_cast<std::size_t>(f.width) +
           static_cast<std::size_t>(x);
}

// Stencil test, depth test against the unorm24 value z24 and stencil update of the pixel at storage
// index i; true when the colour is to be written.
[[gnu::always_inline]] inline bool fragment_tests(const FragmentOps& f, std::size_t i, std::uint32_t z24) {
    if (f.stencil) {
        std::uint8_t& s = f.stencil_plane[i];
        auto update = [&](GLenum op) {
            const std::uint8_t nv = stencil_op(op, s, f.ref);
            s = static_cast<std::uint8_t>((s & ~f.write_mask) | (nv & f.write_mask));
        };
        if (!compare_func(f.stencil_func, f.masked_ref, s & f.value_mask)) {
            update(f.stencil_fail);
            return false;
        }
        if (f.depth) {
            std::uint32_t& d = f.depth_plane[i];
            if (!compare_func(f.depth_func, z24, d)) {
                update(f.stencil_depth_fail);
                return false;
            }
            if (f.depth_write) d = z24;
        }
        update(f.stencil_depth_pass);
        return true;
    }
    if (f.depth) {
        std::uint32_t& d = f.depth_plane[i];
        if (!compare_func(f.depth_func, z24, d)) return false;
        if (f.depth_write) d = z24;
    }
    return true;
}

// Issue 17, blending (rs_blend.cpp): the colour store of storage index i with GL_BLEND on, under glColorMask.
// llvmpipe's unorm8 blend of its unorm8 source; softpipe's float blend of its float source into a unorm8 buffer; either
// driver's float blend into a float buffer.
void blend_rgba8_llvmpipe(const FragmentOps& f, std::size_t i, const std::uint8_t src[4]);
void blend_rgba8_softpipe(const FragmentOps& f, std::size_t i, const float src[4]);
// glClear of the colour into softpipe's float tiles (the whole buffer or the scissor box), as given.
void clear_tiles(Framebuffer& fb, const ClearValues& values, const RasterState& state);
// softpipe without blending: the fragment's colour, clamped, into its float tile and the unorm8 buffer.
void store_tile_softpipe(const FragmentOps& f, std::size_t i, const float src[4]);
void blend_rgba32f(const FragmentOps& f, std::size_t i, const float src[4]);

// The unorm8 colour store of storage index i, under glColorMask. MayBlend false: a draw known not to blend (no test).
template <bool MayBlend = true>
[[gnu::always_inline]] inline void store_rgba8(const FragmentOps& f, std::size_t i, const std::uint8_t rgba[4]) {
    if (MayBlend && f.blend) [[unlikely]] return blend_rgba8_llvmpipe(f, i, rgba); // issue 17, blending
    std::uint8_t* p = f.color8 + i * 4;
    if (f.all_color_write) {
        p[0] = rgba[0], p[1] = rgba[1], p[2] = rgba[2], p[3] = rgba[3];
        return;
    }
    for (int k = 0; k < 4; ++k)
        if (f.color_write[k]) p[k] = rgba[k];
}

template <bool MayBlend = true>
[[gnu::always_inline]] inline void store_rgba32f(const FragmentOps& f, std::size_t i, const float rgba[4]) {
    if (MayBlend && f.blend) [[unlikely]] return blend_rgba32f(f, i, rgba); // issue 17, blending
    float* p = f.color32f + i * 4;
    for (int k = 0; k < 4; ++k)
        if (f.color_write[k]) p[k] = rgba[k];
}

// fragment_tests + the colour store for n consecutive pixels from storage index i0, in the common
// states only: every colour channel written, and no stencil test or one that always passes and keeps
// the stencil on a depth failure (replay's GL_ALWAYS, KEEP/KEEP/REPLACE). The depth function is
// resolved once per span. False, doing nothing, otherwise. store(j, i) writes pixel j of the span at
// storage index i.
enum class SpanStencil { none, op, replace }; // replace: the pass op is GL_REPLACE

template <SpanStencil Stencil, typename DepthPass, typename Store>
[[gnu::always_inline]] inline void write_span_with(const FragmentOps& f, std::size_t i0, int n, const std::uint32_t* z24,
                                                   DepthPass pass, Store store) {
    std::uint32_t* depth = f.depth_plane + i0;
    std::uint8_t* stencil = f.stencil_plane + i0;
    const bool write_z = f.depth && f.depth_write;
    for (int j = 0; j < n; ++j) {
        if (f.depth) {
            if (!pass(z24[j], depth[j])) continue;
            if (write_z) depth[j] = z24[j];
        }
        if constexpr (Stencil != SpanStencil::none) {
            const std::uint8_t nv =
                Stencil == SpanStencil::replace ? f.ref : stencil_op(f.stencil_depth_pass, stencil[j], f.ref);
            stencil[j] = static_cast<std::uint8_t>((stencil[j] & ~f.write_mask) | (nv & f.write_mask));
        }
        store(j, i0 + static_cast<std::size_t>(j));
    }
}

template <SpanStencil Stencil, typename Store>
[[gnu::always_inline]] inline bool write_span_depth(const FragmentOps& f, std::size_t i0, int n, const std::uint32_t* z24,
                                                    Store store) {
    switch (f.depth ? f.depth_func : GL_ALWAYS) {
    case GL_LESS:
        write_span_with<Stencil>(f, i0, n, z24, [](std::uint32_t a, std::uint32_t b) { return a < b; }, store);
        return true;
    case GL_LEQUAL:
        write_span_with<Stencil>(f, i0, n, z24, [](std::uint32_t a, std::uint32_t b) { return a <= b; }, store);
        return true;
    case GL_ALWAYS:
        write_span_with<Stencil>(f, i0, n, z24, [](std::uint32_t, std::uint32_t) { return true; }, store);
        return true;
    default: return false;
    }
}

template <typename Store>
[[gnu::always_inline]] inline bool write_span(const FragmentOps& f, std::size_t i0, int n, const std::uint32_t* z24,
                                              Store store) {
    if (!f.span_writable) return false;
    if (!f.stencil) return write_span_depth<SpanStencil::none>(f, i0, n, z24, store);
    if (f.stencil_depth_pass == GL_REPLACE) return write_span_depth<SpanStencil::replace>(f, i0, n, z24, store);
    return write_span_depth<SpanStencil::op>(f, i0, n, z24, store);
}

// write_span into the unorm8 colour buffer, colours as four unorm8 planes.
[[gnu::always_inline]] inline bool write_span_rgba8(const FragmentOps& f, std::size_t i0, int n,
                                                    const std::uint32_t* z24, const std::uint8_t* const* u8) {
    if (!f.rgba8) return false;
    return write_span(f, i0, n, z24, [&](int j, std::size_t i) {
        std::uint8_t* p = f.color8 + i * 4;
        p[0] = u8[0][j], p[1] = u8[1][j], p[2] = u8[2][j], p[3] = u8[3][j];
    });
}

// write_span into the float colour buffer, colours as four float planes.
[[gnu::always_inline]] inline bool write_span_rgba32f(const FragmentOps& f, std::size_t i0, int n,
                                                      const std::uint32_t* z24, const float* const* col) {
    if (f.rgba8) return false;
    return write_span(f, i0, n, z24, [&](int j, std::size_t i) {
        float* p = f.color32f + i * 4;
        p[0] = col[0][j], p[1] = col[1][j], p[2] = col[2][j], p[3] = col[3][j];
    });
}

// Round to nearest integer in the current rounding mode (nearest even by default), exactly as
// std::nearbyint, for 0 <= y < 2^23: y + 2^23 rounds to an integer in the current mode and the
// subtraction is exact. Plain adds, so it inlines and vectorizes (no libm call).
[[gnu::always_inline]] inline float round_small_nonnegative(float y) {
    constexpr float k2p23 = 8388608.0f;
    return (y + k2p23) - k2p23;
}

// unorm8_from_float_llvmpipe, inline: saturate(round-to-nearest-even(x * 255)), NaN to 0.
[[gnu::always_inline]] inline std::uint8_t unorm8_llvmpipe(float x) {
    x = x > 0.0f ? x : 0.0f; // NaN -> 0
    x = x > 1.0f ? 1.0f : x;
    return static_cast<std::uint8_t>(static_cast<int>(round_small_nonnegative(x * 255.0f)));
}

// unorm8_from_float_gallium, inline: u_math.h float_to_ubyte, the 2^15 magic-number rounding on f * 255/256.
inline std::uint8_t unorm8_gallium(float f) {
    if (!(f > 0.0f)) return 0;
    if (f >= 1.0f) return 255;
    const float t = f * (255.0f / 256.0f) + 32768.0f;
    std::uint32_t bits;
    __builtin_memcpy(&bits, &t, sizeof bits);
    return static_cast<std::uint8_t>(bits);
}

// The colour write of a fragment at storage index i that passed the stencil and depth tests (write_fragment's last
// step).
inline void store_fragment(const DrawContext& dc, std::size_t i, const glm::vec4& color) {
    const FragmentOps& f = dc.ops;
    if (f.tile) [[unlikely]] { // issue 17, blending: softpipe over unorm8, through its float tiles
        const float src[4] = {color[0], color[1], color[2], color[3]};
        return f.blend ? blend_rgba8_softpipe(f, i, src) : store_tile_softpipe(f, i, src);
    }
    if (f.rgba8) {
        std::uint8_t rgba[4];
        for (int k = 0; k < 4; ++k) {
            // softpipe: the colour is clamped to [0,1] (NaN -> 0) before float_to_ubyte.
            const float c = color[k];
            rgba[k] = dc.softpipe ? unorm8_gallium(c != c ? 0.0f : (c < 0.0f ? 0.0f : (1.0f < c ? 1.0f : c)))
                                  : unorm8_llvmpipe(c);
        }
        store_rgba8(f, i, rgba);
    } else {
        const float rgba[4] = {color[0], color[1], color[2], color[3]};
        store_rgba32f(f, i, rgba);
    }
}

// Per-fragment operations at pixel (x, y_down): stencil test, depth test against the unorm24
// value z24, stencil update, colour write.
inline void write_fragment(const DrawContext& dc, int x, int y_down, std::uint32_t z24, const glm::vec4& color) {
    const FragmentOps& f = dc.ops;
    const std::size_t i = pixel_index(f, x, y_down);
    if (f.kills && !fragment_survives(f, x, y_down, color[3])) return; // issue 17: alpha test, stipple
    if (!fragment_tests(f, i, z24)) return;
    store_fragment(dc, i, color);
}

// Whether a triangle of GL-space orientation ccw (counter-clockwise in window y-up) faces front.
inline bool is_front(const RasterState& st, bool ccw) { return ccw == (st.front_face == GL_CCW); }
inline bool is_culled(const RasterState& st, bool front) {
    if (!st.cull) return false;
    if (st.cull_face == GL_FRONT_AND_BACK) return true;
    return front ? st.cull_face == GL_FRONT : st.cull_face == GL_BACK;
}

} // namespace ffshim::raster
