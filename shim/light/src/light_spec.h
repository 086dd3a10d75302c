// shim:spec — OpenGL 2.1 section 2.14.1 evaluated in double precision, an oracle independent of Mesa.
#pragma once

#include "ffshim/state.h"
#include "ffshim/vertex_stage.h"

#include <cstddef>

namespace ffshim::spec {

// Largest attenuation the oracle lets through: 1/(k0 + k1 d + k2 d^2) with a zero (or tiny) denominator
// is taken to its limit, clamped here so that the colour clamp turns any lit term into 1 and 0 * inf never
// happens. Documented in vertex_stage.h.
inline constexpr double kMaxAttenuation = 1e30;

// The cone test is c >= cos(cutoff) - kConeSlack: the spec's '>=' survives the rounding of cos() and of
// the unit vectors in double (a vertex exactly on the edge is inside).
inline constexpr double kConeSlack = 1e-12;

void run(const VertexState& state, const VertexIn* in, VertexOut* out, std::size_t n);
// One vertex of run(), every term recorded (VertexStage::trace); `trace` may be null.
void run_one(const VertexState& state, const VertexIn& in, VertexOut& out, VertexTrace* trace);

} // namespace ffshim::spec
