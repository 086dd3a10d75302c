// Where issue 18's public programs found the shim departing from Mesa 22.3 (docs/programs.md, "Deviations found"),
// on the shim against Mesa in the same process, bit for bit: the same GL calls on the system libOSMesa (llvmpipe, or
// softpipe in test_shim_programs_softpipe) and on the shim, RGBA8 pixels compared. D1: glMaterial between the
// primitives of a GL_COMPILE_AND_EXECUTE list; D2: how llvmpipe splits the quads of an indexed draw (a called
// list's); D3: the matrix flags a glPushMatrix leaves (a lit torus under glScalef).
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
#include <string>
#include <vector>

#ifndef FFSHIM_PROGRAMS_DRIVER
#define FFSHIM_PROGRAMS_DRIVER "llvmpipe"
#endif

namespace {

// Mesa's driver is chosen once per process: fix it before the first context.
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", FFSHIM_PROGRAMS_DRIVER, 1);
    return true;
}();

using Gl = ffc::GlTable;

// The entry points the scripts use beyond the GL table.
struct MoreGl {
    void (*Rectf)(GLfloat, GLfloat, GLfloat, GLfloat);
    void (*DrawArrays)(GLenum, GLint, GLsizei);
    void (*DrawElements)(GLenum, GLsizei, GLenum, const GLvoid*);
    void (*VertexPointer)(GLint, GLenum, GLsizei, const GLvoid*);
    void (*EnableClientState)(GLenum);
    void (*DisableClientState)(GLenum);
    void (*Flush)();
    void (*GetMaterialfv)(GLenum, GLenum, GLfloat*);
    void (*GetFloatv)(GLenum, GLfloat*);
    void (*Normal3f)(GLfloat, GLfloat, GLfloat);
    explicit MoreGl(bool shim)
        : Rectf(gl_entry_point<decltype(Rectf)>(shim, "glRectf")),
          DrawArrays(gl_entry_point<decltype(DrawArrays)>(shim, "glDrawArrays")),
          DrawElements(gl_entry_point<decltype(DrawElements)>(shim, "glDrawElements")),
          VertexPointer(gl_entry_point<decltype(VertexPointer)>(shim, "glVertexPointer")),
          EnableClientState(gl_entry_point<decltype(EnableClientState)>(shim, "glEnableClientState")),
          DisableClientState(gl_entry_point<decltype(DisableClientState)>(shim, "glDisableClientState")),
          Flush(gl_entry_point<decltype(Flush)>(shim, "glFlush")),
          GetMaterialfv(gl_entry_point<decltype(GetMaterialfv)>(shim, "glGetMaterialfv")),
          GetFloatv(gl_entry_point<decltype(GetFloatv)>(shim, "glGetFloatv")),
          Normal3f(gl_entry_point<decltype(Normal3f)>(shim, "glNormal3f")) {
        REQUIRE(Rectf);
        REQUIRE(DrawArrays);
        REQUIRE(DrawElements);
        REQUIRE(VertexPointer);
        REQUIRE(EnableClientState);
        REQUIRE(DisableClientState);
        REQUIRE(Flush);
        REQUIRE(GetMaterialfv);
        REQUIRE(GetFloatv);
        REQUIRE(Normal3f);
    }
};

constexpr int kSlots = 8, kSlotW = 16, kW = kSlots * kSlotW, kH = 16;
constexpr GLfloat kMaterials[4][4] = {{0.8f, 0, 0, 1}, {0, 0.8f, 0, 1}, {0, 0, 0.8f, 1}, {0.8f, 0.8f, 0, 1}};

