// Issue 17, blending: the shim against Mesa 22.3 in the same process, bit for bit. The same GL calls on the system
// libOSMesa (llvmpipe, or softpipe in test_shim_blend_softpipe) and on the shim: a destination of known values drawn
// as one point per pixel, then a source of other values over it with blending on; every factor and equation, the
// constant colour, separate RGB and alpha state, glColorMask, unorm8 and float buffers. The blend state's queries,
// errors and glPushAttrib/glPopAttrib groups are compared with Mesa's too.
#include "ffshim/api.h"
#include "shim_mesa_target.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#ifndef FFSHIM_BLEND_DRIVER
#define FFSHIM_BLEND_DRIVER "llvmpipe"
#endif

namespace {

const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", FFSHIM_BLEND_DRIVER, 1);
    return true;
}();

using Gl = ffc::GlTable;

// 64 x 64 pixels: the red channel's source and destination each walk 0..255 in steps of 4 (docs/mesa-facts.md,
// "Blending": measured at 128 x 128 and steps of 2 too, kSize 128 with the multipliers below halved).
constexpr int kSize = 64;

// A value per pixel and channel: red walks source x against destination y, the others mix x and y.
float channel_value(int x, int y, int ch, bool source) {
    const unsigned v = source ? (ch == 0 ? 4u * x + 1u : ch == 1 ? 4u * y : ch == 2 ? 7u * x + 3u * y : 11u * y + 5u * x + 3u)
                              : (ch == 0 ? 4u * y : ch == 1 ? 4u * x + 1u : ch == 2 ? 5u * x + 9u * y : 13u * x + 3u * y + 1u);
    return static_cast<float>(v & 255u) / 255.0f;
}

void points(const Gl& gl, bool source) {
    gl.Begin(GL_POINTS);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            gl.Color4f(channel_value(x, y, 0, source), channel_value(x, y, 1, source), channel_value(x, y, 2, source),
                       channel_value(x, y, 3, source));
            gl.Vertex3f(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, 0.0f);
        }
    gl.End();
}

// The source as smooth-shaded triangles instead (llvmpipe's span writer blends their spans): an irregular grid over
// the window, cells 2 to 23 pixels wide, each vertex's colour from its own mix (-0.1 to 1.18: clamped into unorm8, not
// into float), z tilted one way in even passes and the other way in odd ones.
void triangles(const Gl& gl, int pass) {
    const float at[] = {0.0f, 2.3f, 9.7f, 21.1f, 40.6f, 44.2f, 56.0f, 64.0f};
    auto vertex = [&](int i, int j) {
        const unsigned h = 37u * i + 101u * j + 53u * i * j + 17u;
        gl.Color4f(static_cast<float>((h * 7u) & 255u) / 200.0f - 0.1f, static_cast<float>((h * 13u) & 255u) / 200.0f - 0.1f,
                   static_cast<float>((h * 29u) & 255u) / 200.0f - 0.1f, static_cast<float>((h * 5u) & 255u) / 200.0f - 0.1f);
        const float z = 0.5f * static_cast<float>((i + 2 * j) % 5 - 2) / 2.0f;
        gl.Vertex3f(at[i], at[j], pass % 2 ? -z : z);
    };
    gl.Begin(GL_TRIANGLES);
    for (int j = 0; j + 1 < 8; ++j)
        for (int i = 0; i + 1 < 8; ++i) {
            vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1);
            vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1);
        }
    gl.End();
}

struct BlendCase {
    GLenum src_rgb, dst_rgb, src_alpha, dst_alpha, eq_rgb, eq_alpha;
    float color[4];
    int passes = 1; // source passes (more than one: a float destination beyond 1)
    bool triangles = false; // the source as triangles(), not one point per pixel
};

std::string describe(const BlendCase& b) {
    auto h = [](GLenum e) { return std::to_string(e); };
    return h(b.src_rgb) + "," + h(b.dst_rgb) + "," + h(b.src_alpha) + "," + h(b.dst_alpha) + " eq " + h(b.eq_rgb) + "," +
           h(b.eq_alpha);
}

