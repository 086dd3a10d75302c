// The shim's GL/OSMesa API against Mesa 22.3 (the system libOSMesa, llvmpipe): every error rule
// and its "no effect", state queries and Mesa's float matrix arithmetic, colour-material tracking,
// the attribute stack, display lists, and the drop-in libOSMesa.so.8 driven by a C program.
#include "ffshim/api.h"
#include "ffshim/cpu_caps.h"
#include "shim_mesa_target.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

#define API_FUNCS(X)                                                                                    \
    X(Enable) X(Disable) X(IsEnabled) X(ShadeModel) X(FrontFace) X(CullFace) X(DepthFunc) X(Viewport)    \
    X(ClearColor) X(Clear) X(MatrixMode) X(LoadIdentity) X(LoadMatrixf) X(MultMatrixf) X(MultMatrixd)    \
    X(PushMatrix) X(PopMatrix) X(Translatef) X(Translated) X(Rotatef) X(Rotated) X(Scalef) X(Frustum)    \
    X(Ortho) X(Lightf) X(Lightfv) X(GetLightfv) X(LightModelf) X(LightModelfv) X(LightModeli)           \
    X(Materialf) X(Materialfv) X(GetMaterialfv) X(ColorMaterial) X(Begin) X(End) X(Color4f) X(Color3ub) \
    X(Normal3f) X(Vertex3f) X(Finish) X(ReadPixels) X(GetError) X(GetString) X(GetIntegerv) X(GetFloatv) \
    X(PushAttrib) X(PopAttrib) X(GenLists) X(NewList) X(EndList) X(CallList) X(DeleteLists) X(IsList)   \
    X(DepthRange) X(StencilFunc) X(StencilOp) X(EnableClientState) X(VertexPointer) X(ColorPointer)      \
    X(DrawArrays) X(DrawElements) X(ClearStencil) X(ColorMask) X(StencilMask) X(ClearDepth) X(DepthMask)

struct Api {
#define X(n) decltype(&gl##n) n = nullptr;
    API_FUNCS(X)
#undef X
};

// A context of either implementation with the wider table the scenarios need: queries, the attribute stack,
// display lists and vertex arrays are beyond ffc::GlTable, which holds only what replay issues. Every entry,
// and the OSMesa calls, come from the one shim-or-Mesa lookup of shim_mesa_target.h.
struct Ctx {
    bool shim;
    Api gl;
    OSMesaContext ctx = nullptr;
    std::vector<std::uint8_t> buf;
    explicit Ctx(bool is_shim, int w = 32, int h = 32) : shim(is_shim), buf(std::size_t(w) * h * 4) {
#define X(n)                                                                                                 \
    gl.n = gl_entry_point<decltype(gl.n)>(shim, "gl" #n);                                                    \
    if (!gl.n) FAIL((shim ? "the shim" : "Mesa") << " provides no gl" #n);
        API_FUNCS(X)
#undef X
        ctx = osmesa<decltype(&OSMesaCreateContextExt)>("OSMesaCreateContextExt")(OSMESA_RGBA, 24, 8, 0, nullptr);
        REQUIRE(ctx);
        make_current(buf.data(), GL_UNSIGNED_BYTE, w, h);
        require_implementation(shim, gl.GetString);
    }
    // An OSMesa call of this context's implementation.
    template <class Fn> Fn osmesa(const char* name) const {
        const Fn fn = gl_entry_point<Fn>(shim, name);
        if (!fn) FAIL((shim ? "the shim" : "Mesa") << " provides no " << name);
        return fn;
    }
    bool make_current(void* buffer, GLenum type, int w, int h) const {
        return osmesa<decltype(&OSMesaMakeCurrent)>("OSMesaMakeCurrent")(ctx, buffer, type, w, h) == GL_TRUE;
    }
    void pixel_store(GLint pname, GLint value) const {
        osmesa<decltype(&OSMesaPixelStore)>("OSMesaPixelStore")(pname, value);
    }
    ~Ctx() { gl_entry_point<decltype(&OSMesaDestroyContext)>(shim, "OSMesaDestroyContext")(ctx); }
};

// What a scenario observes: GL errors and queried values, bit for bit.
struct Log {
    std::vector<std::string> lines;
    const Api* gl;
    void error(const char* what) {
        char b[96];
        std::snprintf(b, sizeof b, "%s: error 0x%04x", what, gl->GetError());
        lines.push_back(b);
    }
    void floats(const char* what, const float* v, int n) {
        std::string s = std::string(what) + ":";
        for (int i = 0; i < n; ++i) {
            char b[32];
            std::snprintf(b, sizeof b, " %a", double(v[i]));
            s += b;
        }
        lines.push_back(s);
    }
    void get_float(const char* what, GLenum pname, int n) {
        float v[16] = {};
        gl->GetFloatv(pname, v);
        floats(what, v, n);
    }
    void get_int(const char* what, GLenum pname) {
        GLint v = -1;
        gl->GetIntegerv(pname, &v);
        lines.push_back(std::string(what) + ": " + std::to_string(v));
    }
    void light(const char* what, GLenum l, GLenum pname, int n) {
        float v[4] = {};
        gl->GetLightfv(l, pname, v);
        floats(what, v, n);
    }
    void material(const char* what, GLenum face, GLenum pname, int n) {
        float v[4] = {};
        gl->GetMaterialfv(face, pname, v);
        floats(what, v, n);
    }
};

using Scenario = std::function<void(const Api&, Log&)>;

// Runs a scenario on Mesa and on the shim and checks that they observe the same things.
void same_as_mesa(const Scenario& s) {
    std::vector<std::string> out[2];
    for (int k = 0; k < 2; ++k) {
        Ctx c(k == 1);
        Log log{{}, &c.gl};
        s(c.gl, log);
        log.error("final");
        out[k] = log.lines;
    }
    REQUIRE(out[0].size() == out[1].size());
    for (std::size_t i = 0; i < out[0].size(); ++i) {
        CAPTURE(i);
        CHECK(out[1][i] == out[0][i]); // shim == mesa
    }
}

} // namespace

TEST_CASE("out-of-range lighting parameters are GL_INVALID_VALUE and have no effect, as in Mesa", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        gl.Materialf(GL_FRONT, GL_SHININESS, 129.0f);
        log.error("shininess 129");
        gl.Materialf(GL_FRONT, GL_SHININESS, -0.5f);
        log.error("shininess -0.5");
        gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, 128.0f);
        log.error("shininess 128");
        log.material("front shininess", GL_FRONT, GL_SHININESS, 1);
        gl.Lightf(GL_LIGHT1, GL_SPOT_EXPONENT, 128.5f);
        log.error("spot exponent 128.5");
        gl.Lightf(GL_LIGHT1, GL_SPOT_EXPONENT, -1.0f);
        log.error("spot exponent -1");
        log.light("spot exponent", GL_LIGHT1, GL_SPOT_EXPONENT, 1);
        gl.Lightf(GL_LIGHT1, GL_SPOT_CUTOFF, 90.5f);
        log.error("cutoff 90.5");
        gl.Lightf(GL_LIGHT1, GL_SPOT_CUTOFF, -1.0f);
        log.error("cutoff -1");
        gl.Lightf(GL_LIGHT1, GL_SPOT_CUTOFF, 45.0f);
        log.error("cutoff 45");
        log.light("cutoff", GL_LIGHT1, GL_SPOT_CUTOFF, 1);
        gl.Lightf(GL_LIGHT1, GL_SPOT_CUTOFF, 180.0f);
        log.error("cutoff 180");
        log.light("cutoff", GL_LIGHT1, GL_SPOT_CUTOFF, 1);
        for (GLenum p : {GL_CONSTANT_ATTENUATION, GL_LINEAR_ATTENUATION, GL_QUADRATIC_ATTENUATION}) {
            gl.Lightf(GL_LIGHT2, p, -1.0f);
            log.error("negative attenuation");
            log.light("attenuation", GL_LIGHT2, p, 1);
        }
    });
}

