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
// reproduced, not avoided. The projection is treated as loaded with glLoadMatrixf: Mesa analyses it from
// scratch (m_matrix.c). The modelview is analysed as VertexState::modelview_flags say: from scratch after
// glLoadMatrixf/glMultMatrixf, else from the history-dependent flags glRotate/glScale/glTranslate left, which
// pick the inverse routine (hence the eye-space normal) and eye/object-space lighting.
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
#include <vector>

namespace ffshim {

// How configure() resolves the lighting: per_state picks one compiled program per enabled light (the
// path every draw takes); generic runs one program for all lights that tests the state's flags per light
// and vertex, with the same arithmetic and the same bits (bench/bench_vertex measures what specialising saves).
enum class Specialisation { per_state, generic };

// One light's terms at one vertex and face, as the profile's program computes them (VertexStage::trace). Values in
// double so that one type holds the Mesa profiles' floats (exactly) and shim:spec's doubles.
struct LightTerms {
    int light = 0;                   // GL_LIGHTi
    bool positional = false, spotlight = false, attenuated = false; // the light's class under the profile's rules
    glm::dvec3 vp{0};                // unit vector from the vertex to the light (directional: the light's direction)
    double distance = 0;             // |P - V| for a positional light, else 0
    double attenuation = 1;          // 1 / (k0 + k1 d + k2 d^2) (Mesa: k0 times rsq(d^2) sqrt(d^2)); 1 if not attenuated
    double spot_cos = 0;             // -VP . normalised spot direction (spotlights; else 0)
    double cos_cutoff = -1;          // cos(cutoff) as the profile compares it (spotlights; else -1)
    double spot = 1;                 // the spot factor (0 outside the cone; 1 for cutoff 180)
    double n_dot_l = 0;              // n . VP, the face's normal (negated on the back face)
    double n_dot_h = 0;              // n . h, or r . v with specular model phong
    double specular_power = 0;       // the specular factor (n.h)^s (0 where n.l <= 0), before attenuation and spot
    glm::dvec3 ambient{0}, diffuse{0}, specular{0}; // the light's contributions: attenuation and spot applied
};

// One face's sum at one vertex.
struct FaceTerms {
    glm::dvec3 scene{0};             // emission + scene ambient * material ambient
    std::vector<LightTerms> lights;  // enabled lights in GL_LIGHTi order
    glm::dvec3 primary{0};           // the sum before the clamp (specular included without separate specular)
    glm::dvec3 secondary{0};         // the specular sum with separate specular, else 0
    glm::vec4 color[2]{};            // after the clamp: primary, secondary, as VertexOut::color[face]
};

// Everything the lighting of one vertex computed (VertexStage::trace).
struct VertexTrace {
    glm::dvec4 eye_position{0};      // MV * position (the profile's operations)
    glm::dvec3 normal{0};            // the normal the lights see, before GL_NORMALIZE / GL_RESCALE_NORMAL
    glm::dvec3 unit_normal{0};       // and after
    // Mesa lights in object space when every light is directional and the modelview preserves lengths
    // (docs/mesa-facts.md, "Lighting"): then vp, the normals and the position above are in object space.
    bool object_space = false;
    bool lit = false;                // GL_LIGHTING (unlit: only color is set)
    int faces = 1;                   // 2 with two-sided lighting
    FaceTerms face[2];               // front, back
    glm::vec4 color[2][2]{};         // the stage's output colours, VertexOut::color
};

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

    // Lights one vertex with the same operations as run() (the Mesa profiles: the generic light program, which
    // gives the specialised ones' bits) and records every term (ffconform explain). trace.color equals run()'s
    // VertexOut::color bit for bit (tests/test_shim_light.cpp). Per-pixel state is traced as per-vertex lighting.
    // False, with `trace` untouched, for shim:fast (its approximations are not the terms of one equation).
    bool trace(const VertexIn& in, VertexTrace& trace) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ffshim
