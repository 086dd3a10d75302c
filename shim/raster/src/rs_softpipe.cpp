// softpipe's triangle setup and rasterization (Mesa 22.3 sp_setup.c, tgsi_exec.c
// eval_*_coef, sp_fs_exec.c setup_pos_vector, sp_quad_depth_test.c): vertices sorted by y, float
// scanline edges with ceil/truncate (pixels on top and right edges are included), attribute
// plane equations from vmin, evaluated per 2x2 quad by increments.
#include "rs_internal.h"
#include "rs_texture_softpipe.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace ffshim::raster {

namespace {

struct Edge {
    float dx, dy, dxdy, sx;
    float sy;
    int lines;
};

struct Coef {
    float a0, dadx, dady;
};

struct Tri {
    const ClipVertex *vmin, *vmid, *vmax;
    Edge emaj, etop, ebot;
    float oneoverarea;
};

constexpr float kPixelOffset = 0.5f;

// tri_linear_coeff: v = (vmin, vmid, vmax) values.
Coef linear_coef(const Tri& t, float vmin, float vmid, float vmax) {
    const float botda = vmid - vmin;
    const float majda = vmax - vmin;
    const float a = t.ebot.dy * majda - botda * t.emaj.dy;
    const float b = t.emaj.dx * botda - majda * t.ebot.dx;
    Coef c;
    c.dadx = a * t.oneoverarea;
    c.dady = b * t.oneoverarea;
    c.a0 = vmin - (c.dadx * (t.vmin->win.x - kPixelOffset) + c.dady * (t.vmin->win.y - kPixelOffset));
    return c;
}

void init_edge(Edge& e, float x_start, float y_start, float y_end) {
    e.sy = std::ceil(y_start);
    e.lines = static_cast<int>(std::ceil(y_end - e.sy));
    e.dxdy = e.dy != 0.0f ? e.dx / e.dy : 0.0f;
    e.sx = x_start + (e.sy - y_start) * e.dxdy;
}

constexpr int kChunk = 64; // pixels of one row span shaded together

struct SpanOut {
    std::uint32_t z24[kChunk];
    float col[4][kChunk];
    std::uint8_t u8[4][kChunk];
};

// Pixels x .. x + 3 of row y in SSE lanes: a coefficient at each, the scalar at_pixel's operations in its order.
struct Lanes4 {
    __m128 fqx, fqy, odd;
    bool lower;
    Lanes4(int x, int y) : fqy(_mm_set1_ps(static_cast<float>(y & ~1))), lower((y & 1) != 0) {
        const __m128i xi = _mm_add_epi32(_mm_set1_epi32(x), _mm_setr_epi32(0, 1, 2, 3));
        fqx = _mm_cvtepi32_ps(_mm_and_si128(xi, _mm_set1_epi32(~1)));
        odd = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(xi, _mm_set1_epi32(1)), _mm_set1_epi32(1)));
    }
    __m128 at(const Coef& c) const {
        const __m128 dadx = _mm_set1_ps(c.dadx);
        __m128 a = _mm_add_ps(_mm_add_ps(_mm_set1_ps(c.a0), _mm_mul_ps(dadx, fqx)), _mm_mul_ps(_mm_set1_ps(c.dady), fqy));
        a = _mm_or_ps(_mm_and_ps(odd, _mm_add_ps(a, dadx)), _mm_andnot_ps(odd, a));
        if (lower) a = _mm_add_ps(a, _mm_set1_ps(c.dady));
        return a;
    }
};

// convert_quad_depth in lanes: (unsigned)clamp(z * (2^24 - 1), 0, 2^24 - 1), where minps(hi, v) is hi < v ? hi : v
// and maxps(t, 0) gives 0 for NaN and -0 as the scalar conversion does.
__m128i depth_lanes(__m128 z) {
    const __m128 k24 = _mm_set1_ps(16777215.0f);
    return _mm_cvttps_epi32(_mm_max_ps(_mm_min_ps(k24, _mm_mul_ps(z, k24)), _mm_setzero_ps()));
}