// Plays a script, one character a call, on the current context: a lit row of kSlots slots under a directional white
// light, each primitive filling the next slot.
//   A B C D  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, red, green, blue, yellow)
//   q o t l  a primitive in the next slot: GL_QUADS, GL_POLYGON, GL_TRIANGLES (two), GL_LINES (ten)
//   r a      the slot as glRectf, as glDrawArrays(GL_QUADS) of a vertex array
//   L M      glCallList of an empty list, of a list that sets material D
//   s n      glShadeModel(GL_SMOOTH), glNormal3f(0, 0, 1): state calls
//   p P      glPushAttrib(GL_LIGHTING_BIT), glPopAttrib
//   g G f    glGetFloatv(GL_CURRENT_COLOR), glGetMaterialfv, glFlush: calls that are not compiled
//   ( [ )    glNewList(1, GL_COMPILE_AND_EXECUTE), glNewList(2, GL_COMPILE), glEndList
//   1 2      glCallList(1), glCallList(2)
void play(const Gl& gl, const MoreGl& more, const std::string& script) {
    static const GLfloat direction[4] = {0, 0, 1, 0}, white[4] = {1, 1, 1, 1};
    gl.Enable(GL_LIGHTING);
    gl.Enable(GL_LIGHT0);
    gl.Lightfv(GL_LIGHT0, GL_POSITION, direction);
    gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, white);
    gl.NewList(5, GL_COMPILE);
    gl.EndList();
    gl.NewList(6, GL_COMPILE);
    gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, kMaterials[3]);
    gl.EndList();
    gl.Clear(GL_COLOR_BUFFER_BIT);
    int slot = 0;
    GLfloat quad[8];
    float v[4];
    for (const char op : script) {
        const float x0 = -1 + slot * (2.0f / kSlots), x1 = x0 + 2.0f / kSlots;
        switch (op) {
        case 'A': case 'B': case 'C': case 'D':
            gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, kMaterials[op - 'A']);
            break;
        case 'q': case 'o':
            gl.Begin(op == 'q' ? GL_QUADS : GL_POLYGON);
            gl.Vertex3f(x0, -1, 0), gl.Vertex3f(x1, -1, 0), gl.Vertex3f(x1, 1, 0), gl.Vertex3f(x0, 1, 0);
            gl.End();
            ++slot;
            break;
        case 't':
            gl.Begin(GL_TRIANGLES);
            gl.Vertex3f(x0, -1, 0), gl.Vertex3f(x1, -1, 0), gl.Vertex3f(x1, 1, 0);
            gl.Vertex3f(x0, -1, 0), gl.Vertex3f(x1, 1, 0), gl.Vertex3f(x0, 1, 0);
            gl.End();
            ++slot;
            break;
        case 'l':
            gl.Begin(GL_LINES);
            for (int i = 0; i < 10; ++i) gl.Vertex3f(x0, -0.95f + 0.2f * i, 0), gl.Vertex3f(x1, -0.95f + 0.2f * i, 0);
            gl.End();
            ++slot;
            break;
        case 'r': more.Rectf(x0, -1, x1, 1), ++slot; break;
        case 'a': {
            const GLfloat corners[8] = {x0, -1, x1, -1, x1, 1, x0, 1};
            std::memcpy(quad, corners, sizeof quad);
            more.EnableClientState(GL_VERTEX_ARRAY);
            more.VertexPointer(2, GL_FLOAT, 0, quad);
            more.DrawArrays(GL_QUADS, 0, 4);
            more.DisableClientState(GL_VERTEX_ARRAY);
            ++slot;
            break;
        }
        case 'L': gl.CallList(5); break;
        case 'M': gl.CallList(6); break;
        case 's': gl.ShadeModel(GL_SMOOTH); break;
        case 'n': more.Normal3f(0, 0, 1); break;
        case 'p': gl.PushAttrib(GL_LIGHTING_BIT); break;
        case 'P': gl.PopAttrib(); break;
        case 'g': more.GetFloatv(GL_CURRENT_COLOR, v); break;
        case 'G': more.GetMaterialfv(GL_FRONT, GL_DIFFUSE, v); break;
        case 'f': more.Flush(); break;
        case '(': gl.NewList(1, GL_COMPILE_AND_EXECUTE); break;
        case '[': gl.NewList(2, GL_COMPILE); break;
        case ')': gl.EndList(); break;
        case '1': gl.CallList(1); break;
        case '2': gl.CallList(2); break;
        default: FAIL("unknown script character '" << op << "'");
        }
    }
    REQUIRE(gl.GetError() == GL_NO_ERROR);
    gl.Finish();
}

std::vector<std::uint8_t> render(bool shim, const char* profile, const std::string& script) {
    OsmesaTarget t(shim, GL_UNSIGNED_BYTE, kW, kH, profile);
    play(t.gl, MoreGl(shim), script);
    return t.rgba8;
}

std::size_t differing(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    REQUIRE(a.size() == b.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); i += 4) n += std::memcmp(&a[i], &b[i], 4) != 0;
    return n;
}

// The material each slot was drawn with, read at its centre: "ABCD" by the material's letter, '.' for nothing drawn.
std::string slot_materials(const std::vector<std::uint8_t>& rgba8) {
    std::string s;
    for (int i = 0; i < kSlots; ++i) {
        const std::uint8_t* p = &rgba8[(std::size_t(kH / 2) * kW + std::size_t(i) * kSlotW + kSlotW / 2) * 4];
        const bool r = p[0] > 200, g = p[1] > 200, b = p[2] > 200;
        s += r && g ? 'D' : r ? 'A' : g ? 'B' : b ? 'C' : (p[0] | p[1] | p[2]) ? '?' : '.';
    }
    return s;
}

// GLUT scube's view and light, which D1 and D2 of docs/programs.md were found in: glFrustum(-1, 1, -1, 1, 1, 3), the
// eye `distance` back, the depth test, light 0 at (2, 4, 2, 1) with ambient 0.2 and diffuse 0.8, GL_NORMALIZE; the
// buffers cleared.
void scube_view_and_light(const Gl& gl, float distance) {
    static const GLfloat pos[4] = {2, 4, 2, 1}, amb[4] = {.2f, .2f, .2f, 1}, dif[4] = {.8f, .8f, .8f, 1};
    gl.MatrixMode(GL_PROJECTION);
    gl.Frustum(-1, 1, -1, 1, 1, 3);
    gl.MatrixMode(GL_MODELVIEW);
    gl.Translatef(0, 0, -distance);
    gl.Enable(GL_DEPTH_TEST);
    gl.Enable(GL_LIGHTING);
    gl.Enable(GL_LIGHT0);
    gl.Enable(GL_NORMALIZE);
    gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
    gl.Lightfv(GL_LIGHT0, GL_AMBIENT, amb);
    gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, dif);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

} // namespace

