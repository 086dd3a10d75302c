// Primitive assembly, view-volume clipping and the viewport transform: what Mesa's gallium draw
// module does between the vertex shader and the driver's triangle setup.
#include "rs_internal.h"
#include "rs_lines.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace ffshim::raster {

ViewportXform viewport_xform(const Viewport& vp, int fb_height) {
    // _mesa_get_viewport_xform (floats, depth in double), then st_atom_viewport.c flips y for a
    // window-system framebuffer (Y_0_TOP): scale.y = -scale.y, translate.y = fb_height - translate.y.
    ViewportXform x{};
    const float half_width = 0.5f * static_cast<float>(vp.width);
    const float half_height = 0.5f * static_cast<float>(vp.height);
    x.scale[0] = half_width;
    x.translate[0] = half_width + static_cast<float>(vp.x);
    x.scale[1] = -half_height;
    x.translate[1] = static_cast<float>(fb_height) - (half_height + static_cast<float>(vp.y));
    const double n = vp.near_z, f = vp.far_z;
    x.scale[2] = static_cast<float>(0.5 * (f - n));
    x.translate[2] = static_cast<float>(0.5 * (n + f));
    return x;
}

namespace {

// draw's clip planes in plane-index order (draw_context.c): dot4(clip, plane) < 0 is outside.
constexpr float kPlanes[6][4] = {
    {-1, 0, 0, 1}, {1, 0, 0, 1}, {0, -1, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0, 0, -1, 1},
};

float dot4(const glm::vec4& a, const float* b) {
    // Left to right, unfused (Mesa's C is compiled without FMA for x86-64 baseline).
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

[[gnu::always_inline]] inline unsigned compute_clipmask(const glm::vec4& c) {
    // draw_llvm.c generate_clipmask (and draw_cliptest_tmp.h): strict comparisons.
    unsigned m = 0;
    if (c.x > c.w) m |= 1u << 0;
    if (-c.w > c.x) m |= 1u << 1;
    if (c.y > c.w) m |= 1u << 2;
    if (-c.w > c.y) m |= 1u << 3;
    if (0.0f > c.z + c.w) m |= 1u << 4;
    if (c.z > c.w) m |= 1u << 5;
    return m;
}

// Window coordinates of a vertex the vertex shader emitted. llvmpipe (draw_llvm.c
// generate_viewport): oow = 1/w, ndc = x * oow, win = fmuladd(ndc, scale, translate), fused on
// FMA CPUs. softpipe (draw_cliptest_tmp.h, C): x * oow * scale + translate, unfused.
template <bool Fused>
[[gnu::always_inline]] inline glm::vec4 window_from_clip(const glm::vec4& c, const ViewportXform& x) {
    const float oow = 1.0f / c.w;
    glm::vec4 w;
    for (int i = 0; i < 3; ++i) {
        const float ndc = c[i] * oow;
        if constexpr (Fused)
            w[i] = __builtin_fmaf(ndc, x.scale[i], x.translate[i]);
        else
            w[i] = ndc * x.scale[i] + x.translate[i];
    }
    w[3] = oow;
    return w;
}

// draw_pipe_clip.c interp(): out + t * (in - out) for every attribute; the new vertex's window
// position is computed in C (unfused): pos * oow * scale + translate.
ClipVertex clip_interp(float t, const ClipVertex& out, const ClipVertex& in, const ViewportXform& x) {
    ClipVertex v;
    auto lerp = [t](const glm::vec4& o, const glm::vec4& i) {
        glm::vec4 r;
        for (int k = 0; k < 4; ++k) r[k] = o[k] + t * (i[k] - o[k]); // LINTERP
        return r;
    };
    v.clip = lerp(out.clip, in.clip);
    const float oow = 1.0f / v.clip[3];
    for (int i = 0; i < 3; ++i) v.win[i] = v.clip[i] * oow * x.scale[i] + x.translate[i];
    v.win[3] = oow;
    for (int f = 0; f < 2; ++f)
        for (int w = 0; w < 2; ++w) v.color[f][w] = lerp(out.color[f][w], in.color[f][w]);
    for (int k = 0; k < kVaryings; ++k) v.varying[k] = out.varying[k] + t * (in.varying[k] - out.varying[k]);
    v.fog = out.fog + t * (in.fog - out.fog); // issue 17
    v.texcoord = lerp(out.texcoord, in.texcoord); // issue 19
    v.clipmask = 0;
    return v;
}

void emit(const DrawContext& dc, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    dc.setup(dc, a, b, c);
}

bool is_inf_or_nan(float x) { return !std::isfinite(x); }

// Plane `plane` of the draw module's list: the six of the view volume, then the user clip planes (draw->plane[6 + i]).
const float* clip_plane(const DrawContext& dc, int plane) {
    return plane < 6 ? kPlanes[plane] : dc.state.user_planes[plane - 6];
}

// The user clip planes' bits (6 + i) of the vertices' clip masks. llvmpipe (draw_llvm.c generate_clipmask):
// sum = plane.x * x, then fmuladd(plane.y, y, sum), z, w, outside where 0 > sum compared unordered (lp_build_compare:
// a NaN distance is outside); the multiply-adds fused on FMA CPUs. softpipe: the same sum left to right unfused, and
// a NaN distance outside too (measured: a plane whose clip-space coefficient overflows to inf gives 0·inf = NaN at
// x = 0, and both drivers drop the triangles touching it; docs/mesa-facts.md, "User clip planes"). The clipper
// (draw_pipe_clip.c) recomputes the distance with its C dot4 either way (clip_triangle) and drops a primitive with a
// distance that is not finite.
template <bool Fused>
void user_clipmask(ClipVertex* v, std::size_t n, const RasterState& st) {
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec4& c = v[i].clip;
        unsigned m = 0;
        for (unsigned planes = st.user_clip; planes; planes &= planes - 1) {
            const int p = __builtin_ctz(planes);
            const float* q = st.user_planes[p];
            float sum;
            if constexpr (Fused) {
                sum = q[0] * c[0];
                sum = __builtin_fmaf(q[1], c[1], sum);
                sum = __builtin_fmaf(q[2], c[2], sum);
                sum = __builtin_fmaf(q[3], c[3], sum);
            } else {
                sum = q[0] * c[0] + q[1] * c[1] + q[2] * c[2] + q[3] * c[3];
            }
            if (!(sum >= 0.0f)) m |= 1u << (6 + p);
        }
        v[i].clipmask |= m;
    }
}
[[gnu::target("avx2,fma")]] void user_clipmask_fma(ClipVertex* v, std::size_t n, const RasterState& st) {
    user_clipmask<true>(v, n, st);
}
// user_clipmask in the draw's arithmetic (fused: llvmpipe's with FMA); nothing without user clip planes.
void add_user_clipmask(ClipVertex* v, std::size_t n, const RasterState& st, const Arithmetic& arithmetic, bool fused) {
    if (!st.user_clip) return;
    if (!fused)
        user_clipmask<false>(v, n, st);
    else if (arithmetic.cpu.avx2_fma())
        user_clipmask_fma(v, n, st);
    else
        user_clipmask<true>(v, n, st);
}

// A clipped polygon on the stack, its vertices not constructed until written (no allocation, no initialising
// per clipped triangle). A plane adds at most one vertex to a convex polygon (3 + 6 from a triangle), and the
// loop closes it with a copy of its first; there is room for twice that, and a polygon that rounding would
// grow past it is dropped.
struct Polygon {
    static constexpr std::size_t kRoom = 2 * (3 + 6) + 1;
    union Slots {
        Slots() {}
        ClipVertex v[kRoom];
    } slots;
    // Unfilled faces only (clip_triangle<true>): whether the polygon's edge from vertex i to vertex i + 1 is drawn
    // (in GL_POINT mode: whether vertex i is).
    bool edge[kRoom];
    std::size_t n = 0;
    bool overflow = false;
    std::size_t size() const { return n; }
    void push_back(const ClipVertex& x) {
        if (n == kRoom) {
            overflow = true;
            return;
        }
        std::memcpy(static_cast<void*>(&slots.v[n++]), &x, sizeof x);
    }
    void push_back(const ClipVertex& x, bool e) {
        if (n < kRoom) edge[n] = e;
        push_back(x);
    }
    ClipVertex& operator[](std::size_t i) { return slots.v[i]; }
};

// The primitive flags (PipelineDraw::flags) of an unfilled face's triangles.
enum : unsigned { kEdge0 = 1, kEdge1 = 2, kEdge2 = 4, kEdgeAll = 7, kResetStipple = 8 };

// draw_pipe_clip.c do_clip_tri: Sutherland-Hodgman against each plane of the combined mask in
// plane-index order, then a fan (i-1, i, 0) whose vertex 0 carries the provoking vertex's
// colours when flat shading.
//
// Edges (unfilled faces: `flags` is the PipelineDraw's, the triangle's primitive flags on entry): the clipper keeps
// one flag per polygon vertex, whether the edge from it to the next vertex is drawn (and in GL_POINT mode the vertex
// itself), and sets each fan triangle's flags from them (docs/mesa-facts.md, "Polygon mode and offset"). Mesa holds
// two flags per vertex, the polygon's edge flag and the vertex header's, and the unfilled stage draws an edge where
// both are set; the shim keeps their conjunction, which is what every rule below reads. A vertex kept keeps its flag;
// a vertex made where the polygon leaves through a view-volume plane starts an edge along that plane, not drawn, and
// one made at a user clip plane an edge that is drawn; a vertex made where the polygon comes back in starts the rest
// of the edge it cuts, and takes the flag of the outside vertex that edge starts from. The fan then draws, per
// triangle (i-1, i, 0) with the last vertex provoking: edge 0 the polygon's edge i-1 -> i, edge 1 its closing edge
// n-1 -> 0 on the last triangle only, edge 2 its edge 0 -> 1 on the first only, and the line stipple restarts at the
// first (measured: test_shim_polymode, "An unfilled floor through the near plane ...", and the tests after it).
// shim:spec: GL 2.1 §2.12 flags every edge that clipping introduces as a boundary edge, so there an edge along any
// plane is drawn.
template <bool Edges>
void clip_triangle(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2,
                   unsigned clipmask, unsigned* flags) {
    Polygon polygons[2];
    std::size_t slot = 0; // feedback: Mesa's temporary vertices used so far
    Polygon* in = &polygons[0];
    Polygon* out = &polygons[1];
    if constexpr (Edges) {
        in->push_back(v0, (*flags & kEdge0) != 0);
        in->push_back(v1, (*flags & kEdge1) != 0);
        in->push_back(v2, (*flags & kEdge2) != 0);
    } else {
        in->push_back(v0);
        in->push_back(v1);
        in->push_back(v2);
    }
    // shim:spec draws the edges along the view volume's planes too.
    [[maybe_unused]] const bool view_edges = Edges && dc.arithmetic.profile == Profile::spec;
    while (clipmask && in->size() >= 3) {
        const int plane = __builtin_ctz(clipmask);
        clipmask &= ~(1u << plane);
        out->n = 0;
        const std::size_t n = in->size();
        if constexpr (Edges) in->push_back((*in)[0], in->edge[0]);
        else in->push_back((*in)[0]);
        if (in->overflow) return;
        const ClipVertex* prev = &(*in)[0];
        float dp_prev = dot4(prev->clip, clip_plane(dc, plane));
        if (is_inf_or_nan(dp_prev)) return;
        // The flag of a vertex made where the polygon leaves through this plane.
        [[maybe_unused]] const bool leaving_edge = plane >= 6 || view_edges;
        for (std::size_t i = 1; i <= n; ++i) {
            const ClipVertex* cur = &(*in)[i];
            const float dp = dot4(cur->clip, clip_plane(dc, plane));
            if (is_inf_or_nan(dp)) return; // draw discards the whole primitive
            [[maybe_unused]] bool edge_prev = false;
            if constexpr (Edges) edge_prev = in->edge[i - 1];
            bool different_sign;
            if (dp_prev >= 0.0f) {
                if constexpr (Edges) out->push_back(*prev, edge_prev);
                else out->push_back(*prev);
                different_sign = dp < 0.0f;
            } else {
                different_sign = !(dp < 0.0f);
            }
            if (different_sign) {
                // Interpolate from the vertex nearer the plane (the smaller |t|), so that t stays
                // small: draw_pipe_clip.c as of Mesa 22.x.
                const float denom = dp - dp_prev;
                if (dp < 0.0f) { // going out
                    if (-dp < dp_prev)
                        out->push_back(clip_interp(dp / denom, *cur, *prev, dc.xform));
                    else
                        out->push_back(clip_interp(-dp_prev / denom, *prev, *cur, dc.xform));
                    if constexpr (Edges)
                        if (!out->overflow) out->edge[out->size() - 1] = leaving_edge;
                } else { // coming back in
                    if (-dp_prev < dp)
                        out->push_back(clip_interp(-dp_prev / denom, *prev, *cur, dc.xform));
                    else
                        out->push_back(clip_interp(dp / denom, *cur, *prev, dc.xform));
                    if constexpr (Edges)
                        if (!out->overflow) out->edge[out->size() - 1] = edge_prev;
                }
                // Feedback: the new vertex is Mesa's next temporary vertex. Under flat shading draw_pipe_clip.c
                // interpolates only the other attributes, so its colour is what that slot held (measured);
                // drawing never reads it.
                if (dc.clip_slots && !out->overflow && out->size() > 0 && slot < FeedbackClipSlots::kSlots) {
                    glm::vec4* held = dc.clip_slots->color[slot++];
                    ClipVertex& made = (*out)[out->size() - 1];
                    const int faces = dc.state.two_side ? 2 : 1; // the back colours are outputs only then
                    for (int f = 0; f < faces; ++f) {
                        if (dc.state.flat) made.color[f][0] = held[f];
                        else held[f] = made.color[f][0];
                    }
                }
            }
            prev = cur;
            dp_prev = dp;
        }
        if (out->overflow) return;
        std::swap(in, out);
    }
    const std::size_t n = in->size();
    if (n < 3) return;
    if (dc.state.flat) {
        // copy_flat: the provoking (last) vertex's colours onto a copy of polygon vertex 0.
        for (int f = 0; f < 2; ++f)
            for (int w = 0; w < 2; ++w) (*in)[0].color[f][w] = v2.color[f][w];
        // Mesa copies polygon vertex 0 into its next temporary vertex first (dup_vert).
        if (dc.clip_slots && slot < FeedbackClipSlots::kSlots) {
            for (int f = 0; f < (dc.state.two_side ? 2 : 1); ++f) dc.clip_slots->color[slot][f] = v2.color[f][0];
            ++slot;
        }
    }
    for (std::size_t i = 2; i < n; ++i) {
        if constexpr (Edges) {
            unsigned f = in->edge[i - 1] ? kEdge0 : 0u;
            if (i == 2) f |= kResetStipple | (in->edge[0] ? kEdge2 : 0u);
            if (i + 1 == n && in->edge[i]) f |= kEdge1;
            *flags = f;
        }
        emit(dc, (*in)[i - 1], (*in)[i], (*in)[0]);
    }
}

// A triangle through the clipper to the draw's setup; `flags` (unfilled faces: the PipelineDraw's primitive flags) set
// per clipped triangle, as clip_triangle<true> says.
void process_triangle(const DrawContext& dc, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                      unsigned* flags = nullptr) {
    const unsigned any = a.clipmask | b.clipmask | c.clipmask;
    if (any == 0) {
        emit(dc, a, b, c);
        return;
    }
    if (a.clipmask & b.clipmask & c.clipmask) return; // trivially outside one plane
    if (flags) clip_triangle<true>(dc, a, b, c, any, flags);
    else clip_triangle<false>(dc, a, b, c, any, nullptr);
}

// draw_pipe_clip.c do_clip_line: the parameters t0, t1 cut off each end against every plane of `planes`, the line
// dropped (false) once they meet or a distance is not finite; an end whose vertex has any clip bit is interpolated
// from its own vertex towards the other (t 0 included: its window position recomputed unfused) and, when flat
// shading, given the provoking (second) vertex's colours.
bool clip_line_ends(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, unsigned planes, ClipVertex& n0,
                    ClipVertex& n1) {
    float t0 = 0.0f, t1 = 0.0f;
    while (planes) {
        const int plane = __builtin_ctz(planes);
        planes &= ~(1u << plane);
        const float dp0 = dot4(v0.clip, clip_plane(dc, plane)); // planes 6.. are the user clip planes
        const float dp1 = dot4(v1.clip, clip_plane(dc, plane));
        if (is_inf_or_nan(dp0) || is_inf_or_nan(dp1)) return false;
        if (dp1 < 0.0f) t1 = std::max(t1, dp1 / (dp1 - dp0));
        if (dp0 < 0.0f) t0 = std::max(t0, dp0 / (dp0 - dp1));
        if (t0 + t1 >= 1.0f) return false;
    }
    n0 = v0;
    n1 = v1;
    if (v0.clipmask) n0 = clip_interp(t0, v0, v1, dc.xform);
    if (v1.clipmask) n1 = clip_interp(t1, v1, v0, dc.xform);
    if (dc.state.flat) {
        if (v0.clipmask)
            for (int f = 0; f < 2; ++f)
                for (int w = 0; w < 2; ++w) n0.color[f][w] = v1.color[f][w];
        if (v1.clipmask)
            for (int f = 0; f < 2; ++f)
                for (int w = 0; w < 2; ++w) n1.color[f][w] = v1.color[f][w];
    }
    return true;
}

// Lines and points (docs/mesa-facts.md, "Lines and points"): draw's clip stage, its line stipple stage, then the
// driver's setup (rs_lines.cpp). Both drivers clip them against all six planes (llvmpipe asks draw for a guard band
// for points and lines, which GL's rasterizer state does not enable: measured), a point outside any plane dropped
// whole however large.
struct LineDraw {
    const DrawContext& dc;
    float& stipple_counter; // draw_pipe_stipple.c's counter (DrawScratch's), reset at the first line of a primitive

