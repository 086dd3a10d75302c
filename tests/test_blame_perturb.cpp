// Blame end to end: `ffconform run` against the planted perturbations (tests/fixtures/perturb_osmesa.c: the real
// Mesa with one parameter changed), where the cause is known, so blame's top entry must name it; and the flags
// (--no-blame, --blame-limit) and reports (report.json, junit.xml) of such runs.
#include "ffconform/blame.h"

#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <string>
#include <tuple>

using namespace ffc::test;

namespace {

// `run` of one scene file (or suite with a filter) against the perturbation `perturb`; the report's folder in `dir`.
CommandResult run_perturbed(const std::string& perturb, const std::string& inputs, const TempDir& dir,
                            const std::string& extra = "") {
    return run_ffconform("run " + inputs + " --ref mesa:llvmpipe --test osmesa:" +
                             shell_quote(fixture_library("perturb_osmesa")) + " --no-cache --no-knife-edge --out " +
                             shell_quote(dir / "out") + " " + extra,
                         "FFCONFORM_PERTURB=" + perturb);
}

std::string blame_scene(const std::string& name) { return shell_quote(source_path("tests/data/blame/" + name + ".json")); }

// Every blamed case's entries: shares in 0..1 summing to 1, sorted by share, terms the report names.
void check_entries(const nlohmann::json& report) {
    for (const auto& c : report["cases"]) {
        if (c["blame"].is_null()) continue;
        CAPTURE(c["id"].get<std::string>());
        double sum = 0, previous = 1;
        for (const auto& e : c["blame"]) {
            const double share = e["share"].get<double>();
            CHECK(share >= 0.0);
            CHECK(share <= 1.0);
            CHECK(share <= previous);
            CHECK(e["max_abs"].get<double>() >= 0.0);
            previous = share;
            sum += share;
        }
        CHECK_THAT(sum, Catch::Matchers::WithinAbs(1.0, 1e-9));
    }
}

} // namespace
// The planted perturbations: each changes one parameter of one light (or of the material, or the normals), and
// blame's top entry must name that light and term. normal_sign flips the normals' z: n.L turns negative where it
// was positive, so the diffuse term changes (the scene has no specular, the only other term that reads the
// normal; ambient, emission, the spot and attenuation factors do not).
TEST_CASE("run against a planted perturbation fails, and blame's top entry names the perturbed light and term",
          "[blame][perturb]") {
    using Row = std::tuple<std::string, std::string, int, std::string>;
    auto [perturb, inputs, light, term] = GENERATE(table<std::string, std::string, int, std::string>({
        Row{"spot_cutoff:1", blame_scene("spot"), 1, "spot"},
        Row{"linear_attenuation:1", blame_scene("attenuation"), 1, "attenuation"},
        Row{"shininess", blame_scene("shininess"), 0, "specular"},
        Row{"normal_sign", blame_scene("normal") + " --filter 'blame-normal/diffuse=0.7*'", 0, "diffuse"},
        // A spotlight's normals flipped: its diffuse term changes, not its cone (the factors are measured on a probe
        // that reads no normal).
        Row{"normal_sign", blame_scene("spot"), 1, "diffuse"},
        // Colour material feeding the specular colour: the term is still the light's specular (edits are on the
        // light side, so the vertex colour keeps feeding the material).
        Row{"shininess", "default --filter 'color_material_faces/face=front,mode=specular'", 0, "specular"},
        // Per-pixel lighting (GLSL on Mesa): the same scene edits, the factors as ratios of per-pixel renders.
        Row{"linear_attenuation", "default --filter 'phong_lights/spot_cutoff=25'", 0, "attenuation"},
    }));
    CAPTURE(perturb, inputs);
    TempDir dir;
    auto r = run_perturbed(perturb, inputs, dir);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 1);
    const auto report = read_json(dir / "out/report.json");
    REQUIRE(report["cases"].size() == 1);
    const auto& c = report["cases"][0];
    CHECK(c["status"] == "fail");
    REQUIRE(c["blame"].is_array());
    REQUIRE(!c["blame"].empty());
    CHECK(c["blame"][0]["light"] == light);
    CHECK(c["blame"][0]["term"] == term);
    CHECK(c["blame"][0]["share"].get<double>() > 0.5);
    check_entries(report);
    const std::string named = "GL_LIGHT" + std::to_string(light) + " " + term + ": ";
    CHECK(r.out.find(named) != std::string::npos);
}

