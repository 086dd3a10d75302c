// Reduce (ffconform/reduce.h) under synthetic predicates: what it drops, what it keeps, its steps, its bounds; and
// the generated objects as triangle lists it cuts (ffconform/as_triangles.h).
#include "../scenes/src/geometry.h"
#include "ffconform/as_triangles.h"
#include "ffconform/json.h"
#include "ffconform/reduce.h"
#include "ffconform/scene.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

using ffc::scene::Object;
using ffc::scene::ObjectType;
using ffc::scene::Scene;

namespace {

Scene scene_of(const std::string& text) {
    auto dom = ffc::json::parse(text, "r.json");
    if (!dom) FAIL(dom.error().message);
    auto s = ffc::scene::parse_scene(*dom, "r.json", "r");
    if (!s) FAIL(s.error().message);
    return *s;
}

// Three lights, three objects, stated parameters of every kind: the start of most tests.
const char* const kBusy = R"({
  "name": "busy",
  "size": [64, 48],
  "projection": [{"frustum": [-1, 1, -1, 1, 1, 10]}],
  "modelview": [{"translate": [0, 0, -3]}],
  "lighting": true,
  "lights": [
    {"diffuse": [0.5, 0.5, 0.5, 1], "ambient": [0.1, 0.1, 0.1, 1]},
    {"position": [0, 1, 1, 1], "spot_cutoff": 30, "spot_exponent": 4, "diffuse": [1, 1, 1, 1], "linear_attenuation": 0.5},
    {"index": 4, "position": [1, 0, 1, 0], "specular": [1, 1, 1, 1]}
  ],
  "light_model": {"ambient": [0.05, 0.05, 0.05, 1], "local_viewer": true},
  "material": {"front_and_back": {"specular": [1, 1, 1, 1], "shininess": 20}},
  "color_material": {"mode": "diffuse"},
  "normalize": true,
  "color": [0.5, 0.7, 0.9, 1],
  "objects": [
    {"type": "plane", "size": [3, 3], "divisions": [8, 8], "color": [1, 0, 0, 1]},
    {"type": "sphere", "radius": 0.5, "slices": 16, "stacks": 8, "transform": [{"translate": [0.5, 0, 0]}]},
    {"type": "torus", "rings": 12, "sides": 6}
  ]
})";

struct Run {
    Scene scene;
    std::vector<ffc::ReduceStep> steps;
    ffc::ReduceResult result;
};

Run reduce(const Scene& start, const ffc::StillFails& still_fails, ffc::ReduceOptions options = {}) {
    Run run;
    REQUIRE(still_fails(start).value());
    auto reduced = ffc::reduce_scene_steps(start, still_fails,
                                           [&](const ffc::ReduceStep& step) { run.steps.push_back(step); }, options);
    if (!reduced) FAIL(reduced.error().message);
    run.result = *reduced;
    run.scene = reduced->scene;
    return run;
}

bool has_light(const Scene& s, int index) {
    return std::any_of(s.lights.begin(), s.lights.end(), [&](const auto& l) { return l.index == index; });
}

bool has_object(const Scene& s, ObjectType type) {
    return std::any_of(s.objects.begin(), s.objects.end(), [&](const Object& o) { return o.type == type; });
}

std::size_t triangles(const Scene& s) {
    std::size_t n = 0;
    for (const Object& o : s.objects) n += ffc::geometry::generate(o).triangle_count();
    return n;
}

// The failure "needs GL_LIGHT1 as a spotlight and the sphere".
ffc::Result<bool> needs_spot_light1_and_sphere(const Scene& s) {
    const bool spot = std::any_of(s.lights.begin(), s.lights.end(),
                                  [](const auto& l) { return l.index == 1 && l.spot_cutoff < 90; });
    return spot && has_object(s, ObjectType::Sphere);
}

} // namespace

TEST_CASE("Reduce drops the lights and objects a failure does not need and keeps those it does", "[reduce]") {
    const Run run = reduce(scene_of(kBusy), needs_spot_light1_and_sphere);
    REQUIRE(run.scene.lights.size() == 1);
    CHECK(run.scene.lights[0].index == 1); // GL_LIGHT1 stays GL_LIGHT1 at position 0
    REQUIRE(run.scene.objects.size() == 1);
    CHECK(run.scene.objects[0].type == ObjectType::Sphere);
    CHECK(needs_spot_light1_and_sphere(run.scene).value());
}