    void rasterize(const ClipVertex& a, const ClipVertex& b) const {
        if (dc.softpipe) line_softpipe(dc, a, b);
        else line_llvmpipe(dc, a, b);
    }

    // draw_pipe_stipple.c: the line cut into its "on" runs of the pattern, one bit per pixel of its length along
    // the major axis (each bit `factor` times), every attribute interpolated linearly in window space. The counter
    // then advances by the whole number of steps taken, ceil(length) (measured: a strip's second line continues
    // from ceil of the first's length, not from the length).
    void stipple(const ClipVertex& a, const ClipVertex& b, bool reset) {
        if (reset) stipple_counter = 0.0f;
        const float dx = a.win.x > b.win.x ? a.win.x - b.win.x : b.win.x - a.win.x;
        const float dy = a.win.y > b.win.y ? a.win.y - b.win.y : b.win.y - a.win.y;
        const float length = std::max(dx, dy);
        const int steps = std::isfinite(length) ? static_cast<int>(std::ceil(length)) : 0;
        const int factor = dc.state.stipple_factor;
        const unsigned pattern = dc.state.stipple_pattern;
        auto on = [&](int i) { return ((1u << ((static_cast<int>(stipple_counter) + i) / factor & 0xf)) & pattern) != 0; };
        auto segment = [&](float t0, float t1) {
            auto lerp = [&](float t) {
                ClipVertex v = a;
                auto mix = [t](float x0, float x1) { return x0 + t * (x1 - x0); };
                for (int k = 0; k < 4; ++k) v.win[k] = mix(a.win[k], b.win[k]);
                for (int f = 0; f < 2; ++f)
                    for (int w = 0; w < 2; ++w)
                        for (int k = 0; k < 4; ++k) v.color[f][w][k] = mix(a.color[f][w][k], b.color[f][w][k]);
                for (int k = 0; k < kVaryings; ++k) v.varying[k] = mix(a.varying[k], b.varying[k]);
                v.fog = mix(a.fog, b.fog); // issue 17
                for (int k = 0; k < 4; ++k) v.texcoord[k] = mix(a.texcoord[k], b.texcoord[k]); // issue 19
                return v;
            };
            const ClipVertex s = t0 > 0.0f ? lerp(t0) : a;
            const ClipVertex e = t1 < 1.0f ? lerp(t1) : b;
            rasterize(s, e);
        };
        float start = 0.0f;
        bool state = false;
        for (int i = 0; i < steps; ++i) {
            const bool result = on(i);
            if (result == state) continue;
            if (state) segment(start / length, static_cast<float>(i) / length);
            else start = static_cast<float>(i);
            state = result;
        }
        if (state && start < length) segment(start / length, 1.0f);
        stipple_counter += static_cast<float>(steps);
    }

