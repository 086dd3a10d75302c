// Shade model "phong" (per-pixel lighting): the shim's fragment lighting against Mesa 22.3 llvmpipe running
// the reference's own GLSL program (reference/src/phong_program.cpp), both through the code that ships: each
// scene is an ffc::scene::Scene rendered by the backends "mesa:llvmpipe" and "shim:llvmpipe"
// (ffc::open_osmesa_backend, replay_case), so Mesa uses the reference's program and the shim its
// ffshim_set_per_pixel_lighting exactly as `ffconform run` does. Tolerance: 1 LSB in RGBA8 and identical
// coverage (the scene files' phong tolerance); the float framebuffer's largest difference is measured and printed.
// specular_model "phong" (the Phong reflection model, (r.v)^s): the shim's vertex stage and fragment lighting
// against Mesa running the reference's per-vertex program (specular_vertex_shader) and phong program, the
// shim's values against hand-computed ones, and the per-vertex program with blinn against Mesa's own fixed
// function.
#include "ffconform/backend.h"
#include "ffconform/glsl_lighting.h"
#include "ffconform/replay.h"
#include "ffconform/scene.h"
#include "ffshim/vertex_stage.h"
#include "shim_mesa_target.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

// Mesa's driver is chosen once per process: fix it before the first context (the "mesa:llvmpipe" backend
// sets the same; the per-vertex program test also opens a Mesa context of its own).
const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    return true;
}();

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

using ffc::scene::Object;

// One vertex of a "triangles" object: its colour (varying over the surface, partly outside [0, 1], for the
// colour material scenes), its normal as given (not unit length) and its position.
void vertex(Object& o, float x, float y, float z, float nx, float ny, float nz, float scale = 1.0f) {
    o.colors.push_back({0.5f + 0.6f * x, 0.5f + 0.5f * y, 0.5f - 0.4f * z, 0.75f + 0.2f * x});
    o.given_normals.push_back({nx, ny, nz});
    o.positions.push_back({scale * x, scale * y, scale * z});
}

Object triangles() {
    Object o;
    o.type = ffc::scene::ObjectType::Triangles;
    return o;
}

Object sphere(float radius, int stacks, int slices) {
    const float pi = 3.14159265f;
    Object o = triangles();
    auto corner = [&](int i, int j) {
        const float theta = pi * float(i) / float(stacks), phi = 2 * pi * float(j) / float(slices);
        const float x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = std::sin(theta) * std::sin(phi);
        vertex(o, x, y, z, x, y, z, radius);
    };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            corner(i, j), corner(i + 1, j), corner(i + 1, j + 1);
            corner(i, j), corner(i + 1, j + 1), corner(i, j + 1);
        }
    return o;
}

// An n x n grid over [x0, x1] x [y0, y1] at depth z with normal (0, 0, nz) tilted by the position, so the
// interpolated normal varies; ccw or cw winding.
Object plane(float x0, float x1, float y0, float y1, float z, float nz, bool ccw, int n = 8) {
    Object o = triangles();
    auto corner = [&](int i, int j) {
        const float x = x0 + (x1 - x0) * float(i) / float(n), y = y0 + (y1 - y0) * float(j) / float(n);
        vertex(o, x, y, z, 0.3f * x, 0.3f * y, nz);
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (ccw) {
                corner(i, j), corner(i + 1, j), corner(i + 1, j + 1);
                corner(i, j), corner(i + 1, j + 1), corner(i, j + 1);
            } else {
                corner(i, j), corner(i + 1, j + 1), corner(i + 1, j);
                corner(i, j), corner(i, j + 1), corner(i + 1, j + 1);
            }
        }
    return o;
}

template <std::size_t N> std::array<double, N> doubles(const float (&v)[N]) {
    std::array<double, N> d{};
    for (std::size_t i = 0; i < N; ++i) d[i] = v[i];
    return d;
}

ffc::scene::MaterialBlock material(const MaterialDesc& m) {
    ffc::scene::MaterialBlock b;
    b.ambient = doubles(m.ambient), b.diffuse = doubles(m.diffuse), b.specular = doubles(m.specular);
    b.emission = doubles(m.emission), b.shininess = m.shininess;
    return b;
}

