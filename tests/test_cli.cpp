// The `ffconform` CLI end to end: exit codes, reports, workers that crash or hang, bad input, shards,
// the reference cache and the CI-engine environment.
#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <sched.h>

#include <algorithm>
#include <set>

using namespace ffc::test;
namespace fs = std::filesystem;

namespace {
const std::string kLitQuad = shell_quote(source_path("tests/data/lit-quad.json"));
const std::string kMisbehaving = shell_quote(source_path("tests/data/misbehaving.json"));
std::string osmesa(const std::string& fixture) { return "osmesa:" + fixture_library(fixture); }

// Every report.json a test here reads must be valid against docs/report.schema.json, every junit.xml against
// tests/junit.xsd (the JUnit that Jenkins' xUnit plugin, its JUnit plugin and GitLab accept).
nlohmann::json read_report(const std::string& path) {
    auto valid = validate_report_json(path);
    INFO("scripts/validate-report " << path << ":\n" << valid.out << valid.err);
    CHECK(valid.exit_code == 0);
    return read_json(path);
}
std::string read_junit(const std::string& path) {
    auto valid = validate_junit_xml(path);
    INFO("xmllint --schema tests/junit.xsd " << path << ":\n" << valid.out << valid.err);
    CHECK(valid.exit_code == 0);
    return read_text(path);
}
} // namespace

TEST_CASE("run exits 0 and writes report.json and junit.xml when every case is within tolerance", "[cli][run]") {
    TempDir dir;
    auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe --no-cache --out " +
                           shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 0);
    auto report = read_report(dir / "out/report.json");
    CHECK(report["schema"] == "ffconform-report/2");
    CHECK(report["ref"]["name"] == "mesa:llvmpipe");
    CHECK(report["ref"]["renderer"].get<std::string>().rfind("llvmpipe", 0) == 0);
    CHECK(report["ref"]["version"].get<std::string>().find("Mesa") != std::string::npos);
    CHECK_FALSE(report["ref"]["library"].get<std::string>().empty());
    CHECK(report["summary"]["cases"] == 1);
    CHECK(report["summary"]["passed"] == 1);
    CHECK(report["summary"]["pixels"] == 256);
    CHECK(report["summary"]["max_abs_lsb"] == 0);
    REQUIRE(report["cases"].size() == 1);
    CHECK(report["cases"][0]["id"] == "lit_quad");
    CHECK(report["cases"][0]["status"] == "pass");
    std::string junit = read_junit(dir / "out/junit.xml");
    CHECK(junit.find("<testcase classname=\"ffconform.lit-quad\" name=\"lit_quad\"") != std::string::npos);
    CHECK(junit.find("<failure") == std::string::npos);
    CHECK(r.out.find("PASS\n") != std::string::npos);
}

TEST_CASE("run exits 1 and writes ref, test, diff and heatmap images when a case is out of tolerance",
          "[cli][run]") {
    TempDir dir;
    auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test " + osmesa("fake_osmesa") +
                           " --no-cache --out " + shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 1);
    auto report = read_report(dir / "out/report.json");
    CHECK(report["summary"]["failed"] == 1);
    const auto& c = report["cases"][0];
    CHECK(c["status"] == "fail");
    // Mesa lights the plane; the fake library draws nothing: every plane pixel is a coverage mismatch.
    CHECK(c["coverage_mismatch"].get<int>() > 0);
    for (const char* kind : {"ref", "test", "diff", "heatmap"}) {
        CAPTURE(kind);
        REQUIRE(c["images"].contains(kind));
        CHECK(fs::exists(dir / ("out/" + c["images"][kind].get<std::string>())));
    }
    std::string junit = read_junit(dir / "out/junit.xml");
    CHECK(junit.find("<failure type=\"tolerance\" message=\"max ") != std::string::npos);
    // Images as attachments (the Jenkins JUnit attachments plugin, GitLab): absolute paths.
    CHECK(junit.find("[[ATTACHMENT|" + (dir / "out/images/lit_quad.heatmap.png") + "]]") != std::string::npos);
    CHECK(r.out.find("FAILURE\n") != std::string::npos);
}

TEST_CASE("a worker that aborts is reported as a crash with its signal, and the run goes on", "[cli][worker]") {
    TempDir dir;
    const std::string lib = osmesa("fake_osmesa_abort");
    auto r = run_ffconform("run " + kMisbehaving + " --ref " + lib + " --test " + lib + " --jobs 1 --no-cache --out " +
                           shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 3);
    auto report = read_report(dir / "out/report.json");
    REQUIRE(report["cases"].size() == 3);
    CHECK(report["cases"][0]["status"] == "pass");
    CHECK(report["cases"][1]["id"] == "misbehaving/clear=0.25:0:0:0");
    CHECK(report["cases"][1]["status"] == "crash");
    CHECK(report["cases"][1]["failed_side"] == "ref");
    CHECK(report["cases"][1]["message"] == "worker killed by signal 6 (SIGABRT)");
    CHECK(report["cases"][2]["status"] == "pass"); // a new worker took over
    CHECK(report["summary"]["crashed"] == 1);
    CHECK(read_junit(dir / "out/junit.xml").find("type=\"crash\"") != std::string::npos);
}

TEST_CASE("a worker that hangs is killed at the timeout and reported, and the run goes on", "[cli][worker]") {
    TempDir dir;
    const std::string lib = osmesa("fake_osmesa_hang");
    auto r = run_ffconform("run " + kMisbehaving + " --ref " + lib + " --test " + lib +
                           " --jobs 1 --timeout 1 --no-cache --out " + shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 3);
    auto report = read_report(dir / "out/report.json");
    REQUIRE(report["cases"].size() == 3);
    CHECK(report["cases"][0]["status"] == "pass");
    CHECK(report["cases"][1]["status"] == "timeout");
    CHECK(report["cases"][1]["message"] == "no frame within 1 s (--timeout); worker killed");
    CHECK(report["summary"]["timeouts"] == 1);
    CHECK(report["summary"]["crashed"] == 0);
    CHECK(report["cases"][2]["status"] == "pass");
    // JUnit names the real limit, the run's --timeout.
    CHECK(read_junit(dir / "out/junit.xml")
              .find("<error type=\"timeout\" message=\"ref: no frame within the --timeout of 1 s; worker "
                    "killed\">") != std::string::npos);
}

TEST_CASE("bad input gets one clear line naming it, exit 2, and nothing is written", "[cli][errors]") {
    TempDir dir;
    struct Row {
        std::string args;
        std::string message;
    };
    const std::string out = " --out " + shell_quote(dir / "out");
    auto row = GENERATE_COPY(table<std::string, std::string>({
        {"run no-such-scene.json" + out,
         "ffconform: no-such-scene.json: error: no such scene file, trace, folder or built-in suite; built-in suites: call-order, curves, default, extremes, fuzz-regressions, mesa-deviations\n"},
        {"run " + kLitQuad + " --ref mesa:swrast" + out,
         "ffconform: --ref: backend \"mesa:swrast\": unknown Mesa driver \"swrast\"; expected llvmpipe or softpipe\n"},
        {"run " + kLitQuad + " --test vulkan" + out,
         "ffconform: --test: unknown backend \"vulkan\"; expected one of mesa, mesa:llvmpipe, mesa:softpipe, "
         "osmesa:PATH, shim, shim:llvmpipe, shim:softpipe, shim:spec, shim:fast\n"},
        {"run " + kLitQuad + " --test shim:quick" + out,
         "ffconform: --test: backend \"shim:quick\": unknown shim profile \"quick\"; expected llvmpipe, softpipe, spec or fast\n"},
        {"run " + kLitQuad + " --test osmesa:/no/such/lib.so" + out,
         "ffconform: --test: backend \"osmesa:/no/such/lib.so\": no such library file \"/no/such/lib.so\"; expected "
         "the path of an OSMesa-ABI shared library\n"},
        {"run " + kLitQuad + " --no-cache --test " + osmesa("not_osmesa") + out,
         "ffconform: --test: " + osmesa("not_osmesa") + ": not an OSMesa library: \"" + fixture_library("not_osmesa") +
             "\" does not export OSMesaCreateContextExt; expected a libOSMesa.so.8-compatible library\n"},
        {"run " + kLitQuad + " --shard 3/3" + out,
         "ffconform: --shard: \"3/3\" is not a shard; expected I/N with 0 <= I < N, e.g. 0/4\n"},
        {"run " + kLitQuad + " --filter 'nothing*'" + out,
         "ffconform: --filter \"nothing*\": no case id matches (of 1 cases); `ffconform list` prints the ids\n"},
    }));
    CAPTURE(std::get<0>(row));
    auto r = run_ffconform(std::get<0>(row));
    CHECK(r.exit_code == 2);
    CHECK(r.err == std::get<1>(row));
    CHECK_FALSE(fs::exists(dir / "out/report.json"));
}

