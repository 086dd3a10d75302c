// Issue 19: softpipe's texture sampling and texture environment (ffshim/texture.h), Mesa 22.3's arithmetic
// bit for bit (docs/mesa-facts.md, "Texturing: softpipe's sampler and environment").
//
// The sampler is softpipe's C sampler (sp_tex_sample.c) as the fixed-function fragment program's TEX reaches
// it through tgsi_exec: one level of detail per 2x2 quad from the quad's coordinate differences, lambda
// through util_fast_log2 (a 257-entry table), the level clamped to [min_lod, max_lod] as the state tracker
// hands them over, the mipmap and image filters chosen as softpipe chooses them (its power-of-two fast paths
// included), texels fetched as ubyte * (1/255) floats. The environment is the texenv program as tgsi_exec
// runs it.
#include "rs_texture_softpipe.h"

#include <emmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace ffshim {
namespace {

// gallium's floor to int (u_math.h util_ifloor): the two roundings of 12582912.5 +- f in double then float.
// Equal to floor(f) except for negative f smaller in magnitude than about 2^-30 (then 0).
int sp_ifloor(float f) {
    const double af = static_cast<double>(3 << 22) + 0.5 + static_cast<double>(f);
    const double bf = static_cast<double>(3 << 22) + 0.5 - static_cast<double>(f);
    const float fa = static_cast<float>(af), fb = static_cast<float>(bf);
    std::int32_t ai, bi;
    std::memcpy(&ai, &fa, sizeof ai);
    std::memcpy(&bi, &fb, sizeof bi);
    return (ai - bi) >> 1;
}

float sp_frac(float f) {
    return f - std::floor(f);
}

// v0 + a * (v1 - v0), each step rounded (softpipe's lerp).
float sp_lerp(float a, float v0, float v1) {
    const float d = v1 - v0;
    const float m = a * d;
    return v0 + m;
}

// gallium's CLAMP macro: NaN goes to the minimum.
float sp_clamp(float x, float lo, float hi) {
    return x > lo ? (x > hi ? hi : x) : lo;
}

// util_fast_log2: the float's exponent plus a table of log2(1 + i/256) at the mantissa's nearest 1/256.
struct Log2Table {
    float v[257];
    Log2Table() {
        for (int i = 0; i < 257; ++i)
            v[i] = static_cast<float>(std::log2(1.0 + i * (1.0 / 256)));
    }
};
const Log2Table kLog2Table; // built once, at start-up (a function's static would be checked on every call)
float sp_fast_log2(float x) {
    const Log2Table& table = kLog2Table;
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const float exponent = static_cast<float>(static_cast<int>((bits & 0x7f800000u) >> 23) - 127);
    const float mantissa = table.v[((bits & 0x007fffffu) + (1u << 14)) >> 15];
    return exponent + mantissa;
}

// The state tracker's LOD bias: clamped to [-16, 16] and rounded to a multiple of 1/256
// (util_quantize_lod_bias).
float quantize_lod_bias(float bias) {
    bias = sp_clamp(bias, -16.0f, 16.0f);
    return std::round(bias * 256.0f) / 256.0f;
}

unsigned minify(unsigned v, int levels) {
    return std::max(1u, v >> levels);
}
bool pow2_or_zero(unsigned v) {
    return (v & (v - 1)) == 0;
}
unsigned log2_floor(unsigned v) {
    return 31u - static_cast<unsigned>(__builtin_clz(v | 1u));
}

using Wrap = SamplerSoftpipe::Wrap;
using Img = SamplerSoftpipe::Img;
using Level = SamplerSoftpipe::Level;

Wrap wrap_of(GLenum w) {
    return w == GL_CLAMP ? Wrap::clamp : w == GL_CLAMP_TO_EDGE ? Wrap::clamp_to_edge : Wrap::repeat;
}

// The border colour as the state tracker hands it to the sampler: per the base format's components
// (texstate's colour translation), then clamped to [0, 1] for a unorm format.
void translate_border(GLenum base, const float in[4], float out[4]) {
    float c[4] = {in[0], in[1], in[2], in[3]};
    switch (base) {
    case GL_RGB:
        c[3] = 1.0f;
        break;
    case GL_ALPHA:
        c[0] = c[1] = c[2] = 0.0f;
        break;
    case GL_LUMINANCE:
        c[1] = c[2] = c[0];
        c[3] = 1.0f;
        break;
    case GL_LUMINANCE_ALPHA:
        c[1] = c[2] = c[0];
        break;
    case GL_INTENSITY:
        c[1] = c[2] = c[3] = c[0];
        break;
    default:
        break;
    }
    for (int i = 0; i < 4; ++i)
        out[i] = sp_clamp(c[i], 0.0f, 1.0f);
}

// The texel at (x, y) of a level, its four channels as floats (ubyte * (1/255) each, in SSE lanes: the same
// conversion and product per channel); outside the level: the border colour.
__m128 fetch(const Level& l, const float* border, int x, int y) {
    if (x < 0 || x >= l.w || y < 0 || y >= l.h) return _mm_load_ps(border);
    const std::uint8_t* p = l.rgba + (static_cast<std::size_t>(y) * l.row + static_cast<std::size_t>(x)) * 4;
    std::int32_t bits;
    std::memcpy(&bits, p, sizeof bits);
    const __m128i zero = _mm_setzero_si128();
    const __m128i v = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(bits), zero), zero);
    return _mm_mul_ps(_mm_cvtepi32_ps(v), _mm_set1_ps(1.0f / 255.0f));
}