    void emit(const ClipVertex& a, const ClipVertex& b, bool reset) {
        if (dc.state.line_stipple) stipple(a, b, reset);
        else rasterize(a, b);
    }

    // One line of the primitive (reset: its first, or any of GL_LINES).
    void line(const ClipVertex& a, const ClipVertex& b, bool reset) {
        const unsigned any = a.clipmask | b.clipmask;
        if (any == 0) return emit(a, b, reset);
        if (a.clipmask & b.clipmask) return; // trivially outside one plane
        ClipVertex n0, n1;
        if (clip_line_ends(dc, a, b, any, n0, n1)) emit(n0, n1, reset);
    }

    void point(const ClipVertex& p) const {
        if (p.clipmask) return; // draw_pipe_clip.c clip_point: outside any plane, dropped
        if (dc.softpipe) point_softpipe(dc, p);
        else point_llvmpipe(dc, p);
    }
};

// Issue 17, polygon mode and offset: the draw module's triangle stages after the clipper, as Mesa 22.3 builds them
// (draw_pipe_validate.c): cull (which also computes the determinant), two-sided colours, polygon offset, flat
// shading, then the unfilled stage, which hands a filled face to the driver's triangle setup and a face in GL_LINE or
// GL_POINT mode to its line or point setup (docs/mesa-facts.md, "Polygon mode and offset"). llvmpipe leaves unfilled
// polygons to this pipeline (and then its offset and two-sided colours too: lp_state_rasterizer.c); softpipe always
// takes offset from it.
// draw_decompose_tmp.h's primitive flags (kEdge0.., above): which edges of a triangle are edges of the GL primitive,
// and whether the line stipple restarts at it; the clipper sets its own on the triangles it makes.

struct PipelineDraw : DrawContext {
    SetupTriangle driver_setup = nullptr; // the driver's triangle setup (the draw's own)
    LineDraw* lines = nullptr;
    // The draw for a face's edges and vertices in GL_LINE and GL_POINT mode: the draw's own without polygon stipple,
    // which applies to filled faces only.
    const DrawContext* edges = nullptr;
    // Set per triangle while the draw's setup (which takes the draw as const) runs: mutable.
    mutable unsigned flags = kEdgeAll | kResetStipple; // the current primitive's flags (set before each triangle)
    // draw_pipe_offset.c offset_first_tri: whether to offset is decided on the first triangle after a flush (here: of
    // the draw) for that triangle's face's mode, and kept for the rest.
    mutable int offset_decided = -1; // -1 not yet, 0 no, 1 yes
    float offset_units = 0.0f; // glPolygonOffset units times the depth buffer's resolvable difference (draw->mrd * 2)
};

// The unfilled stage's modes by the determinant's sign (draw_pipe_unfilled.c): [0] for det < 0 (counter-clockwise in
// GL's window space), [1] otherwise (zero included).
// The faces' modes as Mesa's state tracker hands them to the driver (st_atom_rasterizer.c): a culled face takes the
// other face's mode. Only a triangle of zero area, a back face that culling GL_FRONT keeps, can tell (measured:
// test_shim_polymode, "An unfilled sphere ...", its pole quads drawn in the back faces' mode under glCullFace(GL_FRONT)
// and glFrontFace(GL_CW)).
void polygon_modes(const RasterState& st, GLenum& front, GLenum& back) {
    front = st.polygon_front;
    back = st.polygon_back;
    if (!st.cull) return;
    if (st.cull_face == GL_FRONT) front = back;
    else if (st.cull_face == GL_BACK) back = front;
}

void unfilled_modes(const RasterState& st, GLenum modes[2]) {
    const bool ccw_front = st.front_face == GL_CCW;
    GLenum front, back;
    polygon_modes(st, front, back);
    modes[0] = ccw_front ? front : back;
    modes[1] = ccw_front ? back : front;
}

void pipeline_setup(const DrawContext& dc, const ClipVertex& in0, const ClipVertex& in1, const ClipVertex& in2) {
    const auto& d = static_cast<const PipelineDraw&>(dc);
    const RasterState& st = d.state;
    // draw_pipe_cull.c: det = cross(e, f).z with e = v0 - v2, f = v1 - v2 in window coordinates (y down); det < 0 is
    // counter-clockwise, NaN kept as the sign says. Zero area is a back face, kept unless back faces are culled: the
    // unfilled stage then draws it in the mode of det >= 0 (measured: the degenerate quads at a sphere's poles, whose
    // edges Mesa draws in GL_LINE and GL_POINT mode; test_shim_polymode, "An unfilled sphere ..."); a filled one
    // reaches the driver's setup, which draws nothing of it.
    const float ex = in0.win.x - in2.win.x, ey = in0.win.y - in2.win.y;
    const float fx = in1.win.x - in2.win.x, fy = in1.win.y - in2.win.y;
    const float det = ex * fy - ey * fx;
    const bool ccw_front = st.front_face == GL_CCW;
    if (is_culled(st, det != 0.0f && (det < 0.0f) == ccw_front)) return;
    ClipVertex v[3] = {in0, in1, in2};
    // draw_pipe_twoside.c: the back colours where det * sign < 0 (sign -1 for GL_CCW); both faces' slots then hold
    // the chosen colours, so the driver's setup reads them whatever face it decides.
    const bool back = ccw_front ? det > 0.0f : det < 0.0f;
    for (ClipVertex& x : v)
        for (int w = 0; w < 2; ++w) {
            const glm::vec4 c = x.color[st.two_side && back ? 1 : 0][w];
            x.color[0][w] = x.color[1][w] = c;
        }
    GLenum modes[2];
    unfilled_modes(st, modes);
    const GLenum mode = modes[det >= 0.0f ? 1 : 0];
    // draw_pipe_offset.c: max(|dz/dx|, |dz/dy|) * factor + units, added to each vertex's z and saturated.
    if (st.offset_fill || st.offset_line || st.offset_point) {
        if (d.offset_decided < 0) {
            GLenum fill = st.polygon_front;
            if (st.polygon_back != st.polygon_front && (det < 0.0f) != ccw_front) fill = st.polygon_back;
            d.offset_decided = (fill == GL_FILL ? st.offset_fill : fill == GL_LINE ? st.offset_line : st.offset_point);
        }
        if (d.offset_decided) {
            const float inv_det = 1.0f / det;
            const float ez = v[0].win.z - v[2].win.z, fz = v[1].win.z - v[2].win.z;
            const float a = ey * fz - ez * fy;
            const float b = ez * fx - ex * fz;
            const float dzdx = std::fabs(a * inv_det), dzdy = std::fabs(b * inv_det);
            const float mult = (dzdx > dzdy ? dzdx : dzdy) * st.offset_factor;
            // The units count on softpipe only: on llvmpipe they change no pixel (measured, docs/mesa-facts.md,
            // "Polygon mode and offset": llvmpipe gives its draw module no depth format, so draw->mrd stays 0).
            const float zoffset = (d.softpipe ? d.offset_units : 0.0f) + mult;
            for (ClipVertex& x : v) {
                const float z = x.win.z + zoffset;
                x.win.z = z > 0.0f ? (z > 1.0f ? 1.0f : z) : 0.0f; // SATURATE (CLAMP: NaN to 0)
            }
        }
    }
    // draw_pipe_flatshade.c: the provoking (last) vertex's colours on the other two.
    if (st.flat)
        for (int i = 0; i < 2; ++i)
            for (int f = 0; f < 2; ++f)
                for (int w = 0; w < 2; ++w) v[i].color[f][w] = v[2].color[f][w];
    const unsigned flags = d.flags;
    switch (mode) {
    case GL_LINE: {
        // draw_pipe_unfilled.c lines(): the stipple restarts once per primitive (whether or not an edge is drawn: a
        // clipped triangle may have none); edges 2, 0, 1 in that order.
        if (flags & kResetStipple) d.lines->stipple_counter = 0.0f;
        auto edge = [&](unsigned bit, const ClipVertex& a, const ClipVertex& b) {
            if (flags & bit) d.lines->emit(a, b, false);
        };
        edge(kEdge2, v[2], v[0]);
        edge(kEdge0, v[0], v[1]);
        edge(kEdge1, v[1], v[2]);
        break;
    }
    case GL_POINT:
        for (int i = 0; i < 3; ++i)
            if (flags & (kEdge0 << i)) {
                if (d.softpipe) point_softpipe(*d.edges, v[i]);
                else point_llvmpipe(*d.edges, v[i]);
            }
        break;
    default: d.driver_setup(d, v[0], v[1], v[2]); break;
    }
}

// Whether this draw's triangles take the draw module's pipeline stages (pipeline_setup): not for a face unfilled only
// where it is culled (polygon_modes; measured: glCullFace(GL_FRONT) with the front faces in GL_LINE and an offset
// back face, 1 px apart from llvmpipe through the pipeline; test_shim_polymode, "... culled ...").
bool needs_pipeline(const RasterState& st, bool softpipe) {
    GLenum front, back;
    polygon_modes(st, front, back);
    if (front != GL_FILL || back != GL_FILL) return true;
    return softpipe && (st.offset_fill || st.offset_line || st.offset_point);
}

// draw_decompose_tmp.h with the last vertex provoking: the triangles of a glBegin mode and their flags.
template <typename Tri>
void decompose_pipeline(GLenum mode, std::size_t n, PipelineDraw& d, Tri tri) {
    auto emit = [&](unsigned flags, std::size_t a, std::size_t b, std::size_t c) {
        d.flags = flags;
        tri(a, b, c);
    };
    switch (mode) {
    case GL_TRIANGLES:
        for (std::size_t i = 2; i < n; i += 3) emit(kResetStipple | kEdgeAll, i - 2, i - 1, i);
        break;
    case GL_TRIANGLE_STRIP:
        for (std::size_t i = 2; i < n; ++i) emit(kResetStipple | kEdgeAll, i + (i & 1) - 2, i - (i & 1) - 1, i);
        break;
    case GL_TRIANGLE_FAN:
        for (std::size_t i = 2; i < n; ++i) emit(kResetStipple | kEdgeAll, 0, i - 1, i);
        break;
    case GL_QUADS:
        for (std::size_t i = 3; i < n; i += 4) {
            emit(kResetStipple | kEdge0 | kEdge2, i - 3, i - 2, i);
            emit(kEdge0 | kEdge1, i - 2, i - 1, i);
        }
        break;
    case GL_QUAD_STRIP:
        for (std::size_t i = 3; i < n; i += 2) {
            emit(kResetStipple | kEdge0 | kEdge2, i - 1, i - 3, i);
            emit(kEdge0 | kEdge1, i - 3, i - 2, i);
        }
        break;
    case GL_POLYGON:
        for (std::size_t i = 2; i < n; ++i) {
            unsigned flags = i == 2 ? (kResetStipple | kEdge0 | kEdge2) : kEdge0;
            if (i + 1 == n) flags |= kEdge1;
            emit(flags, i - 1, i, 0);
        }
        break;
    default: break;
    }
}

// The vertex stage's output as clip-space vertices with window positions and clip masks.
template <bool Fused>
[[gnu::always_inline]] inline void clip_vertices(ClipVertex* v, std::span<const VertexOut> vertices,
                                                 const ViewportXform& xform, bool varyings) {
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        v[i].clip = vertices[i].clip;
        v[i].win = window_from_clip<Fused>(vertices[i].clip, xform);
        for (int f = 0; f < 2; ++f)
            for (int w = 0; w < 2; ++w) v[i].color[f][w] = vertices[i].color[f][w];
        v[i].clipmask = compute_clipmask(vertices[i].clip);
        v[i].fog = vertices[i].fog; // issue 17
        v[i].texcoord = vertices[i].texcoord; // issue 19
        if (varyings) {
            const VertexOut& vo = vertices[i];
            const float var[kVaryings] = {vo.eye_position.x, vo.eye_position.y, vo.eye_position.z,
                                          vo.eye_normal.x,   vo.eye_normal.y,   vo.eye_normal.z,
                                          vo.vertex_color.r, vo.vertex_color.g, vo.vertex_color.b,
                                          vo.vertex_color.a};
            std::copy(var, var + kVaryings, v[i].varying);
        } else {
            std::fill(v[i].varying, v[i].varying + kVaryings, 0.0f); // as a fresh vertex (unused)
        }
    }
}

