// Issue 19: llvmpipe's texture sampling and texture environment (ffshim/texture.h), as Mesa 22.3's gallivm
// builds them for the fixed-function fragment program (docs/mesa-facts.md, "Texturing: llvmpipe's sampler and
// environment"). Two samplers: the 8-bit fixed-point one (REPEAT and CLAMP_TO_EDGE on both axes) and the float
// one (any axis GL_CLAMP, with the border colour). The level of detail is one per 2x2 quad, from the quad's
// first fragment's differences.
#include "ffshim/texture.h"

#include "ffshim/cpu_caps.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "ffshim/target_avx2.h"

namespace ffshim {
namespace {

constexpr float kInv255 = static_cast<float>(1.0 / 255.0); // gallivm's unorm8 to float: x times this

[[gnu::always_inline]] inline float floorf_(float x) { return std::floor(x); }

// cvtps2dq under the default rounding mode: nearest, ties to even.
[[gnu::always_inline]] inline std::int32_t round_even(float x) { return static_cast<std::int32_t>(std::nearbyint(x)); }

// lp_build_fract: x - floor(x), which may be 1 for a tiny negative x.
float fract(float x) { return x - floorf_(x); }
// lp_build_fract_safe: the same, kept below 1.
float fract_safe(float x) { return std::min(fract(x), std::nextafter(1.0f, 0.0f)); }

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }
// The biased exponent less 127, less `bias` (lp_build_extract_exponent with bias -bias).
std::int32_t exponent(float x, std::int32_t bias) {
    return static_cast<std::int32_t>((bits(x) >> 23) & 0xffu) - 127 + bias;
}
// lp_build_fast_log2: (exponent - 1) + mantissa in [1, 2): a piecewise linear log2, exact at powers of two.
float fast_log2(float x) {
    const float mant = std::bit_cast<float>((bits(x) & 0x007fffffu) | 0x3f800000u);
    return static_cast<float>(exponent(x, -1)) + mant;
}

float lerp_f(bool fma, float w, float a, float b) {
    const float d = b - a;
    return fma ? std::fma(w, d, a) : a + w * d;
}
// The 8-bit lerp on 16-bit lanes (pmulhrsw): a + ((w * (b - a) + 128) >> 8), w in [0, 255].
int lerp8(int w, int a, int b) { return (a + ((w * (b - a) + 128) >> 8)) & 0xff; }

struct Sampler {
    const TextureObject& tex;
    bool aos;        // both wraps REPEAT or CLAMP_TO_EDGE: the 8-bit sampler
    bool fma;
    float border[4]; // GL's border colour as the base format sees it
};

int texel(const TextureLevel& l, int x, int y, int c) {
    return l.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width) + static_cast<std::size_t>(x)) * 4 +
                  static_cast<std::size_t>(c)];
}

bool pot(int n) { return (n & (n - 1)) == 0; }

// ---- the 8-bit sampler (lp_bld_sample_aos.c) ----

int wrap_nearest_aos(float coord, int n, GLenum wrap) {
    const float u = coord * static_cast<float>(n);
    int i = static_cast<int>(floorf_(u));
    if (wrap == GL_REPEAT) {
        if (pot(n)) return i & (n - 1);
        return static_cast<int>(fract_safe(coord) * static_cast<float>(n));
    }
    return std::clamp(i, 0, n - 1);
}

// Returns x0, x1 and the 8-bit weight.
void wrap_linear_aos(float coord, int n, GLenum wrap, int& x0, int& x1, int& w) {
    int i = round_even(coord * static_cast<float>(n << 8)) - 128;
    w = i & 255;
    x0 = i >> 8;
    if (wrap == GL_REPEAT) {
        if (pot(n)) {
            x0 &= n - 1;
        } else {
            const float u = fract(coord) * static_cast<float>(n) * 256.0f;
            i = round_even(u) - 128;
            w = i & 255;
            x0 = i >> 8;
            if (x0 < 0) x0 = n - 1;
            x0 = std::min(x0, n - 1);
        }
        x1 = x0 != n - 1 ? x0 + 1 : 0;
    } else { // GL_CLAMP_TO_EDGE
        const bool inside = x0 >= 0 && x0 < n - 1;
        x0 = std::clamp(x0, 0, n - 1);
        x1 = inside ? x0 + 1 : x0;
    }
}

void sample_level_aos(const Sampler& sp, const TextureLevel& l, GLenum filter, float s, float t, int out[4]) {
    if (filter == GL_NEAREST) {
        const int x = wrap_nearest_aos(s, l.width, sp.tex.wrap_s), y = wrap_nearest_aos(t, l.height, sp.tex.wrap_t);
        for (int c = 0; c < 4; ++c) out[c] = texel(l, x, y, c);
        return;
    }
    int x0, x1, wx, y0, y1, wy;
    wrap_linear_aos(s, l.width, sp.tex.wrap_s, x0, x1, wx);
    wrap_linear_aos(t, l.height, sp.tex.wrap_t, y0, y1, wy);
    for (int c = 0; c < 4; ++c) {
        const int r0 = lerp8(wx, texel(l, x0, y0, c), texel(l, x1, y0, c));
        const int r1 = lerp8(wx, texel(l, x0, y1, c), texel(l, x1, y1, c));
        out[c] = lerp8(wy, r0, r1);
    }
}

// ---- the float sampler (lp_bld_sample_soa.c) ----

// -1 or n: outside (GL_CLAMP's border).
int wrap_nearest_soa(float coord, int n, GLenum wrap) {
    if (wrap == GL_REPEAT) {
        if (pot(n)) return static_cast<int>(floorf_(coord * static_cast<float>(n))) & (n - 1);
        return static_cast<int>(fract_safe(coord) * static_cast<float>(n));
    }
    return std::clamp(static_cast<int>(coord * static_cast<float>(n)), 0, n - 1); // itrunc, then clamp
}