TEST_CASE("GL_COMPILE_AND_EXECUTE lists draw their primitives when and as Mesa draws them", "[shim][lists]") {
    // Each script: the calls (play's key) and what it shows of Mesa's rule (docs/mesa-facts.md, "Display lists
    // compiled and executed").
    const auto [script, what] = GENERATE(table<const char*, const char*>({
        {"(AqBqCqDq)", "quads each take the next glMaterial's material and the last its own"},
        {"(AoBoCoDo)", "polygons the same"},
        {"(AtBtCtDt)", "triangles the same"},
        {"(AlBlClDl)", "lines the same"},
        {"(ArBrCrDr)", "glRect the same"},
        {"(AaBaCaDa)", "glDrawArrays the same"},
        {"(AqqCqq)", "every primitive since the last flush takes the material"},
        {"(AqAqBq)", "a glMaterial that restates the list's material flushes nothing"},
        {"(AqLqAqBq)", "after a compiled glCallList the list no longer knows its material"},
        {"(AqMqBq)", "a called list's material is executed after the primitives before the call"},
        {"(ApqBqPqBqCq)", "glPopAttrib leaves the list's material known"},
        {"(AqsBq)", "a state call runs after the primitives before it"},
        {"(AqnBq)", "glNormal runs after the primitives before it"},
        {"(AqgBq)", "a glGet is not compiled and flushes nothing"},
        {"(AqGBq)", "glGetMaterialfv flushes nothing"},
        {"(AqfBq)", "glFlush flushes nothing"},
        {"(AqBq)Cq", "glEndList runs what waits"},
        {"[AqBqCq)2", "a GL_COMPILE list called draws each with its own material"},
        {"AqBqCq", "immediate mode draws each with its own material"},
    }));
    CAPTURE(script, what, FFSHIM_PROGRAMS_DRIVER);
    const std::vector<std::uint8_t> mesa = render(false, FFSHIM_PROGRAMS_DRIVER, script);
    const std::vector<std::uint8_t> shim = render(true, FFSHIM_PROGRAMS_DRIVER, script);
    CAPTURE(slot_materials(mesa), slot_materials(shim));
    CHECK(differing(mesa, shim) == 0);
}

TEST_CASE("A GL_COMPILE_AND_EXECUTE list draws a primitive with the material of the glMaterial after it as Mesa does",
          "[shim][lists]") {
    // The old rule (each command executed as it is compiled, as GL says) gives "ABC....."; shim:spec keeps it.
    const std::string script = "(AqBqCq)";
    const std::string mesa = slot_materials(render(false, FFSHIM_PROGRAMS_DRIVER, script));
    CAPTURE(FFSHIM_PROGRAMS_DRIVER);
    REQUIRE(mesa == "BCC.....");
    CHECK(slot_materials(render(true, FFSHIM_PROGRAMS_DRIVER, script)) == mesa);
    CHECK(slot_materials(render(true, "spec", script)) == "ABC.....");
}

TEST_CASE("The checkerboard floor of docs/programs.md's D1 compiled and executed renders as on Mesa", "[shim][lists]") {
    // D1's program, smaller: a 4 x 4 checkerboard of GL_POLYGON squares, a glMaterial before each, under a scaled
    // and rotated modelview with GL_NORMALIZE, a positional light and a perspective projection.
    const auto draw = [](bool shim, bool compile_and_execute) {
        OsmesaTarget t(shim, GL_UNSIGNED_BYTE, 64, 64, FFSHIM_PROGRAMS_DRIVER);
        const Gl& gl = t.gl;
        static const GLfloat col[2][4] = {{0, 0, 0.8f, 1}, {0.8f, 0.8f, 0, 1}};
        scube_view_and_light(gl, 2);
        gl.Translatef(0, -1.5f, 0);
        gl.Rotatef(-90, 1, 0, 0);
        gl.Scalef(2, 2, 2);
        if (compile_and_execute) gl.NewList(1, GL_COMPILE_AND_EXECUTE);
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const float x0 = -1 + i / 2.f, x1 = x0 + 1 / 2.f, y0 = -1 + j / 2.f, y1 = y0 + 1 / 2.f;
                gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, col[(i ^ j) & 1]);
                gl.Begin(GL_POLYGON);
                gl.Vertex4f(x0, y1, 0, 1), gl.Vertex4f(x0, y0, 0, 1), gl.Vertex4f(x1, y0, 0, 1), gl.Vertex4f(x1, y1, 0, 1);
                gl.End();
            }
        if (compile_and_execute) gl.EndList();
        REQUIRE(gl.GetError() == GL_NO_ERROR);
        gl.Finish();
        return t.rgba8;
    };
    const std::vector<std::uint8_t> mesa = draw(false, true);
    CAPTURE(FFSHIM_PROGRAMS_DRIVER);
    // The case shows the rule: Mesa's list draws otherwise than its immediate mode (the squares change colour).
    REQUIRE(differing(mesa, draw(false, false)) > 500);
    CHECK(differing(mesa, draw(true, true)) == 0);
}

