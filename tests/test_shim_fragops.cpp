// Issue 17's state beyond lighting (user clip planes) on the shim against Mesa 22.3 in the same process, bit for bit:
// the same GL calls on the system libOSMesa (llvmpipe, or softpipe in test_shim_fragops_softpipe) and on the shim,
// RGBA8 pixels, float pixels (0 ulp) and stencil coverage compared, and the state read back compared.
#include "ffshim/api.h"
#include "shim_mesa_target.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#ifndef FFSHIM_FRAGOPS_DRIVER
#define FFSHIM_FRAGOPS_DRIVER "llvmpipe"
#endif

namespace {

// Mesa's driver is chosen once per process: fix it before the first context.
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", FFSHIM_FRAGOPS_DRIVER, 1);
    return true;
}();

using Gl = ffc::GlTable;
using Scene = std::function<void(const Gl&, bool shim)>;

struct Diff {
    std::size_t pixels = 0, differing = 0, stencil_differing = 0, covered = 0;
};

// Renders the scene on Mesa and the shim and counts the pixels whose colour (every bit) or stencil differ.
Diff compare(const Scene& scene, GLenum type, int w = 64, int h = 64) {
    OsmesaTarget mesa(false, type, w, h, FFSHIM_FRAGOPS_DRIVER), shim(true, type, w, h, FFSHIM_FRAGOPS_DRIVER);
    std::vector<std::uint8_t> s[2];
    OsmesaTarget* t[2] = {&mesa, &shim};
    for (int k = 0; k < 2; ++k) {
        const Gl& gl = t[k]->gl;
        t[k]->bind();
        gl.ClearColor(0, 0, 0, 0);
        gl.ClearStencil(0);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        gl.Enable(GL_STENCIL_TEST);
        gl.StencilFunc(GL_ALWAYS, 1, 0xff);
        gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
        scene(gl, k == 1);
        REQUIRE(gl.GetError() == GL_NO_ERROR);
        gl.Finish();
        s[k] = t[k]->stencil();
    }
    Diff d;
    d.pixels = std::size_t(w) * std::size_t(h);
    for (std::size_t i = 0; i < d.pixels; ++i) {
        const bool colour_same = type == GL_FLOAT
                                     ? std::memcmp(&mesa.rgba32f[i * 4], &shim.rgba32f[i * 4], 16) == 0
                                     : std::memcmp(&mesa.rgba8[i * 4], &shim.rgba8[i * 4], 4) == 0;
        if (s[0][i] != s[1][i]) ++d.stencil_differing;
        if (!colour_same || s[0][i] != s[1][i]) ++d.differing;
        if (s[0][i]) ++d.covered;
    }
    return d;
}

float urand(std::mt19937& r, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(r); }

// Random smooth triangles under a random projection and modelview with one to three random user clip planes
// (given while the modelview was another one, so that the eye planes are transformed), some planes through
// vertices exactly.
Scene clipped_triangles(unsigned seed, int n) {
    return [=](const Gl& gl, bool) {
        std::mt19937 r(seed);
        const bool frustum = r() % 2;
        // The projection before the planes, or after them (Mesa recomputes the clip-space planes when the
        // projection changes), or after planes given while disabled and enabled later.
        const int order = int(seed % 3);
        auto projection = [&] {
            gl.MatrixMode(GL_PROJECTION);
            gl.LoadIdentity();
            if (frustum)
                gl.Frustum(-1, 1, -1, 1, 1, 10);
            else
                gl.Ortho(-1.5, 1.5, -1.5, 1.5, -10, 10);
            gl.MatrixMode(GL_MODELVIEW);
        };
        if (order == 0) projection();
        gl.LoadIdentity();
        gl.Translatef(urand(r, -0.2f, 0.2f), urand(r, -0.2f, 0.2f), -4.0f);
        gl.Rotatef(urand(r, 0, 90), urand(r, -1, 1), urand(r, -1, 1), 1.0f);
        const int planes = 1 + int(r() % 3);
        std::vector<int> enabled;
        for (int p = 0; p < planes; ++p) {
            const int which = int(r() % 6);
            GLdouble eq[4] = {urand(r, -1, 1), urand(r, -1, 1), urand(r, -1, 1), urand(r, -0.5f, 0.5f)};
            if (r() % 4 == 0) eq[0] = 1, eq[1] = 0, eq[2] = 0, eq[3] = 0; // x = 0: through the grid's vertices
            gl.ClipPlane(GL_CLIP_PLANE0 + which, eq);
            if (order != 2) gl.Enable(GL_CLIP_PLANE0 + which);
            else enabled.push_back(which);
        }
        if (order != 0) projection();
        for (int which : enabled) gl.Enable(GL_CLIP_PLANE0 + which);
        gl.Rotatef(urand(r, -30, 30), 0, 1, 0);
        gl.Begin(GL_TRIANGLES);
        for (int i = 0; i < n * 3; ++i) {
            gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
            const bool grid = r() % 3 == 0;
            const float x = grid ? 0.5f * float(int(r() % 5) - 2) : urand(r, -1.2f, 1.2f);
            gl.Vertex3f(x, urand(r, -1.2f, 1.2f), urand(r, -1, 1));
        }
        gl.End();
    };
}

} // namespace

