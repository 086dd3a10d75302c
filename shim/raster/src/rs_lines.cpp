// Points and lines after clipping: llvmpipe's line and point setup (Mesa 22.3 lp_setup_line.c: the diamond-exit
// rule for the ends, an integer-width parallelogram of four edge planes; lp_setup_point.c: GL's legacy square
// points), and softpipe's (sp_setup.c: a Bresenham walk of one-pixel lines, square points; wider lines are two
// triangles made by draw_pipe_wide_line.c). docs/mesa-facts.md, "Lines and points", has what was measured. Issue 19:
// textured lines and points sample their 2x2 quads as the triangles do (docs/mesa-facts.md, "Texturing: lines and
// points"); softpipe's wide lines are textured by its triangle setup.
#include "rs_lines.h"
#include "rs_llvmpipe.h"

#include <emmintrin.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

namespace ffshim::raster {

namespace {

constexpr float kPixelOffset = 0.5f; // half_pixel_center

// util_iround on x86-64 (u_math.h): round half away from zero by truncating f ± 0.5 (in float), as a
// truncating conversion does it (an out-of-range value gives INT_MIN, cvttss2si's answer, not undefined).
inline std::int32_t iround(float f) {
    const float g = f >= 0.0f ? f + 0.5f : f - 0.5f;
    return _mm_cvtt_ss2si(_mm_set_ss(g));
}
inline std::int32_t subpixel_snap(float a) { return iround(kFixedOne * a); }

// The largest line width and point size either driver accepts (PIPE_CAPF_MAX_LINE_WIDTH, _MAX_POINT_SIZE: 255).
constexpr float kMaxWidth = 255.0f;
float clamped_width(float w) { return std::clamp(w, 1.0f, kMaxWidth); } // st_atom_rasterizer: [MinLineWidth, Max]

// The attribute planes of one line or point (llvmpipe: a = fmuladd(dady, y, fmuladd(dadx, x, a0)); softpipe: per
// quad, ((a0 + dadx*qx) + dady*qy) and the pixel's step within the quad).
struct Attributes {
    Coef cz, cw;
    Coef cc[2][4];
    Coef cv[kVaryings];
    Coef cf{};         // issue 17: the fog coordinate times w (DrawContext::fog enabled)
    glm::vec4 flat[2]; // flat shading: the provoking vertex's colours
    int nsets = 1;
    bool flatshade = false;
    int face = 0;      // which colours (a line or point faces front: always 0)
    // Issue 19: the texture coordinate's s, t and q times w, planes like the colours'; texture null when the draw
    // samples none (GL_TEXTURE_2D off, or per-pixel lighting, which is drawn untextured).
    const TextureObject* texture = nullptr;
    Coef ct[3]{};
    // shim:spec: the unit direction of a line in window space (GL's derivative along the segment); 0 for a point.
    double dir_x = 0.0, dir_y = 0.0;
};

// Issue 19: the 2x2 quad (llvmpipe with 8-wide vectors: the two quads of a 4x4 block's half row) a primitive sampled
// last, and its texels: the next fragment in it reuses them. The texels are a function of the quad's position and
// the planes alone, whichever of its fragments are covered.
struct QuadTexels {
    int qx = INT_MIN, qy = INT_MIN;
    float texel[8][4];
};

// The fragment's colour from its primary and secondary colours and the texture (the triangles' order: the texel
// combined with the primary colour by the environment, then the secondary colour added); untextured, their sum.
template <class Env>
glm::vec4 combine(const Attributes& a, const float prim[4], const float sec[4], const float* texel, Env env) {
    float out[4] = {prim[0], prim[1], prim[2], prim[3]};
    if (texel) env(prim, texel, out);
    if (a.nsets > 1)
        for (int ch = 0; ch < 3; ++ch) out[ch] = out[ch] + sec[ch];
    return {out[0], out[1], out[2], out[3]};
}

// ---------------------------------------------------------------------------------------------- llvmpipe

// Issue 19: the texel of fragment (px, py) on llvmpipe: its quad's coordinates (each fragment's s/w, t/w, q/w planes
// times w, then times 1/q), sampled as the fragment shader samples a triangle's quad (rs_llvmpipe.cpp
// textured_span: with AVX, two quads of one 8-wide vector together).
template <bool Fused>
[[gnu::always_inline]] inline const float* texel_llvmpipe(const DrawContext& dc, const Attributes& a, QuadTexels& cache, int px, int py) {
    const bool pair = dc.arithmetic.vector8;
    const int qx = pair ? px & ~3 : px & ~1, qy = py & ~1;
    if (qx != cache.qx || qy != cache.qy) {
        float s[8], t[8];
        for (int k = 0; k < (pair ? 8 : 4); ++k) {
            const float kx = static_cast<float>(qx + (k & 1) + (k >> 2) * 2);
            const float ky = static_cast<float>(qy + ((k >> 1) & 1));
            const float oow = 1.0f / eval<Fused>(a.cw, kx, ky);
            const float q = eval<Fused>(a.ct[2], kx, ky) * oow;
            const float rq = 1.0f / q;
            s[k] = eval<Fused>(a.ct[0], kx, ky) * oow * rq;
            t[k] = eval<Fused>(a.ct[1], kx, ky) * oow * rq;
        }
        if (pair) sample_quad_pair_llvmpipe(*a.texture, dc.state.tex_env, s, t, cache.texel, dc.arithmetic.fma);
        else sample_quad_llvmpipe(*a.texture, dc.state.tex_env, s, t, cache.texel, dc.arithmetic.fma);
        cache.qx = qx, cache.qy = qy;
    }
    return cache.texel[(px & 1) + 2 * (py & 1) + (pair ? ((px >> 1) & 1) * 4 : 0)];
}

// shim:spec: the fragment's colour sampled at its centre in double, s/q and t/q from the planes, the level of detail
// from their derivative along the line (GL's rho for a line: the change of (u, v) per unit of window distance along
// the segment, here the planes' exact gradient of s/q, t/q projected on the segment's direction); a point's
// coordinates are constant (rho 0: magnification, unless GL_TEXTURE_MIN_LOD raises lambda).
glm::vec4 textured_spec(const DrawContext& dc, const Attributes& a, const float prim[4], const float sec[4], int px,
                        int py) {
    const double fx = px, fy = py;
    auto plane = [&](const Coef& c) { return double(c.a0) + double(c.dadx) * fx + double(c.dady) * fy; };
    const double S = plane(a.ct[0]), T = plane(a.ct[1]), Q = plane(a.ct[2]);
    auto along = [&](const Coef& n, double N) {
        const double ddx = (double(n.dadx) * Q - N * a.ct[2].dadx) / (Q * Q);
        const double ddy = (double(n.dady) * Q - N * a.ct[2].dady) / (Q * Q);
        return ddx * a.dir_x + ddy * a.dir_y;
    };
    const double ds = along(a.ct[0], S), dt = along(a.ct[1], T);
    double texel[4], color[4], result[4];
    sample_spec(*a.texture, dc.state.tex_env, S / Q, T / Q, ds, dt, ds, dt, texel);
    for (int ch = 0; ch < 4; ++ch) color[ch] = prim[ch];
    tex_env_spec(dc.state.tex_env, a.texture->base_format, color, texel, result);
    glm::vec4 out{float(result[0]), float(result[1]), float(result[2]), float(result[3])};
    if (a.nsets > 1)
        for (int ch = 0; ch < 3; ++ch) out[ch] = out[ch] + sec[ch];
    return out;
}

template <bool Fused>
[[gnu::always_inline]] inline void shade_llvmpipe(const DrawContext& dc, const Attributes& a, QuadTexels& cache, int px,
                                                  int py) {
    const float fx = static_cast<float>(px), fy = static_cast<float>(py);
    const std::uint32_t z24 = z24_from_z(eval<Fused>(a.cz, fx, fy));
    glm::vec4 out;
    if (dc.state.fragment) {
        const float oow = 1.0f / eval<Fused>(a.cw, fx, fy);
        float var[kVaryings];
        for (int k = 0; k < kVaryings; ++k) var[k] = eval<Fused>(a.cv[k], fx, fy) * oow;
        out = dc.state.fragment->shade(fragment_in(var, true));
    } else {
        float prim[4], sec[4] = {0, 0, 0, 0};
        if (a.flatshade) {
            for (int ch = 0; ch < 4; ++ch) prim[ch] = a.flat[0][ch], sec[ch] = a.nsets > 1 ? a.flat[1][ch] : 0.0f;
        } else {
            const float oow = 1.0f / eval<Fused>(a.cw, fx, fy);
            for (int ch = 0; ch < 4; ++ch) prim[ch] = eval<Fused>(a.cc[0][ch], fx, fy) * oow;
            if (a.nsets > 1)
                for (int ch = 0; ch < 3; ++ch) sec[ch] = eval<Fused>(a.cc[1][ch], fx, fy) * oow;
        }
        if (a.texture && dc.arithmetic.profile == Profile::spec) [[unlikely]] {
            out = textured_spec(dc, a, prim, sec, px, py);
        } else {
            const float* texel = a.texture ? texel_llvmpipe<Fused>(dc, a, cache, px, py) : nullptr;
            out = combine(a, prim, sec, texel, [&](const float* c, const float* tx, float* o) {
                tex_env_llvmpipe(dc.state.tex_env, a.texture->base_format, c, tx, o, dc.arithmetic.fma);
            });
        }
    }
    if (dc.fog.enabled) [[unlikely]] { // issue 17 (rs_fog.cpp)
        const float fogc = eval<Fused>(a.cf, fx, fy) * (1.0f / eval<Fused>(a.cw, fx, fy));
        float* const rgb[3] = {&out[0], &out[1], &out[2]};
        apply_fog(dc.fog, &fogc, 1, rgb);
    }
    write_fragment(dc, px, py, z24, out);
}

// Every pixel of the inclusive box whose sample passes all n edge planes (c + (dcdy*y - dcdx*x) * 256 > 0, in
// wrapping int64 as lp_rast's), shaded row by row, pixel by pixel. Always inlined: compiled for FMA in fill_planes_fma
// (an out-of-line copy would be the baseline's, its fusions libm calls).
template <bool Fused>
[[gnu::always_inline]] inline void fill_planes(const DrawContext& dc, const Attributes& a, const Plane* plane, int n,
                                               int bx0, int by0, int bx1, int by1) {
    using U = std::uint64_t;
    QuadTexels cache;
    for (int py = by0; py <= by1; ++py)
        for (int px = bx0; px <= bx1; ++px) {
            bool inside = true;
            for (int e = 0; e < n && inside; ++e) {
                const U v = U(plane[e].c) +
                            ((U(plane[e].dcdy) * U(std::int64_t(py)) - U(plane[e].dcdx) * U(std::int64_t(px))) << kFixedOrder);
                inside = std::int64_t(v) > 0;
            }
            if (inside) shade_llvmpipe<Fused>(dc, a, cache, px, py);
        }
}

[[gnu::target("avx2,fma")]] void fill_planes_fma(const DrawContext& dc, const Attributes& a, const Plane* plane, int n,
                                                 int bx0, int by0, int bx1, int by1) {
    fill_planes<true>(dc, a, plane, n, bx0, by0, bx1, by1);
}
void fill_planes_libm(const DrawContext& dc, const Attributes& a, const Plane* plane, int n, int bx0, int by0, int bx1,
                      int by1) {
    fill_planes<true>(dc, a, plane, n, bx0, by0, bx1, by1);
}
void fill_planes_unfused(const DrawContext& dc, const Attributes& a, const Plane* plane, int n, int bx0, int by0,
                         int bx1, int by1) {
    fill_planes<false>(dc, a, plane, n, bx0, by0, bx1, by1);
}

// Issue 20: the attribute planes as the triangles' pixel loop reads them (rs_llvmpipe.h; a line or point faces front,
// has no polygon offset, and its colours are perspective-correct).
Triangle span_triangle(const Attributes& a) {
    Triangle t{};
    t.cz = a.cz, t.cw = a.cw, t.cf = a.cf;
    for (int k = 0; k < 2; ++k) {
        t.flat[k] = a.flat[k];
        for (int ch = 0; ch < 4; ++ch) t.cc[k][ch] = a.cc[k][ch];
    }
    for (int k = 0; k < kVaryings; ++k) t.cv[k] = a.cv[k];
    for (int k = 0; k < 3; ++k) t.ct[k] = a.ct[k];
    t.nsets = a.nsets;
    t.flatshade = a.flatshade;
    t.front = true;
    t.convex = true;
    t.affine = false;
    t.offset = false;
    // serial 0: plane and the box are left unset, and its textured spans keep nothing for the next
    return t;
}

// floor(a / b) for b > 0.
inline std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b - (a % b < 0 ? 1 : 0); }

// floor(N / d) for d > 0 as N steps by s from row to row, exactly: q = floor(N / d) and r = N - q*d in [0, d).
struct RowBound {
    std::int64_t q, r, d, sq, sr;
    void start(std::int64_t n, std::int64_t divisor, std::int64_t s) {
        d = divisor;
        q = floor_div(n, d), r = n - q * d;
        sq = floor_div(s, d), sr = s - sq * d;
    }
    void step() {
        q += sq, r += sr;
        if (r >= d) r -= d, ++q;
    }
};

// Issue 20: fill_planes' pixels, where no plane's value wraps around int64 in the box, as runs: in row y each plane is
// A - B*x with A = c + dcdy*y*256 and B = dcdx*256 exactly, so the pixels passing it are x <= floor((A - 1) / B) for
// B > 0, x >= floor(-A / -B) + 1 for B < 0, every pixel or none for B = 0 (as A > 0), and a row's covered pixels are
// the interval of the box within all n bounds (each stepped from row to row by RowBound, a plane without y bounding
// every row alike). emit(x0, n, y) takes each row's run, top to bottom.
template <class Emit>
[[gnu::always_inline]] inline void row_runs(const Plane* plane, int n, int bx0, int by0, int bx1, int by1, Emit emit) {
    std::int64_t lo0 = bx0, hi0 = bx1; // the bounds of every row
    RowBound lo[4], hi[4];             // lo: x >= q + 1; hi: x <= q
    std::int64_t row_a[4], row_s[4];   // a plane without x: the row passes where A > 0
    int nlo = 0, nhi = 0, nrow = 0;
    for (int e = 0; e < n; ++e) {
        const std::int64_t B = plane[e].dcdx * kFixedOne32, S = plane[e].dcdy * kFixedOne32;
        const std::int64_t A = plane[e].c + S * by0;
        if (B == 0) row_a[nrow] = A, row_s[nrow++] = S;
        else if (S == 0 && B > 0) hi0 = std::min(hi0, floor_div(A - 1, B));
        else if (S == 0) lo0 = std::max(lo0, floor_div(-A, -B) + 1);
        else if (B > 0) hi[nhi++].start(A - 1, B, S);
        else lo[nlo++].start(-A, -B, -S);
    }
    if (lo0 > hi0) return;
    for (int py = by0; py <= by1; ++py) {
        std::int64_t x0 = lo0, x1 = hi0;
        bool row = true;
        for (int k = 0; k < nrow; ++k) row = row && row_a[k] > 0, row_a[k] += row_s[k];
        for (int k = 0; k < nhi; ++k) x1 = std::min(x1, hi[k].q), hi[k].step();
        for (int k = 0; k < nlo; ++k) x0 = std::max(x0, lo[k].q + 1), lo[k].step();
        if (row && x0 <= x1) emit(static_cast<int>(x0), static_cast<int>(x1 - x0 + 1), py);
    }
}

// The runs shaded and written by the triangles' span loop (the same interpolation, shading, texturing, fog and
// fragment operations, pixel for pixel, as shade_llvmpipe).
void fill_runs(const DrawContext& dc, const Attributes& a, const Plane* plane, int n, int bx0, int by0, int bx1,
               int by1) {
    const Triangle t = span_triangle(a);
    constexpr int kRuns = 128;
    SpanRun runs[kRuns];
    int count = 0;
    row_runs(plane, n, bx0, by0, bx1, by1, [&](int x0, int len, int py) {
        runs[count++] = {x0, len, py};
        if (count == kRuns) {
            shade_runs_llvmpipe(dc, t, runs, count);
            count = 0;
        }
    });
    shade_runs_llvmpipe(dc, t, runs, count);
}

// Issue 20: llvmpipe with FMA, untextured and without a fragment shader: the covered pixels gathered in any rows (a
// steep line's runs are a pixel or two), shade_llvmpipe's interpolation eight fragments at a time in AVX2 lanes (the
// same fused operations lane by lane: fma(dady, y, fma(dadx, x, a0)); the depth's min(z, 1), scale, max(., 0) and
// round to nearest even as z24_from_z; the colours over w by a correctly rounded division, the secondary added),
// fog over the batch, then each fragment's write_fragment in order (flatten: inlined, as it is into shade_llvmpipe).
struct Gathered {
    static constexpr int kMax = 64;
    int n = 0;
    alignas(32) std::int32_t x[kMax], y[kMax];
};

[[gnu::target("avx2,fma"), gnu::always_inline]] inline __m256 ev_lanes(__m256 fx, __m256 fy, const Coef& c) {
    const __m256 ax = _mm256_fmadd_ps(_mm256_set1_ps(c.dadx), fx, _mm256_set1_ps(c.a0));
    return _mm256_fmadd_ps(_mm256_set1_ps(c.dady), fy, ax);
}

[[gnu::target("avx2,fma"), gnu::flatten]] void shade_gathered_fma(const DrawContext& dc, const Attributes& a,
                                                                  Gathered& g) {
    const int n = g.n;
    g.n = 0;
    if (n == 0) return;
    for (int j = n; j < ((n + 7) & ~7); ++j) g.x[j] = g.x[n - 1], g.y[j] = g.y[n - 1]; // whole lanes
    alignas(32) std::uint32_t z24[Gathered::kMax];
    alignas(32) float col[4][Gathered::kMax];
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f), k24 = _mm256_set1_ps(16777215.0f);
    const bool fog = dc.fog.enabled;
    float flat[4];
    if (a.flatshade)
        for (int ch = 0; ch < 4; ++ch)
            flat[ch] = a.nsets > 1 && ch < 3 ? a.flat[0][ch] + a.flat[1][ch] : a.flat[0][ch];
    for (int j = 0; j < n; j += 8) {
        const __m256 fx = _mm256_cvtepi32_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(g.x + j)));
        const __m256 fy = _mm256_cvtepi32_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(g.y + j)));
        const __m256 z = _mm256_max_ps(_mm256_mul_ps(_mm256_min_ps(one, ev_lanes(fx, fy, a.cz)), k24), zero);
        _mm256_store_si256(reinterpret_cast<__m256i*>(z24 + j), _mm256_cvtps_epi32(z));
        if (a.flatshade) {
            for (int ch = 0; ch < 4; ++ch) _mm256_store_ps(col[ch] + j, _mm256_set1_ps(flat[ch]));
        } else {
            const __m256 oow = _mm256_div_ps(one, ev_lanes(fx, fy, a.cw));
            for (int ch = 0; ch < 4; ++ch) {
                __m256 c = _mm256_mul_ps(ev_lanes(fx, fy, a.cc[0][ch]), oow);
                if (a.nsets > 1 && ch < 3) c = _mm256_add_ps(c, _mm256_mul_ps(ev_lanes(fx, fy, a.cc[1][ch]), oow));
                _mm256_store_ps(col[ch] + j, c);
            }
        }
    }
    if (fog) [[unlikely]] { // issue 17 (rs_fog.cpp)
        alignas(32) float fogc[Gathered::kMax] = {}; // (set below; zeroed for -Wmaybe-uninitialized)
        for (int j = 0; j < n; j += 8) {
            const __m256 fx = _mm256_cvtepi32_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(g.x + j)));
            const __m256 fy = _mm256_cvtepi32_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(g.y + j)));
            const __m256 oow = _mm256_div_ps(one, ev_lanes(fx, fy, a.cw));
            _mm256_store_ps(fogc + j, _mm256_mul_ps(ev_lanes(fx, fy, a.cf), oow));
        }
        float* const rgb[3] = {col[0], col[1], col[2]};
        apply_fog(dc.fog, fogc, n, rgb);
    }
    for (int j = 0; j < n; ++j)
        write_fragment(dc, g.x[j], g.y[j], z24[j], glm::vec4(col[0][j], col[1][j], col[2][j], col[3][j]));
}