TEST_CASE("Reduce puts every parameter the failure does not need back to GL's initial state", "[reduce]") {
    const Run run = reduce(scene_of(kBusy), needs_spot_light1_and_sphere);
    const Scene initial;
    CHECK(run.scene.projection.empty());
    CHECK(run.scene.modelview.empty());
    CHECK(run.scene.light_model_ambient == initial.light_model_ambient);
    CHECK_FALSE(run.scene.local_viewer);
    CHECK(run.scene.material_front_and_back == ffc::scene::MaterialBlock{});
    CHECK_FALSE(run.scene.color_material);
    CHECK_FALSE(run.scene.normalize);
    CHECK_FALSE(run.scene.lighting);
    CHECK(run.scene.color == initial.color);
    const auto& light = run.scene.lights[0];
    CHECK(light.spot_cutoff == 30); // what the failure needs
    CHECK(light.spot_exponent == 0);
    CHECK(light.linear_attenuation == 0);
    CHECK_FALSE(light.position_stated);
    CHECK(run.scene.objects[0].transform.empty());
    CHECK(run.scene.objects[0].radius == 1);
    // What the text states: the light (its cutoff) and the sphere, nothing else GL would need told.
    CHECK(ffc::scene::canonical_text(run.scene) ==
          R"({"lights":[{"index":1,"spot_cutoff":30}],"name":"busy","objects":[{"slices":3,"stacks":2,"type":"sphere"}],"size":[1,1]})");
}

TEST_CASE("Reduce lowers tessellation to the generator's minimum and the image to one pixel when nothing needs them",
          "[reduce]") {
    const Run run = reduce(scene_of(kBusy), needs_spot_light1_and_sphere);
    CHECK(run.scene.objects[0].slices == 3);
    CHECK(run.scene.objects[0].stacks == 2);
    CHECK(run.scene.width == 1);
    CHECK(run.scene.height == 1);
}

TEST_CASE("Tessellation and the image are halved only while the failure holds", "[reduce]") {
    auto needs = [](const Scene& s) -> ffc::Result<bool> {
        return has_object(s, ObjectType::Sphere) && s.objects[0].slices >= 5 && s.width >= 10;
    };
    const Run run = reduce(scene_of(kBusy), needs);
    CHECK(run.scene.objects[0].slices == 8); // 16 -> 8 kept, 8 -> 4 dropped
    CHECK(run.scene.width == 16);            // 64 -> 32 -> 16 kept, 16 -> 8 dropped
    CHECK(run.scene.height == 1);            // halved alone once the width could not be
    auto step = [&](const std::string& change) {
        return std::find_if(run.steps.begin(), run.steps.end(), [&](const auto& s) { return s.change == change; });
    };
    REQUIRE(step("objects[0].slices 16 -> 8") != run.steps.end());
    CHECK(step("objects[0].slices 16 -> 8")->kept);
    REQUIRE(step("objects[0].slices 8 -> 4") != run.steps.end());
    CHECK_FALSE(step("objects[0].slices 8 -> 4")->kept);
    REQUIRE(step("size 16x1 -> 8x1") != run.steps.end());
    CHECK_FALSE(step("size 16x1 -> 8x1")->kept);
}

TEST_CASE("A generated mesh is cut below its generator's minimum, to the one triangle the failure needs", "[reduce]") {
    // The failure needs a triangle with a corner at the plane's (+1.5, +1.5) corner, in that corner's uv colour
    // (1, 1, 0): one triangle of 128, its colours cut with its positions.
    auto needs = [](const Scene& s) -> ffc::Result<bool> {
        if (s.objects.size() != 1) return false;
        const auto mesh = ffc::geometry::generate(s.objects[0]);
        for (std::size_t v = 0; v < mesh.positions.size(); ++v)
            if (mesh.positions[v].x == 1.5 && mesh.positions[v].y == 1.5)
                return !mesh.colors.empty() && mesh.colors[v] == glm::dvec4(1, 1, 0, 1);
        return false;
    };
    Scene start = scene_of(kBusy);
    start.objects.resize(1); // the 8x8 plane
    start.objects[0].vertex_colors = ffc::scene::VertexColors::Uv;
    const Run run = reduce(start, needs);
    REQUIRE(run.scene.objects.size() == 1);
    const Object& o = run.scene.objects[0];
    CHECK(o.type == ObjectType::Triangles);
    CHECK(o.positions.size() == 3);
    CHECK(o.colors.size() == 3);
    // The generator's normals are stated (replay would send them) until the parameter pass finds them unneeded.
    CHECK(o.given_normals.empty());
    CHECK(needs(run.scene).value());
}

