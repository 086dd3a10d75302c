// The shim's raster stage against Mesa 22.3's own rasterizer, bit for bit: the same GL calls are
// replayed on the system libOSMesa (llvmpipe, or softpipe in test_shim_raster_softpipe) and on the
// shim, and RGBA8 pixels, float pixels (0 ulp) and stencil coverage are compared.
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
#include <random>
#include <string>
#include <string_view>
#include <vector>

#ifndef FFSHIM_RASTER_DRIVER
#define FFSHIM_RASTER_DRIVER "llvmpipe"
#endif

namespace {

// Mesa's driver is chosen once per process: fix it before the first context.
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", FFSHIM_RASTER_DRIVER, 1);
    return true;
}();

// Every call the scenes make is in the shipped table (shim_mesa_target.h fills it for either implementation).
using Gl = ffc::GlTable;

struct Target : OsmesaTarget {
    Target(bool is_shim, GLenum t, int width, int height)
        : OsmesaTarget(is_shim, t, width, height, FFSHIM_RASTER_DRIVER) {}
};

struct Diff {
    std::size_t pixels = 0, differing = 0, stencil_differing = 0;
    int max_lsb = 0;
    float max_float = 0; // largest |Mesa - shim| of a float channel
    double rate() const { return pixels ? 1.0 - double(differing) / double(pixels) : 1.0; }
};

using Scene = std::function<void(const Gl&)>;

// ffconform marks coverage with the stencil: ALWAYS / REPLACE; INCR (the default here) also sees double hits.
void prologue(const Gl& gl, GLenum stencil_pass) {
    gl.ClearColor(0, 0, 0, 0);
    gl.ClearStencil(0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    gl.Enable(GL_STENCIL_TEST);
    gl.StencilFunc(GL_ALWAYS, 1, 0xff);
    gl.StencilOp(GL_KEEP, GL_KEEP, stencil_pass);
}

// Renders the scene on Mesa and the shim (the shim under `profile`) and compares every pixel.
// With `depth_differing`, also how many pixels' depth (GL_DEPTH_COMPONENT as GL_UNSIGNED_INT) differs.
Diff compare(const Scene& scene, GLenum type, int w = 128, int h = 128, std::vector<std::uint8_t>* shim_stencil = nullptr,
             const char* profile = FFSHIM_RASTER_DRIVER, GLenum stencil_pass = GL_INCR,
             std::size_t* depth_differing = nullptr) {
    Target mesa(false, type, w, h), shim(true, type, w, h);
    ffshim_select_profile(shim.ctx, profile);
    Diff d;
    std::vector<std::uint8_t> s[2];
    std::vector<std::uint32_t> z[2];
    Target* t[2] = {&mesa, &shim};
    for (int k = 0; k < 2; ++k) {
        t[k]->bind();
        prologue(t[k]->gl, stencil_pass);
        scene(t[k]->gl);
        t[k]->gl.Finish();
        s[k] = t[k]->stencil();
        if (depth_differing) {
            z[k].assign(std::size_t(w) * std::size_t(h), 0);
            t[k]->gl.ReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, z[k].data());
        }
    }
    if (depth_differing) {
        *depth_differing = 0;
        for (std::size_t i = 0; i < z[0].size(); ++i) *depth_differing += z[0][i] != z[1][i];
    }
    d.pixels = std::size_t(w) * h;
    for (std::size_t i = 0; i < d.pixels; ++i) {
        bool same = true;
        for (int c = 0; c < 4; ++c) {
            if (type == GL_FLOAT) {
                if (std::memcmp(&mesa.rgba32f[i * 4 + c], &shim.rgba32f[i * 4 + c], 4) != 0) same = false;
                d.max_float = std::max(d.max_float, std::fabs(mesa.rgba32f[i * 4 + c] - shim.rgba32f[i * 4 + c]));
            } else {
                const int diff = std::abs(int(mesa.rgba8[i * 4 + c]) - int(shim.rgba8[i * 4 + c]));
                d.max_lsb = std::max(d.max_lsb, diff);
                if (diff) same = false;
            }
        }
        if (!same && type == GL_FLOAT && std::getenv("FFSHIM_DUMP") && d.differing < 5)
            std::printf("  px %zu,%zu mesa %a %a %a %a shim %a %a %a %a\n", i % w, i / w, mesa.rgba32f[i * 4],
                        mesa.rgba32f[i * 4 + 1], mesa.rgba32f[i * 4 + 2], mesa.rgba32f[i * 4 + 3], shim.rgba32f[i * 4],
                        shim.rgba32f[i * 4 + 1], shim.rgba32f[i * 4 + 2], shim.rgba32f[i * 4 + 3]);
        if (s[0][i] != s[1][i]) {
            same = false;
            ++d.stencil_differing;
        }
        if (!same) ++d.differing;
    }
    if (shim_stencil) *shim_stencil = s[1];
    return d;
}

