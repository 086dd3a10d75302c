// Renders per-vertex lit colours with the real libOSMesa, for bit-exact comparison with the shim's
// vertex stage. Each probe vertex becomes one small flat-shaded triangle whose provoking (last) vertex
// carries the position/normal/colour under test; the triangle covers exactly one pixel centre of a
// GL_FLOAT buffer, so that pixel holds the vertex's colour (primary + secondary) unchanged.
//
// Mesa's gallium driver is chosen once per process, so every render runs in a fork()ed child that sets
// GALLIUM_DRIVER / GALLIUM_OVERRIDE_CPU_CAPS before its first OSMesa call; the test process itself never
// touches OSMesa.
#pragma once

#include "ffshim/state.h"

#include <string>
#include <vector>

namespace ffshim::probe {

struct ProbeSet {
    VertexState state;              // projection is ignored: the harness places each triangle
    std::vector<VertexIn> vertices; // position.w must be 1; the modelview must be affine and invertible
    bool back = false;              // wind clockwise: the back face (two-sided lighting)
};

struct Driver {
    std::string gallium_driver;     // "llvmpipe" or "softpipe"
    std::string override_cpu_caps;  // e.g. "sse4.1"; empty: the CPU's own
};

struct MesaResult {
    bool ok = false;
    std::string error;
    std::string renderer;                // GL_RENDERER
    std::vector<std::vector<glm::vec4>> pixels; // [set][vertex]
};

MesaResult render_with_mesa(const Driver& driver, const std::vector<ProbeSet>& sets);

// What the pixel of a probe should hold given the vertex stage's output: primary + secondary (rgb,
// float add as the fixed-function fragment program does), alpha of the primary.
glm::vec4 expected_pixel(const VertexOut& out, const VertexState& state, bool back);

} // namespace ffshim::probe