// sp_lerp of each channel: v0 + a * (v1 - v0), each step rounded.
__m128 lerp4(__m128 a, __m128 v0, __m128 v1) {
    return _mm_add_ps(v0, _mm_mul_ps(a, _mm_sub_ps(v1, v0)));
}

int repeat_index(int coord, unsigned size) {
    return static_cast<int>((static_cast<unsigned>(coord) + size * 1024u) % size);
}

// Nearest texel index along one axis.
int wrap_nearest(Wrap mode, float s, unsigned size) {
    switch (mode) {
    case Wrap::repeat: {
        const float u = s * static_cast<float>(size);
        return repeat_index(sp_ifloor(u), size);
    }
    case Wrap::clamp: {
        const float u = s * static_cast<float>(size);
        if (u <= 0.0f) return 0;
        if (u >= static_cast<float>(size)) return static_cast<int>(size) - 1;
        return sp_ifloor(u);
    }
    case Wrap::clamp_to_edge:
    default: {
        const float u = s * static_cast<float>(size);
        if (u < 0.5f) return 0;
        if (u > static_cast<float>(size) - 0.5f) return static_cast<int>(size) - 1;
        return sp_ifloor(u);
    }
    }
}

// The two texel indices and the weight of the second along one axis.
void wrap_linear(Wrap mode, float s, unsigned size, int& i0, int& i1, float& w) {
    switch (mode) {
    case Wrap::repeat: {
        const float u = s * static_cast<float>(size) - 0.5f;
        i0 = repeat_index(sp_ifloor(u), size);
        i1 = repeat_index(i0 + 1, size);
        w = sp_frac(u);
        return;
    }
    case Wrap::clamp: {
        const float u = sp_clamp(s * static_cast<float>(size), 0.0f, static_cast<float>(size)) - 0.5f;
        i0 = sp_ifloor(u);
        i1 = i0 + 1;
        w = sp_frac(u);
        return;
    }
    case Wrap::clamp_to_edge:
    default: {
        const float u = sp_clamp(s * static_cast<float>(size), 0.0f, static_cast<float>(size)) - 0.5f;
        i0 = sp_ifloor(u);
        i1 = i0 + 1;
        if (i0 < 0) i0 = 0;
        if (i1 >= static_cast<int>(size)) i1 = static_cast<int>(size) - 1;
        w = sp_frac(u);
        return;
    }
    }
}