void wrap_linear_soa(float coord, int n, GLenum wrap, int& x0, int& x1, float& w) {
    const float nf = static_cast<float>(n);
    float u;
    switch (wrap) {
    case GL_REPEAT:
        if (pot(n)) {
            u = coord * nf - 0.5f;
            const float fl = floorf_(u);
            w = u - fl;
            x0 = static_cast<int>(fl) & (n - 1);
            x1 = (static_cast<int>(fl) + 1) & (n - 1);
        } else {
            u = fract(coord) * nf - 0.5f;
            const float fl = floorf_(u);
            w = u - fl;
            x0 = u < 0.0f ? n - 1 : static_cast<int>(fl);
            x1 = x0 != n - 1 ? x0 + 1 : 0;
        }
        return;
    case GL_CLAMP: {
        u = std::min(std::max(coord * nf, 0.0f), nf) - 0.5f;
        const float fl = floorf_(u);
        w = u - fl;
        x0 = static_cast<int>(fl);
        x1 = x0 + 1;
        return;
    }
    default: { // GL_CLAMP_TO_EDGE
        u = std::max(std::min(coord * nf, nf) - 0.5f, 0.0f);
        const float fl = floorf_(u);
        w = u - fl;
        x0 = static_cast<int>(fl);
        x1 = std::min(x0 + 1, n - 1);
        return;
    }
    }
}

void fetch_soa(const Sampler& sp, const TextureLevel& l, int x, int y, float out[4]) {
    if (x < 0 || x >= l.width || y < 0 || y >= l.height) {
        for (int c = 0; c < 4; ++c) out[c] = sp.border[c];
        return;
    }
    for (int c = 0; c < 4; ++c) out[c] = static_cast<float>(texel(l, x, y, c)) * kInv255;
    // Channels the format does not store come from the swizzle: exactly 0 or 1.
    switch (sp.tex.base_format) {
    case GL_ALPHA: out[0] = out[1] = out[2] = 0.0f; break;
    case GL_LUMINANCE:
    case GL_RGB: out[3] = 1.0f; break;
    default: break;
    }
}

// nearest_weights: a fragment of a vector that also holds linear ones (llvmpipe's combined path): the linear
// filter's addressing, each weight made 1 where it is above 0.5 and 0 elsewhere.
void sample_level_soa(const Sampler& sp, const TextureLevel& l, GLenum filter, float s, float t, float out[4],
                      bool nearest_weights = false) {
    if (filter == GL_NEAREST) {
        fetch_soa(sp, l, wrap_nearest_soa(s, l.width, sp.tex.wrap_s), wrap_nearest_soa(t, l.height, sp.tex.wrap_t),
                  out);
        return;
    }
    int x0, x1, y0, y1;
    float wx, wy;
    wrap_linear_soa(s, l.width, sp.tex.wrap_s, x0, x1, wx);
    wrap_linear_soa(t, l.height, sp.tex.wrap_t, y0, y1, wy);
    if (nearest_weights) {
        wx = wx > 0.5f ? 1.0f : 0.0f;
        wy = wy > 0.5f ? 1.0f : 0.0f;
    }
    float c00[4], c01[4], c10[4], c11[4];
    fetch_soa(sp, l, x0, y0, c00);
    fetch_soa(sp, l, x1, y0, c01);
    fetch_soa(sp, l, x0, y1, c10);
    fetch_soa(sp, l, x1, y1, c11);
    for (int c = 0; c < 4; ++c) {
        const float r0 = lerp_f(sp.fma, wx, c00[c], c01[c]);
        const float r1 = lerp_f(sp.fma, wx, c10[c], c11[c]);
        out[c] = lerp_f(sp.fma, wy, r0, r1);
    }
}

// The last level the view reaches: base + log2 of the base level's larger side, no further than max_level.
int last_level(const TextureObject& tex) {
    const TextureLevel* b = tex.level(tex.base_level);
    int n = std::max(b->width, b->height), k = 0;
    while (n > 1) {
        n >>= 1;
        ++k;
    }
    return std::max(tex.base_level, std::min(tex.base_level + k, tex.max_level));
}

// Whether every level from base to the last one is there, each half the one before (GL 2.1 §3.8.10).
bool complete(const TextureObject& tex) {
    const TextureLevel* b = tex.level(tex.base_level);
    if (!b || tex.base_level > tex.max_level) return false;
    if (!mipmapped(tex.min_filter)) return true;
    int w = b->width, h = b->height;
    for (int l = tex.base_level + 1; l <= last_level(tex); ++l) {
        w = std::max(1, w / 2);
        h = std::max(1, h / 2);
        const TextureLevel* li = tex.level(l);
        if (!li || li->width != w || li->height != h) return false;
    }
    return true;
}

// One quad's level of detail as the sampler resolves it: which levels, the blend weight, and the filter.
struct QuadPlan {
    bool minify = false, blend = false;
    GLenum filter = GL_NEAREST;
    GLenum min_img = GL_NEAREST, mag = GL_NEAREST;
    int level0 = 0, level1 = 0;
    float fpart = 0.0f;
    // The quad's fragments are in llvmpipe's linear mask: the filter its lanes need is the linear one.
    bool linear() const { return filter == GL_LINEAR; }
};

enum Mip { none = 0, nearest = 1, linear = 2 };

Sampler make_sampler(const SamplerLlvmpipe& p) {
    Sampler sp{*p.tex, p.aos, p.fma, {}};
    std::memcpy(sp.border, p.border, sizeof sp.border);
    return sp;
}