void report(const char* what, const Diff& d) {
    UNSCOPED_INFO(what << ": " << d.pixels - d.differing << "/" << d.pixels << " pixels identical ("
                       << 100.0 * d.rate() << "%), stencil differing " << d.stencil_differing
                       << ", max " << d.max_lsb << " LSB, max float " << d.max_float);
    std::printf("[%s] %s: %zu/%zu identical (%.4f%%), stencil differing %zu, max %d LSB, max float %g\n",
                FFSHIM_RASTER_DRIVER, what, d.pixels - d.differing, d.pixels, 100.0 * d.rate(), d.stencil_differing,
                d.max_lsb, double(d.max_float));
}

float urand(std::mt19937& r, float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(r);
}

Scene random_triangles(unsigned seed, int n, float extent, bool flat, bool depth) {
    return [=](const Gl& gl) {
        std::mt19937 r(seed);
        gl.ShadeModel(flat ? GL_FLAT : GL_SMOOTH);
        if (depth) {
            gl.Enable(GL_DEPTH_TEST);
            gl.DepthFunc(GL_LESS);
        }
        gl.Begin(GL_TRIANGLES);
        for (int i = 0; i < n * 3; ++i) {
            gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
            gl.Vertex3f(urand(r, -extent, extent), urand(r, -extent, extent), depth ? urand(r, -1, 1) : 0.0f);
        }
        gl.End();
    };
}

// A perspective view: glFrustum(-1, 1, -1, 1, 1.5, 20), the modelview 4 units back.
void frustum_view(const Gl& gl) {
    gl.MatrixMode(GL_PROJECTION);
    gl.LoadIdentity();
    gl.Frustum(-1, 1, -1, 1, 1.5, 20);
    gl.MatrixMode(GL_MODELVIEW);
    gl.LoadIdentity();
    gl.Translatef(0, 0, -4);
}

// NDC of pixel coordinate p (in pixels, window space) for a size-s viewport.
float ndc(float p, int s) { return p * 2.0f / float(s) - 1.0f; }

} // namespace

TEST_CASE("600 random smooth triangles match Mesa bit for bit", "[shim][raster]") {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        CAPTURE(type);
        const Diff d = compare(random_triangles(1, 600, 1.0f, false, false), type, 256, 256);
        report(type == GL_FLOAT ? "random smooth, float" : "random smooth, rgba8", d);
        CHECK(d.differing == 0); // tolerance: none
    }
}

TEST_CASE("600 random flat-shaded triangles match Mesa bit for bit", "[shim][raster]") {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        const Diff d = compare(random_triangles(2, 600, 1.0f, true, false), type, 256, 256);
        report(type == GL_FLOAT ? "random flat, float" : "random flat, rgba8", d);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("overlapping random triangles with the depth test match Mesa", "[shim][raster]") {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        const Diff d = compare(random_triangles(3, 300, 1.0f, false, true), type, 128, 128);
        report("depth-tested random", d);
        CHECK(d.differing == 0);
    }
}

// Triangles in an S x S viewport (S = 64) with vertices on pixel centres and pixel edges.
Scene fill_rule_triangles(int S) {
    return [S](const Gl& gl) {
        gl.Begin(GL_TRIANGLES);
        // Every combination of centre (k + 0.5) and edge (k) coordinates, both windings.
        const float offs[2] = {0.5f, 0.0f};
        int cell = 0;
        for (float ox : offs)
            for (float oy : offs)
                for (int wind = 0; wind < 2; ++wind)
                    for (int shape = 0; shape < 3; ++shape, ++cell) {
                        const float bx = float((cell % 6) * 10 + 1) + ox, by = float((cell / 6) * 10 + 1) + oy;
                        float xs[3] = {bx, bx + 8, bx}, ys[3] = {by, by, by + 8};
                        if (shape == 1) { xs[1] = bx + 8; ys[1] = by + 8; }
                        if (shape == 2) { xs[2] = bx + 4; ys[2] = by + 8; }
                        const int order[2][3] = {{0, 1, 2}, {0, 2, 1}};
                        for (int v = 0; v < 3; ++v) {
                            const int k = order[wind][v];
                            gl.Color4f(float(k == 0), float(k == 1), float(k == 2), 1);
                            gl.Vertex3f(ndc(xs[k], S), ndc(ys[k], S), 0);
                        }
                    }
        gl.End();
    };
}

TEST_CASE("triangles with vertices on pixel centres and pixel edges follow Mesa's fill rule", "[shim][raster]") {
    const int S = 64;
    const Diff d = compare(fill_rule_triangles(S), GL_UNSIGNED_BYTE, S, S);
    report("pixel-centre/edge vertices", d);
    CHECK(d.differing == 0);
}

