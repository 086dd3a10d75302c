// `ffconform reduce` on real mismatches: Mesa's llvmpipe against its softpipe, and Mesa against the planted
// perturbations of tests/fixtures/perturb_osmesa.c (a spot cutoff, a linear attenuation, a shininess, a normal's
// sign). The reduced scene must be small, `run` must fail it with the same top blame entry, and its exported C program
// must reproduce the mismatch. Heavy (each reduction renders a few hundred frames): label release-only. (That the same
// steps give the same scene is test_reduce's; that blame gives the same entries for the same frames, test_blame's.)
#include "cli_helpers.h"
#include "ffconform/as_triangles.h"
#include "ffconform/case.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <string>

using namespace ffc::test;
namespace fs = std::filesystem;

namespace {

struct Reduced {
    CommandResult command;
    std::string top; // "GL_LIGHT0 spot", as the last line names the reduced scene's top entry
    ffc::Case c;
};

// Runs reduce and reads back what it wrote.
Reduced reduce(const std::string& args, const std::string& env, const std::string& out) {
    Reduced r;
    r.command = run_ffconform("reduce " + args + " -q -o " + shell_quote(out), env);
    INFO(r.command.out << r.command.err);
    REQUIRE(r.command.exit_code == 0);
    std::smatch m;
    const std::regex last(R"(kept[^)]*\): ((GL_LIGHT\d )?[a-z_]+): [<\d]+% of the error \(the case: )");
    REQUIRE(std::regex_search(r.command.out, m, last));
    r.top = m[1];
    auto cases = ffc::load_scene_file(out);
    if (!cases) FAIL(cases.error().message);
    REQUIRE(cases->size() == 1);
    r.c = (*cases)[0];
    return r;
}

// The top blame entry `run` gives the file's case, as "GL_LIGHT0 spot" (exit 1 required: the case still fails).
std::string run_top(const std::string& file, const std::string& backends, const std::string& env, const TempDir& dir) {
    auto run = run_ffconform("run " + shell_quote(file) + " " + backends + " --no-cache -q --out " +
                                 shell_quote(dir / "run"),
                             env);
    INFO(run.out << run.err);
    REQUIRE(run.exit_code == 1);
    const auto report = read_json(dir / "run/report.json");
    const auto& blame = report["cases"][0]["blame"];
    REQUIRE(blame.is_array());
    REQUIRE_FALSE(blame.empty());
    const auto& top = blame[0];
    return (top["light"].is_null() ? "" : "GL_LIGHT" + std::to_string(top["light"].get<int>()) + " ") +
           top["term"].get<std::string>();
}

} // namespace

TEST_CASE("reduce shrinks a llvmpipe vs softpipe mismatch to a scene that run fails with the same top blame entry",
          "[reduce][e2e]") {
    TempDir dir;
    const std::string backends = "--ref mesa:llvmpipe --test mesa:softpipe";
    const Reduced r = reduce("default --case materials/shininess=5 " + backends, "", dir / "small.json");
    CHECK(r.c.scene->lights.size() <= 1);
    CHECK(ffc::triangle_count(*r.c.scene) <= 16);
    CHECK(run_top(dir / "small.json", backends, "", dir) == r.top);
}

TEST_CASE("reduce shrinks each planted perturbation to one light and at most 16 triangles, and run still fails it",
          "[reduce][e2e]") {
    // Blame's scenes for the perturbations (tests/data/blame): the spot and the attenuation are planted on GL_LIGHT1
    // beside a GL_LIGHT0, so the light that stays must stay GL_LIGHT1 at position 0.
    auto row = GENERATE(table<std::string, std::string, std::string>({
        {"spot_cutoff:1", "spot.json", "GL_LIGHT1 spot"},
        {"linear_attenuation:1", "attenuation.json", "GL_LIGHT1 attenuation"},
        {"shininess", "shininess.json", "GL_LIGHT0 specular"},
        {"normal_sign", "normal.json --case blame-normal/diffuse=0.7:0.7:0.7:1", "GL_LIGHT0 diffuse"},
    }));
    const auto& [perturbation, scene, expected] = row;
    CAPTURE(perturbation, scene);
    TempDir dir;
    const std::string env = "FFCONFORM_PERTURB=" + perturbation;
    const std::string backends = "--ref mesa:llvmpipe --test " + shell_quote("osmesa:" + fixture_library("perturb_osmesa"));
    const Reduced r = reduce(shell_quote(source_path("tests/data/blame/")) + scene + " " + backends, env, dir / "small.json");
    CHECK(r.top == expected);
    REQUIRE(r.c.scene->lights.size() == 1);
    CHECK("GL_LIGHT" + std::to_string(r.c.scene->lights[0].index) == expected.substr(0, 9));
    CHECK(ffc::triangle_count(*r.c.scene) <= 16);
    CHECK(run_top(dir / "small.json", backends, env, dir) == r.top);

    // `export c` of the reduced case reproduces the mismatch: the program on Mesa and on the perturbed library (as the
    // libOSMesa.so.8 the loader finds first) writes two frames that differ.
    auto exported = run_ffconform("export " + shell_quote(dir / "small.json") + " --format c -o " + shell_quote(dir / "case.c"));
    REQUIRE(exported.exit_code == 0);
    fs::create_directories(dir / "lib");
    fs::create_symlink(fixture_library("perturb_osmesa"), dir / "lib/libOSMesa.so.8");
    auto built = run_shell("cd " + shell_quote(dir.path.string()) + " && cc -o case case.c -lOSMesa && ./case mesa.ppm && " +
                           "LD_LIBRARY_PATH=lib " + env + " ./case perturbed.ppm");
    INFO(built.out << built.err);
    REQUIRE(built.exit_code == 0);
    const std::string mesa = read_text(dir / "mesa.ppm"), perturbed = read_text(dir / "perturbed.ppm");
    CHECK(mesa.size() == perturbed.size());
    CHECK(mesa != perturbed);
}
