// Issue 20: softpipe's sampler (rs_texture_softpipe.cpp) prepared once for a triangle's texture and environment,
// for the span code of rs_softpipe.cpp. sample_quad_softpipe is SamplerSoftpipe(tex, env).quad(s, t, rgba).
#pragma once

#include "ffshim/texture.h"

#include <cstddef>
#include <cstdint>

namespace ffshim {

// The sampler state softpipe derives from the texture and environment (the resource's level-0 size, the view's
// levels, the filters, wraps, level-of-detail range and bias, the border colour as the base format gives it),
// derived once; each level's texels, size and row length found once. Refers to the texture: valid while the
// texture object is unchanged.
struct SamplerSoftpipe {
    SamplerSoftpipe(const TextureObject& tex, const TextureEnv& env);

    // The level of detail of a 2x2 quad (s[k], t[k] of fragment k, as sample_quad_softpipe takes them): lambda
    // from the quad's differences, the bias added, clamped to [min_lod, max_lod].
    float lod(const float s[4], const float t[4]) const;
    // One fragment's filtered texel at (s, t) in a quad of level of detail `lod`: what sample_quad_softpipe gives
    // that fragment (each fragment's texel depends on its own coordinates and its quad's lod only).
    void texel(float lod, float s, float t, float out[4]) const;
    // texel() for n fragments: fragment k's at (s[k], t[k]) in a quad of level of detail lod[k], into channel planes
    // (out[c][k]; n a multiple of 4 or the planes and inputs padded to one).
    void texels(int n, const float* lod, const float* s, const float* t, float* const out[4]) const;
    // sample_quad_softpipe.
    void quad(const float s[4], const float t[4], float rgba[4][4]) const;

    struct Level {
        const std::uint8_t* rgba = nullptr; // the level's texels (null where the texture has no such image)
        std::size_t row = 0;                // texels per row of the image
        int w = 1, h = 1;                   // the level's size as the resource's level 0 minified
    };
    enum class Wrap : std::uint8_t { repeat, clamp, clamp_to_edge };
    // An image filter as softpipe picks its function: the power-of-two fast paths, else the generic ones.
    enum class Img : std::uint8_t { pot_repeat_nearest, pot_repeat_linear, pot_clamp_nearest, nearest, linear };

    Level levels[kMaxTextureLevels];
    int first_level = 0, last_level = 0;
    int mip = 0; // 0: none, 1: nearest, 2: linear
    bool same_filter = false;       // the minification image filter is the magnification one
    bool pot_linear_repeat = false; // softpipe's linear-mipmap fast path (power of two, linear, repeat)
    Img min_img = Img::nearest, mag_img = Img::nearest;
    Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;
    float min_lod = 0.0f, max_lod = 0.0f, lod_bias = 0.0f;
    float base_w = 1.0f, base_h = 1.0f; // the first level's size
    alignas(16) float border[4] = {0, 0, 0, 0};
};

// tex_env_softpipe for n fragments in channel planes (color[c][j], texel[c][j], out[c][j]; n a multiple of 4, out may
// alias color), the same operations per fragment, four at a time in SSE lanes.
void tex_env_softpipe_planes(const TextureEnv& env, GLenum base_format, int n, const float* const color[4],
                             const float* const texel[4], float* const out[4]);

// Whether tex_env_softpipe's result is the primary colour as given, whatever the texel (GL_DECAL of a format
// without colour).
bool tex_env_keeps_color_softpipe(const TextureEnv& env, GLenum base_format);

} // namespace ffshim