// Compiled with hardware FMA for the fused viewport (as rs_llvmpipe.cpp's rasterize_fma).
[[gnu::target("avx2,fma")]] void clip_vertices_fma(ClipVertex* v, std::span<const VertexOut> vertices,
                                                   const ViewportXform& xform, bool varyings) {
    clip_vertices<true>(v, vertices, xform, varyings);
}
void clip_vertices_fused_libm(ClipVertex* v, std::span<const VertexOut> vertices, const ViewportXform& xform,
                              bool varyings) {
    clip_vertices<true>(v, vertices, xform, varyings);
}
void clip_vertices_unfused(ClipVertex* v, std::span<const VertexOut> vertices, const ViewportXform& xform,
                           bool varyings) {
    clip_vertices<false>(v, vertices, xform, varyings);
}

} // namespace
} // namespace ffshim::raster

namespace ffshim {
using namespace raster;

DrawScratch::DrawScratch() : vertices_(std::make_unique<std::vector<ClipVertex>>()) {}
DrawScratch::~DrawScratch() = default;

void draw(Framebuffer& fb, GLenum mode, std::span<const VertexOut> vertices, const RasterState& state,
          const Arithmetic& arithmetic) {
    DrawScratch scratch;
    draw(fb, mode, vertices, state, arithmetic, scratch);
}


void draw(Framebuffer& fb, GLenum mode, std::span<const VertexOut> vertices, const RasterState& state,
          const Arithmetic& arithmetic, DrawScratch& scratch) {
    draw(fb, mode, vertices, {}, state, arithmetic, scratch);
}

void draw(Framebuffer& fb, GLenum mode, std::span<const VertexOut> vertices, std::span<const std::uint32_t> elements,
          const RasterState& state, const Arithmetic& arithmetic, DrawScratch& scratch) {
    if (fb.width() <= 0 || fb.height() <= 0) return;
    const bool softpipe = arithmetic.profile == Profile::softpipe;
    const bool fused = !softpipe && arithmetic.fma;
    DrawContext dc{fb, state, arithmetic, viewport_xform(state.viewport, fb.height()), softpipe, 0, 0,
                   fb.width(), fb.height(), fragment_ops(fb, state)};
    // Issue 17: the scissor box narrows the pixel rectangle every setup clips its triangles to (y down).
    if (state.scissor.enabled) {
        const Scissor& sc = state.scissor;
        const long long x1 = static_cast<long long>(sc.x) + sc.width, y1 = static_cast<long long>(sc.y) + sc.height;
        dc.clip_x0 = std::max(dc.clip_x0, sc.x);
        dc.clip_x1 = static_cast<int>(std::min<long long>(dc.clip_x1, x1));
        dc.clip_y0 = static_cast<int>(std::max<long long>(dc.clip_y0, fb.height() - y1));
        dc.clip_y1 = static_cast<int>(std::min<long long>(dc.clip_y1, static_cast<long long>(fb.height()) - sc.y));
        if (dc.clip_x1 <= dc.clip_x0 || dc.clip_y1 <= dc.clip_y0) return;
    }
    dc.fog = fog_program(state.fog, arithmetic, fb.format()); // issue 17
    // Issue 17: the alpha test and polygon stipple (rs_fragtests.cpp), before the span writers are chosen.
    if (state.alpha_test.enabled || state.polygon_stipple) {
        const bool simd = dc.ops.span_simd;
        set_fragment_kills(dc.ops, state, arithmetic, mode);
        dc.ops.alpha_simd = simd && !softpipe && dc.ops.alpha_test && !dc.ops.stipple; // issue 20
    }
    // Issue 17, blending: resolved once per draw; of the span writers only llvmpipe's AVX2 one blends (issue 20).
    if (state.blend.enabled) [[unlikely]] {
        dc.ops.blend = true;
        dc.ops.blend_ops = blend_ops(state.blend, dc.ops.rgba8, softpipe, fused);
        dc.ops.blend_simd = dc.ops.span_simd && !softpipe;
        dc.ops.span_writable = dc.ops.span_simd = false;
    }
    // Issue 17, blending: softpipe over unorm8 writes through its float tiles, blending or not (what a later blend reads).
    // Kept from the buffer's first blended draw on (Framebuffer::keep_tiles); before it a draw only marks them stale.
    if (softpipe && dc.ops.rgba8) [[unlikely]] {
        if (state.blend.enabled) fb.keep_tiles();
        if (fb.keeps_tiles()) {
            dc.ops.tile = fb.tile_color().data();
            dc.ops.span_writable = dc.ops.span_simd = false;
        } else {
            fb.flush_tiles();
        }
    }
    dc.fast_loop = fast_loop_for(dc);
    // The setup, once per draw (as lp_setup_choose_triangle), not per triangle.
    dc.setup = softpipe ? &setup_triangle_softpipe : dc.fast_loop ? &setup_triangle_fast : &setup_triangle_llvmpipe;

    std::vector<ClipVertex>& v = scratch.vertices();
    v.resize(vertices.size());
    if (!fused)
        clip_vertices_unfused(v.data(), vertices, dc.xform, state.fragment != nullptr);
    else if (arithmetic.cpu.avx2_fma())
        clip_vertices_fma(v.data(), vertices, dc.xform, state.fragment != nullptr);
    else
        clip_vertices_fused_libm(v.data(), vertices, dc.xform, state.fragment != nullptr);
    add_user_clipmask(v.data(), v.size(), state, arithmetic, fused);
    const bool indexed = !elements.empty();
    const std::size_t n = indexed ? elements.size() : v.size();
    auto at = [&](std::size_t i) -> const ClipVertex& { return v[indexed ? elements[i] : i]; };
    // Issue 17: unfilled faces (and softpipe's polygon offset) through the draw module's stages, decided per draw.
    if (mode >= GL_TRIANGLES && mode <= GL_POLYGON && needs_pipeline(state, softpipe)) [[unlikely]] {
        // Polygon stipple is for filled faces: llvmpipe draws the edges and vertices of a draw whose faces are all
        // unfilled whole (the polygon-mode scenes under a halftone pattern: 0 px). Not matched yet: edges over filled,
        // stippled faces in one draw (95 px of coverage; softpipe as installed crashes on that draw).
        DrawContext edges = dc;
        edges.ops.stipple = nullptr;
        edges.ops.kills = edges.ops.alpha_test;
        LineDraw lines{edges, scratch.stipple_counter()};
        PipelineDraw pd{dc};
        pd.edges = &edges;
        pd.driver_setup = dc.setup;
        pd.setup = &pipeline_setup;
        pd.lines = &lines;
        // draw_pipe_offset.c: units * mrd * 2 in double, mrd the 24-bit depth buffer's 1 / (2^24 - 1)
        // (util_get_depth_format_mrd).
        pd.offset_units = static_cast<float>(static_cast<double>(state.offset_units) * (1.0 / 16777215.0) * 2.0);
        decompose_pipeline(mode, n, pd, [&](std::size_t i0, std::size_t i1, std::size_t i2) {
            process_triangle(pd, at(i0), at(i1), at(i2), &pd.flags);
        });
        return;
    }
    auto tri = [&](std::size_t i0, std::size_t i1, std::size_t i2) { process_triangle(dc, at(i0), at(i1), at(i2)); };

    // Vertex orders of lp_setup_vbuf.c / draw_decompose_tmp.h with the last vertex provoking
    // (GL_POLYGON: the first; GL_QUADS and GL_QUAD_STRIP: the quad's last).
    switch (mode) {
    case GL_TRIANGLES:
        for (std::size_t i = 2; i < n; i += 3) tri(i - 2, i - 1, i);
        break;
    case GL_TRIANGLE_STRIP:
        for (std::size_t i = 2; i < n; ++i) tri(i + (i & 1) - 2, i - (i & 1) - 1, i);
        break;
    case GL_TRIANGLE_FAN:
        for (std::size_t i = 2; i < n; ++i) tri(0, i - 1, i);
        break;
    case GL_QUADS: {
        // lp_setup_draw_arrays splits a smooth quad (0,1,2),(0,2,3) (its rectangle path); flat
        // quads, every quad of a draw that reaches draw's clipper (draw_decompose_tmp.h), every quad of an
        // indexed draw (lp_setup_draw_elements: display lists, glDrawElements) and every softpipe quad
        // (sp_prim_vbuf.c) are split (0,1,3),(1,2,3).
        bool any_clipped = false;
        for (const ClipVertex& cv : v) any_clipped = any_clipped || cv.clipmask != 0;
        const bool split_012 = !softpipe && !state.flat && !state.indexed && !any_clipped;
        for (std::size_t i = 3; i < n; i += 4) {
            if (split_012) {
                tri(i - 3, i - 2, i - 1);
                tri(i - 3, i - 1, i);
            } else {
                tri(i - 3, i - 2, i);
                tri(i - 2, i - 1, i);
            }
        }
        break;
    }
    case GL_QUAD_STRIP:
        for (std::size_t i = 3; i < n; i += 2) {
            tri(i - 3, i - 2, i);
            tri(i - 1, i - 3, i);
        }
        break;
    case GL_POLYGON:
        for (std::size_t i = 2; i < n; ++i) tri(i - 1, i, 0);
        break;
    case GL_POINTS: {
        const LineDraw lines{dc, scratch.stipple_counter()};
        for (std::size_t i = 0; i < n; ++i) lines.point(at(i));
        break;
    }
    case GL_LINES: {
        LineDraw lines{dc, scratch.stipple_counter()};
        for (std::size_t i = 1; i < n; i += 2) lines.line(at(i - 1), at(i), true);
        break;
    }
    case GL_LINE_STRIP:
    case GL_LINE_LOOP: {
        // lp_setup_vbuf.c and draw_decompose_tmp.h: (i-1, i), a loop closed by (n-1, 0); the stipple runs on.
        LineDraw lines{dc, scratch.stipple_counter()};
        for (std::size_t i = 1; i < n; ++i) lines.line(at(i - 1), at(i), i == 1);
        if (mode == GL_LINE_LOOP && n >= 2) lines.line(at(n - 1), at(0), false);
        break;
    }
    default: break;
    }
}

void draw_triangle(Framebuffer& fb, const VertexOut& v0, const VertexOut& v1, const VertexOut& v2,
                   const RasterState& state, const Arithmetic& arithmetic) {
    const VertexOut vs[3] = {v0, v1, v2};
    draw(fb, GL_TRIANGLES, vs, state, arithmetic);
}

} // namespace ffshim