TEST_CASE("triangles sharing edges cover every pixel exactly once", "[shim][raster]") {
    constexpr int S = 96;
    auto scene = [](const Gl& gl) {
        // A fan and a strip of thin triangles over a 2-D grid of jittered points.
        std::mt19937 r(7);
        const int N = 9;
        float px[N][N], py[N][N];
        for (int j = 0; j < N; ++j)
            for (int i = 0; i < N; ++i) {
                const float jx = (i == 0 || i == N - 1) ? 0 : urand(r, -3, 3);
                const float jy = (j == 0 || j == N - 1) ? 0 : urand(r, -3, 3);
                px[j][i] = ndc(8.0f + float(i) * 10.0f + jx, S);
                py[j][i] = ndc(8.0f + float(j) * 10.0f + jy, S);
            }
        for (int j = 0; j + 1 < N; ++j) {
            gl.Begin(GL_TRIANGLE_STRIP);
            for (int i = 0; i < N; ++i) {
                gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                gl.Vertex3f(px[j][i], py[j][i], 0);
                gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                gl.Vertex3f(px[j + 1][i], py[j + 1][i], 0);
            }
            gl.End();
        }
    };
    std::vector<std::uint8_t> st;
    const Diff d = compare(scene, GL_UNSIGNED_BYTE, S, S, &st);
    report("shared edges (strips)", d);
    CHECK(d.differing == 0);
    // Invariant: inside the grid (pixel centres 9..87 away from the jittered border) no pixel is
    // hit twice and none is missed.
    int doubles = 0, gaps = 0;
    for (int y = 10; y < 86; ++y)
        for (int x = 10; x < 86; ++x) {
            doubles += st[std::size_t(y) * S + x] > 1;
            gaps += st[std::size_t(y) * S + x] == 0;
        }
    CHECK(doubles == 0);
    CHECK(gaps == 0);
}

// 400 triangles in an S x S viewport (S = 64): tiny, slivers, zero-area (a repeated vertex) and long slivers.
Scene tiny_triangles(int S) {
    return [S](const Gl& gl) {
        std::mt19937 r(11);
        gl.Begin(GL_TRIANGLES);
        for (int i = 0; i < 400; ++i) {
            const float cx = urand(r, 2, 62), cy = urand(r, 2, 62);
            const int kind = i % 4;
            float x[3], y[3];
            for (int v = 0; v < 3; ++v) {
                const float s = kind == 0 ? 0.6f : 3.0f;
                x[v] = cx + urand(r, -s, s);
                y[v] = cy + urand(r, -s, s);
            }
            if (kind == 1) { x[2] = x[0] + (x[1] - x[0]) * 0.5f + 0.01f; y[2] = y[0] + (y[1] - y[0]) * 0.5f; } // sliver
            if (kind == 2) { x[2] = x[0]; y[2] = y[0]; } // zero area (repeated vertex)
            if (kind == 3) { x[1] = x[0] + 20; y[1] = y[0] + 0.3f; } // long sliver
            for (int v = 0; v < 3; ++v) {
                gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                gl.Vertex3f(ndc(x[v], S), ndc(y[v], S), 0);
            }
        }
        gl.End();
    };
}

TEST_CASE("tiny, sliver and zero-area triangles match Mesa", "[shim][raster]") {
    const int S = 64;
    const Scene scene = tiny_triangles(S);
    const Diff d = compare(scene, GL_UNSIGNED_BYTE, S, S);
    report("tiny/sliver/zero-area", d);
    CHECK(d.differing == 0);
    const Diff f = compare(scene, GL_FLOAT, S, S);
    report("tiny/sliver/zero-area, float", f);
    CHECK(f.differing == 0);
}

TEST_CASE("large triangles crossing the side planes are clipped as Mesa clips them", "[shim][raster]") {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        const Diff d = compare(random_triangles(5, 60, 4.0f, false, false), type, 128, 128);
        report(type == GL_FLOAT ? "large/side-clipped, float" : "large/side-clipped, rgba8", d);
        CHECK(d.differing == 0);
        const Diff f = compare(random_triangles(6, 60, 4.0f, true, false), type, 128, 128);
        report("large/side-clipped, flat", f);
        CHECK(f.differing == 0);
    }
}