// The quad's plan from the prepared state and its coordinates (only the level of detail is per quad).
// Inlined: in the lanes' code (compiled for AVX2) its floor and rounding are single instructions.
[[gnu::always_inline]] inline QuadPlan plan_quad(const SamplerLlvmpipe& p, const float s[4], const float t[4]) {
    const int mip = p.mip;
    const float bias = p.bias, min_lod = p.min_lod, max_lod = p.max_lod;
    const int first = p.first, last = p.last;
    const bool apply_min = p.apply_min, apply_max = p.apply_max;

    // The level of detail, one for the quad.
    bool positive = false;
    int ipart = 0;
    float fpart = 0.0f;
    if (p.need_lod) {
        const float w = p.base_w, h = p.base_h;
        float lod;
        bool done = false;
        if (p.lod_equal) {
            lod = min_lod;
        } else {
            const float dsdx = (s[1] - s[0]) * w, dsdy = (s[2] - s[0]) * w;
            const float dtdx = (t[1] - t[0]) * h, dtdy = (t[2] - t[0]) * h;
            const float rho2 = std::max(dsdx * dsdx + dtdx * dtdx, dsdy * dsdy + dtdy * dtdy);
            if (bias == 0.0f && !apply_min && !apply_max && mip != linear) {
                ipart = exponent(rho2, 1) >> 1; // round(log2(sqrt(rho2))) from the exponent alone
                positive = rho2 > 1.0f;
                done = true;
            }
            lod = fast_log2(rho2) * 0.5f;
            lod = lod + bias;
            if (apply_max) lod = std::min(lod, max_lod);
            if (apply_min) lod = std::max(lod, min_lod);
        }
        if (!done) {
            positive = lod > 0.0f;
            if (mip == linear) {
                const float fl = floorf_(lod);
                ipart = static_cast<int>(fl);
                fpart = lod - fl;
            } else {
                ipart = round_even(lod);
            }
        }
    }
    int level0 = first, level1 = first;
    if (mip == nearest) {
        level0 = std::clamp(ipart + first, first, last);
    } else if (mip == linear) {
        level0 = ipart + first;
        level1 = level0 + 1;
        if (level0 < first) {
            level0 = level1 = first;
            fpart = 0.0f;
        }
        if (level0 >= last) {
            level0 = level1 = last;
            fpart = 0.0f;
        }
    }
    QuadPlan plan;
    plan.minify = p.need_lod && (p.min_img == p.mag ? true : positive);
    plan.filter = plan.minify ? p.min_img : p.mag;
    plan.blend = plan.minify && mip == linear;
    plan.min_img = p.min_img, plan.mag = p.mag;
    plan.level0 = level0, plan.level1 = level1, plan.fpart = fpart;
    return plan;
}

// The quad's four texels by its plan; `combined`: its vector also holds quads of the other filter and some need the
// linear one, so the float sampler runs the linear filter for all, with 0/1 weights in the nearest ones.
void sample_planned(const Sampler& sp, const QuadPlan& plan, bool combined, const float s[4], const float t[4],
                    float rgba[4][4]) {
    const TextureObject& tex = sp.tex;
    const bool blend = plan.blend;
    const float fpart = plan.fpart;
    const bool nearest_weights = combined && !plan.linear();
    const GLenum filter = combined ? GL_LINEAR : plan.filter;
    const TextureLevel& l0 = *tex.level(plan.level0);
    const TextureLevel& l1 = *tex.level(plan.level1);
    for (int k = 0; k < 4; ++k) {
        if (sp.aos) {
            int c0[4];
            sample_level_aos(sp, l0, filter, s[k], t[k], c0);
            const int wl = static_cast<int>(fpart * 256.0f);
            if (blend && wl > 0) {
                int c1[4];
                sample_level_aos(sp, l1, filter, s[k], t[k], c1);
                for (int c = 0; c < 4; ++c) c0[c] = lerp8(wl, c0[c], c1[c]);
            }
            for (int c = 0; c < 4; ++c) rgba[k][c] = static_cast<float>(c0[c]) * kInv255;
        } else {
            float c0[4];
            sample_level_soa(sp, l0, filter, s[k], t[k], c0, nearest_weights);
            if (blend && fpart > 0.0f) {
                float c1[4];
                sample_level_soa(sp, l1, filter, s[k], t[k], c1, nearest_weights);
                for (int c = 0; c < 4; ++c) c0[c] = lerp_f(sp.fma, fpart, c0[c], c1[c]);
            }
            std::memcpy(rgba[k], c0, sizeof c0);
        }
    }
}

// lp_bld_sample_soa.c: where the minification and magnification filters differ, a vector whose quads disagree takes
// the combined path if any of its quads needs the linear filter (the 8-bit sampler decides per quad).
bool combined_pair(const SamplerLlvmpipe& p, const QuadPlan& a, const QuadPlan& b) {
    return !p.aos && a.min_img != a.mag && a.linear() != b.linear();
}

void incomplete_texels(int n, float (*rgba)[4]) { // Mesa samples an incomplete texture as opaque black
    for (int k = 0; k < n; ++k) {
        rgba[k][0] = rgba[k][1] = rgba[k][2] = 0.0f;
        rgba[k][3] = 1.0f;
    }
}

} // namespace
} // namespace ffshim

// ---- the same samplers in SIMD lanes (AVX2 and FMA: gathers; the fused multiply-adds only where the driver fuses),
// eight fragments at a time: a quad pair, or one quad in lanes 0-3 (and again in 4-7) ----
// Each lane does the scalar code's operations in its order: std::min(a, b) is minps(b, a) and std::max(a, b) is
// maxps(b, a) (NaN and signed zeros as the scalar comparisons give them), floor is roundps toward -inf, a float to
// int conversion truncates (cvttps2dq, as static_cast compiles on x86) and round_even is cvtps2dq under the default
// rounding mode; texels are gathered as the 32-bit RGBA8 words the level stores. The lanes of one call share a plan's
// levels and filter; the weight between two levels is per lane.
FFSHIM_BEGIN_AVX2_FMA
#include "rs_tex_env_avx2.h"

