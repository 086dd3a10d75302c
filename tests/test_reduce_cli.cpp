// `ffconform reduce` from the command line: what it refuses before rendering, a case that does not fail, and a real
// mismatch between Mesa's two drivers reduced to a scene file that `run` still fails the same way.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

using namespace ffc::test;
namespace fs = std::filesystem;

namespace {

const std::string kLitQuad = shell_quote(source_path("tests/data/lit-quad.json"));

} // namespace

TEST_CASE("reduce refuses to write over its input scene file, exit 2, and leaves the file as it was", "[reduce][cli]") {
    TempDir dir;
    const std::string scene = dir / "scene.json";
    fs::copy_file(source_path("tests/data/lit-quad.json"), scene);
    const std::string before = read_text(scene);
    SECTION("named as it is") {
        auto r = run_ffconform("reduce " + shell_quote(scene) + " -o " + shell_quote(scene));
        CHECK(r.exit_code == 2);
        CHECK(r.err == "ffconform: -o " + scene + ": error: the input scene file \"" + scene +
                           "\", which reduce never overwrites; expected another file name (small.json)\n");
    }
    SECTION("through another path to the same file") {
        fs::create_symlink(scene, dir / "link.json");
        auto r = run_ffconform("reduce " + shell_quote(scene) + " -o " + shell_quote(dir / "link.json"));
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("which reduce never overwrites") != std::string::npos);
    }
    CHECK(read_text(scene) == before);
}

TEST_CASE("reduce says what was wrong in one line and exits 2 on bad input, writing nothing", "[reduce][cli]") {
    // {DIR} is the test's own folder (a fresh one for each row).
    const std::string quad = source_path("tests/data/lit-quad.json");
    auto row = GENERATE_COPY(table<std::string, std::string>({
        {"reduce " + kLitQuad + " --case nothing -o {DIR}/small.json",
         "ffconform: " + quad + ": error: --case \"nothing\": no such case; expected one of the ids `ffconform list " +
             quad + "` prints\n"},
        {"reduce " + kLitQuad + " -o {DIR}/no/such/small.json",
         "ffconform: -o {DIR}/no/such/small.json: error: the folder \"{DIR}/no/such\" does not exist; expected a file "
         "in an existing folder\n"},
        {"reduce " + kLitQuad + " -o {DIR}",
         "ffconform: -o {DIR}: error: a folder; expected a file name for the reduced scene (small.json)\n"},
        {"reduce " + kLitQuad + " --ref mesa:swrast -o {DIR}/small.json",
         "ffconform: --ref: backend \"mesa:swrast\": unknown Mesa driver \"swrast\"; expected llvmpipe or softpipe\n"},
    }));
    TempDir dir;
    auto in_dir = [&](std::string text) {
        for (std::size_t at; (at = text.find("{DIR}")) != std::string::npos;) text.replace(at, 5, dir.path.string());
        return text;
    };
    CAPTURE(std::get<0>(row));
    auto r = run_ffconform(in_dir(std::get<0>(row)));
    CHECK(r.exit_code == 2);
    CHECK(r.err == in_dir(std::get<1>(row)));
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(dir / "small.json"));
}

TEST_CASE("reduce of a case that does not fail exits 1 with one line and writes nothing", "[reduce][cli]") {
    TempDir dir;
    auto r = run_ffconform("reduce " + kLitQuad + " --ref mesa:llvmpipe --test shim:llvmpipe -o " +
                           shell_quote(dir / "small.json"));
    CHECK(r.exit_code == 1);
    CHECK(r.err == "ffconform: lit_quad: error: does not fail on mesa:llvmpipe vs shim:llvmpipe (max 0 LSB, 0 of 256 "
                   "px differ, 0 coverage mismatches; tolerance 0 LSB, 0%); nothing to reduce: expected a case out of "
                   "tolerance\n");
    CHECK_FALSE(fs::exists(dir / "small.json"));
}