TEST_CASE("bad enums are GL_INVALID_ENUM as in Mesa", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        const float one[4] = {1, 1, 1, 1};
        gl.Lightfv(GL_LIGHT0 + 8, GL_DIFFUSE, one);
        log.error("light 8");
        gl.Lightf(GL_LIGHT0, GL_SHININESS, 1.0f);
        log.error("light pname");
        gl.Materialfv(GL_LEFT, GL_DIFFUSE, one);
        log.error("material face");
        gl.Materialfv(GL_FRONT, GL_SPOT_CUTOFF, one);
        log.error("material pname");
        float v[4];
        gl.GetMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, v);
        log.error("get material front and back");
        gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_FRONT);
        log.error("color control");
        gl.LightModeli(GL_SPOT_CUTOFF, 1);
        log.error("light model pname");
        gl.ColorMaterial(GL_FRONT, GL_SHININESS);
        log.error("color material mode");
        gl.Enable(GL_LIGHT0 + 8);
        log.error("enable light 8");
        gl.MatrixMode(GL_LIGHTING);
        log.error("matrix mode");
        gl.ShadeModel(GL_LINE);
        log.error("shade model");
        gl.FrontFace(GL_FRONT);
        log.error("front face");
        gl.CullFace(GL_CCW);
        log.error("cull face");
        gl.DepthFunc(GL_KEEP);
        log.error("depth func");
        gl.Begin(GL_POLYGON + 20);
        log.error("begin mode");
        gl.GetString(GL_LIGHT0);
        log.error("get string");
    });
}

TEST_CASE("calls between glBegin and glEnd are GL_INVALID_OPERATION and have no effect", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        gl.End();
        log.error("end without begin");
        gl.Begin(GL_TRIANGLES);
        gl.Enable(GL_LIGHTING);
        gl.MatrixMode(GL_PROJECTION);
        gl.Translatef(1, 2, 3);
        gl.Lightf(GL_LIGHT0, GL_SPOT_CUTOFF, 10.0f);
        gl.Begin(GL_TRIANGLES);
        gl.Materialf(GL_FRONT, GL_SHININESS, 5.0f); // legal inside
        gl.End();
        log.error("inside begin/end");
        GLboolean on = gl.IsEnabled(GL_LIGHTING);
        log.lines.push_back(on ? "lighting on" : "lighting off");
        log.get_int("matrix mode", GL_MATRIX_MODE);
        log.get_float("modelview", GL_MODELVIEW_MATRIX, 16);
        log.light("cutoff", GL_LIGHT0, GL_SPOT_CUTOFF, 1);
        log.material("shininess", GL_FRONT, GL_SHININESS, 1);
    });
}