namespace ffshim {
namespace {

constexpr float kBelowOne = 0x1.fffffep-1f; // std::nextafter(1.0f, 0.0f): fract_safe's bound

inline __m256i set1i(int v) { return _mm256_set1_epi32(v); }
inline __m256 fract8(__m256 x) { return _mm256_sub_ps(x, _mm256_floor_ps(x)); }
inline __m256 fract_safe8(__m256 x) { return _mm256_min_ps(_mm256_set1_ps(kBelowOne), fract8(x)); }
inline __m256i clamp8(__m256i i, int n) {
    return _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), set1i(n - 1));
}
// x0 != n - 1 ? x0 + 1 : 0
inline __m256i next_repeat8(__m256i x0, int n) {
    return _mm256_andnot_si256(_mm256_cmpeq_epi32(x0, set1i(n - 1)), _mm256_add_epi32(x0, set1i(1)));
}
// The index of texel (x, y) of the level in each lane.
inline __m256i index8(const TextureLevel& l, __m256i x, __m256i y) {
    return _mm256_add_epi32(_mm256_mullo_epi32(y, set1i(l.width)), x);
}
// The texels at N index vectors of eight lanes each (texel words of the level): where every lane of each vector
// reads one texel (a magnified texture's quad pairs mostly do), those N words loaded once, else gathered.
template <int N>
[[gnu::always_inline]] inline void fetch8(const TextureLevel& l, const __m256i (&idx)[N], __m256i (&g)[N]) {
    const int* const base = reinterpret_cast<const int*>(l.rgba.data());
    __m256i same = _mm256_set1_epi32(-1);
    for (int k = 0; k < N; ++k)
        same = _mm256_and_si256(same, _mm256_cmpeq_epi32(idx[k], _mm256_broadcastd_epi32(_mm256_castsi256_si128(idx[k]))));
    if (_mm256_movemask_ps(_mm256_castsi256_ps(same)) == 0xff) {
        for (int k = 0; k < N; ++k) g[k] = _mm256_set1_epi32(base[_mm256_cvtsi256_si32(idx[k])]);
        return;
    }
    for (int k = 0; k < N; ++k) g[k] = _mm256_i32gather_epi32(base, idx[k], 4);
}

// The 8-bit sampler's texels, two channels to a 32-bit lane, one in each 16-bit half: rb (red low, blue high), ga.
struct Texels16 {
    __m256i rb, ga;
};
inline Texels16 split16(__m256i g) {
    const __m256i m = set1i(0x00ff00ff);
    return {_mm256_and_si256(g, m), _mm256_and_si256(_mm256_srli_epi32(g, 8), m)};
}
// A lane's weight w in [0, 255] in both 16-bit halves, and 256 - w likewise.
struct Weight16 {
    __m256i w, iw;
};
inline Weight16 weight16(__m256i w) {
    const __m256i both = _mm256_or_si256(w, _mm256_slli_epi32(w, 16));
    return {both, _mm256_sub_epi16(_mm256_set1_epi16(256), both)};
}
// lerp8 in each 16-bit half: a + ((w (b - a) + 128) >> 8), the shift arithmetic, is ((256 - w) a + w b + 128) >> 8,
// whose sum is at most 256 * 255 + 128 (a, b, w in [0, 255]): exact in 16 unsigned bits, and the result already in
// [0, 255] (lerp8's mask changes nothing).
inline __m256i lerp16(const Weight16& w, __m256i a, __m256i b) {
    const __m256i sum = _mm256_add_epi16(_mm256_add_epi16(_mm256_mullo_epi16(w.iw, a), _mm256_mullo_epi16(w.w, b)),
                                         _mm256_set1_epi16(128));
    return _mm256_srli_epi16(sum, 8);
}
inline Texels16 lerp16(const Weight16& w, const Texels16& a, const Texels16& b) {
    return {lerp16(w, a.rb, b.rb), lerp16(w, a.ga, b.ga)};
}

// wrap_nearest_aos; REPEAT of a size not a power of two clamped as well, which changes no index of a finite
// coordinate (fract_safe is below 1) and keeps a NaN or infinite one's gather inside the level.
inline __m256i wrap_nearest_aos8(__m256 coord, int n, GLenum wrap) {
    const __m256 nf = _mm256_set1_ps(static_cast<float>(n));
    if (wrap == GL_REPEAT && !pot(n)) return clamp8(_mm256_cvttps_epi32(_mm256_mul_ps(fract_safe8(coord), nf)), n);
    const __m256i i = _mm256_cvttps_epi32(_mm256_floor_ps(_mm256_mul_ps(coord, nf)));
    return wrap == GL_REPEAT ? _mm256_and_si256(i, set1i(n - 1)) : clamp8(i, n);
}

inline void wrap_linear_aos8(__m256 coord, int n, GLenum wrap, __m256i& x0, __m256i& x1, __m256i& w) {
    const __m256i k128 = set1i(128), k255 = set1i(255), last = set1i(n - 1);
    __m256i i = _mm256_sub_epi32(_mm256_cvtps_epi32(_mm256_mul_ps(coord, _mm256_set1_ps(static_cast<float>(n << 8)))), k128);
    w = _mm256_and_si256(i, k255);
    x0 = _mm256_srai_epi32(i, 8);
    if (wrap == GL_REPEAT) {
        if (pot(n)) {
            x0 = _mm256_and_si256(x0, last);
        } else {
            const __m256 u =
                _mm256_mul_ps(_mm256_mul_ps(fract8(coord), _mm256_set1_ps(static_cast<float>(n))), _mm256_set1_ps(256.0f));
            i = _mm256_sub_epi32(_mm256_cvtps_epi32(u), k128);
            w = _mm256_and_si256(i, k255);
            x0 = _mm256_srai_epi32(i, 8);
            x0 = _mm256_blendv_epi8(x0, last, _mm256_cmpgt_epi32(_mm256_setzero_si256(), x0));
            x0 = _mm256_min_epi32(x0, last);
        }
        x1 = next_repeat8(x0, n);
    } else { // GL_CLAMP_TO_EDGE
        const __m256i inside = _mm256_and_si256(_mm256_cmpgt_epi32(x0, set1i(-1)), _mm256_cmpgt_epi32(last, x0));
        x0 = clamp8(x0, n);
        x1 = _mm256_sub_epi32(x0, inside);
    }
}

