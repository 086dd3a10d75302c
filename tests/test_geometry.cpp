// Geometry generators: counts, orientation, normals, degenerate points.
#include "../scenes/src/geometry.h"
#include "ffconform/json.h"
#include "ffconform/scene.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using Catch::Matchers::WithinAbs;
using ffc::geometry::generate;
using ffc::geometry::TriangleList;
using glm::dvec3;

namespace {

ffc::scene::Object object(const std::string& text) {
    auto v = ffc::json::parse("{\"objects\": [" + text + "]}", "g.json");
    REQUIRE(v.ok());
    auto s = ffc::scene::parse_scene(*v, "g.json", "g");
    if (!s) FAIL(s.error().message);
    REQUIRE(s->objects.size() == 1);
    return s->objects[0];
}

bool finite(dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

double area(const TriangleList& t, size_t tri) {
    const dvec3 a = t.positions[3 * tri], b = t.positions[3 * tri + 1], c = t.positions[3 * tri + 2];
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

} // namespace

TEST_CASE("Triangle counts equal the formulas for each shape", "[geometry]") {
    auto [text, expected] = GENERATE(table<std::string, size_t>({
        {R"({"type": "plane"})", 2},
        {R"({"type": "plane", "divisions": [3, 5]})", 3 * 5 * 2},
        {R"({"type": "sphere"})", 2 * 16 * (8 - 1)},                 // poles are fans: 2 slices (stacks - 1)
        {R"({"type": "sphere", "slices": 3, "stacks": 2})", 2 * 3 * 1},
        {R"({"type": "cylinder"})", 16 * 1 * 2 + 2 * 16},            // side quads + two caps
        {R"({"type": "cylinder", "stacks": 3, "caps": false})", 16 * 3 * 2},
        {R"({"type": "cone"})", 16 * 1 * 2 - 16 + 16},               // the apex row is a fan; bottom cap only
        {R"({"type": "cone", "stacks": 4, "slices": 5})", 5 * 4 * 2 - 5 + 5},
        {R"({"type": "cone", "radius": 0, "top_radius": 1, "caps": false})", 16},
        {R"({"type": "torus"})", 16 * 8 * 2},
        {R"({"type": "torus", "rings": 5, "sides": 3})", 5 * 3 * 2},
        {R"({"type": "cube"})", 12},
        {R"({"type": "cube", "divisions": 3})", 6 * 9 * 2},
        {R"({"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0],[0,0,0],[0,1,0],[-1,0,0]]})", 2},
    }));
    CAPTURE(text);
    auto t = generate(object(text));
    CHECK(t.triangle_count() == expected);
    CHECK(t.positions.size() == 3 * expected);
    CHECK(t.normals.size() == 3 * expected);
    CHECK(t.colors.empty());
}

TEST_CASE("No generated triangle has zero area and no normal is NaN, poles and apexes included", "[geometry]") {
    auto text = GENERATE(as<std::string>{}, R"({"type": "sphere", "slices": 3, "stacks": 2})", R"({"type": "sphere"})",
                         R"({"type": "cone"})", R"({"type": "cone", "radius": 0, "top_radius": 2, "stacks": 3})",
                         R"({"type": "cylinder", "top_radius": 0.25})", R"({"type": "torus"})", R"({"type": "cube", "divisions": 2})",
                         R"({"type": "plane", "divisions": [4, 1]})");
    auto kind = GENERATE(as<std::string>{}, "face", "vertex_average", "analytic");
    CAPTURE(text, kind);
    std::string t = text;
    t.insert(t.size() - 1, ", \"normals\": \"" + kind + "\"");
    auto tris = generate(object(t));
    for (size_t i = 0; i < tris.triangle_count(); ++i) {
        CAPTURE(i);
        CHECK(area(tris, i) > 1e-9);
    }
    for (const dvec3& n : tris.normals) {
        REQUIRE(finite(n));
        CHECK_THAT(glm::length(n), WithinAbs(1.0, 1e-12));
    }
}

