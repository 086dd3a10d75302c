// The coverage table (coverage.h): which rows a case exercises, and that a parameter counts only
// where it can change the image.
#include "ffconform/case.h"
#include "ffconform/coverage.h"
#include "ffconform/knife_edge.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

namespace {

// The rows a one-case scene exercises, as "parameter = class" strings.
std::set<std::string> rows_of(const std::string& scene) {
    auto cases = ffc::load_scene_text(scene, "coverage-test");
    if (!cases) FAIL(cases.error().message);
    REQUIRE(cases->size() == 1);
    auto exercised = ffc::classes_exercised(*(*cases)[0].scene);
    REQUIRE(exercised);
    std::set<std::string> out;
    for (std::size_t i : *exercised) {
        const auto& row = ffc::coverage_classes().at(i);
        out.insert(row.parameter + " = " + row.value_class);
    }
    return out;
}

} // namespace

TEST_CASE("the coverage table has one row per parameter and class, none repeated", "[coverage]") {
    const auto& rows = ffc::coverage_classes();
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& r : rows) CHECK(seen.insert({r.parameter, r.value_class}).second);
    // 8 lights x 29 rows, and the rest: lighting 2, shade 3, normalize 2, rescale 2, light model 9,
    // specular model 2, materials 2 x 15, colour material 16; call-order probes: 19 calls and 6 places;
    // evaluators: vertex 2, normal 3, colour 2; lines and points: primitive 5, line width 3, line stipple 3, point
    // size 3; clip planes 3, scissor 2; raster position and bitmaps: 2 more stated calls, polygon mode 1 more;
    // fog 4; alpha test 9 and its ref 3, polygon stipple 2; polygon mode front 3, back 3, polygon offset 3;
    // blending: blend 2, equation 5, constant colour 2; texturing (issue 19): image 5, format 6, minification 6,
    // magnification 2, wrap 3, environment 5, mipmaps 2, level of detail 4, coordinates 5.
    CHECK(rows.size() == 8 * 29 + 2 + 3 + 2 + 2 + 9 + 2 + 30 + 16 + 19 + 6 + 2 + 3 + 2 + 5 + 3 + 3 + 3 + 3 + 2 + 2 + 4 + 9 + 3 + 2 +
                         3 + 3 + 3 + 2 + 5 + 2 + 5 + 6 + 6 + 2 + 3 + 5 + 2 + 4 + 5);
}

TEST_CASE("an object drawn as lines counts its primitive width and stipple and not the point size", "[coverage]") {
    const auto rows = rows_of(R"({"line_width": 2.5, "point_size": 3, "line_stipple": {"factor": 2},
        "objects": [{"type": "cube", "primitive": "line_loop"}, {"type": "cube"}]})");
    CHECK(rows.count("primitive = line_loop"));
    CHECK(rows.count("primitive = triangles"));
    CHECK(rows.count("line_width = non-integer >1"));
    CHECK(rows.count("line_stipple = factor >1"));
    CHECK_FALSE(rows.count("point_size = integer >1")); // no object is drawn as points
}

TEST_CASE("a spot light's boundary values land in their classes", "[coverage]") {
    const auto rows = rows_of(R"({"lighting": true, "lights": [{"index": 5, "position": [0, 0, 1, 1],
        "spot_cutoff": 90, "spot_exponent": 128, "constant_attenuation": 0, "linear_attenuation": 1,
        "diffuse": [2, 0, 0, 1]}], "material": {"front": {"shininess": 128}}})");
    CHECK(rows.count("GL_LIGHT5 = enabled"));
    CHECK(rows.count("GL_LIGHT5.spot_cutoff = 90"));
    CHECK(rows.count("GL_LIGHT5.spot_exponent = 128"));
    CHECK(rows.count("GL_LIGHT5.spot_direction = (0,0,-1)"));
    CHECK(rows.count("GL_LIGHT5.constant_attenuation = 0"));
    CHECK(rows.count("GL_LIGHT5.linear_attenuation = >0"));
    CHECK(rows.count("GL_LIGHT5.quadratic_attenuation = 0"));
    CHECK(rows.count("GL_LIGHT5.diffuse = >=1"));
    CHECK(rows.count("GL_LIGHT5.ambient = 0"));
    CHECK(rows.count("material.front.shininess = 128"));
    CHECK(rows.count("material.front.diffuse = (0,1)")); // GL's 0.8
    CHECK_FALSE(rows.count("GL_LIGHT0 = enabled"));      // only listed lights are enabled
}