// Runs of four pixels or more go to the triangles' span loop (measured faster there: one vector per run, its writer's
// depth function resolved once), shorter ones are gathered (a steep line's one- and two-pixel runs, eight to a
// vector): each pixel is shaded and written once either way, and a primitive's pixels are distinct, so the order
// between the two makes no difference.
[[gnu::target("avx2,fma")]] void fill_gathered_fma(const DrawContext& dc, const Attributes& a, const Plane* plane,
                                                   int n, int bx0, int by0, int bx1, int by1) {
    Gathered g;
    const Triangle* t = nullptr;
    Triangle spans;
    constexpr int kRuns = 64;
    SpanRun runs[kRuns];
    int count = 0;
    row_runs(plane, n, bx0, by0, bx1, by1, [&](int x0, int len, int py) {
        if (len >= 4) {
            if (!t) spans = span_triangle(a), t = &spans;
            runs[count++] = {x0, len, py};
            if (count == kRuns) shade_runs_llvmpipe(dc, *t, runs, count), count = 0;
            return;
        }
        for (int x = x0; x < x0 + len; ++x) {
            g.x[g.n] = x, g.y[g.n] = py;
            if (++g.n == Gathered::kMax) shade_gathered_fma(dc, a, g);
        }
    });
    shade_gathered_fma(dc, a, g);
    if (t) shade_runs_llvmpipe(dc, *t, runs, count);
}