namespace {

// A lit torus of quad strips (ring radius 0.85, tube radius 0.275), each vertex with its unit normal.
void torus(const Gl& gl) {
    const int rings = 15, sides = 10;
    const float ring = 0.85f, tube = 0.275f, two_pi = 6.28318530718f;
    for (int i = 0; i < rings; ++i) {
        gl.Begin(GL_QUAD_STRIP);
        for (int j = 0; j <= sides; ++j)
            for (int k = 1; k >= 0; --k) {
                const float theta = two_pi * float(i + k) / rings, phi = two_pi * float(j) / sides;
                const float ct = std::cos(theta), st = std::sin(theta), cp = std::cos(phi), sp = std::sin(phi);
                gl.Normal3f(ct * cp, st * cp, sp);
                gl.Vertex3f(ct * (ring + tube * cp), st * (ring + tube * cp), tube * sp);
            }
        gl.End();
    }
}

// D3 of docs/programs.md, as our own program: lightlab's torus under a uniform glScalef and rotations, two coloured
// directional lights with a white specular, GL_NORMALIZE, after a modelview Mesa analyses from scratch (a
// glMultMatrixf, as gluLookAt's). `analyse` runs between that modelview and the torus's own transforms: where Mesa
// analyses the matrix there (glPushMatrix, or a call that validates the state), the scaled rotation inherits
// flags that make it angle-preserving, and Mesa inverts it by its transpose; else the draw analyses it from scratch
// as a general 3D matrix.
std::vector<std::uint8_t> scaled_torus(bool shim, const std::function<void(const Gl&, const MoreGl&)>& analyse) {
    OsmesaTarget t(shim, GL_UNSIGNED_BYTE, 256, 256, FFSHIM_PROGRAMS_DRIVER);
    const Gl& gl = t.gl;
    const MoreGl more(shim);
    static const GLfloat l0[4] = {-1, 0, 1, 0}, l1[4] = {1, 0, 1, 0}, red[4] = {1, 0, 0, 1}, green[4] = {0, 1, 0, 1};
    static const GLfloat white[4] = {1, 1, 1, 1}, amb[4] = {.33f, .22f, .03f, 1}, dif[4] = {.78f, .57f, .11f, 1};
    static const GLfloat spe[4] = {.99f, .91f, .81f, 1};
    static const GLfloat look[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -5, 1};
    gl.Lightfv(GL_LIGHT0, GL_POSITION, l0);
    gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, red);
    gl.Lightfv(GL_LIGHT0, GL_SPECULAR, white);
    gl.Lightfv(GL_LIGHT1, GL_POSITION, l1);
    gl.Lightfv(GL_LIGHT1, GL_DIFFUSE, green);
    gl.Lightfv(GL_LIGHT1, GL_SPECULAR, white);
    gl.Enable(GL_LIGHT0);
    gl.Enable(GL_LIGHT1);
    gl.Enable(GL_LIGHTING);
    gl.Enable(GL_DEPTH_TEST);
    gl.Enable(GL_NORMALIZE);
    gl.MatrixMode(GL_PROJECTION);
    gl.Frustum(-0.5, 0.5, -0.5, 0.5, 1, 10);
    gl.MatrixMode(GL_MODELVIEW);
    gl.MultMatrixf(look);
    gl.Translatef(0, 0, -1);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Materialfv(GL_FRONT, GL_AMBIENT, amb);
    gl.Materialfv(GL_FRONT, GL_DIFFUSE, dif);
    gl.Materialfv(GL_FRONT, GL_SPECULAR, spe);
    gl.Materialf(GL_FRONT, GL_SHININESS, 27.8f);
    analyse(gl, more);
    gl.Scalef(1.3f, 1.3f, 1.3f);
    gl.Rotatef(20, 1, 0, 0);
    gl.Translatef(-0.65f, 0.7f, 0);
    gl.Rotatef(90, 1, 0, 0);
    torus(gl);
    REQUIRE(gl.GetError() == GL_NO_ERROR);
    gl.Finish();
    return t.rgba8;
}

} // namespace

TEST_CASE("A lit torus under glScalef after a glPushMatrix renders as on Mesa", "[shim][matrix]") {
    using Analyse = std::function<void(const Gl&, const MoreGl&)>;
    static GLubyte pixels[64];
    static GLfloat none[6];
    const auto [what, analyse] = GENERATE(table<const char*, Analyse>({
        {"glPushMatrix (lightlab's display function)", [](const Gl& gl, const MoreGl&) { gl.PushMatrix(); }},
        {"glPushMatrix then glPopMatrix", [](const Gl& gl, const MoreGl&) { gl.PushMatrix(), gl.PopMatrix(); }},
        {"an empty glBegin/glEnd", [](const Gl& gl, const MoreGl&) { gl.Begin(GL_TRIANGLES), gl.End(); }},
        {"glDrawArrays of no vertex",
         [](const Gl&, const MoreGl& more) {
             more.EnableClientState(GL_VERTEX_ARRAY);
             more.VertexPointer(2, GL_FLOAT, 0, none);
             more.DrawArrays(GL_TRIANGLES, 0, 0);
             more.DisableClientState(GL_VERTEX_ARRAY);
         }},
        {"glReadPixels", [](const Gl& gl, const MoreGl&) { gl.ReadPixels(0, 0, 2, 2, GL_RGBA, GL_UNSIGNED_BYTE, pixels); }},
        {"glBitmap", [](const Gl& gl, const MoreGl&) { gl.Bitmap(2, 2, 0, 0, 0, 0, pixels); }},
    }));
    CAPTURE(what, FFSHIM_PROGRAMS_DRIVER);
    const std::vector<std::uint8_t> mesa = scaled_torus(false, analyse);
    // The case shows the rule: without the analysis Mesa draws other bits (a 1 LSB difference in a few pixels).
    REQUIRE(differing(mesa, scaled_torus(false, [](const Gl&, const MoreGl&) {})) > 0);
    CHECK(differing(mesa, scaled_torus(true, analyse)) == 0);
}

