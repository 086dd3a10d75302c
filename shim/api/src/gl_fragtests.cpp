// Issue 17: glAlphaFunc, glPolygonStipple and glGetPolygonStipple, as Mesa 22.3 keeps them (docs/mesa-facts.md,
// "Alpha test and polygon stipple"); the raster stage applies them (shim/raster/src/rs_fragtests.cpp).
#include "gl_common.h"

#include <algorithm>
#include <array>

namespace ffshim::api {

void set_polygon_stipple(osmesa_context* c, RasterState& rs) {
    // shim:spec draws the pattern as set. Mesa 22.3's st_update_polygon_stipple runs at every draw after a
    // glPolygonStipple (and at a context's first draw) and hands the driver the pattern only where it differs from
    // the one it handed last, a record that starts all zero; llvmpipe and softpipe start with every bit set. So an
    // all-zero pattern set before a context's first draw draws as if unstippled, and the same pattern after a draw
    // draws nothing (measured: docs/mesa-facts.md, "Alpha test and polygon stipple").
    if (c->arithmetic.profile == ffshim::Profile::spec) return;
    const std::uint32_t* rows = c->st.raster.stipple_rows;
    if (!std::equal(rows, rows + 32, c->stipple_handed.begin())) {
        std::copy(rows, rows + 32, c->stipple_handed.begin());
        std::copy(rows, rows + 32, c->stipple_driver.begin());
    }
    std::copy(c->stipple_driver.begin(), c->stipple_driver.end(), rs.stipple_rows);
}

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

// _mesa_AlphaFunc: an unknown function is GL_INVALID_ENUM (no change); the ref is kept as given (glGet clamps it).
void AlphaFunc(GLenum func, GLclampf ref) {
    FF_CTX();
    FF_SAVE(AlphaFunc(func, ref));
    FF_OUTSIDE_BEGIN_END();
    if (func < GL_NEVER || func > GL_ALWAYS) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.alpha_test.func = func;
    c->st.raster.alpha_test.ref = ref;
}

// The 32x32 bitmap under the default unpack state (the only one the shim models: glPixelStorei refuses the others):
// rows bottom to top, four bytes each, the first byte's most significant bit the leftmost pixel. A display list keeps
// the pattern as it was when compiled.
void PolygonStipple(const GLubyte* mask) {
    FF_CTX();
    if (!mask) return;
    std::array<GLubyte, 128> bytes;
    std::copy(mask, mask + 128, bytes.begin());
    FF_SAVE(PolygonStipple(bytes.data()));
    FF_OUTSIDE_BEGIN_END();
    for (int r = 0; r < 32; ++r)
        c->st.raster.stipple_rows[r] = std::uint32_t(bytes[4 * r]) << 24 | std::uint32_t(bytes[4 * r + 1]) << 16 |
                                       std::uint32_t(bytes[4 * r + 2]) << 8 | std::uint32_t(bytes[4 * r + 3]);
}

// Not compiled into display lists (a query), packed as glPolygonStipple unpacks.
void GetPolygonStipple(GLubyte* mask) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    if (!mask) return;
    for (int r = 0; r < 32; ++r)
        for (int b = 0; b < 4; ++b) mask[4 * r + b] = GLubyte(c->st.raster.stipple_rows[r] >> (24 - 8 * b));
}

} // namespace ffshim::gl