TEST_CASE("triangles with w != 1 crossing the near and far planes match Mesa", "[shim][raster]") {
    auto scene = [](const Gl& gl) {
        std::mt19937 r(9);
        gl.Enable(GL_DEPTH_TEST);
        gl.Begin(GL_TRIANGLES);
        for (int i = 0; i < 150; ++i)
            for (int v = 0; v < 3; ++v) {
                const float w = urand(r, 0.3f, 3.0f);
                gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
                gl.Vertex4f(urand(r, -1.3f, 1.3f) * w, urand(r, -1.3f, 1.3f) * w, urand(r, -2.0f, 2.0f) * w, w);
            }
        gl.End();
    };
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        const Diff d = compare(scene, type, 128, 128);
        report(type == GL_FLOAT ? "near/far + w, float" : "near/far + w, rgba8", d);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("every glBegin primitive type decomposes as llvmpipe's setup receives it", "[shim][raster]") {
    for (GLenum shade : {GL_SMOOTH, GL_FLAT}) {
        for (GLenum mode : {GL_TRIANGLE_STRIP, GL_TRIANGLE_FAN, GL_QUADS, GL_QUAD_STRIP, GL_POLYGON}) {
            CAPTURE(shade, mode);
            auto scene = [=](const Gl& gl) {
                std::mt19937 r(mode * 31 + shade);
                gl.ShadeModel(shade);
                gl.Begin(mode);
                for (int i = 0; i < 12; ++i) {
                    const float a = float(i) * 0.5f;
                    const float rad = (mode == GL_POLYGON || mode == GL_TRIANGLE_FAN) ? 0.9f : 0.2f + 0.06f * float(i);
                    gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                    if (mode == GL_POLYGON || mode == GL_TRIANGLE_FAN)
                        gl.Vertex3f(rad * std::cos(a), rad * std::sin(a), 0);
                    else
                        gl.Vertex3f(-0.9f + 0.15f * float(i), (i & 1) ? 0.6f : -0.5f + urand(r, -0.2f, 0.2f), 0);
                }
                gl.End();
            };
            const Diff d = compare(scene, GL_FLOAT, 96, 96);
            report("primitive decomposition", d);
            CHECK(d.differing == 0);
        }
    }
}

TEST_CASE("quads with a vertex outside the view volume are split as draw's clipper splits them", "[shim][raster]") {
    for (GLenum shade : {GL_SMOOTH, GL_FLAT}) {
        auto scene = [=](const Gl& gl) {
            std::mt19937 r(77);
            gl.ShadeModel(shade);
            gl.Begin(GL_QUADS);
            for (int q = 0; q < 8; ++q)
                for (int v = 0; v < 4; ++v) {
                    const float cx = -0.6f + 0.4f * float(q % 4), cy = q < 4 ? -0.4f : 0.5f;
                    const float dx = (v == 1 || v == 2) ? 0.3f : -0.3f, dy = v >= 2 ? 0.35f : -0.3f;
                    gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                    gl.Vertex3f(cx + dx + urand(r, -0.1f, 0.1f), cy + dy + (q == 7 && v == 2 ? 1.0f : 0.0f), 0);
                }
            gl.End();
        };
        const Diff d = compare(scene, GL_FLOAT, 96, 96);
        report("clipped quads", d);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("perspective projections and transforms match Mesa", "[shim][raster]") {
    auto scene = [](const Gl& gl) {
        std::mt19937 r(21);
        frustum_view(gl);
        gl.Rotatef(30, 1, 1, 0);
        gl.Scalef(1.2f, 1.0f, 0.8f);
        gl.Enable(GL_DEPTH_TEST);
        gl.Begin(GL_TRIANGLES);
        for (int i = 0; i < 200; ++i)
            for (int v = 0; v < 3; ++v) {
                gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                gl.Vertex3f(urand(r, -2.5f, 2.5f), urand(r, -2.5f, 2.5f), urand(r, -3.5f, 3.5f));
            }
        gl.End();
    };
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        const Diff d = compare(scene, type, 128, 128);
        report(type == GL_FLOAT ? "frustum + transforms, float" : "frustum + transforms, rgba8", d);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("face culling and glFrontFace select the same triangles as Mesa", "[shim][raster]") {
    for (GLenum front : {GL_CCW, GL_CW})
        for (GLenum cull : {GL_BACK, GL_FRONT, GL_FRONT_AND_BACK}) {
            auto scene = [=](const Gl& gl) {
                gl.FrontFace(front);
                gl.Enable(GL_CULL_FACE);
                gl.CullFace(cull);
                random_triangles(13, 100, 1.0f, false, false)(gl);
            };
            const Diff d = compare(scene, GL_UNSIGNED_BYTE, 96, 96);
            report("culling", d);
            CHECK(d.differing == 0);
        }
}

TEST_CASE("two-sided lighting picks the back colour by the fixed-point area sign", "[shim][raster]") {
    auto scene = [](const Gl& gl) {
        const float white[4] = {1, 1, 1, 1}, red[4] = {1, 0, 0, 1}, blue[4] = {0, 0, 1, 1};
        gl.Enable(GL_LIGHTING);
        gl.Enable(GL_LIGHT0);
        gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, 1);
        gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, white);
        gl.Materialfv(GL_FRONT, GL_DIFFUSE, red);
        gl.Materialfv(GL_BACK, GL_DIFFUSE, blue);
        gl.Normal3f(0, 0, 1);
        random_triangles(17, 100, 1.0f, false, false)(gl);
    };
    const Diff d = compare(scene, GL_UNSIGNED_BYTE, 96, 96);
    report("two-sided lighting", d);
    CHECK(d.differing == 0);
}

TEST_CASE("a longer randomized comparison over 40 seeds matches Mesa", "[shim][raster]") {
    Diff total;
    // Under the sanitizers 10 of the seeds (the same code; the release build runs all 40).
#ifdef FFCONFORM_SANITIZED
    constexpr unsigned kSeeds = 10;
#else
    constexpr unsigned kSeeds = 40;
#endif
    for (unsigned seed = 100; seed < 100 + kSeeds; ++seed) {
        const Diff d = compare(random_triangles(seed, 200, 1.5f, seed & 1, seed & 2), seed & 4 ? GL_FLOAT : GL_UNSIGNED_BYTE, 128, 128);
        total.pixels += d.pixels;
        total.differing += d.differing;
        total.max_lsb = std::max(total.max_lsb, d.max_lsb);
    }
    report("40 seeds", total);
    CHECK(total.differing == 0);
}

// Issue 20: ffconform's own frame marks coverage with GL_REPLACE (or a state keeps the stencil), which llvmpipe's
// profile draws in its one-pass AVX2 loop (rs_llvmpipe.cpp triangle_rows_avx2) where no other step applies: smooth
// and flat, perspective-correct (w != 1) and with the secondary colour added (separate specular), without and with
// the depth test (LESS, LEQUAL, and a depth mask off), into both buffer types; every pixel, float bit, stencil value
// and depth value compared.
TEST_CASE("triangles under coverage marking (GL_REPLACE, GL_KEEP) match Mesa bit for bit, depth included",
          "[shim][raster]") {
    struct Variant {
        const char* what;
        bool flat, lit;
        GLenum depth; // GL_NONE: no depth test
        bool depth_mask;
    };
    const Variant variants[] = {{"smooth", false, false, GL_NONE, true},     {"flat", true, false, GL_NONE, true},
                                {"smooth, LESS", false, false, GL_LESS, true}, {"flat, LEQUAL", true, false, GL_LEQUAL, true},
                                {"lit, separate specular, LEQUAL", false, true, GL_LEQUAL, true},
                                {"smooth, LESS, depth mask off", false, false, GL_LESS, false}};
    // Under the sanitizers softpipe's twin draws the GL_REPLACE pass only (17 s there with both; GL_KEEP runs the same
    // code); llvmpipe's, whose one-pass loop this is about, and the release build draw both.
#ifdef FFCONFORM_SANITIZED
    const bool both_passes = std::string_view(FFSHIM_RASTER_DRIVER) != "softpipe";
#else
    const bool both_passes = true;
#endif
    for (const Variant& v : variants)
        for (GLenum pass : {GL_REPLACE, GL_KEEP})
            for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
                if (pass == GL_KEEP && !both_passes) continue;
                CAPTURE(v.what, pass, type);
                auto scene = [&v](const Gl& gl) {
                    std::mt19937 r(77);
                    frustum_view(gl);
                    gl.Rotatef(25, 1, 0.5f, 0);
                    gl.ShadeModel(v.flat ? GL_FLAT : GL_SMOOTH);
                    if (v.depth != GL_NONE) {
                        gl.Enable(GL_DEPTH_TEST);
                        gl.DepthFunc(v.depth);
                    }
                    if (v.lit) {
                        const float white[4] = {1, 1, 1, 1}, pos[4] = {0.3f, 0.5f, 1.0f, 0.0f};
                        const float shine[4] = {0.9f, 0.8f, 0.6f, 1.0f};
                        gl.Enable(GL_LIGHTING);
                        gl.Enable(GL_LIGHT0);
                        gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, white);
                        gl.Lightfv(GL_LIGHT0, GL_SPECULAR, white);
                        gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
                        gl.Enable(GL_COLOR_MATERIAL);
                        gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
                        gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, shine);
                        gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, 8.0f);
                    }
                    gl.Begin(GL_TRIANGLES);
                    for (int i = 0; i < 300; ++i) {
                        if (i == 150 && !v.depth_mask) {
                            gl.End();
                            gl.DepthMask(GL_FALSE); // the second half tested against the first, not written
                            gl.Begin(GL_TRIANGLES);
                        }
                        // Small triangles (a few pixels, as on the suite's meshes) and some large ones.
                        const float size = i % 10 == 0 ? 2.5f : 0.25f;
                        const float cx = urand(r, -2.5f, 2.5f), cy = urand(r, -2.5f, 2.5f), cz = urand(r, -2.5f, 2.5f);
                        for (int k = 0; k < 3; ++k) {
                            gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
                            if (v.lit) gl.Normal3f(urand(r, -1, 1), urand(r, -1, 1), urand(r, 0, 1));
                            gl.Vertex3f(cx + urand(r, -size, size), cy + urand(r, -size, size), cz + urand(r, -size, size));
                        }
                    }
                    gl.End();
                };
                std::size_t depth_differing = 0;
                const Diff d = compare(scene, type, 128, 128, nullptr, FFSHIM_RASTER_DRIVER, pass, &depth_differing);
                report("coverage marking", d);
                CHECK(d.differing == 0);
                CHECK(d.stencil_differing == 0);
                CHECK(depth_differing == 0);
            }
}