TEST_CASE("A lit torus under glScalef with no analysis before it renders as on Mesa", "[shim][matrix]") {
    // The draw analyses the scaled rotation from scratch (a general 3D matrix), on Mesa and on the shim alike.
    const auto nothing = [](const Gl&, const MoreGl&) {};
    CAPTURE(FFSHIM_PROGRAMS_DRIVER);
    CHECK(differing(scaled_torus(false, nothing), scaled_torus(true, nothing)) == 0);
}

namespace {

// D2 of docs/programs.md: a lit, tilted 6 x 6 grid of quads facing the viewer, nothing clipped, drawn by `draw` (its
// 144 corners given), under a positional light with a specular term.
using QuadDraw = std::function<void(const Gl&, const MoreGl&, const std::vector<GLfloat>&)>;
std::vector<std::uint8_t> quad_grid(bool shim, const QuadDraw& draw) {
    OsmesaTarget t(shim, GL_UNSIGNED_BYTE, 128, 128, FFSHIM_PROGRAMS_DRIVER);
    const Gl& gl = t.gl;
    const MoreGl more(shim);
    static const GLfloat mat[4] = {.8f, .6f, .3f, 1}, spe[4] = {.4f, .4f, .4f, 1};
    scube_view_and_light(gl, 2.2f);
    gl.Lightfv(GL_LIGHT0, GL_SPECULAR, spe);
    gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, mat);
    gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spe);
    gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, 10);
    gl.Rotatef(25, 1, 1, 0);
    gl.Scalef(0.7f, 0.7f, 0.7f);
    std::vector<GLfloat> corners; // x, y, z of each quad's corners (x0,y1) (x0,y0) (x1,y0) (x1,y1), as scube's
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i) {
            const float x0 = -1 + i / 3.f, x1 = -1 + (i + 1) / 3.f, y0 = -1 + j / 3.f, y1 = -1 + (j + 1) / 3.f;
            corners.insert(corners.end(), {x0, y1, 0, x0, y0, 0, x1, y0, 0, x1, y1, 0});
        }
    draw(gl, more, corners);
    REQUIRE(gl.GetError() == GL_NO_ERROR);
    gl.Finish();
    return t.rgba8;
}

void begin_quads(const Gl& gl, const std::vector<GLfloat>& v) {
    gl.Begin(GL_QUADS);
    for (std::size_t i = 0; i < v.size(); i += 3) gl.Vertex3f(v[i], v[i + 1], v[i + 2]);
    gl.End();
}

void element_quads(const MoreGl& more, const std::vector<GLfloat>& v) {
    static std::vector<GLuint> elements;
    elements.resize(v.size() / 3);
    for (std::size_t i = 0; i < elements.size(); ++i) elements[i] = static_cast<GLuint>(i);
    more.EnableClientState(GL_VERTEX_ARRAY);
    more.VertexPointer(3, GL_FLOAT, 0, v.data());
    more.DrawElements(GL_QUADS, static_cast<GLsizei>(elements.size()), GL_UNSIGNED_INT, elements.data());
    more.DisableClientState(GL_VERTEX_ARRAY);
}

} // namespace

TEST_CASE("Lit quads drawn indexed split as Mesa's llvmpipe splits them", "[shim][lists]") {
    const auto [what, draw] = GENERATE(table<const char*, QuadDraw>({
        {"glBegin(GL_QUADS) compiled and called (scube's checkerboard)",
         [](const Gl& gl, const MoreGl&, const std::vector<GLfloat>& v) {
             gl.NewList(1, GL_COMPILE), begin_quads(gl, v), gl.EndList(), gl.CallList(1);
         }},
        {"glRect compiled and called",
         [](const Gl& gl, const MoreGl& more, const std::vector<GLfloat>& v) {
             gl.NewList(1, GL_COMPILE);
             for (std::size_t i = 0; i < v.size(); i += 12) more.Rectf(v[i], v[i + 4], v[i + 6], v[i + 1]); // (x0,y0,x1,y1)
             gl.EndList();
             gl.CallList(1);
         }},
        {"glDrawArrays(GL_QUADS) compiled and called",
         [](const Gl& gl, const MoreGl& more, const std::vector<GLfloat>& v) {
             gl.NewList(1, GL_COMPILE);
             more.EnableClientState(GL_VERTEX_ARRAY);
             more.VertexPointer(3, GL_FLOAT, 0, v.data());
             more.DrawArrays(GL_QUADS, 0, static_cast<GLsizei>(v.size() / 3));
             more.DisableClientState(GL_VERTEX_ARRAY);
             gl.EndList();
             gl.CallList(1);
         }},
        {"glDrawElements(GL_QUADS)",
         [](const Gl&, const MoreGl& more, const std::vector<GLfloat>& v) { element_quads(more, v); }},
        {"glBegin(GL_QUADS) in immediate mode",
         [](const Gl& gl, const MoreGl&, const std::vector<GLfloat>& v) { begin_quads(gl, v); }},
        {"glBegin(GL_QUADS) compiled and executed",
         [](const Gl& gl, const MoreGl&, const std::vector<GLfloat>& v) {
             gl.NewList(1, GL_COMPILE_AND_EXECUTE), begin_quads(gl, v), gl.EndList();
         }},
    }));
    CAPTURE(what, FFSHIM_PROGRAMS_DRIVER);
    const std::vector<std::uint8_t> mesa = quad_grid(false, draw);
    CHECK(differing(mesa, quad_grid(true, draw)) == 0);
}