TEST_CASE("parameters that cannot change the image are not counted", "[coverage]") {
    // A directional light ignores attenuation but not its spot cone (measured on llvmpipe and softpipe: a
    // directional light at cutoff 10 aimed away lights a plane at the ambient term only, 10 of 255, where
    // cutoff 180 gives 214; docs/mesa-facts.md, "Directional spotlights"); cutoff 180 makes exponent and
    // direction moot; the back material needs two-sided lighting; nothing but lighting and shading counts unlit.
    const auto directional = rows_of(R"({"lighting": true, "lights": [{"position": [0, 0, 1, 0],
        "spot_cutoff": 10, "spot_exponent": 5, "linear_attenuation": 1}]})");
    CHECK(directional.count("GL_LIGHT0.position = w=0 (directional)"));
    CHECK(directional.count("GL_LIGHT0.spot_cutoff = (0,90)"));
    CHECK(directional.count("GL_LIGHT0.spot_exponent = (0,128)"));
    for (const auto& r : directional) {
        CHECK(r.find("attenuation") == std::string::npos);
        CHECK(r.find("material.back") == std::string::npos);
    }
    const auto directional_no_spot = rows_of(R"({"lighting": true, "lights": [{"position": [0, 0, 1, 0]}]})");
    for (const auto& r : directional_no_spot) CHECK(r.find("spot_") == std::string::npos);
    const auto no_spot = rows_of(R"({"lighting": true, "lights": [{"position": [0, 0, 1, 1], "spot_exponent": 5}]})");
    CHECK(no_spot.count("GL_LIGHT0.spot_cutoff = 180 (no spot)"));
    CHECK_FALSE(no_spot.count("GL_LIGHT0.spot_exponent = (0,128)"));
    const auto two_side = rows_of(R"({"lighting": true, "light_model": {"two_side": true},
        "material": {"back": {"emission": [0.5, 0, 0, 1]}}})");
    CHECK(two_side.count("material.back.emission = (0,1)"));
    const auto unlit = rows_of(R"({"shade_model": "flat", "lights": [{"position": [0, 0, 1, 1]}]})");
    CHECK(unlit == std::set<std::string>{"lighting = off", "shade_model = flat", "clip_planes = 0", "scissor = off",
                                         "fog = off", "alpha_test = off", "polygon_stipple = off",
                                         "polygon mode front = fill", "polygon mode back = fill", "polygon offset = off",
                                         "blend = off", "texture = off"});
}

TEST_CASE("the colour control counts only where a texture is on, and a texture counts its state", "[coverage]") {
    // Issue 19: without a texture the sum of the primary and secondary colours is the single colour's, so a
    // color_control case that renders the same under both settings must not count as covering either.
    const auto untextured = rows_of(R"({"lighting": true, "light_model": {"color_control": "separate_specular_color"}})");
    for (const auto& r : untextured) CHECK(r.find("color_control") == std::string::npos);
    const auto textured = rows_of(R"({"lighting": true, "light_model": {"color_control": "separate_specular_color"},
        "objects": [{"type": "sphere"}],
        "texture": {"image": {"pattern": "noise"}, "format": "luminance", "mipmaps": true, "min_filter": "linear_mipmap_nearest",
                    "wrap_t": "clamp", "env": "decal", "lod_bias": 0.5, "gen_s": {"mode": "eye_linear", "plane": [1, 0, 0, 0]}}})");
    for (const char* r : {"light_model.color_control = separate_specular_color", "texture = noise",
                          "texture.format = luminance", "texture.min_filter = linear_mipmap_nearest",
                          "texture.mag_filter = linear", "texture.wrap = repeat", "texture.wrap = clamp",
                          "texture.env = decal", "texture.mipmaps = on", "texture.lod = bias",
                          "texture.coordinates = eye_linear"}) { // (and t the object's own, below)
        CAPTURE(r);
        CHECK(textured.count(r));
    }
    CHECK(textured.count("texture.coordinates = object's")); // t is the object's own, s generated
}