// The scene a scene file would state for `s`, size x size pixels, validated as `ffconform` reads one: depth
// test on, lights set in eye space (under the camera's translation with the perspective) before the two
// rotations that give a real normal matrix.
ffc::scene::Scene scene_of(const PhongScene& s, int size) {
    using ffc::scene::MatrixOp;
    using Kind = MatrixOp::Kind;
    ffc::scene::Scene out;
    out.name = "phong";
    out.width = out.height = size;
    out.depth_test = true;
    const MatrixOp camera{Kind::Translate, {0, 0, -3.5}};
    out.projection = {s.perspective ? MatrixOp{Kind::Frustum, {-0.6, 0.6, -0.6, 0.6, 1.5, 10.0}}
                                    : MatrixOp{Kind::Ortho, {-1.2, 1.2, -1.2, 1.2, -5, 5}}};
    if (s.perspective) out.modelview.push_back(camera);
    out.modelview.push_back({Kind::Rotate, {20, 1, 0, 0}});
    out.modelview.push_back({Kind::Rotate, {-15, 0, 1, 0}});
    out.lighting = s.lighting;
    for (const LightDesc& d : s.lights) {
        ffc::scene::Light l = ffc::scene::default_light(d.index);
        l.ambient = doubles(d.ambient), l.diffuse = doubles(d.diffuse), l.specular = doubles(d.specular);
        l.position = doubles(d.position), l.spot_direction = doubles(d.spot_direction);
        l.position_stated = l.spot_direction_stated = true;
        l.spot_cutoff = d.spot_cutoff, l.spot_exponent = d.spot_exponent;
        l.constant_attenuation = d.attenuation[0], l.linear_attenuation = d.attenuation[1];
        l.quadratic_attenuation = d.attenuation[2];
        if (s.perspective) {
            l.space = ffc::scene::LightSpace::Ops;
            l.space_ops = {camera};
        }
        out.lights.push_back(l);
    }
    out.light_model_ambient = {0.15f, 0.1f, 0.2f, 1};
    out.local_viewer = s.local_viewer;
    out.two_side = s.two_side;
    out.separate_specular = s.separate;
    out.material_front = material(s.front);
    out.material_back = material(s.back);
    out.color_material = s.color_material;
    out.color_material_face = s.cm_face;
    out.color_material_mode = s.cm_mode;
    using Shade = ffc::scene::Scene::Shade;
    out.shade_model = !s.per_vertex ? Shade::Phong : s.flat ? Shade::Flat : Shade::Smooth;
    out.specular_model =
        s.specular == ffc::SpecularModel::phong ? ffc::scene::Scene::Specular::Phong : ffc::scene::Scene::Specular::Blinn;
    switch (s.geometry) {
    case Geometry::sphere: out.objects = {sphere(1.0f, 12, 16)}; break;
    case Geometry::plane: out.objects = {plane(-1.1f, 1.1f, -1.1f, 1.1f, -0.2f, 1.0f, true)}; break;
    case Geometry::facing_planes:
        // Left: front-facing; right: the same surface wound clockwise, so back-facing, normals away.
        out.objects = {plane(-1.1f, -0.05f, -1.0f, 1.0f, 0.0f, 1.0f, true, 6),
                       plane(0.05f, 1.1f, -1.0f, 1.0f, 0.0f, -1.0f, false, 6)};
        break;
    }
    auto parsed = ffc::scene::parse_canonical(ffc::scene::canonical_text(out), s.name);
    if (!parsed) FAIL(parsed.error().message);
    REQUIRE(*parsed == out);
    return out;
}

// A backend of this process by name, opened once and kept for the process's life (never destroyed: Mesa's
// exit handlers run before static destructors would).
ffc::Backend& backend(const std::string& name) {
    static auto* opened = new std::map<std::string, std::unique_ptr<ffc::Backend>>();
    std::unique_ptr<ffc::Backend>& b = (*opened)[name];
    if (!b) {
        auto spec = ffc::parse_backend_name(name);
        if (!spec) FAIL(spec.error().message);
        ffc::OpenError error;
        b = ffc::open_osmesa_backend(*spec, error);
        if (!b) FAIL(error.message);
    }
    return *b;
}