// The four texels at (x0 | x1, y0 | y1) blended by the weights xw, yw (bilerp: x first, then y).
__m128 bilinear(const Level& l, const float* border, int x0, int x1, int y0, int y1, float xw, float yw) {
    const __m128 t00 = fetch(l, border, x0, y0), t10 = fetch(l, border, x1, y0);
    const __m128 t01 = fetch(l, border, x0, y1), t11 = fetch(l, border, x1, y1);
    const __m128 wx = _mm_set1_ps(xw);
    return lerp4(_mm_set1_ps(yw), lerp4(wx, t00, t10), lerp4(wx, t01, t11));
}

// One image filter at one level (softpipe's img_filter_2d_*, its power-of-two fast paths where it takes them:
// there a level's size is the power of two minified, which is the level's size).
__m128 img_filter(const SamplerSoftpipe& sp, Img img, int level, float s, float t) {
    const Level& l = sp.levels[level];
    const float* border = sp.border;
    switch (img) {
    case Img::pot_repeat_nearest: {
        const float u = s * static_cast<float>(l.w), v = t * static_cast<float>(l.h);
        const int x0 = sp_ifloor(u) & (l.w - 1), y0 = sp_ifloor(v) & (l.h - 1);
        return fetch(l, border, x0, y0);
    }
    case Img::pot_repeat_linear: {
        const float u = s * static_cast<float>(l.w) - 0.5f, v = t * static_cast<float>(l.h) - 0.5f;
        const int uf = sp_ifloor(u), vf = sp_ifloor(v);
        const float xw = u - static_cast<float>(uf), yw = v - static_cast<float>(vf);
        const int x0 = uf & (l.w - 1), y0 = vf & (l.h - 1);
        const int x1 = (x0 + 1) & (l.w - 1), y1 = (y0 + 1) & (l.h - 1);
        return bilinear(l, border, x0, x1, y0, y1, xw, yw);
    }
    case Img::pot_clamp_nearest: {
        const float u = s * static_cast<float>(l.w), v = t * static_cast<float>(l.h);
        const int x0 = std::clamp(sp_ifloor(u), 0, l.w - 1);
        const int y0 = std::clamp(sp_ifloor(v), 0, l.h - 1);
        return fetch(l, border, x0, y0);
    }
    case Img::nearest: {
        const unsigned w = static_cast<unsigned>(l.w), h = static_cast<unsigned>(l.h);
        return fetch(l, border, wrap_nearest(sp.wrap_s, s, w), wrap_nearest(sp.wrap_t, t, h));
    }
    case Img::linear:
    default: {
        const unsigned w = static_cast<unsigned>(l.w), h = static_cast<unsigned>(l.h);
        int x0, x1, y0, y1;
        float xw, yw;
        wrap_linear(sp.wrap_s, s, w, x0, x1, xw);
        wrap_linear(sp.wrap_t, t, h, y0, y1, yw);
        return bilinear(l, border, x0, x1, y0, y1, xw, yw);
    }
    }
}

// The texel of one fragment of a quad of level of detail lod: softpipe's mipmap filter choosing the level(s) and
// image filter.
__m128 sample(const SamplerSoftpipe& sp, float lod, float s, float t) {
    switch (sp.mip) {
    case 0:
        return img_filter(sp, sp.same_filter || lod <= 0.0f ? sp.mag_img : sp.min_img, sp.first_level, s, t);
    case 1:
        if (lod <= 0.0f) return img_filter(sp, sp.mag_img, sp.first_level, s, t);
        return img_filter(sp, sp.min_img, std::min(sp.first_level + static_cast<int>(lod + 0.5f), sp.last_level),
                          s, t);
    default: {
        const int level0 = sp.first_level + static_cast<int>(lod);
        if (sp.pot_linear_repeat) {
            if (static_cast<unsigned>(level0) >= static_cast<unsigned>(sp.last_level))
                return img_filter(sp, Img::pot_repeat_linear, level0 < 0 ? sp.first_level : sp.last_level, s, t);
        } else if (lod <= 0.0f) {
            return img_filter(sp, sp.mag_img, sp.first_level, s, t);
        } else if (level0 >= sp.last_level) {
            return img_filter(sp, sp.min_img, sp.last_level, s, t);
        }
        const float blend = sp_frac(lod);
        const __m128 a = img_filter(sp, sp.min_img, level0, s, t);
        const __m128 b = img_filter(sp, sp.min_img, level0 + 1, s, t);
        return lerp4(_mm_set1_ps(blend), a, b);
    }
    }
}

} // namespace