TEST_CASE("an --out folder holding files ffconform did not write is refused and left untouched", "[cli][errors]") {
    TempDir dir;
    fs::create_directories(dir / "mine");
    { std::ofstream(dir / "mine/notes.txt") << "my notes"; }
    auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe --out " + shell_quote(dir / "mine"));
    CHECK(r.exit_code == 2);
    CHECK(r.err == "ffconform: --out " + (dir / "mine") +
                       ": error: the folder holds \"notes.txt\", which ffconform did not write; choose a new or empty "
                       "folder (nothing was changed)\n");
    CHECK(read_text(dir / "mine/notes.txt") == "my notes");
    CHECK_FALSE(fs::exists(dir / "mine/report.json"));

    SECTION("a folder an earlier run wrote is reused, and its stale images are removed") {
        const std::string out = shell_quote(dir / "out");
        auto failing = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test " + osmesa("fake_osmesa") +
                                     " --no-cache --out " + out);
        REQUIRE(failing.exit_code == 1);
        REQUIRE(fs::exists(dir / "out/images/lit_quad.diff.png"));
        auto passing = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe --no-cache --out " + out);
        CHECK(passing.exit_code == 0);
        CHECK_FALSE(fs::exists(dir / "out/images/lit_quad.diff.png"));
        CHECK(fs::exists(dir / "out/report.json"));
    }
}

TEST_CASE("shards partition the default suite's cases exactly once", "[cli][shard]") {
    auto all = run_ffconform("list");
    REQUIRE(all.exit_code == 0);
    std::multiset<std::string> every;
    std::istringstream lines(all.out);
    for (std::string id; std::getline(lines, id);) every.insert(id);
    REQUIRE(every.size() >= 20);
    const int count = GENERATE(1, 2, 3, 7);
    CAPTURE(count);
    std::multiset<std::string> united;
    for (int i = 0; i < count; ++i) {
        // Half the shards through --shard, half through Bazel's environment.
        auto r = i % 2 ? run_ffconform("list --shard " + std::to_string(i) + "/" + std::to_string(count))
                       : run_ffconform("list", "TEST_TOTAL_SHARDS=" + std::to_string(count) +
                                                   " TEST_SHARD_INDEX=" + std::to_string(i));
        REQUIRE(r.exit_code == 0);
        std::istringstream shard_lines(r.out);
        for (std::string id; std::getline(shard_lines, id);) united.insert(id);
    }
    CHECK(united == every);
}

TEST_CASE("a second run of an unchanged suite renders nothing on Mesa", "[cli][cache]") {
    TempDir dir;
    const std::string args = "run " + kMisbehaving + " " + kLitQuad +
                             " --ref mesa:llvmpipe --test mesa:softpipe --cache-dir " + shell_quote(dir / "cache");
    auto cold = run_ffconform(args + " --out " + shell_quote(dir / "cold"));
    REQUIRE(cold.exit_code <= 1);
    auto warm = run_ffconform(args + " --out " + shell_quote(dir / "warm"));
    REQUIRE(warm.exit_code == cold.exit_code);
    auto before = read_report(dir / "cold/report.json");
    auto after = read_report(dir / "warm/report.json");
    REQUIRE(after["cases"].size() == 4);
    for (std::size_t i = 0; i < 4; ++i) {
        CAPTURE(i);
        CHECK(before["cases"][i]["ref_cached"] == false);
        CHECK(after["cases"][i]["ref_cached"] == true);
        CHECK(after["cases"][i]["test_cached"] == true);
        CHECK(after["cases"][i]["pixels_differing"] == before["cases"][i]["pixels_differing"]);
    }
    CHECK(after["ref"] == before["ref"]);
    SECTION("--no-cache renders again") {
        auto fresh = run_ffconform(args + " --no-cache --out " + shell_quote(dir / "fresh"));
        CHECK(read_report(dir / "fresh/report.json")["cases"][0]["ref_cached"] == false);
    }
}

TEST_CASE("a cached identity and its frames are not reused for another build of the shim library", "[cli][cache]") {
    TempDir dir;
    const std::string args = "run " + kLitQuad + " --ref mesa:llvmpipe --test shim:llvmpipe --cache-dir " +
                             shell_quote(dir / "cache");
    auto first = run_ffconform(args + " --out " + shell_quote(dir / "first"));
    REQUIRE(first.exit_code == 0);
    const std::string library = read_report(dir / "first/report.json")["test"]["library"];
    fs::create_directories(dir / "other");
    fs::copy_file(library, dir / "other/libOSMesa.so.8");
    const std::string other = dir / "other/libOSMesa.so.8";
    auto second = run_ffconform(args + " --out " + shell_quote(dir / "second"), "FFCONFORM_SHIM_LIBRARY=" + shell_quote(other));
    CAPTURE(second.out, second.err);
    REQUIRE(second.exit_code == 0);
    auto report = read_report(dir / "second/report.json");
    CHECK(report["test"]["library"] == other);
    CHECK(report["cases"][0]["test_cached"] == false);
    CHECK(report["cases"][0]["ref_cached"] == true);
}

TEST_CASE("Bazel's test environment is honoured: outputs dir, XML output file, shard status file", "[cli][ci]") {
    TempDir dir;
    fs::create_directories(dir / "undeclared");
    auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe --no-cache",
                           "TEST_UNDECLARED_OUTPUTS_DIR=" + shell_quote(dir / "undeclared") +
                               " XML_OUTPUT_FILE=" + shell_quote(dir / "test.xml") +
                               " TEST_SHARD_STATUS_FILE=" + shell_quote(dir / "shard-status") +
                               " TEST_TOTAL_SHARDS=1 TEST_SHARD_INDEX=0");
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(dir / "undeclared/report.json"));
    CHECK(read_junit(dir / "test.xml").find("name=\"lit_quad\"") != std::string::npos);
    CHECK(fs::exists(dir / "shard-status"));
}

TEST_CASE("without a terminal, progress is one line per case", "[cli][run]") {
    TempDir dir;
    const std::string lib = osmesa("fake_osmesa");
    auto r = run_ffconform("run " + kMisbehaving + " --ref " + lib + " --test " + lib + " --no-cache --out " +
                           shell_quote(dir / "out"));
    CHECK(r.exit_code == 0);
    CHECK(r.out.find('\r') == std::string::npos);
    CHECK(r.out.find("[1/3] PASS misbehaving/clear=") != std::string::npos);
    CHECK(r.out.find("[3/3] PASS misbehaving/clear=") != std::string::npos);
}