[[gnu::always_inline]] inline Texels16 sample_level_aos8(const TextureObject& tex, const TextureLevel& l, GLenum filter, __m256 s, __m256 t) {
    if (filter == GL_NEAREST) {
        const __m256i idx[1] = {index8(l, wrap_nearest_aos8(s, l.width, tex.wrap_s), wrap_nearest_aos8(t, l.height, tex.wrap_t))};
        __m256i g[1];
        fetch8(l, idx, g);
        return split16(g[0]);
    }
    __m256i x0, x1, wx, y0, y1, wy;
    wrap_linear_aos8(s, l.width, tex.wrap_s, x0, x1, wx);
    wrap_linear_aos8(t, l.height, tex.wrap_t, y0, y1, wy);
    const __m256i row0 = _mm256_mullo_epi32(y0, set1i(l.width)), row1 = _mm256_mullo_epi32(y1, set1i(l.width));
    const __m256i idx[4] = {_mm256_add_epi32(row0, x0), _mm256_add_epi32(row0, x1), _mm256_add_epi32(row1, x0),
                            _mm256_add_epi32(row1, x1)};
    __m256i g[4];
    fetch8(l, idx, g);
    const Weight16 wxs = weight16(wx), wys = weight16(wy);
    const Texels16 r0 = lerp16(wxs, split16(g[0]), split16(g[1]));
    const Texels16 r1 = lerp16(wxs, split16(g[2]), split16(g[3]));
    return lerp16(wys, r0, r1);
}

// The float sampler: four channel planes of eight fragments.
struct Planes8 {
    __m256 c[4];
};

inline __m256i wrap_nearest_soa8(__m256 coord, int n, GLenum wrap) {
    const __m256 nf = _mm256_set1_ps(static_cast<float>(n));
    if (wrap == GL_REPEAT) {
        if (pot(n)) return _mm256_and_si256(_mm256_cvttps_epi32(_mm256_floor_ps(_mm256_mul_ps(coord, nf))), set1i(n - 1));
        return _mm256_cvttps_epi32(_mm256_mul_ps(fract_safe8(coord), nf));
    }
    return clamp8(_mm256_cvttps_epi32(_mm256_mul_ps(coord, nf)), n);
}

inline void wrap_linear_soa8(__m256 coord, int n, GLenum wrap, __m256i& x0, __m256i& x1, __m256& w) {
    const __m256 nf = _mm256_set1_ps(static_cast<float>(n)), half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps();
    __m256 u, fl;
    switch (wrap) {
    case GL_REPEAT:
        if (pot(n)) {
            u = _mm256_sub_ps(_mm256_mul_ps(coord, nf), half);
            fl = _mm256_floor_ps(u);
            w = _mm256_sub_ps(u, fl);
            const __m256i i = _mm256_cvttps_epi32(fl);
            x0 = _mm256_and_si256(i, set1i(n - 1));
            x1 = _mm256_and_si256(_mm256_add_epi32(i, set1i(1)), set1i(n - 1));
        } else {
            u = _mm256_sub_ps(_mm256_mul_ps(fract8(coord), nf), half);
            fl = _mm256_floor_ps(u);
            w = _mm256_sub_ps(u, fl);
            x0 = _mm256_blendv_epi8(_mm256_cvttps_epi32(fl), set1i(n - 1),
                                    _mm256_castps_si256(_mm256_cmp_ps(u, zero, _CMP_LT_OS)));
            x1 = next_repeat8(x0, n);
        }
        return;
    case GL_CLAMP:
        u = _mm256_sub_ps(_mm256_min_ps(nf, _mm256_max_ps(zero, _mm256_mul_ps(coord, nf))), half);
        fl = _mm256_floor_ps(u);
        w = _mm256_sub_ps(u, fl);
        x0 = _mm256_cvttps_epi32(fl);
        x1 = _mm256_add_epi32(x0, set1i(1));
        return;
    default: // GL_CLAMP_TO_EDGE
        u = _mm256_max_ps(zero, _mm256_sub_ps(_mm256_min_ps(nf, _mm256_mul_ps(coord, nf)), half));
        fl = _mm256_floor_ps(u);
        w = _mm256_sub_ps(u, fl);
        x0 = _mm256_cvttps_epi32(fl);
        x1 = _mm256_min_epi32(_mm256_add_epi32(x0, set1i(1)), set1i(n - 1));
        return;
    }
}

// fetch_soa's lanes: the lanes inside the level, and the index of each lane's texel (outside lanes read texel 0).
[[gnu::always_inline]] inline __m256i inside_soa8(const TextureLevel& l, __m256i x, __m256i y) {
    return _mm256_and_si256(_mm256_and_si256(_mm256_cmpgt_epi32(x, set1i(-1)), _mm256_cmpgt_epi32(set1i(l.width), x)),
                            _mm256_and_si256(_mm256_cmpgt_epi32(y, set1i(-1)), _mm256_cmpgt_epi32(set1i(l.height), y)));
}
// The texel words g of those lanes as fetch_soa's channels: the outside lanes take the border colour (every lane
// inside: nothing to take).
[[gnu::always_inline]] inline Planes8 texels_soa8(const SamplerLlvmpipe& sp, __m256i g, __m256i inside) {
    const __m256 k = _mm256_set1_ps(kInv255);
    Planes8 p;
    for (int c = 0; c < 4; ++c)
        p.c[c] = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(g, 8 * c), set1i(255))), k);
    switch (sp.tex->base_format) {
    case GL_ALPHA: p.c[0] = p.c[1] = p.c[2] = _mm256_setzero_ps(); break;
    case GL_LUMINANCE:
    case GL_RGB: p.c[3] = _mm256_set1_ps(1.0f); break;
    default: break;
    }
    const __m256 in = _mm256_castsi256_ps(inside);
    if (_mm256_movemask_ps(in) != 0xff)
        for (int c = 0; c < 4; ++c) p.c[c] = _mm256_blendv_ps(_mm256_set1_ps(sp.border[c]), p.c[c], in);
    return p;
}
// The texels of N lanes' coordinates (x[k], y[k]) as fetch_soa gives them.
template <int N>
[[gnu::always_inline]] inline void fetch_soa8(const SamplerLlvmpipe& sp, const TextureLevel& l, const __m256i (&x)[N],
                                              const __m256i (&y)[N], Planes8 (&out)[N]) {
    __m256i inside[N], idx[N], g[N];
    for (int k = 0; k < N; ++k) {
        inside[k] = inside_soa8(l, x[k], y[k]);
        idx[k] = index8(l, _mm256_and_si256(x[k], inside[k]), _mm256_and_si256(y[k], inside[k]));
    }
    fetch8(l, idx, g);
    for (int k = 0; k < N; ++k) out[k] = texels_soa8(sp, g[k], inside[k]);
}

