// Replay: the exact GL call sequence a case issues, recorded through a GlTable of logging functions.
#include "ffconform/case.h"
#include "ffconform/replay.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace {

std::vector<std::string> g_log;
GLenum g_error = GL_NO_ERROR;

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string name(GLenum e) {
    switch (e) {
#define N(x) case x: return #x;
        N(GL_LIGHT0) N(GL_LIGHT1) N(GL_LIGHT2) N(GL_LIGHT3) N(GL_LIGHT7) N(GL_AMBIENT) N(GL_DIFFUSE) N(GL_SPECULAR)
        N(GL_POSITION) N(GL_SPOT_DIRECTION) N(GL_SPOT_EXPONENT) N(GL_SPOT_CUTOFF) N(GL_CONSTANT_ATTENUATION)
        N(GL_LINEAR_ATTENUATION) N(GL_QUADRATIC_ATTENUATION) N(GL_EMISSION) N(GL_SHININESS) N(GL_AMBIENT_AND_DIFFUSE)
        N(GL_FRONT) N(GL_BACK) N(GL_FRONT_AND_BACK) N(GL_LIGHTING) N(GL_COLOR_MATERIAL) N(GL_NORMALIZE)
        N(GL_RESCALE_NORMAL) N(GL_DEPTH_TEST) N(GL_CULL_FACE) N(GL_STENCIL_TEST) N(GL_FLAT) N(GL_CW) N(GL_LEQUAL)
        N(GL_ALWAYS) N(GL_KEEP) N(GL_REPLACE) N(GL_PROJECTION) N(GL_MODELVIEW) N(GL_TRIANGLES)
        N(GL_LIGHT_MODEL_AMBIENT) N(GL_LIGHT_MODEL_LOCAL_VIEWER) N(GL_LIGHT_MODEL_TWO_SIDE)
        N(GL_LIGHT_MODEL_COLOR_CONTROL) N(GL_SEPARATE_SPECULAR_COLOR)
        N(GL_MAP2_VERTEX_4) N(GL_MAP2_COLOR_4) N(GL_AUTO_NORMAL) N(GL_POINT) // evaluators
        N(GL_POINTS) N(GL_LINES) N(GL_LINE_STRIP) N(GL_LINE_LOOP) N(GL_LINE_STIPPLE)
#undef N
    case GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT:
        return "GL_COLOR_BUFFER_BIT|GL_DEPTH_BUFFER_BIT|GL_STENCIL_BUFFER_BIT";
    default: return "0x" + std::to_string(e);
    }
}

std::string list(const GLfloat* v, int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += (i ? " " : "") + num(v[i]);
    return out;
}

void log(std::string s) { g_log.push_back(std::move(s)); }

