// `ffconform export` (issue 15, item 4): the C programs of every default-suite scene file (its first and last case),
// built with the system's cc and run on Mesa llvmpipe, write the reference's frame (mesa:llvmpipe's RGBA8, as RGB rows
// top-down) byte for byte; the same program runs on whatever libOSMesa.so.8 the loader finds (the shim's drop-in
// here); and the CLI's errors.
#include "cli_helpers.h"
#include "run.h"

#include "ffconform/calls.h"
#include "ffconform/case_stream.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace {

using namespace ffc;
using ffc::test::read_text;
using ffc::test::run_shell;
using ffc::test::shell_quote;

std::vector<Case> default_suite() {
    auto selection = select_cases({"default"}, {}, std::nullopt);
    REQUIRE(selection);
    return selection->cases;
}

std::unique_ptr<Backend> open_backend(const std::string& name) {
    auto spec = parse_backend_name(name);
    REQUIRE(spec);
    OpenError error;
    auto backend = open_osmesa_backend(*spec, error);
    if (!backend) FAIL(name + ": " + error.message);
    return backend;
}

// The frame as the exported program writes it: P6, RGB, rows top-down (an Image's rows are bottom-up).
std::string ppm_of(const Image& image) {
    std::string ppm = "P6\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
    for (int y = image.height - 1; y >= 0; --y)
        for (int x = 0; x < image.width; ++x)
            ppm.append(reinterpret_cast<const char*>(&image.rgba8[4 * (static_cast<std::size_t>(y) * image.width + x)]), 3);
    return ppm;
}

// Writes case_NNN.c for each case into `dir`, builds them all with cc (-Wall -Wextra -Werror), in parallel, and
// runs each with `env` writing case_NNN.ppm. Returns the build and run output on failure, "" on success.
std::string build_and_run(const std::vector<const Case*>& cases, const std::filesystem::path& dir, const std::string& env) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    for (std::size_t k = 0; k < cases.size(); ++k) {
        calls::Header header;
        header.case_id = cases[k]->id;
        header.scene = cases[k]->source;
        auto stream = record_case_stream(*cases[k]->scene, header);
        REQUIRE(stream);
        char name[32];
        std::snprintf(name, sizeof name, "case_%03zu", k);
        std::FILE* f = std::fopen((dir / (std::string(name) + ".c")).c_str(), "w");
        REQUIRE(f);
        const std::string program = calls::write_c_program(*stream, std::string(name) + ".ppm");
        std::fwrite(program.data(), 1, program.size(), f);
        std::fclose(f);
    }
    // A program per case, as a user builds it (compiled, then linked: FFCONFORM_EXPORT_CC is cc, wrapped in ccache
    // where the build found it, so a rerun compiles nothing; FFCONFORM_EXPORT_LDFLAGS picks gold where cc has it,
    // which links one of these in 0.01 s against ld.bfd's 0.7 s), several at once. In a subshell: run_shell's
    // redirection of standard input must not reach xargs.
    const std::string script =
        "(cd " + shell_quote(dir.string()) +
        " && ls case_*.c | xargs -P 4 -n 4 sh -c 'for f; do b=${f%.c}; " FFCONFORM_EXPORT_CC
        " -c -O0 -std=c99 -pedantic -Wall -Wextra -Werror -o $b.o $f && cc " FFCONFORM_EXPORT_LDFLAGS " -o $b $b.o -lOSMesa || exit 255; "
        "done' sh"
        " && ls case_*.c | xargs -P 4 -n 8 sh -c 'for f; do b=${f%.c}; " + env +
        " ./$b || exit 255; done' sh)";
    auto result = run_shell(script);
    if (result.exit_code != 0 || !result.err.empty()) return "exit " + std::to_string(result.exit_code) + ": " + result.err;
    return "";
}

} // namespace

// The first and the last case of each scene file: the cases of one file differ only in the values of its sweep,
// which the writer prints alike, and compiling and running every case's program (149 then) took 41 s of CI's release
// workflow; these cover every scene file, so every kind of call the suite makes, in a fraction of the programs.
std::vector<Case> first_and_last_case_of_each_scene(const std::vector<Case>& cases) {
    std::vector<Case> picked;
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const bool first = k == 0 || cases[k - 1].source != cases[k].source;
        const bool last = k + 1 == cases.size() || cases[k + 1].source != cases[k].source;
        if (first || last) picked.push_back(cases[k]);
    }
    return picked;
}

TEST_CASE("The exported C programs of every default-suite scene file (its first and last case), built with cc and "
          "run on Mesa llvmpipe, write the reference's frame byte for byte",
          "[export][mesa]") {
    const auto suite = default_suite();
    REQUIRE(suite.size() >= 100);
    const auto cases = first_and_last_case_of_each_scene(suite);
    REQUIRE(cases.size() >= 18);
    std::vector<const Case*> all;
    for (const auto& c : cases) all.push_back(&c);
    const std::filesystem::path dir = std::filesystem::path(FFCONFORM_BINARY_DIR) / "tests" / "export-c" / "default";
    const std::string failure = build_and_run(all, dir, "GALLIUM_DRIVER=llvmpipe");
    INFO(failure);
    REQUIRE(failure.empty());

    auto mesa = open_backend("mesa:llvmpipe");
    std::size_t same = 0;
    for (std::size_t k = 0; k < cases.size(); ++k) {
        CAPTURE(cases[k].id);
        auto frame = mesa->render(*cases[k].scene);
        REQUIRE(frame);
        char name[32];
        std::snprintf(name, sizeof name, "case_%03zu.ppm", k);
        const bool equal = read_text(dir / name) == ppm_of(*frame);
        CHECK(equal);
        same += equal;
    }
    CHECK(same == cases.size());
}

