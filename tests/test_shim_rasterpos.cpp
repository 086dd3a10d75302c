// Issue 17's raster position, glBitmap and glDrawPixels on the shim against Mesa 22.3 in the same process, bit for
// bit: the same GL calls on the system libOSMesa (llvmpipe, or softpipe in test_shim_rasterpos_softpipe) and on the
// shim; the raster position, colour, distance and validity read back, RGBA8 and float pixels and stencil coverage
// compared.
#include "ffshim/api.h"
#include "shim_mesa_target.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#ifndef FFSHIM_RASTERPOS_DRIVER
#define FFSHIM_RASTERPOS_DRIVER "llvmpipe"
#endif
// Random lit states of the raster-position test. The raster colour is Mesa's C code on both drivers; softpipe's
// contexts are slower to make, so its run draws fewer (the same first ones).
#ifndef FFSHIM_RASTERPOS_SEEDS
#define FFSHIM_RASTERPOS_SEEDS 200
#endif

namespace {

const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", FFSHIM_RASTERPOS_DRIVER, 1);
    return true;
}();

using Gl = ffc::GlTable;

// The entry points of this file's calls that the GlTable does not hold, from the implementation under test.
struct RasterGl {
    void (*RasterPos4f)(GLfloat, GLfloat, GLfloat, GLfloat);
    void (*RasterPos2i)(GLint, GLint);
    void (*RasterPos3d)(GLdouble, GLdouble, GLdouble);
    void (*WindowPos3f)(GLfloat, GLfloat, GLfloat);
    void (*WindowPos2i)(GLint, GLint);
    void (*Bitmap)(GLsizei, GLsizei, GLfloat, GLfloat, GLfloat, GLfloat, const GLubyte*);
    void (*DrawPixels)(GLsizei, GLsizei, GLenum, GLenum, const GLvoid*);
    void (*PixelStorei)(GLenum, GLint);
    void (*GetFloatv)(GLenum, GLfloat*);
    void (*GetBooleanv)(GLenum, GLboolean*);
    void (*DepthRange)(GLclampd, GLclampd);
    void (*ColorMask)(GLboolean, GLboolean, GLboolean, GLboolean);
    bool shim;
    explicit RasterGl(bool is_shim) : shim(is_shim) {
        const auto get = [&](auto& fn, const char* name) {
            fn = gl_entry_point<std::remove_reference_t<decltype(fn)>>(shim, name);
            REQUIRE(fn);
        };
        get(RasterPos4f, "glRasterPos4f");
        get(RasterPos2i, "glRasterPos2i");
        get(RasterPos3d, "glRasterPos3d");
        get(WindowPos3f, "glWindowPos3f");
        get(WindowPos2i, "glWindowPos2i");
        get(Bitmap, "glBitmap");
        get(DrawPixels, "glDrawPixels");
        get(PixelStorei, "glPixelStorei");
        get(GetFloatv, "glGetFloatv");
        get(GetBooleanv, "glGetBooleanv");
        get(DepthRange, "glDepthRange");
        get(ColorMask, "glColorMask");
    }
};

using Scene = std::function<void(const Gl&, const RasterGl&)>;

// The raster state read back: position, colour, secondary colour, distance, validity.
struct RasterRead {
    float v[13];
    GLboolean valid;
};

RasterRead read_raster(const RasterGl& r) {
    RasterRead out{};
    r.GetFloatv(GL_CURRENT_RASTER_POSITION, out.v);
    r.GetFloatv(GL_CURRENT_RASTER_COLOR, out.v + 4);
    r.GetFloatv(GL_CURRENT_RASTER_SECONDARY_COLOR, out.v + 8);
    r.GetFloatv(GL_CURRENT_RASTER_DISTANCE, out.v + 12);
    r.GetBooleanv(GL_CURRENT_RASTER_POSITION_VALID, &out.valid);
    return out;
}

struct Diff {
    std::size_t differing = 0, covered = 0;
    std::vector<RasterRead> raster[2]; // what the scene read back on Mesa [0] and the shim [1]
};