ffc::GlTable recorder() {
    ffc::GlTable t;
    t.Enable = [](GLenum c) { log("glEnable(" + name(c) + ")"); };
    t.Disable = [](GLenum c) { log("glDisable(" + name(c) + ")"); };
    t.ShadeModel = [](GLenum m) { log("glShadeModel(" + name(m) + ")"); };
    t.FrontFace = [](GLenum m) { log("glFrontFace(" + name(m) + ")"); };
    t.CullFace = [](GLenum m) { log("glCullFace(" + name(m) + ")"); };
    t.DepthFunc = [](GLenum f) { log("glDepthFunc(" + name(f) + ")"); };
    t.Viewport = [](GLint x, GLint y, GLsizei w, GLsizei h) {
        log("glViewport(" + num(x) + ", " + num(y) + ", " + num(w) + ", " + num(h) + ")");
    };
    t.ClearColor = [](GLclampf r, GLclampf g, GLclampf b, GLclampf a) {
        log("glClearColor(" + num(r) + ", " + num(g) + ", " + num(b) + ", " + num(a) + ")");
    };
    t.ClearDepth = [](GLclampd d) { log("glClearDepth(" + num(d) + ")"); };
    t.ClearStencil = [](GLint s) { log("glClearStencil(" + num(s) + ")"); };
    t.Clear = [](GLbitfield m) { log("glClear(" + name(m) + ")"); };
    t.StencilFunc = [](GLenum f, GLint r, GLuint m) { log("glStencilFunc(" + name(f) + ", " + num(r) + ", " + num(m) + ")"); };
    t.StencilOp = [](GLenum a, GLenum b, GLenum c) { log("glStencilOp(" + name(a) + ", " + name(b) + ", " + name(c) + ")"); };
    t.MatrixMode = [](GLenum m) { log("glMatrixMode(" + name(m) + ")"); };
    t.LoadIdentity = [] { log("glLoadIdentity()"); };
    t.LoadMatrixf = [](const GLfloat* m) { log("glLoadMatrixf(" + list(m, 16) + ")"); };
    t.MultMatrixf = [](const GLfloat* m) { log("glMultMatrixf(" + list(m, 16) + ")"); };
    t.PushMatrix = [] { log("glPushMatrix()"); };
    t.PopMatrix = [] { log("glPopMatrix()"); };
    t.Translatef = [](GLfloat x, GLfloat y, GLfloat z) { log("glTranslatef(" + num(x) + ", " + num(y) + ", " + num(z) + ")"); };
    t.Rotatef = [](GLfloat a, GLfloat x, GLfloat y, GLfloat z) {
        log("glRotatef(" + num(a) + ", " + num(x) + ", " + num(y) + ", " + num(z) + ")");
    };
    t.Scalef = [](GLfloat x, GLfloat y, GLfloat z) { log("glScalef(" + num(x) + ", " + num(y) + ", " + num(z) + ")"); };
    t.Frustum = [](GLdouble l, GLdouble r, GLdouble b, GLdouble tp, GLdouble n, GLdouble f) {
        log("glFrustum(" + num(l) + ", " + num(r) + ", " + num(b) + ", " + num(tp) + ", " + num(n) + ", " + num(f) + ")");
    };
    t.Ortho = [](GLdouble l, GLdouble r, GLdouble b, GLdouble tp, GLdouble n, GLdouble f) {
        log("glOrtho(" + num(l) + ", " + num(r) + ", " + num(b) + ", " + num(tp) + ", " + num(n) + ", " + num(f) + ")");
    };
    t.Lightf = [](GLenum l, GLenum p, GLfloat v) { log("glLightf(" + name(l) + ", " + name(p) + ", " + num(v) + ")"); };
    t.Lightfv = [](GLenum l, GLenum p, const GLfloat* v) {
        log("glLightfv(" + name(l) + ", " + name(p) + ", " + list(v, p == GL_SPOT_DIRECTION ? 3 : 4) + ")");
    };
    t.LightModelf = [](GLenum p, GLfloat v) { log("glLightModelf(" + name(p) + ", " + num(v) + ")"); };
    t.LightModelfv = [](GLenum p, const GLfloat* v) { log("glLightModelfv(" + name(p) + ", " + list(v, 4) + ")"); };
    t.LightModeli = [](GLenum p, GLint v) {
        log("glLightModeli(" + name(p) + ", " + (p == GL_LIGHT_MODEL_COLOR_CONTROL ? name(static_cast<GLenum>(v)) : num(v)) + ")");
    };
    t.Materialf = [](GLenum f, GLenum p, GLfloat v) { log("glMaterialf(" + name(f) + ", " + name(p) + ", " + num(v) + ")"); };
    t.Materialfv = [](GLenum f, GLenum p, const GLfloat* v) {
        log("glMaterialfv(" + name(f) + ", " + name(p) + ", " + list(v, 4) + ")");
    };
    t.ColorMaterial = [](GLenum f, GLenum m) { log("glColorMaterial(" + name(f) + ", " + name(m) + ")"); };
    t.Begin = [](GLenum m) { log("glBegin(" + name(m) + ")"); };
    t.End = [] { log("glEnd()"); };
    t.Color4f = [](GLfloat r, GLfloat g, GLfloat b, GLfloat a) {
        log("glColor4f(" + num(r) + ", " + num(g) + ", " + num(b) + ", " + num(a) + ")");
    };
    t.Normal3f = [](GLfloat x, GLfloat y, GLfloat z) { log("glNormal3f(" + num(x) + ", " + num(y) + ", " + num(z) + ")"); };
    t.Vertex3f = [](GLfloat x, GLfloat y, GLfloat z) { log("glVertex3f(" + num(x) + ", " + num(y) + ", " + num(z) + ")"); };
    t.Vertex4f = [](GLfloat x, GLfloat y, GLfloat z, GLfloat w) {
        log("glVertex4f(" + num(x) + ", " + num(y) + ", " + num(z) + ", " + num(w) + ")");
    };
    t.Finish = [] { log("glFinish()"); };
    t.ReadPixels = [](GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, GLvoid*) { log("glReadPixels()"); };
    t.GetError = [] {
        GLenum e = g_error;
        g_error = GL_NO_ERROR;
        return e;
    };
    t.GetString = [](GLenum) -> const GLubyte* { return nullptr; };
    // call-order probes
    t.NewList = [](GLuint l, GLenum m) { log("glNewList(" + num(l) + ", " + name(m) + ")"); };
    t.EndList = [] { log("glEndList()"); };
    t.CallList = [](GLuint l) { log("glCallList(" + num(l) + ")"); };
    t.PushAttrib = [](GLbitfield m) { log("glPushAttrib(" + num(m) + ")"); };
    t.PopAttrib = [] { log("glPopAttrib()"); };
    // evaluators
    t.Map2f = [](GLenum target, GLfloat u1, GLfloat u2, GLint us, GLint uo, GLfloat v1, GLfloat v2, GLint vs, GLint vo,
                 const GLfloat* p) {
        std::string pts;
        for (GLint i = 0; i < uo * vo * (us / vo); ++i) pts += (i ? " " : "") + num(p[i]);
        log("glMap2f(" + name(target) + ", " + num(u1) + ", " + num(u2) + ", " + std::to_string(us) + ", " +
            std::to_string(uo) + ", " + num(v1) + ", " + num(v2) + ", " + std::to_string(vs) + ", " + std::to_string(vo) +
            ", [" + pts + "])");
    };
    t.MapGrid2f = [](GLint un, GLfloat u1, GLfloat u2, GLint vn, GLfloat v1, GLfloat v2) {
        log("glMapGrid2f(" + std::to_string(un) + ", " + num(u1) + ", " + num(u2) + ", " + std::to_string(vn) + ", " +
            num(v1) + ", " + num(v2) + ")");
    };
    t.EvalMesh2 = [](GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2) {
        log("glEvalMesh2(" + name(mode) + ", " + std::to_string(i1) + ", " + std::to_string(i2) + ", " +
            std::to_string(j1) + ", " + std::to_string(j2) + ")");
    };
    // Lines and points (issue 17)
    t.LineWidth = [](GLfloat w) { log("glLineWidth(" + num(w) + ")"); };
    t.PointSize = [](GLfloat s) { log("glPointSize(" + num(s) + ")"); };
    t.LineStipple = [](GLint f, GLushort p) { log("glLineStipple(" + num(f) + ", " + num(p) + ")"); };
    // Issue 17: user clip planes.
    t.ClipPlane = [](GLenum p, const GLdouble* e) {
        log("glClipPlane(GL_CLIP_PLANE" + std::to_string(p - GL_CLIP_PLANE0) + ", " + num(GLfloat(e[0])) + " " +
            num(GLfloat(e[1])) + " " + num(GLfloat(e[2])) + " " + num(GLfloat(e[3])) + ")");
    };
    // Issue 17: scissor.
    t.Scissor = [](GLint x, GLint y, GLsizei w, GLsizei h) {
        log("glScissor(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(w) + ", " +
            std::to_string(h) + ")");
    };
    // Issue 17: raster position and bitmaps.
    t.RasterPos4f = [](GLfloat x, GLfloat y, GLfloat z, GLfloat w) {
        log("glRasterPos4f(" + num(x) + ", " + num(y) + ", " + num(z) + ", " + num(w) + ")");
    };
    t.Bitmap = [](GLsizei w, GLsizei h, GLfloat xo, GLfloat yo, GLfloat xm, GLfloat ym, const GLubyte*) {
        log("glBitmap(" + std::to_string(w) + ", " + std::to_string(h) + ", " + num(xo) + ", " + num(yo) + ", " +
            num(xm) + ", " + num(ym) + ")");
    };
    t.PixelStorei = [](GLenum p, GLint v) { log("glPixelStorei(" + std::to_string(p) + ", " + std::to_string(v) + ")"); };
    // Issue 17: fog.
    t.Fogf = [](GLenum p, GLfloat v) { log("glFogf(0x" + std::to_string(p) + ", " + num(v) + ")"); };
    t.Fogi = [](GLenum p, GLint v) { log("glFogi(0x" + std::to_string(p) + ", " + std::to_string(v) + ")"); };
    t.Fogfv = [](GLenum p, const GLfloat* v) {
        log("glFogfv(0x" + std::to_string(p) + ", " + num(v[0]) + " " + num(v[1]) + " " + num(v[2]) + " " + num(v[3]) + ")");
    };
    // Issue 17: alpha test and polygon stipple (the stipple's first row and last byte stand for its 128 bytes).
    t.AlphaFunc = [](GLenum f, GLclampf r) { log("glAlphaFunc(0x" + std::to_string(f) + ", " + num(r) + ")"); };
    t.PolygonStipple = [](const GLubyte* m) {
        log("glPolygonStipple(" + std::to_string(m[0]) + " " + std::to_string(m[1]) + " " + std::to_string(m[2]) + " " +
            std::to_string(m[3]) + " .. " + std::to_string(m[127]) + ")");
    };
    // Issue 17: polygon mode and offset.
    t.PolygonMode = [](GLenum face, GLenum mode) {
        log("glPolygonMode(0x" + std::to_string(face) + ", 0x" + std::to_string(mode) + ")");
    };
    t.PolygonOffset = [](GLfloat factor, GLfloat units) {
        log("glPolygonOffset(" + num(factor) + ", " + num(units) + ")");
    };
    // Issue 17: blending.
    t.BlendFunc = [](GLenum s, GLenum d) { log("glBlendFunc(" + std::to_string(s) + ", " + std::to_string(d) + ")"); };
    t.BlendFuncSeparate = [](GLenum sr, GLenum dr, GLenum sa, GLenum da) {
        log("glBlendFuncSeparate(" + std::to_string(sr) + ", " + std::to_string(dr) + ", " + std::to_string(sa) + ", " +
            std::to_string(da) + ")");
    };
    t.BlendEquationSeparate = [](GLenum rgb, GLenum a) {
        log("glBlendEquationSeparate(" + std::to_string(rgb) + ", " + std::to_string(a) + ")");
    };
    t.BlendColor = [](GLfloat r, GLfloat g, GLfloat b, GLfloat a) {
        log("glBlendColor(" + num(r) + " " + num(g) + " " + num(b) + " " + num(a) + ")");
    };
    t.DepthMask = [](GLboolean f) { log("glDepthMask(" + std::to_string(int(f)) + ")"); };
    // Issue 19: texturing (an image by its size and format, a pointer's values by their first).
    t.TexImage2D = [](GLenum, GLint level, GLint internal, GLsizei w, GLsizei h, GLint border, GLenum format, GLenum type,
                      const GLvoid*) {
        log("glTexImage2D(" + std::to_string(level) + ", " + std::to_string(internal) + ", " + std::to_string(w) + "x" +
            std::to_string(h) + ", " + std::to_string(border) + ", " + std::to_string(format) + ", " +
            std::to_string(type) + ")");
    };
    t.TexSubImage2D = [](GLenum, GLint level, GLint x, GLint y, GLsizei w, GLsizei h, GLenum format, GLenum type,
                         const GLvoid*) {
        log("glTexSubImage2D(" + std::to_string(level) + ", " + std::to_string(x) + " " + std::to_string(y) + ", " +
            std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(format) + ", " + std::to_string(type) + ")");
    };
    t.TexParameteri = [](GLenum, GLenum p, GLint v) { log("glTexParameteri(" + std::to_string(p) + ", " + std::to_string(v) + ")"); };
    t.TexParameterf = [](GLenum, GLenum p, GLfloat v) { log("glTexParameterf(" + std::to_string(p) + ", " + num(v) + ")"); };
    t.TexParameterfv = [](GLenum, GLenum p, const GLfloat* v) { log("glTexParameterfv(" + std::to_string(p) + ", " + num(v[0]) + ")"); };
    t.TexEnvi = [](GLenum, GLenum p, GLint v) { log("glTexEnvi(" + std::to_string(p) + ", " + std::to_string(v) + ")"); };
    t.TexEnvf = [](GLenum, GLenum p, GLfloat v) { log("glTexEnvf(" + std::to_string(p) + ", " + num(v) + ")"); };
    t.TexEnvfv = [](GLenum, GLenum p, const GLfloat* v) { log("glTexEnvfv(" + std::to_string(p) + ", " + num(v[0]) + ")"); };
    t.TexGeni = [](GLenum c, GLenum p, GLint v) {
        log("glTexGeni(" + std::to_string(c) + ", " + std::to_string(p) + ", " + std::to_string(v) + ")");
    };
    t.TexGenfv = [](GLenum c, GLenum p, const GLfloat* v) {
        log("glTexGenfv(" + std::to_string(c) + ", " + std::to_string(p) + ", " + num(v[0]) + ")");
    };
    t.TexCoord2f = [](GLfloat s, GLfloat tc) { log("glTexCoord2f(" + num(s) + " " + num(tc) + ")"); };
    t.TexCoord4f = [](GLfloat s, GLfloat tc, GLfloat r, GLfloat q) {
        log("glTexCoord4f(" + num(s) + " " + num(tc) + " " + num(r) + " " + num(q) + ")");
    };
    t.GenTextures = [](GLsizei n, GLuint* names) {
        for (GLsizei k = 0; k < n; ++k) names[k] = GLuint(k + 1);
        log("glGenTextures(" + std::to_string(n) + ")");
    };
    t.BindTexture = [](GLenum, GLuint name) { log("glBindTexture(" + std::to_string(name) + ")"); };
    t.DeleteTextures = [](GLsizei n, const GLuint*) { log("glDeleteTextures(" + std::to_string(n) + ")"); };
    return t;
}