// Lines and points (issue 17): random primitives of random widths, sizes and stipples, some crossing the side
// planes (llvmpipe keeps them whole inside its guard band, softpipe clips them) and the near and far planes, with w
// != 1 for perspective-correct colours, under the depth test (GL_LEQUAL: a later fragment at the same depth wins,
// so double hits show). Every pixel, every float bit and the stencil (INCR: how often each pixel was hit) compared.
struct LineSceneOptions {
    unsigned seed = 1;
    int primitives = 60;
    bool points = false;
    bool flat = false;
    bool stipple = false;
    bool lit = false;
    bool specular = false; // lit, with GL_SEPARATE_SPECULAR_COLOR: the secondary colour added per fragment
};

Scene random_lines(const LineSceneOptions& o) {
    return [o](const Gl& gl) {
        std::mt19937 r(o.seed);
        gl.ShadeModel(o.flat ? GL_FLAT : GL_SMOOTH);
        gl.Enable(GL_DEPTH_TEST);
        gl.DepthFunc(GL_LEQUAL);
        if (o.lit) {
            const float white[4] = {1, 1, 1, 1}, pos[4] = {0.3f, 0.5f, 1.0f, 0.0f};
            gl.Enable(GL_LIGHTING);
            gl.Enable(GL_LIGHT0);
            gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, white);
            gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
            gl.Enable(GL_COLOR_MATERIAL);
            if (o.specular) {
                const float shine[4] = {0.9f, 0.8f, 0.6f, 1.0f};
                gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
                gl.Lightfv(GL_LIGHT0, GL_SPECULAR, white);
                gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, shine);
                gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, 8.0f);
            }
        }
        const float widths[] = {1.0f, 1.0f, 0.5f, 1.25f, 1.5f, 2.0f, 2.5f, 3.0f, 4.6f, 7.0f, 10.0f};
        const GLenum modes[] = {GL_LINES, GL_LINE_STRIP, GL_LINE_LOOP};
        for (int p = 0; p < o.primitives; ++p) {
            const float width = widths[r() % std::size(widths)];
            if (o.points) gl.PointSize(width);
            else gl.LineWidth(width);
            if (o.stipple) {
                if (r() % 4 == 0) {
                    gl.Disable(GL_LINE_STIPPLE);
                } else {
                    gl.Enable(GL_LINE_STIPPLE);
                    gl.LineStipple(GLint(1 + r() % 4), GLushort(r() & 0xffff));
                }
            }
            const GLenum mode = o.points ? GL_POINTS : modes[r() % 3];
            const int n = o.points ? 4 : 2 + int(r() % 4);
            gl.Begin(mode);
            for (int i = 0; i < n; ++i) {
                gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1));
                if (o.lit) gl.Normal3f(urand(r, -1, 1), urand(r, -1, 1), urand(r, 0, 1));
                const float w = r() % 2 ? 1.0f : urand(r, 0.5f, 2.0f);
                // Mostly on screen; one coordinate in eight off a side plane, one z in eight past near or far.
                const float x = r() % 8 ? urand(r, -1, 1) : urand(r, -1.6f, 1.6f);
                const float y = r() % 8 ? urand(r, -1, 1) : urand(r, -1.6f, 1.6f);
                const float z = r() % 8 ? urand(r, -0.9f, 0.9f) : urand(r, -1.5f, 1.5f);
                gl.Vertex4f(x * w, y * w, z * w, w);
            }
            gl.End();
        }
    };
}

