// Issue 17: fog as Mesa 22.3 computes it (docs/mesa-facts.md, "Fog"): the fog coordinate per vertex in the
// fixed-function vertex program (ffvertex_prog.c build_fog), interpolated per fragment like any perspective varying,
// and the factor and blend per fragment in the fixed-function fragment shader (ff_fragment_shader.cpp
// emit_fog_instructions), with each driver's arithmetic:
//   linear  f = fogc * p0 + p1            (p0 = -1/(end - start), or 1 where end == start; p1 = end * -p0)
//   exp     f = exp2(-(fogc * p2))        (p2 = density / ln 2)
//   exp2    t = fogc * p3; f = exp2(-(t * t))   (p3 = density / sqrt(ln 2))
//   f = saturate(f); rgb = fog.rgb * (1 - f) + rgb * f; alpha kept
// Every multiply and add rounded on its own (llvmpipe lowers ffma; softpipe's TGSI MAD is a C a * b + c); exp2 is
// gallivm's polynomial on llvmpipe (lp_build_exp2, fused where the CPU has FMA) and powf(2, x) on softpipe
// (tgsi_exec's EX2). shim:spec keeps the GL text in double precision.
#include "rs_internal.h"

#include "ffshim/light_math.h"
#include "ffshim/target_avx2.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace ffshim::raster {

FogProgram fog_program(const Fog& fog, const Arithmetic& arithmetic, ColorFormat format) {
    FogProgram p;
    if (!fog.enabled) return p;
    p.enabled = true;
    p.mode = fog.mode;
    p.profile = arithmetic.profile;
    p.fma = arithmetic.fma;
    p.lanes = arithmetic.cpu.avx2_fma();
    // prog_statevars.c STATE_FOG_PARAMS_OPTIMIZED, in its precisions: a float quotient, the density times double
    // constants rounded to float.
    p.params[0] = fog.end == fog.start ? 1.0f : static_cast<float>(-1.0f / (fog.end - fog.start));
    p.params[1] = fog.end * -p.params[0];
    p.params[2] = static_cast<float>(static_cast<double>(fog.density) * 1.44269504088896340736);  // M_LOG2E
    p.params[3] = static_cast<float>(static_cast<double>(fog.density) * 1.201122408786449815);   // ONE_DIV_SQRT_LN2
    p.start = fog.start, p.end = fog.end, p.density = fog.density;
    // STATE_FOG_COLOR: clamped to [0, 1], in a float buffer too (measured: a fog colour of (1.5, -0.2, ...) fogs a
    // float buffer's fragments towards (1, 0, ...)), though its fragment colours are not clamped.
    (void)format;
    for (int k = 0; k < 3; ++k) p.color[k] = std::clamp(fog.color[k], 0.0f, 1.0f);
    return p;
}