// The smooth-shaded (not flat, no fragment shader) span x0..x0+n-1 of row y in SSE2 lanes, each
// lane doing the scalar code's operations in its order (lanes past n are computed and ignored):
// at() = ((a0 + dadx*qx) + dady*qy) [+ dadx if x odd] [+ dady if y odd]; colour = at(c) / at(w);
// depth = (unsigned)clamp(at(z) * (2^24 - 1), 0, 2^24 - 1), where minps(hi, v) is hi < v ? hi : v and
// maxps(t, 0) gives 0 for NaN and -0 as the scalar conversion does; for rgba8 the clamp to [0,1]
// (NaN -> 0) and float_to_ubyte, whose magic-number form is exact at 0 and 1 as well.
// The rgba8 store's conversion in lanes: the clamp to [0,1] (NaN -> 0) and float_to_ubyte, whose magic-number form is
// exact at 0 and 1 as well; the four lanes' bytes in order.
std::int32_t unorm8_lanes(__m128 c) {
    const __m128 f = _mm_max_ps(_mm_min_ps(_mm_set1_ps(1.0f), c), _mm_setzero_ps());
    const __m128i bits = _mm_and_si128(
        _mm_castps_si128(_mm_add_ps(_mm_mul_ps(f, _mm_set1_ps(255.0f / 256.0f)), _mm_set1_ps(32768.0f))),
        _mm_set1_epi32(0xff));
    return _mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(bits, bits), _mm_setzero_si128()));
}

void smooth_span_sse2(const Coef& cz, const Coef& cw, const Coef (&cc)[2][4], int nsets, int x0,
                      int n, int y, bool rgba8, SpanOut& o) {
    for (int j = 0; j < n; j += 4) {
        const Lanes4 lanes(x0 + j, y);
        auto at = [&](const Coef& c) { return lanes.at(c); };
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o.z24 + j), depth_lanes(at(cz)));
        const __m128 w = at(cw);
        __m128 c[4];
        for (int ch = 0; ch < 4; ++ch) c[ch] = _mm_div_ps(at(cc[0][ch]), w);
        if (nsets > 1)
            for (int ch = 0; ch < 3; ++ch) c[ch] = _mm_add_ps(c[ch], _mm_div_ps(at(cc[1][ch]), w));
        for (int ch = 0; ch < 4; ++ch) {
            _mm_storeu_ps(o.col[ch] + j, c[ch]);
            if (!rgba8) continue;
            const std::int32_t bytes = unorm8_lanes(c[ch]);
            __builtin_memcpy(o.u8[ch] + j, &bytes, 4);
        }
    }
}

// Issue 20: the texture coordinates of the four fragments of the quad at (qx, qy), both even (fragment k at
// (qx + (k & 1), qy + (k >> 1))), in SSE lanes, fragment k in lane k: each coefficient at the quad's origin as
// ((a0 + dadx qx) + dady qy), plus dadx for the right column, plus dady for the lower row, then s/w, t/w and q/w
// over w, and s and t over q, the scalar code's operations in its order.
void quad_texcoords_sse2(const Coef& cw, const Coef (&ct)[3], int qx, int qy, float s[4], float t[4]) {
    const float fx = static_cast<float>(qx), fy = static_cast<float>(qy);
    const __m128 right = _mm_castsi128_ps(_mm_setr_epi32(0, -1, 0, -1));
    const __m128 lower = _mm_castsi128_ps(_mm_setr_epi32(0, 0, -1, -1));
    auto at = [&](const Coef& c) {
        __m128 a = _mm_set1_ps(c.a0 + c.dadx * fx + c.dady * fy);
        a = _mm_or_ps(_mm_and_ps(right, _mm_add_ps(a, _mm_set1_ps(c.dadx))), _mm_andnot_ps(right, a));
        a = _mm_or_ps(_mm_and_ps(lower, _mm_add_ps(a, _mm_set1_ps(c.dady))), _mm_andnot_ps(lower, a));
        return a;
    };
    const __m128 w = at(cw);
    const __m128 q = _mm_div_ps(at(ct[2]), w); // the projector: one division by q (measured)
    _mm_storeu_ps(s, _mm_div_ps(_mm_div_ps(at(ct[0]), w), q));
    _mm_storeu_ps(t, _mm_div_ps(_mm_div_ps(at(ct[1]), w), q));
}

