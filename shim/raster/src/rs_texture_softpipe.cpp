// Issue 19: softpipe's texture sampling and texture environment (ffshim/texture.h), Mesa 22.3's arithmetic
// bit for bit (docs/mesa-facts.md, "Texturing: softpipe's sampler and environment").
//
// The sampler is softpipe's C sampler (sp_tex_sample.c) as the fixed-function fragment program's TEX reaches
// it through tgsi_exec: one level of detail per 2x2 quad from the quad's coordinate differences, lambda
// through util_fast_log2 (a 257-entry table), the level clamped to [min_lod, max_lod] as the state tracker
// hands them over, the mipmap and image filters chosen as softpipe chooses them (its power-of-two fast paths
// included), texels fetched as ubyte * (1/255) floats. The environment is the texenv program as tgsi_exec
// runs it.
#include "ffshim/texture.h"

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
float sp_fast_log2(float x) {
    static const Log2Table table;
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

enum class Wrap { repeat, clamp, clamp_to_edge };
enum class Filter { nearest, linear };
enum class MipFilter { none, nearest, linear };

Wrap wrap_of(GLenum w) {
    return w == GL_CLAMP ? Wrap::clamp : w == GL_CLAMP_TO_EDGE ? Wrap::clamp_to_edge : Wrap::repeat;
}

// What softpipe samples from: the resource's level-0 size, the view's first and last level, the sampler.
struct Sampler {
    const TextureObject* tex;
    unsigned width0, height0;
    bool pot2d;
    unsigned xpot, ypot; // log2 of width0, height0
    int first_level, last_level;
    Filter min_img, mag_img;
    MipFilter mip;
    Wrap wrap_s, wrap_t;
    float min_lod, max_lod, lod_bias;
    float border[4];
};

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

Sampler make_sampler(const TextureObject& tex, const TextureEnv& env) {
    Sampler s{};
    s.tex = &tex;
    const int base = tex.base_level;
    const TextureLevel* b = tex.level(base);
    // The resource's level 0: the image at level 0 where it is consistent with the base level, else the base
    // level's size scaled up (st_finalize_texture's choice).
    const TextureLevel* l0 = tex.level(0);
    if (l0 && static_cast<int>(minify(static_cast<unsigned>(l0->width), base)) == b->width &&
        static_cast<int>(minify(static_cast<unsigned>(l0->height), base)) == b->height) {
        s.width0 = static_cast<unsigned>(l0->width);
        s.height0 = static_cast<unsigned>(l0->height);
    } else {
        s.width0 = b->width > 1 ? static_cast<unsigned>(b->width) << base : 1u;
        s.height0 = b->height > 1 ? static_cast<unsigned>(b->height) << base : 1u;
        if (s.width0 == 1 && s.height0 == 1) s.width0 <<= base;
    }
    s.pot2d = pow2_or_zero(s.width0) && pow2_or_zero(s.height0);
    s.xpot = log2_floor(s.width0);
    s.ypot = log2_floor(s.height0);
    s.first_level = base;
    const bool mip = mipmapped(tex.min_filter);
    if (mip) {
        // The last level of a complete mipmap: the base level's log2 size, at most max_level.
        const int top =
            base + static_cast<int>(log2_floor(static_cast<unsigned>(std::max(b->width, b->height))));
        s.last_level = std::min({top, tex.max_level, kMaxTextureLevels - 1});
    } else {
        s.last_level = base;
    }
    s.mag_img = tex.mag_filter == GL_NEAREST ? Filter::nearest : Filter::linear;
    // The minification filter as its image filter and its mipmap filter.
    const GLenum minf = tex.min_filter;
    s.min_img = minf == GL_NEAREST || minf == GL_NEAREST_MIPMAP_NEAREST || minf == GL_NEAREST_MIPMAP_LINEAR
                    ? Filter::nearest
                    : Filter::linear;
    s.mip = minf == GL_NEAREST || minf == GL_LINEAR                                   ? MipFilter::none
            : minf == GL_NEAREST_MIPMAP_NEAREST || minf == GL_LINEAR_MIPMAP_NEAREST ? MipFilter::nearest
                                                                                    : MipFilter::linear;
    s.wrap_s = wrap_of(tex.wrap_s);
    s.wrap_t = wrap_of(tex.wrap_t);
    // The state tracker raises min_lod to 0; a max_lod below min_lod stays as given (gallium's clamp then
    // gives max_lod to a lambda above min_lod and min_lod to the rest).
    s.min_lod = std::max(tex.min_lod, 0.0f);
    s.max_lod = tex.max_lod;
    s.lod_bias = quantize_lod_bias(env.lod_bias);
    translate_border(tex.base_format, tex.border_color, s.border);
    return s;
}

// The texel at (x, y) of a level, as floats; outside the level: the border colour.
void fetch(const Sampler& sp, int level, int x, int y, float out[4]) {
    const int w = static_cast<int>(minify(sp.width0, level)), h = static_cast<int>(minify(sp.height0, level));
    if (x < 0 || x >= w || y < 0 || y >= h) {
        for (int c = 0; c < 4; ++c)
            out[c] = sp.border[c];
        return;
    }
    const TextureLevel* l = sp.tex->level(level);
    const std::uint8_t* p = &l->rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(l->width) +
                                      static_cast<std::size_t>(x)) *
                                     4];
    for (int c = 0; c < 4; ++c)
        out[c] = static_cast<float>(p[c]) * (1.0f / 255.0f);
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

