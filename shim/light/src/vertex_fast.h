// shim:fast's per-vertex lighting: the GL 1.x lighting equation evaluated eight vertices at a time with
// AVX2, trading accuracy for speed on purpose (shim/README.md, "shim:fast"):
//   - pow for the specular and spot terms from a table of kPowTableSize + 1 samples of x^e over [0, 1] per
//     exponent, linearly interpolated (classic Mesa's and TinyGL's shininess tables, finer);
//   - 1/sqrt and 1/x from the hardware estimates (rsqrtps, rcpps: relative error below 1.5 * 2^-12), no
//     Newton step;
//   - always in eye space, in this file's operation order (not Mesa's), FMA where it helps;
//   - degenerate input ends finite, at shim:spec's limits where that is cheap: a NaN attenuation or spot factor
//     (a light at a vertex or 1e30 away) drops the light's terms, a zero denominator's +inf becomes 1e30 (lit
//     terms clamp to 1), a NaN dot product lights nothing; colours are clamped with NaN -> 0.
// The vertex stage (vertex_stage.cpp) resolves the state into a Program; unlit vertices and the per-pixel varyings
// run llvmpipe's arithmetic. Per-pixel lighting with the same trades: FragmentProgram and shade_fragments below.
#pragma once

#include "ffshim/light_class.h"
#include "ffshim/state.h"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace ffshim::fast_light {

inline constexpr int kPowTableSize = 1024;

// x^exponent at x = i / kPowTableSize, i = 0..kPowTableSize (x^0 = 1, 0^e = 0 for e > 0).
struct PowTable {
    float exponent = 0;
    std::array<float, kPowTableSize + 2> value{}; // one sample past the end: interpolation at x = 1 reads it
};

// The table for this exponent, built once per thread and kept (a suite uses a few exponents).
std::shared_ptr<const PowTable> pow_table(float exponent);

struct Light {
    LightClass kind; // classify_light(LightRules::mesa), as the vertex stage chose it
    glm::vec3 position{0}; // eye space, divided by w (positional)
    glm::vec3 vp_inf{0};   // normalised direction to a directional light
    glm::vec3 half_inf{0}; // normalize(vp_inf + (0,0,1)) (directional, infinite viewer)
    glm::vec3 spot_dir{0}; // normalised
    float cos_cutoff = 0;
    std::shared_ptr<const PowTable> spot_pow; // spot exponent's table (spot lights with exponent > 0)
    glm::vec3 k{1, 0, 0};                     // constant, linear, quadratic attenuation
    glm::vec3 color[3]{};                     // ambient, diffuse, specular
};

struct Program {
    float mv[16]{}, mvp[16]{}; // column-major
    float inv[16]{};           // rows of the inverse transpose: n_eye[i] = inv[4i..4i+2] . n
    bool normalize = false;
    float normal_scale = 1; // GL_RESCALE_NORMAL's factor, 1 when it does not apply
    bool two_side = false, separate = false, local_viewer = false, reflect = false;
    bool shiny = false; // a front (or, two-sided, back) shininess > 0
    unsigned cm_mask =
        0; // colour-material tracked terms: bit face*4 + {0 ambient, 1 diffuse, 2 specular, 3 emission}
    glm::vec3 lm_ambient{0};
    glm::vec4 material[2][4]{}; // [face] ambient, diffuse, specular, emission
    std::shared_ptr<const PowTable> shine_pow[2];
    std::vector<Light> lights; // enabled lights in GL_LIGHT0..7 order
};

// Per-pixel lighting (shade model "phong"), fragment_fast.cpp: the equation of FragmentLighting (the GLSL program of
// reference/src/phong_program.cpp: light position xyz as stored, spot test >=, 0^0 = 1, a back-facing fragment of a
// two-sided model negates the normal) with the same trades as run(): pow tables, rsqrt/rcp estimates (n and h
// refined by one Newton step), eight fragments per step; NaN factors drop a light's terms, colours clamp with NaN
// -> 0.
struct FragmentLight {
    LightClass kind; // classify_light(LightRules::mesa)
    glm::vec3 position{0}; // as stored (eye space xyz)
    glm::vec3 vp_dir{0};   // directional: normalize(position)
    glm::vec3 spot_dir{0}; // normalised
    float cos_cutoff = 0;
    std::shared_ptr<const PowTable> spot_pow; // exponent > 0
    glm::vec3 k{1, 0, 0};
    glm::vec3 color[3]{}; // ambient, diffuse, specular (RGB: the fragment's alpha is the diffuse material's)
};
struct FragmentProgram {
    bool lighting = false, two_side = false, separate = false, local_viewer = false, reflect = false;
    glm::vec3 lm_ambient{0};
    glm::vec4 material[2][4]{};               // [face] ambient, diffuse, specular, emission
    unsigned tracked[2] = {0, 0};             // bit t: colour material replaces material[face][t]
    std::shared_ptr<const PowTable> shine_pow[2]; // shininess > 0
    std::vector<FragmentLight> lights;        // enabled lights in GL_LIGHT0..7 order
};
FragmentProgram fragment_program(const LightingState& lighting, SpecularModel specular);
// FragmentShader::shade_span's contract (ffshim/state.h); needs AVX2 and FMA (Arithmetic::cpu.avx2_fma()).
void shade_fragments(const FragmentProgram& program, const float* const* varying, int n, bool front,
                     float* const* rgba);

// run() and shade_fragments() need AVX2 and FMA (Arithmetic::cpu.avx2_fma(), asked by their callers); where the CPU
// lacks them, llvmpipe's path runs.
// Transforms and lights n vertices (lighting on, per-vertex).
void run(const Program& program, const VertexIn* in, VertexOut* out, std::size_t n);

} // namespace ffshim::fast_light