// Renders the case on Mesa and the shim; the number of pixels whose colour differs in any bit.
std::size_t differing(const BlendCase& b, GLenum type, const std::function<void(const Gl&, bool shim)>& extra = {}) {
    OsmesaTarget mesa(false, type, kSize, kSize, FFSHIM_BLEND_DRIVER), shim(true, type, kSize, kSize, FFSHIM_BLEND_DRIVER);
    OsmesaTarget* t[2] = {&mesa, &shim};
    for (OsmesaTarget* target : t) {
        const Gl& gl = target->gl;
        target->bind();
        gl.ClearColor(0, 0, 0, 0);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        gl.MatrixMode(GL_PROJECTION);
        gl.LoadIdentity();
        gl.Ortho(0, kSize, 0, kSize, -1, 1);
        gl.MatrixMode(GL_MODELVIEW);
        gl.LoadIdentity();
        // A blended draw first (a point outside the window): the shim's softpipe profile keeps softpipe's float tiles
        // from a context's first blended draw on (shim/README.md, "Blending").
        gl.Enable(GL_BLEND);
        gl.Begin(GL_POINTS);
        gl.Vertex3f(-10.0f, -10.0f, 0.0f);
        gl.End();
        gl.Disable(GL_BLEND);
        points(gl, false);
        gl.Enable(GL_BLEND);
        gl.BlendFuncSeparate(b.src_rgb, b.dst_rgb, b.src_alpha, b.dst_alpha);
        gl.BlendEquationSeparate(b.eq_rgb, b.eq_alpha);
        gl.BlendColor(b.color[0], b.color[1], b.color[2], b.color[3]);
        if (extra) extra(gl, target->shim);
        for (int p = 0; p < b.passes; ++p) b.triangles ? triangles(gl, p) : points(gl, true);
        REQUIRE(gl.GetError() == GL_NO_ERROR);
        gl.Finish();
    }
    std::size_t n = 0;
    for (std::size_t i = 0; i < std::size_t(kSize) * kSize; ++i) {
        const bool same = type == GL_FLOAT ? std::memcmp(&mesa.rgba32f[i * 4], &shim.rgba32f[i * 4], 16) == 0
                                           : std::memcmp(&mesa.rgba8[i * 4], &shim.rgba8[i * 4], 4) == 0;
        if (!same && n < 3) {
            if (type == GL_FLOAT)
                UNSCOPED_INFO(std::hexfloat << "pixel " << i << " mesa " << mesa.rgba32f[i * 4] << " " << mesa.rgba32f[i * 4 + 1] << " "
                                       << mesa.rgba32f[i * 4 + 2] << " " << mesa.rgba32f[i * 4 + 3] << " shim "
                                       << shim.rgba32f[i * 4] << " " << shim.rgba32f[i * 4 + 1] << " "
                                       << shim.rgba32f[i * 4 + 2] << " " << shim.rgba32f[i * 4 + 3]);
            else
                UNSCOPED_INFO("pixel " << i << " (x " << i % kSize << " y " << i / kSize << ") mesa " << int(mesa.rgba8[i * 4])
                                       << " " << int(mesa.rgba8[i * 4 + 1]) << " " << int(mesa.rgba8[i * 4 + 2]) << " "
                                       << int(mesa.rgba8[i * 4 + 3]) << " shim " << int(shim.rgba8[i * 4]) << " "
                                       << int(shim.rgba8[i * 4 + 1]) << " " << int(shim.rgba8[i * 4 + 2]) << " "
                                       << int(shim.rgba8[i * 4 + 3]));
        }
        if (!same) ++n;
    }
    return n;
}

const GLenum kFactors[] = {GL_ZERO,
                           GL_ONE,
                           GL_SRC_COLOR,
                           GL_ONE_MINUS_SRC_COLOR,
                           GL_DST_COLOR,
                           GL_ONE_MINUS_DST_COLOR,
                           GL_SRC_ALPHA,
                           GL_ONE_MINUS_SRC_ALPHA,
                           GL_DST_ALPHA,
                           GL_ONE_MINUS_DST_ALPHA,
                           GL_CONSTANT_COLOR,
                           GL_ONE_MINUS_CONSTANT_COLOR,
                           GL_CONSTANT_ALPHA,
                           GL_ONE_MINUS_CONSTANT_ALPHA,
                           GL_SRC_ALPHA_SATURATE};

const GLenum kEquations[] = {GL_FUNC_ADD, GL_FUNC_SUBTRACT, GL_FUNC_REVERSE_SUBTRACT, GL_MIN, GL_MAX};