void bilerp(float xw, float yw, const float t00[4], const float t10[4], const float t01[4],
            const float t11[4], float out[4]) {
    for (int c = 0; c < 4; ++c) {
        const float a = sp_lerp(xw, t00[c], t10[c]);
        const float b = sp_lerp(xw, t01[c], t11[c]);
        out[c] = sp_lerp(yw, a, b);
    }
}

unsigned pot_size(unsigned log2size, int level) {
    return static_cast<int>(log2size) >= level ? 1u << (log2size - static_cast<unsigned>(level)) : 1u;
}

// The four texels at (x0 | x1, y0 | y1) blended by the weights xw, yw (bilerp: x first, then y).
void bilinear(const Sampler& sp, int level, int x0, int x1, int y0, int y1, float xw, float yw, float out[4]) {
    float t00[4], t10[4], t01[4], t11[4];
    fetch(sp, level, x0, y0, t00);
    fetch(sp, level, x1, y0, t10);
    fetch(sp, level, x0, y1, t01);
    fetch(sp, level, x1, y1, t11);
    bilerp(xw, yw, t00, t10, t01, t11, out);
}

// One image filter at one level (softpipe's img_filter_2d_*, its power-of-two fast paths where it takes
// them).
void img_filter(const Sampler& sp, Filter filter, int level, float s, float t, float out[4]) {
    const bool fast = sp.pot2d && sp.wrap_s == sp.wrap_t;
    if (fast && sp.wrap_s == Wrap::repeat) {
        const unsigned xs = pot_size(sp.xpot, level), ys = pot_size(sp.ypot, level);
        if (filter == Filter::nearest) {
            const float u = s * static_cast<float>(xs), v = t * static_cast<float>(ys);
            const int x0 = sp_ifloor(u) & static_cast<int>(xs - 1),
                      y0 = sp_ifloor(v) & static_cast<int>(ys - 1);
            fetch(sp, level, x0, y0, out);
        } else {
            const float u = s * static_cast<float>(xs) - 0.5f, v = t * static_cast<float>(ys) - 0.5f;
            const int uf = sp_ifloor(u), vf = sp_ifloor(v);
            const float xw = u - static_cast<float>(uf), yw = v - static_cast<float>(vf);
            const int x0 = uf & static_cast<int>(xs - 1), y0 = vf & static_cast<int>(ys - 1);
            const int x1 = (x0 + 1) & static_cast<int>(xs - 1), y1 = (y0 + 1) & static_cast<int>(ys - 1);
            bilinear(sp, level, x0, x1, y0, y1, xw, yw, out);
        }
        return;
    }
    if (fast && sp.wrap_s == Wrap::clamp && filter == Filter::nearest) {
        const unsigned xs = pot_size(sp.xpot, level), ys = pot_size(sp.ypot, level);
        const float u = s * static_cast<float>(xs), v = t * static_cast<float>(ys);
        const int x0 = std::clamp(sp_ifloor(u), 0, static_cast<int>(xs) - 1);
        const int y0 = std::clamp(sp_ifloor(v), 0, static_cast<int>(ys) - 1);
        fetch(sp, level, x0, y0, out);
        return;
    }
    const unsigned w = minify(sp.width0, level), h = minify(sp.height0, level);
    if (filter == Filter::nearest) {
        fetch(sp, level, wrap_nearest(sp.wrap_s, s, w), wrap_nearest(sp.wrap_t, t, h), out);
        return;
    }
    int x0, x1, y0, y1;
    float xw, yw;
    wrap_linear(sp.wrap_s, s, w, x0, x1, xw);
    wrap_linear(sp.wrap_t, t, h, y0, y1, yw);
    bilinear(sp, level, x0, x1, y0, y1, xw, yw, out);
}

} // namespace