TEST_CASE("Triangles cut by random user clip planes match Mesa bit for bit", "[shim][fragops][clip]") {
    std::size_t covered = 0;
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (unsigned seed = 1; seed <= 40; ++seed) {
            CAPTURE(type, seed);
            const Diff d = compare(clipped_triangles(seed, 12), type);
            CHECK(d.differing == 0);
            CHECK(d.stencil_differing == 0);
            covered += d.covered;
        }
    }
    CHECK(covered > 5000); // the planes leave pixels to compare (11,292 with these seeds)
}

TEST_CASE("A lit sphere-like fan clipped by a plane through its vertices matches Mesa", "[shim][fragops][clip]") {
    const Scene lit = [](const Gl& gl, bool) {
        gl.Enable(GL_LIGHTING);
        gl.Enable(GL_LIGHT0);
        gl.Enable(GL_DEPTH_TEST);
        const GLdouble eq[4] = {0, 1, 0, 0}; // y >= 0 in object space: the fan's centre row lies on it
        gl.ClipPlane(GL_CLIP_PLANE2, eq);
        gl.Enable(GL_CLIP_PLANE2);
        gl.Begin(GL_TRIANGLE_FAN);
        gl.Normal3f(0, 0, 1);
        gl.Vertex3f(0, 0, 0);
        for (int i = 0; i <= 16; ++i) {
            const float a = float(i) * 6.2831853f / 16.0f;
            gl.Normal3f(std::cos(a) * 0.6f, std::sin(a) * 0.6f, 0.8f);
            gl.Vertex3f(0.9f * std::cos(a), 0.9f * std::sin(a), 0);
        }
        gl.End();
    };
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        CAPTURE(type);
        const Diff d = compare(lit, type);
        CHECK(d.differing == 0);
        CHECK(d.covered > 500);
        CHECK(d.covered < 64 * 64 / 2); // the lower half is clipped away
    }
}

TEST_CASE("glClipPlane's eye-space plane reads back as Mesa's to the bit", "[shim][fragops][clip]") {
    std::mt19937 r(7);
    for (int trial = 0; trial < 50; ++trial) {
        GLdouble got[2][4];
        GLint err[2];
        const float angle = urand(r, -180, 180), ax = urand(r, -1, 1), ay = urand(r, -1, 1), az = urand(r, -1, 1);
        const float sx = urand(r, 0.1f, 3), sy = urand(r, 0.1f, 3), sz = urand(r, 0.1f, 3);
        const bool uniform = r() % 2;
        const GLdouble eq[4] = {urand(r, -2, 2), urand(r, -2, 2), urand(r, -2, 2), urand(r, -2, 2)};
        for (int k = 0; k < 2; ++k) {
            OsmesaTarget t(k == 1, GL_FLOAT, 8, 8, FFSHIM_FRAGOPS_DRIVER);
            const Gl& gl = t.gl;
            gl.MatrixMode(GL_MODELVIEW);
            gl.Rotatef(angle, ax, ay, az);
            if (uniform)
                gl.Scalef(sx, sx, sx);
            else
                gl.Scalef(sx, sy, sz);
            gl.Translatef(ax, ay, az);
            gl.ClipPlane(GL_CLIP_PLANE3, eq);
            gl_entry_point<void (*)(GLenum, GLdouble*)>(k == 1, "glGetClipPlane")(GL_CLIP_PLANE3, got[k]);
            err[k] = gl.GetError();
        }
        CAPTURE(trial);
        CHECK(err[0] == err[1]);
        CHECK(std::memcmp(got[0], got[1], sizeof got[0]) == 0);
    }
}

