// The fuzzer's scenes (scenes/include/ffconform/fuzz.h): deterministic by seed, legal, and wide.
#include "ffconform/coverage.h"
#include "ffconform/fuzz.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace ffc;

TEST_CASE("The fuzzer's generator is SplitMix64, so a seed gives the same numbers with every standard library", "[fuzz]") {
    // SplitMix64's published first outputs from state 0 (and its unit() the top 53 bits over 2^53).
    FuzzRandom rng(0);
    CHECK(rng.next() == 0xe220a8397b1dcdafull);
    CHECK(rng.next() == 0x6e789e6aa1b965f4ull);
    CHECK(rng.next() == 0x06c45d188009454full);
    FuzzRandom unit(0);
    CHECK(unit.unit() == static_cast<double>(0xe220a8397b1dcdafull >> 11) * 0x1.0p-53);
    FuzzRandom ints(42);
    for (int i = 0; i < 1000; ++i) {
        const int x = ints.integer(-3, 5);
        REQUIRE(x >= -3);
        REQUIRE(x <= 5);
    }
}

TEST_CASE("The same seed gives the same scenes, and case K is the same whatever the count", "[fuzz]") {
    auto ten = fuzz_cases(7, 10);
    auto again = fuzz_cases(7, 10);
    REQUIRE(ten);
    REQUIRE(again);
    for (std::size_t i = 0; i < 10; ++i) {
        CAPTURE(i);
        CHECK((*ten)[i].canonical == (*again)[i].canonical);
        auto alone = fuzz_case(7, i);
        REQUIRE(alone);
        CHECK(alone->canonical == (*ten)[i].canonical);
        CHECK(alone->id == "fuzz/seed=7/i=" + std::to_string(i));
    }
    auto other = fuzz_cases(8, 10);
    REQUIRE(other);
    int same = 0;
    for (std::size_t i = 0; i < 10; ++i) same += (*other)[i].canonical == (*ten)[i].canonical;
    CHECK(same == 0);
}

TEST_CASE("Every generated scene is what its scene file gives: the canonical text parses back to the same scene", "[fuzz]") {
    auto cases = fuzz_cases(1, 300);
    REQUIRE(cases);
    for (const Case& c : *cases) {
        CAPTURE(c.id);
        auto back = scene::parse_canonical(c.canonical);
        REQUIRE(back);
        CHECK(*back == *c.scene);
    }
}

TEST_CASE("252 cases of seed 1 exercise every row of the coverage table, extremes included", "[fuzz]") {
    // 252 is the smallest count of seed 1 with no zero row (251 leaves GL_LIGHT0.spot_cutoff = 0 unexercised).
    auto cases = fuzz_cases(1, 252);
    REQUIRE(cases);
    const auto& rows = coverage_classes();
    std::vector<int> counts(rows.size(), 0);
    for (const Case& c : *cases) {
        auto exercised = classes_exercised(*c.scene);
        REQUIRE(exercised);
        for (std::size_t i : *exercised) ++counts[i];
    }
    // The call-order rows (scene key "calls") are the call-order suite's: fuzz states no calls.
    std::string unexercised;
    for (std::size_t i = 0; i < rows.size(); ++i)
        // The fuzzer generates no stated calls, no evaluator objects (bezier_patch) and no textures yet: their rows
        // (and the colour control's, which counts only where a texture is on) are the suites' to cover.
        if (counts[i] == 0 && rows[i].parameter.rfind("calls.", 0) != 0 && rows[i].parameter.rfind("evaluator.", 0) != 0 &&
            rows[i].parameter.rfind("texture", 0) != 0 && rows[i].parameter != "light_model.color_control")
            unexercised += rows[i].parameter + " = " + rows[i].value_class + "; ";
    CHECK(unexercised == "");
}

TEST_CASE("A scene where Mesa reads a value GL leaves undefined is named a known deviation and renders isolated", "[fuzz]") {
    bool seen = false;
    auto cases = fuzz_cases(1, 300);
    REQUIRE(cases);
    for (const Case& c : *cases) {
        const bool bug = c.scene->lighting && c.scene->two_side && c.scene->color_material &&
                         c.scene->color_material_face == GL_BACK;
        CAPTURE(c.id);
        CHECK(known_mesa_deviation(*c.scene) == (bug ? "color-material-back" : ""));
        CHECK(c.scene->isolate.empty() == !bug);
        seen = seen || bug;
    }
    CHECK(seen);
}
