// Issue 17: the per-fragment kills before the stencil and depth tests: polygon stipple (GL_POLYGON_STIPPLE) and the
// alpha test (GL_ALPHA_TEST), as Mesa 22.3's drivers apply them (docs/mesa-facts.md, "Alpha test and polygon stipple").
// Only draws with one of them on come here (set_fragment_kills); every other draw keeps its span writers.
#include "rs_internal.h"

#include <algorithm>

namespace ffshim::raster {

void set_fragment_kills(FragmentOps& f, const RasterState& st, const Arithmetic& arithmetic, GLenum mode) {
    // The stipple is part of polygon rasterization: both drivers leave lines and points alone (measured).
    const bool polygons = mode != GL_POINTS && mode != GL_LINES && mode != GL_LINE_STRIP && mode != GL_LINE_LOOP;
    f.stipple = st.polygon_stipple && polygons ? st.stipple_rows : nullptr;
    f.alpha_test = st.alpha_test.enabled;
    f.alpha_func = st.alpha_test.func;
    f.alpha_ref = st.alpha_test.ref;
    // llvmpipe (and shim:spec, shim:fast with its raster) into an rgba8 buffer: lp_build_alpha_test clamps alpha and
    // ref to [0,1] and compares them as unorm8, the spec's fixed-point test; into a float buffer it compares the
    // floats, the ref as given (st hands the driver the unclamped ref: the float buffer's fragments are unclamped).
    // softpipe (sp_quad_alpha_test.c) compares the floats against the unclamped ref into either buffer (measured).
    f.alpha_unorm8 = f.rgba8 && arithmetic.profile != Profile::softpipe;
    f.alpha_ref8 = unorm8_llvmpipe(std::clamp(st.alpha_test.ref, 0.0f, 1.0f));
    f.kills = f.alpha_test || f.stipple;
    if (!f.kills) return;
    f.span_writable = false;
    f.span_simd = false;
}

namespace {

template <typename T>
bool alpha_passes(GLenum func, T a, T ref) {
    switch (func) {
    case GL_NEVER: return false;
    case GL_LESS: return a < ref;
    case GL_EQUAL: return a == ref;
    case GL_LEQUAL: return a <= ref;
    case GL_GREATER: return a > ref;
    case GL_NOTEQUAL: return a != ref;
    case GL_GEQUAL: return a >= ref;
    case GL_ALWAYS:
    default: return true;
    }
}

} // namespace

bool fragment_survives(const FragmentOps& f, int x, int y_down, float alpha) {
    if (f.stipple) {
        // The pattern is anchored at the window's lower left: st_atom_stipple.c flips its rows for the y-down
        // framebuffer (row (height - 1 - i) mod 32 at y-down row i), the drivers take row y mod 32, bit 31 - x mod 32.
        const std::uint32_t row = f.stipple[static_cast<unsigned>(f.height - 1 - y_down) & 31u];
        if (!((row >> (31u - (static_cast<unsigned>(x) & 31u))) & 1u)) return false;
    }
    if (f.alpha_test) {
        if (f.alpha_unorm8) return alpha_passes(f.alpha_func, unorm8_llvmpipe(alpha), f.alpha_ref8);
        return alpha_passes(f.alpha_func, alpha, f.alpha_ref);
    }
    return true;
}

} // namespace ffshim::raster