TEST_CASE("Clip plane enables and errors follow Mesa", "[shim][fragops][clip]") {
    GLint values[2][6];
    GLenum errors[2][4];
    for (int k = 0; k < 2; ++k) {
        OsmesaTarget t(k == 1, GL_FLOAT, 8, 8, FFSHIM_FRAGOPS_DRIVER);
        const Gl& gl = t.gl;
        const GLdouble eq[4] = {1, 2, 3, 4};
        auto get_integer = gl_entry_point<void (*)(GLenum, GLint*)>(k == 1, "glGetIntegerv");
        auto is_enabled = gl_entry_point<GLboolean (*)(GLenum)>(k == 1, "glIsEnabled");
        auto push = gl_entry_point<void (*)(GLbitfield)>(k == 1, "glPushAttrib");
        auto pop = gl_entry_point<void (*)()>(k == 1, "glPopAttrib");
        get_integer(GL_MAX_CLIP_PLANES, &values[k][0]);
        gl.Enable(GL_CLIP_PLANE0 + 7);
        errors[k][0] = gl.GetError();
        gl.Enable(GL_CLIP_PLANE0 + 8);
        errors[k][1] = gl.GetError();
        gl.ClipPlane(GL_CLIP_PLANE0 + 8, eq);
        errors[k][2] = gl.GetError();
        push(GL_TRANSFORM_BIT);
        gl.Disable(GL_CLIP_PLANE0 + 7);
        gl.Enable(GL_CLIP_PLANE1);
        values[k][1] = is_enabled(GL_CLIP_PLANE1);
        pop();
        values[k][2] = is_enabled(GL_CLIP_PLANE1);
        values[k][3] = is_enabled(GL_CLIP_PLANE0 + 7);
        push(GL_ENABLE_BIT);
        gl.Disable(GL_CLIP_PLANE0 + 7);
        pop();
        values[k][4] = is_enabled(GL_CLIP_PLANE0 + 7);
        gl.Begin(GL_TRIANGLES);
        gl.ClipPlane(GL_CLIP_PLANE0, eq);
        gl.End();
        errors[k][3] = gl.GetError();
        values[k][5] = 0;
    }
    for (int i = 0; i < 6; ++i) CHECK(values[0][i] == values[1][i]);
    for (int i = 0; i < 4; ++i) CHECK(errors[0][i] == errors[1][i]);
    CHECK(values[1][0] == 8);
}

TEST_CASE("A clip plane whose clip-space coefficient overflows drops what it touches as Mesa does", "[shim][fragops][clip]") {
    // 3e38 times the orthographic inverse's 1.2 is inf in float: 0·inf = NaN at x = 0, which both drivers count
    // as outside, and the clipper then drops the whole triangle.
    for (const GLdouble a : {3e38, -3e38, 1e38}) {
        const Scene huge = [a](const Gl& gl, bool) {
            gl.MatrixMode(GL_PROJECTION);
            gl.Ortho(-1.2, 1.2, -1.2, 1.2, -2, 2);
            gl.MatrixMode(GL_MODELVIEW);
            const GLdouble eq[4] = {a, a, 0, 0};
            gl.ClipPlane(GL_CLIP_PLANE3, eq);
            gl.Enable(GL_CLIP_PLANE3);
            gl.Begin(GL_TRIANGLES);
            gl.Color4f(1, 0.5f, 0.25f, 1);
            const float v[][2] = {{-1, -1}, {1, -1}, {1, 1}, {0, -1}, {0.5f, 0}, {0, 0.5f}, {-0.5f, -0.5f}, {0.5f, -0.25f}, {0.25f, 0.75f}};
            for (const auto& p : v) gl.Vertex3f(p[0], p[1], 0);
            gl.End();
        };
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
            CAPTURE(a, type);
            const Diff d = compare(huge, type, 32, 32);
            CHECK(d.differing == 0);
        }
    }
}

