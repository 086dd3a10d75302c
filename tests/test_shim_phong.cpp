// Shade model "phong" (per-pixel lighting): the shim's fragment lighting against Mesa 22.3 llvmpipe running
// the reference's own GLSL program (reference/src/phong_program.cpp) in the same process. Each scene is
// drawn with the same GL calls on both; Mesa additionally uses the program, the shim
// ffshim_set_per_pixel_lighting(GL_TRUE). Tolerance: 1 LSB in RGBA8 and identical coverage (the scene
// files' phong tolerance); the float framebuffer's largest difference is measured and printed.
#include "ffshim/api.h"
#include "shim_mesa_target.h"

#include "../reference/src/phong_program.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

// Mesa's driver is chosen once per process: fix it before the first context.
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    return true;
}();

#define GL_FUNCS(X)                                                                                         \
    X(Enable) X(Disable) X(ShadeModel) X(FrontFace) X(CullFace) X(DepthFunc) X(Viewport) X(ClearColor)       \
    X(ClearDepth) X(ClearStencil) X(Clear) X(StencilFunc) X(StencilOp) X(MatrixMode) X(LoadIdentity)         \
    X(Frustum) X(Ortho) X(Translatef) X(Rotatef) X(Scalef) X(Begin) X(End) X(Color4f) X(Normal3f) X(Vertex3f) \
    X(Finish) X(ReadPixels) X(GetError) X(Lightfv) X(Lightf) X(LightModeli) X(LightModelfv) X(Materialfv)    \
    X(Materialf) X(ColorMaterial)

struct Gl {
#define X(n) decltype(&gl##n) n = nullptr;
    GL_FUNCS(X)
#undef X
};

// The GL 2.0 calls of the reference program, from the system libOSMesa.
struct Glsl {
    PFNGLCREATESHADERPROC CreateShader = nullptr;
    PFNGLSHADERSOURCEPROC ShaderSource = nullptr;
    PFNGLCOMPILESHADERPROC CompileShader = nullptr;
    PFNGLGETSHADERIVPROC GetShaderiv = nullptr;
    PFNGLCREATEPROGRAMPROC CreateProgram = nullptr;
    PFNGLATTACHSHADERPROC AttachShader = nullptr;
    PFNGLLINKPROGRAMPROC LinkProgram = nullptr;
    PFNGLGETPROGRAMIVPROC GetProgramiv = nullptr;
    PFNGLUSEPROGRAMPROC UseProgram = nullptr;
    PFNGLDELETEPROGRAMPROC DeleteProgram = nullptr;
    PFNGLDELETESHADERPROC DeleteShader = nullptr;
};

struct LightDesc {
    int index = 0;
    float position[4] = {0, 0, 1, 0};
    float ambient[4] = {0, 0, 0, 1};
    float diffuse[4] = {1, 1, 1, 1};
    float specular[4] = {1, 1, 1, 1};
    float spot_direction[3] = {0, 0, -1};
    float spot_cutoff = 180, spot_exponent = 0;
    float attenuation[3] = {1, 0, 0};
};

struct MaterialDesc {
    float ambient[4] = {0.2f, 0.2f, 0.2f, 1};
    float diffuse[4] = {0.8f, 0.8f, 0.8f, 1};
    float specular[4] = {0, 0, 0, 1};
    float emission[4] = {0, 0, 0, 1};
    float shininess = 0;
};

enum class Geometry { sphere, plane, facing_planes };

struct PhongScene {
    const char* name;
    std::vector<LightDesc> lights;
    MaterialDesc front, back;
    bool lighting = true, local_viewer = false, two_side = false, separate = false, color_material = false;
    GLenum cm_face = GL_FRONT_AND_BACK, cm_mode = GL_AMBIENT_AND_DIFFUSE;
    Geometry geometry = Geometry::sphere;
    bool perspective = false;
};