// Renders the scene on Mesa and the shim and counts the pixels whose colour (every bit) or stencil differ; `reads`
// collects the raster state the scene reads back (via the read callback).
Diff compare(const std::function<void(const Gl&, const RasterGl&, std::vector<RasterRead>&)>& scene, GLenum type,
             int w = 64, int h = 64) {
    OsmesaTarget mesa(false, type, w, h, FFSHIM_RASTERPOS_DRIVER), shim(true, type, w, h, FFSHIM_RASTERPOS_DRIVER);
    std::vector<std::uint8_t> s[2];
    OsmesaTarget* t[2] = {&mesa, &shim};
    Diff d;
    for (int k = 0; k < 2; ++k) {
        const Gl& gl = t[k]->gl;
        t[k]->bind();
        const RasterGl r(k == 1);
        gl.ClearColor(0.1f, 0.2f, 0.3f, 0.4f);
        gl.ClearStencil(0);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        gl.Enable(GL_STENCIL_TEST);
        gl.StencilFunc(GL_ALWAYS, 1, 0xff);
        gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
        scene(gl, r, d.raster[k]);
        REQUIRE(gl.GetError() == GL_NO_ERROR);
        gl.Finish();
        s[k] = t[k]->stencil();
    }
    for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i) {
        const bool same = type == GL_FLOAT ? std::memcmp(&mesa.rgba32f[i * 4], &shim.rgba32f[i * 4], 16) == 0
                                           : std::memcmp(&mesa.rgba8[i * 4], &shim.rgba8[i * 4], 4) == 0;
        if (!same || s[0][i] != s[1][i]) ++d.differing;
        if (s[0][i]) ++d.covered;
    }
    return d;
}

float urand(std::mt19937& r, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(r); }

// A random lit state: one to three lights of random kinds (directional, positional with attenuation, spots), a
// random material and light model, a random modelview (rotations, a non-uniform scale in some draws) and projection.
void random_lighting(const Gl& gl, std::mt19937& r) {
    gl.MatrixMode(GL_PROJECTION);
    gl.LoadIdentity();
    if (r() % 2) gl.Frustum(-1, 1, -1, 1, 1, 10);
    else gl.Ortho(-2, 2, -2, 2, -10, 10);
    gl.MatrixMode(GL_MODELVIEW);
    gl.LoadIdentity();
    gl.Translatef(urand(r, -0.3f, 0.3f), urand(r, -0.3f, 0.3f), -4.0f);
    gl.Enable(GL_LIGHTING);
    const int lights = 1 + int(r() % 3);
    for (int i = 0; i < lights; ++i) {
        const GLenum L = GL_LIGHT0 + GLenum(i);
        gl.Enable(L);
        const float pos[4] = {urand(r, -3, 3), urand(r, -3, 3), urand(r, -1, 4), (r() % 2) ? 1.0f : 0.0f};
        const float dif[4] = {urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1};
        const float amb[4] = {urand(r, 0, 0.3f), urand(r, 0, 0.3f), urand(r, 0, 0.3f), 1};
        const float spe[4] = {urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1};
        gl.Lightfv(L, GL_POSITION, pos);
        gl.Lightfv(L, GL_DIFFUSE, dif);
        gl.Lightfv(L, GL_AMBIENT, amb);
        gl.Lightfv(L, GL_SPECULAR, spe);
        if (pos[3] != 0.0f) {
            gl.Lightf(L, GL_LINEAR_ATTENUATION, urand(r, 0, 0.3f));
            gl.Lightf(L, GL_QUADRATIC_ATTENUATION, urand(r, 0, 0.1f));
        }
        if (r() % 3 == 0) {
            const float dir[3] = {-pos[0], -pos[1], urand(r, -2, 0)};
            gl.Lightfv(L, GL_SPOT_DIRECTION, dir);
            gl.Lightf(L, GL_SPOT_CUTOFF, urand(r, 20, 90));
            gl.Lightf(L, GL_SPOT_EXPONENT, urand(r, 0, 20));
        }
    }
    const float md[4] = {urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1)};
    const float ms[4] = {urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1};
    const float me[4] = {urand(r, 0, 0.2f), urand(r, 0, 0.2f), urand(r, 0, 0.2f), 1};
    gl.Materialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, md);
    gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, ms);
    gl.Materialfv(GL_FRONT_AND_BACK, GL_EMISSION, me);
    gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, urand(r, 1, 100));
    if (r() % 3 == 0) gl.LightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, 1);
    if (r() % 3 == 0) gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
    if (r() % 3 == 0) gl.Enable(GL_NORMALIZE); // rastpos.c does not normalise the raster normal
    if (r() % 4 == 0) { // two-sided, a back material of its own: the raster colour is the front one's
        gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, 1);
        const float back[4] = {urand(r, 0, 1), urand(r, 0, 1), urand(r, 0, 1), 1};
        gl.Materialfv(GL_BACK, GL_DIFFUSE, back);
    }
    gl.Rotatef(urand(r, -180, 180), urand(r, -1, 1), urand(r, -1, 1), urand(r, 0.1f, 1));
    if (r() % 3 == 0) gl.Scalef(urand(r, 0.5f, 2), urand(r, 0.5f, 2), urand(r, 0.5f, 2));
    gl.Normal3f(urand(r, -1, 1), urand(r, -1, 1), urand(r, -1, 1));
}