TEST_CASE("A clip plane compiled in a display list and one restored by glPopAttrib clip as on Mesa", "[shim][fragops][clip]") {
    const Scene listed = [](const Gl& gl, bool shim) {
        auto gen = gl_entry_point<GLuint (*)(GLsizei)>(shim, "glGenLists");
        auto new_list = gl_entry_point<void (*)(GLuint, GLenum)>(shim, "glNewList");
        auto end_list = gl_entry_point<void (*)()>(shim, "glEndList");
        auto call_list = gl_entry_point<void (*)(GLuint)>(shim, "glCallList");
        auto push = gl_entry_point<void (*)(GLbitfield)>(shim, "glPushAttrib");
        auto pop = gl_entry_point<void (*)()>(shim, "glPopAttrib");
        const GLuint list = gen(1);
        const GLdouble a[4] = {0.7, 0.2, 0, 0.1}, b[4] = {-1, 0, 0, 0}, c[4] = {0, -1, 0.3, 0.2};
        // Compiled under one modelview, called under another: the plane is transformed at the call.
        new_list(list, GL_COMPILE);
        gl.ClipPlane(GL_CLIP_PLANE0, a);
        end_list();
        gl.Rotatef(35, 0, 0, 1);
        call_list(list);
        gl.Enable(GL_CLIP_PLANE0);
        gl.ClipPlane(GL_CLIP_PLANE2, c);
        push(GL_TRANSFORM_BIT);
        gl.ClipPlane(GL_CLIP_PLANE2, b); // undone by the pop
        gl.Enable(GL_CLIP_PLANE2);       // undone too: GL_TRANSFORM_BIT holds the enables
        gl.Enable(GL_CLIP_PLANE4);
        pop();
        gl.Enable(GL_CLIP_PLANE2);
        gl.LoadIdentity();
        gl.Begin(GL_QUADS);
        gl.Color4f(0.3f, 0.9f, 0.6f, 1);
        gl.Vertex3f(-0.9f, -0.9f, 0);
        gl.Vertex3f(0.9f, -0.9f, 0);
        gl.Color4f(0.9f, 0.1f, 0.4f, 1);
        gl.Vertex3f(0.9f, 0.9f, 0);
        gl.Vertex3f(-0.9f, 0.9f, 0);
        gl.End();
    };
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        CAPTURE(type);
        const Diff d = compare(listed, type);
        CHECK(d.differing == 0);
        CHECK(d.covered > 300);
        CHECK(d.covered < 64 * 64 * 3 / 4);
    }
}

// Issue 17: the scissor test.
TEST_CASE("Random triangles and clears under random scissor boxes match Mesa bit for bit", "[shim][fragops][scissor]") {
    std::size_t covered = 0;
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (unsigned seed = 1; seed <= 30; ++seed) {
            const Scene scissored = [seed](const Gl& gl, bool shim) {
                std::mt19937 r(seed * 7919u);
                auto scissor = [&] {
                    const int x = int(r() % 80) - 8, y = int(r() % 80) - 8;
                    gl.Scissor(x, y, int(r() % 70), int(r() % 70));
                };
                auto clear_depth = gl_entry_point<void (*)(GLclampd)>(shim, "glClearDepth");
                gl.Enable(GL_DEPTH_TEST);
                gl.Enable(GL_SCISSOR_TEST);
                scissor();
                // A scissored clear of colour, depth and stencil, then triangles under another box.
                gl.ClearColor(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
                clear_depth(urand(r, 0, 1));
                gl.ClearStencil(int(r() % 256));
                gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
                scissor();
                if (r() % 4 == 0) gl.Disable(GL_SCISSOR_TEST);
                gl.Begin(GL_TRIANGLES);
                for (int i = 0; i < 36; ++i) {
                    gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
                    gl.Vertex3f(urand(r, -1.2f, 1.2f), urand(r, -1.2f, 1.2f), urand(r, -1, 1));
                }
                gl.End();
            };
            CAPTURE(type, seed);
            const Diff d = compare(scissored, type);
            CHECK(d.differing == 0);
            covered += d.covered;
        }
    }
    CHECK(covered > 10000);
}

