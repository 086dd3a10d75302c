// The vertex stage: transform and per-vertex lighting, the shim's counterpart of Mesa's
// ffvertex_prog.c program as llvmpipe (gallivm) or softpipe (tgsi_exec) runs it.
//
// Profiles (Arithmetic):
//   llvmpipe, fma=true   bit-exact with Mesa 22.3.6 llvmpipe on an AVX2+FMA CPU (pow polynomial fused)
//   llvmpipe, fma=false  bit-exact with llvmpipe under GALLIUM_OVERRIDE_CPU_CAPS=sse4.1
//   softpipe             bit-exact with softpipe: TGSI DP3 order (x,y,z), powf, no |d2| fold in attenuation,
//                        vertex-colour clamp NaN -> 0 (llvmpipe: NaN -> 1)
//   spec                 OpenGL 2.1 section 2.14.1 in double precision (an oracle, not Mesa)
// The Mesa profiles run() with denormals flushed (FTZ|DAZ), as Mesa's shaders do; NaN and Inf are
// reproduced, not avoided. The modelview and projection are treated as loaded with glLoadMatrixf: Mesa
// analyses them from scratch (m_matrix.c) to pick the inverse routine and eye/object-space lighting.
// Matrices built with glRotate/glScale carry history-dependent flags in Mesa; not modelled.
//
// Outputs: color[f][0] primary, clamped; color[f][1] secondary = (specular sum, 1) with separate specular,
// (0,0,0,1) when lit without it, (0,0,0,0) with lighting off. Without two-sided lighting color[1] == color[0].
// Known deviation kept on purpose: glColorMaterial(GL_BACK, non-emission) — Mesa 22.3 gives undefined
// green/blue for the tracked back term; the shim uses the vertex colour (tests/test_shim_light_mesa.cpp).
//
// Beyond GL: VertexState::specular == SpecularModel::phong (ffshim_set_specular_model) replaces (n.h)^s by the
// Phong reflection model's (r.v)^s, r = 2(n.VP)n - VP, v = (0,0,1) or -normalize(V) with a local viewer, lit in
// eye space; the rest is the program above. Its Mesa reference is not fixed function but the GLSL vertex program of
// reference/src/phong_program.cpp (specular_vertex_shader), which mirrors ffvertex_prog.c's operations: the
// llvmpipe and softpipe profiles reproduce it bit for bit (tests/test_shim_phong.cpp). Without a specular power
// (shininess 0) the model changes nothing.
//
// shim:spec limits (no NaN/Inf reaches its output): attenuation 1/(k0+k1 d+k2 d^2) with a zero denominator
// is its limit, clamped to 1e30 (lit terms then clamp to 1); a zero, NaN or infinite-length vector (normal
// with NORMALIZE, VP with the light at the vertex, h) becomes 0, so its terms vanish; a singular modelview
// gives n = 0; cutoff 90 uses cos = 0 exactly and the cone test allows 1e-12 for rounding; 0^0 = 1.
#pragma once

#include "ffshim/state.h"

#include <cstddef>
#include <memory>

namespace ffshim {

// How configure() resolves the lighting: per_state picks one compiled program per enabled light (the
// path every draw takes); generic runs one program for all lights that tests the state's flags per light
// and vertex, with the same arithmetic and the same bits (bench/bench_vertex measures what specialising saves).
enum class Specialisation { per_state, generic };

class VertexStage {
  public:
    VertexStage();
    ~VertexStage();
    VertexStage(VertexStage&&) noexcept;
    VertexStage& operator=(VertexStage&&) noexcept;

    // Resolves the state into the specialised lighting path (which lights, directional/point/spot,
    // attenuated, local viewer, two side, separate specular, colour material, shininess zero,
    // normalize mode, specular model) and the derived uniforms (MVP, normal matrix, half vectors). Call when state
    // changes, never per vertex.
    void configure(const VertexState& state, const Arithmetic& arithmetic,
                   Specialisation specialise = Specialisation::per_state);

    // Transforms and lights n vertices.
    void run(const VertexIn* in, VertexOut* out, std::size_t n) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ffshim