TEST_CASE("where a clamp hides the term (one side saturates), blame says clamped rather than guessing",
          "[blame][perturb]") {
    TempDir dir;
    auto r = run_perturbed("normal_sign", blame_scene("clamped"), dir);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 1);
    const auto report = read_json(dir / "out/report.json");
    const auto& blame = report["cases"][0]["blame"];
    REQUIRE(blame.is_array());
    CHECK(blame[0]["term"] == "clamped");
    CHECK(blame[0]["light"].is_null());
    check_entries(report);
}

TEST_CASE("an unlit case's error is all raster", "[blame][perturb]") {
    TempDir dir;
    // softpipe's fill rule and interpolation differ from llvmpipe's; with no lighting nothing else can.
    auto r = run_ffconform("run default --filter 'unlit/*' --ref mesa:llvmpipe --test mesa:softpipe --no-cache "
                           "--no-knife-edge --out " + shell_quote(dir / "out"));
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 1);
    const auto report = read_json(dir / "out/report.json");
    int blamed = 0;
    for (const auto& c : report["cases"]) {
        if (c["status"] != "fail") continue;
        REQUIRE(c["blame"].size() == 1);
        CHECK(c["blame"][0] == nlohmann::json{{"light", nullptr}, {"term", "raster"}, {"share", 1.0},
                                              {"max_abs", c["blame"][0]["max_abs"]}});
        ++blamed;
    }
    CHECK(blamed > 0);
}

TEST_CASE("run with --no-blame writes blame null, and with --blame-limit 1 blames only the worst failing case, its "
          "reports valid",
          "[blame][perturb]") {
    SECTION("--no-blame") {
        TempDir dir;
        auto r = run_perturbed("normal_sign", blame_scene("normal"), dir, "--no-blame");
        INFO(r.out << r.err);
        REQUIRE(r.exit_code == 1);
        const auto report = read_json(dir / "out/report.json");
        REQUIRE(report["cases"].size() == 2);
        for (const auto& c : report["cases"]) CHECK(c["blame"].is_null());
        CHECK(r.out.find("% of the error") == std::string::npos);
    }
    SECTION("--blame-limit 1") {
        TempDir dir;
        auto r = run_perturbed("normal_sign", blame_scene("normal"), dir, "--blame-limit 1");
        INFO(r.out << r.err);
        REQUIRE(r.exit_code == 1);
        const auto report = read_json(dir / "out/report.json");
        REQUIRE(report["cases"].size() == 2);
        // The stronger light makes the larger error: diffuse 0.7 is the worst case.
        for (const auto& c : report["cases"]) {
            CAPTURE(c["id"].get<std::string>());
            CHECK(c["status"] == "fail");
            CHECK(c["blame"].is_null() == (c["id"] == "blame-normal/diffuse=0.3:0.3:0.3:1"));
        }
        check_entries(report);
        auto valid = validate_report_json(dir / "out/report.json");
        INFO(valid.out << valid.err);
        CHECK(valid.exit_code == 0);
        auto junit_valid = validate_junit_xml(dir / "out/junit.xml");
        INFO(junit_valid.out << junit_valid.err);
        CHECK(junit_valid.exit_code == 0);
        const std::string junit = read_text(dir / "out/junit.xml");
        CHECK(junit.find("GL_LIGHT0 diffuse: 100% of the error") != std::string::npos);
    }
}