SamplerSoftpipe::SamplerSoftpipe(const TextureObject& tex, const TextureEnv& env) {
    const int base = tex.base_level;
    const TextureLevel* b = tex.level(base);
    // The resource's level 0: the image at level 0 where it is consistent with the base level, else the base
    // level's size scaled up (st_finalize_texture's choice).
    unsigned width0, height0;
    const TextureLevel* l0 = tex.level(0);
    if (l0 && static_cast<int>(minify(static_cast<unsigned>(l0->width), base)) == b->width &&
        static_cast<int>(minify(static_cast<unsigned>(l0->height), base)) == b->height) {
        width0 = static_cast<unsigned>(l0->width);
        height0 = static_cast<unsigned>(l0->height);
    } else {
        width0 = b->width > 1 ? static_cast<unsigned>(b->width) << base : 1u;
        height0 = b->height > 1 ? static_cast<unsigned>(b->height) << base : 1u;
        if (width0 == 1 && height0 == 1) width0 <<= base;
    }
    const bool pot2d = pow2_or_zero(width0) && pow2_or_zero(height0);
    for (int i = 0; i < kMaxTextureLevels; ++i) {
        Level& l = levels[i];
        l.w = static_cast<int>(minify(width0, i));
        l.h = static_cast<int>(minify(height0, i));
        if (const TextureLevel* image = tex.level(i)) {
            l.rgba = image->rgba.data();
            l.row = static_cast<std::size_t>(image->width);
        }
    }
    first_level = base;
    if (mipmapped(tex.min_filter)) {
        // The last level of a complete mipmap: the base level's log2 size, at most max_level.
        const int top =
            base + static_cast<int>(log2_floor(static_cast<unsigned>(std::max(b->width, b->height))));
        last_level = std::min({top, tex.max_level, kMaxTextureLevels - 1});
    } else {
        last_level = base;
    }
    wrap_s = wrap_of(tex.wrap_s);
    wrap_t = wrap_of(tex.wrap_t);
    // An image filter as img_filter runs it: the power-of-two fast paths where both wraps agree.
    const bool fast = pot2d && wrap_s == wrap_t;
    auto img_of = [&](bool linear) {
        if (fast && wrap_s == Wrap::repeat) return linear ? Img::pot_repeat_linear : Img::pot_repeat_nearest;
        if (fast && wrap_s == Wrap::clamp && !linear) return Img::pot_clamp_nearest;
        return linear ? Img::linear : Img::nearest;
    };
    const bool mag_linear = tex.mag_filter != GL_NEAREST;
    // The minification filter as its image filter and its mipmap filter.
    const GLenum minf = tex.min_filter;
    const bool min_linear =
        !(minf == GL_NEAREST || minf == GL_NEAREST_MIPMAP_NEAREST || minf == GL_NEAREST_MIPMAP_LINEAR);
    mip = minf == GL_NEAREST || minf == GL_LINEAR                                   ? 0
          : minf == GL_NEAREST_MIPMAP_NEAREST || minf == GL_LINEAR_MIPMAP_NEAREST ? 1
                                                                                  : 2;
    mag_img = img_of(mag_linear);
    min_img = img_of(min_linear);
    same_filter = mag_linear == min_linear;
    pot_linear_repeat = pot2d && mip == 2 && same_filter && min_linear && wrap_s == Wrap::repeat &&
                        wrap_t == Wrap::repeat;
    // The state tracker raises min_lod to 0; a max_lod below min_lod stays as given (gallium's clamp then
    // gives max_lod to a lambda above min_lod and min_lod to the rest).
    min_lod = std::max(tex.min_lod, 0.0f);
    max_lod = tex.max_lod;
    lod_bias = quantize_lod_bias(env.lod_bias);
    base_w = static_cast<float>(minify(width0, first_level));
    base_h = static_cast<float>(minify(height0, first_level));
    translate_border(tex.base_format, tex.border_color, border);
}