TEST_CASE("render writes one case to PNG and EXR, and diff answers as idiff does on those files", "[cli][render][diff]") {
    TempDir dir;
    const std::string spot = shell_quote(source_path("scenes/suites/default/spot.json"));
    auto llvmpipe = run_ffconform("render " + spot + " --case spot/cutoff=30,exponent=8 -o " + shell_quote(dir / "l.png"));
    CAPTURE(llvmpipe.out, llvmpipe.err);
    REQUIRE(llvmpipe.exit_code == 0);
    auto softpipe = run_ffconform("render " + spot + " --case spot/cutoff=30,exponent=8 --backend mesa:softpipe -o " +
                                  shell_quote(dir / "s.png"));
    REQUIRE(softpipe.exit_code == 0);
    auto exr = run_ffconform("render " + spot + " --case spot/cutoff=30,exponent=8 -o " + shell_quote(dir / "l.exr"));
    REQUIRE(exr.exit_code == 0);
    CHECK(fs::file_size(dir / "l.exr") > 0);

    auto ambiguous = run_ffconform("render " + spot + " -o " + shell_quote(dir / "x.png"));
    CHECK(ambiguous.exit_code == 2);
    CHECK(ambiguous.err == "ffconform: render: the inputs hold 6 cases; name one with --case ID (`ffconform list` prints them)\n");

    const std::string a = shell_quote(dir / "l.png"), b = shell_quote(dir / "s.png");
    // The comparison is the point of this test: without idiff it fails (CI installs openimageio-tools).
    if (std::system("command -v idiff >/dev/null 2>&1") != 0)
        FAIL("idiff is not on PATH: this test compares ffconform diff with OpenImageIO's idiff; install it "
             "(Debian: apt-get install openimageio-tools) and run it again");
    for (const std::string options : {"", "-fail 0.004", "-failpercent 1", "-warn 0.001 -fail 1", "-hardfail 0.5"}) {
        CAPTURE(options);
        auto ours = run_ffconform("diff " + options + " " + a + " " + b);
        int theirs = std::system(("idiff " + options + " " + a + " " + b + " >/dev/null 2>&1").c_str());
        REQUIRE(WIFEXITED(theirs));
        CHECK(ours.exit_code == WEXITSTATUS(theirs));
    }
    auto missing = run_ffconform("diff " + a + " " + shell_quote(dir / "missing.png"));
    CHECK(missing.exit_code == 4);
}

TEST_CASE("on the extremes suite shim:spec lets no NaN or Inf reach the float buffer, and every case renders",
          "[cli][shim][extremes]") {
    // Exact, as ctest runs it: the scenes' "expect" makes Mesa's known departures from the spec xfail.
    TempDir dir;
    auto r = run_ffconform("run extremes --ref mesa:llvmpipe --test shim:spec --no-cache --out " +
                           shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    // Nothing crashed, hung, raised a GL error, differed where no deviation is known, or agreed where one is.
    CHECK(r.exit_code == 0);
    auto report = read_report(dir / "out/report.json");
    REQUIRE(report["cases"].size() >= 25);
    CHECK(report["summary"]["failed"] == 0);
    CHECK(report["summary"]["xpassed"] == 0);
    CHECK(report["summary"]["xfailed"].get<int>() > 0);
    std::int64_t nonfinite_mesa = 0;
    for (const auto& c : report["cases"]) {
        CAPTURE(c["id"].get<std::string>());
        REQUIRE(c["float"].is_object());
        CHECK(c["float"]["nonfinite_test"] == 0);
        // Every case of the suite requires it of every shim backend (expect.finite "shim:*").
        REQUIRE(c["expect"].is_object());
        CHECK(c["expect"]["finite"] == nlohmann::json::array({"shim:spec"}));
        if (c["status"] == "xfail") CHECK(c["expect"]["differ"]["why"].get<std::string>().size() > 20);
        else CHECK(c["status"] == "pass");
        nonfinite_mesa += c["float"]["nonfinite_ref"].get<std::int64_t>();
    }
    // Mesa's own NaN/Inf stay inside its vertex pipeline too (its colour clamp resolves them): reported, 0 here.
    CHECK(nonfinite_mesa == 0);
}

namespace {
// The lit quad with an "expect": the fake library (which draws nothing) is known to differ from Mesa, and
// shim:llvmpipe is said to differ from llvmpipe (it does not: a deviation that is gone).
std::string write_expecting_scene(const TempDir& dir) {
    const std::string path = dir / "expecting.json";
    std::ofstream(path) << R"({
  "name": "expecting",
  "size": [16, 16],
  "lighting": true,
  "lights": [{"position": [0, 0, 1, 1]}],
  "objects": [{"type": "plane", "size": [1.5, 1.5], "divisions": [2, 2]}],
  "expect": {
    "finite": ["osmesa:*", "shim:*"],
    "differ": [
      {"between": ["mesa:llvmpipe", "osmesa:*"], "why": "the fake library draws nothing"},
      {"between": ["shim:llvmpipe", "mesa:llvmpipe"], "why": "pretend the shim is off by one"}
    ]
  }
}
)";
    return path;
}
} // namespace

TEST_CASE("a known deviation that is still there is an xfail: reported with its reason, and the run passes",
          "[cli][run][expect]") {
    TempDir dir;
    const std::string scene = write_expecting_scene(dir);
    auto r = run_ffconform("run " + shell_quote(scene) + " --ref mesa:llvmpipe --test " + osmesa("fake_osmesa") +
                           " --no-cache --out " + shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("[1/1] XFAIL expecting (max ") != std::string::npos);
    CHECK(r.out.find("): known deviation (expect.differ[0], mesa:llvmpipe vs osmesa:*): the fake library draws "
                     "nothing\n") != std::string::npos);
    CHECK(r.out.find("1 cases: 0 passed, 0 failed, 1 xfail, 0 xpass, 0 crashed, 0 timeouts, 0 unstable, 0 errors;") != std::string::npos);
    CHECK(r.out.find("\nPASS\n") != std::string::npos);
    auto report = read_report(dir / "out/report.json");
    CHECK(report["summary"]["xfailed"] == 1);
    CHECK(report["summary"]["xpassed"] == 0);
    CHECK(report["summary"]["failed"] == 0);
    const auto& c = report["cases"][0];
    CHECK(c["status"] == "xfail");
    CHECK(c["message"] == "known deviation (expect.differ[0], mesa:llvmpipe vs osmesa:*): the fake library draws nothing");
    CHECK(c["coverage_mismatch"].get<int>() > 0);
    CHECK(c["expect"]["finite"] == nlohmann::json::array({"osmesa:" + fixture_library("fake_osmesa")}));
    CHECK(c["expect"]["differ"] == nlohmann::json{{"key", "expect.differ[0]"},
                                                  {"between", {"mesa:llvmpipe", "osmesa:*"}},
                                                  {"why", "the fake library draws nothing"}});
    CHECK(c["images"].contains("diff"));
    // JUnit as pytest writes an xfail: a skipped test with the reason.
    const std::string junit = read_junit(dir / "out/junit.xml");
    CHECK(junit.find("failures=\"0\" errors=\"0\" skipped=\"1\"") != std::string::npos);
    CHECK(junit.find("<skipped type=\"xfail\" message=\"known deviation (expect.differ[0], mesa:llvmpipe vs osmesa:*): "
                     "the fake library draws nothing\">") != std::string::npos);
    CHECK(junit.find("<failure") == std::string::npos);

    SECTION("a pair that no entry names is judged as usual") {
        auto plain = run_ffconform("run " + shell_quote(scene) + " --ref mesa:softpipe --test " + osmesa("fake_osmesa") +
                                   " --no-cache --out " + shell_quote(dir / "plain"));
        CHECK(plain.exit_code == 1);
        CHECK(read_report(dir / "plain/report.json")["cases"][0]["status"] == "fail");
    }
}