void sample_quad_softpipe(const TextureObject& tex, const TextureEnv& env, const float s[4], const float t[4],
                          float rgba[4][4]) {
    const Sampler sp = make_sampler(tex, env);
    // Level of detail, one per quad: the differences right minus left and top minus bottom along the quad's
    // bottom row's left fragment (fragments 3 - 2 and 0 - 2 of the interface's layout), scaled by the base
    // level's size.
    const float dsdx = std::fabs(s[3] - s[2]), dsdy = std::fabs(s[0] - s[2]);
    const float dtdx = std::fabs(t[3] - t[2]), dtdy = std::fabs(t[0] - t[2]);
    const float bw = static_cast<float>(minify(sp.width0, sp.first_level));
    const float bh = static_cast<float>(minify(sp.height0, sp.first_level));
    const float maxx = std::max(dsdx, dsdy) * bw;
    const float maxy = std::max(dtdx, dtdy) * bh;
    const float rho = std::max(maxx, maxy);
    const float lambda = sp_fast_log2(rho) + sp.lod_bias;
    const float lod = sp_clamp(lambda, sp.min_lod, sp.max_lod);

    const bool pot_linear_repeat = sp.pot2d && sp.mip == MipFilter::linear && sp.min_img == sp.mag_img &&
                                   sp.min_img == Filter::linear && sp.wrap_s == Wrap::repeat &&
                                   sp.wrap_t == Wrap::repeat;
    for (int k = 0; k < 4; ++k) {
        float* out = rgba[k];
        switch (sp.mip) {
        case MipFilter::none:
            if (sp.min_img == sp.mag_img || lod <= 0.0f)
                img_filter(sp, sp.mag_img, sp.first_level, s[k], t[k], out);
            else
                img_filter(sp, sp.min_img, sp.first_level, s[k], t[k], out);
            break;
        case MipFilter::nearest:
            if (lod <= 0.0f) {
                img_filter(sp, sp.mag_img, sp.first_level, s[k], t[k], out);
            } else {
                const int level = std::min(sp.first_level + static_cast<int>(lod + 0.5f), sp.last_level);
                img_filter(sp, sp.min_img, level, s[k], t[k], out);
            }
            break;
        case MipFilter::linear: {
            const int level0 = sp.first_level + static_cast<int>(lod);
            if (pot_linear_repeat) {
                if (static_cast<unsigned>(level0) >= static_cast<unsigned>(sp.last_level)) {
                    img_filter(sp, Filter::linear, level0 < 0 ? sp.first_level : sp.last_level, s[k], t[k],
                               out);
                    break;
                }
            } else if (lod <= 0.0f) {
                img_filter(sp, sp.mag_img, sp.first_level, s[k], t[k], out);
                break;
            } else if (level0 >= sp.last_level) {
                img_filter(sp, sp.min_img, sp.last_level, s[k], t[k], out);
                break;
            }
            const float blend = sp_frac(lod);
            float a[4], b[4];
            img_filter(sp, sp.min_img, level0, s[k], t[k], a);
            img_filter(sp, sp.min_img, level0 + 1, s[k], t[k], b);
            for (int c = 0; c < 4; ++c)
                out[c] = sp_lerp(blend, a[c], b[c]);
            break;
        }
        }
    }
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
