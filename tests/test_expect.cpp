// A scene's "expect": how it is read into each case, its validation errors word for word, backend patterns,
// and how a run's pair of backends turns it into a verdict (xfail, xpass, finite violations).
#include "run.h"

#include "ffconform/case.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace {

// Two cases, e/c=0:0:0:0 and e/c=1:0:0:1, and an "expect" block.
std::string swept_scene(const std::string& expect) {
    return R"({"name": "e", "size": [2, 2], "sweep": {"axes": [{"path": "clear_color", "name": "c", "values": [[0, 0, 0, 0], [1, 0, 0, 1]]}]}, "expect": )" +
           expect + "}";
}

std::string error_of(const std::string& text) {
    auto r = ffc::load_scene_text(text, "s.json");
    return r ? std::string("ok") : r.error().message;
}

ffc::BackendSpec backend(const std::string& name) {
    auto spec = ffc::parse_backend_name(name);
    if (!spec) FAIL(spec.error().message);
    return *spec;
}

ffc::BackendPattern pattern(const std::string& text) {
    return {text, "s.json:1:2: error: expect.finite[0]"};
}

// A 2x1 frame with a float buffer of finite values.
ffc::Image frame() {
    ffc::Image image;
    image.width = 2;
    image.height = 1;
    image.rgba8.assign(8, 0);
    image.rgba_float.assign(8, 0.25f);
    return image;
}

} // namespace

TEST_CASE("expect is read into every case: finite for all of them, differ for the cases it selects",
          "[expect][scene]") {
    auto r = ffc::load_scene_text(swept_scene(R"({"finite": ["shim:*", "shim:spec"], "differ": [
        {"between": ["mesa:llvmpipe", "shim:spec"], "cases": ["c=1:0:0:1"], "why": "a reason"},
        {"between": ["mesa:*", "mesa:softpipe"], "why": "another"}]})"),
                                  "s.json");
    if (!r) FAIL(r.error().message);
    REQUIRE(r->size() == 2);
    const ffc::Case& first = (*r)[0];
    const ffc::Case& second = (*r)[1];
    CHECK(first.id == "e/c=0:0:0:0");
    REQUIRE(first.expect.finite.size() == 2);
    CHECK(first.expect.finite[0].text == "shim:*");
    CHECK(first.expect.finite[1].where == "s.json:1:162: error: expect.finite[1]");
    CHECK(second.expect.finite.size() == 2);
    // The first entry selects only the second case; the second entry has no "cases": every case.
    REQUIRE(first.expect.differ.size() == 1);
    CHECK(first.expect.differ[0].key == "expect.differ[1]");
    REQUIRE(second.expect.differ.size() == 2);
    CHECK(second.expect.differ[0].key == "expect.differ[0]");
    CHECK(second.expect.differ[0].why == "a reason");
    CHECK(second.expect.differ[0].between[0].text == "mesa:llvmpipe");
    CHECK(second.expect.differ[0].between[1].text == "shim:spec");
    CHECK(second.expect.differ[0].between[1].where == "s.json:2:39: error: expect.differ[0].between[1]");
}

TEST_CASE("expect is a judgement, not rendering state: it is not part of the canonical case or its cache key",
          "[expect][scene]") {
    auto with = ffc::load_scene_text(
        swept_scene(R"({"finite": ["shim:*"], "differ": [{"between": ["mesa", "shim"], "why": "w"}]})"),
        "s.json");
    auto without = ffc::load_scene_text(
        R"({"name": "e", "size": [2, 2], "sweep": {"axes": [{"path": "clear_color", "name": "c", "values": [[0, 0, 0, 0], [1, 0, 0, 1]]}]}})",
        "s.json");
    REQUIRE(with.ok());
    REQUIRE(without.ok());
    REQUIRE(with->size() == 2);
    for (std::size_t i = 0; i < 2; ++i) {
        CHECK((*with)[i].canonical == (*without)[i].canonical);
        CHECK((*with)[i].canonical.find("expect") == std::string::npos);
        CHECK_FALSE((*with)[i].expect.empty());
        CHECK((*without)[i].expect.empty());
    }
}