// The reference's specialisation key, as scenes/src/replay.cpp derives it from a scene.
ffc::PerPixelLighting key_of(const PhongScene& s) {
    ffc::PerPixelLighting p;
    p.lighting = s.lighting;
    for (const LightDesc& l : s.lights) {
        const auto i = static_cast<std::size_t>(l.index);
        p.light_mask = static_cast<std::uint8_t>(p.light_mask | (1u << i));
        p.positional[i] = l.position[3] != 0.0f;
        p.spot[i] = l.spot_cutoff != 180.0f;
        p.attenuated[i] = p.positional[i] && (l.attenuation[0] != 1.0f || l.attenuation[1] != 0.0f ||
                                              l.attenuation[2] != 0.0f);
    }
    p.local_viewer = s.local_viewer;
    p.two_side = s.two_side;
    p.separate_specular = s.separate;
    p.color_material = s.color_material;
    p.color_material_face = s.cm_face;
    p.color_material_mode = s.cm_mode;
    return p;
}

// A vertex colour that varies over the surface (colour material scenes), partly outside [0, 1].
void vertex_color(const Gl& gl, float x, float y, float z) {
    gl.Color4f(0.5f + 0.6f * x, 0.5f + 0.5f * y, 0.5f - 0.4f * z, 0.75f + 0.2f * x);
}

void sphere(const Gl& gl, float radius, int stacks, int slices) {
    const float pi = 3.14159265f;
    gl.Begin(GL_TRIANGLES);
    auto vertex = [&](int i, int j) {
        const float theta = pi * float(i) / float(stacks), phi = 2 * pi * float(j) / float(slices);
        const float x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = std::sin(theta) * std::sin(phi);
        vertex_color(gl, x, y, z);
        gl.Normal3f(x, y, z);
        gl.Vertex3f(radius * x, radius * y, radius * z);
    };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1);
            vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1);
        }
    gl.End();
}

// An n x n grid over [x0, x1] x [y0, y1] at depth z with normal (0, 0, nz) tilted by the position, so the
// interpolated normal varies; ccw or cw winding.
void plane(const Gl& gl, float x0, float x1, float y0, float y1, float z, float nz, bool ccw, int n = 8) {
    gl.Begin(GL_TRIANGLES);
    auto vertex = [&](int i, int j) {
        const float x = x0 + (x1 - x0) * float(i) / float(n), y = y0 + (y1 - y0) * float(j) / float(n);
        vertex_color(gl, x, y, z);
        gl.Normal3f(0.3f * x, 0.3f * y, nz);
        gl.Vertex3f(x, y, z);
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (ccw) {
                vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1);
                vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1);
            } else {
                vertex(i, j), vertex(i + 1, j + 1), vertex(i + 1, j);
                vertex(i, j), vertex(i, j + 1), vertex(i + 1, j + 1);
            }
        }
    gl.End();
}

void apply_material(const Gl& gl, GLenum face, const MaterialDesc& m) {
    gl.Materialfv(face, GL_AMBIENT, m.ambient);
    gl.Materialfv(face, GL_DIFFUSE, m.diffuse);
    gl.Materialfv(face, GL_SPECULAR, m.specular);
    gl.Materialfv(face, GL_EMISSION, m.emission);
    gl.Materialf(face, GL_SHININESS, m.shininess);
}

