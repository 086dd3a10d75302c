// `ffconform reduce` on real mismatches: Mesa's llvmpipe against its softpipe, and Mesa against the planted
// perturbations of tests/fixtures/perturb_osmesa.c (a spot cutoff, a linear attenuation, a shininess, a normal's
// sign). The reduced scene must be small and `run` must fail it with the same top blame entry. Heavy (each reduction
// renders a few hundred frames): label release-only.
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

TEST_CASE("reduce is deterministic: the same case twice prints the same steps and writes the same bytes",
          "[reduce][e2e]") {
    TempDir dir;
    const std::string args = "default --case unlit/shade=flat --ref mesa:llvmpipe --test mesa:softpipe -o ";
    auto first = run_ffconform("reduce " + args + shell_quote(dir / "a.json"));
    auto second = run_ffconform("reduce " + args + shell_quote(dir / "b.json"));
    REQUIRE(first.exit_code == 0);
    REQUIRE(second.exit_code == 0);
    auto steps = [&](std::string out, const std::string& file) { // the output file's name apart
        for (std::size_t at; (at = out.find(file)) != std::string::npos;) out.replace(at, file.size(), "FILE");
        return out;
    };
    CHECK(steps(first.out, dir / "a.json") == steps(second.out, dir / "b.json"));
    CHECK(read_text(dir / "a.json") == read_text(dir / "b.json"));
}

TEST_CASE("reduce shrinks each planted perturbation to one light and at most 16 triangles, and run still fails it",
          "[reduce][e2e]") {
    // The case of the default suite each perturbation is planted on, and the light and term blame must name.
    auto row = GENERATE(table<std::string, std::string, std::string>({
        {"spot_cutoff:0", "spot/cutoff=45,exponent=0", "GL_LIGHT0 spot"},
        {"linear_attenuation:0", "attenuation/linear=0.5", "GL_LIGHT0 attenuation"},
        {"shininess", "materials/shininess=5", "GL_LIGHT0 specular"},
        {"normal_sign", "directional/position=1:1:1:0", "GL_LIGHT0 diffuse"},
    }));
    const auto& [perturbation, id, expected] = row;
    CAPTURE(perturbation, id);
    TempDir dir;
    const std::string env = "FFCONFORM_PERTURB=" + perturbation;
    const std::string backends = "--ref mesa:llvmpipe --test " + shell_quote("osmesa:" + fixture_library("perturb_osmesa"));
    const Reduced r = reduce("default --case " + shell_quote(id) + " " + backends, env, dir / "small.json");
    CHECK(r.top == expected);
    CHECK(r.c.scene->lights.size() == 1);
    CHECK(ffc::triangle_count(*r.c.scene) <= 16);
    CHECK(run_top(dir / "small.json", backends, env, dir) == r.top);
}