TEST_CASE("Every expect validation error is exact: location, key path, bad value and what is expected",
          "[expect][scene]") {
    auto row = GENERATE(table<std::string, std::string>({
        {R"({"expect": {"finit": ["shim:*"]}})", "s.json:1:13: error: expect: unknown key \"finit\"; "
                                                 "expected one of finite, differ, broken; did you mean \"finite\"?"},
        {R"({"expect": []})",
         "s.json:1:12: error: expect: expected an object with keys finite, differ, broken, got an array"},
        {R"({"expect": {"broken": {}}})",
         "s.json:1:23: error: expect.broken: expected an array of {\"backends\", \"property\", \"why\"} objects, got "
         "an object"},
        {R"({"expect": {"broken": [{"backends": [], "property": "steps", "why": "w"}]}})",
         "s.json:1:37: error: expect.broken[0].backends: expected a non-empty array of backend names or families, got "
         "an empty array"},
        {R"({"expect": {"broken": [{"backends": ["mesa:*"], "why": "w"}]}})",
         "s.json:1:24: error: expect.broken[0]: missing key \"property\"; expected the curve property that breaks, "
         "e.g. \"steps\""},
        {R"({"expect": {"finite": "shim:*"}})",
         "s.json:1:23: error: expect.finite: expected an array of backend names or families, got a string"},
        {R"({"expect": {"finite": [1]}})", "s.json:1:24: error: expect.finite[0]: expected a backend name or "
                                           "family (\"mesa:llvmpipe\", \"shim:*\"), got a "
                                           "number"},
        {R"({"expect": {"finite": ["shim:*", "shim:*"]}})",
         "s.json:1:34: error: expect.finite[1]: \"shim:*\" is already expect.finite[0]; expected each "
         "backend once"},
        {R"({"expect": {"differ": {}}})", "s.json:1:23: error: expect.differ: expected an array of "
                                          "{\"between\", \"cases\", \"why\"} objects, got an object"},
        {R"({"expect": {"differ": [{"between": ["mesa", "shim"], "why": "w", "case": ["x"]}]}})",
         "s.json:1:66: error: expect.differ[0]: unknown key \"case\"; expected one of between, cases, why; "
         "did you mean "
         "\"cases\"?"},
        {R"({"expect": {"differ": [{"why": "w"}]}})",
         "s.json:1:24: error: expect.differ[0]: missing key \"between\"; expected the two backends that "
         "differ, e.g. "
         "[\"mesa:llvmpipe\", \"shim:spec\"]"},
        {R"({"expect": {"differ": [{"between": ["mesa"], "why": "w"}]}})",
         "s.json:1:36: error: expect.differ[0].between: expected an array of 2 backend names or families, "
         "got 1 element"},
        {R"({"expect": {"differ": [{"between": ["mesa", "mesa"], "why": "w"}]}})",
         "s.json:1:45: error: expect.differ[0].between[1]: \"mesa\" is also between[0]; expected two "
         "different backends"},
        {R"({"expect": {"differ": [{"between": ["mesa", "shim"]}]}})",
         "s.json:1:24: error: expect.differ[0]: missing key \"why\"; expected a sentence saying why these "
         "backends differ"},
        {R"({"expect": {"differ": [{"between": ["mesa", "shim"], "why": ""}]}})",
         "s.json:1:61: error: expect.differ[0].why: expected a sentence saying why these backends differ, "
         "got an empty "
         "string"},
        {R"({"expect": {"differ": [{"between": ["mesa", "shim"], "why": "w", "cases": ["c=1"]}]}})",
         "s.json:1:75: error: expect.differ[0].cases: the scene has no sweep, so its one case \"s\" has no "
         "label to "
         "select; expected no \"cases\" (the entry then applies to that case)"},
        {swept_scene(R"({"differ": [{"between": ["mesa", "shim"], "why": "w", "cases": ["c=1"]}]})"),
         "s.json:1:204: error: expect.differ[0].cases[0]: \"c=1\" is no case of this scene; expected the "
         "text after "
         "\"e/\" of one of its case ids: c=0:0:0:0, c=1:0:0:1"},
        {swept_scene(R"({"differ": [{"between": ["mesa", "shim"], "why": "w", "cases": []}]})"),
         "s.json:1:203: error: expect.differ[0].cases: expected a non-empty array of case labels (the text "
         "of a case id "
         "after \"e/\"), got an empty array"},
        {swept_scene(
             R"({"differ": [{"between": ["mesa", "shim"], "why": "w", "cases": ["c=1:0:0:1", "c=1:0:0:1"]}]})"),
         "s.json:1:217: error: expect.differ[0].cases[1]: \"c=1:0:0:1\" is already cases[0]; expected each "
         "case once"},
        {R"({"sweep": {"axes": [{"path": "expect.finite", "values": [1, 2]}]}})",
         "s.json:1:30: error: sweep.axes[0].path: \"expect\" cannot be swept; expected a key of the scene"},
    }));
    CAPTURE(std::get<0>(row));
    CHECK(error_of(std::get<0>(row)) == std::get<1>(row));
}