inline __m256 lerp_f8(bool fma, __m256 w, __m256 a, __m256 b) {
    const __m256 d = _mm256_sub_ps(b, a);
    return fma ? _mm256_fmadd_ps(w, d, a) : _mm256_add_ps(a, _mm256_mul_ps(w, d));
}

[[gnu::always_inline]] inline Planes8 sample_level_soa8(const SamplerLlvmpipe& sp, const TextureLevel& l, GLenum filter, __m256 s, __m256 t,
                                 bool nearest_weights) {
    const TextureObject& tex = *sp.tex;
    if (filter == GL_NEAREST) {
        const __m256i x[1] = {wrap_nearest_soa8(s, l.width, tex.wrap_s)}, y[1] = {wrap_nearest_soa8(t, l.height, tex.wrap_t)};
        Planes8 c[1];
        fetch_soa8(sp, l, x, y, c);
        return c[0];
    }
    __m256i x0, x1, y0, y1;
    __m256 wx, wy;
    wrap_linear_soa8(s, l.width, tex.wrap_s, x0, x1, wx);
    wrap_linear_soa8(t, l.height, tex.wrap_t, y0, y1, wy);
    if (nearest_weights) {
        const __m256 half = _mm256_set1_ps(0.5f), one = _mm256_set1_ps(1.0f);
        wx = _mm256_and_ps(_mm256_cmp_ps(wx, half, _CMP_GT_OS), one);
        wy = _mm256_and_ps(_mm256_cmp_ps(wy, half, _CMP_GT_OS), one);
    }
    const __m256i xs[4] = {x0, x1, x0, x1}, ys[4] = {y0, y0, y1, y1};
    Planes8 corner[4]; // (x0, y0), (x1, y0), (x0, y1), (x1, y1)
    fetch_soa8(sp, l, xs, ys, corner);
    Planes8 out;
    for (int c = 0; c < 4; ++c) {
        const __m256 r0 = lerp_f8(sp.fma, wx, corner[0].c[c], corner[1].c[c]);
        const __m256 r1 = lerp_f8(sp.fma, wx, corner[2].c[c], corner[3].c[c]);
        out.c[c] = lerp_f8(sp.fma, wy, r0, r1);
    }
    return out;
}

// sample_planned in lanes: the texels of eight fragments by one plan's levels and filter, fpart each lane's weight
// between the plan's two levels (read where the plan blends): a lane whose weight leaves the second level out in the
// scalar path (the 8-bit sampler's int(fpart * 256) not above 0, the float one's fpart not above 0) keeps the first
// level's texel (the 8-bit lerp with weight 0 is its first texel exactly; the float one is a select).
[[gnu::always_inline]] inline Planes8 sample_lanes(const SamplerLlvmpipe& sp, const QuadPlan& plan, bool combined, __m256 s, __m256 t, __m256 fpart) {
    const TextureObject& tex = *sp.tex;
    const GLenum filter = combined ? GL_LINEAR : plan.filter;
    const TextureLevel& l0 = *tex.level(plan.level0);
    Planes8 out;
    if (sp.aos) {
        Texels16 c0 = sample_level_aos8(tex, l0, filter, s, t);
        if (plan.blend) {
            const __m256i wl = _mm256_max_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(fpart, _mm256_set1_ps(256.0f))),
                                                _mm256_setzero_si256());
            if (!_mm256_testz_si256(wl, wl))
                c0 = lerp16(weight16(wl), c0, sample_level_aos8(tex, *tex.level(plan.level1), filter, s, t));
        }
        const __m256i low = set1i(0xffff);
        const __m256i ch[4] = {_mm256_and_si256(c0.rb, low), _mm256_and_si256(c0.ga, low), _mm256_srli_epi32(c0.rb, 16),
                               _mm256_srli_epi32(c0.ga, 16)};
        const __m256 k = _mm256_set1_ps(kInv255);
        for (int c = 0; c < 4; ++c) out.c[c] = _mm256_mul_ps(_mm256_cvtepi32_ps(ch[c]), k);
        return out;
    }
    const bool nearest_weights = combined && !plan.linear();
    out = sample_level_soa8(sp, l0, filter, s, t, nearest_weights);
    if (plan.blend) {
        const __m256 on = _mm256_cmp_ps(fpart, _mm256_setzero_ps(), _CMP_GT_OQ);
        if (_mm256_movemask_ps(on)) {
            const Planes8 c1 = sample_level_soa8(sp, *tex.level(plan.level1), filter, s, t, nearest_weights);
            for (int c = 0; c < 4; ++c)
                out.c[c] = _mm256_blendv_ps(out.c[c], lerp_f8(sp.fma, fpart, out.c[c], c1.c[c]), on);
        }
    }
    return out;
}

// A quad pair's texels in lanes, the first quad's plan in the lanes not in Second (a _mm256_blend_ps mask) and the
// second's in those: one pass where the plans share their levels and filter (the weights per lane), else one per plan.
template <int Second>
[[gnu::always_inline]] inline Planes8 pair_lanes(const SamplerLlvmpipe& sp, const QuadPlan& a, const QuadPlan& b, bool combined, __m256 s, __m256 t) {
    const __m256 fpart = _mm256_blend_ps(_mm256_set1_ps(a.fpart), _mm256_set1_ps(b.fpart), Second);
    const bool same = a.level0 == b.level0 && a.filter == b.filter && a.blend == b.blend && (!a.blend || a.level1 == b.level1);
    const Planes8 x = sample_lanes(sp, a, combined, s, t, fpart);
    if (same) return x;
    const Planes8 y = sample_lanes(sp, b, combined, s, t, fpart);
    Planes8 out;
    for (int c = 0; c < 4; ++c) out.c[c] = _mm256_blend_ps(x.c[c], y.c[c], Second);
    return out;
}

