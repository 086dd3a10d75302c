// `ffconform curves` end to end: the SGI-style curve checks on the built-in ramps (scenes/suites/curves),
// their exit codes, the table and the JSON document; and the double-precision model they are judged by.
#include "cli_helpers.h"

#include "curves.h"
#include "run.h"

#include "ffconform/backend.h"
#include "ffconform/case.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

using namespace ffc::test;

namespace {

// Every ramp of scenes/suites/curves and the properties each is judged on.
const std::map<std::string, std::set<std::string>> kRamps = {
    {"distance_linear", {"monotonic", "steps", "steps8", "clamp"}},
    {"distance_quadratic", {"monotonic", "steps", "steps8", "clamp"}},
    {"spot_exponent", {"monotonic", "steps", "steps8", "clamp"}},
    {"spot_angle", {"monotonic", "steps", "steps8", "clamp", "cutoff"}},
    {"shininess", {"monotonic", "steps", "steps8", "clamp"}},
    {"shininess_attenuated", {"monotonic", "steps", "steps8", "clamp"}},
};

std::string fake_backend() {
    return "osmesa:" + fixture_library("fake_osmesa");
}

// The known breaks the ramps state (scene key "expect.broken"), read by the shipped scene loader:
// ramp name -> its entries.
std::map<std::string, std::vector<ffc::KnownBreak>> known_breaks() {
    std::map<std::string, std::vector<ffc::KnownBreak>> out;
    for (const auto& entry : std::filesystem::directory_iterator(source_path("scenes/suites/curves"))) {
        auto cases = ffc::load_scene_file(entry.path().string());
        REQUIRE(cases);
        REQUIRE_FALSE(cases->empty());
        const std::string& id = cases->front().id;
        out[id.substr(0, id.find('/'))] = cases->front().expect.broken;
    }
    return out;
}

// The entry of `breaks` that names this backend and property (the first, as the curves command takes it).
std::optional<ffc::KnownBreak> known_break(const std::vector<ffc::KnownBreak>& breaks, const std::string& backend,
                                           const std::string& property) {
    auto spec = ffc::parse_backend_name(backend);
    REQUIRE(spec);
    for (const ffc::KnownBreak& b : breaks) {
        if (b.property != property) continue;
        for (const ffc::BackendPattern& p : b.backends)
            if (ffc::pattern_matches(p, *spec)) return b;
    }
    return std::nullopt;
}

} // namespace

TEST_CASE("curves judges every ramp and property: each holds, or breaks where its ramp's expect.broken says "
          "why",
          "[cli][curves]") {
    TempDir dir;
    const std::string json_file = dir / "curves.json";
    auto r =
        run_ffconform("curves --backend shim:spec --backend mesa:llvmpipe --backend shim:fast --json " + shell_quote(json_file));
    CAPTURE(r.out, r.err);
    const auto breaks = known_breaks();
    // The ramps state at least one known break (Mesa's shininess 0 under attenuation, README.md "Curve checks");
    // every one still breaks (an xfail), so the run passes.
    REQUIRE_FALSE(breaks.at("shininess_attenuated").empty());
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.rfind("ramp ", 0) == 0);
    CHECK(r.out.find("\nPASS\n") != std::string::npos);

    auto doc = read_json(json_file);
    CHECK(doc["schema"] == "ffconform-curves/1");
    CHECK(std::fabs(doc["eps"].get<double>() - (1.0 / 255 + 1.0 / 8192)) < 1e-12);
    REQUIRE(doc["backends"].size() == 3);
    CHECK(doc["backends"][0]["name"] == "shim:spec");
    CHECK(doc["backends"][1]["name"] == "mesa:llvmpipe");
    // shim:fast's table pow is monotonic and its estimates keep the steps within eps.
    CHECK(doc["backends"][2]["name"] == "shim:fast");

    std::set<std::string> ramps;
    for (const auto& ramp : doc["ramps"]) {
        const std::string name = ramp["name"];
        ramps.insert(name);
        CAPTURE(name);
        CHECK(ramp["direction"] == "non-increasing");
        CHECK(ramp["steps"].size() >= 17);
        REQUIRE(ramp["measurements"].size() == 3);
        for (const auto& m : ramp["measurements"])
            CHECK(m["rgba8"].size() == ramp["steps"].size());
        // The ramps span the 8-bit range: not all 0, not all 255.
        const auto& values = ramp["measurements"][0]["rgba8"];
        CHECK(values.front().get<int>() - values.back().get<int>() >= 128);
    }
    std::set<std::string> expected_ramps;
    for (const auto& [name, properties] : kRamps)
        expected_ramps.insert(name);
    CHECK(ramps == expected_ramps);

    // One row per ramp, backend and property; the table prints the same rows. A row is "ok", or "xfail" with
    // the reason where its ramp's data names the backend and property; nothing else.
    std::map<std::string, std::map<std::string, std::set<std::string>>> seen; // backend -> ramp -> properties
    int xfailed = 0;
    for (const auto& row : doc["results"]) {
        const std::string ramp = row["ramp"], backend = row["backend"], property = row["property"];
        CAPTURE(ramp, backend, property, row.dump());
        seen[backend][ramp].insert(property);
        CHECK(r.out.find(row["message"].get<std::string>()) != std::string::npos);
        const auto known = known_break(breaks.at(ramp), backend, property);
        if (!known) {
            CHECK(row["status"] == "ok");
            CHECK(row["message"] == "ok");
            continue;
        }
        ++xfailed;
        CHECK(row["status"] == "xfail");
        CHECK(row["ok"] == true);
        CHECK(row["expect"]["key"] == known->key);
        CHECK(row["expect"]["why"] == known->why);
        CHECK(row["step"].get<int>() >= 1);
        CHECK(row["broken_steps"].get<int>() >= 1);
        const std::string message = row["message"];
        CHECK(message.rfind("xfail: broken at step ", 0) == 0);
        CHECK(message.find(known->why) != std::string::npos);
    }
    for (const char* backend : {"shim:spec", "mesa:llvmpipe", "shim:fast"}) {
        CAPTURE(backend);
        CHECK(seen[backend] == kRamps);
    }
    CHECK(xfailed > 0);
    CHECK(doc["summary"]["broken"] == 0);
    CHECK(doc["summary"]["xpass"] == 0);
    CHECK(doc["summary"]["xfail"] == xfailed);
    CHECK(doc["summary"]["exit_code"] == 0);
}