void check_lines(const char* what, const LineSceneOptions& o) {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        CAPTURE(what, type, o.seed);
        const Diff d = compare(random_lines(o), type, 96, 96);
        report(what, d);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("random lines of random widths match Mesa bit for bit", "[shim][raster][lines]") {
    for (unsigned seed = 1; seed <= 4; ++seed) {
        LineSceneOptions o;
        o.seed = seed;
        o.flat = seed == 3;
        check_lines("random lines", o);
    }
}

TEST_CASE("random stippled lines match Mesa bit for bit", "[shim][raster][lines]") {
    for (unsigned seed = 11; seed <= 13; ++seed) {
        LineSceneOptions o;
        o.seed = seed;
        o.stipple = true;
        check_lines("random stippled lines", o);
    }
}

TEST_CASE("random points of random sizes match Mesa bit for bit", "[shim][raster][lines]") {
    for (unsigned seed = 21; seed <= 23; ++seed) {
        LineSceneOptions o;
        o.seed = seed;
        o.points = true;
        o.flat = seed == 22;
        check_lines("random points", o);
    }
}

TEST_CASE("lit lines and points match Mesa bit for bit", "[shim][raster][lines]") {
    for (bool points : {false, true}) {
        LineSceneOptions o;
        o.seed = 31;
        o.points = points;
        o.lit = true;
        check_lines(points ? "lit points" : "lit lines", o);
    }
}

TEST_CASE("lit lines and points with a separate specular colour match Mesa bit for bit", "[shim][raster][lines]") {
    for (bool points : {false, true})
        for (bool flat : {false, true}) {
            LineSceneOptions o;
            o.seed = 41 + unsigned(points) * 2 + unsigned(flat);
            o.points = points;
            o.flat = flat;
            o.lit = true;
            o.specular = true;
            check_lines(points ? "lit points, separate specular" : "lit lines, separate specular", o);
        }
}

// Lines and points on the pixel grid: ends on pixel centres, pixel edges and quarter pixels, slopes of small ratios
// (0, 1/3, 1/2, 2/3, 1, 3/2, 2, 3, vertical: both directions), so that edges pass exactly through pixel centres and a
// row's first or last pixel is decided by the fill rule, in widths 1 to 4 and point sizes 1 to 5. Every pixel and
// the stencil (INCR: a pixel hit twice shows) compared.
Scene grid_lines(int S, bool points) {
    return [S, points](const Gl& gl) {
        const float offs[3] = {0.5f, 0.0f, 0.25f};
        const int steps[][2] = {{6, 0}, {6, 2}, {6, 3}, {6, 4}, {6, 6}, {4, 6}, {3, 6}, {2, 6}, {0, 6}};
        const float widths[] = {1.0f, 2.0f, 3.0f, 1.5f, 4.0f, 2.5f, 5.0f};
        int cell = 0;
        for (float ox : offs)
            for (float oy : offs)
                for (int k = 0; k < int(std::size(steps)); ++k, ++cell) {
                    const float width = widths[cell % std::size(widths)];
                    const float bx = float((cell % 9) * 10 + 2) + ox, by = float((cell / 9) * 10 + 2) + oy;
                    const bool flip_x = cell % 2, flip_y = (cell / 2) % 2; // every direction
                    const float x0 = flip_x ? bx + 6 : bx, y0 = flip_y ? by + 6 : by;
                    const float x1 = x0 + float(flip_x ? -steps[k][0] : steps[k][0]);
                    const float y1 = y0 + float(flip_y ? -steps[k][1] : steps[k][1]);
                    if (points) gl.PointSize(width);
                    else gl.LineWidth(width);
                    gl.Begin(points ? GL_POINTS : GL_LINES);
                    gl.Color4f(1, float(cell % 3) / 2.0f, 0.25f, 1);
                    gl.Vertex3f(ndc(x0, S), ndc(y0, S), 0);
                    gl.Color4f(0, 0.5f, float(cell % 5) / 4.0f, 1);
                    gl.Vertex3f(ndc(x1, S), ndc(y1, S), 0);
                    gl.End();
                }
    };
}

TEST_CASE("lines and points with ends on pixel centres and pixel edges follow Mesa's rules", "[shim][raster][lines]") {
    const int S = 96;
    for (bool points : {false, true})
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
            CAPTURE(points, type);
            const Diff d = compare(grid_lines(S, points), type, S, S);
            report(points ? "grid points" : "grid lines", d);
            CHECK(d.differing == 0);
            CHECK(d.stencil_differing == 0);
        }
}