const std::vector<std::string> kPrologue = {
    "glViewport(0, 0, 64, 64)",
    "glClearColor(0, 0, 0, 0)",
    "glClearDepth(1)",
    "glClearStencil(0)",
    "glClear(GL_COLOR_BUFFER_BIT|GL_DEPTH_BUFFER_BIT|GL_STENCIL_BUFFER_BIT)",
    "glEnable(GL_STENCIL_TEST)",
    "glStencilFunc(GL_ALWAYS, 1, 255)",
    "glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE)",
};

// The calls between the frame prologue and glFinish, for a scene given as text.
std::vector<std::string> body(const std::string& scene_text) {
    auto cases = ffc::load_scene_text(scene_text, "r.json");
    if (!cases) FAIL(cases.error().message);
    REQUIRE(cases->size() == 1);
    g_log.clear();
    auto status = ffc::replay_case(*(*cases)[0].scene, recorder());
    if (!status) FAIL(status.error().message);
    REQUIRE(g_log.size() >= kPrologue.size() + 1);
    CHECK(std::vector<std::string>(g_log.begin(), g_log.begin() + static_cast<std::ptrdiff_t>(kPrologue.size())) == kPrologue);
    CHECK(g_log.back() == "glFinish()");
    return std::vector<std::string>(g_log.begin() + static_cast<std::ptrdiff_t>(kPrologue.size()), g_log.end() - 1);
}