// The whole frame: state, then (between begin and end) the geometry.
template <class Begin, class End>
void draw_scene(const Gl& gl, const PhongScene& s, Begin begin, End end) {
    gl.ClearColor(0, 0, 0, 0);
    gl.ClearDepth(1.0);
    gl.ClearStencil(0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    gl.Enable(GL_STENCIL_TEST);
    gl.StencilFunc(GL_ALWAYS, 1, 0xff);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR); // INCR: double hits would show as 2
    gl.Enable(GL_DEPTH_TEST);
    gl.MatrixMode(GL_PROJECTION);
    gl.LoadIdentity();
    if (s.perspective) gl.Frustum(-0.6, 0.6, -0.6, 0.6, 1.5, 10.0);
    else gl.Ortho(-1.2, 1.2, -1.2, 1.2, -5, 5);
    gl.MatrixMode(GL_MODELVIEW);
    gl.LoadIdentity();
    if (s.perspective) gl.Translatef(0, 0, -3.5f);
    for (const LightDesc& l : s.lights) {
        const GLenum L = GL_LIGHT0 + GLenum(l.index);
        gl.Lightfv(L, GL_POSITION, l.position);
        gl.Lightfv(L, GL_AMBIENT, l.ambient);
        gl.Lightfv(L, GL_DIFFUSE, l.diffuse);
        gl.Lightfv(L, GL_SPECULAR, l.specular);
        gl.Lightfv(L, GL_SPOT_DIRECTION, l.spot_direction);
        gl.Lightf(L, GL_SPOT_CUTOFF, l.spot_cutoff);
        gl.Lightf(L, GL_SPOT_EXPONENT, l.spot_exponent);
        gl.Lightf(L, GL_CONSTANT_ATTENUATION, l.attenuation[0]);
        gl.Lightf(L, GL_LINEAR_ATTENUATION, l.attenuation[1]);
        gl.Lightf(L, GL_QUADRATIC_ATTENUATION, l.attenuation[2]);
        gl.Enable(L);
    }
    const float lm_ambient[4] = {0.15f, 0.1f, 0.2f, 1};
    gl.LightModelfv(GL_LIGHT_MODEL_AMBIENT, lm_ambient);
    if (s.local_viewer) gl.LightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    if (s.two_side) gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    if (s.separate) gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
    apply_material(gl, GL_FRONT, s.front);
    apply_material(gl, GL_BACK, s.back);
    if (s.color_material) {
        gl.ColorMaterial(s.cm_face, s.cm_mode);
        gl.Enable(GL_COLOR_MATERIAL);
    }
    if (s.lighting) gl.Enable(GL_LIGHTING);
    gl.Rotatef(20, 1, 0, 0); // a modelview that is not the identity: a real normal matrix
    gl.Rotatef(-15, 0, 1, 0);
    begin();
    switch (s.geometry) {
    case Geometry::sphere: sphere(gl, 1.0f, 12, 16); break;
    case Geometry::plane: plane(gl, -1.1f, 1.1f, -1.1f, 1.1f, -0.2f, 1.0f, true); break;
    case Geometry::facing_planes:
        // Left: front-facing; right: the same surface wound clockwise, so back-facing, normals away.
        plane(gl, -1.1f, -0.05f, -1.0f, 1.0f, 0.0f, 1.0f, true, 6);
        plane(gl, 0.05f, 1.1f, -1.0f, 1.0f, 0.0f, -1.0f, false, 6);
        break;
    }
    end();
    gl.Finish();
}

FFSHIM_DEFINE_RESOLVE(GL_FUNCS)

struct Target : OsmesaTarget<Gl> {
    Glsl glsl;
    void (*set_per_pixel)(GLboolean) = nullptr;

    Target(bool is_shim, GLenum t, int width, int height) : OsmesaTarget<Gl>(is_shim, t, width, height, "llvmpipe") {
        if (shim) {
            set_per_pixel = reinterpret_cast<void (*)(GLboolean)>(ffshim::lookup("ffshim_set_per_pixel_lighting"));
            return;
        }
#define GLSL(field, name) glsl.field = reinterpret_cast<decltype(glsl.field)>(OSMesaGetProcAddress(name));
        GLSL(CreateShader, "glCreateShader") GLSL(ShaderSource, "glShaderSource")
        GLSL(CompileShader, "glCompileShader") GLSL(GetShaderiv, "glGetShaderiv")
        GLSL(CreateProgram, "glCreateProgram") GLSL(AttachShader, "glAttachShader")
        GLSL(LinkProgram, "glLinkProgram") GLSL(GetProgramiv, "glGetProgramiv")
        GLSL(UseProgram, "glUseProgram") GLSL(DeleteProgram, "glDeleteProgram")
        GLSL(DeleteShader, "glDeleteShader")
#undef GLSL
    }