// The texels of lanes 0-3 (Half 0) or 4-7 (Half 1) as four fragments' RGBA.
template <int Half>
inline void store_fragments(const Planes8& p, float (*rgba)[4]) {
    __m128 c[4];
    for (int k = 0; k < 4; ++k) c[k] = Half ? _mm256_extractf128_ps(p.c[k], 1) : _mm256_castps256_ps128(p.c[k]);
    _MM_TRANSPOSE4_PS(c[0], c[1], c[2], c[3]);
    for (int k = 0; k < 4; ++k) _mm_storeu_ps(rgba[k], c[k]);
}

[[gnu::noinline]] void quad_lanes(const SamplerLlvmpipe& sp, const QuadPlan& plan, const float s[4], const float t[4],
                                  float rgba[4][4]) {
    const __m128 s4 = _mm_loadu_ps(s), t4 = _mm_loadu_ps(t);
    const __m256 vs = _mm256_insertf128_ps(_mm256_castps128_ps256(s4), s4, 1);
    const __m256 vt = _mm256_insertf128_ps(_mm256_castps128_ps256(t4), t4, 1);
    store_fragments<0>(sample_lanes(sp, plan, false, vs, vt, _mm256_set1_ps(plan.fpart)), rgba);
}

// quad_pair's order: the first quad's fragments in lanes 0-3.
[[gnu::noinline]] void quad_pair_lanes(const SamplerLlvmpipe& sp, const QuadPlan& a, const QuadPlan& b, bool combined,
                                       const float s[8], const float t[8], float rgba[8][4], unsigned quads) {
    const Planes8 p = pair_lanes<0xf0>(sp, a, b, combined, _mm256_loadu_ps(s), _mm256_loadu_ps(t));
    if (quads & 1) store_fragments<0>(p, rgba);
    if (quads & 2) store_fragments<1>(p, rgba + 4);
}

// SamplerLlvmpipe::rows: the first quad's fragments in lanes 0, 1, 4, 5; lanes 0-3 the top row's, 4-7 the bottom
// row's. Without a level of detail every quad has the same plan (plan_quad reads no coordinate).
[[gnu::noinline]] void rows_lanes(const SamplerLlvmpipe& sp, const float s[8], const float t[8], float* const top[4],
                                  float* const bottom[4]) {
    const __m256 vs = _mm256_loadu_ps(s), vt = _mm256_loadu_ps(t);
    Planes8 p;
    if (!sp.need_lod) {
        p = sample_lanes(sp, plan_quad(sp, s, t), false, vs, vt, _mm256_setzero_ps());
    } else {
        // The quads' first, second and third fragments (plan_quad's differences): lanes 0, 1, 4 and 2, 3, 6.
        const float sa[4] = {s[0], s[1], s[4], s[5]}, ta[4] = {t[0], t[1], t[4], t[5]};
        const float sb[4] = {s[2], s[3], s[6], s[7]}, tb[4] = {t[2], t[3], t[6], t[7]};
        const QuadPlan a = plan_quad(sp, sa, ta), b = plan_quad(sp, sb, tb);
        p = pair_lanes<0xcc>(sp, a, b, combined_pair(sp, a, b), vs, vt);
    }
    if (top)
        for (int c = 0; c < 4; ++c) _mm_storeu_ps(top[c], _mm256_castps256_ps128(p.c[c]));
    if (bottom)
        for (int c = 0; c < 4; ++c) _mm_storeu_ps(bottom[c], _mm256_extractf128_ps(p.c[c], 1));
}

// tex_env_llvmpipe's operations on eight fragments' channel planes at a time.
[[gnu::noinline]] void tex_env_lanes(const TextureEnv& env, GLenum base_format, int n, const float* const color[4],
                                     const float* const texel[4], float* const out[4]) {
    for (int j = 0; j < n; j += 8) {
        __m256 c[4], tx[4], r[4];
        for (int i = 0; i < 4; ++i) c[i] = _mm256_loadu_ps(color[i] + j), tx[i] = _mm256_loadu_ps(texel[i] + j);
        tex_env_lanes8(env, base_format, c, tx, r);
        for (int i = 0; i < 4; ++i) _mm256_storeu_ps(out[i] + j, r[i]);
    }
}

} // namespace
} // namespace ffshim
FFSHIM_END_AVX2_FMA