TEST_CASE("The scissor box starts as the first buffer's size and is saved by GL_SCISSOR_BIT as on Mesa", "[shim][fragops][scissor]") {
    GLint values[2][14];
    GLenum errors[2];
    for (int k = 0; k < 2; ++k) {
        OsmesaTarget t(k == 1, GL_FLOAT, 24, 12, FFSHIM_FRAGOPS_DRIVER);
        const Gl& gl = t.gl;
        auto get_integer = gl_entry_point<void (*)(GLenum, GLint*)>(k == 1, "glGetIntegerv");
        auto is_enabled = gl_entry_point<GLboolean (*)(GLenum)>(k == 1, "glIsEnabled");
        auto push = gl_entry_point<void (*)(GLbitfield)>(k == 1, "glPushAttrib");
        auto pop = gl_entry_point<void (*)()>(k == 1, "glPopAttrib");
        get_integer(GL_SCISSOR_BOX, &values[k][0]);
        values[k][4] = is_enabled(GL_SCISSOR_TEST);
        push(GL_SCISSOR_BIT);
        gl.Enable(GL_SCISSOR_TEST);
        gl.Scissor(-3, 2, 5, 7);
        get_integer(GL_SCISSOR_BOX, &values[k][5]);
        pop();
        get_integer(GL_SCISSOR_BOX, &values[k][9]);
        values[k][13] = is_enabled(GL_SCISSOR_TEST);
        gl.Scissor(0, 0, -1, 4);
        errors[k] = gl.GetError();
    }
    for (int i = 0; i < 14; ++i) {
        CAPTURE(i);
        CHECK(values[0][i] == values[1][i]);
    }
    CHECK(errors[0] == errors[1]);
    CHECK(values[1][2] == 24);
}

// Issue 17: alpha test and polygon stipple.

// Random lit triangles whose colour-material diffuse alpha varies per vertex (so the lit alpha varies across each),
// some vertices at alpha exactly 0 or 1, under the alpha test of `func` and `ref` and, with `stipple`, a random
// polygon stipple pattern.
Scene alpha_stipple_triangles(unsigned seed, GLenum func, float ref, bool stipple) {
    return [=](const Gl& gl, bool shim) {
        std::mt19937 r(seed);
        gl.MatrixMode(GL_PROJECTION);
        gl.Frustum(-0.6, 0.6, -0.6, 0.6, 1, 5);
        gl.MatrixMode(GL_MODELVIEW);
        gl.Translatef(0, 0, -2.5f);
        gl.Enable(GL_LIGHTING);
        gl.Enable(GL_LIGHT0);
        const GLfloat pos[4] = {0.4f, 0.6f, 1, 0};
        gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
        gl.ColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
        gl.Enable(GL_COLOR_MATERIAL);
        gl.AlphaFunc(func, ref);
        gl.Enable(GL_ALPHA_TEST);
        if (stipple) {
            GLubyte pattern[128];
            for (GLubyte& b : pattern) b = GLubyte(r());
            gl.PolygonStipple(pattern);
            gl.Enable(GL_POLYGON_STIPPLE);
        }
        (void)shim;
        gl.Begin(GL_TRIANGLES);
        for (int i = 0; i < 30; ++i) {
            const unsigned pick = r() % 4;
            const float a = pick == 0 ? 0.0f : pick == 1 ? 1.0f : urand(r, 0, 1);
            const float cr = urand(r, 0, 1), cg = urand(r, 0, 1), cb = urand(r, 0, 1);
            gl.Color4f(cr, cg, cb, a);
            const float nx = urand(r, -1, 1), ny = urand(r, -1, 1);
            gl.Normal3f(nx, ny, 1);
            const float x = urand(r, -1.2f, 1.2f), y = urand(r, -1.2f, 1.2f), z = urand(r, -0.8f, 0.8f);
            gl.Vertex3f(x, y, z);
        }
        gl.End();
    };
}