using Calls = std::vector<std::string>;

} // namespace

TEST_CASE("Every table entry of the recorder is set, as replay requires", "[replay]") {
    ffc::GlTable t = recorder();
    for (int i = 0; i < ffc::kGlTableSize; ++i) {
        CAPTURE(ffc::kGlTableNames[i]);
        CHECK(ffc::gl_table_slots(t)[i] != nullptr);
    }
}

TEST_CASE("A default scene issues the frame and no state or lighting calls at all", "[replay]") {
    CHECK(body(R"({"name": "d"})") == Calls{});
}

TEST_CASE("The viewport and clear colour come from the scene", "[replay]") {
    auto cases = ffc::load_scene_text(R"({"size": [8, 4], "clear_color": [0.5, 0, 0, 1]})", "r.json");
    REQUIRE(cases.ok());
    g_log.clear();
    REQUIRE(ffc::replay_case(*(*cases)[0].scene, recorder()).ok());
    REQUIRE(g_log.size() >= 2);
    CHECK(g_log[0] == "glViewport(0, 0, 8, 4)");
    CHECK(g_log[1] == "glClearColor(0.5, 0, 0, 1)");
}

TEST_CASE("A light in camera space is set with the camera matrix current", "[replay]") {
    CHECK(body(R"({"lighting": true, "modelview": [{"translate": [0, 0, -5]}],
                   "lights": [{"position": [1, 2, 3, 1], "space": "camera", "diffuse": [0.5, 0.5, 0.5, 1]}]})") ==
          Calls{
              "glTranslatef(0, 0, -5)",
              "glEnable(GL_LIGHT0)",
              "glLightfv(GL_LIGHT0, GL_DIFFUSE, 0.5 0.5 0.5 1)",
              "glLightfv(GL_LIGHT0, GL_POSITION, 1 2 3 1)",
              "glEnable(GL_LIGHTING)",
          });
}

TEST_CASE("A light in eye space under a camera is set with the identity current", "[replay]") {
    CHECK(body(R"({"modelview": [{"translate": [0, 0, -5]}],
                   "lights": [{"index": 2, "position": [0, 0, 1, 0], "spot_direction": [0, 0, -1], "spot_cutoff": 30}]})") ==
          Calls{
              "glTranslatef(0, 0, -5)",
              "glEnable(GL_LIGHT2)",
              "glLightf(GL_LIGHT2, GL_SPOT_CUTOFF, 30)",
              // position and direction equal GL's defaults in eye space: nothing to set
          });
    CHECK(body(R"({"modelview": [{"translate": [0, 0, -5]}], "lights": [{"position": [0, 1, 0, 0]}]})") ==
          Calls{
              "glTranslatef(0, 0, -5)",
              "glEnable(GL_LIGHT0)",
              "glPushMatrix()",
              "glLoadIdentity()",
              "glLightfv(GL_LIGHT0, GL_POSITION, 0 1 0 0)",
              "glPopMatrix()",
          });
    CHECK(body(R"({"lights": [{"position": [0, 1, 0, 0]}]})") ==
          Calls{"glEnable(GL_LIGHT0)", "glLightfv(GL_LIGHT0, GL_POSITION, 0 1 0 0)"});
}

TEST_CASE("A light with its own space applies those ops after glLoadIdentity", "[replay]") {
    CHECK(body(R"({"lights": [{"index": 1, "position": [0, 0, 1, 0], "spot_direction": [0, 0, -1],
                   "space": [{"rotate": [90, 0, 1, 0]}], "spot_exponent": 2, "constant_attenuation": 0.5,
                   "linear_attenuation": 0.25, "quadratic_attenuation": 0.125, "ambient": [0.1, 0.1, 0.1, 1],
                   "specular": [1, 1, 1, 1]}]})") ==
          Calls{
              "glEnable(GL_LIGHT1)",
              "glLightfv(GL_LIGHT1, GL_AMBIENT, 0.100000001 0.100000001 0.100000001 1)",
              "glLightfv(GL_LIGHT1, GL_SPECULAR, 1 1 1 1)",
              "glLightf(GL_LIGHT1, GL_SPOT_EXPONENT, 2)",
              "glLightf(GL_LIGHT1, GL_CONSTANT_ATTENUATION, 0.5)",
              "glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.25)",
              "glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.125)",
              "glPushMatrix()",
              "glLoadIdentity()",
              "glRotatef(90, 0, 1, 0)",
              "glLightfv(GL_LIGHT1, GL_POSITION, 0 0 1 0)",
              "glLightfv(GL_LIGHT1, GL_SPOT_DIRECTION, 0 0 -1)",
              "glPopMatrix()",
          });
}