TEST_CASE("the knife-edge mask case marks the triangles at a spot's cone edge and nothing unlit", "[knife-edge]") {
    auto cases = ffc::load_scene_text(R"({"name": "ke", "size": [32, 32], "lighting": true,
        "projection": [{"frustum": [-0.5, 0.5, -0.5, 0.5, 1, 10]}], "modelview": [{"translate": [0, 0, -2.2]}],
        "lights": [{"position": [0, 0, 1, 1], "spot_cutoff": 45, "space": "camera"}],
        "objects": [{"type": "plane", "size": [3, 3], "divisions": [12, 12], "transform": [{"scale": [1, 1, 1]}]}]})",
                                      "knife-edge-test");
    REQUIRE(cases);
    auto mask = ffc::knife_edge_case(*(*cases)[0].scene);
    REQUIRE(mask);
    auto mask_cases = ffc::load_scene_text(ffc::scene::canonical_text(*mask), "mask");
    REQUIRE(mask_cases); // a valid scene
    const ffc::scene::Scene& m = *mask;
    CHECK_FALSE(m.lighting);
    REQUIRE(m.objects.size() == 1);
    CHECK(m.objects[0].type == ffc::scene::ObjectType::Triangles);
    CHECK(m.objects[0].transform == (*cases)[0].scene->objects[0].transform); // the object's own transform
    // In eye space the light is 1 above the plane's centre, so the 45-degree cone edge passes through the
    // grid vertices at radius 1 ((+-1, 0), (0, +-1) on the 0.25 grid): some triangles are marked, most not.
    const std::size_t white = std::size_t(std::count(m.objects[0].colors.begin(), m.objects[0].colors.end(),
                                                     ffc::scene::Vec4{1, 1, 1, 1}));
    const std::size_t black = std::size_t(std::count(m.objects[0].colors.begin(), m.objects[0].colors.end(),
                                                     ffc::scene::Vec4{0, 0, 0, 1}));
    CHECK(white > 0);
    CHECK(black > white);
    CHECK((white + black) == 12 * 12 * 2 * 3);

    auto unlit = ffc::load_scene_text(R"({"name": "u", "objects": [{"type": "plane"}]})", "unlit-test");
    REQUIRE(unlit);
    CHECK_FALSE(ffc::knife_edge_case(*(*unlit)[0].scene));
}

TEST_CASE("with specular_model phong the knife edge is r.v, and the mask case is plain GL", "[knife-edge]") {
    // n = (sin -22.5deg, 0, cos 22.5deg), l = (1, 0, 1)/sqrt 2: n.l = 0.383 > 0 and r = 2(n.l)n - l has r.z = 0,
    // so the Phong reflection model's r.v = 0 sits on its threshold, while n.h = 0.707 does not.
    const std::string n = "[-0.38268343236508977, 0, 0.92387953251128676]";
    auto scene = [&](const char* model) {
        return std::string(R"({"name": "ke", "lighting": true, "specular_model": ")") + model +
               R"(", "lights": [{"position": [0.70710678118654752, 0, 0.70710678118654752, 0]}],
               "objects": [{"type": "triangles", "positions": [[0, 0, -2], [1, 0, -2], [0, 1, -2]],
               "normals": [)" + n + ", " + n + ", " + n + "]}]}";
    };
    for (const char* model : {"phong", "blinn"}) {
        CAPTURE(model);
        auto cases = ffc::load_scene_text(scene(model), "knife-edge-specular");
        REQUIRE(cases);
        auto mask = ffc::knife_edge_case(*(*cases)[0].scene);
        REQUIRE(mask);
        const std::string text = ffc::scene::canonical_text(*mask);
        CHECK(text.find("specular_model") == std::string::npos); // the mask needs no extension to render
        CHECK((text.find("[1,1,1,1]") != std::string::npos) == (std::string(model) == "phong"));
    }
}