TEST_CASE("Lit triangles of varying alpha under every alpha test function and ref match Mesa bit for bit", "[shim][fragops][alpha]") {
    const GLenum funcs[] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    // Exactly 0 and 1, a value and the next one up whose unorm8 is the same, and refs outside [0, 1].
    const float refs[] = {0.0f, 1.0f, 0.5f, 0.502f, 0.37f, -0.5f, 1.5f};
    std::size_t covered[8] = {};
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (int f = 0; f < 8; ++f) {
            for (float ref : refs) {
                CAPTURE(type, funcs[f], ref);
                const Diff d = compare(alpha_stipple_triangles(11u + unsigned(f), funcs[f], ref, false), type, 48, 48);
                CHECK(d.differing == 0);
                covered[f] += d.covered;
            }
        }
    }
    CHECK(covered[0] == 0);    // GL_NEVER draws nothing
    CHECK(covered[7] > 5000);  // GL_ALWAYS draws the triangles
    // Every ordered comparison passes some fragments (GL_EQUAL, index 2, rarely meets a varying alpha: the suites'
    // alpha_test cases hold it).
    for (int f : {1, 3, 4, 5, 6}) CHECK(covered[f] > 0);
}

// Issue 20: under ffconform's own coverage marking (GL_REPLACE), with and without the depth test, llvmpipe's profile
// applies the alpha test in its one-pass AVX2 loop (rs_llvmpipe.cpp triangle_rows_avx2); the same comparisons there,
// and flat-shaded, where a fragment's alpha is its vertex's exactly (0 and 1 against the refs 0 and 1: the float
// compares' equal case).
TEST_CASE("The alpha test under coverage marking (GL_REPLACE), with and without the depth test, matches Mesa bit for bit",
          "[shim][fragops][alpha]") {
    const GLenum funcs[] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    // Under the sanitizers three of the refs (21 s there with all seven; the same code on other values): the ones
    // an 8-bit alpha meets exactly (0.502, 128/255) or between two values (0.5), and one below every alpha.
#ifdef FFCONFORM_SANITIZED
    const float refs[] = {0.5f, 0.502f, -0.5f};
#else
    const float refs[] = {0.0f, 1.0f, 0.5f, 0.502f, 0.37f, -0.5f, 1.5f};
#endif
    std::size_t covered[8] = {};
    for (int variant = 0; variant < 3; ++variant) // no depth test; the depth test; the depth test, flat shading
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT})
            for (int f = 0; f < 8; ++f)
                for (float ref : refs) {
                    CAPTURE(variant, type, funcs[f], ref);
                    const Scene marked = [&](const Gl& gl, bool shim) {
                        gl.StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
                        if (variant > 0) gl.Enable(GL_DEPTH_TEST);
                        if (variant == 2) gl.ShadeModel(GL_FLAT);
                        alpha_stipple_triangles(11u + unsigned(f), funcs[f], ref, false)(gl, shim);
                    };
                    const Diff d = compare(marked, type, 48, 48);
                    CHECK(d.differing == 0);
                    covered[f] += d.covered;
                }
    CHECK(covered[0] == 0);
    CHECK(covered[7] > 5000 * std::size(refs) / 7);
    for (int f : {1, 3, 4, 5, 6}) CHECK(covered[f] > 0);
}