namespace {

// A copy of the `shininess` ramp (every property holds on every backend) with `expect` added.
std::string shininess_ramp_with(const TempDir& dir, const std::string& expect) {
    std::string text = read_text(source_path("scenes/suites/curves/shininess.json"));
    const std::string anchor = "\"objects\":";
    const auto at = text.find(anchor);
    REQUIRE(at != std::string::npos);
    text.insert(at, "\"expect\": " + expect + ",\n  ");
    const std::string path = dir / "shininess.json";
    std::ofstream(path) << text;
    return path;
}

} // namespace

TEST_CASE("a known break that no longer breaks is an xpass: curves fails and asks for the ramp's expect to be "
          "updated",
          "[cli][curves]") {
    TempDir dir;
    const std::string ramp = shininess_ramp_with(
        dir, R"({"broken": [{"backends": ["shim:*"], "property": "steps", "why": "a stale claim"}]})");
    auto r = run_ffconform("curves " + shell_quote(ramp) + " --backend shim:spec --json " + shell_quote(dir / "c.json"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.out.find("\nFAILURE\n") != std::string::npos);
    auto doc = read_json(dir / "c.json");
    std::map<std::string, nlohmann::json> rows;
    for (const auto& row : doc["results"])
        rows[row["property"]] = row;
    CHECK(rows["steps"]["status"] == "xpass");
    CHECK(rows["steps"]["ok"] == false);
    CHECK(rows["steps"]["message"] == "xpass: holds, but expect.broken[0] says shim:spec breaks it (\"a stale "
                                      "claim\"); update the ramp's expect");
    CHECK(rows["steps8"]["status"] == "ok"); // the entry names steps only
    CHECK(doc["summary"]["xpass"] == 1);
    CHECK(doc["summary"]["exit_code"] == 1);
}

TEST_CASE("curves refuses a known break of a property the ramp is not judged on, or of an unknown backend, "
          "naming where",
          "[cli][curves]") {
    TempDir dir;
    SECTION("property") {
        const std::string ramp = shininess_ramp_with(
            dir, R"({"broken": [{"backends": ["mesa:*"], "property": "cutoff", "why": "no cone here"}]})");
        auto r = run_ffconform("curves " + shell_quote(ramp) + " --backend shim:spec");
        CAPTURE(r.out, r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.out.empty());
        CHECK(r.err.rfind("ffconform: " + ramp + ":", 0) == 0);
        CHECK(r.err.find(": error: expect.broken[0].property: \"cutoff\" is not a property ramp \"shininess\" is "
                         "judged on; expected one of monotonic, steps, steps8, clamp") != std::string::npos);
    }
    SECTION("backend") {
        const std::string ramp = shininess_ramp_with(
            dir, R"({"broken": [{"backends": ["mesa:nope"], "property": "steps", "why": "a typo"}]})");
        auto r = run_ffconform("curves " + shell_quote(ramp) + " --backend shim:spec");
        CAPTURE(r.out, r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("expect.broken[0].backends[0]") != std::string::npos);
    }
    SECTION("shape") {
        const std::string ramp =
            shininess_ramp_with(dir, R"({"broken": [{"backends": ["mesa:*"], "property": "steps"}]})");
        auto r = run_ffconform("curves " + shell_quote(ramp) + " --backend shim:spec");
        CAPTURE(r.out, r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("expect.broken[0]: missing key \"why\"") != std::string::npos);
    }
}

TEST_CASE("curves exits 0 when every property holds, and prints one table row per ramp, backend and property",
          "[cli][curves]") {
    const std::string ramp = shell_quote(source_path("scenes/suites/curves/spot-angle.json"));
    auto r = run_ffconform("curves " + ramp + " --backend mesa:llvmpipe --backend shim:llvmpipe");
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* backend : {"mesa:llvmpipe", "shim:llvmpipe"})
        for (const char* property : {"monotonic", "steps", "steps8", "clamp", "cutoff"}) {
            CAPTURE(backend, property);
            const std::string row =
                std::string(backend) + "  " + (std::string(property) + "          ").substr(0, 9);
            CHECK(r.out.find("spot_angle  " + row + "  ok\n") != std::string::npos);
        }
    CHECK(r.out.find("\nPASS\n") != std::string::npos);
}

