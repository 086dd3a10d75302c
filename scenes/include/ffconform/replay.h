// Replay: a case becomes one sequence of GL 1.x calls on a GlTable, identical for every backend.
#pragma once

#include "ffconform/error.h"
#include "ffconform/gl_table.h"

#include <string_view>

namespace ffc {

// Issues the whole frame of one case on `gl`: viewport, clear (colour, depth, stencil), coverage
// marking (stencil test ALWAYS/REPLACE with 1, so the stencil buffer holds exactly the pixels a
// fragment reached), every piece of state the scene sets, the geometry, and glFinish.
// Preconditions: a context is current on `gl` with a framebuffer of the case's size that has
// 24 depth bits and 8 stencil bits. `canonical` is Case::canonical.
// Returns an Error when the case cannot be replayed on this table (e.g. shade_model "phong" on a
// table without per-pixel lighting) or when GL reported an error (the GL error is named).
Status replay_case(std::string_view canonical, const GlTable& gl);

} // namespace ffc