// The box's pixels inside the n planes, shaded. wraps: a plane's value may wrap around int64 (a coordinate of 2^28
// or more in fixed point), where only fill_planes' exact per-pixel sums find them.
void fill(const DrawContext& dc, const Attributes& a, const Plane* plane, int n, bool wraps, int bx0, int by0, int bx1,
          int by1) {
    bx0 = std::max(bx0, dc.clip_x0);
    by0 = std::max(by0, dc.clip_y0);
    bx1 = std::min(bx1, dc.clip_x1 - 1);
    by1 = std::min(by1, dc.clip_y1 - 1);
    if (bx0 > bx1 || by0 > by1) return;
    // The span loop's textured colours add a zero secondary colour without colour sum (a -0 channel becomes +0,
    // seen in a float buffer only), and its shim:spec texturing takes the triangles' derivatives, not the line's.
    const bool textured_apart =
        a.texture && (dc.arithmetic.profile == Profile::spec || (!dc.ops.rgba8 && a.nsets == 1));
    // The box within 2^20 pixels (it is clipped to the framebuffer), so that (dcdy*y - dcdx*x) * 256 < 2^58.
    const bool small = bx0 > -(1 << 20) && bx1 < (1 << 20) && by0 > -(1 << 20) && by1 < (1 << 20);
    const bool fused = dc.arithmetic.fma;
    if (!wraps && small && fused && dc.arithmetic.cpu.avx2_fma() && !a.texture && !dc.state.fragment)
        return fill_gathered_fma(dc, a, plane, n, bx0, by0, bx1, by1);
    if (!wraps && small && !textured_apart) return fill_runs(dc, a, plane, n, bx0, by0, bx1, by1);
    if (!fused)
        fill_planes_unfused(dc, a, plane, n, bx0, by0, bx1, by1);
    else if (dc.arithmetic.cpu.avx2_fma())
        fill_planes_fma(dc, a, plane, n, bx0, by0, bx1, by1);
    else
        fill_planes_libm(dc, a, plane, n, bx0, by0, bx1, by1);
}