// Feedback and selection: Mesa 22.3's draw pipeline as st_cb_feedback.c sets it up (docs/mesa-facts.md, "Feedback and
// selection"). The same decomposition, clip masks, window transform and clipper as drawing; then the feedback or
// selection stage where drawing has the driver's setup.
namespace ffshim::raster {
namespace {

// A draw whose triangle "setup" hands the triangle to a FeedbackSink.
struct FeedbackDraw : DrawContext {
    FeedbackSink* sink;
    float height; // the framebuffer's height: the draw module's y is y-down (Y_0_TOP)
};

// st_cb_feedback.c feedback_vertex: y flipped back to GL's y-up, w = 1 / (1/w), the COL0 slot (face: which colour
// the two-sided stage put there).
FeedbackVertex feedback_vertex(const FeedbackDraw& d, const ClipVertex& v, int face = 0) {
    FeedbackVertex f;
    f.window = {v.win.x, d.height - v.win.y, v.win.z, 1.0f / v.win.w};
    f.color = v.color[face][0];
    f.texcoord = {v.varying[0], v.varying[1], v.varying[2], v.varying[3]};
    return f;
}

// The stages after the clipper, per triangle it emits: draw_pipe_cull.c and draw_pipe_twoside.c on the clipped
// window positions (y down). A face is front only when the determinant has the front face's sign, so zero area
// (and NaN) is a back face to the culling, culled with GL_BACK and kept with GL_FRONT whatever glFrontFace says,
// while the two-sided stage takes the back colours only for the back face's sign (measured, as is culling after
// clipping: a triangle with a vertex behind the eye is culled by its clipped part's orientation).
void feedback_setup(const DrawContext& dc, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2) {
    const auto& d = static_cast<const FeedbackDraw&>(dc);
    const RasterState& st = d.state;
    int face = 0;
    if (st.cull || st.two_side) {
        const float ex = v0.win.x - v2.win.x, ey = v0.win.y - v2.win.y;
        const float fx = v1.win.x - v2.win.x, fy = v1.win.y - v2.win.y;
        const float det = ex * fy - ey * fx;
        const bool ccw_front = st.front_face == GL_CCW;
        if (is_culled(st, ccw_front ? det < 0.0f : det > 0.0f)) return;
        if (st.two_side && (ccw_front ? det > 0.0f : det < 0.0f)) face = 1;
    }
    d.sink->triangle(feedback_vertex(d, v0, face), feedback_vertex(d, v1, face), feedback_vertex(d, v2, face));
}

// draw_pipe_clip.c do_clip_line: the parameters t0, t1 cut off each end against every plane of the combined mask,
// the line dropped once they meet; a clipped end interpolated from its own vertex towards the other, and given the
// provoking (second) vertex's colours when flat shading.
void feedback_line(const FeedbackDraw& d, const ClipVertex& v0, const ClipVertex& v1) {
    const unsigned clipmask = v0.clipmask | v1.clipmask;
    if (clipmask == 0) {
        d.sink->line(feedback_vertex(d, v0), feedback_vertex(d, v1));
        return;
    }
    if (v0.clipmask & v1.clipmask) return; // trivially outside one plane
    ClipVertex n0, n1;
    if (!clip_line_ends(d, v0, v1, clipmask, n0, n1)) return;
    // The clipped ends are Mesa's temporary vertices 0 and 1, their colours written (copy_flat when flat).
    for (int f = 0; f < (d.state.two_side ? 2 : 1); ++f) {
        if (v0.clipmask) d.clip_slots->color[0][f] = n0.color[f][0];
        if (v1.clipmask) d.clip_slots->color[1][f] = n1.color[f][0];
    }
    d.sink->line(feedback_vertex(d, n0), feedback_vertex(d, n1));
}

} // namespace
} // namespace ffshim::raster