TEST_CASE("Polygon stipple cuts filled triangles anchored at the window corner and leaves lines and points whole as on Mesa", "[shim][fragops][stipple]") {
    // A window height that is no multiple of 32 and a viewport at an odd offset: the pattern stays on the window. (The
    // width stays a multiple of 4: compare's stencil readback packs rows at glReadPixels' default alignment.)
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (unsigned seed = 1; seed <= 4; ++seed) {
            const Scene stippled = [seed](const Gl& gl, bool shim) {
                gl.Viewport(3, 5, 40, 37);
                alpha_stipple_triangles(seed, GL_ALWAYS, 0, true)(gl, shim);
            };
            CAPTURE(type, seed);
            const Diff d = compare(stippled, type, 52, 45);
            CHECK(d.differing == 0);
            CHECK(d.covered > 200);
        }
        // White lines and points under a pattern that clears every bit but one per row: all of them drawn.
        const Scene lines = [](const Gl& gl, bool) {
            GLubyte pattern[128] = {};
            for (int r = 0; r < 32; ++r) pattern[4 * r + (r / 8)] = GLubyte(0x80 >> (r % 8));
            gl.PolygonStipple(pattern);
            gl.Enable(GL_POLYGON_STIPPLE);
            gl.Begin(GL_LINES);
            for (int i = 0; i < 8; ++i) {
                gl.Vertex3f(-0.9f, -0.85f + 0.2f * float(i), 0);
                gl.Vertex3f(0.9f, -0.8f + 0.2f * float(i), 0);
            }
            gl.End();
            gl.Begin(GL_POINTS);
            for (int i = 0; i < 16; ++i) gl.Vertex3f(-0.9f + 0.11f * float(i), 0.95f, 0);
            gl.End();
        };
        CAPTURE(type);
        const Diff d = compare(lines, type, 52, 45);
        CHECK(d.differing == 0);
        CHECK(d.covered > 8 * 40);
    }
}

TEST_CASE("Alpha test and stipple state reads back and is saved by its attribute groups and display lists as on Mesa", "[shim][fragops][alpha]") {
    constexpr int kValues = 32; // 14 per buffer type, from 0 (RGBA8) and 16 (float)
    GLfloat values[2][kValues] = {};
    GLenum errors[2][3] = {};
    GLubyte patterns[2][3][128] = {};
    for (int k = 0; k < 2; ++k) {
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
            OsmesaTarget t(k == 1, type, 8, 8, FFSHIM_FRAGOPS_DRIVER);
            const Gl& gl = t.gl;
            const bool shim = k == 1;
            auto get_float = gl_entry_point<void (*)(GLenum, GLfloat*)>(shim, "glGetFloatv");
            auto get_integer = gl_entry_point<void (*)(GLenum, GLint*)>(shim, "glGetIntegerv");
            auto is_enabled = gl_entry_point<GLboolean (*)(GLenum)>(shim, "glIsEnabled");
            auto push = gl_entry_point<void (*)(GLbitfield)>(shim, "glPushAttrib");
            auto pop = gl_entry_point<void (*)()>(shim, "glPopAttrib");
            auto get_stipple = gl_entry_point<void (*)(GLubyte*)>(shim, "glGetPolygonStipple");
            auto new_list = gl_entry_point<void (*)(GLuint, GLenum)>(shim, "glNewList");
            auto end_list = gl_entry_point<void (*)()>(shim, "glEndList");
            auto call_list = gl_entry_point<void (*)(GLuint)>(shim, "glCallList");
            int n = type == GL_FLOAT ? kValues / 2 : 0;
            auto func_and_ref = [&] {
                GLint func = 0;
                get_integer(GL_ALPHA_TEST_FUNC, &func);
                values[k][n++] = GLfloat(func);
                get_float(GL_ALPHA_TEST_REF, &values[k][n++]);
            };
            func_and_ref(); // GL_ALWAYS, 0
            GLubyte a[128], b[128];
            for (int i = 0; i < 128; ++i) a[i] = GLubyte(i * 37 + 5), b[i] = GLubyte(~a[i]);
            gl.PolygonStipple(a);
            gl.AlphaFunc(GL_GREATER, 1.5f);
            func_and_ref(); // the ref reads back clamped
            push(GL_COLOR_BUFFER_BIT | GL_POLYGON_STIPPLE_BIT);
            gl.AlphaFunc(GL_LESS, -0.25f);
            gl.Enable(GL_ALPHA_TEST);
            gl.PolygonStipple(b);
            pop();
            func_and_ref();
            values[k][n++] = is_enabled(GL_ALPHA_TEST);
            get_stipple(patterns[k][0]);
            push(GL_ENABLE_BIT);
            gl.Enable(GL_POLYGON_STIPPLE);
            gl.Enable(GL_ALPHA_TEST);
            pop();
            values[k][n++] = is_enabled(GL_POLYGON_STIPPLE);
            push(GL_POLYGON_BIT);
            gl.Enable(GL_POLYGON_STIPPLE);
            pop();
            values[k][n++] = is_enabled(GL_POLYGON_STIPPLE);
            gl.Enable(GL_POLYGON_STIPPLE);
            // A display list keeps the pattern and the test as compiled.
            new_list(1, GL_COMPILE);
            gl.PolygonStipple(b);
            gl.AlphaFunc(GL_EQUAL, 0.25f);
            end_list();
            func_and_ref(); // unchanged by the compile
            get_stipple(patterns[k][1]);
            for (GLubyte& x : b) x = 0;
            call_list(1);
            func_and_ref();
            get_stipple(patterns[k][2]);
            values[k][n++] = is_enabled(GL_POLYGON_STIPPLE);
            gl.AlphaFunc(GL_NEVER - 1, 0.5f);
            errors[k][0] = gl.GetError();
            gl.Begin(GL_TRIANGLES);
            gl.AlphaFunc(GL_LESS, 0.5f);
            gl.End();
            errors[k][1] = gl.GetError();
            errors[k][2] = gl.GetError();
        }
    }
    for (int i = 0; i < kValues; ++i) {
        CAPTURE(i);
        CHECK(values[0][i] == values[1][i]);
    }
    for (int i = 0; i < 3; ++i) CHECK(errors[0][i] == errors[1][i]);
    for (int i = 0; i < 3; ++i) CHECK(std::memcmp(patterns[0][i], patterns[1][i], 128) == 0);
    CHECK(values[1][3] == 1.0f);    // glAlphaFunc(GL_GREATER, 1.5) reads back 1
    CHECK(errors[1][0] == GL_INVALID_ENUM);
}