// Every factor against a few partners (each as source and as destination) under ADD, and each equation over
// factor pairs that include complementary ones.
std::vector<BlendCase> cases() {
    std::vector<BlendCase> v;
    const float c[4] = {0.2f, 0.55f, 0.8f, 0.35f};
    const GLenum partners[] = {GL_ZERO, GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_DST_COLOR, GL_SRC_ALPHA};
    for (GLenum f : kFactors)
        for (GLenum p : partners) {
            v.push_back({f, p, f, p, GL_FUNC_ADD, GL_FUNC_ADD, {c[0], c[1], c[2], c[3]}});
            v.push_back({p, f, p, f, GL_FUNC_ADD, GL_FUNC_ADD, {c[0], c[1], c[2], c[3]}});
        }
    for (GLenum e : kEquations) {
        v.push_back({GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, e, e, {c[0], c[1], c[2], c[3]}});
        v.push_back({GL_ONE, GL_ONE, GL_ONE, GL_ONE, e, e, {c[0], c[1], c[2], c[3]}});
        v.push_back({GL_DST_COLOR, GL_SRC_COLOR, GL_CONSTANT_ALPHA, GL_ONE_MINUS_DST_ALPHA, e, e, {c[0], c[1], c[2], c[3]}});
        v.push_back({GL_SRC_ALPHA, GL_SRC_ALPHA, GL_ONE, GL_ZERO, e, e, {c[0], c[1], c[2], c[3]}});
    }
    // Separate RGB and alpha state.
    v.push_back({GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ZERO, GL_FUNC_ADD, GL_FUNC_REVERSE_SUBTRACT,
                 {c[0], c[1], c[2], c[3]}});
    v.push_back({GL_ONE_MINUS_CONSTANT_COLOR, GL_CONSTANT_COLOR, GL_ZERO, GL_SRC_ALPHA_SATURATE, GL_MAX, GL_FUNC_ADD,
                 {c[0], c[1], c[2], c[3]}});
    return v;
}

} // namespace

TEST_CASE("Blending into a unorm8 buffer matches Mesa for every factor and equation", "[shim][blend]") {
    for (const BlendCase& b : cases()) {
        CAPTURE(describe(b));
        CHECK(differing(b, GL_UNSIGNED_BYTE) == 0);
    }
}

TEST_CASE("Blending into a float buffer matches Mesa for every factor and equation", "[shim][blend]") {
    for (BlendCase b : cases()) {
        b.passes = 2;
        CAPTURE(describe(b));
        CHECK(differing(b, GL_FLOAT) == 0);
    }
}

TEST_CASE("Blended triangles match Mesa for every factor and equation under a depth test", "[shim][blend]") {
    for (GLenum type : {GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT)})
        for (BlendCase b : cases()) {
            b.triangles = true;
            b.passes = 2;
            CAPTURE(type, describe(b));
            // GL_LESS: the first pass's triangles pass everywhere (the depth cleared to 1), the second pass's where
            // their z tilts below the first's.
            CHECK(differing(b, type, [](const Gl& gl, bool) {
                      gl.Enable(GL_DEPTH_TEST);
                      gl.DepthFunc(GL_LESS);
                  }) == 0);
        }
}

TEST_CASE("The constant colour outside 0..1 is taken as Mesa takes it on either buffer", "[shim][blend]") {
    const BlendCase b{GL_CONSTANT_COLOR, GL_ONE_MINUS_CONSTANT_ALPHA, GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_COLOR,
                      GL_FUNC_ADD, GL_FUNC_ADD, {-0.5f, 1.75f, 0.5f, 2.0f}};
    CHECK(differing(b, GL_UNSIGNED_BYTE) == 0);
    CHECK(differing(b, GL_FLOAT) == 0);
    const BlendCase k{GL_CONSTANT_COLOR, GL_ONE_MINUS_CONSTANT_COLOR, GL_CONSTANT_COLOR, GL_ONE_MINUS_CONSTANT_COLOR,
                      GL_FUNC_ADD, GL_FUNC_ADD, {0.0f, 0.3f, 0.7f, 1.0f}};
    CHECK(differing(k, GL_UNSIGNED_BYTE) == 0);
}

TEST_CASE("glColorMask keeps the masked channels of a blended pixel", "[shim][blend]") {
    const BlendCase b{GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_FUNC_ADD,
                      GL_FUNC_ADD, {0, 0, 0, 0}};
    auto mask = [](const Gl&, bool shim) {
        gl_entry_point<void (*)(GLboolean, GLboolean, GLboolean, GLboolean)>(shim, "glColorMask")(GL_TRUE, GL_FALSE,
                                                                                                  GL_TRUE, GL_FALSE);
    };
    CHECK(differing(b, GL_UNSIGNED_BYTE, mask) == 0);
    CHECK(differing(b, GL_FLOAT, mask) == 0);
}