// Level of detail, one per quad: the differences right minus left and top minus bottom along the quad's bottom
// row's left fragment (fragments 3 - 2 and 0 - 2 of the interface's layout), scaled by the base level's size.
float SamplerSoftpipe::lod(const float s[4], const float t[4]) const {
    const float dsdx = std::fabs(s[3] - s[2]), dsdy = std::fabs(s[0] - s[2]);
    const float dtdx = std::fabs(t[3] - t[2]), dtdy = std::fabs(t[0] - t[2]);
    const float maxx = std::max(dsdx, dsdy) * base_w;
    const float maxy = std::max(dtdx, dtdy) * base_h;
    const float rho = std::max(maxx, maxy);
    const float lambda = sp_fast_log2(rho) + lod_bias;
    return sp_clamp(lambda, min_lod, max_lod);
}

void SamplerSoftpipe::texel(float lod, float s, float t, float out[4]) const {
    _mm_storeu_ps(out, sample(*this, lod, s, t));
}

void SamplerSoftpipe::texels(int n, const float* lod, const float* s, const float* t, float* const out[4]) const {
    int k = 0;
    for (; k + 4 <= n; k += 4) {
        __m128 v0 = sample(*this, lod[k], s[k], t[k]), v1 = sample(*this, lod[k + 1], s[k + 1], t[k + 1]);
        __m128 v2 = sample(*this, lod[k + 2], s[k + 2], t[k + 2]), v3 = sample(*this, lod[k + 3], s[k + 3], t[k + 3]);
        _MM_TRANSPOSE4_PS(v0, v1, v2, v3); // four fragments' channels into four channels' fragments (moves only)
        _mm_storeu_ps(out[0] + k, v0);
        _mm_storeu_ps(out[1] + k, v1);
        _mm_storeu_ps(out[2] + k, v2);
        _mm_storeu_ps(out[3] + k, v3);
    }
    for (; k < n; ++k) {
        alignas(16) float v[4];
        _mm_store_ps(v, sample(*this, lod[k], s[k], t[k]));
        for (int c = 0; c < 4; ++c) out[c][k] = v[c];
    }
}

void SamplerSoftpipe::quad(const float s[4], const float t[4], float rgba[4][4]) const {
    const float l = lod(s, t);
    for (int k = 0; k < 4; ++k)
        texel(l, s[k], t[k], rgba[k]);
}

void sample_quad_softpipe(const TextureObject& tex, const TextureEnv& env, const float s[4], const float t[4],
                          float rgba[4][4]) {
    SamplerSoftpipe(tex, env).quad(s, t, rgba);
}