// One set bit per pixel of an 8x8 glyph-like pattern (each row one byte).
const GLubyte kGlyph[8] = {0x18, 0x3c, 0x66, 0x66, 0x7e, 0x66, 0x66, 0x00};

void require_same_raster(const Diff& d) {
    REQUIRE(d.raster[0].size() == d.raster[1].size());
    for (std::size_t i = 0; i < d.raster[0].size(); ++i) {
        CAPTURE(i);
        const RasterRead &a = d.raster[0][i], &b = d.raster[1][i];
        CHECK(a.valid == b.valid);
        if (!a.valid) continue; // an invalid position's values are whatever was last valid on both
        for (int k = 0; k < 13; ++k) {
            CAPTURE(k, a.v[k], b.v[k]);
            CHECK(std::memcmp(&a.v[k], &b.v[k], 4) == 0);
        }
    }
}

} // namespace

TEST_CASE("A lit raster position has Mesa's position colour and distance bit for bit", "[shim][rasterpos]") {
    for (unsigned seed = 1; seed <= FFSHIM_RASTERPOS_SEEDS; ++seed) {
        CAPTURE(seed);
        const Diff d = compare(
            [&](const Gl& gl, const RasterGl& r, std::vector<RasterRead>& reads) {
                std::mt19937 rng(seed);
                random_lighting(gl, rng);
                for (int i = 0; i < 4; ++i) {
                    r.RasterPos4f(urand(rng, -1.5f, 1.5f), urand(rng, -1.5f, 1.5f), urand(rng, -1.5f, 1.5f), 1.0f);
                    reads.push_back(read_raster(r));
                }
            },
            GL_UNSIGNED_BYTE, 8, 8);
        require_same_raster(d);
    }
}

TEST_CASE("An unlit raster position takes the current colour and is invalid outside the view volume",
          "[shim][rasterpos]") {
    const Diff d = compare(
        [&](const Gl& gl, const RasterGl& r, std::vector<RasterRead>& reads) {
            gl.Color4f(0.3f, 1.7f, -0.2f, 0.5f); // unclamped: rastpos.c copies the current colour
            gl.MatrixMode(GL_PROJECTION);
            gl.Frustum(-1, 1, -1, 1, 1, 10);
            gl.MatrixMode(GL_MODELVIEW);
            gl.Translatef(0.1f, 0.2f, -3.0f);
            r.RasterPos3d(0.25, -0.5, 0.75);
            reads.push_back(read_raster(r));
            r.RasterPos3d(10.0, 0.0, 0.0); // outside x
            reads.push_back(read_raster(r));
            r.RasterPos4f(0.0f, 0.0f, 5.0f, 1.0f); // behind the near plane
            reads.push_back(read_raster(r));
            r.RasterPos2i(0, 0);
            reads.push_back(read_raster(r));
            r.WindowPos3f(10.5f, -3.25f, 1.5f); // z clamped; colour clamped
            reads.push_back(read_raster(r));
            r.DepthRange(0.25, 0.75);
            r.WindowPos3f(1.0f, 2.0f, 0.5f);
            reads.push_back(read_raster(r));
        },
        GL_UNSIGNED_BYTE, 8, 8);
    require_same_raster(d);
    REQUIRE(d.raster[0].size() == 6);
    CHECK(d.raster[0][0].valid);
    CHECK_FALSE(d.raster[0][1].valid);
    CHECK_FALSE(d.raster[0][2].valid);
}