TEST_CASE("Mesa's llvmpipe splits the quads of a called list otherwise than immediate-mode quads", "[shim][lists]") {
    // The case above shows the rule only where the two splits differ: llvmpipe's lp_setup_draw_arrays takes a
    // smooth quad as (0,1,2),(0,2,3), lp_setup_draw_elements as (0,1,3),(1,2,3); softpipe splits both alike.
    const QuadDraw immediate = [](const Gl& gl, const MoreGl&, const std::vector<GLfloat>& v) { begin_quads(gl, v); };
    const QuadDraw elements = [](const Gl&, const MoreGl& more, const std::vector<GLfloat>& v) {
        element_quads(more, v);
    };
    const std::size_t split_apart = differing(quad_grid(false, immediate), quad_grid(false, elements));
    CAPTURE(FFSHIM_PROGRAMS_DRIVER);
    if (std::strcmp(FFSHIM_PROGRAMS_DRIVER, "llvmpipe") == 0) CHECK(split_apart > 20); // 49 px measured
    else CHECK(split_apart == 0);
    CHECK(differing(quad_grid(true, immediate), quad_grid(true, elements)) == split_apart);
}

namespace {

// D4 of docs/programs.md: what one extension the shim's GL_EXTENSIONS names does, on the current context: its entry
// points (looked up by name, as a program gets them) and enums in use, everything observable appended to `out`
// (pixels, query results, errors), to be compared with Mesa's.
using ExtensionCheck = std::function<void(bool shim, const Gl&, std::vector<double>& out)>;

template <class Fn> Fn entry(bool shim, const char* name) {
    const Fn f = gl_entry_point<Fn>(shim, name);
    INFO(name);
    REQUIRE(f);
    return f;
}

void read_back(const Gl& gl, std::vector<double>& out) {
    std::uint8_t px[8 * 8 * 4];
    gl.ReadPixels(0, 0, 8, 8, GL_RGBA, GL_UNSIGNED_BYTE, px);
    out.insert(out.end(), std::begin(px), std::end(px));
    out.push_back(gl.GetError());
}

void get_floats(bool shim, GLenum pname, int n, std::vector<double>& out) {
    GLfloat v[16] = {};
    entry<void (*)(GLenum, GLfloat*)>(shim, "glGetFloatv")(pname, v);
    out.insert(out.end(), v, v + n);
}

// A blended square over a cleared grey: the blending state set by `set`.
void blended_square(const Gl& gl, std::vector<double>& out, const std::function<void()>& set) {
    gl.ClearColor(0.25f, 0.5f, 0.75f, 0.5f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.Enable(GL_BLEND);
    set();
    gl.Begin(GL_TRIANGLES);
    gl.Color4f(0.9f, 0.3f, 0.6f, 0.7f), gl.Vertex3f(-1, -1, 0), gl.Vertex3f(3, -1, 0);
    gl.Color4f(0.1f, 0.8f, 0.2f, 0.4f), gl.Vertex3f(-1, 3, 0);
    gl.End();
    read_back(gl, out);
}

// An image of each format drawn and read back: 8 x 8 pixels of n components, bytes and floats.
void pixel_format(bool shim, const Gl& gl, GLenum format, int n, std::vector<double>& out) {
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    std::uint8_t bytes[8 * 8 * 4];
    GLfloat floats[8 * 8 * 4];
    for (int i = 0; i < 8 * 8 * n; ++i) bytes[i] = static_cast<std::uint8_t>(37 * i + 11), floats[i] = (i % 7) / 6.0f;
    const auto read_pixels = entry<void (*)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, GLvoid*)>(shim, "glReadPixels");
    for (const GLenum type : {GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT)}) {
        gl.Clear(GL_COLOR_BUFFER_BIT);
        gl.RasterPos4f(-1, -1, 0, 1);
        entry<void (*)(GLsizei, GLsizei, GLenum, GLenum, const GLvoid*)>(shim, "glDrawPixels")(
            8, 8, format, type, type == GL_FLOAT ? static_cast<const void*>(floats) : bytes);
        read_back(gl, out);
        std::uint8_t b[8 * 8 * 4] = {};
        GLfloat f[8 * 8 * 4] = {};
        read_pixels(0, 0, 8, 8, format, type, type == GL_FLOAT ? static_cast<void*>(f) : b);
        if (type == GL_FLOAT) out.insert(out.end(), f, f + 8 * 8 * n);
        else out.insert(out.end(), b, b + 8 * 8 * n);
        out.push_back(gl.GetError());
    }
}

// A lit square under a scale (rescaled or normalised normals, specular terms), the lighting state set by `set`.
void lit_square(const Gl& gl, std::vector<double>& out, const std::function<void()>& set) {
    static const GLfloat pos[4] = {0.3f, 0.4f, 1, 0}, spe[4] = {1, 1, 1, 1};
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.Enable(GL_LIGHTING);
    gl.Enable(GL_LIGHT0);
    gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
    gl.Lightfv(GL_LIGHT0, GL_SPECULAR, spe);
    gl.Materialfv(GL_FRONT, GL_SPECULAR, spe);
    gl.Materialf(GL_FRONT, GL_SHININESS, 20);
    gl.Scalef(0.5f, 0.5f, 0.5f);
    set();
    gl.Begin(GL_QUADS);
    gl.Normal3f(0, 0, 1), gl.Vertex3f(-2, -2, 0), gl.Normal3f(0.3f, 0, 1), gl.Vertex3f(2, -2, 0);
    gl.Normal3f(0, 0.3f, 1), gl.Vertex3f(2, 2, 0), gl.Normal3f(-0.3f, 0, 1), gl.Vertex3f(-2, 2, 0);
    gl.End();
    read_back(gl, out);
}