TEST_CASE("matrix stacks overflow and underflow at Mesa's depths", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        log.get_int("max modelview depth", GL_MAX_MODELVIEW_STACK_DEPTH);
        log.get_int("max projection depth", GL_MAX_PROJECTION_STACK_DEPTH);
        for (GLenum mode : {GL_MODELVIEW, GL_PROJECTION}) {
            gl.MatrixMode(mode);
            gl.PopMatrix();
            log.error("pop at depth 1");
            for (int i = 0; i < 40; ++i) {
                gl.Translatef(float(i), 0, 0);
                gl.PushMatrix();
            }
            log.error("push 40");
            log.get_int("depth", mode == GL_MODELVIEW ? GL_MODELVIEW_STACK_DEPTH : GL_PROJECTION_STACK_DEPTH);
            log.get_float("top", mode == GL_MODELVIEW ? GL_MODELVIEW_MATRIX : GL_PROJECTION_MATRIX, 16);
            for (int i = 0; i < 40; ++i) gl.PopMatrix();
            log.error("pop 40");
        }
        for (int i = 0; i < 20; ++i) gl.PushAttrib(GL_ALL_ATTRIB_BITS);
        log.error("push attrib 20");
        for (int i = 0; i < 20; ++i) gl.PopAttrib();
        log.error("pop attrib 20");
    });
}

TEST_CASE("matrix commands reproduce Mesa's float arithmetic bit for bit", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        gl.MatrixMode(GL_PROJECTION);
        gl.Frustum(-0.7, 1.3, -0.9, 1.1, 1.7, 23.0);
        log.get_float("frustum", GL_PROJECTION_MATRIX, 16);
        gl.Ortho(-3, 2, -1, 4, -5, 7.5);
        log.get_float("frustum*ortho", GL_PROJECTION_MATRIX, 16);
        gl.Frustum(1, 1, 0, 1, 1, 2);
        log.error("frustum l == r");
        gl.Frustum(-1, 1, -1, 1, 0, 2);
        log.error("frustum near 0");
        gl.MatrixMode(GL_MODELVIEW);
        gl.Rotatef(33.3f, 0.3f, -0.8f, 0.5f);
        log.get_float("rotate general", GL_MODELVIEW_MATRIX, 16);
        gl.Rotatef(-71.0f, 0, 0, 1);
        gl.Rotatef(12.5f, 0, -1, 0);
        gl.Rotatef(200.0f, 1, 0, 0);
        log.get_float("rotate axes", GL_MODELVIEW_MATRIX, 16);
        gl.Translatef(1.25f, -3.5f, 0.7f);
        gl.Scalef(0.3f, 1.7f, -2.1f);
        gl.Translated(0.1, 0.2, 0.3);
        gl.Rotated(17.0, 1.0, 1.0, 1.0);
        const double md[16] = {1.1, 0.2, 0.3, 0.1, -0.4, 0.9, 0.05, 0, 0.3, 0.3, 1.2, 0, 0.5, -0.6, 0.7, 1};
        gl.MultMatrixd(md);
        log.get_float("composite", GL_MODELVIEW_MATRIX, 16);
        const float pos[4] = {1.5f, -2.0f, 3.25f, 1.0f}, dir[3] = {0.2f, -0.3f, -1.0f};
        gl.Lightfv(GL_LIGHT3, GL_POSITION, pos);
        gl.Lightfv(GL_LIGHT3, GL_SPOT_DIRECTION, dir);
        log.light("light position (eye)", GL_LIGHT3, GL_POSITION, 4);
        log.light("spot direction (eye)", GL_LIGHT3, GL_SPOT_DIRECTION, 3);
    });
}

TEST_CASE("colour material tracks glColor and masks glMaterial as in Mesa", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        const float green[4] = {0, 1, 0, 1}, grey[4] = {0.5f, 0.5f, 0.5f, 1};
        gl.Color4f(0.25f, 0.5f, 0.75f, 0.6f);
        gl.ColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
        gl.Enable(GL_COLOR_MATERIAL);
        log.material("front ambient after enable", GL_FRONT, GL_AMBIENT, 4);
        log.material("back diffuse untouched", GL_BACK, GL_DIFFUSE, 4);
        gl.Color3ub(10, 200, 30);
        log.material("front diffuse tracks glColor", GL_FRONT, GL_DIFFUSE, 4);
        gl.Materialfv(GL_FRONT, GL_DIFFUSE, green);
        log.error("material while tracked");
        log.material("front diffuse still tracked", GL_FRONT, GL_DIFFUSE, 4);
        gl.Materialfv(GL_FRONT, GL_SPECULAR, grey);
        log.material("front specular set", GL_FRONT, GL_SPECULAR, 4);
        gl.Disable(GL_COLOR_MATERIAL);
        gl.Color4f(1, 0, 0, 1);
        log.material("front diffuse after disable", GL_FRONT, GL_DIFFUSE, 4);
        gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, green);
        log.material("ambient and diffuse", GL_BACK, GL_AMBIENT, 4);
        gl.Lightf(GL_LIGHT0, GL_AMBIENT, 0.5f);
        log.error("glLightf with a vector pname");
        log.light("light0 ambient", GL_LIGHT0, GL_AMBIENT, 4);
    });
}