TEST_CASE("Light model, materials in front_and_back, front, back order, then colour material", "[replay]") {
    CHECK(body(R"({"light_model": {"ambient": [0, 0, 0, 1], "local_viewer": true, "two_side": true,
                                   "color_control": "separate_specular_color"},
                   "material": {"back": {"diffuse": [0, 0, 1, 1]}, "front": {"shininess": 16},
                                "front_and_back": {"specular": [1, 1, 1, 1], "emission": [0, 0, 0, 1], "ambient": [0, 0, 0, 1]}},
                   "color_material": {"face": "front", "mode": "ambient_and_diffuse"},
                   "normalize": true, "rescale_normal": true, "shade_model": "flat", "lighting": true,
                   "depth_test": true, "depth_func": "lequal", "cull_face": "front", "front_face": "cw"})") ==
          Calls{
              "glLightModelfv(GL_LIGHT_MODEL_AMBIENT, 0 0 0 1)",
              "glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, 1)",
              "glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, 1)",
              "glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR)",
              "glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, 0 0 0 1)",
              "glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, 1 1 1 1)",
              "glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, 0 0 0 1)",
              "glMaterialf(GL_FRONT, GL_SHININESS, 16)",
              "glMaterialfv(GL_BACK, GL_DIFFUSE, 0 0 1 1)",
              "glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE)",
              "glEnable(GL_COLOR_MATERIAL)",
              "glEnable(GL_NORMALIZE)",
              "glEnable(GL_RESCALE_NORMAL)",
              "glShadeModel(GL_FLAT)",
              "glEnable(GL_LIGHTING)",
              "glEnable(GL_DEPTH_TEST)",
              "glDepthFunc(GL_LEQUAL)",
              "glEnable(GL_CULL_FACE)",
              "glCullFace(GL_FRONT)",
              "glFrontFace(GL_CW)",
          });
    // The default colour material needs no glColorMaterial; "back" culling is GL's default mode.
    CHECK(body(R"({"color_material": {}, "cull_face": "back"})") ==
          Calls{"glEnable(GL_COLOR_MATERIAL)", "glEnable(GL_CULL_FACE)"});
}

TEST_CASE("Projection ops go to GL_PROJECTION, and GLU matrices are multiplied in", "[replay]") {
    CHECK(body(R"({"projection": [{"frustum": [-1, 1, -1, 1, 1, 10]}, {"ortho": [-2, 2, -2, 2, -1, 1]}],
                   "modelview": [{"perspective": [90, 1, 1, 3]}, {"lookat": {"eye": [0, 0, 2], "center": [0, 0, 0], "up": [0, 1, 0]}},
                                 {"scale": [1, 2, 3]}, {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 4,5,6,1]}]})") ==
          Calls{
              "glMatrixMode(GL_PROJECTION)",
              "glFrustum(-1, 1, -1, 1, 1, 10)",
              "glOrtho(-2, 2, -2, 2, -1, 1)",
              "glMatrixMode(GL_MODELVIEW)",
              // gluPerspective(90, 1, 1, 3): f = cot(45) = 1, (f+n)/(n-f) = -2, 2fn/(n-f) = -3
              "glMultMatrixf(1 0 0 0 0 1 0 0 0 0 -2 -1 0 0 -3 0)",
              // gluLookAt from (0,0,2) to the origin: a translation by -2 in z
              "glMultMatrixf(1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1)",
              "glScalef(1, 2, 3)",
              "glMultMatrixf(1 0 0 0 0 1 0 0 0 0 1 0 4 5 6 1)",
          });
}

TEST_CASE("Objects are drawn between push and pop with colour, normal and vertex per vertex", "[replay]") {
    CHECK(body(R"({"color": [1, 0, 0, 1], "objects": [
        {"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "transform": [{"translate": [1, 0, 0]}]},
        {"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "color": [0, 1, 0, 1],
         "colors": [[1,1,1,1],[0,0,0,1],[0.5,0.5,0.5,1]], "normals": [[0,0,1],[0,1,0],[1,0,0]]}]})") ==
          Calls{
              "glColor4f(1, 0, 0, 1)",
              "glPushMatrix()",
              "glTranslatef(1, 0, 0)",
              "glBegin(GL_TRIANGLES)",
              "glNormal3f(0, 0, 1)",
              "glVertex3f(0, 0, 0)",
              "glNormal3f(0, 0, 1)",
              "glVertex3f(1, 0, 0)",
              "glNormal3f(0, 0, 1)",
              "glVertex3f(0, 1, 0)",
              "glEnd()",
              "glPopMatrix()",
              "glPushMatrix()",
              "glColor4f(0, 1, 0, 1)",
              "glBegin(GL_TRIANGLES)",
              "glColor4f(1, 1, 1, 1)",
              "glNormal3f(0, 0, 1)",
              "glVertex3f(0, 0, 0)",
              "glColor4f(0, 0, 0, 1)",
              "glNormal3f(0, 1, 0)",
              "glVertex3f(1, 0, 0)",
              "glColor4f(0.5, 0.5, 0.5, 1)",
              "glNormal3f(1, 0, 0)",
              "glVertex3f(0, 1, 0)",
              "glEnd()",
              "glPopMatrix()",
          });
}

TEST_CASE("line_width point_size and line_stipple are set before the geometry and only when stated", "[replay]") {
    CHECK(body(R"({"line_width": 2.5, "point_size": 3, "line_stipple": {"factor": 2, "pattern": 255}})") ==
          Calls{"glLineWidth(2.5)", "glPointSize(3)", "glLineStipple(2, 255)", "glEnable(GL_LINE_STIPPLE)"});
    CHECK(body(R"({"line_stipple": {}})") == Calls{"glLineStipple(1, 65535)", "glEnable(GL_LINE_STIPPLE)"});
    CHECK(body(R"({"line_width": 1, "point_size": 1})").empty());
}