TEST_CASE("A backend pattern is a backend's name or a family KIND:*, checked with the backend-name parser",
          "[expect][backend]") {
    for (const char* good :
         {"mesa", "mesa:llvmpipe", "mesa:softpipe", "shim", "shim:spec", "mesa:*", "shim:*", "osmesa:*"}) {
        CAPTURE(good);
        auto status = ffc::check_backend_pattern(pattern(good));
        CHECK(status.ok());
    }
    CHECK(ffc::check_backend_pattern(pattern("vulkan:*")).error().message ==
          "s.json:1:2: error: expect.finite[0]: \"vulkan:*\" is not a backend family; expected mesa:*, "
          "osmesa:* or "
          "shim:*, or one backend's name");
    CHECK(ffc::check_backend_pattern(pattern("shim*")).error().message ==
          "s.json:1:2: error: expect.finite[0]: \"shim*\" is not a backend family; expected mesa:*, osmesa:* "
          "or "
          "shim:*, or one backend's name");
    CHECK(ffc::check_backend_pattern(pattern("mesa:swrast")).error().message ==
          "s.json:1:2: error: expect.finite[0]: backend \"mesa:swrast\": unknown Mesa driver \"swrast\"; "
          "expected "
          "llvmpipe or softpipe (or a family: mesa:*, osmesa:*, shim:*)");
    // The parser's own message names the right values, whatever backends it knows.
    const std::string unknown = ffc::check_backend_pattern(pattern("vulkan")).error().message;
    CHECK(unknown.rfind(
              "s.json:1:2: error: expect.finite[0]: unknown backend \"vulkan\"; expected one of mesa, ", 0) ==
          0);

    // Names match after the parser normalises them; families match every backend of their kind.
    CHECK(ffc::pattern_matches(pattern("shim"), backend("shim:llvmpipe")));
    CHECK(ffc::pattern_matches(pattern("shim:llvmpipe"), backend("shim")));
    CHECK(ffc::pattern_matches(pattern("mesa"), backend("mesa:llvmpipe")));
    CHECK_FALSE(ffc::pattern_matches(pattern("mesa"), backend("mesa:softpipe")));
    CHECK_FALSE(ffc::pattern_matches(pattern("shim:spec"), backend("shim:llvmpipe")));
    CHECK(ffc::pattern_matches(pattern("shim:*"), backend("shim:spec")));
    CHECK(ffc::pattern_matches(pattern("mesa:*"), backend("mesa:softpipe")));
    CHECK_FALSE(ffc::pattern_matches(pattern("mesa:*"), backend("shim:llvmpipe")));
    CHECK_FALSE(ffc::pattern_matches(pattern("osmesa:*"), backend("mesa:llvmpipe")));
}

TEST_CASE(
    "A known deviation applies when the run's pair is its pair in either order; the first such entry decides",
    "[expect][run]") {
    ffc::Expectation expect;
    expect.finite = {pattern("shim:*")};
    expect.differ.push_back({{pattern("mesa:llvmpipe"), pattern("shim:spec")}, "first", "expect.differ[0]"});
    expect.differ.push_back({{pattern("mesa:*"), pattern("shim:*")}, "second", "expect.differ[1]"});

    auto straight = ffc::apply_expectation(expect, backend("mesa:llvmpipe"), backend("shim:spec"));
    REQUIRE(straight.deviation);
    CHECK(straight.deviation->why == "first");
    CHECK_FALSE(straight.finite_ref);
    CHECK(straight.finite_test);
    auto swapped = ffc::apply_expectation(expect, backend("shim:spec"), backend("mesa:llvmpipe"));
    REQUIRE(swapped.deviation);
    CHECK(swapped.deviation->why == "first");
    CHECK(swapped.finite_ref);
    CHECK_FALSE(swapped.finite_test);
    auto family = ffc::apply_expectation(expect, backend("mesa:softpipe"), backend("shim:llvmpipe"));
    REQUIRE(family.deviation);
    CHECK(family.deviation->why == "second");
    auto neither = ffc::apply_expectation(expect, backend("mesa:llvmpipe"), backend("mesa:softpipe"));
    CHECK_FALSE(neither.deviation);
    CHECK_FALSE(neither.applies());
}