TEST_CASE("Bitmaps draw the raster colour at Mesa's pixels and move the raster position", "[shim][rasterpos]") {
    const GLenum type = GENERATE(GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT));
    CAPTURE(type);
    SECTION("at pixel centres and .5 boundaries and half off-screen") {
        const Diff d = compare(
            [&](const Gl&, const RasterGl& r, std::vector<RasterRead>& reads) {
                r.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
                const float xs[] = {3.0f, 10.5f, 20.49999f, 30.99995f, 40.9999f, -4.0f, 60.0f};
                for (int i = 0; i < 7; ++i) {
                    r.WindowPos3f(xs[i], 5.0f + 7.5f * float(i), 0.5f);
                    r.Bitmap(8, 8, 0.5f, 0.0f, 9.0f, 0.0f, kGlyph);
                    reads.push_back(read_raster(r));
                }
                r.Bitmap(0, 0, 0, 0, -3.5f, 2.25f, nullptr); // zero size: only moves
                reads.push_back(read_raster(r));
            },
            type);
        require_same_raster(d);
        CHECK(d.covered > 100);
        CHECK(d.differing == 0);
    }
    SECTION("lit, depth tested against the raster z, rows aligned to 4 bytes") {
        const Diff d = compare(
            [&](const Gl& gl, const RasterGl& r, std::vector<RasterRead>&) {
                gl.Enable(GL_DEPTH_TEST);
                gl.Color4f(0.2f, 0.9f, 0.4f, 1.0f);
                gl.Begin(GL_TRIANGLES); // a depth ramp across the window
                gl.Vertex3f(-1, -1, -0.9f);
                gl.Vertex3f(1, -1, 0.9f);
                gl.Vertex3f(0, 1, 0.1f);
                gl.End();
                std::mt19937 rng(7);
                random_lighting(gl, rng);
                GLubyte bits[12 * 4]; // 12 rows of 12 bits, each row padded to 4 bytes
                for (int i = 0; i < 48; ++i) bits[i] = GLubyte(0x5a ^ (i * 37));
                for (int i = 0; i < 8; ++i) {
                    r.RasterPos4f(urand(rng, -1, 1), urand(rng, -1, 1), urand(rng, -1.5f, 1.5f), 1.0f);
                    r.Bitmap(12, 12, 6.0f, 6.0f, 0, 0, bits);
                }
            },
            type);
        CHECK(d.covered > 100);
        CHECK(d.differing == 0);
    }
    SECTION("under the scissor box and glColorMask") {
        const Diff d = compare(
            [&](const Gl& gl, const RasterGl& r, std::vector<RasterRead>&) {
                std::vector<GLubyte> image(30 * 30 * 4);
                for (std::size_t i = 0; i < image.size(); ++i) image[i] = GLubyte(i * 7 + 1);
                gl.Enable(GL_SCISSOR_TEST);
                gl.Scissor(10, 12, 25, 17);
                r.ColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_TRUE);
                gl.Color4f(0.25f, 0.5f, 0.75f, 1.0f);
                r.WindowPos2i(4, 6);
                r.PixelStorei(GL_UNPACK_ALIGNMENT, 1); // kGlyph's rows are one byte each
                r.Bitmap(8, 8, 0, 0, 8, 0, kGlyph);
                r.Bitmap(8, 8, 0, 0, 8, 0, kGlyph);
                r.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
                r.WindowPos2i(20, 20);
                r.DrawPixels(30, 30, GL_RGBA, GL_UNSIGNED_BYTE, image.data());
            },
            type);
        CHECK(d.covered > 100);
        CHECK(d.differing == 0);
    }
    SECTION("an invalid raster position draws and moves nothing") {
        const Diff d = compare(
            [&](const Gl&, const RasterGl& r, std::vector<RasterRead>& reads) {
                r.RasterPos4f(5.0f, 0.0f, 0.0f, 1.0f);
                r.Bitmap(8, 8, 0, 0, 1, 1, kGlyph);
                r.Bitmap(0, 0, 0, 0, 1, 1, nullptr);
                reads.push_back(read_raster(r));
            },
            type);
        CHECK(d.covered == 0);
        CHECK(d.differing == 0);
    }
}