// Issue 20: a quad's fragments' texture coordinates and its level of detail, kept for the quad's other row: entry
// (qx - the clip rectangle's even left) / 2 of the thread's table, valid for the triangle numbered `triangle` at row
// pair qy.
struct QuadSample {
    std::uint64_t triangle = 0;
    int qy = 0;
    float s[4], t[4], lod;
};
thread_local std::vector<QuadSample> quad_samples;
thread_local std::uint64_t textured_triangles = 0; // numbers each textured triangle this thread sets up, from 1

} // namespace

void setup_triangle_softpipe(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1,
                             const ClipVertex& v2) {
    // calc_det: e = v0 - v2, f = v1 - v2, det = ex*fy - ey*fx (window y down).
    const float ex = v0.win.x - v2.win.x, ey = v0.win.y - v2.win.y;
    const float fx = v1.win.x - v2.win.x, fy = v1.win.y - v2.win.y;
    const float det = ex * fy - ey * fx;
    if (det == 0.0f) return; // draw's cull stage drops zero-area triangles (and 1/area is inf)
    // det < 0 in y-down window space is counter-clockwise in GL's y-up window space.
    const bool front = is_front(dc.state, det < 0.0f);

    Tri t;
    {
        const float y0 = v0.win.y, y1 = v1.win.y, y2 = v2.win.y;
        if (y0 <= y1) {
            if (y1 <= y2) t = {&v0, &v1, &v2, {}, {}, {}, 0};
            else if (y2 <= y0) t = {&v2, &v0, &v1, {}, {}, {}, 0};
            else t = {&v0, &v2, &v1, {}, {}, {}, 0};
        } else {
            if (y0 <= y2) t = {&v1, &v0, &v2, {}, {}, {}, 0};
            else if (y2 <= y1) t = {&v2, &v1, &v0, {}, {}, {}, 0};
            else t = {&v1, &v2, &v0, {}, {}, {}, 0};
        }
    }
    t.ebot.dx = t.vmid->win.x - t.vmin->win.x;
    t.ebot.dy = t.vmid->win.y - t.vmin->win.y;
    t.emaj.dx = t.vmax->win.x - t.vmin->win.x;
    t.emaj.dy = t.vmax->win.y - t.vmin->win.y;
    t.etop.dx = t.vmax->win.x - t.vmid->win.x;
    t.etop.dy = t.vmax->win.y - t.vmid->win.y;
    const float area = t.emaj.dx * t.ebot.dy - t.ebot.dx * t.emaj.dy;
    t.oneoverarea = 1.0f / area;
    if (!std::isfinite(t.oneoverarea)) return;
    if (is_culled(dc.state, front)) return;

    // Coefficients (setup_tri_coefficients).
    const Coef cz = linear_coef(t, t.vmin->win.z, t.vmid->win.z, t.vmax->win.z);
    const Coef cw = linear_coef(t, t.vmin->win.w, t.vmid->win.w, t.vmax->win.w);
    const FragmentShader* fragment = dc.state.fragment;
    const int face = (dc.state.two_side && !front && !fragment) ? 1 : 0; // draw's twoside stage
    const int nsets = (dc.state.color_sum && !fragment) ? 2 : 1;
    const bool flatshade = constant_color(dc.state);
    Coef cc[2][4];
    for (int k = 0; k < nsets && !flatshade && !fragment; ++k) {
        for (int ch = 0; ch < 4; ++ch) {
            // tri_persp_coeff: premultiply by 1/w.
            const float mina = t.vmin->color[face][k][ch] * t.vmin->win.w;
            const float mida = t.vmid->color[face][k][ch] * t.vmid->win.w;
            const float maxa = t.vmax->color[face][k][ch] * t.vmax->win.w;
            cc[k][ch] = linear_coef(t, mina, mida, maxa);
        }
    }
    const ClipVertex& provoking = v2;
    // Per-pixel lighting's varyings: perspective-correct like the colours (tri_persp_coeff).
    Coef cv[kVaryings];
    if (fragment)
        for (int k = 0; k < kVaryings; ++k)
            cv[k] = linear_coef(t, t.vmin->varying[k] * t.vmin->win.w, t.vmid->varying[k] * t.vmid->win.w,
                                t.vmax->varying[k] * t.vmax->win.w);

    // Issue 17: the fog coordinate, perspective-correct like the colours (tri_persp_coeff).
    Coef cf{};
    if (dc.fog.enabled)
        cf = linear_coef(t, t.vmin->fog * t.vmin->win.w, t.vmid->fog * t.vmid->win.w, t.vmax->fog * t.vmax->win.w);

    // Issue 19: the texture coordinate's s, t and q, perspective-correct like the colours (tri_persp_coeff).
    // Issue 20: an environment whose result is the primary colour itself (GL_DECAL of a format without colour) draws
    // as an untextured triangle: the same colour in every bit, without the texture's coordinates.
    const TextureObject* texture =
        fragment || (dc.state.texture && tex_env_keeps_color_softpipe(dc.state.tex_env, dc.state.texture->base_format))
            ? nullptr
            : dc.state.texture;
    Coef ct[3]{};
    if (texture)
        for (int k = 0; k < 3; ++k) {
            const int c = k == 2 ? 3 : k;
            ct[k] = linear_coef(t, t.vmin->texcoord[c] * t.vmin->win.w, t.vmid->texcoord[c] * t.vmid->win.w,
                                t.vmax->texcoord[c] * t.vmax->win.w);
        }

    // Edges (setup_tri_edges): x shifted by +offset, y by -offset.
    const float vmin_x = t.vmin->win.x + kPixelOffset, vmid_x = t.vmid->win.x + kPixelOffset;
    const float vmin_y = t.vmin->win.y - kPixelOffset, vmid_y = t.vmid->win.y - kPixelOffset;
    const float vmax_y = t.vmax->win.y - kPixelOffset;
    init_edge(t.emaj, vmin_x, vmin_y, vmax_y);
    init_edge(t.etop, vmid_x, vmid_y, vmax_y);
    init_edge(t.ebot, vmin_x, vmin_y, vmid_y);

    // A coefficient at pixel (x, y): from its quad's origin (even x, even y), then the pixel's place in the quad.
    auto at_pixel = [](const Coef& c, int x, int y) {
        float a = c.a0 + c.dadx * static_cast<float>(x & ~1) + c.dady * static_cast<float>(y & ~1);
        if (x & 1) a = a + c.dadx;
        if (y & 1) a = a + c.dady;
        return a;
    };
    // Per-pixel lighting's fragment: lit, the fragment shader's colour for this pixel (shaded a span at a time by
    // shade_lit). Issue 20: without the alpha test and stipple (which read the colour), the stencil and depth tests
    // come first and a fragment that fails them is not shaded (its colour would not be written; the tests do not
    // read it).
    auto shade = [&](int x, int y, const glm::vec4* lit) {
        auto at = [&](const Coef& c) { return at_pixel(c, x, y); };
        // convert_quad_depth: (unsigned)(z * (2^24 - 1)), truncating.
        float zs = at(cz) * 16777215.0f;
        zs = std::clamp(zs, 0.0f, 16777215.0f);
        const auto z24 = static_cast<std::uint32_t>(zs);
        const bool tests_first = !dc.ops.kills;
        const std::size_t index = pixel_index(dc.ops, x, y);
        if (tests_first && !fragment_tests(dc.ops, index, z24)) return;
        glm::vec4 out = *lit;
        // Issue 17: fog, on the fragment shader's final colour (rs_fog.cpp).
        if (dc.fog.enabled) [[unlikely]] {
            const float fogc = at(cf) / at(cw);
            float* const rgb[3] = {&out.r, &out.g, &out.b};
            apply_fog(dc.fog, &fogc, 1, rgb);
        }
        if (tests_first)
            store_fragment(dc, index, out);
        else
            write_fragment(dc, x, y, z24, out);
    };

    // Per-pixel lighting: the span's varyings, each fragment's as the scalar path had them (at(v) / at(w), softpipe's
    // perspective-correct interpolation), shaded together by shade_span (eight lanes where the CPU has AVX2 and
    // FMA: the scalar program's bits), then each fragment written as shade() writes it.
    auto shade_lit = [&](int x0, int n, int y) {
        alignas(32) float var[kVaryings][kChunk];
        alignas(32) float col[4][kChunk];
        for (int j = 0; j < n; ++j) {
            const int x = x0 + j;
            const float w = at_pixel(cw, x, y);
            for (int k = 0; k < kVaryings; ++k) var[k][j] = at_pixel(cv[k], x, y) / w;
        }
        const int padded = (n + 7) & ~7; // shade_span may read and write up to the next multiple of eight
        for (int k = 0; k < kVaryings; ++k)
            for (int j = n; j < padded; ++j) var[k][j] = var[k][n - 1];
        const float* varying[kVaryings];
        for (int k = 0; k < kVaryings; ++k) varying[k] = var[k];
        float* const rgba[4] = {col[0], col[1], col[2], col[3]};
        fragment->shade_span(varying, n, front, rgba);
        for (int j = 0; j < n; ++j) {
            const glm::vec4 lit(col[0][j], col[1][j], col[2][j], col[3][j]);
            shade(x0 + j, y, &lit);
        }
    };
    static_assert(kChunk % 8 == 0, "shade_span's arrays hold a multiple of eight");

    const bool smooth = !fragment && !flatshade && !dc.fog.enabled && !texture;
    auto shade_smooth = [&](int x0, int n, int y) {
        SpanOut o;
        const FragmentOps& ops = dc.ops;
        smooth_span_sse2(cz, cw, cc, nsets, x0, n, y, ops.rgba8, o);
        const std::size_t i0 = pixel_index(ops, x0, y);
        const std::uint8_t* const planes[4] = {o.u8[0], o.u8[1], o.u8[2], o.u8[3]};
        if (write_span_rgba8(ops, i0, n, o.z24, planes)) return;
        for (int j = 0; j < n; ++j) {
            const std::size_t i = i0 + static_cast<std::size_t>(j);
            if (ops.kills && !fragment_survives(ops, x0 + j, y, o.col[3][j])) continue; // issue 17
            if (!fragment_tests(ops, i, o.z24[j])) continue;
            if (ops.tile) [[unlikely]] { // issue 17, blending: softpipe over unorm8, through its float tiles
                const float src[4] = {o.col[0][j], o.col[1][j], o.col[2][j], o.col[3][j]};
                ops.blend ? blend_rgba8_softpipe(ops, i, src) : store_tile_softpipe(ops, i, src);
            } else if (ops.rgba8) {
                const std::uint8_t rgba[4] = {o.u8[0][j], o.u8[1][j], o.u8[2][j], o.u8[3][j]};
                store_rgba8(ops, i, rgba);
            } else {
                const float rgba[4] = {o.col[0][j], o.col[1][j], o.col[2][j], o.col[3][j]};
                store_rgba32f(ops, i, rgba);
            }
        }
    };

    // Issue 20: softpipe's sampler prepared once for the triangle; each quad's fragments' coordinates and level of
    // detail computed once for the triangle (QuadSample), for both of its rows. Each fragment's texel is filtered from
    // its own coordinates and its quad's level of detail alone, so only the fragments shaded are filtered.
    std::optional<SamplerSoftpipe> sampler;
    const int quad_x0 = dc.clip_x0 & ~1; // the quads' first column
    std::uint64_t triangle = 0;
    if (texture) {
        sampler.emplace(*texture, dc.state.tex_env);
        triangle = ++textured_triangles;
        const auto columns = static_cast<std::size_t>((dc.clip_x1 - quad_x0) / 2 + 1);
        if (quad_samples.size() < columns) quad_samples.resize(columns);
    }
    // Issue 20: a span of flat, fogged or textured fragments (no fragment shader). Its depths, colours
    // (at(c) / at(w)) and fog coordinates (at(f) / at(w)) in SSE lanes, the scalar operations lane by lane (Lanes4);
    // without the alpha test and stipple (which read the colour), the stencil and depth tests first, and only the
    // fragments that pass them shaded (their colours would not be written; the tests do not read them): each one's
    // texel, the texture environment on its primary colour (in lanes, tex_env_softpipe_planes), the secondary colour
    // added, fog, and the colour written.
    auto shade_span = [&](int x0, int n, int y) {
        alignas(16) std::uint32_t z24[kChunk];
        alignas(16) float col[2][4][kChunk];
        alignas(16) float fogc[kChunk];
        for (int j = 0; j < n; j += 4) {
            const Lanes4 lanes(x0 + j, y);
            _mm_store_si128(reinterpret_cast<__m128i*>(z24 + j), depth_lanes(lanes.at(cz)));
            if (!flatshade) {
                const __m128 w = lanes.at(cw);
                for (int k = 0; k < nsets; ++k)
                    for (int ch = 0; ch < 4; ++ch) _mm_store_ps(col[k][ch] + j, _mm_div_ps(lanes.at(cc[k][ch]), w));
            }
            if (dc.fog.enabled) _mm_store_ps(fogc + j, _mm_div_ps(lanes.at(cf), lanes.at(cw)));
        }
        const FragmentOps& ops = dc.ops;
        const std::size_t i0 = pixel_index(ops, x0, y);
        const bool tests_first = !ops.kills;
        int shaded[kChunk];
        int m = 0;
        for (int j = 0; j < n; ++j)
            if (!tests_first || fragment_tests(ops, i0 + static_cast<std::size_t>(j), z24[j])) shaded[m++] = j;
        if (m == 0) return;
        // The shaded fragments' values, packed: fragment k of them is the span's shaded[k].
        alignas(16) float prim[4][kChunk], sec[3][kChunk], texel[4][kChunk], fog[kChunk];
        for (int k = 0; k < m; ++k) {
            const int j = shaded[k];
            for (int ch = 0; ch < 4; ++ch) prim[ch][k] = flatshade ? provoking.color[face][0][ch] : col[0][ch][j];
            if (nsets > 1)
                for (int ch = 0; ch < 3; ++ch) sec[ch][k] = flatshade ? provoking.color[face][1][ch] : col[1][ch][j];
            if (dc.fog.enabled) fog[k] = fogc[j];
        }
        // Issue 19: the quad's texture coordinates (each of its four fragments' s/w, t/w, q/w over w, then over q),
        // sampled by softpipe's sampler, the texel combined with the primary colour; the colour sum after.
        if (texture) {
            const int padded = (m + 3) & ~3; // the planes' lanes past m: zeros, computed and ignored
            alignas(16) float lod[kChunk], s[kChunk], t[kChunk];
            for (int k = 0; k < m; ++k) {
                const int x = x0 + shaded[k];
                const int qx = x & ~1, qy = y & ~1;
                QuadSample& quad = quad_samples[static_cast<std::size_t>((qx - quad_x0) / 2)];
                if (quad.triangle != triangle || quad.qy != qy) {
                    quad_texcoords_sse2(cw, ct, qx, qy, quad.s, quad.t);
                    quad.lod = sampler->lod(quad.s, quad.t);
                    quad.triangle = triangle, quad.qy = qy;
                }
                const int q = (x & 1) + (y & 1) * 2;
                lod[k] = quad.lod, s[k] = quad.s[q], t[k] = quad.t[q];
            }
            float* const t_out[4] = {texel[0], texel[1], texel[2], texel[3]};
            sampler->texels(m, lod, s, t, t_out);
            for (int k = m; k < padded; ++k)
                for (int ch = 0; ch < 4; ++ch) prim[ch][k] = texel[ch][k] = 0.0f;
            const float* const c_in[4] = {prim[0], prim[1], prim[2], prim[3]};
            const float* const t_in[4] = {texel[0], texel[1], texel[2], texel[3]};
            float* const c_out[4] = {prim[0], prim[1], prim[2], prim[3]};
            tex_env_softpipe_planes(dc.state.tex_env, texture->base_format, padded, c_in, t_in, c_out);
        }
        if (nsets > 1)
            for (int ch = 0; ch < 3; ++ch)
                for (int k = 0; k < m; ++k) prim[ch][k] = prim[ch][k] + sec[ch][k];
        // Issue 17: fog, on the fragment shader's final colour (rs_fog.cpp).
        if (dc.fog.enabled) [[unlikely]] {
            float* const rgb[3] = {prim[0], prim[1], prim[2]};
            apply_fog(dc.fog, fog, m, rgb);
        }
        if (tests_first && ops.rgba8 && !ops.tile) {
            // store_fragment's rgba8 store, its conversion in lanes (unorm8_lanes) over the planes padded to four.
            alignas(16) std::uint8_t u8[4][kChunk];
            const int padded = (m + 3) & ~3;
            for (int k = m; k < padded; ++k)
                for (int ch = 0; ch < 4; ++ch) prim[ch][k] = 0.0f;
            for (int ch = 0; ch < 4; ++ch)
                for (int k = 0; k < padded; k += 4) {
                    const std::int32_t bytes = unorm8_lanes(_mm_load_ps(prim[ch] + k));
                    __builtin_memcpy(u8[ch] + k, &bytes, 4);
                }
            for (int k = 0; k < m; ++k) {
                const std::uint8_t rgba[4] = {u8[0][k], u8[1][k], u8[2][k], u8[3][k]};
                store_rgba8(ops, i0 + static_cast<std::size_t>(shaded[k]), rgba);
            }
            return;
        }
        for (int k = 0; k < m; ++k) {
            const int j = shaded[k];
            const glm::vec4 out(prim[0][k], prim[1][k], prim[2][k], prim[3][k]);
            if (tests_first)
                store_fragment(dc, i0 + static_cast<std::size_t>(j), out);
            else
                write_fragment(dc, x0 + j, y, z24[j], out);
        }
    };

    const int minx = dc.clip_x0, maxx = dc.clip_x1, miny = dc.clip_y0, maxy = dc.clip_y1;
    auto subtriangle = [&](Edge& eleft, Edge& eright, int lines) {
        const int sy = static_cast<int>(eleft.sy);
        int start_y = std::max(sy, miny) - sy;
        int finish_y = std::min(sy + lines, maxy) - sy;
        for (int y = start_y; y < finish_y; ++y) {
            int left = static_cast<int>(eleft.sx + static_cast<float>(y) * eleft.dxdy);
            int right = static_cast<int>(eright.sx + static_cast<float>(y) * eright.dxdy);
            left = std::max(left, minx);
            right = std::min(right, maxx);
            if (smooth) {
                for (int x0 = left; x0 < right; x0 += kChunk) shade_smooth(x0, std::min(kChunk, right - x0), sy + y);
            } else if (fragment) {
                for (int x0 = left; x0 < right; x0 += kChunk) shade_lit(x0, std::min(kChunk, right - x0), sy + y);
            } else {
                for (int x0 = left; x0 < right; x0 += kChunk) shade_span(x0, std::min(kChunk, right - x0), sy + y);
            }
        }
        eleft.sx += static_cast<float>(lines) * eleft.dxdy;
        eright.sx += static_cast<float>(lines) * eright.dxdy;
        eleft.sy += static_cast<float>(lines);
        eright.sy += static_cast<float>(lines);
    };
    if (t.oneoverarea < 0.0f) {
        subtriangle(t.emaj, t.ebot, t.ebot.lines);
        subtriangle(t.emaj, t.etop, t.etop.lines);
    } else {
        subtriangle(t.ebot, t.emaj, t.ebot.lines);
        subtriangle(t.etop, t.emaj, t.etop.lines);
    }
}

} // namespace ffshim::raster