TEST_CASE("a backend that must be finite and writes NaN fails the case, naming pixel, channel and value",
          "[cli][run][expect]") {
    TempDir dir;
    const std::string scene = dir / "nan.json";
    std::ofstream(scene) << R"({"name": "nan", "size": [4, 4], "clear_color": [0.25, 0, 0, 0],
        "objects": [{"type": "triangles", "positions": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]}],
        "expect": {"finite": ["osmesa:*"]}})";
    // The reference draws nothing either: the RGBA8 frames agree, only the float buffer is wrong.
    auto r = run_ffconform("run " + shell_quote(scene) + " --ref " + osmesa("fake_osmesa") + " --test " +
                           osmesa("fake_osmesa_nan") + " --no-cache --out " + shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    const std::string test_name = "osmesa:" + fixture_library("fake_osmesa_nan");
    auto report = read_report(dir / "out/report.json");
    const auto& c = report["cases"][0];
    CHECK(c["status"] == "fail");
    CHECK(c["max_abs_lsb"] == 0);
    const std::string message = c["message"];
    CHECK(message.rfind("expect.finite: " + test_name + " wrote NaN at pixel (1,", 0) == 0);
    CHECK(message.find(") channel G (2 non-finite samples in the frame); expected no NaN or Inf in its float buffer") !=
          std::string::npos);
    CHECK(c["expect"]["finite"] ==
          nlohmann::json::array({"osmesa:" + fixture_library("fake_osmesa"), test_name}));
    CHECK(r.out.find(message) != std::string::npos);
    const std::string junit = read_junit(dir / "out/junit.xml");
    CHECK(junit.find("type=\"finite\"") != std::string::npos);
}

TEST_CASE("a known deviation that is gone is an xpass, which fails the run and asks for the scene's expect to be "
          "updated",
          "[cli][run][expect]") {
    TempDir dir;
    const std::string scene = write_expecting_scene(dir);
    auto r = run_ffconform("run " + shell_quote(scene) + " --ref mesa:llvmpipe --test shim --no-cache --out " +
                           shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    const std::string message = "the known deviation is gone: within tolerance, where expect.differ[1] (shim:llvmpipe "
                                "vs mesa:llvmpipe) expects a difference (\"pretend the shim is off by one\"); update "
                                "the scene's expect";
    CHECK(r.out.find("[1/1] XPASS expecting (max 0 LSB; 0 of 256 px differ") != std::string::npos);
    CHECK(r.out.find("): " + message + "\n") != std::string::npos);
    CHECK(r.out.find("1 known deviations are gone (xpass): update the \"expect\" of their scenes\n") != std::string::npos);
    CHECK(r.out.find("\nFAILURE\n") != std::string::npos);
    auto report = read_report(dir / "out/report.json");
    CHECK(report["summary"]["xpassed"] == 1);
    CHECK(report["summary"]["xfailed"] == 0);
    const auto& c = report["cases"][0];
    CHECK(c["status"] == "xpass");
    CHECK(c["message"] == message);
    CHECK(c["expect"]["finite"] == nlohmann::json::array({"shim:llvmpipe"}));
    CHECK(c["expect"]["differ"]["key"] == "expect.differ[1]");
    // JUnit as pytest writes a strict xpass: a failure.
    const std::string junit = read_junit(dir / "out/junit.xml");
    CHECK(junit.find("failures=\"1\" errors=\"0\" skipped=\"0\"") != std::string::npos);
    CHECK(junit.find("<failure type=\"xpass\" message=\"the known deviation is gone: ") != std::string::npos);

    SECTION("without an expectation for the pair, a case that agrees passes and has no expect in the report") {
        auto plain = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test shim --no-cache --out " +
                                   shell_quote(dir / "plain"));
        CHECK(plain.exit_code == 0);
        CHECK(read_report(dir / "plain/report.json")["cases"][0]["expect"].is_null());
    }
}

TEST_CASE("a scene's expect naming a backend that does not exist is bad input: one line, exit 2", "[cli][expect][errors]") {
    TempDir dir;
    const std::string scene = dir / "bad-expect.json";
    std::ofstream(scene) << "{\"expect\": {\"differ\": [{\"between\": [\"mesa:swrast\", \"shim\"], \"why\": \"w\"}]}}\n";
    for (const std::string& command : {"run " + shell_quote(scene) + " --out " + shell_quote(dir / "out"),
                                      "list " + shell_quote(scene)}) {
        CAPTURE(command);
        auto r = run_ffconform(command);
        CHECK(r.exit_code == 2);
        CHECK(r.err == "ffconform: " + scene + ":1:37: error: expect.differ[0].between[0]: backend \"mesa:swrast\": "
                       "unknown Mesa driver \"swrast\"; expected llvmpipe or softpipe (or a family: mesa:*, osmesa:*, "
                       "shim:*)\n");
        CHECK_FALSE(fs::exists(dir / "out/report.json"));
    }
}

TEST_CASE("bench measures every backend, shade model and tessellation against the shim:spec phong truth",
          "[cli][bench]") {
    TempDir dir;
    auto r = run_ffconform("bench shim:spec shim:llvmpipe shim:fast --size 24 --repeat 1 --out " + shell_quote(dir / "b"));
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 0);
    auto bench = read_json(dir / "b/bench.json");
    CHECK(bench["schema"] == "ffconform-bench/1");
    const auto& rows = bench["rows"];
    // backends (shim:llvmpipe twice: specialised and generic lighting) x scenes x tessellations x shade models
    REQUIRE(rows.size() == 4 * 2 * 5 * 3);
    std::set<std::string> lanes;
    std::set<std::string> shades;
    for (const auto& row : rows) {
        shades.insert(row["shade"].get<std::string>());
        lanes.insert(row["backend"].get<std::string>());
        CHECK(row["median_ms"].get<double>() > 0);
        CHECK(row["min_ms"].get<double>() > 0); // the fastest repeat, at most the median
        CHECK(row["min_ms"].get<double>() <= row["median_ms"].get<double>());
        // The truth is shim:spec's own phong at the finest tessellation: there it has no error at all,
        // and flat shading of the coarsest mesh is far from it.
        if (row["backend"] == "shim:spec" && row["shade"] == "phong" &&
            (row["tessellation"] == "96x48" || row["tessellation"] == "128x128"))
            CHECK(row["max_lsb"] == 0);
        if (row["shade"] == "flat" && (row["tessellation"] == "6x3" || row["tessellation"] == "2x2"))
            CHECK(row["rmse_lsb"].get<double>() > 1.0);
    }
    CHECK(shades == std::set<std::string>{"flat", "smooth", "phong"});
    CHECK(lanes == std::set<std::string>{"shim:spec", "shim:llvmpipe", "shim:llvmpipe+generic", "shim:fast"});
    // The two trades: shim:fast over shim:llvmpipe per shade model, specialised over generic lighting (flat and
    // smooth). Generic lighting renders the same bits, so it changes no error; shim:fast states what it gives up.
    std::set<std::string> trades;
    for (const auto& trade : bench["speedups"]) {
        trades.insert(trade["trade"].get<std::string>());
        CHECK(trade["configurations"] == 10);
        CHECK(trade["median_ratio"].get<double>() > 0);
        if (trade["than"] == "shim:llvmpipe+generic") {
            CHECK(trade["rmse_change_worst"] == 0);
            CHECK(trade["max_lsb_change_worst"] == 0);
        }
    }
    CHECK(trades == std::set<std::string>{"shim:fast over shim:llvmpipe, smooth", "shim:fast over shim:llvmpipe, flat",
                                          "shim:fast over shim:llvmpipe, phong",
                                          "specialised over generic lighting, smooth",
                                          "specialised over generic lighting, flat"});
    CHECK(r.out.find("speed-up, shim:fast over shim:llvmpipe, smooth: x") != std::string::npos);
    // Every worker on one CPU, the highest-numbered this process may use.
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    REQUIRE(sched_getaffinity(0, sizeof allowed, &allowed) == 0);
    int last = -1;
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
        if (CPU_ISSET(cpu, &allowed)) last = cpu;
    CHECK(r.out.find("every worker on CPU " + std::to_string(last) + " (--cpu)\n") != std::string::npos);
    const std::string csv = read_text(dir / "b/bench.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 121);
    CHECK(read_text(dir / "b/pareto.svg").find("<svg") == 0);
    // bench.html beside them: the figure and a table row per row of bench.json.
    const std::string html = read_text(dir / "b/bench.html");
    CHECK(html.find("<svg id=\"pareto\"") != std::string::npos);
    const std::size_t tbody = html.find("<tbody>");
    REQUIRE(tbody != std::string::npos);
    std::size_t table_rows = 0;
    for (std::size_t at = html.find("<tr", tbody); at != std::string::npos; at = html.find("<tr", at + 1)) ++table_rows;
    CHECK(table_rows == rows.size());
    // A folder bench wrote, bench.html and all, takes a new run.
    auto again = run_ffconform("bench shim:spec --size 8 --repeat 1 --out " + shell_quote(dir / "b"));
    CAPTURE(again.err);
    CHECK(again.exit_code == 0);
    CHECK(read_text(dir / "b/bench.html") != html);
}

