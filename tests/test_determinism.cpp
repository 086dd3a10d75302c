// run --check-determinism's comparison of two renders of one reference frame (docs/determinism.md).
#include "ffconform/evaluate.h"

#include <catch2/catch.hpp>

using namespace ffc;

namespace {
Image frame(int w, int h) {
    Image image;
    image.width = w;
    image.height = h;
    image.rgba8.assign(std::size_t(w * h * 4), 10);
    image.coverage.assign(std::size_t(w * h), 1);
    image.rgba_float.assign(std::size_t(w * h * 4), 0.25f);
    return image;
}
} // namespace

TEST_CASE("two equal renders are stable", "[determinism]") {
    const auto d = compare_renders(frame(4, 4), frame(4, 4));
    CHECK(d.stable);
    CHECK(d.pixels_differing == 0);
    CHECK(d.max_abs_lsb == 0);
}

TEST_CASE("any 8-bit value or coverage bit that differs makes the renders unstable, counted per pixel",
          "[determinism]") {
    Image a = frame(4, 4), b = frame(4, 4);
    b.rgba8[0 * 4 + 1] = 11;  // pixel 0, green: 1 LSB
    b.rgba8[0 * 4 + 2] = 250; // pixel 0, blue: 240 LSB (the same pixel, counted once)
    b.rgba8[5 * 4 + 3] = 9;   // pixel 5, alpha
    b.coverage[7] = 0;        // pixel 7 drawn in one render only
    b.rgba_float[9 * 4] = 0.5f; // float values alone do not count: the check is on what is judged, 8-bit and coverage
    const auto d = compare_renders(a, b);
    CHECK_FALSE(d.stable);
    CHECK(d.pixels_differing == 3);
    CHECK(d.max_abs_lsb == 240);
}

TEST_CASE("renders of different sizes are unstable in every pixel", "[determinism]") {
    const auto d = compare_renders(frame(4, 4), frame(2, 2));
    CHECK_FALSE(d.stable);
    CHECK(d.pixels_differing == 16);
}

TEST_CASE("an isolated case is one whose scene gives a reason", "[determinism]") {
    auto cases = load_scene_text(R"({"name": "q", "isolate": "reads a stale value"})", "x.json");
    REQUIRE(cases);
    CHECK(isolated((*cases)[0]));
    auto plain = load_scene_text(R"({"name": "q"})", "x.json");
    REQUIRE(plain);
    CHECK_FALSE(isolated((*plain)[0]));
}