TEST_CASE("An all-zero stipple pattern draws as Mesa draws it before and after a context's first draw", "[shim][fragops][stipple]") {
    // On softpipe the pattern its driver starts with is not defined: a fresh process drew every pixel, a process that
    // had made contexts before drew 14 of 312 (measured), so only the pattern handed after a draw is compared there.
    const bool softpipe = std::string(FFSHIM_FRAGOPS_DRIVER) == "softpipe";
    std::size_t covered[2] = {};
    for (const bool draw_first : {false, true}) {
        if (softpipe && !draw_first) continue;
        const Scene zero = [draw_first](const Gl& gl, bool) {
            auto rect = [&](float y0, float y1) {
                gl.Begin(GL_QUADS);
                gl.Vertex3f(-0.8f, y0, 0);
                gl.Vertex3f(0.8f, y0, 0);
                gl.Vertex3f(0.8f, y1, 0);
                gl.Vertex3f(-0.8f, y1, 0);
                gl.End();
            };
            if (draw_first) rect(0.5f, 0.9f);
            const GLubyte none[128] = {};
            gl.PolygonStipple(none);
            gl.Enable(GL_POLYGON_STIPPLE);
            rect(-0.9f, 0.4f);
        };
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
            CAPTURE(draw_first, type);
            const Diff d = compare(zero, type, 32, 32);
            CHECK(d.differing == 0);
            covered[draw_first] = d.covered;
        }
    }
    // Before the first draw Mesa hands its driver no pattern: the stippled rectangle is whole. After a draw the
    // pattern is handed and the rectangle draws nothing, so only the first, smaller one is left.
    CHECK(covered[1] > 0);
    if (!softpipe) CHECK(covered[0] > 2 * covered[1]);
}