TEST_CASE("bench refuses an output folder holding someone else's file and changes nothing", "[cli][bench]") {
    TempDir dir;
    fs::create_directories(dir / "b");
    { std::ofstream(dir / "b/notes.txt") << "mine"; }
    auto r = run_ffconform("bench shim:spec --size 16 --repeat 1 --out " + shell_quote(dir / "b"));
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("notes.txt") != std::string::npos);
    CHECK(read_text(dir / "b/notes.txt") == "mine");
    CHECK_FALSE(fs::exists(dir / "b/bench.csv"));
    auto bad = run_ffconform("bench shim:spec --size 3 --out " + shell_quote(dir / "c"));
    CHECK(bad.exit_code == 2);
    CHECK(bad.err == "ffconform: bench: --size 3: expected 8..2048 pixels\n");
    auto no_cpu = run_ffconform("bench shim:spec --size 16 --cpu 4096 --out " + shell_quote(dir / "c"));
    CHECK(no_cpu.exit_code == 2);
    CHECK(no_cpu.err.find("ffconform: bench: --cpu 4096: not a CPU this process may run on; expected one of: ") == 0);
    CHECK(std::count(no_cpu.err.begin(), no_cpu.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(dir / "c"));
}

TEST_CASE("knife-edge pixels are counted and reported apart, and --ignore-knife-edge judges without them",
          "[cli][run][knife-edge]") {
    // Vertices exactly on a 45-degree cone: the spec's test (s >= cos cutoff) lights them, Mesa's strict
    // float test does not. Every such difference lies on the knife-edge mask; elsewhere at most 1 LSB.
    TempDir dir;
    const std::string spot = shell_quote(source_path("scenes/suites/default/spot.json"));
    auto r = run_ffconform("run " + spot + " --filter 'spot/cutoff=45,exponent=0' --test shim:spec --out " +
                           shell_quote(dir / "a"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    auto report = read_report(dir / "a/report.json");
    REQUIRE(report["cases"].size() == 1);
    const auto& ke = report["cases"][0]["knife_edge"];
    REQUIRE(ke.is_object());
    const std::int64_t differing = report["cases"][0]["pixels_differing"];
    CHECK(differing > 50);
    CHECK(ke["pixels_differing"].get<std::int64_t>() >= differing - 2);
    CHECK(ke["pixels"].get<std::int64_t>() >= ke["pixels_differing"].get<std::int64_t>());
    CHECK(ke["outside"]["max_abs_lsb"].get<int>() <= 1);
    CHECK(report["summary"]["knife_edge_differing"].get<std::int64_t>() == ke["pixels_differing"].get<std::int64_t>());
    CHECK(r.out.find("at knife edges") != std::string::npos);

    auto ignoring = run_ffconform("run " + spot + " --filter 'spot/cutoff=45,exponent=0' --test shim:spec --max-lsb 1 "
                                  "--ignore-knife-edge --out " + shell_quote(dir / "b"));
    CAPTURE(ignoring.out, ignoring.err);
    CHECK(ignoring.exit_code == 0);

    // Unlit cases have no mask; --no-knife-edge renders none.
    auto off = run_ffconform("run " + spot + " --filter 'spot/cutoff=45,exponent=0' --test shim:spec --no-knife-edge "
                             "--out " + shell_quote(dir / "c"));
    CHECK(read_report(dir / "c/report.json")["cases"][0]["knife_edge"].is_null());
    auto both = run_ffconform("run " + spot + " --no-knife-edge --ignore-knife-edge --out " + shell_quote(dir / "d"));
    CHECK(both.exit_code == 2);
}

TEST_CASE("every machine-readable output escapes a scene path holding quotes, backslashes and non-ASCII",
          "[cli][json]") {
    TempDir dir;
    // A folder name with a double quote, a backslash, a tab and UTF-8 (é, λ): JSON must escape the first three.
    const std::string folder = dir / "q\"uo\\te\t\xC3\xA9\xCE\xBB";
    std::filesystem::create_directories(folder);
    const std::string scene = folder + "/lit.json";
    std::ofstream(scene) << R"({"name": "lit", "size": [8, 8], "lighting": true, "lights": [{}],
        "objects": [{"type": "plane"}]})";
    auto list = run_ffconform("list --json " + shell_quote(scene));
    CAPTURE(list.out, list.err);
    REQUIRE(list.exit_code == 0);
    const auto cases = nlohmann::json::parse(list.out); // throws (fails the test) on broken escaping
    REQUIRE(cases.size() == 1);
    CHECK(cases[0]["source"] == scene);
    CHECK(cases[0]["id"] == "lit");
    CHECK(list.out.find("q\\\"uo\\\\te\\t\xC3\xA9\xCE\xBB") != std::string::npos); // escaped, UTF-8 kept

    auto coverage = run_ffconform("list --coverage --json " + shell_quote(scene));
    CHECK(nlohmann::json::parse(coverage.out).is_array());

    auto run = run_ffconform("run " + shell_quote(scene) + " --test shim --out " + shell_quote(dir / "out"));
    CAPTURE(run.out, run.err);
    REQUIRE(run.exit_code == 0);
    const auto report = read_report(dir / "out/report.json");
    CHECK(report["cases"][0]["source"] == scene);
}

namespace {
// The JUnit element a case's status maps to, from the <testcase> of that id to its end.
std::string junit_case(const std::string& junit, const std::string& id) {
    auto at = junit.find("name=\"" + id + "\"");
    if (at == std::string::npos) return "";
    return junit.substr(at, junit.find("</testcase>", at) - at);
}
} // namespace