const std::vector<std::pair<std::string, ExtensionCheck>>& extension_checks() {
    static const std::vector<std::pair<std::string, ExtensionCheck>> checks = {
        {"GL_EXT_abgr", [](bool shim, const Gl& gl, std::vector<double>& out) { pixel_format(shim, gl, 0x8000, 4, out); }},
        {"GL_EXT_bgra",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             pixel_format(shim, gl, GL_BGRA, 4, out);
             pixel_format(shim, gl, GL_BGR, 3, out);
         }},
        {"GL_EXT_blend_color",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             const auto blend_color = entry<void (*)(GLfloat, GLfloat, GLfloat, GLfloat)>(shim, "glBlendColorEXT");
             blended_square(gl, out, [&] {
                 blend_color(0.2f, 0.4f, 0.6f, 0.8f);
                 gl.BlendFunc(GL_CONSTANT_COLOR, GL_ONE_MINUS_CONSTANT_ALPHA);
             });
             get_floats(shim, GL_BLEND_COLOR, 4, out);
         }},
        {"GL_EXT_blend_minmax",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             const auto equation = entry<void (*)(GLenum)>(shim, "glBlendEquationEXT");
             blended_square(gl, out, [&] { equation(GL_MAX); });
             blended_square(gl, out, [&] { equation(GL_MIN); });
             get_floats(shim, GL_BLEND_EQUATION, 1, out);
         }},
        {"GL_EXT_blend_subtract",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             const auto equation = entry<void (*)(GLenum)>(shim, "glBlendEquationEXT");
             blended_square(gl, out, [&] { equation(GL_FUNC_REVERSE_SUBTRACT), gl.BlendFunc(GL_SRC_ALPHA, GL_ONE); });
         }},
        {"GL_EXT_draw_range_elements",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             static const GLfloat v[8] = {-1, -1, 1, -1, 1, 1, -1, 1};
             static const GLubyte e[6] = {0, 1, 2, 0, 2, 3};
             gl.Clear(GL_COLOR_BUFFER_BIT);
             entry<void (*)(GLenum)>(shim, "glEnableClientState")(GL_VERTEX_ARRAY);
             entry<void (*)(GLint, GLenum, GLsizei, const GLvoid*)>(shim, "glVertexPointer")(2, GL_FLOAT, 0, v);
             entry<void (*)(GLenum, GLuint, GLuint, GLsizei, GLenum, const GLvoid*)>(shim, "glDrawRangeElementsEXT")(
                 GL_TRIANGLES, 0, 3, 6, GL_UNSIGNED_BYTE, e);
             read_back(gl, out);
             get_floats(shim, GL_MAX_ELEMENTS_VERTICES, 1, out);
             get_floats(shim, GL_MAX_ELEMENTS_INDICES, 1, out);
         }},
        {"GL_EXT_rescale_normal",
         [](bool, const Gl& gl, std::vector<double>& out) {
             lit_square(gl, out, [&] { gl.Enable(GL_RESCALE_NORMAL_EXT); });
         }},
        {"GL_EXT_separate_specular_color",
         [](bool, const Gl& gl, std::vector<double>& out) {
             lit_square(gl, out, [&] { gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL_EXT, GL_SEPARATE_SPECULAR_COLOR_EXT); });
         }},
        {"GL_ARB_transpose_matrix",
         [](bool shim, const Gl&, std::vector<double>& out) {
             const GLfloat m[16] = {1, 2, 0, 3, 0, 1, 0, 4, 0, 0, 2, 5, 0, 0, 0, 1};
             const GLdouble d[16] = {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1};
             entry<void (*)(const GLfloat*)>(shim, "glLoadTransposeMatrixfARB")(m);
             entry<void (*)(const GLdouble*)>(shim, "glMultTransposeMatrixdARB")(d);
             get_floats(shim, GL_MODELVIEW_MATRIX, 16, out);
             get_floats(shim, GL_TRANSPOSE_MODELVIEW_MATRIX_ARB, 16, out);
             entry<void (*)(GLenum)>(shim, "glMatrixMode")(GL_PROJECTION);
             entry<void (*)(const GLdouble*)>(shim, "glLoadTransposeMatrixdARB")(d);
             entry<void (*)(const GLfloat*)>(shim, "glMultTransposeMatrixfARB")(m);
             get_floats(shim, GL_TRANSPOSE_PROJECTION_MATRIX_ARB, 16, out);
             get_floats(shim, GL_TRANSPOSE_TEXTURE_MATRIX_ARB, 16, out);
         }},
        {"GL_EXT_blend_func_separate",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             const auto func = entry<void (*)(GLenum, GLenum, GLenum, GLenum)>(shim, "glBlendFuncSeparateEXT");
             blended_square(gl, out, [&] { func(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ZERO); });
         }},
        {"GL_NV_blend_square",
         [](bool, const Gl& gl, std::vector<double>& out) {
             blended_square(gl, out, [&] { gl.BlendFunc(GL_SRC_COLOR, GL_DST_COLOR); });
             blended_square(gl, out, [&] { gl.BlendFunc(GL_ONE_MINUS_DST_COLOR, GL_ONE_MINUS_SRC_COLOR); });
         }},
        {"GL_NV_light_max_exponent",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             get_floats(shim, GL_MAX_SHININESS_NV, 1, out);
             get_floats(shim, GL_MAX_SPOT_EXPONENT_NV, 1, out);
             out.push_back(gl.GetError());
         }},
        {"GL_ARB_window_pos",
         [](bool shim, const Gl& gl, std::vector<double>& out) {
             entry<void (*)(GLfloat, GLfloat)>(shim, "glWindowPos2fARB")(3.25f, 4.5f);
             get_floats(shim, GL_CURRENT_RASTER_POSITION, 4, out);
             const GLdouble p[3] = {1.5, 2.75, 0.25};
             entry<void (*)(const GLdouble*)>(shim, "glWindowPos3dvARB")(p);
             get_floats(shim, GL_CURRENT_RASTER_POSITION, 4, out);
             entry<void (*)(GLint, GLint, GLint)>(shim, "glWindowPos3iARB")(5, 6, 1);
             get_floats(shim, GL_CURRENT_RASTER_POSITION, 4, out);
             out.push_back(gl.GetError());
         }},
        {"GL_EXT_stencil_wrap",
         [](bool, const Gl& gl, std::vector<double>& out) {
             gl.ClearStencil(254);
             gl.Clear(GL_STENCIL_BUFFER_BIT);
             gl.Enable(GL_STENCIL_TEST);
             gl.StencilFunc(GL_ALWAYS, 0, 0xff);
             gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR_WRAP_EXT);
             for (int k = 0; k < 3; ++k) { // 254 -> 255 -> 0 -> 1 where the triangle is
                 gl.Begin(GL_TRIANGLES);
                 gl.Vertex3f(-1, -1, 0), gl.Vertex3f(1, -1, 0), gl.Vertex3f(-1, 1, 0);
                 gl.End();
             }
             gl.StencilOp(GL_KEEP, GL_KEEP, GL_DECR_WRAP_EXT);
             gl.Begin(GL_TRIANGLES);
             gl.Vertex3f(-1, 1, 0), gl.Vertex3f(1, -1, 0), gl.Vertex3f(1, 1, 0);
             gl.End();
             std::uint8_t s[8 * 8];
             gl.ReadPixels(0, 0, 8, 8, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, s);
             out.insert(out.end(), std::begin(s), std::end(s));
             out.push_back(gl.GetError());
         }},
    };
    return checks;
}