    GLuint program(const ffc::PerPixelLighting& key) {
        const std::string src[2] = {ffc::phong_vertex_shader(key), ffc::phong_fragment_shader(key)};
        const GLenum kinds[2] = {GL_VERTEX_SHADER, GL_FRAGMENT_SHADER};
        const GLuint p = glsl.CreateProgram();
        for (int k = 0; k < 2; ++k) {
            const GLuint sh = glsl.CreateShader(kinds[k]);
            const char* text = src[k].c_str();
            glsl.ShaderSource(sh, 1, &text, nullptr);
            glsl.CompileShader(sh);
            GLint ok = GL_FALSE;
            glsl.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
            if (!ok) return 0;
            glsl.AttachShader(p, sh);
            glsl.DeleteShader(sh);
        }
        glsl.LinkProgram(p);
        GLint linked = GL_FALSE;
        glsl.GetProgramiv(p, GL_LINK_STATUS, &linked);
        return linked ? p : 0;
    }

    // Renders the scene per pixel; returns false when Mesa cannot build the program.
    bool render(const PhongScene& s) {
        if (shim) {
            draw_scene(gl, s, [&] { set_per_pixel(GL_TRUE); }, [&] { set_per_pixel(GL_FALSE); });
            return true;
        }
        const GLuint p = program(key_of(s));
        if (!p) return false;
        draw_scene(gl, s, [&] { glsl.UseProgram(p); }, [&] { glsl.UseProgram(0); });
        glsl.DeleteProgram(p);
        return true;
    }
    std::vector<std::uint8_t> stencil() const {
        std::vector<std::uint8_t> st(std::size_t(w) * h);
        gl.ReadPixels(0, 0, w, h, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, st.data());
        return st;
    }
};

struct Diff {
    std::size_t pixels = 0, covered = 0, differing = 0, coverage_mismatch = 0, lit = 0;
    int max_lsb = 0;
    double float_max_abs = 0;
    GLenum error[2] = {GL_NO_ERROR, GL_NO_ERROR};
};

// Renders on both and compares: RGBA8 (LSB) or float (absolute difference), and the stencil coverage.
Diff compare(const PhongScene& s, GLenum type, int size = 128) {
    Target mesa(false, type, size, size), shim(true, type, size, size);
    Diff d;
    d.pixels = std::size_t(size) * size;
    std::vector<std::uint8_t> st[2];
    Target* t[2] = {&mesa, &shim};
    for (int k = 0; k < 2; ++k) {
        t[k]->make_current(t[k]->ctx, type == GL_FLOAT ? static_cast<void*>(t[k]->rgba32f.data())
                                                       : static_cast<void*>(t[k]->rgba8.data()),
                           type, size, size);
        REQUIRE(t[k]->render(s));
        st[k] = t[k]->stencil();
        d.error[k] = t[k]->gl.GetError();
    }
    for (std::size_t i = 0; i < d.pixels; ++i) {
        bool same = st[0][i] == st[1][i];
        d.coverage_mismatch += !same;
        d.covered += st[0][i] != 0;
        bool lit = false;
        for (int c = 0; c < 4; ++c) {
            if (type == GL_FLOAT) {
                const double a = mesa.rgba32f[i * 4 + c], b = shim.rgba32f[i * 4 + c];
                if (std::memcmp(&mesa.rgba32f[i * 4 + c], &shim.rgba32f[i * 4 + c], 4) != 0) same = false;
                d.float_max_abs = std::max(d.float_max_abs, std::fabs(a - b));
                lit = lit || (c < 3 && a > 0.02);
            } else {
                const int a = mesa.rgba8[i * 4 + c], b = shim.rgba8[i * 4 + c];
                d.max_lsb = std::max(d.max_lsb, std::abs(a - b));
                if (a != b) same = false;
                lit = lit || (c < 3 && a > 5);
            }
        }
        d.lit += lit;
        d.differing += !same;
    }
    return d;
}

void report(const PhongScene& s, GLenum type, const Diff& d) {
    const double pct = 100.0 * double(d.differing) / double(d.pixels);
    if (type == GL_FLOAT)
        std::printf("[phong] %-28s float: %5.2f%% px differ, max |diff| %.3g, coverage mismatch %zu\n", s.name, pct,
                    d.float_max_abs, d.coverage_mismatch);
    else
        std::printf("[phong] %-28s rgba8: %5.2f%% px differ, max %d LSB, coverage mismatch %zu (%zu px covered, %zu lit)\n",
                    s.name, pct, d.max_lsb, d.coverage_mismatch, d.covered, d.lit);
}