TEST_CASE("An object's primitive emits its triangles as points or lines as scenes/README.md says", "[replay]") {
    const std::string tri = R"("type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "normals": [[0,0,1],[0,0,1],[0,0,1]])";
    auto vertices = [](const Calls& calls) {
        Calls v;
        for (const auto& c : calls)
            if (c.rfind("glVertex3f", 0) == 0 || c.rfind("glBegin", 0) == 0 || c == "glEnd()") v.push_back(c);
        return v;
    };
    const std::string a = "glVertex3f(0, 0, 0)", b = "glVertex3f(1, 0, 0)", c = "glVertex3f(0, 1, 0)";
    CHECK(vertices(body(R"({"objects": [{)" + tri + R"(, "primitive": "points"}]})")) ==
          Calls{"glBegin(GL_POINTS)", a, b, c, "glEnd()"});
    CHECK(vertices(body(R"({"objects": [{)" + tri + R"(, "primitive": "lines"}]})")) ==
          Calls{"glBegin(GL_LINES)", a, b, b, c, c, a, "glEnd()"});
    CHECK(vertices(body(R"({"objects": [{)" + tri + R"(, "primitive": "line_strip"}]})")) ==
          Calls{"glBegin(GL_LINE_STRIP)", a, b, c, "glEnd()"});
    CHECK(vertices(body(R"({"objects": [{)" + tri + R"(, "primitive": "line_loop"}]})")) ==
          Calls{"glBegin(GL_LINE_LOOP)", a, b, c, "glEnd()"});
}

TEST_CASE("A generated object emits three vertices per triangle", "[replay]") {
    auto calls = body(R"({"objects": [{"type": "sphere", "slices": 4, "stacks": 3}]})");
    size_t vertices = 0, normals = 0;
    for (const auto& c : calls) {
        vertices += c.rfind("glVertex3f(", 0) == 0;
        normals += c.rfind("glNormal3f(", 0) == 0;
    }
    CHECK(vertices == 3 * 2 * 4 * 2);
    CHECK(normals == vertices);
}

TEST_CASE("shade_model phong is refused before any GL call", "[replay]") {
    auto cases = ffc::load_scene_text(R"({"shade_model": "phong"})", "r.json");
    REQUIRE(cases.ok());
    g_log.clear();
    auto status = ffc::replay_case(*(*cases)[0].scene, recorder());
    REQUIRE_FALSE(status.ok());
    CHECK(status.error().message == "shade_model \"phong\" needs per-pixel lighting, which this backend does not provide");
    CHECK(g_log.empty());
}

namespace {

// Extensions that log their calls into the same log as the GL calls, with the lighting they are told.
std::string describe(const ffc::PerPixelLighting& l) {
    return std::string(l.specular_model == ffc::SpecularModel::phong ? "phong" : "blinn") +
           (l.per_vertex ? ", per vertex" : ", per pixel") + (l.lighting ? ", lit" : ", unlit") +
           ", lights " + std::to_string(l.light_mask) + (l.local_viewer ? ", local viewer" : "") +
           (l.normalize ? ", normalize" : "");
}

ffc::GlExtensions logging_extensions() {
    ffc::GlExtensions e;
    e.begin_per_pixel_lighting = [](void*, const ffc::PerPixelLighting& l) {
        log("begin_per_pixel_lighting(" + describe(l) + ")");
        return true;
    };
    e.end_per_pixel_lighting = [](void*) { log("end_per_pixel_lighting()"); };
    e.begin_specular_model = [](void*, const ffc::PerPixelLighting& l) {
        log("begin_specular_model(" + describe(l) + ")");
        return true;
    };
    e.end_specular_model = [](void*) { log("end_specular_model()"); };
    return e;
}

// Every call of a one-case scene replayed with `extensions`, frame included.
std::vector<std::string> replay_log(const std::string& scene_text, const ffc::GlExtensions& extensions) {
    auto cases = ffc::load_scene_text(scene_text, "r.json");
    if (!cases) FAIL(cases.error().message);
    REQUIRE(cases->size() == 1);
    g_log.clear();
    auto status = ffc::replay_case(*(*cases)[0].scene, recorder(), &extensions);
    if (!status) FAIL(status.error().message);
    return g_log;
}

} // namespace

TEST_CASE("specular_model phong is refused before any GL call without the extension", "[replay]") {
    for (const char* text : {R"({"specular_model": "phong"})", R"({"specular_model": "phong", "lighting": true})"}) {
        auto cases = ffc::load_scene_text(text, "r.json");
        REQUIRE(cases.ok());
        g_log.clear();
        auto status = ffc::replay_case(*(*cases)[0].scene, recorder());
        REQUIRE_FALSE(status.ok());
        CHECK(status.error().message ==
              "specular_model \"phong\" needs the Phong reflection model, which this backend does not provide");
        CHECK(g_log.empty());
        // A backend with per-pixel lighting only is refused as well.
        ffc::GlExtensions per_pixel_only = logging_extensions();
        per_pixel_only.begin_specular_model = nullptr;
        per_pixel_only.end_specular_model = nullptr;
        status = ffc::replay_case(*(*cases)[0].scene, recorder(), &per_pixel_only);
        REQUIRE_FALSE(status.ok());
        CHECK(g_log.empty());
    }
}

