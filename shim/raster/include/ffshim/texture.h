// Issue 19: texturing as the raster stage reads it. A texture object's images and sampler state (glTexImage2D,
// glTexSubImage2D, glTexParameter), the texture environment (glTexEnv), and the samplers and environment functions
// of each profile: llvmpipe's and softpipe's arithmetic bit for bit (docs/mesa-facts.md, "Texturing"), shim:spec's
// in double precision as the GL 2.1 text (§3.8.8-3.8.13) gives it.
#pragma once

#include "ffshim/state.h"

#include <GL/gl.h>

#include <cstdint>
#include <vector>

namespace ffshim {

// One mipmap level, its texels expanded to RGBA8 from the base format (the driver's own format fetches to the same
// RGBA: LUMINANCE L to (L, L, L, 1), ALPHA A to (0, 0, 0, A), LUMINANCE_ALPHA to (L, L, L, A), INTENSITY I to
// (I, I, I, I), RGB to (R, G, B, 1)). Row 0 is t = 0: the first row glTexImage2D reads.
struct TextureLevel {
    int width = 0, height = 0; // texels; 0 x 0: the level is not specified
    std::vector<std::uint8_t> rgba;
    GLenum base_format = GL_RGBA; // the level's base internal format (TextureObject::base_format)
};

// The maximum texture size and level count of Mesa 22.3's llvmpipe and softpipe (GL_MAX_TEXTURE_SIZE 16384).
inline constexpr int kMaxTextureLevels = 15;

// A texture object of target GL_TEXTURE_2D, GL's initial values (GL 2.1 table 6.16).
struct TextureObject {
    GLenum base_format = GL_RGBA; // of level base_level (set for each draw): GL_ALPHA, GL_LUMINANCE,
                                  // GL_LUMINANCE_ALPHA, GL_INTENSITY, GL_RGB or GL_RGBA
    std::vector<TextureLevel> levels; // index: the level
    GLenum min_filter = GL_NEAREST_MIPMAP_LINEAR;
    GLenum mag_filter = GL_LINEAR;
    GLenum wrap_s = GL_REPEAT, wrap_t = GL_REPEAT; // GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE
    float border_color[4] = {0, 0, 0, 0};          // GL_TEXTURE_BORDER_COLOR, clamped to [0, 1] when set
    float min_lod = -1000.0f, max_lod = 1000.0f;   // GL_TEXTURE_MIN_LOD, GL_TEXTURE_MAX_LOD
    int base_level = 0, max_level = 1000;          // GL_TEXTURE_BASE_LEVEL, GL_TEXTURE_MAX_LEVEL