ffc::Image render(const std::string& backend_name, const PhongScene& s, int size) {
    auto frame = backend(backend_name).render(scene_of(s, size));
    if (!frame) FAIL(backend_name << ": " << s.name << ": " << frame.error().message);
    return std::move(*frame);
}

// replay_case asks for a program only for specular_model "phong"; this asks the reference's per-vertex program
// (GlslLighting::begin_per_vertex) for GL's own blinn term instead.
bool begin_blinn_program(void* glsl, const ffc::PerPixelLighting& lighting) {
    ffc::PerPixelLighting blinn = lighting;
    blinn.specular_model = ffc::SpecularModel::blinn;
    return static_cast<ffc::GlslLighting*>(glsl)->begin_per_vertex(blinn);
}

// Mesa with the reference's per-vertex program (specular_vertex_shader) and GL's blinn term, on a context of
// its own: no backend runs that program with blinn, so the frame is replayed here on the shipped table with
// the shipped GlslLighting, the replay's own PerPixelLighting (ffc::per_pixel_lighting_of) choosing it.
ffc::Image render_blinn_program(const PhongScene& s, int size) {
    PhongScene phong = s;
    phong.specular = ffc::SpecularModel::phong; // so that replay_case asks for the program
    const ffc::scene::Scene scene = scene_of(phong, size);
    REQUIRE(ffc::per_pixel_lighting_of(scene).per_vertex);
    ffc::Image image = ffc::blank_image(size, size);
    // A context per buffer type, each starting from GL's initial state (replay_case does not restore it).
    for (GLenum type : {GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT)}) {
        OsmesaTarget mesa(false, type, size, size, "llvmpipe");
        auto glsl = ffc::GlslLighting::open(gl_lookup(false), mesa.gl, "mesa:llvmpipe");
        REQUIRE(glsl);
        ffc::GlExtensions extensions = glsl->extensions();
        extensions.begin_specular_model = begin_blinn_program;
        const auto replayed = ffc::replay_case(scene, mesa.gl, &extensions);
        if (!replayed) FAIL(s.name << ": " << replayed.error().message);
        if (type == GL_FLOAT) image.rgba_float = mesa.rgba32f;
        else image.rgba8 = mesa.rgba8, image.coverage = mesa.stencil();
    }
    return image;
}

struct Diff {
    std::size_t pixels = 0, covered = 0, differing = 0, coverage_mismatch = 0, lit = 0;
    int max_lsb = 0;
    double float_max_abs = 0;
};