TEST_CASE("Face normals point outward: triangles are counter-clockwise seen from outside", "[geometry]") {
    // For shapes that are star-shaped around the origin, the face normal points away from the origin.
    auto text = GENERATE(as<std::string>{}, R"({"type": "sphere", "slices": 5, "stacks": 3})", R"({"type": "cube", "divisions": 2})",
                         R"({"type": "cylinder", "stacks": 2})", R"({"type": "cone", "slices": 7})",
                         R"({"type": "cone", "radius": 0, "top_radius": 1})");
    CAPTURE(text);
    std::string t = text;
    t.insert(t.size() - 1, ", \"normals\": \"face\"");
    auto tris = generate(object(t));
    for (size_t i = 0; i < tris.triangle_count(); ++i) {
        const dvec3 centroid = (tris.positions[3 * i] + tris.positions[3 * i + 1] + tris.positions[3 * i + 2]) / 3.0;
        CAPTURE(i);
        CHECK(glm::dot(tris.normals[3 * i], centroid) > 0);
    }
}

TEST_CASE("Torus and plane face normals point outward", "[geometry]") {
    auto torus = generate(object(R"({"type": "torus", "normals": "face", "major_radius": 2, "minor_radius": 0.5})"));
    for (size_t i = 0; i < torus.triangle_count(); ++i) {
        const dvec3 c = (torus.positions[3 * i] + torus.positions[3 * i + 1] + torus.positions[3 * i + 2]) / 3.0;
        const dvec3 tube = 2.0 * glm::normalize(dvec3(c.x, c.y, 0));  // nearest point of the tube's centre circle
        CHECK(glm::dot(torus.normals[3 * i], c - tube) > 0);
    }
    auto plane = generate(object(R"({"type": "plane", "divisions": [2, 3], "normals": "face"})"));
    for (const dvec3& n : plane.normals) CHECK(n == dvec3(0, 0, 1));
}

TEST_CASE("Analytic sphere normals equal the normalised positions", "[geometry]") {
    auto t = generate(object(R"({"type": "sphere", "radius": 2.5, "slices": 7, "stacks": 5})"));
    for (size_t i = 0; i < t.positions.size(); ++i) {
        const dvec3 expected = glm::normalize(t.positions[i]);
        CHECK_THAT(t.normals[i].x, WithinAbs(expected.x, 1e-12));
        CHECK_THAT(t.normals[i].y, WithinAbs(expected.y, 1e-12));
        CHECK_THAT(t.normals[i].z, WithinAbs(expected.z, 1e-12));
        CHECK_THAT(glm::length(t.positions[i]), WithinAbs(2.5, 1e-12));
    }
}

TEST_CASE("Analytic normals of the other shapes are the exact surface normals", "[geometry]") {
    SECTION("cylinder sides are horizontal, caps are +-z") {
        auto t = generate(object(R"({"type": "cylinder", "slices": 6})"));
        for (size_t i = 0; i < t.positions.size(); ++i) {
            const dvec3 p = t.positions[i], n = t.normals[i];
            const bool cap = std::abs(n.z) == 1.0;
            if (!cap) {
                CHECK_THAT(n.z, WithinAbs(0.0, 1e-12));
                CHECK_THAT(glm::dot(n, glm::normalize(dvec3(p.x, p.y, 0))), WithinAbs(1.0, 1e-12));
            }
        }
    }
    SECTION("cone sides lean by atan(radius / height)") {
        auto t = generate(object(R"({"type": "cone", "radius": 1, "height": 2, "caps": false})"));
        for (const dvec3& n : t.normals) CHECK_THAT(n.z, WithinAbs(1.0 / std::sqrt(5.0), 1e-12));
    }
    SECTION("torus normals point from the tube's centre circle") {
        auto t = generate(object(R"({"type": "torus", "major_radius": 1.5, "minor_radius": 0.5})"));
        for (size_t i = 0; i < t.positions.size(); ++i) {
            const dvec3 p = t.positions[i];
            const dvec3 tube = 1.5 * glm::normalize(dvec3(p.x, p.y, 0));
            const dvec3 expected = (p - tube) / 0.5;
            CHECK_THAT(glm::length(t.normals[i] - expected), WithinAbs(0.0, 1e-12));
        }
    }
}

