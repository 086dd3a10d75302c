// Issue 19: shim:spec's texture sampling and environment, the GL 2.1 text in double precision: the level of detail
// from the exact derivatives (§3.8.8, equations 3.17-3.19), the wrap modes and nearest and linear filtering of each
// level (§3.8.8), mipmap level selection and blending (§3.8.8, "Mipmapping"), the magnification switch-over (§3.8.9)
// and the texture functions of tables 3.22 and 3.23 (§3.8.13), each result clamped to [0, 1].
#include "ffshim/texture.h"

#include <algorithm>
#include <cmath>

namespace ffshim {

namespace {

// A texel of level l at integer (i, j) after wrapping, or the border colour where the wrap leaves it outside.
void texel(const TextureObject& tex, const TextureLevel& l, long long i, long long j, double out[4]) {
    if (i < 0 || j < 0 || i >= l.width || j >= l.height) {
        for (int k = 0; k < 4; ++k) out[k] = tex.border_color[k];
        return;
    }
    const std::uint8_t* p = &l.rgba[(static_cast<std::size_t>(j) * static_cast<std::size_t>(l.width) +
                                     static_cast<std::size_t>(i)) * 4];
    for (int k = 0; k < 4; ++k) out[k] = p[k] / 255.0;
}

// The coordinate after the wrap mode's treatment of s, for a level `size` texels wide (§3.8.8).
double wrap_coordinate(GLenum wrap, double s, int size) {
    const double n = size;
    switch (wrap) {
    case GL_CLAMP: return std::clamp(s, 0.0, 1.0);
    case GL_CLAMP_TO_EDGE: return std::clamp(s, 1.0 / (2.0 * n), 1.0 - 1.0 / (2.0 * n));
    case GL_CLAMP_TO_BORDER: return std::clamp(s, -1.0 / (2.0 * n), 1.0 + 1.0 / (2.0 * n));
    case GL_MIRRORED_REPEAT: {
        const double f = std::floor(s);
        const double frac = s - f;
        return std::fmod(std::fabs(f), 2.0) == 0.0 ? frac : 1.0 - frac;
    }
    case GL_REPEAT:
    default: return s - std::floor(s);
    }
}

// An integer texel index after the wrap mode (REPEAT: modulo the size; the clamps keep it, so that GL_CLAMP's and
// GL_CLAMP_TO_BORDER's -1 and size read the border; CLAMP_TO_EDGE clamps it into the level).
long long wrap_index(GLenum wrap, long long i, int size) {
    switch (wrap) {
    case GL_REPEAT: {
        const long long m = i % size;
        return m < 0 ? m + size : m;
    }
    case GL_MIRRORED_REPEAT:
    case GL_CLAMP_TO_EDGE: return std::clamp<long long>(i, 0, size - 1);
    default: return i;
    }
}

// One level's filtered texel at (s, t) with `filter` (GL_NEAREST or GL_LINEAR).
void filter_level(const TextureObject& tex, const TextureLevel& l, GLenum filter, double s, double t, double out[4]) {
    const double u = wrap_coordinate(tex.wrap_s, s, l.width) * l.width;
    const double v = wrap_coordinate(tex.wrap_t, t, l.height) * l.height;
    if (filter == GL_NEAREST) {
        // i = floor(u), and u = size (a clamped coordinate of 1) takes the last texel.
        const long long i = std::min<long long>(static_cast<long long>(std::floor(u)), l.width - 1);
        const long long j = std::min<long long>(static_cast<long long>(std::floor(v)), l.height - 1);
        texel(tex, l, wrap_index(tex.wrap_s, i, l.width), wrap_index(tex.wrap_t, j, l.height), out);
        return;
    }
    const double fu = std::floor(u - 0.5), fv = std::floor(v - 0.5);
    const double alpha = (u - 0.5) - fu, beta = (v - 0.5) - fv;
    const auto i0 = static_cast<long long>(fu), j0 = static_cast<long long>(fv);
    double t00[4], t10[4], t01[4], t11[4];
    const long long a0 = wrap_index(tex.wrap_s, i0, l.width), a1 = wrap_index(tex.wrap_s, i0 + 1, l.width);
    const long long b0 = wrap_index(tex.wrap_t, j0, l.height), b1 = wrap_index(tex.wrap_t, j0 + 1, l.height);
    texel(tex, l, a0, b0, t00);
    texel(tex, l, a1, b0, t10);
    texel(tex, l, a0, b1, t01);
    texel(tex, l, a1, b1, t11);
    for (int k = 0; k < 4; ++k)
        out[k] = (1 - alpha) * (1 - beta) * t00[k] + alpha * (1 - beta) * t10[k] + (1 - alpha) * beta * t01[k] +
                 alpha * beta * t11[k];
}

} // namespace

void sample_spec(const TextureObject& tex, const TextureEnv& env, double s, double t, double dsdx, double dtdx,
                 double dsdy, double dtdy, double rgba[4]) {
    const TextureLevel* base = tex.level(tex.base_level);
    if (!base) {
        rgba[0] = rgba[1] = rgba[2] = 0.0, rgba[3] = 1.0;
        return;
    }
    const double w = base->width, h = base->height;
    const double rho = std::max(std::hypot(dsdx * w, dtdx * h), std::hypot(dsdy * w, dtdy * h));
    double lambda = std::log2(rho) + static_cast<double>(env.lod_bias);
    lambda = std::clamp(lambda, static_cast<double>(tex.min_lod), static_cast<double>(tex.max_lod));
    if (std::isnan(lambda)) lambda = 0.0;
    const bool mip = mipmapped(tex.min_filter);
    const double c = tex.mag_filter == GL_LINEAR &&
                             (tex.min_filter == GL_NEAREST_MIPMAP_NEAREST || tex.min_filter == GL_NEAREST_MIPMAP_LINEAR)
                         ? 0.5
                         : 0.0;
    if (lambda <= c) return filter_level(tex, *base, tex.mag_filter, s, t, rgba);
    if (!mip) return filter_level(tex, *base, tex.min_filter, s, t, rgba);
    // q: the last level the filter may read (the 1x1 level or max_level).
    const int levels = 1 + static_cast<int>(std::floor(std::log2(std::max(w, h))));
    const int q = std::min(tex.base_level + levels - 1, tex.max_level);
    const GLenum level_filter =
        tex.min_filter == GL_NEAREST_MIPMAP_NEAREST || tex.min_filter == GL_NEAREST_MIPMAP_LINEAR ? GL_NEAREST : GL_LINEAR;
    const bool level_nearest = tex.min_filter == GL_NEAREST_MIPMAP_NEAREST || tex.min_filter == GL_LINEAR_MIPMAP_NEAREST;
    if (level_nearest) {
        int d = lambda <= 0.5 ? tex.base_level : tex.base_level + static_cast<int>(std::ceil(lambda + 0.5)) - 1;
        d = std::min(d, q);
        return filter_level(tex, *tex.level(d), level_filter, s, t, rgba);
    }
    if (lambda >= q - tex.base_level) return filter_level(tex, *tex.level(q), level_filter, s, t, rgba);
    const int d1 = tex.base_level + static_cast<int>(std::floor(lambda));
    const int d2 = std::min(d1 + 1, q);
    double t1[4], t2[4];
    filter_level(tex, *tex.level(d1), level_filter, s, t, t1);
    filter_level(tex, *tex.level(d2), level_filter, s, t, t2);
    const double f = lambda - std::floor(lambda);
    for (int k = 0; k < 4; ++k) rgba[k] = (1 - f) * t1[k] + f * t2[k];
}

void tex_env_spec(const TextureEnv& env, GLenum base, const double color[4], const double texel[4], double out[4]) {
    const double cf[3] = {color[0], color[1], color[2]}, af = color[3];
    const double ct[3] = {texel[0], texel[1], texel[2]}, at = texel[3];
    double cv[3] = {cf[0], cf[1], cf[2]}, av = af;
    const bool has_color = base != GL_ALPHA;
    const bool has_alpha = base == GL_ALPHA || base == GL_LUMINANCE_ALPHA || base == GL_RGBA || base == GL_INTENSITY;
    switch (env.mode) {
    case GL_REPLACE:
        if (has_color) std::copy(ct, ct + 3, cv);
        if (has_alpha) av = at;
        break;
    case GL_DECAL: // defined for RGB and RGBA only; the others keep the fragment's colour
        if (base == GL_RGB) std::copy(ct, ct + 3, cv);
        if (base == GL_RGBA)
            for (int k = 0; k < 3; ++k) cv[k] = cf[k] * (1 - at) + ct[k] * at;
        break;
    case GL_BLEND:
        if (has_color)
            for (int k = 0; k < 3; ++k) cv[k] = cf[k] * (1 - ct[k]) + env.color[k] * ct[k];
        if (base == GL_INTENSITY) av = af * (1 - at) + env.color[3] * at;
        else if (has_alpha) av = af * at;
        break;
    case GL_ADD:
        if (has_color)
            for (int k = 0; k < 3; ++k) cv[k] = cf[k] + ct[k];
        if (base == GL_INTENSITY) av = af + at;
        else if (has_alpha) av = af * at;
        break;
    case GL_MODULATE:
    default:
        if (has_color)
            for (int k = 0; k < 3; ++k) cv[k] = cf[k] * ct[k];
        if (has_alpha) av = af * at;
        break;
    }
    for (int k = 0; k < 3; ++k) out[k] = std::clamp(cv[k], 0.0, 1.0);
    out[3] = std::clamp(av, 0.0, 1.0);
}

} // namespace ffshim