TEST_CASE("A triangle list that no cut keeps goes back to its generator", "[reduce]") {
    // Every triangle matters: the failure needs the whole 2-triangle plane.
    auto needs = [](const Scene& s) -> ffc::Result<bool> { return s.objects.size() == 1 && triangles(s) == 2; };
    Scene start = scene_of(kBusy);
    start.objects.resize(1);
    start.objects[0].plane_divisions = {1, 1};
    const Run run = reduce(start, needs);
    REQUIRE(run.scene.objects.size() == 1);
    CHECK(run.scene.objects[0].type == ObjectType::Plane);
    const bool put_back = std::any_of(run.steps.begin(), run.steps.end(), [](const auto& s) {
        return s.change == "objects[0] back to its generator: no triangle could be cut";
    });
    CHECK(put_back);
    CHECK(run.scene.objects[0].plane_divisions == std::array<int, 2>{1, 1});
}

TEST_CASE("Reduce is deterministic: the same start and predicate give the same steps and the same scene", "[reduce]") {
    const Run first = reduce(scene_of(kBusy), needs_spot_light1_and_sphere);
    const Run second = reduce(scene_of(kBusy), needs_spot_light1_and_sphere);
    REQUIRE(first.steps.size() == second.steps.size());
    for (std::size_t i = 0; i < first.steps.size(); ++i) {
        CAPTURE(i);
        CHECK(first.steps[i].change == second.steps[i].change);
        CHECK(first.steps[i].kept == second.steps[i].kept);
    }
    CHECK(first.scene == second.scene);
    CHECK(first.result.steps == first.steps.size());
}

TEST_CASE("A reduced scene is a fixed point: reducing it again keeps no step", "[reduce]") {
    auto needs = [](const Scene& s) -> ffc::Result<bool> {
        return has_light(s, 4) && s.lights.size() >= 2 && s.light_model_ambient[0] == 0.05 && triangles(s) >= 3;
    };
    const Run run = reduce(scene_of(kBusy), needs);
    CHECK(run.result.fixed_point);
    CHECK(run.scene.lights.size() == 2);
    CHECK(triangles(run.scene) == 3);
    const Run again = reduce(run.scene, needs);
    CHECK(again.result.kept == 0);
    CHECK(again.scene == run.scene);
    for (const auto& step : again.steps) {
        CAPTURE(step.change);
        CHECK_FALSE(step.kept);
    }
}

TEST_CASE("Each step names what it changed, lights by position and by GL_LIGHTi", "[reduce]") {
    const Run run = reduce(scene_of(kBusy), needs_spot_light1_and_sphere);
    REQUIRE(run.steps.size() >= 3);
    // ddmin's halves of three lights: the first goes; of the two left, GL_LIGHT1 is needed, GL_LIGHT4 goes.
    CHECK(run.steps[0].change == "lights[0] (GL_LIGHT0) removed");
    CHECK(run.steps[0].kept);
    CHECK(run.steps[1].change == "lights[0] (GL_LIGHT1) removed");
    CHECK_FALSE(run.steps[1].kept);
    CHECK(run.steps[2].change == "lights[1] (GL_LIGHT4) removed");
    CHECK(run.steps[2].kept);
    const bool named_default = std::any_of(run.steps.begin(), run.steps.end(), [](const auto& s) {
        return s.change.find("lights[0].spot_exponent") != std::string::npos &&
               s.change.find("put back to GL's initial state") != std::string::npos;
    });
    CHECK(named_default);
}