TEST_CASE("every status the run gives maps to valid JUnit: pass, fail, xfail, xpass, crash, timeout and error",
          "[cli][junit]") {
    // (unstable needs run --check-determinism; tests/test_report.cpp writes it.)
    TempDir dir;
    const std::string scene = write_expecting_scene(dir);
    // Per-pixel lighting, which the fake library does not provide: an error on the side that tries first.
    const std::string phong = dir / "phong.json";
    std::ofstream(phong) << R"({"name": "phongy", "size": [8, 8], "lighting": true, "lights": [{}],
        "shade_model": "phong", "objects": [{"type": "plane"}]})";
    const std::string fake = osmesa("fake_osmesa");
    struct Run {
        std::string args, id, status, element;
        int exit_code;
    };
    const Run runs[] = {
        {"run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe", "lit_quad", "pass", "", 0},
        {"run " + kLitQuad + " --ref mesa:llvmpipe --test " + fake, "lit_quad", "fail", "<failure type=\"tolerance\"", 1},
        {"run " + shell_quote(scene) + " --ref mesa:llvmpipe --test " + fake, "expecting", "xfail",
         "<skipped type=\"xfail\"", 0},
        {"run " + shell_quote(scene) + " --ref mesa:llvmpipe --test shim", "expecting", "xpass",
         "<failure type=\"xpass\"", 1},
        {"run " + kMisbehaving + " --jobs 1 --ref " + osmesa("fake_osmesa_abort") + " --test " + fake,
         "misbehaving/clear=0.25:0:0:0", "crash", "<error type=\"crash\" message=\"ref: worker killed by signal 6", 3},
        {"run " + kMisbehaving + " --jobs 1 --timeout 0.5 --ref " + fake + " --test " + osmesa("fake_osmesa_hang"),
         "misbehaving/clear=0.25:0:0:0", "timeout",
         "<error type=\"timeout\" message=\"test: no frame within the --timeout of 0.5 s; worker killed\"", 3},
        {"run " + shell_quote(phong) + " --ref " + fake + " --test " + fake, "phongy", "error",
         "<error type=\"error\" message=\"ref: " + fake + ": shade_model &quot;phong&quot; needs per-pixel lighting", 3},
    };
    int n = 0;
    for (const Run& run : runs) {
        CAPTURE(run.status);
        const std::string out = dir / ("out" + std::to_string(n++));
        auto r = run_ffconform(run.args + " --no-cache --out " + shell_quote(out));
        CAPTURE(r.out, r.err);
        CHECK(r.exit_code == run.exit_code);
        auto report = read_report(out + "/report.json");
        const std::string junit = read_junit(out + "/junit.xml");
        const std::string element = junit_case(junit, run.id);
        REQUIRE_FALSE(element.empty());
        if (run.element.empty()) {
            CHECK(element.find("<failure") == std::string::npos);
            CHECK(element.find("<error") == std::string::npos);
            CHECK(element.find("<skipped") == std::string::npos);
        } else {
            CHECK(element.find(run.element) != std::string::npos);
        }
        CHECK(junit.find("<testsuite name=\"ffconform\" ") != std::string::npos);
        CHECK(junit.find(" timestamp=\"" + report["timestamp"].get<std::string>() + "\" hostname=\"" +
                         report["hostname"].get<std::string>() + "\">") != std::string::npos);
        bool found = false;
        for (const auto& c : report["cases"])
            if (c["id"] == run.id) found = c["status"] == run.status;
        CHECK(found);
    }
}

TEST_CASE("a scene file with dots in its name is one JUnit class, its dots made underscores", "[cli][junit]") {
    TempDir dir;
    fs::copy_file(source_path("tests/data/lit-quad.json"), dir / "v1.2.lit.json");
    auto r = run_ffconform("run " + shell_quote(dir / "v1.2.lit.json") +
                           " --ref mesa:llvmpipe --test mesa:llvmpipe --no-cache --out " + shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 0);
    const std::string junit = read_junit(dir / "out/junit.xml");
    CHECK(junit.find("<testcase classname=\"ffconform.v1_2_lit\" name=\"lit_quad\"") != std::string::npos);
}

TEST_CASE("run --junit FILE and --json FILE write the reports there too, and a path that cannot be written is refused first",
          "[cli][report][errors]") {
    TempDir dir;
    const std::string base = "run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe --no-cache --out " +
                             shell_quote(dir / "out");
    auto r = run_ffconform(base + " --junit " + shell_quote(dir / "ci.xml") + " --json " + shell_quote(dir / "ci.json"));
    CAPTURE(r.out, r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(read_junit(dir / "ci.xml") == read_text(dir / "out/junit.xml"));
    CHECK(read_report(dir / "ci.json") == read_json(dir / "out/report.json"));

    // Bad paths: one line naming the flag and the path, exit 2, nothing rendered or written, the user's file kept.
    fs::remove_all(dir / "out");
    { std::ofstream(dir / "mine.xml") << "mine"; }
    fs::create_directories(dir / "folder");
    const std::string mine = " --junit " + shell_quote(dir / "mine.xml");
    const std::pair<std::string, std::string> rows[] = {
        {mine + " --json " + shell_quote(dir / "no/such/r.json"),
         "ffconform: --json " + (dir / "no/such/r.json") + ": error: no folder \"" + (dir / "no/such") +
             "\"; expected a file in an existing folder\n"},
        {" --json " + shell_quote(dir / "folder"),
         "ffconform: --json " + (dir / "folder") + ": error: is a folder; expected a file name (a new file, or one to replace)\n"},
        {" --junit ''", "ffconform: --junit: error: empty path; expected a file name\n"},
    };
    for (const auto& [flags, message] : rows) {
        CAPTURE(flags);
        auto bad = run_ffconform(base + flags);
        CHECK(bad.exit_code == 2);
        CHECK(bad.err == message);
        CHECK(bad.out.empty());
        CHECK_FALSE(fs::exists(dir / "out"));
        CHECK(read_text(dir / "mine.xml") == "mine");
    }
}

TEST_CASE("a Bazel outputs folder that holds other files gets an ffconform folder of its own", "[cli][ci]") {
    TempDir dir;
    fs::create_directories(dir / "undeclared");
    { std::ofstream(dir / "undeclared/other-tool.log") << "theirs"; }
    const std::string env = "TEST_UNDECLARED_OUTPUTS_DIR=" + shell_quote(dir / "undeclared");
    auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test " + osmesa("fake_osmesa") + " --no-cache", env);
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    CHECK(read_text(dir / "undeclared/other-tool.log") == "theirs");
    CHECK_FALSE(fs::exists(dir / "undeclared/report.json"));
    auto report = read_report(dir / "undeclared/ffconform/report.json");
    CHECK(fs::exists(dir / "undeclared/ffconform/" + report["cases"][0]["images"]["diff"].get<std::string>()));
    CHECK(r.out.find("report: " + (dir / "undeclared/ffconform/report.json")) != std::string::npos);
    // A second run finds its own folder there and reuses it.
    auto again = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test mesa:llvmpipe --no-cache", env);
    CHECK(again.exit_code == 0);
    CHECK(read_report(dir / "undeclared/ffconform/report.json")["summary"]["passed"] == 1);
    CHECK_FALSE(fs::exists(dir / "undeclared/ffconform/images"));
}

TEST_CASE("GoogleTest's protocol is honoured: GTEST_OUTPUT, GTEST_SHARD_STATUS_FILE, GTEST_TOTAL_SHARDS",
          "[cli][ci]") {
    TempDir dir;
    const std::string fake = osmesa("fake_osmesa");
    const std::string args = "run " + kMisbehaving + " --ref " + fake + " --test " + fake + " --no-cache --out ";
    std::set<std::string> ids;
    for (int i = 0; i < 2; ++i) {
        CAPTURE(i);
        const std::string out = dir / ("out" + std::to_string(i));
        // xml:DIR/ (a folder, made if missing) for shard 0, xml:FILE for shard 1.
        const std::string gtest = i == 0 ? "xml:" + (dir / "gtest/") : "xml:" + (dir / "shard1.xml");
        auto r = run_ffconform(args + shell_quote(out),
                               "GTEST_OUTPUT=" + shell_quote(gtest) + " GTEST_SHARD_STATUS_FILE=" +
                                   shell_quote(dir / "status") + " GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX=" +
                                   std::to_string(i));
        CAPTURE(r.out, r.err);
        CHECK(r.exit_code == 0);
        CHECK(fs::exists(dir / "status"));
        auto report = read_report(out + "/report.json");
        CHECK(report["shard"] == std::to_string(i) + "/2");
        for (const auto& c : report["cases"]) ids.insert(c["id"].get<std::string>());
        const std::string junit = read_junit(i == 0 ? dir / "gtest/ffconform.xml" : dir / "shard1.xml");
        CHECK(junit == read_text(out + "/junit.xml"));
        CHECK(junit.find("<property name=\"shard\" value=\"" + std::to_string(i) + "/2\"/>") != std::string::npos);
    }
    CHECK(ids.size() == 3); // the two shards together ran every case once

    auto json = run_ffconform(args + shell_quote(dir / "out-json"), "GTEST_OUTPUT=json:" + shell_quote(dir / "x.json"));
    CHECK(json.exit_code == 2);
    CHECK(json.err == "ffconform: GTEST_OUTPUT=json:" + (dir / "x.json") +
                          ": error: ffconform writes JUnit XML only; expected xml, xml:FILE or xml:DIR/\n");
    CHECK_FALSE(fs::exists(dir / "out-json"));
}

// --- baselines (docs/baseline.md), with the planted-bug library: fake_osmesa renders black, so every lit case
// fails against Mesa ---------------------------------------------------------------------------------------
namespace {
// Three lit cases (a light's distance swept) and one unlit case that renders black everywhere, as the fake does.
constexpr const char* kSweptQuad = R"({
  "name": "quad",
  "size": [16, 16],
  "lighting": true,
  "lights": [{"position": [0, 0, 1, 1]}],
  "objects": [{"type": "plane", "size": [1.5, 1.5], "divisions": [2, 2]}],
  "sweep": {"axes": [{"path": "lights[0].position[2]", "name": "d", "values": [1, 2, 3]}]}
})";
constexpr const char* kDark = R"({"name": "dark", "size": [16, 16]})";