inline bool sign(float x) { return x >= 0.0f; }
inline float fracf(float f) { return f - std::floor(f); }

// setup_line_coefficients, both drivers: the plane of an attribute along a line, `da` its change from `start` (value
// a_start) to the other end, (kx, ky) / `inv` its direction over the squared length.
Coef line_plane(float a_start, float da, float kx, float ky, float inv, const ClipVertex& start) {
    Coef c;
    c.dadx = da * kx * inv;
    c.dady = da * ky * inv;
    c.a0 = a_start - (c.dadx * (start.win.x - kPixelOffset) + c.dady * (start.win.y - kPixelOffset));
    return c;
}

// A line's attribute planes from its vertices v1, v2 (v2 provoking), each made by `linear(value at v1, at v2)`:
// depth, w, the colours times w (or the flat colours) and, with per-pixel lighting, the varyings times w.
template <class Linear>
Attributes line_attributes(const DrawContext& dc, const ClipVertex& v1, const ClipVertex& v2, Linear linear) {
    Attributes at;
    at.cz = linear(v1.win.z, v2.win.z);
    at.cw = linear(v1.win.w, v2.win.w);
    at.nsets = color_sets(dc.state);
    at.flatshade = constant_color(dc.state);
    for (int k = 0; k < at.nsets && !dc.state.fragment; ++k) {
        if (at.flatshade) {
            at.flat[k] = v2.color[0][k];
            continue;
        }
        for (int ch = 0; ch < 4; ++ch) at.cc[k][ch] = linear(v1.color[0][k][ch] * v1.win.w, v2.color[0][k][ch] * v2.win.w);
    }
    if (dc.state.fragment)
        for (int k = 0; k < kVaryings; ++k) at.cv[k] = linear(v1.varying[k] * v1.win.w, v2.varying[k] * v2.win.w);
    if (dc.fog.enabled) at.cf = linear(v1.fog * v1.win.w, v2.fog * v2.win.w); // issue 17
    // Issue 19: s, t and q, perspective-correct like the colours (llvmpipe's perspective_coef, softpipe's
    // line_persp_coeff; a point's constant a0 = coordinate times w, point_persp_coeff and softpipe's alike).
    if (dc.state.texture && !dc.state.fragment) {
        at.texture = dc.state.texture;
        for (int k = 0; k < 3; ++k) {
            const int c = k == 2 ? 3 : k;
            at.ct[k] = linear(v1.texcoord[c] * v1.win.w, v2.texcoord[c] * v2.win.w);
        }
    }
    return at;
}