namespace {

// The GL text (OpenGL 2.1, section 3.10), in double; end == start takes Mesa's factor (the text divides by zero).
float spec_factor(const FogProgram& p, float fogc) {
    const double c = fogc;
    double f = 1.0;
    switch (p.mode) {
    case GL_LINEAR: f = p.end == p.start ? c - p.end : (double(p.end) - c) / (double(p.end) - p.start); break;
    case GL_EXP: f = std::exp(-(double(p.density) * c)); break;
    case GL_EXP2: f = std::exp(-(double(p.density) * c) * (double(p.density) * c)); break;
    default: break;
    }
    return static_cast<float>(std::clamp(f, 0.0, 1.0));
}

template <bool Softpipe>
float mesa_factor(const FogProgram& p, float fogc) {
    float f = 1.0f;
    switch (p.mode) {
    case GL_LINEAR: {
        const float t = fogc * p.params[0];
        f = t + p.params[1];
        break;
    }
    case GL_EXP: {
        const float x = -(fogc * p.params[2]);
        f = Softpipe ? std::pow(2.0f, x) : lightmath::lp_exp2(x, p.fma);
        break;
    }
    case GL_EXP2: {
        const float t = fogc * p.params[3];
        const float x = -(t * t);
        f = Softpipe ? std::pow(2.0f, x) : lightmath::lp_exp2(x, p.fma);
        break;
    }
    default: break;
    }
    // saturate: max(f, 0) then min(., 1), NaN -> 0.
    f = f > 0.0f ? f : 0.0f;
    return f < 1.0f ? f : 1.0f;
}

template <bool Softpipe>
void apply_mesa(const FogProgram& p, const float* fogc, int n, float* const* rgb) {
    for (int j = 0; j < n; ++j) {
        const float f = mesa_factor<Softpipe>(p, fogc[j]);
        if constexpr (Softpipe) {
            for (int ch = 0; ch < 3; ++ch) rgb[ch][j] = f * (rgb[ch][j] - p.color[ch]) + p.color[ch];
            continue;
        }
        const float g = 1.0f - f;
        for (int ch = 0; ch < 3; ++ch) {
            const float fogged = p.color[ch] * g;
            const float kept = rgb[ch][j] * f;
            rgb[ch][j] = fogged + kept;
        }
    }
}

#if defined(__x86_64__)

FFSHIM_BEGIN_AVX2_FMA

// llvmpipe's factor and blend compiled for AVX2 and FMA (run only where FogProgram::lanes): eight fragments at a time
// in lanes whose operations are mesa_factor's and apply_mesa's lane by lane (each add, sub and mul correctly rounded,
// maxps/minps as the scalar selects, exp2 lp_pow_impl.h's, the one lighting's lanes use), so every lane has the
// scalar code's bits; and one fragment at a time (lines) with the same scalar code, its fused multiply-adds and floor
// instructions instead of libm calls.

#include "../../light/src/lanes_f8.h"   // F8: the scalar operations lane by lane
#include "../../light/src/lp_pow_impl.h" // lp_exp2_t, for float and F8

// mesa_factor<false> on eight fragments: saturate's max(f, 0) is maxps(f, 0) (f > 0 ? f : 0, NaN to 0), its min(., 1)
// minps(f, 1) (f < 1 ? f : 1).
template <bool Fma>
[[gnu::always_inline]] inline F8 factor_lanes(const FogProgram& p, F8 fogc) {
    F8 f(1.0f);
    switch (p.mode) {
    case GL_LINEAR: f = fogc * F8(p.params[0]) + F8(p.params[1]); break; // two roundings (-ffp-contract=off)
    case GL_EXP: f = lp_exp2_t<Fma>(-(fogc * F8(p.params[2]))); break;
    case GL_EXP2: {
        const F8 t = fogc * F8(p.params[3]);
        f = lp_exp2_t<Fma>(-(t * t));
        break;
    }
    default: break;
    }
    return F8(_mm256_min_ps(_mm256_max_ps(f.v, _mm256_setzero_ps()), _mm256_set1_ps(1.0f)));
}

template <bool Fma>
void apply_llvmpipe_lanes(const FogProgram& p, const float* fogc, int n, float* const* rgb) {
    auto fog8 = [&](const float* c, float* r, float* g, float* b) {
        const F8 f = factor_lanes<Fma>(p, F8(_mm256_loadu_ps(c)));
        const F8 keep = F8(1.0f) - f;
        float* const planes[3] = {r, g, b};
        for (int ch = 0; ch < 3; ++ch) {
            const F8 fogged = F8(p.color[ch]) * keep;
            const F8 kept = F8(_mm256_loadu_ps(planes[ch])) * f;
            _mm256_storeu_ps(planes[ch], (fogged + kept).v);
        }
    };
    int j = 0;
    for (; j + 8 <= n; j += 8) fog8(fogc + j, rgb[0] + j, rgb[1] + j, rgb[2] + j);
    if (j == n) return;
    // The last fragments through eight-lane copies (the lanes past n: copies of the last fragment, then dropped).
    alignas(32) float c[8], r[8], g[8], b[8];
    for (int k = 0; k < 8; ++k) {
        const int at = j + k < n ? j + k : n - 1;
        c[k] = fogc[at], r[k] = rgb[0][at], g[k] = rgb[1][at], b[k] = rgb[2][at];
    }
    fog8(c, r, g, b);
    for (int k = 0; j + k < n; ++k) rgb[0][j + k] = r[k], rgb[1][j + k] = g[k], rgb[2][j + k] = b[k];
}

// One fragment: apply_mesa<false> with the fused exp2 compiled for FMA.
void apply_llvmpipe_one_fma(const FogProgram& p, float fogc, float* const* rgb) {
    float f = 1.0f;
    switch (p.mode) {
    case GL_LINEAR: f = fogc * p.params[0] + p.params[1]; break;
    case GL_EXP: f = lp_exp2_t<true>(-(fogc * p.params[2])); break;
    case GL_EXP2: {
        const float t = fogc * p.params[3];
        f = lp_exp2_t<true>(-(t * t));
        break;
    }
    default: break;
    }
    f = f > 0.0f ? f : 0.0f;
    f = f < 1.0f ? f : 1.0f;
    const float g = 1.0f - f;
    for (int ch = 0; ch < 3; ++ch) {
        const float fogged = p.color[ch] * g;
        const float kept = *rgb[ch] * f;
        *rgb[ch] = fogged + kept;
    }
}

FFSHIM_END_AVX2_FMA

#endif

} // namespace

