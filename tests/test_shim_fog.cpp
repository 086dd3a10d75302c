// Issue 17: fog on the shim against Mesa 22.3 in the same process, bit for bit: the same GL calls on the system
// libOSMesa (llvmpipe, or softpipe in test_shim_fog_softpipe) and on the shim, RGBA8 pixels and float pixels (0 ulp)
// compared, and glFog's state read back compared. Run under GALLIUM_OVERRIDE_CPU_CAPS=sse4.1 too (both sides then
// leave FMA out).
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
#include <vector>

#ifndef FFSHIM_FOG_DRIVER
#define FFSHIM_FOG_DRIVER "llvmpipe"
#endif

namespace {

// Mesa's driver is chosen once per process: fix it before the first context.
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", FFSHIM_FOG_DRIVER, 1);
    return true;
}();

using Gl = ffc::GlTable;
using Scene = std::function<void(const Gl&, bool fog)>; // fog: whether the scene turns GL_FOG on

struct Diff {
    std::size_t differing = 0, covered = 0, fogged = 0;
};

// Renders the scene on Mesa and the shim (a black clear, then the scene) and counts the pixels whose colour differs
// in any bit, the pixels drawn, and the pixels whose colour the fog moved (against the same scene without fog, on
// Mesa): so that a test knows the fog did something.
Diff compare(const Scene& scene, GLenum type, int w = 64, int h = 64) {
    OsmesaTarget mesa(false, type, w, h, FFSHIM_FOG_DRIVER), shim(true, type, w, h, FFSHIM_FOG_DRIVER);
    OsmesaTarget plain(false, type, w, h, FFSHIM_FOG_DRIVER);
    OsmesaTarget* t[3] = {&mesa, &shim, &plain};
    for (int k = 0; k < 3; ++k) {
        const Gl& gl = t[k]->gl;
        t[k]->bind();
        gl.ClearColor(0, 0, 0, 0);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        scene(gl, k != 2);
        REQUIRE(gl.GetError() == GL_NO_ERROR);
        gl.Finish();
    }
    Diff d;
    const std::size_t pixels = std::size_t(w) * std::size_t(h);
    for (std::size_t i = 0; i < pixels; ++i) {
        const bool same = type == GL_FLOAT ? std::memcmp(&mesa.rgba32f[i * 4], &shim.rgba32f[i * 4], 16) == 0
                                           : std::memcmp(&mesa.rgba8[i * 4], &shim.rgba8[i * 4], 4) == 0;
        const bool drawn = type == GL_FLOAT ? std::memcmp(&mesa.rgba32f[i * 4], "\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 16) != 0
                                            : std::memcmp(&mesa.rgba8[i * 4], "\0\0\0\0", 4) != 0;
        const bool moved = type == GL_FLOAT ? std::memcmp(&mesa.rgba32f[i * 4], &plain.rgba32f[i * 4], 16) != 0
                                            : std::memcmp(&mesa.rgba8[i * 4], &plain.rgba8[i * 4], 4) != 0;
        if (!same) ++d.differing;
        if (drawn) ++d.covered;
        if (moved) ++d.fogged;
    }
    return d;
}

float urand(std::mt19937& r, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(r); }

struct FogCase {
    GLenum mode;
    float density, start, end;
    float color[4];
};

void set_fog(const Gl& gl, const FogCase& f) {
    gl.Enable(GL_FOG);
    gl.Fogi(GL_FOG_MODE, GLint(f.mode));
    gl.Fogf(GL_FOG_DENSITY, f.density);
    gl.Fogf(GL_FOG_START, f.start);
    gl.Fogf(GL_FOG_END, f.end);
    gl.Fogfv(GL_FOG_COLOR, f.color);
}

enum class Light { off, directional, positional };

// A lit sphere of quads in perspective, reaching from eye z -2 to -6, in fog f; `rotate` turns the modelview
// (so that the eye z is not the object z).
Scene sphere(const FogCase& f, Light light, bool flat, float rotate) {
    return [=](const Gl& gl, bool fog) {
        gl.MatrixMode(GL_PROJECTION);
        gl.LoadIdentity();
        gl.Frustum(-0.6, 0.6, -0.6, 0.6, 1.0, 20.0);
        gl.MatrixMode(GL_MODELVIEW);
        gl.LoadIdentity();
        gl.Translatef(0.1f, -0.05f, -4.0f);
        gl.Rotatef(rotate, 0.3f, 1.0f, 0.2f);
        gl.Enable(GL_DEPTH_TEST);
        if (flat) gl.ShadeModel(GL_FLAT);
        if (light != Light::off) {
            gl.Enable(GL_LIGHTING);
            gl.Enable(GL_LIGHT0);
            const GLfloat pos[4] = {1.0f, 2.0f, 3.0f, light == Light::positional ? 1.0f : 0.0f};
            gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
            const GLfloat diffuse[4] = {0.9f, 0.6f, 0.3f, 1.0f};
            gl.Materialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, diffuse);
        }
        set_fog(gl, f);
        if (!fog) gl.Disable(GL_FOG);
        const int rings = 10, segments = 14;
        for (int i = 0; i < rings; ++i) {
            gl.Begin(GL_QUAD_STRIP);
            for (int j = 0; j <= segments; ++j) {
                for (int k = 1; k >= 0; --k) {
                    const float th = 3.14159265f * float(i + k) / float(rings);
                    const float ph = 6.2831853f * float(j) / float(segments);
                    const float x = std::sin(th) * std::cos(ph), y = std::cos(th), z = std::sin(th) * std::sin(ph);
                    gl.Color4f(0.5f + 0.5f * x, 0.5f + 0.5f * y, 0.5f + 0.5f * z, 0.75f);
                    gl.Normal3f(x, y, z);
                    gl.Vertex3f(2.0f * x, 2.0f * y, 2.0f * z);
                }
            }
            gl.End();
        }
    };
}

} // namespace