LightDesc directional() {
    LightDesc l;
    l.position[0] = 0.4f, l.position[1] = 0.6f, l.position[2] = 1.0f, l.position[3] = 0.0f;
    l.ambient[0] = 0.1f, l.ambient[1] = 0.1f, l.ambient[2] = 0.05f;
    l.diffuse[0] = 0.9f, l.diffuse[1] = 0.8f, l.diffuse[2] = 0.7f;
    return l;
}
LightDesc point(int index, float x, float y, float z) {
    LightDesc l;
    l.index = index;
    l.position[0] = x, l.position[1] = y, l.position[2] = z, l.position[3] = 1.0f;
    l.diffuse[0] = 0.7f, l.diffuse[1] = 0.9f, l.diffuse[2] = 0.6f;
    l.specular[0] = 0.9f, l.specular[1] = 0.9f, l.specular[2] = 1.0f;
    return l;
}
MaterialDesc shiny() {
    MaterialDesc m;
    m.ambient[0] = 0.3f, m.ambient[1] = 0.2f, m.ambient[2] = 0.2f;
    m.diffuse[0] = 0.7f, m.diffuse[1] = 0.5f, m.diffuse[2] = 0.4f, m.diffuse[3] = 0.8f;
    m.specular[0] = 0.8f, m.specular[1] = 0.8f, m.specular[2] = 0.8f;
    m.emission[0] = 0.05f;
    m.shininess = 24;
    return m;
}

std::vector<PhongScene> scenes() {
    std::vector<PhongScene> v;
    auto add = [&](const char* name) -> PhongScene& {
        PhongScene s;
        s.name = name;
        s.front = shiny();
        s.back.diffuse[0] = 0.2f, s.back.diffuse[1] = 0.4f, s.back.diffuse[2] = 0.9f;
        s.back.specular[0] = s.back.specular[1] = s.back.specular[2] = 0.5f;
        s.back.shininess = 8;
        v.push_back(s);
        return v.back();
    };
    add("one directional light").lights = {directional()};
    {
        PhongScene& s = add("point light, attenuated");
        LightDesc l = point(0, 0.8f, 0.9f, 1.6f);
        l.attenuation[0] = 0.4f, l.attenuation[1] = 0.3f, l.attenuation[2] = 0.2f;
        l.ambient[0] = 0.2f, l.ambient[1] = 0.1f, l.ambient[2] = 0.15f;
        s.lights = {l};
    }
    {
        PhongScene& s = add("spot, edge inside the plane");
        LightDesc l = point(0, 0.2f, 0.1f, 2.0f);
        l.spot_direction[0] = -0.1f, l.spot_direction[1] = 0.05f, l.spot_direction[2] = -1.0f;
        l.spot_cutoff = 22, l.spot_exponent = 6;
        s.lights = {l};
        s.geometry = Geometry::plane;
    }
    {
        PhongScene& s = add("spot, exponent 0, sphere");
        LightDesc l = point(0, -0.3f, 0.6f, 2.5f);
        l.spot_direction[0] = 0.15f, l.spot_direction[1] = -0.3f, l.spot_direction[2] = -1.0f;
        l.spot_cutoff = 12;
        s.lights = {l};
    }
    {
        PhongScene& s = add("local viewer");
        s.lights = {directional(), point(1, -1.0f, 0.5f, 2.0f)};
        s.local_viewer = true;
        s.perspective = true;
    }
    {
        PhongScene& s = add("two-sided, back material");
        s.lights = {directional()};
        s.two_side = true;
        s.geometry = Geometry::facing_planes;
    }
    {
        PhongScene& s = add("separate specular");
        s.lights = {point(0, 0.5f, 0.8f, 2.0f)};
        s.front.specular[0] = s.front.specular[1] = s.front.specular[2] = 1.0f;
        s.front.diffuse[0] = 0.9f, s.front.diffuse[1] = 0.9f; // primary saturates, specular on top
        s.separate = true;
    }
    {
        PhongScene& s = add("colour material");
        s.lights = {point(0, 0.5f, 0.8f, 2.0f)};
        s.color_material = true;
    }
    {
        PhongScene& s = add("colour material, specular, back");
        s.lights = {directional()};
        s.color_material = true;
        s.cm_face = GL_BACK;
        s.cm_mode = GL_SPECULAR;
        s.two_side = true;
        s.geometry = Geometry::facing_planes;
    }
    {
        PhongScene& s = add("three lights");
        LightDesc spot = point(2, -0.5f, -0.6f, 1.8f);
        spot.spot_direction[0] = 0.2f, spot.spot_direction[1] = 0.3f, spot.spot_direction[2] = -1.0f;
        spot.spot_cutoff = 30, spot.spot_exponent = 2;
        spot.ambient[0] = spot.ambient[1] = spot.ambient[2] = 0.1f;
        spot.attenuation[1] = 0.2f;
        s.lights = {directional(), point(1, 1.0f, 0.2f, 1.5f), spot};
    }
    {
        PhongScene& s = add("perspective sphere");
        LightDesc l = point(0, 1.0f, 1.0f, 1.0f);
        l.attenuation[2] = 0.05f;
        s.lights = {l, directional()};
        s.lights[1].index = 3;
        s.perspective = true;
        s.front.shininess = 60;
    }
    {
        PhongScene& s = add("lighting off");
        s.lighting = false;
        s.perspective = true;
    }
    return v;
}

} // namespace