// A point's: every plane constant (the line's attributes from v to itself).
Attributes point_attributes(const DrawContext& dc, const ClipVertex& v) {
    return line_attributes(dc, v, v, [](float a, float) { return Coef{a, 0.0f, 0.0f}; });
}

} // namespace

void line_llvmpipe(const DrawContext& dc, const ClipVertex& in1, const ClipVertex& in2) {
    const ClipVertex* v1 = &in1;
    const ClipVertex* v2 = &in2;
    const float width = std::max(1.0f, std::min(dc.state.line_width, kMaxWidth));
    const float dx = v1->win.x - v2->win.x;
    const float dy = v1->win.y - v2->win.y;
    const float area = dx * dx + dy * dy;
    if (area == 0.0f) return;
    const float oneoverarea = 1.0f / area;
    float info_dx = dx, info_dy = dy;

    float x_offset = 0, y_offset = 0, x_offset_end = 0, y_offset_end = 0;
    const float x1diff = v1->win.x - std::floor(v1->win.x) - 0.5f;
    const float y1diff = v1->win.y - std::floor(v1->win.y) - 0.5f;
    float x2diff = v2->win.x - std::floor(v2->win.x) - 0.5f;
    float y2diff = v2->win.y - std::floor(v2->win.y) - 0.5f;
    const std::int32_t fixed_width = iround(width) * kFixedOne32;
    const std::int32_t half = fixed_width / 2;
    std::int32_t x[4], y[4];
    auto snap_at = [](float v, float offset) { return subpixel_snap(v + offset - kPixelOffset); };

    if (std::fabs(dx) >= std::fabs(dy)) { // x-major
        const float dydx = dy / dx;
        if (y2diff == -0.5f && dy < 0.0f) y2diff = 0.5f;
        bool draw_start, draw_end;
        if (std::fabs(x1diff) + std::fabs(y1diff) < 0.5f) draw_start = true;
        else if (sign(x1diff) == sign(-dx)) draw_start = false;
        else if (sign(-y1diff) != sign(dy)) draw_start = true;
        else {
            const float yintersect = fracf(v1->win.y) + x1diff * dydx;
            draw_start = yintersect < 1.0f && yintersect > 0.0f;
        }
        if (std::fabs(x2diff) + std::fabs(y2diff) < 0.5f) draw_end = false;
        else if (sign(x2diff) != sign(-dx)) draw_end = false;
        else if (sign(-y2diff) == sign(dy)) draw_end = true;
        else {
            const float yintersect = fracf(v2->win.y) + x2diff * dydx;
            draw_end = yintersect < 1.0f && yintersect > 0.0f;
        }
        info_dx *= 1.0f + dydx * dydx;
        info_dy = 0.0f;
        if (dx < 0.0f) {
            std::swap(v1, v2);
            if ((x1diff <= 0.0f) != draw_start) {
                x_offset_end = -x1diff - 0.5f;
                y_offset_end = x_offset_end * dydx;
            }
            if ((x2diff > 0.0f) != draw_end) {
                x_offset = -x2diff - 0.5f;
                y_offset = x_offset * dydx;
            }
        } else {
            if ((x1diff > 0.0f) != draw_start) {
                x_offset = -x1diff + 0.5f;
                y_offset = x_offset * dydx;
            }
            if ((x2diff <= 0.0f) != draw_end) {
                x_offset_end = -x2diff + 0.5f;
                y_offset_end = x_offset_end * dydx;
            }
        }
        x[0] = x[3] = snap_at(v1->win.x, x_offset);
        x[1] = x[2] = snap_at(v2->win.x, x_offset_end);
        y[0] = wrap_sub(snap_at(v1->win.y, y_offset), half);
        y[1] = wrap_sub(snap_at(v2->win.y, y_offset_end), half);
        y[2] = wrap_add(snap_at(v2->win.y, y_offset_end), half);
        y[3] = wrap_add(snap_at(v1->win.y, y_offset), half);
    } else { // y-major
        const float dxdy = dx / dy;
        if (x2diff == -0.5f && dx < 0.0f) x2diff = 0.5f;
        bool draw_start, draw_end;
        if (std::fabs(x1diff) + std::fabs(y1diff) < 0.5f) draw_start = true;
        else if (sign(-y1diff) == sign(dy)) draw_start = false;
        else if (sign(x1diff) != sign(-dx)) draw_start = true;
        else {
            const float xintersect = fracf(v1->win.x) + y1diff * dxdy;
            draw_start = xintersect < 1.0f && xintersect > 0.0f;
        }
        if (std::fabs(x2diff) + std::fabs(y2diff) < 0.5f) draw_end = false;
        else if (sign(-y2diff) != sign(dy)) draw_end = false;
        else if (sign(x2diff) == sign(-dx)) draw_end = true;
        else {
            const float xintersect = fracf(v2->win.x) + y2diff * dxdy;
            draw_end = xintersect < 1.0f && xintersect >= 0.0f;
        }
        info_dx = 0.0f;
        info_dy *= 1.0f + dxdy * dxdy;
        if (dy > 0.0f) {
            std::swap(v1, v2);
            // bottom_edge_rule (GL's window-system framebuffers)
            if ((y1diff >= 0.0f) != draw_start) {
                y_offset_end = -y1diff + 0.5f;
                x_offset_end = y_offset_end * dxdy;
            }
            if ((y2diff < 0.0f) != draw_end) {
                y_offset = -y2diff + 0.5f;
                x_offset = y_offset * dxdy;
            }
        } else {
            if ((y1diff < 0.0f) != draw_start) {
                y_offset = -y1diff - 0.5f;
                x_offset = y_offset * dxdy;
            }
            if ((y2diff >= 0.0f) != draw_end) {
                y_offset_end = -y2diff - 0.5f;
                x_offset_end = y_offset_end * dxdy;
            }
        }
        x[0] = wrap_sub(snap_at(v1->win.x, x_offset), half);
        x[1] = wrap_sub(snap_at(v2->win.x, x_offset_end), half);
        x[2] = wrap_add(snap_at(v2->win.x, x_offset_end), half);
        x[3] = wrap_add(snap_at(v1->win.x, x_offset), half);
        y[0] = y[3] = snap_at(v1->win.y, y_offset);
        y[1] = y[2] = snap_at(v2->win.y, y_offset_end);
    }

    // Bounding box (bottom_edge_rule's adjustment on y), inclusive.
    const std::int32_t minx = std::min({x[0], x[1], x[2], x[3]}), maxx = std::max({x[0], x[1], x[2], x[3]});
    const std::int32_t miny = std::min({y[0], y[1], y[2], y[3]}), maxy = std::max({y[0], y[1], y[2], y[3]});
    const int bx0 = wrap_add(minx, kFixedOne32 - 1) >> kFixedOrder;
    const int bx1 = (wrap_add(maxx, kFixedOne32 - 1) >> kFixedOrder) - 1;
    const int by0 = wrap_add(miny, kFixedOne32) >> kFixedOrder;
    const int by1 = (wrap_add(maxy, kFixedOne32) >> kFixedOrder) - 1;

    Plane plane[4];
    for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) & 3;
        Plane& p = plane[i];
        p.dcdy = wrap_sub(x[i], x[j]);
        p.dcdx = wrap_sub(y[i], y[j]);
        p.c = p.dcdx * x[i] - p.dcdy * y[i];
        if (p.dcdx < 0 || (p.dcdx == 0 && p.dcdy < 0)) p.c += 1;
    }

    // The attributes' planes (setup_line_coefficients) from the line's own first and second vertex (before the
    // swaps above), the second provoking.
    const ClipVertex& a1 = in1;
    const ClipVertex& a2 = in2;
    // llvmpipe's difference is first minus second, against its (info_dx, info_dy).
    Attributes at = line_attributes(dc, a1, a2, [&](float c1, float c2) {
        return line_plane(c1, c1 - c2, info_dx, info_dy, oneoverarea, a1);
    });
    if (at.texture && dc.arithmetic.profile == Profile::spec) {
        const double ex = double(a2.win.x) - a1.win.x, ey = double(a2.win.y) - a1.win.y, l = std::hypot(ex, ey);
        at.dir_x = ex / l, at.dir_y = ey / l;
    }
    // No edge value wraps where every corner is within 2^28 in fixed point (the triangles' `convex`).
    bool wraps = false;
    for (int i = 0; i < 4; ++i)
        wraps = wraps || !(x[i] > -(1 << 28) && x[i] < (1 << 28) && y[i] > -(1 << 28) && y[i] < (1 << 28));
    fill(dc, at, plane, 4, wraps, bx0, by0, bx1, by1);
}