TEST_CASE("glDrawPixels draws RGB RGBA and luminance images of bytes and floats as Mesa does", "[shim][rasterpos]") {
    const GLenum type = GENERATE(GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT));
    CAPTURE(type);
    const Diff d = compare(
        [&](const Gl& gl, const RasterGl& r, std::vector<RasterRead>&) {
            gl.Enable(GL_DEPTH_TEST);
            gl.Color4f(0.7f, 0.1f, 0.3f, 1.0f);
            gl.Begin(GL_TRIANGLES);
            gl.Vertex3f(-1, -1, -0.9f);
            gl.Vertex3f(1, -1, 0.9f);
            gl.Vertex3f(-1, 1, 0.1f);
            gl.End();
            std::vector<GLubyte> u8(20 * 13 * 4 + 64);
            std::vector<GLfloat> f32(20 * 13 * 4 + 8);
            for (std::size_t i = 0; i < u8.size(); ++i) u8[i] = GLubyte(i * 29 + 3);
            for (std::size_t i = 0; i < f32.size(); ++i) f32[i] = float((i * 53) % 97) / 80.0f - 0.1f;
            const GLenum formats[] = {GL_RGB, GL_RGBA, GL_LUMINANCE};
            int k = 0;
            for (GLenum f : formats) {
                for (int align : {1, 4}) {
                    r.PixelStorei(GL_UNPACK_ALIGNMENT, align);
                    r.WindowPos3f(2.5f + 21.0f * float(k % 3), 3.49f + 20.0f * float(k / 3), 0.2f + 0.15f * float(k));
                    // A buffer of its own per alignment: Mesa's drawpixels cache keys on the pointer and contents,
                    // not on the unpack state (docs/mesa-facts.md).
                    r.DrawPixels(19, 13, f, GL_UNSIGNED_BYTE, u8.data() + (align == 4 ? 32 : 0));
                    r.RasterPos4f(-0.95f + 0.6f * float(k % 3), 0.3f, -0.3f + 0.2f * float(k), 1.0f);
                    r.DrawPixels(7, 9, f, GL_FLOAT, f32.data() + (align == 4 ? 4 : 0));
                    ++k;
                }
            }
        },
        type);
    CHECK(d.covered > 1000);
    CHECK(d.differing == 0);
}

