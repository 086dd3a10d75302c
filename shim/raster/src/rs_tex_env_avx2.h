// Issue 20: llvmpipe's texture environment (tex_env_llvmpipe) on eight fragments in AVX2 lanes, shared by
// tex_env_llvmpipe_planes (rs_texture_llvmpipe.cpp) and llvmpipe's textured spans (rs_llvmpipe.cpp, which combine the
// texels with the colours as they interpolate them). Each lane does the scalar operations in their order: interpolate
// unfused, std::max(x, 0) as maxps(0, x) and std::min(x, 1) as minps(1, x) (NaN kept). Include only inside a region
// compiled for AVX2 and FMA (ffshim/target_avx2.h), after <immintrin.h>; an unnamed namespace keeps each file's copy
// its own.
#pragma once

#include "ffshim/texture.h"

#include <immintrin.h>

namespace ffshim {
namespace {

// r: the environment's colour of the fragments of colours c and texels tx (c, tx, r channel planes of eight).
[[gnu::always_inline]] inline void tex_env_lanes8(const TextureEnv& env, GLenum base_format, const __m256 (&c)[4],
                                                  const __m256 (&tx)[4], __m256 (&r)[4]) {
    const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
    // interpolate(a0, a1, a2) = a1 * (1 - a2) + a0 * a2, as tex_env_llvmpipe.
    auto interp = [&](__m256 a0, __m256 a1, __m256 a2) {
        return _mm256_add_ps(_mm256_mul_ps(a1, _mm256_sub_ps(one, a2)), _mm256_mul_ps(a0, a2));
    };
    auto add_clamped = [&](__m256 a, __m256 b) { return _mm256_min_ps(one, _mm256_max_ps(zero, _mm256_add_ps(a, b))); };
    const bool has_rgb = base_format != GL_ALPHA;
    const bool has_alpha = base_format == GL_ALPHA || base_format == GL_LUMINANCE_ALPHA ||
                           base_format == GL_INTENSITY || base_format == GL_RGBA;
    switch (env.mode) {
    case GL_REPLACE:
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? tx[i] : c[i];
        r[3] = has_alpha ? tx[3] : c[3];
        break;
    case GL_DECAL:
        for (int i = 0; i < 3; ++i) {
            if (base_format == GL_RGBA) r[i] = interp(tx[i], c[i], tx[3]);
            else if (base_format == GL_RGB) r[i] = tx[i];
            else r[i] = c[i];
        }
        r[3] = c[3];
        break;
    case GL_BLEND:
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? interp(_mm256_set1_ps(env.color[i]), c[i], tx[i]) : c[i];
        if (base_format == GL_INTENSITY) r[3] = interp(_mm256_set1_ps(env.color[3]), c[3], tx[3]);
        else r[3] = has_alpha ? _mm256_mul_ps(c[3], tx[3]) : c[3];
        break;
    case GL_ADD:
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? add_clamped(c[i], tx[i]) : c[i];
        if (base_format == GL_INTENSITY) r[3] = add_clamped(c[3], tx[3]);
        else r[3] = has_alpha ? _mm256_mul_ps(c[3], tx[3]) : c[3];
        break;
    default: // GL_MODULATE
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? _mm256_mul_ps(c[i], tx[i]) : c[i];
        r[3] = has_alpha ? _mm256_mul_ps(c[3], tx[3]) : c[3];
        break;
    }
}

} // namespace
} // namespace ffshim
