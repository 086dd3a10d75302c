// The Mesa reference backend in-process: names, identity, and that one context serves many cases
// without one case's state leaking into the next.
#include "run.h"

#include "ffconform/backend.h"
#include "ffconform/case.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

namespace {

// The default suite as `ffconform run default` selects it (app/run.h), in its order.
std::vector<ffc::Case> default_suite() {
    auto selection = ffc::select_cases({"default"}, {}, std::nullopt);
    REQUIRE(selection);
    return selection->cases;
}

bool same_frame(const ffc::Image& a, const ffc::Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba8 == b.rgba8 && a.coverage == b.coverage &&
           a.rgba_float.size() == b.rgba_float.size() &&
           std::memcmp(a.rgba_float.data(), b.rgba_float.data(), a.rgba_float.size() * sizeof(float)) == 0;
}

} // namespace

TEST_CASE("backend names parse to their normalised form, and bad ones name what works", "[reference]") {
    auto [name, normalised] = GENERATE(table<std::string, std::string>({
        {"mesa", "mesa:llvmpipe"}, {"mesa:llvmpipe", "mesa:llvmpipe"}, {"mesa:softpipe", "mesa:softpipe"}}));
    CAPTURE(name);
    auto spec = ffc::parse_backend_name(name);
    REQUIRE(spec);
    CHECK(spec->name == normalised);
    CHECK(spec->kind == ffc::BackendKind::mesa);
    CHECK(ffc::parse_backend_name("mesa:lavapipe").error().message ==
          "backend \"mesa:lavapipe\": unknown Mesa driver \"lavapipe\"; expected llvmpipe or softpipe");
    CHECK(ffc::parse_backend_name("osmesa:").error().message ==
          "backend \"osmesa:\": no library path; expected osmesa:PATH, e.g. osmesa:/usr/lib/x86_64-linux-gnu/libOSMesa.so.8");
}

TEST_CASE("llvmpipe renders every default case the same whatever case came before it", "[reference][mesa]") {
    const auto cases = default_suite();
    REQUIRE(cases.size() >= 20);
    auto spec = ffc::parse_backend_name("mesa:llvmpipe");
    REQUIRE(spec);
    ffc::OpenError error;
    auto backend = ffc::open_osmesa_backend(*spec, error);
    REQUIRE(backend);
    CHECK(backend->identity().renderer.rfind("llvmpipe", 0) == 0);
    CHECK(backend->identity().library.find("libOSMesa.so.8") != std::string::npos);

    std::vector<ffc::Image> forward;
    for (const auto& c : cases) {
        auto frame = backend->render(*c.scene);
        if (!frame) FAIL(c.id + ": " + frame.error().message);
        forward.push_back(std::move(*frame));
    }
    // Backwards, so each case follows a different one than before: any state left behind shows.
    std::size_t same = 0;
    for (std::size_t i = cases.size(); i-- > 0;) {
        CAPTURE(cases[i].id);
        auto frame = backend->render(*cases[i].scene);
        REQUIRE(frame);
        CHECK(same_frame(*frame, forward[i]));
        same += same_frame(*frame, forward[i]);
    }
    CHECK(same == cases.size());
    // The frames are real: something was drawn and lit in every case.
    for (std::size_t i = 0; i < cases.size(); ++i) {
        CAPTURE(cases[i].id);
        CHECK(std::count(forward[i].coverage.begin(), forward[i].coverage.end(), 1) > 0);
    }
}

TEST_CASE("shade_model phong renders on Mesa through the generated GLSL program, with fixed function's coverage",
          "[reference][mesa][phong]") {
    auto cases = ffc::load_scene_file(std::string(FFCONFORM_SOURCE_DIR) + "/scenes/suites/default/phong.json");
    REQUIRE(cases);
    const ffc::Case phong = cases->front(); // phong/scene=coarse_sphere
    REQUIRE(phong.id == "phong/scene=coarse_sphere");
    // The same case with GL's default shade model (smooth): the parameter put back to its default.
    REQUIRE(phong.scene->shade_model == ffc::scene::Scene::Shade::Phong);
    auto smooth = ffc::scene::with_default(*phong.scene, "shade_model");
    REQUIRE(smooth);
    REQUIRE(smooth->shade_model == ffc::scene::Scene::Shade::Smooth);
    auto spec = ffc::parse_backend_name("mesa:llvmpipe");
    ffc::OpenError error;
    auto backend = ffc::open_osmesa_backend(*spec, error);
    REQUIRE(backend);
    auto gouraud = backend->render(*smooth);
    auto per_pixel = backend->render(*phong.scene);
    REQUIRE(gouraud);
    REQUIRE(per_pixel);
    // ftransform() keeps the fixed-function position: the same pixels are drawn.
    CHECK(per_pixel->coverage == gouraud->coverage);
    // The lighting differs (a per-pixel highlight), but both are lit from the same state.
    std::size_t differing = 0;
    int brightest_phong = 0, brightest_gouraud = 0;
    for (std::size_t i = 0; i < gouraud->rgba8.size(); i += 4) {
        differing += gouraud->rgba8[i] != per_pixel->rgba8[i];
        brightest_phong = std::max<int>(brightest_phong, per_pixel->rgba8[i]);
        brightest_gouraud = std::max<int>(brightest_gouraud, gouraud->rgba8[i]);
    }
    CHECK(differing > 100);
    CHECK(brightest_phong > 200);
    // After a phong case the fixed-function pipeline is back: smooth renders as before.
    auto again = backend->render(*smooth);
    REQUIRE(again);
    CHECK(same_frame(*again, *gouraud));
}

TEST_CASE("a frame whose width is not a multiple of 4 reads its coverage pixel for pixel, rows unpadded",
          "[reference][mesa]") {
    // A quad over the left half of NDC (identity matrices): columns 0-2 of 6 drawn in every row, 3-5 not.
    auto cases = ffc::load_scene_text(R"({"name": "odd-width", "size": [6, 5], "objects": [{"type": "triangles",
        "positions": [[-1, -1, 0], [0, -1, 0], [0, 1, 0], [-1, -1, 0], [0, 1, 0], [-1, 1, 0]]}]})",
                                      "odd-width.json");
    REQUIRE(cases);
    auto spec = ffc::parse_backend_name("mesa:llvmpipe");
    REQUIRE(spec);
    ffc::OpenError error;
    auto backend = ffc::open_osmesa_backend(*spec, error);
    REQUIRE(backend);
    auto frame = backend->render(*(*cases)[0].scene);
    REQUIRE(frame);
    REQUIRE(frame->coverage.size() == 30);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 6; ++x) {
            CAPTURE(x, y);
            CHECK(int(frame->coverage[std::size_t(y * 6 + x)]) == (x < 3 ? 1 : 0));
        }
}