TEST_CASE("A case is judged inverted where a deviation is known: out of tolerance is xfail, within is xpass",
          "[expect][run]") {
    const ffc::Image ref = frame(), test = frame();
    ffc::AppliedExpectation none;
    CHECK(ffc::judge_case(true, ref, test, none, "mesa:llvmpipe", "shim:spec").status ==
          ffc::CaseStatus::pass);
    CHECK(ffc::judge_case(false, ref, test, none, "mesa:llvmpipe", "shim:spec").status ==
          ffc::CaseStatus::fail);
    CHECK(ffc::judge_case(false, ref, test, none, "mesa:llvmpipe", "shim:spec").message.empty());

    ffc::AppliedExpectation known;
    known.deviation = ffc::KnownDeviation{
        {pattern("mesa:*"), pattern("shim:spec")}, "Mesa clamps NaN to 1", "expect.differ[2]"};
    auto xfail = ffc::judge_case(false, ref, test, known, "mesa:llvmpipe", "shim:spec");
    CHECK(xfail.status == ffc::CaseStatus::xfail);
    CHECK(xfail.message == "known deviation (expect.differ[2], mesa:* vs shim:spec): Mesa clamps NaN to 1");
    auto xpass = ffc::judge_case(true, ref, test, known, "mesa:llvmpipe", "shim:spec");
    CHECK(xpass.status == ffc::CaseStatus::xpass);
    CHECK(xpass.message ==
          "the known deviation is gone: within tolerance, where expect.differ[2] (mesa:* vs "
          "shim:spec) expects a difference (\"Mesa clamps NaN to 1\"); update the scene's expect");
}

TEST_CASE(
    "A NaN or Inf in the float buffer of a backend that must be finite fails the case, naming pixel, channel "
    "and value",
    "[expect][run]") {
    ffc::Image ref = frame(), test = frame();
    test.rgba_float[1 * 4 + 1] = std::numeric_limits<float>::quiet_NaN(); // pixel (1,0), green
    test.rgba_float[1 * 4 + 3] = std::numeric_limits<float>::infinity();
    ref.rgba_float[2] = -std::numeric_limits<float>::infinity(); // pixel (0,0), blue

    ffc::AppliedExpectation finite_test;
    finite_test.finite_test = true;
    auto v = ffc::judge_case(true, ref, test, finite_test, "mesa:llvmpipe", "shim:spec");
    CHECK(v.status == ffc::CaseStatus::fail);
    CHECK(v.message ==
          "expect.finite: shim:spec wrote NaN at pixel (1,0) channel G (2 non-finite samples in the "
          "frame); expected no NaN or Inf in its float buffer");

    // The reference is not checked unless a pattern names it; then its -Inf fails the case too.
    finite_test.finite_ref = true;
    test = frame();
    auto r = ffc::judge_case(true, ref, test, finite_test, "mesa:llvmpipe", "shim:spec");
    CHECK(r.status == ffc::CaseStatus::fail);
    CHECK(r.message ==
          "expect.finite: mesa:llvmpipe wrote -Inf at pixel (0,0) channel B (1 non-finite samples in the "
          "frame); expected no NaN or Inf in its float buffer");

    // A finite violation is a failure even where a deviation is known: it is no xfail.
    ffc::AppliedExpectation both = finite_test;
    both.deviation = ffc::KnownDeviation{{pattern("mesa:*"), pattern("shim:spec")}, "w", "expect.differ[0]"};
    CHECK(ffc::judge_case(false, ref, test, both, "mesa:llvmpipe", "shim:spec").status ==
          ffc::CaseStatus::fail);

    // Unchecked sides may hold anything.
    ffc::AppliedExpectation unchecked;
    CHECK(ffc::judge_case(true, ref, frame(), unchecked, "mesa:llvmpipe", "shim:spec").status ==
          ffc::CaseStatus::pass);
}
