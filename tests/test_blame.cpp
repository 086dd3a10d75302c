// Blame (evaluate/include/ffconform/blame.h), unit level: the text that names the top entry, the choice of the
// cases `run` blames, the report keys (tests/test_blame_perturb.cpp runs blame end to end).
#include "ffconform/blame.h"
#include "ffconform/report.h"

#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <string>

using namespace ffc::test;

namespace {

ffc::CaseResult failing(const std::string& id, int max_lsb, std::int64_t pixels_differing,
                        ffc::CaseStatus status = ffc::CaseStatus::fail) {
    ffc::CaseResult c;
    c.id = id;
    c.source = "/scenes/blame.json";
    c.status = status;
    c.compared = true;
    c.metrics.width = c.metrics.height = 4;
    c.metrics.pixels = c.metrics.pixels_both_covered = 16;
    c.metrics.max_abs_lsb = max_lsb;
    c.metrics.pixels_differing = pixels_differing;
    return c;
}

} // namespace

TEST_CASE("describe_blame names the light, the term and its share of the error in whole percent", "[blame]") {
    CHECK(ffc::describe_blame({1, "spot", 0.914, 0.3}) == "GL_LIGHT1 spot: 91% of the error");
    CHECK(ffc::describe_blame({std::nullopt, "raster", 1.0, 0.0}) == "raster: 100% of the error");
    CHECK(ffc::describe_blame({std::nullopt, "scene_ambient", 0.996, 0.1}) == "scene_ambient: 100% of the error");
    CHECK(ffc::describe_blame({7, "clamped", 0.004, 0.1}) == "GL_LIGHT7 clamped: <1% of the error");
}

TEST_CASE("run blames failing cases only, worst first by max LSB then differing pixels, at most --blame-limit",
          "[blame]") {
    std::vector<ffc::CaseResult> results = {
        failing("mild", 2, 100),
        failing("passing", 0, 0, ffc::CaseStatus::pass),
        failing("worst", 90, 5),
        failing("xpass", 0, 0, ffc::CaseStatus::xpass),
        failing("xfail", 200, 16, ffc::CaseStatus::xfail),
        failing("wide", 2, 300),
        failing("mild-too", 2, 100),
    };
    CHECK(ffc::cases_to_blame(results, 20) == std::vector<std::size_t>{2, 5, 0, 6});
    CHECK(ffc::cases_to_blame(results, 1) == std::vector<std::size_t>{2});
    CHECK(ffc::cases_to_blame(results, 0).empty());
}

TEST_CASE("report.json holds each blamed case's entries and null for the others, valid against the schema, and the "
          "JUnit failure names the top entry and stays valid",
          "[blame][report]") {
    ffc::RunReport report;
    report.tool_version = "test";
    report.timestamp = "2026-12-17T12:40:00Z";
    report.hostname = "ci";
    report.timeout_s = 120;
    report.ref = {"mesa:llvmpipe", "/usr/lib/libOSMesa.so.8", "llvmpipe", "4.5 Mesa 22.3.6", "llvmpipe", {}};
    report.test = {"shim", "/build/libOSMesa.so.8", "ffshim", "2.1 ffshim", "llvmpipe", {}};
    report.cases.push_back(failing("blamed", 90, 5));
    report.cases.back().blame = std::vector<ffc::BlameEntry>{{1, "spot", 0.91, 0.25}, {std::nullopt, "raster", 0.09, 0.5}};
    report.cases.push_back(failing("not-blamed", 2, 1));
    TempDir dir;
    REQUIRE(ffc::write_report_json(report, dir / "report.json"));
    REQUIRE(ffc::write_junit_xml(report, dir / "junit.xml"));
    auto valid = validate_report_json(dir / "report.json");
    INFO(valid.out << valid.err);
    CHECK(valid.exit_code == 0);
    auto junit_valid = validate_junit_xml(dir / "junit.xml");
    INFO(junit_valid.out << junit_valid.err);
    CHECK(junit_valid.exit_code == 0);

    const auto json = read_json(dir / "report.json");
    const auto& blame = json["cases"][0]["blame"];
    REQUIRE(blame.size() == 2);
    CHECK(blame[0] == nlohmann::json{{"light", 1}, {"term", "spot"}, {"share", 0.91}, {"max_abs", 0.25}});
    CHECK(blame[1]["light"].is_null());
    CHECK(blame[1]["term"] == "raster");
    CHECK(json["cases"][1]["blame"].is_null());
    const std::string junit = read_text(dir / "junit.xml");
    CHECK(junit.find("GL_LIGHT1 spot: 91% of the error") != std::string::npos);
    CHECK(ffc::describe_case(report.cases[0]).ends_with("): GL_LIGHT1 spot: 91% of the error"));
}