TEST_CASE("An exported program runs on whatever libOSMesa.so.8 the loader finds: on the shim's it writes the shim's "
          "frame",
          "[export][shim]") {
    const auto cases = default_suite();
    // Cases without GLSL (the shim's library has none): a spotlight, attenuation, two-sided lighting.
    std::vector<const Case*> chosen;
    for (const char* prefix : {"spot/", "attenuation/", "two_side"})
        for (const auto& c : cases)
            if (c.id.rfind(prefix, 0) == 0) {
                chosen.push_back(&c);
                break;
            }
    REQUIRE(chosen.size() == 3);
    const std::filesystem::path dir = std::filesystem::path(FFCONFORM_BINARY_DIR) / "tests" / "export-c" / "shim";
    const std::string shim_dir = std::filesystem::path(shim_library_path()).parent_path().string();
    // No quotes: the variable goes inside the script's single-quoted sh -c (the build path has no spaces).
    const std::string failure = build_and_run(chosen, dir, "LD_LIBRARY_PATH=" + shim_dir + " FFSHIM_PROFILE=llvmpipe");
    INFO(failure);
    REQUIRE(failure.empty());
    auto shim = open_backend("shim:llvmpipe");
    for (std::size_t k = 0; k < chosen.size(); ++k) {
        CAPTURE(chosen[k]->id);
        auto frame = shim->render(*chosen[k]->scene);
        REQUIRE(frame);
        char name[32];
        std::snprintf(name, sizeof name, "case_%03zu.ppm", k);
        CHECK(read_text(dir / name) == ppm_of(*frame));
    }
}

TEST_CASE("export writes the call stream or the C program to stdout or atomically to -o, and bad input is one line",
          "[export][cli]") {
    ffc::test::TempDir tmp;
    const std::string spot = ffc::test::source_path("scenes/suites/default/spot.json");
    auto calls = ffc::test::run_ffconform("export " + shell_quote(spot) + " --case spot/cutoff=30,exponent=8 --format calls");
    REQUIRE(calls.exit_code == 0);
    CHECK(calls.err.empty());
    auto parsed = calls::parse_stream(calls.out, "stdout");
    REQUIRE(parsed);
    CHECK(parsed->header.case_id == "spot/cutoff=30,exponent=8");

    auto c = ffc::test::run_ffconform("export " + shell_quote(spot) + " --case spot/cutoff=30,exponent=8 --format c -o " +
                                      shell_quote(tmp / "case.c"));
    REQUIRE(c.exit_code == 0);
    CHECK(c.out.empty());
    const std::string program = read_text(tmp / "case.c");
    CHECK(program.find("cc -o case case.c -lOSMesa") != std::string::npos);
    CHECK(program.find("spot/cutoff=30,exponent=8") != std::string::npos);
    // Nothing but the file: the temporary one was renamed onto it.
    CHECK(std::distance(std::filesystem::directory_iterator(tmp.path), std::filesystem::directory_iterator()) == 1);

    auto several = ffc::test::run_ffconform("export " + shell_quote(spot) + " --format c");
    CHECK(several.exit_code == 2);
    CHECK(several.out.empty());
    CHECK(several.err == "ffconform: " + spot + ": error: holds 6 cases and export writes one; expected --case ID "
                         "naming one: spot/cutoff=15,exponent=0, spot/cutoff=15,exponent=8, spot/cutoff=30,exponent=0, "
                         "spot/cutoff=30,exponent=8, ... (`ffconform list` prints all 6)\n");
    auto unknown = ffc::test::run_ffconform("export " + shell_quote(spot) + " --case spot/cutoff=99 --format c");
    CHECK(unknown.exit_code == 2);
    CHECK(unknown.err.rfind("ffconform: --case: error: \"spot/cutoff=99\" is no case of " + spot +
                            "; expected one of spot/cutoff=15,exponent=0, ", 0) == 0);
    auto format = ffc::test::run_ffconform("export " + shell_quote(spot) + " --case spot/cutoff=30,exponent=8 --format png");
    CHECK(format.exit_code == 2);
    CHECK(format.err == "ffconform: --format: error: \"png\" is not a format export writes; expected c (a C program) "
                        "or calls (the call stream)\n");
    // The scene file is never the output.
    ffc::test::run_shell("cp " + shell_quote(spot) + " " + shell_quote(tmp / "spot.json"));
    auto self = ffc::test::run_ffconform("export " + shell_quote(tmp / "spot.json") +
                                         " --case spot/cutoff=30,exponent=8 --format calls -o " + shell_quote(tmp / "spot.json"));
    CHECK(self.exit_code == 2);
    CHECK(self.err.rfind("ffconform: -o: error: ", 0) == 0);
    CHECK(read_text(tmp / "spot.json") == read_text(spot));
}