TEST_CASE("A fogged sphere matches Mesa bit for bit in every fog mode lit and unlit smooth and flat", "[shim][fog]") {
    const FogCase cases[] = {
        {GL_LINEAR, 1.0f, 2.5f, 6.0f, {0.3f, 0.5f, 0.9f, 0.2f}},
        {GL_EXP, 0.35f, 0, 1, {0.8f, 0.8f, 0.75f, 1.0f}},
        {GL_EXP2, 0.27f, 0, 1, {0.25f, 0.5f, 1.0f, 0.75f}},
    };
    std::size_t fogged = 0;
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (const FogCase& f : cases) {
            for (Light light : {Light::off, Light::directional, Light::positional}) {
                for (bool flat : {false, true}) {
                    CAPTURE(type, f.mode, int(light), flat);
                    const Diff d = compare(sphere(f, light, flat, 30.0f), type);
                    CHECK(d.differing == 0);
                    CHECK(d.covered > 1000);
                    fogged += d.fogged;
                }
            }
        }
    }
    CHECK(fogged > 30000); // the fog moves most pixels it covers
}

TEST_CASE("Random fog parameters and views match Mesa bit for bit", "[shim][fog]") {
    std::mt19937 r(17);
    for (int trial = 0; trial < 24; ++trial) {
        const GLenum modes[3] = {GL_LINEAR, GL_EXP, GL_EXP2};
        FogCase f{modes[trial % 3], urand(r, 0.0f, 0.8f), urand(r, 0.0f, 5.0f), urand(r, 1.0f, 9.0f),
                  {urand(r, -0.2f, 1.2f), urand(r, 0, 1), urand(r, 0, 1.5f), urand(r, 0, 1)}};
        const GLenum type = trial % 2 ? GL_FLOAT : GL_UNSIGNED_BYTE;
        const Light light = Light(trial % 3);
        CAPTURE(trial, f.mode, f.density, f.start, f.end, type);
        const Diff d = compare(sphere(f, light, trial % 4 == 3, urand(r, -180, 180)), type);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("Fog at its extremes matches Mesa: start equal to end and end before start and density zero and huge", "[shim][fog]") {
    const FogCase cases[] = {
        {GL_LINEAR, 1.0f, 4.0f, 4.0f, {0.3f, 0.5f, 0.9f, 0.2f}},  // end == start: Mesa's factor clamp(fogc - end)
        {GL_LINEAR, 1.0f, 6.0f, 2.5f, {0.3f, 0.5f, 0.9f, 0.2f}},  // end < start
        {GL_EXP, 0.0f, 0, 1, {1.0f, 0.0f, 0.0f, 1.0f}},          // density 0: no fog
        {GL_EXP2, 0.0f, 0, 1, {1.0f, 0.0f, 0.0f, 1.0f}},
        {GL_EXP, 1e30f, 0, 1, {0.2f, 0.9f, 0.1f, 1.0f}},         // everything in full fog
        {GL_EXP2, 1e20f, 0, 1, {0.2f, 0.9f, 0.1f, 1.0f}},
        {GL_LINEAR, 1.0f, -20.0f, -10.0f, {0.6f, 0.1f, 0.4f, 1.0f}}, // every fragment beyond end
    };
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (const FogCase& f : cases) {
            CAPTURE(type, f.mode, f.density, f.start, f.end);
            const Diff d = compare(sphere(f, Light::directional, false, 10.0f), type);
            CHECK(d.differing == 0);
            CHECK(d.covered > 1000);
        }
    }
}

TEST_CASE("The fog coordinate source GL_FOG_COORD without glFogCoord fogs every fragment at coordinate 0 as Mesa does", "[shim][fog]") {
    const FogCase f{GL_LINEAR, 1.0f, -1.0f, 3.0f, {0.9f, 0.1f, 0.2f, 1.0f}}; // f = 0.75 at coordinate 0
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        CAPTURE(type);
        const Scene base = sphere(f, Light::directional, false, 0.0f);
        const Scene coord = [&](const Gl& gl, bool fog) {
            gl.Fogi(GL_FOG_COORD_SRC, GL_FOG_COORD);
            base(gl, fog);
        };
        const Diff d = compare(coord, type);
        CHECK(d.differing == 0);
        CHECK(d.fogged > 1000);
    }
}