TEST_CASE("glPopAttrib restores what glPushAttrib(GL_ALL_ATTRIB_BITS) saved", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        gl.PushAttrib(GL_ALL_ATTRIB_BITS);
        gl.Enable(GL_LIGHTING);
        gl.Enable(GL_LIGHT2);
        gl.Enable(GL_DEPTH_TEST);
        gl.DepthFunc(GL_GEQUAL);
        gl.ShadeModel(GL_FLAT);
        gl.FrontFace(GL_CW);
        gl.Viewport(1, 2, 3, 4);
        gl.Materialf(GL_FRONT, GL_SHININESS, 17.0f);
        gl.Lightf(GL_LIGHT2, GL_LINEAR_ATTENUATION, 2.0f);
        gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, 1);
        gl.Color4f(0.1f, 0.2f, 0.3f, 0.4f);
        gl.MatrixMode(GL_PROJECTION);
        gl.PopAttrib();
        log.error("pop");
        for (GLenum cap : {GL_LIGHTING, GL_LIGHT2, GL_DEPTH_TEST})
            log.lines.push_back(gl.IsEnabled(cap) ? "on" : "off");
        log.get_int("depth func", GL_DEPTH_FUNC);
        log.get_int("shade model", GL_SHADE_MODEL);
        log.get_int("front face", GL_FRONT_FACE);
        log.get_int("matrix mode", GL_MATRIX_MODE);
        log.get_float("viewport", GL_VIEWPORT, 4);
        log.get_float("current color", GL_CURRENT_COLOR, 4);
        log.get_int("two side", GL_LIGHT_MODEL_TWO_SIDE);
        log.material("shininess", GL_FRONT, GL_SHININESS, 1);
        log.light("linear attenuation", GL_LIGHT2, GL_LINEAR_ATTENUATION, 1);
    });
}

TEST_CASE("queries of framebuffer depths and limits answer as Mesa's OSMesa context", "[shim][api]") {
    same_as_mesa([](const Api&, Log& log) {
        log.get_int("depth bits", GL_DEPTH_BITS);
        log.get_int("stencil bits", GL_STENCIL_BITS);
        log.get_int("red bits", GL_RED_BITS);
        log.get_int("max lights", GL_MAX_LIGHTS);
        log.get_float("viewport", GL_VIEWPORT, 4);
        log.get_float("light0 diffuse", GL_LIGHT_MODEL_AMBIENT, 4);
        log.light("light0 specular", GL_LIGHT0, GL_SPECULAR, 4);
        log.light("light1 diffuse", GL_LIGHT1, GL_DIFFUSE, 4);
        log.material("front diffuse", GL_FRONT, GL_DIFFUSE, 4);
    });
}

TEST_CASE("the shim names its profile in GL_RENDERER and GL_VERSION", "[shim][api]") {
    Ctx c(true);
    CHECK(std::string(reinterpret_cast<const char*>(c.gl.GetString(GL_RENDERER))) == "ffshim llvmpipe profile");
    CHECK(std::string(reinterpret_cast<const char*>(c.gl.GetString(GL_VERSION))) == "1.5 ffshim");
    CHECK(ffshim_select_profile(c.ctx, "softpipe") == 1);
    CHECK(std::string(reinterpret_cast<const char*>(c.gl.GetString(GL_RENDERER))) == "ffshim softpipe profile");
    CHECK(ffshim_select_profile(c.ctx, "fast") == 1);
    CHECK(std::string(reinterpret_cast<const char*>(c.gl.GetString(GL_RENDERER))) == "ffshim fast profile");
    CHECK(ffshim_select_profile(c.ctx, "nonsense") == 0);
    CHECK(std::string(reinterpret_cast<const char*>(c.gl.GetString(GL_RENDERER))) == "ffshim fast profile");
    CHECK(ffshim::lookup("glNotAFunction") == nullptr);
    auto gpa = reinterpret_cast<decltype(&OSMesaGetProcAddress)>(ffshim::lookup("OSMesaGetProcAddress"));
    CHECK(reinterpret_cast<void*>(gpa("glBegin")) == ffshim::lookup("glBegin"));
}

