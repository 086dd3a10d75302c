// The shim's GL 1.x / OSMesa API for in-process use. The static library ffshim_api defines no
// global gl* or OSMesa* symbols (a process may also dlopen the system libOSMesa); its entry points
// are reached by name through lookup(). The shared library (libOSMesa.so.8) exports the same
// functions under their GL and OSMesa names.
#pragma once

#include "ffshim/state.h"

#include <GL/osmesa.h>

#include <cstddef>

namespace ffshim {

// The shim's function for a GL or OSMesa name ("glEnable", "OSMesaCreateContextExt", ...), the
// same pointer OSMesaGetProcAddress returns; nullptr for a name the shim does not implement.
void* lookup(const char* name) noexcept;

// In-process only (ffconform explain): `observer` is told every draw of the current context before its vertex
// stage runs: the vertex state it lights under and its vertices in submission order (a long glBegin/glEnd arrives
// in several draws, in order). Null stops it. No effect without a current context.
using DrawObserver = void (*)(void* user, const VertexState& state, GLenum mode, const VertexIn* vertices,
                              std::size_t count);
void observe_draws(DrawObserver observer, void* user) noexcept;

} // namespace ffshim

extern "C" {
// Selects whose arithmetic a context reproduces: "llvmpipe" (default, FFSHIM_PROFILE for the
// drop-in), "softpipe", "spec" or "fast" (speed over accuracy: not Mesa's bits, shim/README.md). Returns 1
// on success, 0 for an unknown name or a null context.
// llvmpipe's FMA use follows the CPU unless GALLIUM_OVERRIDE_CPU_CAPS disables it (as Mesa's
// u_cpu_detect.c reads it: nosse, sse, sse2, sse3, ssse3 and sse4.1 all turn FMA off), both read when the
// context was created (ffshim/cpu_caps.h).
__attribute__((visibility("default"))) int ffshim_select_profile(OSMesaContext ctx, const char* name);

// Shim extension: while enabled, draws on the current context light per fragment (shade model "phong"):
// the GL 1.x lighting equation on the interpolated eye-space normal and position, as the GLSL program of
// reference/src/phong_program.cpp defines it, from the context's GL lighting state. No GL error; not
// saved by glPushAttrib; not compiled into display lists. No effect without a current context.
__attribute__((visibility("default"))) void ffshim_set_per_pixel_lighting(GLboolean enable);

// Shim extension: selects the specular term the current context's lighting uses from the next draw on, per
// vertex and per fragment alike: FFSHIM_SPECULAR_BLINN (GL's (n.h)^s, the initial value) or
// FFSHIM_SPECULAR_PHONG (the Phong reflection model, (r.v)^s with r = 2(n.VP)n - VP and v = (0, 0, 1), or
// -normalize(V) with a local viewer; beyond GL 1.x). Per vertex, phong lights in eye space with the operations of
// the GLSL program reference/src/phong_program.cpp renders it with on Mesa. Another value is ignored. No GL error;
// not saved by glPushAttrib; not compiled into display lists. No effect without a current context.
#define FFSHIM_SPECULAR_BLINN 0
#define FFSHIM_SPECULAR_PHONG 1
__attribute__((visibility("default"))) void ffshim_set_specular_model(GLint model);
}