TEST_CASE("GL_FOG_COLOR reads back from a float buffer as on Mesa", "[shim][fog]") {
    float got[2][4];
    for (int k = 0; k < 2; ++k) {
        OsmesaTarget t(k == 1, GL_FLOAT, 8, 8, FFSHIM_FOG_DRIVER);
        const GLfloat color[4] = {1.5f, -0.25f, 0.5f, 2.0f};
        t.gl.Fogfv(GL_FOG_COLOR, color);
        gl_entry_point<void (*)(GLenum, GLfloat*)>(k == 1, "glGetFloatv")(GL_FOG_COLOR, got[k]);
        REQUIRE(t.gl.GetError() == GL_NO_ERROR);
    }
    CAPTURE(got[0][0], got[0][1], got[0][2], got[0][3]);
    CHECK(std::memcmp(got[0], got[1], sizeof got[0]) == 0);
}

TEST_CASE("Fogged lines and points of several widths and sizes match Mesa bit for bit", "[shim][fog]") {
    const FogCase cases[] = {
        {GL_LINEAR, 1.0f, 3.0f, 9.0f, {0.9f, 0.9f, 0.2f, 1.0f}},
        {GL_EXP, 0.3f, 0, 1, {0.1f, 0.6f, 0.9f, 1.0f}},
        {GL_EXP2, 0.25f, 0, 1, {1.0f, 0.3f, 0.6f, 1.0f}},
    };
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT}) {
        for (const FogCase& f : cases) {
            for (bool lit : {false, true}) {
                CAPTURE(type, f.mode, lit);
                const Scene lines = [&](const Gl& gl, bool fog) {
                    gl.MatrixMode(GL_PROJECTION);
                    gl.Frustum(-0.5, 0.5, -0.5, 0.5, 1.0, 30.0);
                    gl.MatrixMode(GL_MODELVIEW);
                    gl.Rotatef(20.0f, 1.0f, 0.0f, 0.0f);
                    if (lit) {
                        gl.Enable(GL_LIGHTING);
                        gl.Enable(GL_LIGHT0);
                    }
                    set_fog(gl, f);
                    if (!fog) gl.Disable(GL_FOG);
                    const float widths[3] = {1.0f, 3.0f, 6.0f};
                    for (int k = 0; k < 3; ++k) {
                        gl.LineWidth(widths[k]);
                        gl.Begin(GL_LINE_STRIP);
                        for (int i = 0; i <= 8; ++i) {
                            gl.Color4f(1.0f, 0.25f * float(k), 0.1f * float(i), 1.0f);
                            gl.Normal3f(0.0f, 0.6f, 0.8f);
                            gl.Vertex3f(-1.5f + 0.375f * float(i), -0.9f + 0.6f * float(k), -2.0f - 1.6f * float(i));
                        }
                        gl.End();
                    }
                    const float sizes[2] = {1.0f, 4.0f};
                    for (int k = 0; k < 2; ++k) {
                        gl.PointSize(sizes[k]);
                        gl.Begin(GL_POINTS);
                        for (int i = 0; i < 12; ++i) {
                            gl.Color4f(0.2f, 1.0f, 0.5f, 1.0f);
                            gl.Vertex3f(-1.4f + 0.25f * float(i), 0.9f + 0.4f * float(k), -1.5f - 2.5f * float(i));
                        }
                        gl.End();
                    }
                };
                const Diff d = compare(lines, type);
                CHECK(d.differing == 0);
                CHECK(d.covered > 200);
                CHECK(d.fogged > 100);
            }
        }
    }
}