void point_llvmpipe(const DrawContext& dc, const ClipVertex& v) {
    // GL's legacy points (no sprites): a square of the size rounded half down to a whole number of pixels, at
    // least 1, placed on the snapped centre (y biased by the bottom-left rule).
    const float size = std::min(dc.state.point_size, kMaxWidth);
    const std::int32_t x0 = subpixel_snap(v.win.x);
    const std::int32_t y0 = wrap_sub(subpixel_snap(v.win.y), 1);
    const std::int32_t fixed_width =
        std::max<std::int32_t>(kFixedOne32, wrap_add(subpixel_snap(size), kFixedOne32 / 2 - 1) & ~(kFixedOne32 - 1));
    const int w = fixed_width >> kFixedOrder;
    int bx0, by0;
    if (w == 1) {
        bx0 = x0 >> kFixedOrder;
        by0 = y0 >> kFixedOrder;
    } else if (w & 1) {
        bx0 = (x0 >> kFixedOrder) - (w - 1) / 2;
        by0 = (y0 >> kFixedOrder) - (w - 1) / 2;
    } else {
        bx0 = (wrap_add(x0, kFixedOne32 / 2) >> kFixedOrder) - w / 2;
        by0 = (wrap_add(y0, kFixedOne32 / 2) >> kFixedOrder) - w / 2;
    }
    const int bx1 = bx0 + w - 1, by1 = by0 + w - 1;
    // Every attribute is constant: colours premultiplied by 1/w (perspective inputs), depth as is.
    const Attributes at = point_attributes(dc, v);
    fill(dc, at, nullptr, 0, false, bx0, by0, bx1, by1);
}