TEST_CASE("specular_model phong asks the backend for the model around the geometry, per vertex or per pixel",
          "[replay]") {
    const std::string scene = R"({"lighting": true, "lights": [{"position": [1, 1, 1, 0]}],
        "light_model": {"local_viewer": true}, "normalize": true, "specular_model": "phong",
        "objects": [{"type": "triangles", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]})";
    const ffc::GlExtensions extensions = logging_extensions();
    // Gouraud: the model per vertex, switched on after all state and the colour, off after glFinish.
    const auto smooth = replay_log(scene, extensions);
    const auto begin = std::find(smooth.begin(), smooth.end(),
                                 "begin_specular_model(phong, per vertex, lit, lights 1, local viewer, normalize)");
    REQUIRE(begin != smooth.end());
    CHECK(*(begin - 1) == "glEnable(GL_LIGHTING)"); // the last state call (the colour is GL's)
    CHECK(*(begin + 1) == "glPushMatrix()");        // the first object
    REQUIRE(smooth.size() >= 2);
    CHECK(smooth[smooth.size() - 2] == "glFinish()");
    CHECK(smooth.back() == "end_specular_model()");
    CHECK(std::count_if(smooth.begin(), smooth.end(), [](const std::string& c) { return c.find("_lighting(") != c.npos; }) ==
          0);

    // Per pixel: the model first, then per-pixel lighting with the same model; ended in reverse order.
    std::string phong_scene = scene;
    phong_scene.insert(1, R"("shade_model": "phong", )");
    const auto phong = replay_log(phong_scene, extensions);
    const std::vector<std::string> tail(phong.end() - 3, phong.end());
    CHECK(tail == std::vector<std::string>{"glFinish()", "end_per_pixel_lighting()", "end_specular_model()"});
    const auto b = std::find(phong.begin(), phong.end(),
                             "begin_specular_model(phong, per pixel, lit, lights 1, local viewer, normalize)");
    REQUIRE(b != phong.end());
    CHECK(*(b + 1) == "begin_per_pixel_lighting(phong, per pixel, lit, lights 1, local viewer, normalize)");
    CHECK(*(b + 2) == "glPushMatrix()");
}

TEST_CASE("specular_model blinn issues exactly the calls of a scene without the key", "[replay]") {
    const std::string plain = R"({"lighting": true, "lights": [{"position": [1, 1, 1, 0]}],
        "objects": [{"type": "triangles", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]})";
    std::string blinn = plain;
    blinn.insert(1, R"("specular_model": "blinn", )");
    const ffc::GlExtensions extensions = logging_extensions();
    CHECK(body(blinn) == body(plain));
    const auto with_extensions = replay_log(blinn, extensions);
    CHECK(with_extensions == replay_log(plain, extensions));
    CHECK(std::none_of(with_extensions.begin(), with_extensions.end(),
                       [](const std::string& c) { return c.find("begin_") == 0 || c.find("end_") == 0; }));
    // Per pixel: per-pixel lighting is told blinn, and no specular model is asked for.
    std::string phong_shade = blinn;
    phong_shade.insert(1, R"("shade_model": "phong", )");
    const auto per_pixel = replay_log(phong_shade, extensions);
    CHECK(std::count(per_pixel.begin(), per_pixel.end(), "begin_per_pixel_lighting(blinn, per pixel, lit, lights 1)") ==
          1);
    CHECK(std::none_of(per_pixel.begin(), per_pixel.end(),
                       [](const std::string& c) { return c.find("specular_model") != c.npos; }));
}

TEST_CASE("A GL error after the frame is returned by name", "[replay]") {
    g_error = GL_INVALID_VALUE;
    auto status = ffc::replay_case(ffc::scene::Scene{}, recorder());
    REQUIRE_FALSE(status.ok());
    CHECK(status.error().message == "GL reported GL_INVALID_VALUE while replaying the case; expected no GL error");
    g_error = GL_NO_ERROR;
}

TEST_CASE("A canonical text that is not a valid scene is an error where a worker parses it, not a crash",
          "[replay]") {
    auto scene = ffc::scene::parse_canonical("{\"lights\": 3}");
    REQUIRE_FALSE(scene.ok());
    CHECK(scene.error().message == "<case>:1:12: error: lights: expected an array of light objects, got the number 3");
}

TEST_CASE("A bezier_patch is drawn by glMap2f glMapGrid2f and glEvalMesh2 with its enables undone after it", "[replay]") {
    const Calls calls = body(R"({"objects": [{"type": "bezier_patch", "control_points": [[[0,0,0,1],[1,0,0,2]]],
        "color_points": [[[1,0,0,1]],[[0,1,0,1]]], "auto_normal": true, "grid": [3, 2], "grid_range": [0, 1, 1, 0.5],
        "mesh": "point"}]})");
    CHECK(calls == Calls{"glPushMatrix()",
                         "glMap2f(GL_MAP2_VERTEX_4, 0, 1, 8, 1, 0, 1, 4, 2, [0 0 0 1 1 0 0 2])",
                         "glEnable(GL_MAP2_VERTEX_4)",
                         "glMap2f(GL_MAP2_COLOR_4, 0, 1, 4, 2, 0, 1, 4, 1, [1 0 0 1 0 1 0 1])",
                         "glEnable(GL_MAP2_COLOR_4)",
                         "glEnable(GL_AUTO_NORMAL)",
                         "glMapGrid2f(3, 0, 1, 2, 1, 0.5)",
                         "glEvalMesh2(GL_POINT, 0, 3, 0, 2)",
                         "glDisable(GL_MAP2_VERTEX_4)",
                         "glDisable(GL_MAP2_COLOR_4)",
                         "glDisable(GL_AUTO_NORMAL)",
                         "glPopMatrix()"});
}

// Issue 17: user clip planes.
TEST_CASE("Clip planes are given under the scene's modelview and enabled after the front face", "[replay][clip]") {
    CHECK(body(R"({"modelview": [{"translate": [0, 0, -5]}], "front_face": "cw",
                   "clip_planes": [{"index": 4, "equation": [1, 0, 0.5, -2]}, {"equation": [0, 1, 0, 0]}]})") ==
          Calls{
              "glTranslatef(0, 0, -5)",
              "glFrontFace(GL_CW)",
              "glClipPlane(GL_CLIP_PLANE4, 1 0 0.5 -2)",
              "glEnable(0x" + std::to_string(GL_CLIP_PLANE0 + 4) + ")",
              "glClipPlane(GL_CLIP_PLANE1, 0 1 0 0)",
              "glEnable(0x" + std::to_string(GL_CLIP_PLANE0 + 1) + ")",
          });
}

