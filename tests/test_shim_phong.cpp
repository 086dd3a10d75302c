// Shade model "phong" (per-pixel lighting): the shim's fragment lighting against Mesa 22.3 llvmpipe running
// the reference's own GLSL program (reference/src/phong_program.cpp) in the same process. Each scene is
// drawn with the same GL calls on both; Mesa additionally uses the program, the shim
// ffshim_set_per_pixel_lighting(GL_TRUE). Tolerance: 1 LSB in RGBA8 and identical coverage (the scene
// files' phong tolerance); the float framebuffer's largest difference is measured and printed.
// specular_model "phong" (the Phong reflection model, (r.v)^s): the shim's vertex stage and fragment lighting
// against Mesa running the reference's per-vertex program (specular_vertex_shader) and phong program, the
// shim's values against hand-computed ones, and the per-vertex program with blinn against Mesa's own fixed
// function.
#include "ffshim/api.h"
#include "ffshim/vertex_stage.h"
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
    ffc::SpecularModel specular = ffc::SpecularModel::blinn;
    bool per_vertex = false; // Gouraud (or flat) with the specular model: the per-vertex program
    bool flat = false;       // glShadeModel(GL_FLAT), per vertex only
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
    p.specular_model = s.specular;
    p.per_vertex = s.per_vertex;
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
    if (s.flat) gl.ShadeModel(GL_FLAT);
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
    void (*set_specular)(GLint) = nullptr;

    Target(bool is_shim, GLenum t, int width, int height) : OsmesaTarget<Gl>(is_shim, t, width, height, "llvmpipe") {
        if (shim) {
            set_per_pixel = reinterpret_cast<void (*)(GLboolean)>(ffshim::lookup("ffshim_set_per_pixel_lighting"));
            set_specular = reinterpret_cast<void (*)(GLint)>(ffshim::lookup("ffshim_set_specular_model"));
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

    // The reference's program for the key: per vertex the vertex shader alone (fixed-function fragments).
    GLuint program(const ffc::PerPixelLighting& key) {
        const std::string src[2] = {key.per_vertex ? ffc::specular_vertex_shader(key) : ffc::phong_vertex_shader(key),
                                    key.per_vertex ? std::string() : ffc::phong_fragment_shader(key)};
        const GLenum kinds[2] = {GL_VERTEX_SHADER, GL_FRAGMENT_SHADER};
        const GLuint p = glsl.CreateProgram();
        for (int k = 0; k < 2; ++k) {
            if (src[k].empty()) continue;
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

    // Renders the scene per pixel, or per vertex with its specular model; returns false when Mesa cannot build
    // the program. fixed_function: Mesa without any program (per vertex only).
    bool render(const PhongScene& s, bool fixed_function = false) {
        const GLint model = s.specular == ffc::SpecularModel::phong ? FFSHIM_SPECULAR_PHONG : FFSHIM_SPECULAR_BLINN;
        if (shim) {
            draw_scene(
                gl, s,
                [&] {
                    set_specular(model);
                    if (!s.per_vertex) set_per_pixel(GL_TRUE);
                },
                [&] {
                    set_per_pixel(GL_FALSE);
                    set_specular(FFSHIM_SPECULAR_BLINN);
                });
            return true;
        }
        if (fixed_function) {
            draw_scene(gl, s, [] {}, [] {});
            return true;
        }
        const GLuint p = program(key_of(s));
        if (!p) return false;
        const bool two_side = s.per_vertex && s.two_side; // a vertex program's back colours need the enable
        draw_scene(
            gl, s,
            [&] {
                glsl.UseProgram(p);
                if (two_side) gl.Enable(GL_VERTEX_PROGRAM_TWO_SIDE);
            },
            [&] {
                glsl.UseProgram(0);
                if (two_side) gl.Disable(GL_VERTEX_PROGRAM_TWO_SIDE);
            });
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
// mesa_fixed_function: the "shim" side is Mesa's fixed function instead (per-vertex scenes only).
Diff compare(const PhongScene& s, GLenum type, int size = 128, bool mesa_fixed_function = false) {
    Target mesa(false, type, size, size), shim(!mesa_fixed_function, type, size, size);
    Diff d;
    d.pixels = std::size_t(size) * size;
    std::vector<std::uint8_t> st[2];
    Target* t[2] = {&mesa, &shim};
    for (int k = 0; k < 2; ++k) {
        t[k]->make_current(t[k]->ctx, type == GL_FLOAT ? static_cast<void*>(t[k]->rgba32f.data())
                                                       : static_cast<void*>(t[k]->rgba8.data()),
                           type, size, size);
        REQUIRE(t[k]->render(s, k == 1 && mesa_fixed_function));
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

namespace {

// The scenes with the Phong reflection model, per vertex (Gouraud, and flat on the sphere scenes) and per pixel.
std::vector<PhongScene> reflection_scenes() {
    std::vector<PhongScene> out;
    for (const PhongScene& base : scenes()) {
        if (!base.lighting) continue;
        for (int mode = 0; mode < 3; ++mode) {
            PhongScene s = base;
            s.specular = ffc::SpecularModel::phong;
            s.per_vertex = mode != 2;
            s.flat = mode == 1;
            if (s.flat && s.geometry != Geometry::sphere) continue;
            out.push_back(s);
        }
    }
    return out;
}

const char* mode_name(const PhongScene& s) { return !s.per_vertex ? "per pixel" : s.flat ? "flat" : "per vertex"; }

} // namespace

TEST_CASE("the Phong reflection model matches Mesa's GLSL programs per vertex and per pixel", "[shim][phong][specular]") {
    const std::vector<PhongScene> all = reflection_scenes();
    const int i = GENERATE_COPY(range(0, int(all.size())));
    const PhongScene& s = all[std::size_t(i)];
    CAPTURE(s.name, mode_name(s));
    const Diff d = compare(s, GL_UNSIGNED_BYTE);
    std::printf("[specular phong, %s] ", mode_name(s));
    report(s, GL_UNSIGNED_BYTE, d);
    CHECK(d.error[0] == GL_NO_ERROR);
    CHECK(d.error[1] == GL_NO_ERROR);
    REQUIRE(d.covered > d.pixels / 8);
    CHECK(d.lit > d.covered / 4);
    CHECK(d.coverage_mismatch == 0);
    // Measured: 0 LSB on every scene, and identical float buffers except per pixel with two lights under a
    // perspective ("local viewer", "perspective sphere": 1 ulp on 1-2% of pixels, as with blinn there).
    CHECK(d.max_lsb == 0);

    const Diff f = compare(s, GL_FLOAT);
    std::printf("[specular phong, %s] ", mode_name(s));
    report(s, GL_FLOAT, f);
    CHECK(f.coverage_mismatch == 0);
    CHECK(f.float_max_abs <= 1.0 / 255.0);
}

TEST_CASE("the per-vertex program with blinn is Mesa's fixed function, bit for bit", "[phong][specular]") {
    // specular_vertex_shader mirrors ffvertex_prog.c; with GL's own specular term it must give Mesa's fixed
    // function exactly, so that with phong only the specular term differs. Two known exceptions: Mesa's
    // glColorMaterial(GL_BACK, non-emission) bug (vertex_stage.h; the program follows GL there), and scenes Mesa
    // lights in object space (directional lights only, infinite viewer, no separate specular, a rigid modelview),
    // which the eye-space program matches in RGBA8 but not in the last bits of the float buffer.
    std::vector<PhongScene> all;
    for (PhongScene s : scenes()) {
        if (!s.lighting || (s.color_material && s.cm_face == GL_BACK)) continue;
        s.per_vertex = true;
        all.push_back(s);
        s.flat = true;
        all.push_back(s);
    }
    const int i = GENERATE_COPY(range(0, int(all.size())));
    const PhongScene& s = all[std::size_t(i)];
    CAPTURE(s.name, s.flat);
    bool eye_space = s.local_viewer || s.separate;
    for (const LightDesc& l : s.lights) eye_space = eye_space || l.position[3] != 0 || l.spot_cutoff != 180;
    for (GLenum type : {GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT)}) {
        const Diff d = compare(s, type, 96, true);
        std::printf("[blinn program vs fixed function, %s] ", s.flat ? "flat" : "smooth");
        report(s, type, d);
        CHECK(d.error[0] == GL_NO_ERROR);
        CHECK(d.error[1] == GL_NO_ERROR);
        CHECK(d.coverage_mismatch == 0);
        if (type == GL_UNSIGNED_BYTE || eye_space) CHECK(d.differing == 0);
        else CHECK(d.float_max_abs < 1e-5);
    }
}

namespace {

// One vertex through the shim's vertex stage: the primary colour of [face].
glm::vec4 lit_vertex(const ffshim::VertexState& vs, ffshim::Profile profile, glm::vec3 position, glm::vec3 normal,
                     int face = 0) {
    ffshim::VertexStage stage;
    stage.configure(vs, {profile, true});
    ffshim::VertexIn in;
    in.position = glm::vec4(position, 1.0f);
    in.normal = normal;
    ffshim::VertexOut out;
    stage.run(&in, &out, 1);
    return out.color[face][0];
}

// Only the specular term lights: black materials but the specular, no ambient.
ffshim::VertexState specular_only(ffshim::SpecularModel model, glm::vec4 light_position, float shininess) {
    ffshim::VertexState vs;
    vs.specular = model;
    auto& l = vs.lighting;
    l.enabled = true;
    l.model.ambient = {0, 0, 0, 1};
    for (ffshim::Material* m : {&l.front, &l.back}) {
        m->ambient = m->diffuse = {0, 0, 0, 1};
        m->specular = {1, 1, 1, 1};
        m->shininess = shininess;
    }
    l.lights[0].enabled = true;
    l.lights[0].diffuse = l.lights[0].specular = {1, 1, 1, 1}; // GL's light 0
    l.lights[0].position_eye = light_position;
    return vs;
}

} // namespace

TEST_CASE("the shim's Phong specular per vertex is (r.v)^s with r = 2(n.l)n - l, computed by hand",
          "[shim][specular]") {
    using ffshim::SpecularModel;
    const auto profile = GENERATE(ffshim::Profile::llvmpipe, ffshim::Profile::softpipe, ffshim::Profile::spec);
    CAPTURE(int(profile));
    // n = (0, 0, 1), l = (1, 0, 1)/sqrt 2, v = (0, 0, 1): r = 2 (1/sqrt 2) n - l = (-1/sqrt 2, 0, 1/sqrt 2),
    // r.v = 1/sqrt 2, (r.v)^2 = 0.5. Blinn: h = normalize(l + v) = (0.38268, 0, 0.92388), (n.h)^2 = 0.85355.
    {
        const auto phong = specular_only(SpecularModel::phong, {1, 0, 1, 0}, 2);
        const auto blinn = specular_only(SpecularModel::blinn, {1, 0, 1, 0}, 2);
        const glm::vec4 p = lit_vertex(phong, profile, {0, 0, -3}, {0, 0, 1});
        const glm::vec4 b = lit_vertex(blinn, profile, {0, 0, -3}, {0, 0, 1});
        CHECK(p.r == Approx(0.5).margin(1e-6));
        CHECK(p.g == p.r);
        CHECK(b.r == Approx(0.85355339).margin(1e-6));
        CHECK(p.r < b.r); // Phong's highlight falls off faster: the angle r-v is twice the angle n-h
    }
    // n = (0.6, 0, 0.8), l = (0, 0.6, 0.8), shininess 3: n.l = 0.64, r = 1.28 n - l = (0.768, -0.6, 0.224),
    // r.v = 0.224, 0.224^3 = 0.011239424. Blinn: h = (0, 0.6, 1.8)/|.|, n.h = 1.44/1.8973666 = 0.7589466,
    // ^3 = 0.4371533.
    {
        const auto phong = specular_only(SpecularModel::phong, {0, 0.6f, 0.8f, 0}, 3);
        const auto blinn = specular_only(SpecularModel::blinn, {0, 0.6f, 0.8f, 0}, 3);
        CHECK(lit_vertex(phong, profile, {0.2f, 0.1f, -2}, {0.6f, 0, 0.8f}).b == Approx(0.011239424).margin(2e-6));
        CHECK(lit_vertex(blinn, profile, {0.2f, 0.1f, -2}, {0.6f, 0, 0.8f}).b == Approx(0.4371533).margin(2e-6));
    }
    // The mirror direction: n = h = normalize(l + v) gives r = v, so both models give 1.
    {
        const glm::vec3 n = glm::normalize(glm::vec3(0.6f, 0, 1.8f));
        const auto phong = specular_only(SpecularModel::phong, {0.6f, 0, 0.8f, 0}, 40);
        const auto blinn = specular_only(SpecularModel::blinn, {0.6f, 0, 0.8f, 0}, 40);
        CHECK(lit_vertex(phong, profile, {0, 0, -2}, n).r == Approx(1.0).margin(1e-4));
        CHECK(lit_vertex(blinn, profile, {0, 0, -2}, n).r == Approx(1.0).margin(1e-4));
    }
    // A local viewer and a point light: vertex p = (1, 0, -2), light at (1, 2, 0) (l = (0, 1, 1)/sqrt 2),
    // n = (0, 0, 1), v = -p/|p| = (-1, 0, 2)/sqrt 5. r = 2 (1/sqrt 2) n - l = (0, -1, 1)/sqrt 2,
    // r.v = 2/sqrt 10 = 0.6324555, squared 0.4.
    {
        auto phong = specular_only(SpecularModel::phong, {1, 2, 0, 1}, 2);
        phong.lighting.model.local_viewer = true;
        CHECK(lit_vertex(phong, profile, {1, 0, -2}, {0, 0, 1}).r == Approx(0.4).margin(2e-6));
        // The infinite viewer instead: r.v = r.z = 1/sqrt 2, squared 0.5.
        phong.lighting.model.local_viewer = false;
        CHECK(lit_vertex(phong, profile, {1, 0, -2}, {0, 0, 1}).r == Approx(0.5).margin(2e-6));
    }
    // Two-sided: the back face lights -n, whose reflection vector is the same r; the front gets no specular
    // (n.l < 0). n = (0, 0, -1), l = (1, 0, 1)/sqrt 2: back face as the first case, 0.5.
    {
        auto phong = specular_only(SpecularModel::phong, {1, 0, 1, 0}, 2);
        phong.lighting.model.two_side = true;
        CHECK(lit_vertex(phong, profile, {0, 0, -3}, {0, 0, -1}, 0).r == 0.0f);
        CHECK(lit_vertex(phong, profile, {0, 0, -3}, {0, 0, -1}, 1).r == Approx(0.5).margin(1e-6));
    }
    // Shininess 0: (anything)^0 = 1 where n.l > 0, the same for both models.
    {
        const auto phong = specular_only(SpecularModel::phong, {1, 0, 1, 0}, 0);
        CHECK(lit_vertex(phong, profile, {0, 0, -3}, {0, 0, 1}).r == 1.0f);
    }
}

TEST_CASE("the shim's Phong specular per pixel differs from Blinn's where the models differ", "[shim][specular]") {
    // The sphere under a grazing light, per pixel: Phong's highlight is smaller (fewer bright pixels); lighting
    // without a specular term is the same image.
    PhongScene s = scenes()[0];
    s.lights[0].position[0] = -0.9f, s.lights[0].position[1] = 0.2f, s.lights[0].position[2] = 0.35f;
    auto render = [&](ffc::SpecularModel model) {
        Target t(true, GL_UNSIGNED_BYTE, 96, 96);
        PhongScene m = s;
        m.specular = model;
        REQUIRE(t.render(m));
        CHECK(t.gl.GetError() == GL_NO_ERROR);
        return t.rgba8;
    };
    const auto blinn = render(ffc::SpecularModel::blinn), phong = render(ffc::SpecularModel::phong);
    std::size_t differing = 0, bright[2] = {0, 0};
    for (std::size_t k = 0; k < blinn.size(); k += 4) {
        differing += blinn[k] != phong[k];
        bright[0] += blinn[k] > 200;
        bright[1] += phong[k] > 200;
    }
    std::printf("[specular] grazing sphere per pixel: %zu px differ, bright (R > 200): blinn %zu, phong %zu\n",
                differing, bright[0], bright[1]);
    CHECK(differing > blinn.size() / 4 / 20);
    CHECK(bright[1] < bright[0]);
    // Without a specular power the two models are the same image.
    s.front.specular[0] = s.front.specular[1] = s.front.specular[2] = 0;
    s.back.specular[0] = s.back.specular[1] = s.back.specular[2] = 0;
    CHECK(render(ffc::SpecularModel::blinn) == render(ffc::SpecularModel::phong));
}