struct BaselineRun {
    TempDir dir;
    std::string scenes;
    BaselineRun() {
        std::ofstream(dir / "quad.json") << kSweptQuad;
        std::ofstream(dir / "dark.json") << kDark;
        scenes = shell_quote(dir / "quad.json") + " " + shell_quote(dir / "dark.json");
    }
    CommandResult run(const std::string& flags) {
        return run_ffconform("run " + scenes + " --ref mesa:llvmpipe --test " + osmesa("fake_osmesa") +
                             " --no-cache --jobs 2 --no-knife-edge --out " + shell_quote(dir / "out") + " " + flags);
    }
    std::string file(const std::string& name) const { return dir / name; }
};
void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
} // namespace

TEST_CASE("run --baseline: an empty baseline makes every failure new (exit 1); a written one makes none new (exit 0)",
          "[cli][baseline]") {
    BaselineRun b;
    write_text(b.file("empty.txt"), "");
    auto first = b.run("--baseline " + shell_quote(b.file("empty.txt")) + " --write-baseline " +
                       shell_quote(b.file("known.txt")));
    CAPTURE(first.out, first.err);
    CHECK(first.exit_code == 1);
    CHECK(first.out.find("3 new failures, 0 fixed, 0 known, 0 flaky, 0 skipped") != std::string::npos);
    CHECK(first.out.find("  new: quad/d=2 (fail, not listed)") != std::string::npos);
    const std::string known = read_text(b.file("known.txt"));
    CAPTURE(known);
    for (const char* id : {"quad/d=1 fail # ", "quad/d=2 fail # ", "quad/d=3 fail # "})
        CHECK(known.find(std::string("\n") + id) != std::string::npos);
    CHECK(known.find("dark") == std::string::npos); // it passes

    auto again = b.run("--baseline " + shell_quote(b.file("known.txt")));
    CAPTURE(again.out, again.err);
    CHECK(again.exit_code == 0);
    CHECK(again.out.find("0 new failures, 0 fixed, 3 known") != std::string::npos);
    CHECK(again.out.find("PASS\n") != std::string::npos);
}

TEST_CASE("run --baseline: an entry with another failing status is new; one for a passing case is fixed",
          "[cli][baseline]") {
    BaselineRun b;
    write_text(b.file("known.txt"), "quad/d=1 fail\nquad/d=2 crash # was it?\nquad/d=3 fail\n"
                                    "dark fail # black once\n");
    auto r = b.run("--baseline " + shell_quote(b.file("known.txt")));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.out.find("1 new failures, 1 fixed, 2 known") != std::string::npos);
    CHECK(r.out.find("  new: quad/d=2 (fail, listed as crash)") != std::string::npos);
    CHECK(r.out.find("  fixed: dark (pass, listed as fail)") != std::string::npos);
    CHECK(r.out.find("update " + b.file("known.txt")) != std::string::npos);

    // Fixed alone: reported, exit 0.
    write_text(b.file("known.txt"), "quad/* fail\ndark fail\n");
    auto fixed = b.run("--baseline " + shell_quote(b.file("known.txt")));
    CAPTURE(fixed.out);
    CHECK(fixed.exit_code == 0);
    CHECK(fixed.out.find("0 new failures, 1 fixed, 3 known") != std::string::npos);
}

TEST_CASE("run --baseline: flaky cases are reported apart, skipped ones are not run", "[cli][baseline]") {
    BaselineRun b;
    write_text(b.file("known.txt"), "quad/d=1 flaky # sometimes\nquad/d=[23] skip\n");
    auto r = b.run("--baseline " + shell_quote(b.file("known.txt")));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("0 new failures, 0 fixed, 0 known, 1 flaky, 2 skipped") != std::string::npos);
    CHECK(r.out.find("  flaky: quad/d=1 (fail, listed as flaky)") != std::string::npos);
    auto report = read_report(b.file("out/report.json"));
    CHECK(report["summary"]["cases"] == 2); // dark and the flaky one
}

TEST_CASE("a bad baseline, or writing over the --baseline file, is exit 2 with a one-line error, nothing written",
          "[cli][baseline]") {
    BaselineRun b;
    write_text(b.file("bad.txt"), "# fine\nquad/* failing\n");
    write_text(b.file("mine.txt"), "precious\n");
    auto bad = b.run("--baseline " + shell_quote(b.file("bad.txt")) + " --write-baseline " + shell_quote(b.file("mine.txt")));
    CHECK(bad.exit_code == 2);
    CHECK(bad.err == "ffconform: " + b.file("bad.txt") +
                         ":2: error: \"failing\" is not a status; expected fail, crash, timeout, error, xpass, unstable, "
                         "flaky or skip\n");
    CHECK(read_text(b.file("mine.txt")) == "precious\n");
    CHECK_FALSE(fs::exists(b.file("out/report.json")));

    write_text(b.file("known.txt"), "quad/* fail\n");
    auto same = b.run("--baseline " + shell_quote(b.file("known.txt")) + " --write-baseline " +
                      shell_quote(b.dir.path.string() + "/./known.txt"));
    CAPTURE(same.err);
    CHECK(same.exit_code == 2);
    CHECK(same.err.find("is the file given as --baseline; expected another file, or --update-baseline") !=
          std::string::npos);
    CHECK(read_text(b.file("known.txt")) == "quad/* fail\n");

    auto nowhere = b.run("--write-baseline " + shell_quote(b.file("no/such/folder/known.txt")));
    CHECK(nowhere.exit_code == 2);
    CHECK(nowhere.err.find("does not exist; expected a file in an existing folder") != std::string::npos);
}