    const TextureLevel* level(int i) const {
        return i >= 0 && i < static_cast<int>(levels.size()) && levels[static_cast<std::size_t>(i)].width > 0
                   ? &levels[static_cast<std::size_t>(i)]
                   : nullptr;
    }
};

// Whether a minification filter reads mipmaps.
inline bool mipmapped(GLenum min_filter) { return min_filter != GL_NEAREST && min_filter != GL_LINEAR; }

// The texture environment of unit 0 (glTexEnv, GL_TEXTURE_ENV and GL_TEXTURE_FILTER_CONTROL).
struct TextureEnv {
    GLenum mode = GL_MODULATE;           // GL_MODULATE, GL_REPLACE, GL_DECAL, GL_BLEND, GL_ADD
    float color[4] = {0, 0, 0, 0};       // GL_TEXTURE_ENV_COLOR, clamped to [0, 1]
    float lod_bias = 0.0f;               // GL_TEXTURE_LOD_BIAS of GL_TEXTURE_FILTER_CONTROL
};

// Sampling of one 2x2 quad of fragments, as the drivers' fragment shaders sample: texture coordinates after the
// divide by q, fragment k of the quad at (x0 + (k & 1), y0 + (k >> 1)) with (x0, y0) even, y in the rasterizer's
// rows (y down from the window's top). The level of detail comes from the quad's differences; rgba[k] receives
// fragment k's filtered texel, each channel in [0, 1]. llvmpipe's `fma`: Arithmetic::fma (its float sampler's
// lerps are multiply-adds, fused where Mesa sees FMA).
void sample_quad_llvmpipe(const TextureObject& tex, const TextureEnv& env, const float s[4], const float t[4],
                          float rgba[4][4], bool fma);
// Two quads of one 8-wide vector of llvmpipe's fragment shader with AVX (quads at x0 and x0 + 2 of a 4x4 block, x0 a
// multiple of 4): s[0..3], t[0..3] the first quad's, s[4..7], t[4..7] the second's. Its float sampler (a GL_CLAMP
// wrap) runs the linear filter for both where the quads disagree on minification and one of them needs it.
void sample_quad_pair_llvmpipe(const TextureObject& tex, const TextureEnv& env, const float s[8], const float t[8],
                               float rgba[8][4], bool fma);
// llvmpipe's sampler prepared once for a draw's texture and environment (the texture's completeness, its border
// colour as the base format sees it, the level-of-detail state the driver derives from the sampler): quad() gives
// sample_quad_llvmpipe's texels and quad_pair() sample_quad_pair_llvmpipe's, bit for bit, without deriving that
// state again for each quad; where the CPU has AVX2 and FMA (whatever the driver's arithmetic), the fragments are
// sampled in eight SIMD lanes (a quad pair together, where its quads share their levels and filter), the scalar
// operations lane by lane. Refers to the texture: valid while the texture object is unchanged.
struct SamplerLlvmpipe {
    SamplerLlvmpipe(const TextureObject& tex, const TextureEnv& env, bool fma);
    void quad(const float s[4], const float t[4], float rgba[4][4]) const;
    // quads: which of the two quads' texels to write (bit 0 the first, bit 1 the second); both quads' levels of
    // detail decide the pair's filter all the same.
    void quad_pair(const float s[8], const float t[8], float rgba[8][4], unsigned quads = 3) const;
    // quad_pair's texels with the pair's fragments in rows, as channel planes: s[i], t[i] for column x0 + (i & 3) of
    // row y0 + (i >> 2) (the first quad: i = 0, 1, 4, 5); top[c][j] receives channel c of column x0 + j's texel in
    // row y0 and bottom[c][j] in row y0 + 1 (j = 0..3; a null one is left out). Both quads are sampled.
    void rows(const float s[8], const float t[8], float* const top[4], float* const bottom[4]) const;

    const TextureObject* tex;
    bool complete = false, aos = false, fma = false, lanes = false;
    float border[4] = {0, 0, 0, 0};
    GLenum min_img = GL_NEAREST, mag = GL_NEAREST;
    int mip = 0; // 0: none, 1: nearest, 2: linear
    float bias = 0.0f, min_lod = 0.0f, max_lod = 0.0f;
    int first = 0, last = 0;
    bool need_lod = false, lod_equal = false, apply_min = false, apply_max = false;
    float base_w = 0.0f, base_h = 0.0f;
};
void sample_quad_softpipe(const TextureObject& tex, const TextureEnv& env, const float s[4], const float t[4],
                          float rgba[4][4]);
// shim:spec: one fragment from its coordinates and their exact partial derivatives in window x and y (GL 2.1 §3.8.8:
// rho = max of the lengths of the derivative vectors, lambda = log2(rho) + bias clamped to [min_lod, max_lod]).
void sample_spec(const TextureObject& tex, const TextureEnv& env, double s, double t, double dsdx, double dtdx,
                 double dsdy, double dtdy, double rgba[4]);

// The texture environment's combination of the fragment's primary colour and its texel (GL 2.1 table 3.22 and
// 3.23, by the texture's base format), as each profile's fragment shader computes it; out may alias color.
void tex_env_llvmpipe(const TextureEnv& env, GLenum base_format, const float color[4], const float texel[4],
                      float out[4], bool fma);
// tex_env_llvmpipe for n fragments in channel planes (color[c][j], texel[c][j], out[c][j]; n a multiple of 8 or the
// planes padded to one), the same operations per fragment: eight at a time in AVX2 lanes where the CPU has AVX2.
void tex_env_llvmpipe_planes(const TextureEnv& env, GLenum base_format, int n, const float* const color[4],
                             const float* const texel[4], float* const out[4]);
void tex_env_softpipe(const TextureEnv& env, GLenum base_format, const float color[4], const float texel[4],
                      float out[4]);
void tex_env_spec(const TextureEnv& env, GLenum base_format, const double color[4], const double texel[4],
                  double out[4]);

} // namespace ffshim