#ifndef FFSHIM_RASTER_SOFTPIPE
// shim:fast's own raster (eight pixels per step, edge functions in int32 where they fit, colours as planes)
// against llvmpipe, in ffconform's state (stencil ALWAYS/REPLACE marking coverage). Coverage and depth are
// llvmpipe's bit for bit, so the stencil planes match and, depth-tested, the same triangle wins every pixel;
// with w = 1 the perspective-correct colours are the planes, so a colour differs only by rounding: at most 1
// LSB (in under 1% of the pixels), or 2^-16 in float (1/256 LSB). Triangles of every size: 256x256 ones
// overflow int32 and take the int64 path.
TEST_CASE("shim:fast covers and depth-tests as llvmpipe, its colours within 1 LSB", "[shim][raster][fast]") {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT})
        for (bool depth : {false, true}) {
            CAPTURE(type, depth);
            const Diff d = compare(random_triangles(depth ? 5 : 4, 600, 1.0f, false, depth), type, 256, 256,
                                   nullptr, "fast", GL_REPLACE);
            report(type == GL_FLOAT ? "fast, random smooth, float" : "fast, random smooth, rgba8", d);
            CHECK(d.stencil_differing == 0);
            CHECK(d.max_lsb <= 1);
            CHECK(d.max_float <= 0x1p-16f);
            if (type == GL_UNSIGNED_BYTE)
                CHECK(d.differing < d.pixels / 100); // a real difference hides in no 1 LSB
        }
    const int S = 64;
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT})
        for (const Scene& scene : {tiny_triangles(S), fill_rule_triangles(S)}) {
            const Diff d = compare(scene, type, S, S, nullptr, "fast", GL_REPLACE);
            report(type == GL_FLOAT ? "fast, tiny/sliver/zero-area or on pixel centres, float"
                                    : "fast, tiny/sliver/zero-area or on pixel centres",
                   d);
            CHECK(d.stencil_differing == 0);
            CHECK(d.max_lsb <= 1);
            CHECK(d.max_float <= 0x1p-16f);
        }
}