TEST_CASE("per-pixel lighting matches Mesa's GLSL phong program within 1 LSB with identical coverage",
          "[shim][phong]") {
    const std::vector<PhongScene> all = scenes();
    const int i = GENERATE_COPY(range(0, int(all.size())));
    const PhongScene& s = all[std::size_t(i)];
    CAPTURE(s.name);
    const Diff d = compare(s, GL_UNSIGNED_BYTE);
    report(s, GL_UNSIGNED_BYTE, d);
    CHECK(d.error[0] == GL_NO_ERROR);
    CHECK(d.error[1] == GL_NO_ERROR);
    REQUIRE(d.covered > d.pixels / 8); // the scene draws something
    CHECK(d.lit > d.covered / 4);       // and lights it
    CHECK(d.coverage_mismatch == 0);
    CHECK(d.max_lsb <= 1); // tolerance: 1 LSB (the scene files' phong tolerance)

    const Diff f = compare(s, GL_FLOAT);
    report(s, GL_FLOAT, f);
    CHECK(f.coverage_mismatch == 0);
    CHECK(f.float_max_abs <= 1.0 / 255.0);
}

TEST_CASE("per-pixel lighting is not Gouraud shading, and switching it off restores Gouraud", "[shim][phong]") {
    PhongScene s = scenes()[10]; // perspective sphere: a sharp highlight
    REQUIRE(std::string(s.name) == "perspective sphere");
    auto render = [&](bool per_pixel, bool toggle_back) {
        Target t(true, GL_UNSIGNED_BYTE, 96, 96);
        draw_scene(t.gl, s, [&] { t.set_per_pixel(per_pixel ? GL_TRUE : GL_FALSE); },
                   [&] { if (toggle_back) t.set_per_pixel(GL_FALSE); });
        CHECK(t.gl.GetError() == GL_NO_ERROR);
        return t.rgba8;
    };
    const auto gouraud = render(false, false);
    const auto phong = render(true, true);
    std::size_t differing = 0;
    for (std::size_t k = 0; k < gouraud.size(); ++k) differing += gouraud[k] != phong[k];
    CHECK(differing > gouraud.size() / 20);

    // Enabled, drawn, disabled, drawn again: the second frame is Gouraud.
    Target t(true, GL_UNSIGNED_BYTE, 96, 96);
    draw_scene(t.gl, s, [&] { t.set_per_pixel(GL_TRUE); }, [&] { t.set_per_pixel(GL_FALSE); });
    draw_scene(t.gl, s, [] {}, [] {});
    CHECK(t.rgba8 == gouraud);
}