std::vector<std::string> words(const char* s) {
    std::vector<std::string> w;
    std::string cur;
    for (; s && *s; ++s) {
        if (*s == ' ') {
            if (!cur.empty()) w.push_back(cur);
            cur.clear();
        } else {
            cur += *s;
        }
    }
    if (!cur.empty()) w.push_back(cur);
    return w;
}

} // namespace

TEST_CASE("glGetString(GL_EXTENSIONS) names extensions of Mesa's in Mesa's order and form", "[shim][extensions]") {
    CAPTURE(FFSHIM_PROGRAMS_DRIVER);
    OsmesaTarget mesa(false, GL_UNSIGNED_BYTE, 8, 8, FFSHIM_PROGRAMS_DRIVER);
    const std::string mesa_string = reinterpret_cast<const char*>(mesa.gl.GetString(GL_EXTENSIONS));
    OsmesaTarget shim(true, GL_UNSIGNED_BYTE, 8, 8, FFSHIM_PROGRAMS_DRIVER);
    const char* shim_chars = reinterpret_cast<const char*>(shim.gl.GetString(GL_EXTENSIONS));
    REQUIRE(shim_chars);
    const std::string shim_string = shim_chars;
    CAPTURE(shim_string);
    // Mesa's form: names separated by one space, a space after the last.
    REQUIRE(mesa_string.back() == ' ');
    CHECK(shim_string.back() == ' ');
    CHECK(shim_string.find("  ") == std::string::npos);
    // Each of the shim's is Mesa's, in Mesa's order: a subsequence of Mesa's list.
    const std::vector<std::string> ours = words(shim_chars), theirs = words(mesa_string.c_str());
    std::size_t at = 0;
    for (const std::string& name : ours) {
        CAPTURE(name);
        while (at < theirs.size() && theirs[at] != name) ++at;
        CHECK(at < theirs.size());
    }
    // And each has its check below, no more and no fewer.
    std::vector<std::string> checked;
    for (const auto& [name, check] : extension_checks()) checked.push_back(name);
    CHECK(ours == checked);
}

TEST_CASE("Each extension glGetString(GL_EXTENSIONS) names works on the shim as on Mesa", "[shim][extensions]") {
    const auto& checks = extension_checks();
    const std::size_t i = GENERATE_COPY(range(std::size_t(0), checks.size()));
    const auto& [name, check] = checks[i];
    CAPTURE(name, FFSHIM_PROGRAMS_DRIVER);
    std::vector<double> results[2];
    for (const bool shim : {false, true}) {
        OsmesaTarget t(shim, GL_UNSIGNED_BYTE, 8, 8, FFSHIM_PROGRAMS_DRIVER);
        check(shim, t.gl, results[shim]);
        t.gl.Finish();
        results[shim].push_back(t.gl.GetError());
    }
    REQUIRE(results[0].size() == results[1].size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < results[0].size(); ++k)
        differ += std::memcmp(&results[0][k], &results[1][k], sizeof(double)) != 0;
    CHECK(differ == 0);
}