namespace {

// One triangle in z = 0 with red, green and blue corners at (xy[0], xy[1]), (xy[2], xy[3]), (xy[4], xy[5]).
void rgb_triangle(const Api& gl, const std::array<float, 6>& xy) {
    gl.Begin(GL_TRIANGLES);
    for (int k = 0; k < 3; ++k) {
        gl.Color4f(k == 0, k == 1, k == 2, 1);
        gl.Vertex3f(xy[2 * k], xy[2 * k + 1], 0);
    }
    gl.End();
}

// Renders a small scene with display lists and vertex arrays; returns the frame.
std::vector<std::uint8_t> render_lists(bool shim) {
    Ctx c(shim, 48, 48);
    const Api& gl = c.gl;
    const GLuint base = gl.GenLists(2);
    gl.NewList(base, GL_COMPILE);
    gl.ShadeModel(GL_FLAT);
    rgb_triangle(gl, {-0.9f, -0.9f, 0.8f, -0.7f, -0.2f, 0.9f});
    gl.EndList();
    gl.NewList(base + 1, GL_COMPILE_AND_EXECUTE);
    gl.ShadeModel(GL_SMOOTH);
    gl.Translatef(0.3f, 0.1f, 0);
    gl.EndList();
    static const float pos[] = {-0.5f, -0.5f, 0, 0.9f, 0.2f, 0, 0.1f, 0.95f, 0, 0.6f, 0.8f, 0};
    static const GLubyte col[] = {255, 255, 0, 255, 0, 255, 255, 255, 255, 0, 255, 255, 10, 20, 30, 255};
    static const GLushort idx[] = {0, 1, 2, 2, 1, 3};
    gl.EnableClientState(GL_VERTEX_ARRAY);
    gl.EnableClientState(GL_COLOR_ARRAY);
    gl.VertexPointer(3, GL_FLOAT, 0, pos);
    gl.ColorPointer(4, GL_UNSIGNED_BYTE, 0, col);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.CallList(base);      // flat triangle, shifted by the translate executed at compile time
    gl.DrawElements(GL_TRIANGLES, 6, GL_UNSIGNED_SHORT, idx); // smooth (list base set FLAT)
    gl.ShadeModel(GL_SMOOTH);
    gl.DrawArrays(GL_TRIANGLE_FAN, 0, 4);
    gl.Finish();
    return c.buf;
}

const char* kCProgram = R"(
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <stdio.h>
#include <string.h>
int main(int argc, char** argv) {
    static unsigned char buf[40 * 30 * 4];
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, 40, 30)) return 2;
    GLint w = 0; OSMesaGetIntegerv(OSMESA_WIDTH, &w);
    if (w != 40 || OSMesaGetCurrentContext() != ctx) return 3;
    if (!strstr((const char*)glGetString(GL_RENDERER), "ffshim")) return 4;
    glClearColor(0.1f, 0.2f, 0.3f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glBegin(GL_TRIANGLES);
    glColor3f(1, 0, 0); glVertex3f(-0.9f, -0.8f, 0.2f);
    glColor3f(0, 1, 0); glVertex3f(0.9f, -0.6f, -0.3f);
    glColor3f(0, 0, 1); glVertex3f(0.1f, 0.9f, 0.5f);
    glEnd();
    glFinish();
    FILE* f = fopen(argv[1], "wb");
    fwrite(buf, 1, sizeof buf, f);
    fclose(f);
    OSMesaDestroyContext(ctx);
    return 0;
}
)";

} // namespace

TEST_CASE("display lists and vertex arrays render as on Mesa", "[shim][api]") {
    const auto mesa = render_lists(false);
    const auto shim = render_lists(true);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < mesa.size(); i += 4) differing += std::memcmp(&mesa[i], &shim[i], 4) != 0;
    CHECK(differing == 0); // tolerance: none
}

TEST_CASE("display-list names are given, reused and deleted as Mesa gives, reuses and deletes them", "[shim][api]") {
    same_as_mesa([](const Api& gl, Log& log) {
        auto is_list = [&](const char* what, GLuint name) {
            log.lines.push_back(std::string(what) + ": " + std::to_string(gl.IsList(name)));
        };
        auto gen = [&](const char* what, GLsizei range) {
            log.lines.push_back(std::string(what) + " -> " + std::to_string(gl.GenLists(range)));
            log.error(what);
        };
        gen("glGenLists(3)", 3);
        gl.DeleteLists(1, 3);
        gen("glGenLists(1) after deleting 1..3", 1); // the name after the highest used, not the freed 1
        is_list("glIsList(1)", 1);
        gl.NewList(10, GL_COMPILE);
        gl.EndList();
        gen("glGenLists(2) after compiling list 10", 2);
        gl.DeleteLists(0xFFFFFFF0u, 0x20); // wraps past the last name: deletes nothing
        log.error("wrapping glDeleteLists");
        is_list("glIsList(10) after the wrapping delete", 10);
        gl.NewList(0xFFFFFFF5u, GL_COMPILE);
        gl.EndList();
        gl.DeleteLists(0xFFFFFFF0u, 0x20);
        is_list("glIsList(0xFFFFFFF5) after a wrapping delete", 0xFFFFFFF5u);
        gl.DeleteLists(0xFFFFFFF0u, 0x0F);
        is_list("glIsList(0xFFFFFFF5) after a delete up to 0xFFFFFFFE", 0xFFFFFFF5u);
        gen("glGenLists(5) with 0xFFFFFFF5 the highest name used", 5);
        gen("glGenLists(5) with no room above the highest name", 5); // the lowest free run
        gl.DeleteLists(5, -1);
        log.error("glDeleteLists of range -1");
        gen("glGenLists(-1)", -1);
        gen("glGenLists(0)", 0);
    });
}