TEST_CASE("the perturbation library without FFCONFORM_PERTURB is Mesa: every pixel equal, nothing blamed",
          "[blame][perturb]") {
    TempDir dir;
    auto r = run_perturbed("", blame_scene("spot") + " " + blame_scene("shininess"), dir);
    INFO(r.out << r.err);
    CHECK(r.exit_code == 0);
    const auto report = read_json(dir / "out/report.json");
    for (const auto& c : report["cases"]) {
        CHECK(c["status"] == "pass");
        CHECK(c["blame"].is_null());
    }
}

TEST_CASE("the perturbation library refuses a parameter it does not know, naming the ones it does, and the run exits 3", "[blame][perturb]") {
    TempDir dir;
    auto r = run_perturbed("spot_cuttof:1", blame_scene("spot"), dir);
    CHECK(r.exit_code == 3); // the backend cannot start
    CHECK(r.err.find("FFCONFORM_PERTURB=spot_cuttof:1: error: no such parameter; expected spot_cutoff[:L]") !=
          std::string::npos);
}

TEST_CASE("blame is deterministic: the same run twice gives the same entries, bit for bit", "[blame][perturb]") {
    // Two lights share this error (the flipped normals darken both diffuse terms), so the shares are not trivial.
    TempDir first, second;
    auto a = run_perturbed("normal_sign", blame_scene("spot"), first, "-j 2");
    auto b = run_perturbed("normal_sign", blame_scene("spot"), second, "-j 1");
    INFO(a.out << a.err << b.out << b.err);
    REQUIRE(a.exit_code == 1);
    REQUIRE(b.exit_code == 1);
    const auto blame_a = read_json(first / "out/report.json")["cases"][0]["blame"];
    const auto blame_b = read_json(second / "out/report.json")["cases"][0]["blame"];
    REQUIRE(blame_a.size() == 2);
    CHECK(blame_a == blame_b);
    CHECK(blame_a[0]["light"] == 1);
    CHECK(blame_a[1]["light"] == 0);
}

TEST_CASE("blame_case through the library, as reduce and fuzz call it, names the planted light and term, and a case "
          "whose frames agree is raster with max_abs 0",
          "[blame][perturb]") {
    auto cases = ffc::load_scene_file(source_path("tests/data/blame/spot.json"));
    REQUIRE(cases);
    REQUIRE(cases->size() == 1);
    const std::string names[2] = {"mesa:llvmpipe", "osmesa:" + fixture_library("perturb_osmesa")};
    ffc::Side sides[2];
    for (int s = 0; s < 2; ++s) {
        sides[s].label = s == 0 ? "ref" : "test";
        auto spec = ffc::parse_backend_name(names[s]);
        REQUIRE(spec);
        sides[s].spec = *spec;
        sides[s].workers.push_back(std::make_unique<ffc::Worker>());
    }
    ffc::EvaluateOptions evaluate;
    evaluate.executable = FFCONFORM_EXECUTABLE;
    const char* perturb = GENERATE("spot_cutoff:1", "");
    CAPTURE(perturb);
    ::setenv("FFCONFORM_PERTURB", perturb, 1); // the workers, started by blame_case, inherit it
    auto entries = ffc::blame_case(cases->front(), sides, 0, ffc::BlameOptions{}, evaluate);
    ::unsetenv("FFCONFORM_PERTURB");
    for (auto& side : sides) side.workers[0]->stop();
    REQUIRE(entries);
    REQUIRE(!entries->empty());
    if (*perturb) {
        CHECK(entries->front().light == 1);
        CHECK(entries->front().term == "spot");
        CHECK(ffc::describe_blame(entries->front()) == "GL_LIGHT1 spot: 100% of the error");
    } else {
        CHECK(*entries == std::vector<ffc::BlameEntry>{{std::nullopt, "raster", 1.0, 0.0}});
    }
    CHECK(ffc::blame_case(cases->front(), sides, 1, ffc::BlameOptions{}, evaluate).error().message ==
          "blame: blame-spot: the ref side has no worker 1 (it has 1)");
}