TEST_CASE("A flush between the destination and the blend reads the stored unorm8 destination as Mesa does",
          "[shim][blend]") {
    const BlendCase b{GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_CONSTANT_ALPHA, GL_ONE, GL_FUNC_ADD, GL_FUNC_ADD,
                      {0.2f, 0.55f, 0.8f, 0.35f}};
    CHECK(differing(b, GL_UNSIGNED_BYTE, [](const Gl& gl, bool) { gl.Finish(); }) == 0);
}

namespace {

// The blend state as glGet reports it, every pname in every type that converts it differently.
std::vector<double> blend_state(const Gl& gl, bool shim) {
    auto get_integer = gl_entry_point<void (*)(GLenum, GLint*)>(shim, "glGetIntegerv");
    auto get_float = gl_entry_point<void (*)(GLenum, GLfloat*)>(shim, "glGetFloatv");
    auto is_enabled = gl_entry_point<GLboolean (*)(GLenum)>(shim, "glIsEnabled");
    std::vector<double> v;
    for (GLenum p : {GL_BLEND_SRC, GL_BLEND_DST, GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_SRC_ALPHA, GL_BLEND_DST_ALPHA,
                     GL_BLEND_EQUATION_RGB, GL_BLEND_EQUATION_ALPHA}) {
        GLint x = -1;
        get_integer(p, &x);
        v.push_back(x);
    }
    GLfloat c[4] = {-9, -9, -9, -9};
    get_float(GL_BLEND_COLOR, c);
    v.insert(v.end(), c, c + 4);
    v.push_back(is_enabled(GL_BLEND));
    v.push_back(gl.GetError());
    return v;
}

} // namespace

TEST_CASE("Blend state reads back and errs and is pushed and popped and compiled into lists as on Mesa", "[shim][blend]") {
    for (GLenum type : {GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT)}) {
        CAPTURE(type);
        std::vector<double> seen[2];
        for (int k = 0; k < 2; ++k) {
            OsmesaTarget t(k == 1, type, 8, 8, FFSHIM_BLEND_DRIVER);
            const Gl& gl = t.gl;
            auto push = [&](GLbitfield m) { gl.PushAttrib(m); };
            auto blend_equation = gl_entry_point<void (*)(GLenum)>(k == 1, "glBlendEquation");
            auto& s = seen[k];
            auto take = [&] {
                const auto v = blend_state(gl, k == 1);
                s.insert(s.end(), v.begin(), v.end());
            };
            take(); // initial state
            gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_SRC_ALPHA_SATURATE);
            gl.BlendEquationSeparate(GL_FUNC_REVERSE_SUBTRACT, GL_MAX);
            gl.BlendColor(-0.5f, 0.25f, 1.5f, 2.0f);
            take();
            // errors: nothing changes
            gl.BlendFunc(GL_SRC_ALPHA, GL_LESS);
            take();
            gl.BlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, 0x1234);
            take();
            gl.BlendEquationSeparate(GL_FUNC_ADD, GL_ONE);
            take();
            blend_equation(GL_ZERO);
            take();
            gl.Begin(GL_TRIANGLES);
            gl.BlendFunc(GL_ONE, GL_ONE);
            gl.End();
            take();
            // GL_COLOR_BUFFER_BIT holds all of it, GL_ENABLE_BIT the enable only
            gl.Enable(GL_BLEND);
            push(GL_COLOR_BUFFER_BIT);
            gl.BlendFunc(GL_ZERO, GL_DST_COLOR);
            blend_equation(GL_MIN);
            gl.BlendColor(0.1f, 0.2f, 0.3f, 0.4f);
            gl.Disable(GL_BLEND);
            take();
            gl.PopAttrib();
            take();
            push(GL_ENABLE_BIT);
            gl.BlendFunc(GL_ONE, GL_ONE);
            gl.Disable(GL_BLEND);
            gl.PopAttrib();
            take();
            // compiled into a display list: no change until glCallList
            gl.NewList(1, GL_COMPILE);
            gl.BlendFunc(GL_DST_COLOR, GL_ZERO);
            blend_equation(GL_FUNC_SUBTRACT);
            gl.BlendColor(0.5f, 0.25f, 0.125f, 1.0f);
            gl.EndList();
            take();
            gl.CallList(1);
            take();
        }
        CHECK(seen[0] == seen[1]);
    }
}