// Compares two frames: RGBA8 (LSB) or float (absolute difference), and the stencil coverage. `mesa` is the
// reference (its pixels decide what is covered and lit).
Diff compare(const ffc::Image& mesa, const ffc::Image& other, GLenum type) {
    Diff d;
    d.pixels = mesa.pixel_count();
    REQUIRE(other.pixel_count() == d.pixels);
    for (std::size_t i = 0; i < d.pixels; ++i) {
        bool same = mesa.coverage[i] == other.coverage[i];
        d.coverage_mismatch += !same;
        d.covered += mesa.coverage[i] != 0;
        bool lit = false;
        for (std::size_t c = 0; c < 4; ++c) {
            if (type == GL_FLOAT) {
                const double a = mesa.rgba_float[i * 4 + c], b = other.rgba_float[i * 4 + c];
                if (std::memcmp(&mesa.rgba_float[i * 4 + c], &other.rgba_float[i * 4 + c], 4) != 0) same = false;
                d.float_max_abs = std::max(d.float_max_abs, std::fabs(a - b));
                lit = lit || (c < 3 && a > 0.02);
            } else {
                const int a = mesa.rgba8[i * 4 + c], b = other.rgba8[i * 4 + c];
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

// Mesa with the reference's programs against the shim, both through their backends.
struct Frames {
    ffc::Image mesa, shim;
};
Frames render_both(const PhongScene& s, int size = 128) {
    return {render("mesa:llvmpipe", s, size), render("shim:llvmpipe", s, size)};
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
    const Frames frames = render_both(s); // a GL error fails the render
    const Diff d = compare(frames.mesa, frames.shim, GL_UNSIGNED_BYTE);
    report(s, GL_UNSIGNED_BYTE, d);
    REQUIRE(d.covered > d.pixels / 8); // the scene draws something
    CHECK(d.lit > d.covered / 4);       // and lights it
    CHECK(d.coverage_mismatch == 0);
    CHECK(d.max_lsb <= 1); // tolerance: 1 LSB (the scene files' phong tolerance)

    const Diff f = compare(frames.mesa, frames.shim, GL_FLOAT);
    report(s, GL_FLOAT, f);
    CHECK(f.coverage_mismatch == 0);
    CHECK(f.float_max_abs <= 1.0 / 255.0);
}

TEST_CASE("per-pixel lighting is not Gouraud shading, and switching it off restores Gouraud", "[shim][phong]") {
    PhongScene s = scenes()[10]; // perspective sphere: a sharp highlight
    REQUIRE(std::string(s.name) == "perspective sphere");
    PhongScene smooth = s;
    smooth.per_vertex = true; // shade_model smooth: Gouraud
    const ffc::Image gouraud = render("shim:llvmpipe", smooth, 96);
    const ffc::Image phong = render("shim:llvmpipe", s, 96);
    std::size_t differing = 0;
    for (std::size_t k = 0; k < gouraud.rgba8.size(); ++k) differing += gouraud.rgba8[k] != phong.rgba8[k];
    CHECK(differing > gouraud.rgba8.size() / 20);

    // On the same context after the per-pixel frame (the backend switched it off after the geometry): Gouraud.
    const ffc::Image again = render("shim:llvmpipe", smooth, 96);
    CHECK(again.rgba8 == gouraud.rgba8);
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
    const Frames frames = render_both(s);
    const Diff d = compare(frames.mesa, frames.shim, GL_UNSIGNED_BYTE);
    std::printf("[specular phong, %s] ", mode_name(s));
    report(s, GL_UNSIGNED_BYTE, d);
    REQUIRE(d.covered > d.pixels / 8);
    CHECK(d.lit > d.covered / 4);
    CHECK(d.coverage_mismatch == 0);
    // Measured: 0 LSB on every scene, and identical float buffers except per pixel with two lights under a
    // perspective ("local viewer", "perspective sphere": 1 ulp on 1-2% of pixels, as with blinn there).
    CHECK(d.max_lsb == 0);

    const Diff f = compare(frames.mesa, frames.shim, GL_FLOAT);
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
    const ffc::Image program = render_blinn_program(s, 96);
    const ffc::Image fixed_function = render("mesa:llvmpipe", s, 96);
    for (GLenum type : {GLenum(GL_UNSIGNED_BYTE), GLenum(GL_FLOAT)}) {
        const Diff d = compare(program, fixed_function, type);
        std::printf("[blinn program vs fixed function, %s] ", s.flat ? "flat" : "smooth");
        report(s, type, d);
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
        PhongScene m = s;
        m.specular = model;
        return ::render("shim:llvmpipe", m, 96).rgba8;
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

// Issue 20: ffconform's frame marks coverage with GL_REPLACE, where llvmpipe's profile writes the shaded fragments of
// per-pixel lighting in one AVX2 pass (rs_llvmpipe.cpp lit_runs_avx2); under GL_INCR the same fragments go through
// the scalar span writer. Both writers on the same lit, depth-tested, partly overlapping triangles: every colour
// bit, every depth value and the coverage the same (the shaded colours are the fragment shader's either way).
TEST_CASE("per-pixel lighting's fragments are written alike under GL_REPLACE and GL_INCR, every bit and the depth",
          "[shim][phong]") {
    using SetPerPixel = void (*)(GLboolean);
    const auto set_per_pixel = reinterpret_cast<SetPerPixel>(ffshim::lookup("ffshim_set_per_pixel_lighting"));
    REQUIRE(set_per_pixel);
    for (GLenum type : {GL_UNSIGNED_BYTE, GL_FLOAT})
        for (GLenum func : {GL_LESS, GL_LEQUAL}) {
            CAPTURE(type, func);
            const int S = 96;
            std::vector<std::uint32_t> depth[2];
            std::vector<std::uint8_t> stencil[2], rgba8[2];
            std::vector<float> rgba32f[2];
            const GLenum passes[2] = {GL_REPLACE, GL_INCR};
            for (int k = 0; k < 2; ++k) {
                OsmesaTarget shim(true, type, S, S, "llvmpipe");
                const ffc::GlTable& gl = shim.gl;
                gl.ClearColor(0.1f, 0.2f, 0.3f, 0.4f);
                gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
                gl.Enable(GL_STENCIL_TEST);
                gl.StencilFunc(GL_ALWAYS, 1, 0xff);
                gl.StencilOp(GL_KEEP, GL_KEEP, passes[k]);
                gl.Enable(GL_DEPTH_TEST);
                gl.DepthFunc(func);
                gl.MatrixMode(GL_PROJECTION);
                gl.Frustum(-1, 1, -1, 1, 1.5, 20);
                gl.MatrixMode(GL_MODELVIEW);
                gl.Translatef(0, 0, -4);
                gl.Enable(GL_LIGHTING);
                gl.Enable(GL_LIGHT0);
                const float pos[4] = {0.3f, 0.5f, 1.0f, 0.0f}, spec[4] = {0.9f, 0.8f, 0.6f, 1.0f};
                gl.Lightfv(GL_LIGHT0, GL_POSITION, pos);
                gl.Lightfv(GL_LIGHT0, GL_SPECULAR, spec);
                gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
                gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, 12.0f);
                gl.Enable(GL_COLOR_MATERIAL);
                set_per_pixel(GL_TRUE);
                std::uint32_t seed = 5;
                const auto next = [&seed](float lo, float hi) {
                    seed = seed * 1664525u + 1013904223u;
                    return lo + (hi - lo) * float(seed >> 8) / float(1u << 24);
                };
                gl.Begin(GL_TRIANGLES);
                for (int i = 0; i < 240; ++i) {
                    const float size = i % 12 == 0 ? 2.0f : 0.3f;
                    const float cx = next(-2.5f, 2.5f), cy = next(-2.5f, 2.5f), cz = next(-1.5f, 1.5f);
                    for (int v = 0; v < 3; ++v) {
                        gl.Color4f(next(0, 1), next(0, 1), next(0, 1), next(0, 1));
                        gl.Normal3f(next(-1, 1), next(-1, 1), next(0.2f, 1));
                        gl.Vertex3f(cx + next(-size, size), cy + next(-size, size), cz + next(-size, size));
                    }
                }
                gl.End();
                set_per_pixel(GL_FALSE);
                gl.Finish();
                REQUIRE(gl.GetError() == GL_NO_ERROR);
                depth[k].assign(std::size_t(S) * S, 0);
                gl.ReadPixels(0, 0, S, S, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, depth[k].data());
                stencil[k] = shim.stencil();
                rgba8[k] = shim.rgba8;
                rgba32f[k] = shim.rgba32f;
            }
            std::size_t colour = 0, z = 0, covered[2] = {0, 0}, coverage = 0;
            for (std::size_t i = 0; i < std::size_t(S) * S; ++i) {
                colour += type == GL_FLOAT ? std::memcmp(&rgba32f[0][i * 4], &rgba32f[1][i * 4], 16) != 0
                                           : std::memcmp(&rgba8[0][i * 4], &rgba8[1][i * 4], 4) != 0;
                z += depth[0][i] != depth[1][i];
                coverage += (stencil[0][i] != 0) != (stencil[1][i] != 0);
                for (int k = 0; k < 2; ++k) covered[k] += stencil[k][i] != 0;
            }
            CHECK(covered[0] > std::size_t(S) * S / 4); // the triangles cover the frame
            CHECK(colour == 0);
            CHECK(z == 0);
            CHECK(coverage == 0);
        }
}