void apply_fog(const FogProgram& p, const float* fogc, int n, float* const* rgb) {
    if (p.profile == Profile::softpipe) return apply_mesa<true>(p, fogc, n, rgb);
#if defined(__x86_64__)
    if (p.profile != Profile::spec && p.lanes) {
        if (n == 1 && p.fma) return apply_llvmpipe_one_fma(p, fogc[0], rgb);
        return p.fma ? apply_llvmpipe_lanes<true>(p, fogc, n, rgb) : apply_llvmpipe_lanes<false>(p, fogc, n, rgb);
    }
#endif
    if (p.profile != Profile::spec) return apply_mesa<false>(p, fogc, n, rgb);
    for (int j = 0; j < n; ++j) {
        const double f = spec_factor(p, fogc[j]);
        for (int ch = 0; ch < 3; ++ch)
            rgb[ch][j] = static_cast<float>(f * rgb[ch][j] + (1.0 - f) * p.color[ch]);
    }
}

} // namespace ffshim::raster

namespace ffshim {

void fog_coordinates(const glm::mat4& modelview, bool eye_position, const Arithmetic& arithmetic,
                     std::span<const VertexIn> in, std::span<VertexOut> out) {
    const float* m = &modelview[0][0];
    const std::size_t n = std::min(in.size(), out.size());
    const Profile profile = arithmetic.profile;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec4 p = in[i].position;
        float z;
        if (profile == Profile::spec) {
            z = static_cast<float>(double(p.x) * m[2] + double(p.y) * m[6] + double(p.z) * m[10] + double(p.w) * m[14]);
        } else if (eye_position || profile == Profile::softpipe) {
            // The eye position's MUL and MADs by columns (emit_transpose_matrix_transform_vec4), or softpipe's TGSI
            // DP4 (x, y, z, w summed left to right): the same operations.
            float t = p.x * m[2];
            t = p.y * m[6] + t;
            t = p.z * m[10] + t;
            z = p.w * m[14] + t;
        } else {
            // llvmpipe's DP4, scalarised by NIR from the last component: ((w w' + z z') + y y') + x x'.
            float t = p.w * m[14] + p.z * m[10];
            t = t + p.y * m[6];
            z = t + p.x * m[2];
        }
        out[i].fog = std::fabs(z);
    }
}

} // namespace ffshim