TEST_CASE("curves catches a backend that does not light: every step flat where the model falls",
          "[cli][curves]") {
    TempDir dir;
    const std::string ramp = shell_quote(source_path("scenes/suites/curves/spot-angle.json"));
    auto r = run_ffconform("curves " + ramp + " --backend " + fake_backend() + " --json " +
                           shell_quote(dir / "c.json"));
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 1);
    auto doc = read_json(dir / "c.json");
    std::map<std::string, std::string> status;
    for (const auto& row : doc["results"])
        status[row["property"]] = row["status"];
    // Black everywhere: never rises, stays in [0, 1], is 0 beyond the cone; its steps are not the model's.
    CHECK(status["monotonic"] == "ok");
    CHECK(status["clamp"] != "broken");
    CHECK(status["cutoff"] == "ok");
    CHECK(status["steps8"] == "broken");
}

TEST_CASE("curves exits 2 on a bad backend name or a scene the model does not cover", "[cli][curves]") {
    auto bad_backend = run_ffconform("curves --backend nope");
    CAPTURE(bad_backend.err);
    CHECK(bad_backend.exit_code == 2);
    CHECK(bad_backend.out.empty());

    // The default suite's spot scene has two sweep axes and a 48x48 plane: not a ramp.
    auto not_a_ramp = run_ffconform("curves " + shell_quote(source_path("scenes/suites/default/spot.json")));
    CAPTURE(not_a_ramp.err);
    CHECK(not_a_ramp.exit_code == 2);
    CHECK(not_a_ramp.err.find("one sweep axis") != std::string::npos);
}

TEST_CASE("the curve model is the spec's equation in double precision", "[curves][model]") {
    const double a = 0.3420201433256687, c = 0.9396926207859084; // sin, cos 20 degrees
    const std::string light =
        "{\"position\": [0, 0, 2, 1], \"linear_attenuation\": 0.5, \"spot_cutoff\": 30, "
        "\"spot_exponent\": 4, \"spot_direction\": [" +
        std::to_string(a) + ", 0, " + std::to_string(-c) + "]}";
    auto typed = [](const std::string& text) {
        auto cases = ffc::load_scene_text(text, "model-test");
        REQUIRE(cases);
        return *cases->at(0).scene;
    };
    auto scene = [&](const std::string& light_json) {
        return typed("{\"lighting\": true, \"lights\": [" + light_json +
                     "], \"light_model\": {\"ambient\": [0.1, 0.2, 0.3, 1]}, "
                     "\"objects\": [{\"type\": \"plane\", \"size\": [1e-05, 1e-05]}]}");
    };
    auto inside = ffc::curve_model(scene(light));
    REQUIRE(inside);
    // ambient 0.2 * 0.1 + att 1/(1 + 0.5 * 2) * cos(20)^4 * diffuse 0.8 * n.L 1 (default material, light 0)
    const double spot = std::pow(c, 4); // the direction is printed to 6 digits: good to about 1e-6
    CHECK(std::fabs(inside->rgba[0] - (0.02 + 0.5 * spot * 0.8)) < 1e-5);
    CHECK(std::fabs(inside->rgba[2] - (0.06 + 0.5 * spot * 0.8)) < 1e-5);
    CHECK(inside->rgba[3] == 1.0);
    CHECK_FALSE(inside->outside_cone);

    auto outside =
        ffc::curve_model(scene("{\"position\": [0, 0, 2, 1], \"spot_cutoff\": 10, \"spot_direction\": [" +
                               std::to_string(a) + ", 0, " + std::to_string(-c) + "]}"));
    REQUIRE(outside);
    CHECK(outside->outside_cone);
    CHECK(std::fabs(outside->rgba[0] - 0.02) < 1e-12); // ambient only

    auto clamped = ffc::curve_model(scene("{\"position\": [0, 0, 1, 1], \"diffuse\": [4, 4, 4, 1]}"));
    REQUIRE(clamped);
    CHECK(clamped->rgba[0] == 1.0);

    auto unsupported = ffc::curve_model(typed("{\"lighting\": true, \"lights\": [{}], \"color_material\": {}, "
                                              "\"objects\": [{\"type\": \"plane\"}]}"));
    REQUIRE_FALSE(unsupported);
    CHECK(unsupported.error().message.find("color_material") != std::string::npos);
}