namespace ffshim {
using namespace raster;

void feedback(Framebuffer& fb, GLenum mode, std::span<const VertexOut> vertices, std::span<const glm::vec4> texcoords,
              const RasterState& state, const Arithmetic& arithmetic, FeedbackClipSlots& slots, FeedbackSink& sink) {
    const bool softpipe = arithmetic.profile == Profile::softpipe;
    const bool fused = !softpipe && arithmetic.fma;
    FeedbackDraw d{{fb, state, arithmetic, viewport_xform(state.viewport, fb.height()), softpipe, 0, 0, fb.width(),
                    fb.height(), FragmentOps{}},
                   &sink, static_cast<float>(fb.height())};
    d.setup = &feedback_setup;
    d.clip_slots = &slots;
    std::vector<ClipVertex> v(vertices.size());
    if (!fused)
        clip_vertices_unfused(v.data(), vertices, d.xform, false);
    else if (arithmetic.cpu.avx2_fma())
        clip_vertices_fma(v.data(), vertices, d.xform, false);
    else
        clip_vertices_fused_libm(v.data(), vertices, d.xform, false);
    add_user_clipmask(v.data(), v.size(), state, arithmetic, fused);
    // The texture coordinate rides in the varyings, which the clipper interpolates as it does colours.
    for (std::size_t i = 0; i < v.size(); ++i) {
        const glm::vec4 t = i < texcoords.size() ? texcoords[i] : glm::vec4(0, 0, 0, 1);
        for (int k = 0; k < 4; ++k) v[i].varying[k] = t[k];
    }
    const std::size_t n = v.size();
    auto tri = [&](std::size_t i0, std::size_t i1, std::size_t i2) { process_triangle(d, v[i0], v[i1], v[i2]); };
    auto line = [&](std::size_t i0, std::size_t i1) { feedback_line(d, v[i0], v[i1]); };
    // draw_decompose_tmp.h with the last vertex provoking; quads always (0,1,3),(1,2,3) (the pipeline's split).
    switch (mode) {
    case GL_POINTS:
        for (const ClipVertex& p : v)
            if (p.clipmask == 0) sink.point(feedback_vertex(d, p)); // draw_pipe_clip.c clip_point
        break;
    case GL_LINES:
        for (std::size_t i = 1; i < n; i += 2) line(i - 1, i);
        break;
    case GL_LINE_STRIP:
        for (std::size_t i = 1; i < n; ++i) line(i - 1, i);
        break;
    case GL_LINE_LOOP:
        for (std::size_t i = 1; i < n; ++i) line(i - 1, i);
        if (n >= 2) line(n - 1, 0);
        break;
    case GL_TRIANGLES:
        for (std::size_t i = 2; i < n; i += 3) tri(i - 2, i - 1, i);
        break;
    case GL_TRIANGLE_STRIP:
        for (std::size_t i = 2; i < n; ++i) tri(i + (i & 1) - 2, i - (i & 1) - 1, i);
        break;
    case GL_TRIANGLE_FAN:
        for (std::size_t i = 2; i < n; ++i) tri(0, i - 1, i);
        break;
    case GL_QUADS:
        for (std::size_t i = 3; i < n; i += 4) {
            tri(i - 3, i - 2, i);
            tri(i - 2, i - 1, i);
        }
        break;
    case GL_QUAD_STRIP: // the pipeline's order: (2,0,3) before (0,1,3) (measured)
        for (std::size_t i = 3; i < n; i += 2) {
            tri(i - 1, i - 3, i);
            tri(i - 3, i - 2, i);
        }
        break;
    case GL_POLYGON:
        for (std::size_t i = 2; i < n; ++i) tri(i - 1, i, 0);
        break;
    default: break;
    }
}

} // namespace ffshim