void tex_env_softpipe_planes(const TextureEnv& env, GLenum base_format, int n, const float* const color[4],
                             const float* const texel[4], float* const out[4]) {
    const bool has_rgb = base_format != GL_ALPHA;
    const bool has_alpha = base_format == GL_ALPHA || base_format == GL_LUMINANCE_ALPHA ||
                           base_format == GL_INTENSITY || base_format == GL_RGBA;
    const __m128 one = _mm_set1_ps(1.0f);
    // mix(a, b, t) = a + t * (b - a), each step rounded (sp_lerp(t, a, b)).
    auto mix = [](__m128 a, __m128 b, __m128 t) { return _mm_add_ps(a, _mm_mul_ps(t, _mm_sub_ps(b, a))); };
    // std::min(v, 1): minps(1, v) is 1 < v ? 1 : v (NaN stays).
    auto min1 = [&](__m128 v) { return _mm_min_ps(one, v); };
    for (int j = 0; j < n; j += 4) {
        __m128 p[4], x[4];
        for (int c = 0; c < 4; ++c) {
            p[c] = _mm_loadu_ps(color[c] + j);
            x[c] = _mm_loadu_ps(texel[c] + j);
        }
        __m128 r[4] = {p[0], p[1], p[2], p[3]};
        switch (env.mode) {
        case GL_REPLACE:
            if (has_rgb) r[0] = x[0], r[1] = x[1], r[2] = x[2];
            if (has_alpha) r[3] = x[3];
            break;
        case GL_MODULATE:
            if (has_rgb)
                for (int c = 0; c < 3; ++c) r[c] = _mm_mul_ps(x[c], p[c]);
            if (has_alpha) r[3] = _mm_mul_ps(x[3], p[3]);
            break;
        case GL_DECAL:
            if (base_format == GL_RGB)
                for (int c = 0; c < 3; ++c) r[c] = x[c];
            else if (base_format == GL_RGBA)
                for (int c = 0; c < 3; ++c) r[c] = mix(p[c], x[c], x[3]);
            break;
        case GL_BLEND:
            if (has_rgb)
                for (int c = 0; c < 3; ++c) r[c] = mix(p[c], _mm_set1_ps(env.color[c]), x[c]);
            if (base_format == GL_INTENSITY)
                r[3] = mix(p[3], _mm_set1_ps(env.color[3]), x[3]);
            else if (has_alpha)
                r[3] = _mm_mul_ps(x[3], p[3]);
            break;
        case GL_ADD:
            if (has_rgb)
                for (int c = 0; c < 3; ++c) r[c] = min1(_mm_add_ps(x[c], p[c]));
            if (base_format == GL_INTENSITY)
                r[3] = min1(_mm_add_ps(x[3], p[3]));
            else if (has_alpha)
                r[3] = _mm_mul_ps(x[3], p[3]);
            break;
        default:
            break;
        }
        for (int c = 0; c < 4; ++c) _mm_storeu_ps(out[c] + j, r[c]);
    }
}

bool tex_env_keeps_color_softpipe(const TextureEnv& env, GLenum base_format) {
    return env.mode == GL_DECAL && base_format != GL_RGB && base_format != GL_RGBA;
}

void tex_env_softpipe(const TextureEnv& env, GLenum base_format, const float color[4], const float texel[4],
                      float out[4]) {
    const float p[4] = {color[0], color[1], color[2], color[3]};
    const float x[4] = {texel[0], texel[1], texel[2], texel[3]};
    const bool has_rgb = base_format != GL_ALPHA;
    const bool has_alpha = base_format == GL_ALPHA || base_format == GL_LUMINANCE_ALPHA ||
                           base_format == GL_INTENSITY || base_format == GL_RGBA;
    // mix(a, b, t) as the program computes it.
    auto mix = [](float a, float b, float t) { return sp_lerp(t, a, b); };
    float r[4] = {p[0], p[1], p[2], p[3]};
    switch (env.mode) {
    case GL_REPLACE:
        if (has_rgb) r[0] = x[0], r[1] = x[1], r[2] = x[2];
        if (has_alpha) r[3] = x[3];
        break;
    case GL_MODULATE:
        if (has_rgb)
            for (int c = 0; c < 3; ++c)
                r[c] = x[c] * p[c];
        if (has_alpha) r[3] = x[3] * p[3];
        break;
    case GL_DECAL:
        if (base_format == GL_RGB)
            for (int c = 0; c < 3; ++c)
                r[c] = x[c];
        else if (base_format == GL_RGBA)
            for (int c = 0; c < 3; ++c)
                r[c] = mix(p[c], x[c], x[3]);
        break;
    case GL_BLEND:
        if (has_rgb)
            for (int c = 0; c < 3; ++c)
                r[c] = mix(p[c], env.color[c], x[c]);
        if (base_format == GL_INTENSITY)
            r[3] = mix(p[3], env.color[3], x[3]);
        else if (has_alpha)
            r[3] = x[3] * p[3];
        break;
    case GL_ADD:
        if (has_rgb)
            for (int c = 0; c < 3; ++c)
                r[c] = std::min(x[c] + p[c], 1.0f);
        if (base_format == GL_INTENSITY)
            r[3] = std::min(x[3] + p[3], 1.0f);
        else if (has_alpha)
            r[3] = x[3] * p[3];
        break;
    default:
        break;
    }
    for (int c = 0; c < 4; ++c)
        out[c] = r[c];
}

} // namespace ffshim