// Release builds only: it checks that two ways give the same scene, not memory; the text's way under the sanitizers
// took 18 s (knife_edge_case itself runs there in the other knife-edge tests and every lit suite case).
#ifndef FFCONFORM_SANITIZED
TEST_CASE("the knife-edge mask scene is the case with each lighting and colour key put back to its default, and "
          "its objects replaced, on every scene file of the suites",
          "[knife-edge]") {
    // knife_edge_case sets the fields directly; the scene's text says what putting a key back means (with_default
    // removes it from the text, with_objects goes through the parser). Both must give the same scene, and the one
    // a worker receives is its canonical text read back.
    std::size_t masks = 0;
    for (const auto& entry :
         std::filesystem::recursive_directory_iterator(std::string(FFCONFORM_SOURCE_DIR) + "/scenes/suites")) {
        if (entry.path().extension() != ".json") continue;
        auto cases = ffc::load_scene_file(entry.path().string());
        if (!cases) FAIL(cases.error().message);
        // The first and the last case of each file: a file's cases differ only in its sweep's values, and the
        // text's way is slow (every reset a trip through the whole scene's text; 11 s for every case).
        for (std::size_t k = 0; k < cases->size(); k += std::max<std::size_t>(1, cases->size() - 1)) {
            const ffc::Case& c = (*cases)[k];
            CAPTURE(c.id);
            const auto mask = ffc::knife_edge_case(*c.scene);
            if (!mask) continue;
            ++masks;
            ffc::scene::Scene by_text = *c.scene;
            for (const char* key : {"lighting", "lights", "light_model", "material", "color_material", "normalize",
                                    "rescale_normal", "shade_model", "specular_model", "color", "clear_color",
                                    "tolerance", "fog", "texture"}) {
                auto reset = ffc::scene::with_default(by_text, key);
                if (!reset) FAIL(reset.error().message);
                by_text = std::move(*reset);
            }
            auto expected = ffc::scene::with_objects(by_text, mask->objects);
            if (!expected) FAIL(expected.error().message);
            CHECK(*mask == *expected);
            auto received = ffc::scene::parse_canonical(ffc::scene::canonical_text(*mask));
            if (!received) FAIL(received.error().message);
            CHECK(*received == *mask);
        }
    }
    CHECK(masks >= 100); // the lit ones
}
#endif

// Issue 17: user clip planes count lit or unlit.
TEST_CASE("clip planes land in their count class whether the case is lit or not", "[coverage]") {
    CHECK(rows_of(R"({"clip_planes": [{"equation": [1, 0, 0, 0]}]})").count("clip_planes = 1"));
    CHECK(rows_of(R"({"lighting": true, "clip_planes": [{"equation": [1, 0, 0, 0]}, {"equation": [0, 1, 0, 0]}]})")
              .count("clip_planes = >1"));
    CHECK(rows_of(R"({"lighting": true})").count("clip_planes = 0"));
}

TEST_CASE("a scissor box counts as scissor on whether the case is lit or not", "[coverage]") {
    CHECK(rows_of(R"({"scissor": [0, 0, 8, 8]})").count("scissor = on"));
    CHECK(rows_of(R"({"lighting": true})").count("scissor = off"));
}

TEST_CASE("A fogged case counts under its fog mode whether it is lit or not", "[coverage]") {
    CHECK(rows_of(R"({"fog": {"mode": "linear", "start": 1, "end": 5}})").count("fog = linear"));
    CHECK(rows_of(R"({"lighting": true, "fog": {"mode": "exp2"}})").count("fog = exp2"));
    CHECK(rows_of(R"({"fog": {}})").count("fog = exp"));
    CHECK(rows_of(R"({"lighting": true})").count("fog = off"));
}

TEST_CASE("An alpha test counts by its function and ref and a stipple as on whether the case is lit or not", "[coverage]") {
    const auto rows = rows_of(R"({"alpha_test": {"func": "equal", "ref": 1.5}, "polygon_stipple": "zero"})");
    CHECK(rows.count("alpha_test = equal"));
    CHECK(rows.count("alpha_test.ref = >1"));
    CHECK(rows.count("polygon_stipple = on"));
    CHECK(rows_of(R"({"alpha_test": {"ref": -0.5}})").count("alpha_test.ref = <0"));
    CHECK(rows_of(R"({"alpha_test": {}})").count("alpha_test = always"));
    CHECK(rows_of(R"({"alpha_test": {}})").count("alpha_test.ref = [0,1]"));
    CHECK(rows_of(R"({"lighting": true})").count("alpha_test = off"));
    CHECK(rows_of(R"({"lighting": true})").count("polygon_stipple = off"));
}

TEST_CASE("A blended case counts its equation and whether a factor reads the constant colour", "[coverage]") {
    const auto rows = rows_of(R"({"blend": {"src": "constant_alpha", "dst": "one", "equation": "max"}})");
    CHECK(rows.count("blend = on"));
    CHECK(rows.count("blend.equation = max"));
    CHECK(rows.count("blend.constant_color = yes"));
    const auto plain = rows_of(R"({"blend": {"src": "src_alpha", "dst": "one_minus_src_alpha"}})");
    CHECK(plain.count("blend.equation = add"));
    CHECK(plain.count("blend.constant_color = no"));
}