// ---------------------------------------------------------------------------------------------- softpipe

namespace {

// tgsi_exec's evaluation of a plane at pixel (x, y) of its 2x2 quad.
[[gnu::always_inline]] inline float at_quad(const Coef& c, int x, int y) {
    float a = c.a0 + c.dadx * static_cast<float>(x & ~1) + c.dady * static_cast<float>(y & ~1);
    if (x & 1) a = a + c.dadx;
    if (y & 1) a = a + c.dady;
    return a;
}

// Issue 19: the texel of fragment (x, y) on softpipe: the four fragments of its quad evaluated from the planes (s/w,
// t/w, q/w over w, then over q), covered or not, sampled by softpipe's sampler as a triangle's quad is.
const float* texel_softpipe(const DrawContext& dc, const Attributes& a, QuadTexels& cache, int x, int y) {
    const int qx = x & ~1, qy = y & ~1;
    if (qx != cache.qx || qy != cache.qy) {
        float s[4], t[4];
        for (int k = 0; k < 4; ++k) {
            const int kx = qx + (k & 1), ky = qy + (k >> 1);
            const float w = at_quad(a.cw, kx, ky);
            const float q = at_quad(a.ct[2], kx, ky) / w;
            s[k] = at_quad(a.ct[0], kx, ky) / w / q;
            t[k] = at_quad(a.ct[1], kx, ky) / w / q;
        }
        sample_quad_softpipe(*a.texture, dc.state.tex_env, s, t, cache.texel);
        cache.qx = qx, cache.qy = qy;
    }
    return cache.texel[(x & 1) + 2 * (y & 1)];
}

void shade_softpipe(const DrawContext& dc, const Attributes& a, QuadTexels& cache, int x, int y) {
    if (x < dc.clip_x0 || x >= dc.clip_x1 || y < dc.clip_y0 || y >= dc.clip_y1) return; // quad_clip
    glm::vec4 out;
    if (dc.state.fragment) {
        const float w = at_quad(a.cw, x, y);
        float var[kVaryings];
        for (int k = 0; k < kVaryings; ++k) var[k] = at_quad(a.cv[k], x, y) / w;
        out = dc.state.fragment->shade(fragment_in(var, true));
    } else {
        float prim[4], sec[4] = {0, 0, 0, 0};
        if (a.flatshade) {
            for (int ch = 0; ch < 4; ++ch) prim[ch] = a.flat[0][ch], sec[ch] = a.nsets > 1 ? a.flat[1][ch] : 0.0f;
        } else {
            const float w = at_quad(a.cw, x, y);
            for (int ch = 0; ch < 4; ++ch) prim[ch] = at_quad(a.cc[0][ch], x, y) / w;
            if (a.nsets > 1)
                for (int ch = 0; ch < 3; ++ch) sec[ch] = at_quad(a.cc[1][ch], x, y) / w;
        }
        const float* texel = a.texture ? texel_softpipe(dc, a, cache, x, y) : nullptr;
        out = combine(a, prim, sec, texel, [&](const float* c, const float* tx, float* o) {
            tex_env_softpipe(dc.state.tex_env, a.texture->base_format, c, tx, o);
        });
    }
    if (dc.fog.enabled) [[unlikely]] { // issue 17 (rs_fog.cpp)
        const float fogc = at_quad(a.cf, x, y) / at_quad(a.cw, x, y);
        float* const rgb[3] = {&out[0], &out[1], &out[2]};
        apply_fog(dc.fog, &fogc, 1, rgb);
    }
    // convert_quad_depth: (unsigned)(z * (2^24 - 1)), not clamped: x86-64 converts through a 64-bit truncation
    // (cvttss2si; NaN and overflow give 2^63), of which the low 32 bits are kept. So a pixel whose depth reaches
    // past 0 or 1 (the first pixel of a line clipped at the near or far plane) fails a LESS or LEQUAL test: measured.
    const float zs = at_quad(a.cz, x, y) * 16777215.0f;
    const auto z = static_cast<std::uint32_t>(static_cast<std::uint64_t>(_mm_cvttss_si64(_mm_set_ss(zs))));
    write_fragment(dc, x, y, z, out);
}

// C's (int) of a float or double as x86-64 compiles it (cvttss2si, cvttsd2si): truncation, INT_MIN for NaN and for
// values out of range, where C++ leaves the conversion undefined.
inline int trunc_int(float f) { return _mm_cvtt_ss2si(_mm_set_ss(f)); }
inline int trunc_int(double d) { return _mm_cvttsd_si32(_mm_set_sd(d)); }

// One-pixel-wide lines: sp_setup_line.
void thin_line_softpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1) {
    int x0 = trunc_int(v0.win.x), y0 = trunc_int(v0.win.y);
    const int x1 = trunc_int(v1.win.x), y1 = trunc_int(v1.win.y);
    int dx = x1 - x0, dy = y1 - y0;
    if (dx == 0 && dy == 0) return;
    // setup_line_coefficients: planes along the line from v0, v1 provoking.
    const float ex = v1.win.x - v0.win.x, ey = v1.win.y - v0.win.y;
    const float area = ex * ex + ey * ey;
    if (area == 0.0f || !std::isfinite(area)) return;
    const float oneoverarea = 1.0f / area;
    const Attributes at = line_attributes(dc, v0, v1, [&](float c0, float c1) {
        return line_plane(c0, c1 - c0, ex, ey, oneoverarea, v0);
    });

    QuadTexels cache;
    const int xstep = dx < 0 ? -1 : 1, ystep = dy < 0 ? -1 : 1;
    dx = dx < 0 ? -dx : dx;
    dy = dy < 0 ? -dy : dy;
    if (dx > dy) {
        const int error_inc = dy + dy;
        int error = error_inc - dx;
        const int error_dec = error - dx;
        for (int i = 0; i < dx; ++i) {
            shade_softpipe(dc, at, cache, x0, y0);
            x0 += xstep;
            if (error < 0) error += error_inc;
            else {
                error += error_dec;
                y0 += ystep;
            }
        }
    } else {
        const int error_inc = dx + dx;
        int error = error_inc - dy;
        const int error_dec = error - dy;
        for (int i = 0; i < dy; ++i) {
            shade_softpipe(dc, at, cache, x0, y0);
            y0 += ystep;
            if (error < 0) error += error_inc;
            else {
                error += error_dec;
                x0 += xstep;
            }
        }
    }
}