TEST_CASE("run --update-baseline rewrites the file it judged against: the known stay, the fixed go", "[cli][baseline]") {
    BaselineRun b;
    write_text(b.file("known.txt"), "quad/* fail # all of them\ndark fail\nelsewhere/* crash # another suite\n");
    auto r = b.run("--update-baseline " + shell_quote(b.file("known.txt")));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 0);
    const std::string text = read_text(b.file("known.txt"));
    CAPTURE(text);
    CHECK(text.find("elsewhere/* crash # another suite\n") != std::string::npos); // matched no case of this run
    CHECK(text.find("\ndark") == std::string::npos);
    CHECK(text.find("quad/d=3 fail") != std::string::npos);
    auto again = b.run("--baseline " + shell_quote(b.file("known.txt")));
    CHECK(again.exit_code == 0);
    CHECK(again.out.find("0 new failures, 0 fixed, 3 known") != std::string::npos);
}

// --- the Mesa version check ---------------------------------------------------------------------------
TEST_CASE("a Mesa side of another version than the shim models gets one warning line", "[cli][mesa-version]") {
    TempDir dir;
    const std::string args = "run " + kLitQuad + " --ref " + osmesa("fake_osmesa") + " --test " + osmesa("fake_osmesa") +
                             " --no-cache --jobs 2 --out " + shell_quote(dir / "out");
    auto other = run_ffconform(args, "FAKE_OSMESA_GL_VERSION='2.1 Mesa 24.0.1'");
    CAPTURE(other.out, other.err);
    CHECK(other.exit_code == 0);
    const std::string warning = "ffconform: warning: --ref " + osmesa("fake_osmesa") +
                                " is Mesa 24.0.1; the shim's profiles model Mesa 22.3.6";
    CHECK(other.err.find(warning) != std::string::npos);
    CHECK(other.err.find("warning", other.err.find(warning) + warning.size()) == std::string::npos); // once
    auto same = run_ffconform(args, "FAKE_OSMESA_GL_VERSION='2.1 Mesa 22.3.6'");
    CHECK(same.exit_code == 0);
    CHECK(same.err.find("warning") == std::string::npos);
    auto none = run_ffconform(args); // "1.5 fake": not a Mesa
    CHECK(none.err.find("warning") == std::string::npos);
}

TEST_CASE("the system Mesa is the version the shim models: no warning", "[cli][mesa-version]") {
    TempDir dir;
    auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test shim --no-cache --out " +
                           shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 0);
    CHECK(read_report(dir / "out/report.json")["ref"]["version"].get<std::string>().find("Mesa 22.3.6") != std::string::npos);
    CHECK(r.err.find("warning") == std::string::npos);
}

// --- run --check-determinism (docs/determinism.md) -----------------------------------------------------
namespace {
const std::string kColorMaterialBack = source_path("scenes/suites/mesa-deviations/color-material-back.json");
const std::string kColorMaterialFaces = source_path("scenes/suites/default/color-material-faces.json");
} // namespace

TEST_CASE("run --check-determinism: the isolated colour-material cases are stable, in any company", "[cli][determinism]") {
    TempDir dir;
    // Mesa's undefined values depend on llvmpipe's vector width (on a CPU with AVX-512 this case reads 142 LSB and no
    // case depends on the one before): the figures below are sse4.1's, the same on every x86-64 CPU.
    auto r = run_ffconform("run " + shell_quote(kColorMaterialFaces) + " " + shell_quote(kColorMaterialBack) +
                           " --check-determinism --jobs 1 --no-knife-edge --no-cache --cpu-caps sse4.1 --out " +
                           shell_quote(dir / "out"));
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1); // the departures are still there
    CHECK(r.out.find(" 0 unstable,") != std::string::npos);
    auto report = read_report(dir / "out/report.json");
    for (const auto& c : report["cases"]) {
        CAPTURE(c["id"]);
        CHECK(c["status"] != "unstable");
    }
    // Alone, as in a fresh worker: 154 LSB (docs/determinism.md), whatever ran before.
    bool seen = false;
    for (const auto& c : report["cases"])
        if (c["id"] == "color_material_back/face=back,mode=ambient_and_diffuse") {
            seen = true;
            CHECK(c["max_abs_lsb"] == 154);
        }
    CHECK(seen);
}

TEST_CASE("run --check-determinism: without isolation, a frame that depends on the case before is unstable, exit 1, "
          "and not cached", "[cli][determinism]") {
    TempDir dir;
    // The colour-material departure without its "isolate": its frames depend on the cases rendered before.
    std::string scene = read_text(kColorMaterialBack);
    const auto at = scene.find("  \"isolate\":");
    REQUIRE(at != std::string::npos);
    scene.erase(at, scene.find('\n', at) + 1 - at);
    std::ofstream(dir / "back.json") << scene;
    const std::string args = "run " + shell_quote(kColorMaterialFaces) + " " + shell_quote(dir / "back.json") +
                             " --jobs 1 --no-knife-edge --cpu-caps sse4.1 --cache-dir " + shell_quote(dir / "cache") + " --out " +
                             shell_quote(dir / "out");
    auto r = run_ffconform(args + " --check-determinism");
    CAPTURE(r.out, r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.out.find(" 0 unstable,") == std::string::npos);
    auto report = read_report(dir / "out/report.json");
    std::set<std::string> unstable;
    for (const auto& c : report["cases"])
        if (c["status"] == "unstable") {
            unstable.insert(c["id"].get<std::string>());
            CHECK(c["message"].get<std::string>().find("the reference frame depends on what its worker rendered before") !=
                  std::string::npos);
        }
    CAPTURE(unstable);
    // Measured (docs/determinism.md): mode=specular follows mode=diffuse in the first pass and mode=emission in
    // the second, and its reference differs.
    CHECK(unstable.count("color_material_back/face=back,mode=specular") == 1);
    for (const auto& id : unstable) CHECK(id.rfind("color_material_back/", 0) == 0); // the default suite's are stable
    // An unstable frame is never cached: a later run renders it again; a stable one comes from the cache.
    auto later = run_ffconform(args);
    auto second = read_report(dir / "out/report.json");
    for (const auto& c : second["cases"]) {
        CAPTURE(c["id"]);
        CHECK(c["ref_cached"] == (unstable.count(c["id"].get<std::string>()) == 0));
    }
}

TEST_CASE("every run writes report.html beside report.json: every case named and no network reference, also for no cases",
          "[cli][run][html]") {
    TempDir dir;
    // Two shards of one case: one of them runs it, the other runs nothing.
    for (int shard = 0; shard < 2; ++shard) {
        const std::string out = dir / ("out" + std::to_string(shard));
        auto r = run_ffconform("run " + kLitQuad + " --ref mesa:llvmpipe --test " + osmesa("fake_osmesa") +
                               " --no-cache --shard " + std::to_string(shard) + "/2 --out " + shell_quote(out));
        CAPTURE(r.out, r.err);
        REQUIRE(fs::exists(out + "/report.html"));
        const auto report = read_report(out + "/report.json");
        const std::string html = read_text(out + "/report.html");
        CHECK(html.find("http://") == std::string::npos);
        CHECK(html.find("https://") == std::string::npos);
        for (const auto& c : report["cases"]) CHECK(html.find(c["id"].get<std::string>()) != std::string::npos);
        if (report["cases"].empty()) continue;
        // The failing case's page data: its knife-edge PNG (where it has a mask) and pixels sidecar, named by
        // report.json and listed in the folder's manifest.
        const auto& c = report["cases"][0];
        REQUIRE(c["images"]["pixels"].is_string());
        CHECK(fs::exists(out + "/" + c["images"]["pixels"].get<std::string>()));
        CHECK(read_text(out + "/.ffconform-out").find("report.html\n") != std::string::npos);
    }
}