TEST_CASE("glDrawPixels and glBitmap errors are Mesa's", "[shim][rasterpos]") {
    for (int shim = 0; shim < 2; ++shim) {
        CAPTURE(shim);
        OsmesaTarget t(shim == 1, GL_UNSIGNED_BYTE, 8, 8, FFSHIM_RASTERPOS_DRIVER);
        const RasterGl r(shim == 1);
        const GLubyte px[16]{};
        r.DrawPixels(-1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
        CHECK(t.gl.GetError() == GL_INVALID_VALUE);
        r.DrawPixels(1, 1, GL_TRIANGLES, GL_UNSIGNED_BYTE, px);
        CHECK(t.gl.GetError() == GL_INVALID_ENUM);
        r.DrawPixels(1, 1, GL_RGBA, GL_TRIANGLES, px);
        CHECK(t.gl.GetError() == GL_INVALID_ENUM);
        r.Bitmap(-1, 1, 0, 0, 0, 0, px);
        CHECK(t.gl.GetError() == GL_INVALID_VALUE);
    }
}

TEST_CASE("Text from display lists of bitmaps and the raster position kept by glPushAttrib are Mesa's",
          "[shim][rasterpos]") {
    const GLenum type = GENERATE(GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT));
    CAPTURE(type);
    const Diff d = compare(
        [&](const Gl& gl, const RasterGl& r, std::vector<RasterRead>& reads) {
            const auto gen_lists = gl_entry_point<GLuint (*)(GLsizei)>(r.shim, "glGenLists");
            const auto list_base = gl_entry_point<void (*)(GLuint)>(r.shim, "glListBase");
            const auto call_lists = gl_entry_point<void (*)(GLsizei, GLenum, const GLvoid*)>(r.shim, "glCallLists");
            REQUIRE(gen_lists);
            REQUIRE(list_base);
            REQUIRE(call_lists);
            r.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
            const GLuint base = gen_lists(4);
            for (GLuint i = 0; i < 4; ++i) { // four glyphs: the pattern shifted, each advancing 9 pixels
                GLubyte glyph[8];
                for (int k = 0; k < 8; ++k) glyph[k] = GLubyte(kGlyph[k] >> i | kGlyph[7 - k] << (8 - i));
                gl.NewList(base + i, GL_COMPILE);
                r.Bitmap(8, 8, 0.0f, 0.0f, 9.0f, 0.5f, glyph);
                gl.EndList();
            }
            gl.Color4f(0.9f, 0.6f, 0.1f, 1.0f);
            r.WindowPos2i(3, 40);
            gl.PushAttrib(GL_CURRENT_BIT);
            list_base(base);
            const GLubyte text[] = {0, 1, 2, 3, 3, 2};
            call_lists(6, GL_UNSIGNED_BYTE, text);
            reads.push_back(read_raster(r));
            gl.PopAttrib(); // the raster position back at (3, 40)
            reads.push_back(read_raster(r));
            gl.Color4f(0.1f, 0.3f, 0.9f, 1.0f);
            r.RasterPos4f(-0.7f, -0.5f, 0.0f, 1.0f); // the raster colour is fixed here, not at glBitmap
            gl.Color4f(1.0f, 0.0f, 0.0f, 1.0f);
            call_lists(4, GL_UNSIGNED_BYTE, text);
            reads.push_back(read_raster(r));
        },
        type);
    require_same_raster(d);
    REQUIRE(d.raster[0].size() == 3);
    CHECK(d.raster[0][1].v[0] == 3.0f);
    CHECK(d.raster[0][1].v[1] == 40.0f);
    CHECK(d.covered > 150);
    CHECK(d.differing == 0);
}

TEST_CASE("A valid glDrawPixels format the shim does not draw sets GL_INVALID_OPERATION where Mesa draws it",
          "[shim][rasterpos]") {
    // Mesa draws GL_LUMINANCE_ALPHA images; the shim does not model them: it says so (one line on stderr, once per
    // format and type) and sets GL_INVALID_OPERATION, as an unimplemented entry point does, instead of drawing nothing
    // silently.
    const GLubyte px[16]{};
    for (int shim = 0; shim < 2; ++shim) {
        CAPTURE(shim);
        OsmesaTarget t(shim == 1, GL_UNSIGNED_BYTE, 8, 8, FFSHIM_RASTERPOS_DRIVER);
        const RasterGl r(shim == 1);
        r.WindowPos2i(0, 0);
        r.DrawPixels(2, 2, GL_LUMINANCE_ALPHA, GL_UNSIGNED_BYTE, px);
        CHECK(t.gl.GetError() == (shim ? GLenum(GL_INVALID_OPERATION) : GLenum(GL_NO_ERROR)));
    }
}