// Wider lines: draw_pipe_wide_line.c's quad, two triangles through softpipe's triangle setup (no culling, front
// colours), stretched across the major axis by half the width and shifted half a pixel along it.
void wide_line_softpipe(const DrawContext& dc, const ClipVertex& l0, const ClipVertex& l1, float width) {
    const float half_width = 0.5f * width;
    constexpr float bias = 0.125f;
    ClipVertex v0 = l0, v1 = l0, v2 = l1, v3 = l1;
    const float dx = std::fabs(v0.win.x - v2.win.x);
    const float dy = std::fabs(v0.win.y - v2.win.y);
    if (dx > dy) {
        v0.win.y = v0.win.y - half_width - bias;
        v1.win.y = v1.win.y + half_width - bias;
        v2.win.y = v2.win.y - half_width - bias;
        v3.win.y = v3.win.y + half_width - bias;
        const float shift = v0.win.x < v2.win.x ? -0.5f : 0.5f;
        for (ClipVertex* v : {&v0, &v1, &v2, &v3}) v->win.x += shift;
    } else {
        v0.win.x = v0.win.x - half_width + bias;
        v1.win.x = v1.win.x + half_width + bias;
        v2.win.x = v2.win.x - half_width + bias;
        v3.win.x = v3.win.x + half_width + bias;
        const float shift = v0.win.y < v2.win.y ? -0.5f : 0.5f;
        for (ClipVertex* v : {&v0, &v1, &v2, &v3}) v->win.y += shift;
    }
    // The flatshade stage gave the first vertex the provoking (second) vertex's colours.
    if (dc.state.flat)
        for (ClipVertex* v : {&v0, &v1})
            for (int k = 0; k < 2; ++k) v->color[0][k] = l1.color[0][k];
    RasterState st = dc.state;
    st.cull = false;
    st.two_side = false;
    DrawContext tri{dc.fb, st, dc.arithmetic, dc.xform, dc.softpipe, dc.clip_x0, dc.clip_y0, dc.clip_x1, dc.clip_y1,
                    dc.ops};
    tri.fog = dc.fog; // issue 17
    setup_triangle_softpipe(tri, v0, v2, v3);
    setup_triangle_softpipe(tri, v0, v3, v1);
}

} // namespace

void line_softpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1) {
    const float width = clamped_width(dc.state.line_width);
    // draw_pipe_validate.c: a line is wide when its width rounded to an integer passes the threshold (1), and is
    // then widened by the width as set.
    if (std::round(width) > 1.0f) wide_line_softpipe(dc, v0, v1, width);
    else thin_line_softpipe(dc, v0, v1);
}

void point_softpipe(const DrawContext& dc, const ClipVertex& v) {
    const float size = std::min(dc.state.point_size, kMaxWidth);
    const float half_size = 0.5f * size;
    const float x = v.win.x, y = v.win.y;
    const Attributes at = point_attributes(dc, v);
    QuadTexels cache;
    if (half_size <= 0.5f) {
        shade_softpipe(dc, at, cache, trunc_int(x), trunc_int(y));
        return;
    }
    // Square points: the corner from x + 0.75 - size/2 and y + 0.25 - size/2 (in double), truncated.
    const int xmin = trunc_int(static_cast<double>(x) + 0.75 - static_cast<double>(half_size));
    const int ymin = trunc_int(static_cast<double>(y) + 0.25 - static_cast<double>(half_size));
    const int xmax = wrap_add(xmin, trunc_int(size)), ymax = wrap_add(ymin, trunc_int(size));
    for (int py = ymin; py < ymax; ++py)
        for (int px = xmin; px < xmax; ++px) shade_softpipe(dc, at, cache, px, py);
}

} // namespace ffshim::raster