TEST_CASE("The step bound stops the reduction where it is, with a scene that still fails", "[reduce]") {
    ffc::ReduceOptions options;
    options.max_steps = 3;
    const Run run = reduce(scene_of(kBusy), needs_spot_light1_and_sphere, options);
    CHECK(run.result.steps == 3);
    CHECK_FALSE(run.result.fixed_point);
    CHECK(needs_spot_light1_and_sphere(run.scene).value());
}

TEST_CASE("A predicate's error stops the reduction and is returned", "[reduce]") {
    int calls = 0;
    auto broken = [&](const Scene&) -> ffc::Result<bool> {
        if (++calls == 2) return ffc::Error{"ref: the worker crashed"};
        return true;
    };
    auto reduced = ffc::reduce_scene(scene_of(kBusy), broken, [](const ffc::ReduceStep&) {});
    REQUIRE_FALSE(reduced.ok());
    CHECK(reduced.error().message == "ref: the worker crashed");
    CHECK(calls == 2);
}

TEST_CASE("A frame check that fails keeps the generated object as it is", "[reduce]") {
    auto needs = [](const Scene& s) -> ffc::Result<bool> { return s.objects.size() == 1 && triangles(s) >= 1; };
    Scene start = scene_of(kBusy);
    start.objects.resize(1);
    ffc::ReduceOptions options;
    int checks = 0;
    options.same_frame = [&](const Scene&, const Scene&) -> ffc::Result<bool> { return ++checks, false; };
    const Run run = reduce(start, needs, options);
    CHECK(checks == 1); // asked once: the same triangle list is not checked again
    CHECK(run.scene.objects[0].type == ObjectType::Plane);
}

TEST_CASE("Every generated object as triangles gives replay the same vertices, normals and colours, bit for bit",
          "[reduce]") {
    const char* const objects[] = {
        R"({"type": "plane", "divisions": [3, 2], "vertex_colors": "uv"})",
        R"({"type": "sphere", "slices": 7, "stacks": 5, "normals": "vertex_average", "vertex_colors": "position"})",
        R"({"type": "sphere", "normals": "face", "color": [1, 0.5, 0.25, 1]})",
        R"({"type": "cylinder", "radius": 0.3, "top_radius": 0.7, "stacks": 3, "vertex_colors": "normal"})",
        R"({"type": "cone", "slices": 5, "caps": false, "transform": [{"rotate": [30, 1, 0, 0]}]})",
        R"({"type": "torus", "rings": 5, "sides": 4, "normals": "vertex_average"})",
        R"({"type": "cube", "divisions": 2, "normals": "face", "vertex_colors": "position"})",
    };
    for (const char* text : objects) {
        CAPTURE(text);
        const Scene s = scene_of(std::string(R"({"objects": [)") + text + "]}");
        const Object tri = ffc::as_triangles(s.objects[0]);
        CHECK(tri.type == ObjectType::Triangles);
        CHECK(tri.transform == s.objects[0].transform);
        CHECK(tri.color == s.objects[0].color);
        // Through the scene file's text and back, as reduce writes it.
        auto edited = ffc::scene::with_objects(s, {tri});
        REQUIRE(edited.ok());
        const auto a = ffc::geometry::generate(s.objects[0]);
        const auto b = ffc::geometry::generate(edited->objects[0]);
        CHECK(a.positions == b.positions);
        CHECK(a.normals == b.normals);
        CHECK(a.colors == b.colors);
    }
}

TEST_CASE("A reduced scene's file text parses back to the same scene, with its description", "[reduce]") {
    const Scene s = scene_of(kBusy);
    const std::string text = ffc::scene_file_text(s, "reduced from \"busy\" by ffconform reduce");
    auto dom = ffc::json::parse(text, "small.json");
    REQUIRE(dom.ok());
    auto back = ffc::scene::parse_scene(*dom, "small.json", "x");
    REQUIRE(back.ok());
    CHECK(*back == s);
    REQUIRE(dom->find("description"));
    CHECK(dom->find("description")->text == "reduced from \"busy\" by ffconform reduce");
    CHECK(text.rfind("{\n  \"name\": \"busy\",\n  \"description\": ", 0) == 0);
}