TEST_CASE("glDeleteLists of 2^31 - 1 names and glGenLists of 2^31 - 1 names neither hang nor exhaust memory", "[shim][api]") {
    // Mesa visits every name of the range (about 30 s for this one) and allocates a list per generated name; the
    // shim visits only the names in use and sets GL_OUT_OF_MEMORY past 2^24 names (docs/mesa-facts.md "Display
    // list names"). A regression shows as this test's CTest timeout.
    Ctx c(true);
    const Api& gl = c.gl;
    const GLuint base = gl.GenLists(4);
    gl.DeleteLists(base + 1, 0x7fffffff);
    CHECK(gl.GetError() == GL_NO_ERROR);
    CHECK(gl.IsList(base) == GL_TRUE);
    CHECK(gl.IsList(base + 3) == GL_FALSE);
    CHECK(gl.GenLists(0x7fffffff) == 0);
    CHECK(gl.GetError() == GL_OUT_OF_MEMORY);
    CHECK(gl.IsList(base + 4) == GL_FALSE);
}

TEST_CASE("the drop-in libOSMesa.so.8 renders a C program's frame as the in-process shim does", "[shim][api]") {
    const std::string dir = FFSHIM_OSMESA_DIR;
    const std::string stem = "/tmp/ffshim_dropin_test_" + std::to_string(::getpid());
    const std::string src = stem + ".c", exe = stem, out = stem + ".rgba";
    std::ofstream(src) << kCProgram;
    const std::string cc = "cc -o " + exe + " " + src + " " + dir + "/libOSMesa.so.8";
    REQUIRE(std::system(cc.c_str()) == 0);
    // Under the sanitizer build the drop-in carries ASan, which the plain C program does not load first.
    const std::string run = "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0 LD_LIBRARY_PATH=" + dir + " " + exe +
                            " " + out;
    REQUIRE(std::system(run.c_str()) == 0);
    std::vector<std::uint8_t> dropin(40 * 30 * 4);
    std::ifstream(out, std::ios::binary).read(reinterpret_cast<char*>(dropin.data()), std::streamsize(dropin.size()));

    // The same calls in process.
    Ctx c(true, 40, 30);
    const Api& gl = c.gl;
    gl.ClearColor(0.1f, 0.2f, 0.3f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.Begin(GL_TRIANGLES);
    gl.Color4f(1, 0, 0, 1); gl.Vertex3f(-0.9f, -0.8f, 0.2f);
    gl.Color4f(0, 1, 0, 1); gl.Vertex3f(0.9f, -0.6f, -0.3f);
    gl.Color4f(0, 0, 1, 1); gl.Vertex3f(0.1f, 0.9f, 0.5f);
    gl.End();
    gl.Finish();
    CHECK(dropin == c.buf);
    std::size_t covered = 0;
    for (std::size_t i = 0; i < c.buf.size(); i += 4) covered += c.buf[i] != 26;
    CHECK(covered > 100); // the triangle was drawn
    for (const std::string& file : {src, exe, out}) std::remove(file.c_str());
}

TEST_CASE("glReadPixels of rectangles partly outside the framebuffer writes what Mesa writes", "[shim][api]") {
    // Pixels outside the framebuffer are left as they were (0xAB here); rows are padded to
    // GL_PACK_ALIGNMENT 4 (a 5-pixel stencil row takes 8 bytes).
    struct Read {
        GLint x, y;
        GLsizei w, h;
        GLenum format, type;
    };
    const Read reads[] = {{0, 0, 32, 32, GL_RGBA, GL_UNSIGNED_BYTE},  {-3, -2, 9, 7, GL_RGBA, GL_UNSIGNED_BYTE},
                          {28, 27, 9, 8, GL_RGBA, GL_UNSIGNED_BYTE},  {-4, 5, 5, 3, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE},
                          {30, -1, 5, 4, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE}, {3, 4, 6, 5, GL_RGBA, GL_FLOAT},
                          {40, 40, 4, 4, GL_RGBA, GL_UNSIGNED_BYTE}};
    std::vector<std::vector<std::uint8_t>> out[2];
    for (int k = 0; k < 2; ++k) {
        Ctx c(k == 1);
        const Api& gl = c.gl;
        gl.ClearColor(0.25f, 0.5f, 0.75f, 1.0f);
        gl.ClearStencil(0);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        gl.Enable(GL_STENCIL_TEST);
        gl.StencilFunc(GL_ALWAYS, 1, 0xff);
        gl.StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
        rgb_triangle(gl, {-0.9f, -0.8f, 0.9f, -0.6f, 0.1f, 0.9f});
        gl.Finish();
        for (const Read& r : reads) {
            std::vector<std::uint8_t> bytes(4096, 0xAB);
            gl.ReadPixels(r.x, r.y, r.w, r.h, r.format, r.type, bytes.data());
            out[k].push_back(bytes);
        }
        CHECK(gl.GetError() == GL_NO_ERROR);
    }
    for (std::size_t i = 0; i < std::size(reads); ++i) {
        CAPTURE(i);
        CHECK(out[1][i] == out[0][i]); // shim == mesa
    }
}

TEST_CASE("glFinish copies the frame into the user's buffer as Mesa does, for every OSMESA_Y_UP and OSMESA_ROW_LENGTH",
          "[shim][api]") {
    // A 29x17 frame into a buffer of 40-pixel rows (its padding 0x5c, left as it is), rows bottom-up and top-down,
    // RGBA8 and float; and the default layout (one copy of the whole frame).
    constexpr int w = 29, h = 17, row = 40;
    for (const bool float_buffer : {false, true}) {
        for (const int row_length : {0, row}) {
            for (const bool y_up : {true, false}) {
                CAPTURE(float_buffer, row_length, y_up);
                std::vector<std::uint8_t> out[2];
                for (int k = 0; k < 2; ++k) {
                    Ctx c(k == 1, w, h);
                    const Api& gl = c.gl;
                    const std::size_t bytes = std::size_t(row) * h * 4 * (float_buffer ? 4 : 1);
                    out[k].assign(bytes, 0x5c);
                    REQUIRE(c.make_current(out[k].data(), float_buffer ? GL_FLOAT : GL_UNSIGNED_BYTE, w, h));
                    c.pixel_store(OSMESA_ROW_LENGTH, row_length);
                    c.pixel_store(OSMESA_Y_UP, y_up ? 1 : 0);
                    gl.ClearColor(0.25f, 0.5f, 0.75f, 1.0f);
                    gl.Clear(GL_COLOR_BUFFER_BIT);
                    rgb_triangle(gl, {-0.9f, -0.8f, 0.9f, -0.6f, 0.1f, 0.9f});
                    gl.Finish();
                    CHECK(gl.GetError() == GL_NO_ERROR);
                }
                CHECK(out[1] == out[0]); // shim == mesa, the padding and the rows' order included
                CHECK(std::count(out[0].begin(), out[0].end(), 0x5c) < static_cast<long>(out[0].size()) / 2);
            }
        }
    }
}

TEST_CASE("glClear under colour, depth and stencil masks writes what Mesa writes, on fresh and on used buffers", "[shim][api]") {
    // An odd size (37x23: no power of two of pixels) and a clear colour of four different channels; each buffer type
    // fresh from its binding (the shim writes a fresh plane's zeros only when a clear does not cover it all), then
    // cleared whole, then cleared again under masks. Read back: colour, depth and stencil, compared bit for bit.
    constexpr int w = 37, h = 23;
    std::vector<std::vector<std::uint8_t>> out[2];
    for (int k = 0; k < 2; ++k) {
        Ctx c(k == 1, w, h);
        const Api& gl = c.gl;
        std::vector<float> rgba32f(std::size_t(w) * h * 4);
        auto read = [&](bool float_buffer) {
            std::vector<std::uint8_t> colour(std::size_t(w) * h * 16), depth(std::size_t(w) * h * 4), stencil(w * h * 2);
            gl.ReadPixels(0, 0, w, h, GL_RGBA, float_buffer ? GL_FLOAT : GL_UNSIGNED_BYTE, colour.data());
            gl.ReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
            gl.ReadPixels(0, 0, w, h, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, stencil.data());
            out[k].push_back(colour);
            out[k].push_back(depth);
            out[k].push_back(stencil);
        };
        // One glClear of all three buffers under the masks (colour channels as bits r, g, b, a = 1, 2, 4, 8), then the
        // readback.
        auto clear = [&](int channels, GLuint stencil_mask, bool depth_mask, std::array<float, 4> colour, GLint stencil,
                         double depth, bool float_buffer) {
            gl.ColorMask(channels & 1, (channels >> 1) & 1, (channels >> 2) & 1, (channels >> 3) & 1);
            gl.StencilMask(stencil_mask);
            gl.DepthMask(depth_mask ? GL_TRUE : GL_FALSE);
            gl.ClearColor(colour[0], colour[1], colour[2], colour[3]);
            gl.ClearStencil(stencil);
            gl.ClearDepth(depth);
            gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
            read(float_buffer);
        };
        for (const bool float_buffer : {false, true, false}) {
            if (float_buffer) REQUIRE(c.make_current(rgba32f.data(), GL_FLOAT, w, h));
            else REQUIRE(c.make_current(c.buf.data(), GL_UNSIGNED_BYTE, w, h));
            // Fresh: masked clears keep the fresh zeros of the masked channels, depth and stencil bits.
            clear(1 | 4, 0x0f, false, {0.25f, 0.5f, 0.75f, 1.0f}, 0xff, 0.5, float_buffer);
            // Whole clears, then masked ones over them.
            clear(15, 0xff, true, {0.25f, 0.5f, 0.75f, 1.0f}, 0x5a, 0.5, float_buffer);
            clear(2 | 8, 0xf0, true, {0.125f, 0.375f, 0.625f, 0.875f}, 0xa5, 0.25, float_buffer);
            gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
            gl.StencilMask(0xff);
        }
        CHECK(gl.GetError() == GL_NO_ERROR);
    }
    REQUIRE(out[1].size() == out[0].size());
    for (std::size_t i = 0; i < out[0].size(); ++i) {
        CAPTURE(i);
        CHECK(out[1][i] == out[0][i]); // shim == mesa
    }
    // The clears did something: every pixel's stencil is 0x0f after the fresh buffer's masked clear, 0x5a after the
    // whole one (rows padded to GL_PACK_ALIGNMENT 4).
    CHECK(std::count(out[0][2].begin(), out[0][2].end(), 0x0f) == w * h);
    CHECK(std::count(out[0][5].begin(), out[0][5].end(), 0x5a) == w * h);
}

TEST_CASE("binding a buffer of the other colour type starts from fresh buffers, as Mesa's OSMesa does", "[shim][api]") {
    // RGBA8 cleared red (depth 1), then a float buffer bound and cleared, then an RGBA8 buffer (its memory 0x40)
    // bound again and a triangle drawn at depth 0.5 under GL_LESS without a clear: Mesa 22.3 neither keeps the
    // first buffer's colour and depth nor reads the user's memory (the whole buffer ends 0: the triangle fails
    // against a zero depth). A shim that kept a buffer per type would show red and the triangle.
    std::vector<std::uint8_t> out[2];
    for (int k = 0; k < 2; ++k) {
        Ctx c(k == 1, 16, 16);
        const Api& gl = c.gl;
        std::vector<float> rgba32f(16 * 16 * 4);
        gl.ClearColor(1, 0, 0, 1);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        gl.Finish();
        REQUIRE(c.make_current(rgba32f.data(), GL_FLOAT, 16, 16));
        gl.ClearColor(0, 0, 1, 1);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        gl.Finish();
        std::fill(c.buf.begin(), c.buf.end(), std::uint8_t(0x40));
        REQUIRE(c.make_current(c.buf.data(), GL_UNSIGNED_BYTE, 16, 16));
        gl.Enable(GL_DEPTH_TEST);
        gl.DepthFunc(GL_LESS);
        rgb_triangle(gl, {-1, -1, 1, -1, -1, 1});
        gl.Finish();
        CHECK(gl.GetError() == GL_NO_ERROR);
        out[k] = c.buf;
    }
    CHECK(out[0] == std::vector<std::uint8_t>(out[0].size(), 0)); // what Mesa 22.3 measurably does
    CHECK(out[1] == out[0]);                                      // shim == mesa
}

TEST_CASE("GALLIUM_OVERRIDE_CPU_CAPS lowers the CPU's caps as Mesa's check_cpu_caps_override does", "[shim][api][cpu]") {
    ffshim::CpuFeatures all;
    all.sse4_1 = all.avx = all.avx2 = all.fma = all.f16c = all.bmi2 = true;
    all.avx512f = all.avx512vl = all.avx512bw = all.avx512dq = true;
    SECTION("unset, empty or unknown: the CPU's own") {
        for (const char* o : {static_cast<const char*>(nullptr), "", "avx2", "bogus"}) {
            CAPTURE(o ? o : "(unset)");
            const ffshim::CpuCaps c = ffshim::cpu_caps(all, o);
            CHECK(c.mesa == all);
            CHECK(c.llvmpipe_fma());
            CHECK(c.fast_avx512());
        }
    }
    SECTION("sse4.1 and below: no AVX, so no FMA and no AVX-512 (the non-FMA model)") {
        for (const char* o : {"sse4.1", "ssse3", "sse3", "sse2", "sse", "nosse"}) {
            CAPTURE(o);
            const ffshim::CpuCaps c = ffshim::cpu_caps(all, o);
            CHECK_FALSE(c.mesa.avx);
            CHECK_FALSE(c.mesa.fma);
            CHECK_FALSE(c.mesa.avx512f);
            CHECK(c.mesa.sse4_1 == (std::string_view(o) == "sse4.1"));
            CHECK_FALSE(c.llvmpipe_fma());
            CHECK_FALSE(c.fast_avx512());
            CHECK(c.detected == all); // what the CPU executes is not overridden
        }
    }
    SECTION("avx: FMA kept, AVX-512 off (shim:fast's eight-pixel loop)") {
        const ffshim::CpuCaps c = ffshim::cpu_caps(all, "avx");
        CHECK(c.llvmpipe_fma());
        CHECK_FALSE(c.fast_avx512());
        CHECK_FALSE(c.mesa.avx512vl);
    }
    SECTION("an override never adds what the CPU lacks") {
        ffshim::CpuFeatures old = all;
        old.avx2 = old.fma = old.avx512f = old.avx512vl = old.avx512bw = old.avx512dq = false;
        const ffshim::CpuCaps c = ffshim::cpu_caps(old, "avx");
        CHECK(c.mesa == old);
        CHECK_FALSE(c.llvmpipe_fma());
    }
    SECTION("names in util_cpu_caps' spelling") {
        CHECK(ffshim::cpu_feature_names(ffshim::cpu_caps(all, "sse4.1").mesa) == std::vector<std::string>{"sse4.1", "bmi2"});
    }
}