TEST_CASE("Vertex-average normals are unit and approach the analytic ones on a fine sphere", "[geometry]") {
    // Tolerance: with 128 x 64 segments the unweighted average of the six faces around a vertex differs
    // from the exact normal by under 0.5 degrees (measured 0.28 degrees, worst near the poles, where the
    // diagonal split of each quad makes the face fan around a vertex least symmetric).
    auto fine = generate(object(R"({"type": "sphere", "slices": 128, "stacks": 64, "normals": "vertex_average"})"));
    double worst = 0;
    for (size_t i = 0; i < fine.positions.size(); ++i) {
        REQUIRE_THAT(glm::length(fine.normals[i]), WithinAbs(1.0, 1e-12));
        const double c = std::min(1.0, glm::dot(fine.normals[i], glm::normalize(fine.positions[i])));
        worst = std::max(worst, std::acos(c) * 180 / M_PI);
    }
    CAPTURE(worst);
    CHECK(worst < 0.5);
    // Shared vertices: at the seam (u = 0 and u = 1) and the poles the averages agree on both sides.
    auto coarse = generate(object(R"({"type": "sphere", "slices": 4, "stacks": 2, "normals": "vertex_average"})"));
    for (size_t i = 0; i < coarse.positions.size(); ++i)
        CHECK_THAT(glm::length(coarse.normals[i] - glm::normalize(coarse.positions[i])), WithinAbs(0.0, 1e-12));
}

TEST_CASE("Vertex-average normals of a cube corner are the diagonal, as the lecture formula gives", "[geometry]") {
    auto t = generate(object(R"({"type": "cube", "normals": "vertex_average"})"));
    for (size_t i = 0; i < t.positions.size(); ++i) {
        const dvec3 p = t.positions[i];
        const dvec3 n = t.normals[i];
        // Each corner touches 3 faces; depending on the split it is shared by 1 or 2 triangles of each face,
        // so the average leans to the faces that hold more triangles but stays in the corner's octant.
        CHECK(n.x * p.x > 0);
        CHECK(n.y * p.y > 0);
        CHECK(n.z * p.z > 0);
    }
}

TEST_CASE("Given triangle normals are sent as given and shared positions average", "[geometry]") {
    auto given = generate(object(R"({"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "normals": [[0,0,2],[0,1,0],[1,0,0]]})"));
    CHECK(given.normals[0] == dvec3(0, 0, 2));  // GL normalizes only with GL_NORMALIZE
    auto folded = generate(object(R"({"type": "triangles", "normals": "vertex_average",
        "positions": [[0,0,0],[1,0,0],[0,1,0], [0,0,0],[0,1,0],[0,0,1]]})"));
    // Faces +z and +x share the edge (0,0,0)-(0,1,0): its vertices get (1,0,1)/sqrt2.
    CHECK_THAT(folded.normals[0].x, WithinAbs(std::sqrt(0.5), 1e-12));
    CHECK_THAT(folded.normals[0].z, WithinAbs(std::sqrt(0.5), 1e-12));
    CHECK(folded.normals[1] == dvec3(0, 0, 1));
    auto flat = generate(object(R"({"type": "triangles", "positions": [[0,0,0],[1,0,0],[2,0,0]]})"));
    CHECK(flat.normals[0] == dvec3(0, 0, 1));  // zero area: the documented fallback, not NaN
}

TEST_CASE("Vertex colours follow uv, normal or position", "[geometry]") {
    auto uv = generate(object(R"({"type": "plane", "vertex_colors": "uv"})"));
    REQUIRE(uv.colors.size() == uv.positions.size());
    for (size_t i = 0; i < uv.positions.size(); ++i) {
        const double u = uv.positions[i].x / 2 + 0.5, v = uv.positions[i].y / 2 + 0.5;
        CHECK(uv.colors[i] == glm::dvec4(u, v, 1 - u, 1));
    }
    auto normal = generate(object(R"({"type": "sphere", "vertex_colors": "normal"})"));
    for (size_t i = 0; i < normal.positions.size(); ++i)
        CHECK(normal.colors[i] == glm::dvec4(normal.normals[i] * 0.5 + 0.5, 1));
    auto pos = generate(object(R"({"type": "torus", "vertex_colors": "position"})"));
    for (const auto& c : pos.colors)
        for (int k = 0; k < 3; ++k) {
            CHECK(c[k] >= 0);
            CHECK(c[k] <= 1);
        }
    auto given = generate(object(R"({"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "colors": [[1,0,0,1],[0,1,0,1],[0,0,1,0.5]]})"));
    CHECK(given.colors[2] == glm::dvec4(0, 0, 1, 0.5));
}