TEST_CASE("The scissor box is set and enabled after the clip planes, so the frame's clear is whole", "[replay][scissor]") {
    CHECK(body(R"({"scissor": [3, -2, 10, 20], "clip_planes": [{"equation": [0, 1, 0, 0]}]})") ==
          Calls{
              "glClipPlane(GL_CLIP_PLANE0, 0 1 0 0)",
              "glEnable(0x" + std::to_string(GL_CLIP_PLANE0) + ")",
              "glScissor(3, -2, 10, 20)",
              "glEnable(0x" + std::to_string(GL_SCISSOR_TEST) + ")",
          });
}

TEST_CASE("Fog is set and enabled after the scissor box with every parameter stated", "[replay][fog]") {
    CHECK(body(R"({"scissor": [0, 0, 8, 8], "fog": {"mode": "linear", "start": 2, "end": 6, "color": [0.5, 0.25, 1, 0]}})") ==
          Calls{
              "glScissor(0, 0, 8, 8)",
              "glEnable(0x" + std::to_string(GL_SCISSOR_TEST) + ")",
              "glFogi(0x" + std::to_string(GL_FOG_MODE) + ", " + std::to_string(GL_LINEAR) + ")",
              "glFogf(0x" + std::to_string(GL_FOG_DENSITY) + ", 1)",
              "glFogf(0x" + std::to_string(GL_FOG_START) + ", 2)",
              "glFogf(0x" + std::to_string(GL_FOG_END) + ", 6)",
              "glFogfv(0x" + std::to_string(GL_FOG_COLOR) + ", 0.5 0.25 1 0)",
              "glEnable(0x" + std::to_string(GL_FOG) + ")",
          });
}

TEST_CASE("The alpha test and the polygon stipple are set and enabled after the scissor box", "[replay][alpha]") {
    CHECK(body(R"({"scissor": [0, 0, 8, 8], "alpha_test": {"func": "greater", "ref": 0.25}, "polygon_stipple": "diagonal"})") ==
          Calls{
              "glScissor(0, 0, 8, 8)",
              "glEnable(0x" + std::to_string(GL_SCISSOR_TEST) + ")",
              "glAlphaFunc(0x" + std::to_string(GL_GREATER) + ", 0.25)",
              "glEnable(0x" + std::to_string(GL_ALPHA_TEST) + ")",
              // diagonal's bottom row is ff000000 (high byte first); its top row fe000001 ends in 1
              "glPolygonStipple(255 0 0 0 .. 1)",
              "glEnable(0x" + std::to_string(GL_POLYGON_STIPPLE) + ")",
          });
}

TEST_CASE("Polygon mode is set per face only where a face is not filled and the offset's enables follow glPolygonOffset", "[replay][polymode]") {
    CHECK(body(R"({"polygon_mode": {"back": "point"}, "polygon_offset": {"units": -2, "line": true, "point": true}})") ==
          Calls{
              "glPolygonMode(0x" + std::to_string(GL_BACK) + ", 0x" + std::to_string(GL_POINT) + ")",
              "glPolygonOffset(0, -2)",
              "glEnable(0x" + std::to_string(GL_POLYGON_OFFSET_LINE) + ")",
              "glEnable(0x" + std::to_string(GL_POLYGON_OFFSET_POINT) + ")",
          });
    CHECK(body(R"({"polygon_mode": {"front": "line", "back": "line"}})") ==
          Calls{"glPolygonMode(0x" + std::to_string(GL_FRONT_AND_BACK) + ", 0x" + std::to_string(GL_LINE) + ")"});
}

TEST_CASE("Blending is set and enabled after the scissor and depth writes stop before the stated object",
          "[replay][blend]") {
    const Calls calls = body(R"({"scissor": [0, 0, 8, 8],
        "blend": {"src": "src_alpha", "dst": "one_minus_src_alpha", "equation_alpha": "max", "color": [0.25, 0.5, 1, 0],
                  "depth_mask_from": 1},
        "objects": [{"type": "triangles", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]},
                    {"type": "triangles", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]})");
    const std::vector<std::string> expected = {
        "glScissor(0, 0, 8, 8)",
        "glEnable(0x" + std::to_string(GL_SCISSOR_TEST) + ")",
        "glBlendFunc(" + std::to_string(GL_SRC_ALPHA) + ", " + std::to_string(GL_ONE_MINUS_SRC_ALPHA) + ")",
        "glBlendEquationSeparate(" + std::to_string(GL_FUNC_ADD) + ", " + std::to_string(GL_MAX) + ")",
        "glBlendColor(0.25 0.5 1 0)",
        "glEnable(0x" + std::to_string(GL_BLEND) + ")",
    };
    REQUIRE(calls.size() > expected.size());
    CHECK(Calls(calls.begin(), calls.begin() + static_cast<std::ptrdiff_t>(expected.size())) == expected);
    // glDepthMask(0) once, after the first object's glEnd and before the second object's glBegin.
    const auto mask = std::find(calls.begin(), calls.end(), "glDepthMask(0)");
    REQUIRE(mask != calls.end());
    CHECK(std::count(calls.begin(), calls.end(), "glDepthMask(0)") == 1);
    CHECK(std::count(calls.begin(), mask, std::string("glEnd()")) == 1);
    CHECK(std::count(mask, calls.end(), std::string("glEnd()")) == 1);
}

TEST_CASE("Separate blend factors are replayed with glBlendFuncSeparate", "[replay][blend]") {
    const Calls calls = body(R"({"blend": {"src": "one", "dst": "zero", "dst_alpha": "one"}})");
    CHECK(std::count(calls.begin(), calls.end(),
                     "glBlendFuncSeparate(" + std::to_string(GL_ONE) + ", " + std::to_string(GL_ZERO) + ", " +
                         std::to_string(GL_ONE) + ", " + std::to_string(GL_ONE) + ")") == 1);
}