TEST_CASE("glFog's state reads back as on Mesa and GL_FOG_BIT restores it", "[shim][fog]") {
    float got[2][24];
    GLenum errors[2][6];
    for (int k = 0; k < 2; ++k) {
        OsmesaTarget t(k == 1, GL_UNSIGNED_BYTE, 8, 8, FFSHIM_FOG_DRIVER);
        const Gl& gl = t.gl;
        auto get_float = gl_entry_point<void (*)(GLenum, GLfloat*)>(k == 1, "glGetFloatv");
        auto is_enabled = gl_entry_point<GLboolean (*)(GLenum)>(k == 1, "glIsEnabled");
        auto hint = gl_entry_point<void (*)(GLenum, GLenum)>(k == 1, "glHint");
        REQUIRE(get_float);
        float* g = got[k];
        std::fill(g, g + 24, -7.0f);
        // The defaults.
        get_float(GL_FOG_MODE, g + 0);
        get_float(GL_FOG_DENSITY, g + 1);
        get_float(GL_FOG_START, g + 2);
        get_float(GL_FOG_END, g + 3);
        get_float(GL_FOG_COLOR, g + 4);
        get_float(GL_FOG_COORD_SRC, g + 8);
        // Errors: a bad mode, a negative density, a bad coordinate source, an unknown pname; none changes the state.
        gl.Fogi(GL_FOG_MODE, GL_LINEAR);
        gl.Fogi(GL_FOG_MODE, GL_FLAT);
        errors[k][0] = gl.GetError();
        gl.Fogf(GL_FOG_DENSITY, -0.5f);
        errors[k][1] = gl.GetError();
        gl.Fogi(GL_FOG_COORD_SRC, GL_LINEAR);
        errors[k][2] = gl.GetError();
        gl.Fogf(GL_FOG_HINT, 1.0f);
        errors[k][3] = gl.GetError();
        const GLfloat color[4] = {1.5f, -0.25f, 0.5f, 2.0f}; // read back clamped from an RGBA8 buffer
        gl.Fogfv(GL_FOG_COLOR, color);
        gl.Fogf(GL_FOG_START, 3.0f);
        hint(GL_FOG_HINT, GL_NICEST);
        get_float(GL_FOG_MODE, g + 9);
        get_float(GL_FOG_DENSITY, g + 10);
        get_float(GL_FOG_COLOR, g + 11);
        get_float(GL_FOG_HINT, g + 15);
        // GL_FOG_BIT saves the enable and the parameters.
        gl.PushAttrib(GL_FOG_BIT);
        gl.Enable(GL_FOG);
        gl.Fogi(GL_FOG_MODE, GL_EXP2);
        gl.Fogf(GL_FOG_START, 9.0f);
        gl.PopAttrib();
        get_float(GL_FOG_MODE, g + 16);
        get_float(GL_FOG_START, g + 17);
        g[18] = is_enabled(GL_FOG) ? 1.0f : 0.0f;
        // GL_ENABLE_BIT saves the enable only.
        gl.PushAttrib(GL_ENABLE_BIT);
        gl.Enable(GL_FOG);
        gl.Fogf(GL_FOG_END, 7.0f);
        gl.PopAttrib();
        g[19] = is_enabled(GL_FOG) ? 1.0f : 0.0f;
        get_float(GL_FOG_END, g + 20);
        errors[k][4] = gl.GetError();
    }
    for (int i = 0; i < 21; ++i) {
        CAPTURE(i);
        CHECK(std::memcmp(&got[0][i], &got[1][i], sizeof(float)) == 0);
    }
    CHECK(got[1][9] == float(GL_LINEAR));
    CHECK(got[1][11] == 1.0f);
    CHECK(got[1][12] == 0.0f);
    for (int i = 0; i < 5; ++i) {
        CAPTURE(i);
        CHECK(errors[0][i] == errors[1][i]);
    }
    CHECK(errors[1][0] == GL_INVALID_ENUM);
    CHECK(errors[1][1] == GL_INVALID_VALUE);
}