// shim:fast sets up a triangle under 32 pixels each way in int32 from its vertices, a larger one through the general
// setup: triangles of 29 to 35 pixels, of both windings, culled or not, half with their vertices on pixel centres, some
// past the framebuffer's edges (a viewport larger than it, so that no vertex is clipped but the pixel rectangle is),
// cover and depth-test as llvmpipe's.
TEST_CASE("shim:fast's small-triangle setup covers as llvmpipe on both sides of its 32-pixel limit",
          "[shim][raster][fast]") {
    const int S = 96;
    for (bool cull : {false, true}) {
        auto scene = [=](const Gl& gl) {
            std::mt19937 r(cull ? 23 : 29);
            gl.Viewport(-16, -16, S + 32, S + 32);
            gl.Enable(GL_DEPTH_TEST);
            gl.DepthFunc(GL_LESS);
            if (cull) gl.Enable(GL_CULL_FACE);
            gl.Begin(GL_TRIANGLES);
            for (int i = 0; i < 300; ++i) {
                const float w = urand(r, 29.0f, 35.0f), h = urand(r, 29.0f, 35.0f);
                const float x0 = urand(r, -12.0f, float(S) + 12.0f - w), y0 = urand(r, -12.0f, float(S) + 12.0f - h);
                // Corners of the w x h box: a right triangle, or one with its third vertex inside the top edge.
                float x[3] = {x0, x0 + w, i % 2 ? x0 : x0 + urand(r, 0.0f, w)};
                float y[3] = {y0, y0 + urand(r, 0.0f, h), y0 + h};
                if (i % 3 == 0) std::swap(x[1], x[2]), std::swap(y[1], y[2]); // the other winding
                if (i % 4 < 2) // on pixel centres: edges through centres, where the fill rule decides
                    for (int v = 0; v < 3; ++v) x[v] = std::floor(x[v]) + 0.5f, y[v] = std::floor(y[v]) + 0.5f;
                for (int v = 0; v < 3; ++v) {
                    gl.Color4f(urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1);
                    gl.Vertex3f(ndc(x[v] + 16.0f, S + 32), ndc(y[v] + 16.0f, S + 32), urand(r, -1, 1));
                }
            }
            gl.End();
        };
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
            CAPTURE(cull, type);
            const Diff d = compare(scene, type, S, S, nullptr, "fast", GL_REPLACE);
            report(type == GL_FLOAT ? "fast, 29-35 px triangles, float" : "fast, 29-35 px triangles, rgba8", d);
            CHECK(d.stencil_differing == 0);
            CHECK(d.max_lsb <= 1);
            CHECK(d.max_float <= 0x1p-16f);
        }
    }
}

TEST_CASE("shim:fast's flat-shaded triangles are llvmpipe's bit for bit", "[shim][raster][fast]") {
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        const Diff d =
            compare(random_triangles(6, 600, 1.0f, true, true), type, 256, 256, nullptr, "fast", GL_REPLACE);
        report(type == GL_FLOAT ? "fast, random flat, float" : "fast, random flat, rgba8", d);
        CHECK(d.differing == 0);
    }
}
#endif

// An unlit draw's colour (docs/mesa-facts.md, "Unlit colour"): Mesa interpolates it only where its vbo made the colour
// a per-vertex attribute; otherwise the fixed-function fragment program reads the current colour as a uniform, exact
// at every pixel where an interpolated constant wobbles in the last bits. Each call pattern under a perspective
// projection, every float bit and pixel against Mesa.
TEST_CASE("unlit draws interpolate the colour only where Mesa's vbo holds it per vertex", "[shim][raster]") {
    struct Pattern {
        const char* name;
        int id;
    };
    const Pattern patterns[] = {
        {"glColor before glBegin: a uniform", 0},
        {"glColor once inside glBegin: interpolated", 1},
        {"glColor at every vertex: interpolated", 2},
        {"a 3-vertex primitive with colours then glColor outside: still per vertex", 3},
        {"a 12-vertex primitive with colours then a primitive without: still per vertex", 5},
        {"a state change between them: a uniform again", 6},
        {"a display list with glColor outside glBegin: a uniform", 9},
        {"a display list with glColor inside glBegin: interpolated", 10},
        {"an out-of-range glColor before glBegin: the clamped uniform", 11},
        {"12 vertices without colour then glColor outside: a uniform", 12},
        {"3 vertices without colour then glColor outside: per vertex", 13},
    };
    for (const Pattern& p : patterns) {
        auto scene = [&](const Gl& gl) {
            frustum_view(gl);
            gl.Enable(GL_DEPTH_TEST);
            std::mt19937 r(21);
            auto color = [&] { gl.Color4f(0.9f, 0.7f, 0.2f, 1.0f); };
            auto triangles = [&](int n, bool color_each) {
                gl.Begin(GL_TRIANGLES);
                for (int i = 0; i < n * 3; ++i) {
                    if (color_each) color();
                    gl.Vertex3f(urand(r, -2.5f, 2.5f), urand(r, -2.5f, 2.5f), urand(r, -3.5f, 3.5f));
                }
                gl.End();
            };
            switch (p.id) {
            case 0: color(); triangles(60, false); break;
            case 1:
                gl.Begin(GL_TRIANGLES);
                color();
                for (int i = 0; i < 180; ++i) gl.Vertex3f(urand(r, -2.5f, 2.5f), urand(r, -2.5f, 2.5f), urand(r, -3.5f, 3.5f));
                gl.End();
                break;
            case 2: triangles(60, true); break;
            case 3: triangles(1, true); color(); triangles(60, false); break;
            case 5: triangles(4, true); triangles(60, false); break;
            case 6: triangles(4, true); gl.DepthFunc(GL_LEQUAL); triangles(60, false); break;
            case 9:
            case 10:
                gl.NewList(5, GL_COMPILE);
                if (p.id == 9) color();
                triangles(60, p.id == 10);
                gl.EndList();
                gl.CallList(5);
                break;
            case 11: gl.Color4f(1.5f, -0.5f, 0.2f, 1.0f); triangles(60, false); break;
            case 12: triangles(4, false); color(); triangles(60, false); break;
            case 13: triangles(1, false); color(); triangles(60, false); break;
            }
        };
        for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
            CAPTURE(p.name, type);
            const Diff d = compare(scene, type, 96, 96);
            report(p.name, d);
            CHECK(d.differing == 0);
        }
    }
}