namespace ffshim {
namespace {

const bool kLanes = detect_cpu_features().avx2_fma();

} // namespace

SamplerLlvmpipe::SamplerLlvmpipe(const TextureObject& tex_, const TextureEnv& env, bool fma_) : tex(&tex_) {
    complete = ffshim::complete(tex_);
    aos = tex_.wrap_s != GL_CLAMP && tex_.wrap_t != GL_CLAMP; // both wraps REPEAT or CLAMP_TO_EDGE: the 8-bit sampler
    fma = fma_;
    lanes = kLanes;
    {
        const float* bc = tex_.border_color;
        float* o = border;
        switch (tex_.base_format) {
        case GL_ALPHA: o[0] = o[1] = o[2] = 0.0f, o[3] = bc[3]; break;
        case GL_LUMINANCE: o[0] = o[1] = o[2] = bc[0], o[3] = 1.0f; break;
        case GL_LUMINANCE_ALPHA: o[0] = o[1] = o[2] = bc[0], o[3] = bc[3]; break;
        case GL_INTENSITY: o[0] = o[1] = o[2] = o[3] = bc[0]; break;
        case GL_RGB: o[0] = bc[0], o[1] = bc[1], o[2] = bc[2], o[3] = 1.0f; break;
        default: std::memcpy(o, bc, sizeof border); break;
        }
    }
    if (!complete) return;

    // The sampler state as the state tracker hands it to the driver (st_convert_sampler).
    const GLenum minf = tex_.min_filter;
    mag = tex_.mag_filter;
    min_img = (minf == GL_NEAREST || minf == GL_NEAREST_MIPMAP_NEAREST || minf == GL_NEAREST_MIPMAP_LINEAR)
                  ? GL_NEAREST
                  : GL_LINEAR;
    mip = !mipmapped(minf) ? none
          : (minf == GL_NEAREST_MIPMAP_NEAREST || minf == GL_LINEAR_MIPMAP_NEAREST) ? nearest
                                                                                    : linear;
    bias = std::round(std::clamp(env.lod_bias, -16.0f, 16.0f) * 256.0f) / 256.0f;
    min_lod = std::max(tex_.min_lod, 0.0f), max_lod = tex_.max_lod;
    if (max_lod < min_lod) std::swap(min_lod, max_lod);
    first = tex_.base_level, last = mip == none ? first : last_level(tex_);
    if (last == first && max_lod > 0.0f && first == 0) mip = none; // a one-level view with max_lod > 0

    need_lod = min_img != mag || mip != none;
    lod_equal = need_lod && min_lod == max_lod;
    apply_min = need_lod && !lod_equal && min_lod > 0.0f;
    apply_max = need_lod && !lod_equal && max_lod < 14.0f;
    const TextureLevel* b = tex_.level(first);
    base_w = static_cast<float>(b->width), base_h = static_cast<float>(b->height);
}

void SamplerLlvmpipe::quad(const float s[4], const float t[4], float rgba[4][4]) const {
    if (!complete) return incomplete_texels(4, rgba);
    const QuadPlan plan = plan_quad(*this, s, t);
    if (lanes) quad_lanes(*this, plan, s, t, rgba);
    else sample_planned(make_sampler(*this), plan, false, s, t, rgba);
}

void SamplerLlvmpipe::quad_pair(const float s[8], const float t[8], float rgba[8][4], unsigned quads) const {
    if (!complete) return incomplete_texels(8, rgba);
    const QuadPlan a = plan_quad(*this, s, t), b = plan_quad(*this, s + 4, t + 4);
    const bool combined = combined_pair(*this, a, b);
    if (lanes) return quad_pair_lanes(*this, a, b, combined, s, t, rgba, quads);
    const Sampler sp = make_sampler(*this);
    if (quads & 1) sample_planned(sp, a, combined, s, t, rgba);
    if (quads & 2) sample_planned(sp, b, combined, s + 4, t + 4, rgba + 4);
}

void SamplerLlvmpipe::rows(const float s[8], const float t[8], float* const top[4], float* const bottom[4]) const {
    if (complete && lanes) return rows_lanes(*this, s, t, top, bottom);
    // quad_pair's order: fragment k at column (k & 1) + (k >> 2) * 2 of row (k >> 1) & 1.
    float sk[8], tk[8], rgba[8][4];
    for (int k = 0; k < 8; ++k) {
        const int lane = (k & 1) + (k >> 2) * 2 + ((k >> 1) & 1) * 4;
        sk[k] = s[lane], tk[k] = t[lane];
    }
    quad_pair(sk, tk, rgba);
    for (int k = 0; k < 8; ++k) {
        const int column = (k & 1) + (k >> 2) * 2;
        float* const* const row = (k >> 1) & 1 ? bottom : top;
        if (row)
            for (int c = 0; c < 4; ++c) row[c][column] = rgba[k][c];
    }
}

void sample_quad_llvmpipe(const TextureObject& tex, const TextureEnv& env, const float s[4], const float t[4],
                          float rgba[4][4], bool fma) {
    SamplerLlvmpipe(tex, env, fma).quad(s, t, rgba);
}

void sample_quad_pair_llvmpipe(const TextureObject& tex, const TextureEnv& env, const float s[8], const float t[8],
                               float rgba[8][4], bool fma) {
    SamplerLlvmpipe(tex, env, fma).quad_pair(s, t, rgba);
}

// The texture environment: Mesa turns each glTexEnv mode into a combine of the texel and the previous colour for
// the texture's base format (texstate.c), and its fixed-function fragment program computes it in float.
void tex_env_llvmpipe(const TextureEnv& env, GLenum base_format, const float color[4], const float texel[4],
                      float out[4], bool fma) {
    (void)fma;
    const float* c = color;
    const float* tx = texel;
    const float* k = env.color;
    float r[4];
    // interpolate(a0, a1, a2) = a0 * a2 + a1 * (1 - a2), as NIR's flrp(a1, a0, a2) lowered for llvmpipe.
    auto interp = [](float a0, float a1, float a2) { return a1 * (1.0f - a2) + a0 * a2; };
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
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? interp(k[i], c[i], tx[i]) : c[i];
        if (base_format == GL_INTENSITY) r[3] = interp(k[3], c[3], tx[3]);
        else r[3] = has_alpha ? c[3] * tx[3] : c[3];
        break;
    case GL_ADD:
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? std::min(std::max(c[i] + tx[i], 0.0f), 1.0f) : c[i];
        if (base_format == GL_INTENSITY) r[3] = std::min(std::max(c[3] + tx[3], 0.0f), 1.0f);
        else r[3] = has_alpha ? c[3] * tx[3] : c[3];
        break;
    default: // GL_MODULATE
        for (int i = 0; i < 3; ++i) r[i] = has_rgb ? c[i] * tx[i] : c[i];
        r[3] = has_alpha ? c[3] * tx[3] : c[3];
        break;
    }
    std::memcpy(out, r, sizeof r);
}

void tex_env_llvmpipe_planes(const TextureEnv& env, GLenum base_format, int n, const float* const color[4],
                             const float* const texel[4], float* const out[4]) {
    if (kLanes) return tex_env_lanes(env, base_format, n, color, texel, out);
    for (int j = 0; j < n; ++j) {
        float c[4], tx[4], r[4];
        for (int i = 0; i < 4; ++i) c[i] = color[i][j], tx[i] = texel[i][j];
        tex_env_llvmpipe(env, base_format, c, tx, r, false);
        for (int i = 0; i < 4; ++i) out[i][j] = r[i];
    }
}

} // namespace ffshim
