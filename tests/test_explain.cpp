// ffconform explain (evaluate/include/ffconform/explain.h, app/explain.cpp): the traced terms are the vertex stage's,
// the verdict follows the lit vertex colours, and bad input is one line with exit 2.
#include "cli_helpers.h"

#include "ffconform/explain.h"
#include "ffshim/fragment_light.h"
#include "ffshim/cpu_caps.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cstring>
#include <filesystem>
#include <set>

namespace {

using namespace ffc;

std::vector<Case> default_suite() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(test::source_path("scenes/suites/default")))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::vector<Case> cases;
    for (const auto& f : files) {
        auto loaded = load_scene_file(f.string());
        REQUIRE(loaded);
        for (auto& c : *loaded) {
            // explain works on triangles: the line and point cases (issue 17) are not its input, nor are cases
            // with user clip planes or a scissor box, which its covering-triangle render does not apply yet.
            const bool triangles = std::all_of(c.scene->objects.begin(), c.scene->objects.end(), [](const auto& o) {
                return o.primitive == scene::Primitive::Triangles;
            });
            // Issue 17: nor bitmaps (glBitmap in the calls), fog, the alpha test, polygon stipple, unfilled faces,
            // polygon offset or blending, which explain does not trace or apply.
            const bool bitmaps = std::any_of(c.scene->calls.begin(), c.scene->calls.end(),
                                             [](const auto& call) { return call.call == "glBitmap"; });
            if (triangles && c.scene->clip_planes.empty() && !c.scene->scissor && !bitmaps &&
                !c.scene->fog && !c.scene->alpha_test && !c.scene->polygon_stipple &&
                c.scene->polygon_front == GL_FILL && c.scene->polygon_back == GL_FILL && !c.scene->polygon_offset &&
                !c.scene->blend)
                cases.push_back(std::move(c));
        }
    }
    return cases;
}

Case case_named(const std::string& file, const std::string& id) {
    auto loaded = load_scene_file(test::source_path(file));
    REQUIRE(loaded);
    for (auto& c : *loaded)
        if (c.id == id) return c;
    FAIL("no case " << id << " in " << file);
    return {};
}

static_assert(sizeof(ffshim::VertexIn) == 15 * sizeof(float), "a vertex is its 15 floats (position, normal, colour, texture coordinate)");

bool same_bits(const glm::vec4& a, const glm::vec4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

ffshim::Arithmetic arithmetic(ffshim::Profile profile, bool fma) {
    ffshim::Arithmetic a;
    a.profile = profile;
    a.fma = fma;
    return a;
}

std::string worker_program() {
    const std::string worker = std::string(FFCONFORM_BINARY_DIR) + "/lib/ffconform/ffconform-worker";
    return std::filesystem::exists(worker) ? worker : test::ffconform_binary();
}

// Sides with one worker each, as the CLI makes them.
void open_sides(Side (&sides)[2], const std::string& ref, const std::string& test) {
    const std::string* names[2] = {&ref, &test};
    for (int k = 0; k < 2; ++k) {
        sides[k].label = k ? "test" : "ref";
        auto spec = parse_backend_name(*names[k]);
        REQUIRE(spec);
        sides[k].spec = *spec;
        sides[k].workers.clear();
        sides[k].workers.push_back(std::make_unique<Worker>());
    }
}

EvaluateOptions evaluate_options() {
    EvaluateOptions o;
    o.executable = worker_program();
    o.timeout_s = 60;
    return o;
}

Image render(Side& side, const Case& c) {
    RenderOutcome r = render_on_worker(side, 0, c.canonical, c.width, c.height, evaluate_options());
    REQUIRE(r.kind == RenderOutcome::Kind::ok);
    return std::move(r.image);
}

// The colour a profile's pipeline gives a vertex's fragment when the vertex is drawn as a point: primary plus
// secondary (RGB) per vertex, or the per-pixel program on the vertex's varyings (shade model phong).
std::array<float, 4> profile_point_color(const ffshim::VertexState& state, const ffshim::VertexIn& in,
                                         const ffshim::Arithmetic& ar, bool back) {
    ffshim::VertexStage stage;
    stage.configure(state, ar);
    ffshim::VertexOut out;
    stage.run(&in, &out, 1);
    glm::vec4 c;
    if (state.per_pixel) {
        ffshim::FragmentLighting fragment;
        fragment.configure(state.lighting, ar, state.specular);
        ffshim::FragmentIn f;
        f.eye_position = out.eye_position;
        f.eye_normal = out.eye_normal;
        f.color = out.vertex_color;
        f.front = !back;
        c = fragment.shade(f);
    } else {
        const int face = back ? 1 : 0;
        c = out.color[face][0];
        if (state.lighting.enabled && state.lighting.model.separate_specular)
            for (int k = 0; k < 3; ++k) c[k] = c[k] + out.color[face][1][k];
    }
    return {c.x, c.y, c.z, c.w};
}

// A bezier_patch: its vertices are GL's (glEvalMesh2), which explain does not trace yet; nor does its covering-
// triangle render apply user clip planes or a scissor box (issue 17) yet.
bool has_evaluated_object(const ffc::scene::Scene& s) {
    if (!s.clip_planes.empty() || s.scissor) return true;
    // Issue 17: bitmaps (glBitmap in the scene's calls) are pixels explain does not trace.
    for (const auto& call : s.calls)
        if (call.call == "glBitmap") return true;
    if (s.fog) return true; // issue 17: nor fog
    if (s.alpha_test || s.polygon_stipple) return true; // issue 17: alpha test and polygon stipple
    // Issue 17: polygon mode and offset, not modelled by explain yet.
    if (s.polygon_front != GL_FILL || s.polygon_back != GL_FILL || s.polygon_offset) return true;
    if (s.blend) return true; // issue 17, blending: not modelled by explain yet
    for (const auto& o : s.objects)
        if (o.type == ffc::scene::ObjectType::BezierPatch) return true;
    return false;
}

} // namespace

TEST_CASE("VertexStage::trace lights every vertex of the default suite to run()'s colours, bit for bit",
          "[explain][shim]") {
    const bool fma = ffshim::detect_cpu_caps().llvmpipe_fma();
    const ffshim::Arithmetic profiles[] = {arithmetic(ffshim::Profile::llvmpipe, fma),
                                           arithmetic(ffshim::Profile::llvmpipe, false),
                                           arithmetic(ffshim::Profile::softpipe, false),
                                           arithmetic(ffshim::Profile::spec, false)};
    std::size_t vertices = 0, mismatches = 0, lit = 0;
    // Under the sanitizers every fourth case (the same code; the release build traces them all).
#ifdef FFCONFORM_SANITIZED
    constexpr std::size_t kEvery = 4;
#else
    constexpr std::size_t kEvery = 1;
#endif
    std::size_t index = 0;
    for (const Case& c : default_suite()) {
        if (index++ % kEvery != 0) continue;
        CAPTURE(c.id);
        if (has_evaluated_object(*c.scene)) continue; // explain traces generated triangles, not evaluators' vertices
        auto captured = capture_shim_vertices(*c.scene);
        REQUIRE(captured);
        for (std::size_t s = 0; s < captured->states.size(); ++s) {
            // Per-pixel state is traced as per-vertex lighting: compare with run() lighting per vertex.
            ffshim::VertexState state = captured->states[s];
            state.per_pixel = false;
            // Every distinct vertex (a mesh submits each about six times, once per triangle around it).
            std::vector<ffshim::VertexIn> in;
            std::set<std::array<std::uint32_t, 11>> seen;
            for (std::size_t v = 0; v < captured->vertices.size(); ++v) {
                if (captured->state_of[v] != s) continue;
                std::array<std::uint32_t, 11> key;
                std::memcpy(key.data(), &captured->vertices[v], sizeof key);
                if (seen.insert(key).second) in.push_back(captured->vertices[v]);
            }
            lit += state.lighting.enabled ? in.size() : 0;
            for (const ffshim::Arithmetic& ar : profiles) {
                ffshim::VertexStage stage;
                stage.configure(state, ar); // the specialised programs every draw runs
                std::vector<ffshim::VertexOut> out(in.size());
                stage.run(in.data(), out.data(), in.size());
                for (std::size_t v = 0; v < in.size(); ++v) {
                    ffshim::VertexTrace trace;
                    bool same = stage.trace(in[v], trace);
                    ++vertices;
                    for (int f = 0; f < 2; ++f)
                        for (int w = 0; w < 2; ++w) same = same && same_bits(trace.color[f][w], out[v].color[f][w]);
                    mismatches += !same;
                }
            }
        }
    }
    INFO(vertices << " vertex traces (" << lit << " lit vertices per profile)");
    CHECK(vertices > 10000 / kEvery);
    CHECK(mismatches == 0);
}

TEST_CASE("The traced terms add up to the traced sum", "[explain][shim]") {
    // A point light with attenuation and a spot, specular, one vertex: the sum is the scene colour plus every
    // light's ambient, diffuse and specular contribution, added in that order in float.
    const Case c = case_named("scenes/suites/default/spot.json", "spot/cutoff=45,exponent=8");
    auto captured = capture_shim_vertices(*c.scene);
    REQUIRE(captured);
    REQUIRE(!captured->vertices.empty());
    ffshim::VertexStage stage;
    stage.configure(captured->states[0], arithmetic(ffshim::Profile::softpipe, false));
    std::size_t checked = 0;
    for (std::size_t v = 0; v < captured->vertices.size(); v += 97) {
        ffshim::VertexTrace t;
        REQUIRE(stage.trace(captured->vertices[v], t));
        REQUIRE(t.lit);
        glm::vec3 sum(t.face[0].scene);
        for (const ffshim::LightTerms& l : t.face[0].lights)
            for (const glm::dvec3& term : {l.ambient, l.diffuse, l.specular}) sum += glm::vec3(term);
        CHECK(sum == glm::vec3(t.face[0].primary));
        ++checked;
    }
    CHECK(checked > 10);
}

TEST_CASE("On every default-suite case shim:llvmpipe vs mesa:softpipe, explain's verdict agrees with whether the "
          "vertex colours differ",
          "[explain][mesa][.suite]") {
    // Per case a differing pixel where there is one, else a covered pixel near the centre; the verdict must say
    // lighting (or both) exactly when the covering triangles' lit vertex colours differ, which is computed here from
    // the shim's two profiles alone (each bit-exact with its driver). Each side's own colours (the vertices drawn as
    // points) must also equal its profile's: the measurement docs/mesa-facts.md, "Lit vertex colours", records.
    Side sides[2];
    open_sides(sides, "mesa:softpipe", "shim:llvmpipe");
    const ffshim::Arithmetic ar[2] = {arithmetic(ffshim::Profile::softpipe, false),
                                      arithmetic(ffshim::Profile::llvmpipe, ffshim::detect_cpu_caps().llvmpipe_fma())};
    std::size_t cases = 0, differing = 0, lighting = 0, vertices = 0, back_faces = 0;
    std::vector<std::string> inexact;
    for (const Case& c : default_suite()) {
        CAPTURE(c.id);
        if (has_evaluated_object(*c.scene)) continue; // explain traces generated triangles, not evaluators' vertices
        const Image frames[2] = {render(sides[0], c), render(sides[1], c)};
        long pick = -1, covered = -1;
        double best = 1e30;
        for (std::size_t i = 0; i < frames[0].pixel_count(); ++i) {
            const bool differ = frames[0].coverage[i] != frames[1].coverage[i] ||
                                std::memcmp(&frames[0].rgba8[4 * i], &frames[1].rgba8[4 * i], 4) != 0;
            if (differ && pick < 0) pick = static_cast<long>(i);
            if (frames[0].coverage[i] && frames[1].coverage[i]) {
                const double dx = double(i % c.width) - c.width / 2.0, dy = double(i / c.width) - c.height / 2.0;
                if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, covered = static_cast<long>(i);
            }
        }
        differing += pick >= 0;
        if (pick < 0) pick = covered;
        REQUIRE(pick >= 0);
        const Image* const given[2] = {&frames[0], &frames[1]};
        CAPTURE(pick % c.width, pick / c.width);
        auto outcome = explain_pixel(c, int(pick % c.width), int(pick / c.width), sides, evaluate_options(), &given);
        REQUIRE(std::holds_alternative<Explanation>(outcome));
        const Explanation& e = std::get<Explanation>(outcome);
        auto captured = capture_shim_vertices(*c.scene);
        REQUIRE(captured);
        bool expected = false, exact = true;
        for (const ExplainedVertex& v : e.vertices) {
            const std::size_t g = 3 * v.triangle + v.vertex % 3;
            const ffshim::VertexState& state = captured->states[captured->state_of[g]];
            for (int back = 0; back < (e.two_side ? 2 : 1); ++back) {
                const auto a = profile_point_color(state, captured->vertices[g], ar[0], back);
                const auto b = profile_point_color(state, captured->vertices[g], ar[1], back);
                expected = expected || colors_differ(a, b);
                if (!c.scene->lighting) continue;
                // The drivers' own colours through the points are their profiles' colours.
                const SideVertexColor* own[2] = {&v.side[0], &v.side[1]};
                for (int k = 0; k < 2; ++k) {
                    CAPTURE(k, back, v.triangle, v.vertex);
                    REQUIRE((back ? own[k]->back_drawn : own[k]->drawn));
                    exact = exact && !colors_differ(back ? own[k]->back : own[k]->front, k ? b : a);
                }
                back_faces += back;
            }
            ++vertices;
        }
        ++cases;
        if (!exact) {
            // A driver's own colour that is not its profile's: the profiles cannot judge this case. There is none
            // since the shim keeps Mesa's matrix flags (model_materials' glScale'd transforms were 14 such cases).
            inexact.push_back(c.id);
            continue;
        }
        CHECK(e.vertex_colors_differ == expected);
        CHECK((e.verdict != ExplainVerdict::raster) == expected);
        lighting += expected;
    }
    INFO(cases << " cases, " << differing << " with a differing pixel, " << lighting << " with differing vertex colours, "
               << vertices << " vertices, " << back_faces << " back-face colours; " << inexact.size()
               << " where a driver's own colour is not its profile's");
    CHECK(cases > 50);
    CHECK(lighting > 0);
    CHECK(back_faces > 0);
    CAPTURE(inexact);
    CHECK(inexact.empty());
}

TEST_CASE("explain on a lighting mismatch says lighting", "[explain][mesa]") {
    // shim:spec lights in double: inside the spot every lit vertex colour differs from llvmpipe's float, while the
    // interior pixel's triangle is the same on both sides.
    const Case c = case_named("scenes/suites/default/spot.json", "spot/cutoff=45,exponent=8");
    Side sides[2];
    open_sides(sides, "mesa:llvmpipe", "shim:spec");
    auto outcome = explain_pixel(c, c.width / 2, c.height / 2, sides, evaluate_options());
    REQUIRE(std::holds_alternative<Explanation>(outcome));
    const Explanation& e = std::get<Explanation>(outcome);
    CHECK(e.pixel[0].triangle >= 0);
    CHECK(e.pixel[0].triangle == e.pixel[1].triangle);
    CHECK(e.vertex_colors_differ);
    CHECK(e.verdict == ExplainVerdict::lighting);
    CHECK(e.profile.name == "shim:spec");
    const auto json = explanation_json(e);
    CHECK(json["verdict"] == "lighting");
    REQUIRE(json["vertices"].size() == 3);
    for (const char* key : {"light", "vp", "distance", "attenuation", "spot_cos", "cos_cutoff", "spot", "n_dot_l",
                            "n_dot_h", "specular_power", "ambient", "diffuse", "specular"})
        CHECK(json["vertices"][0]["lights"][0].contains(key));
}

TEST_CASE("explain on a pure coverage mismatch says raster", "[explain]") {
    // llvmpipe's and softpipe's fill rules differ on edges through pixel centres (softpipe's takes the right and top
    // edges): a pixel on the edge between two flat triangles of different colours belongs to the one on one side
    // and the other on the other. Unlit, their vertex colours cannot differ.
    const Case c = case_named("scenes/suites/default/unlit.json", "unlit/shade=flat");
    Side sides[2];
    open_sides(sides, "shim:llvmpipe", "shim:softpipe");
    const Image frames[2] = {render(sides[0], c), render(sides[1], c)};
    long pick = -1;
    for (std::size_t i = 0; i < frames[0].pixel_count() && pick < 0; ++i)
        if (std::memcmp(&frames[0].rgba8[4 * i], &frames[1].rgba8[4 * i], 4) != 0) pick = static_cast<long>(i);
    REQUIRE(pick >= 0);
    const Image* const given[2] = {&frames[0], &frames[1]};
    auto outcome = explain_pixel(c, int(pick % c.width), int(pick / c.width), sides, evaluate_options(), &given);
    REQUIRE(std::holds_alternative<Explanation>(outcome));
    const Explanation& e = std::get<Explanation>(outcome);
    CHECK(e.pixel_differs);
    CHECK(e.coverage_differs);
    CHECK_FALSE(e.vertex_colors_differ);
    CHECK(e.verdict == ExplainVerdict::raster);
}

TEST_CASE("explain's verdict: raster without a colour difference, lighting with one, both with a coverage difference too",
          "[explain]") {
    CHECK(explain_verdict(false, false) == ExplainVerdict::raster);
    CHECK(explain_verdict(false, true) == ExplainVerdict::raster);
    CHECK(explain_verdict(true, false) == ExplainVerdict::lighting);
    CHECK(explain_verdict(true, true) == ExplainVerdict::both);
    CHECK_FALSE(colors_differ({0.0f, 1, 1, 1}, {-0.0f, 1, 1, 1}));
    CHECK_FALSE(colors_differ({NAN, 1, 1, 1}, {NAN, 1, 1, 1}));
    CHECK(colors_differ({0.5f, 1, 1, 1}, {std::nextafter(0.5f, 1.0f), 1, 1, 1}));
}

TEST_CASE("explain with a pixel outside the image, an unknown case or no --case is one line of error and exit 2",
          "[explain][cli]") {
    const std::string spot = test::shell_quote(test::source_path("scenes/suites/default/spot.json"));
    SECTION("a pixel outside the image") {
        auto r = test::run_ffconform("explain " + spot + " --case spot/cutoff=45,exponent=8 --pixel 96,3");
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("outside the 96x96 image; expected x in 0..95 and y in 0..95") != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK(r.err.rfind("ffconform: ", 0) == 0);
    }
    SECTION("an unknown case") {
        auto r = test::run_ffconform("explain " + spot + " --case spot/cutoff=45,exponent=88 --pixel 1,1");
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("--case \"spot/cutoff=45,exponent=88\" is not a case of the scene; did you mean "
                         "\"spot/cutoff=45,exponent=8\"?") != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    }
    SECTION("several cases and no --case") {
        auto r = test::run_ffconform("explain " + spot + " --pixel 1,1");
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("6 cases and no --case; expected --case ID, one of \"spot/cutoff=15,exponent=0\"") !=
              std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    }
}


TEST_CASE("explain on a case of a planted perturbation says lighting", "[explain][perturb][.perturb]") {
    // tests/fixtures/perturb_osmesa.c: Mesa with one lighting parameter changed. At the pixel that differs most, the
    // same triangle covers both sides and its lit vertex colours differ: lighting, never raster.
    using Row = std::pair<std::string, std::string>;
    auto [perturb, scene] = GENERATE(table<std::string, std::string>({
        Row{"spot_cutoff:1", "spot"},
        Row{"linear_attenuation:1", "attenuation"},
        Row{"shininess", "shininess"},
        Row{"normal_sign", "normal"},
    }));
    CAPTURE(perturb, scene);
    auto loaded = load_scene_file(test::source_path("tests/data/blame/" + scene + ".json"));
    REQUIRE(loaded);
    REQUIRE(!loaded->empty());
    ::setenv("FFCONFORM_PERTURB", perturb.c_str(), 1); // read by the perturbing library in the workers started below
    Side sides[2];
    open_sides(sides, "mesa:llvmpipe", "osmesa:" + test::fixture_library("perturb_osmesa"));
    std::size_t explained = 0;
    for (const Case& c : *loaded) {
        CAPTURE(c.id);
        const Image frames[2] = {render(sides[0], c), render(sides[1], c)};
        long pick = -1;
        int worst = 0;
        for (std::size_t i = 0; i < frames[0].pixel_count(); ++i) {
            if (!frames[0].coverage[i] || !frames[1].coverage[i]) continue;
            for (int ch = 0; ch < 4; ++ch) {
                const int d = std::abs(int(frames[0].rgba8[4 * i + ch]) - int(frames[1].rgba8[4 * i + ch]));
                if (d > worst) worst = d, pick = static_cast<long>(i);
            }
        }
        if (pick < 0) continue; // this case of the scene does not show the perturbation
        const Image* const given[2] = {&frames[0], &frames[1]};
        auto outcome = explain_pixel(c, int(pick % c.width), int(pick / c.width), sides, evaluate_options(), &given);
        REQUIRE(std::holds_alternative<Explanation>(outcome));
        const Explanation& e = std::get<Explanation>(outcome);
        CHECK(e.verdict == ExplainVerdict::lighting);
        CHECK(e.profile.name == "shim:llvmpipe");
        ++explained;
    }
    ::unsetenv("FFCONFORM_PERTURB");
    CHECK(explained > 0);
}

TEST_CASE("FragmentLighting::trace shades the default suite's per-pixel fragments to shade()'s colours, bit for bit",
          "[explain][shim]") {
    // Each per-pixel (shade model phong) draw's vertices and their triangles' centroids as fragments, both faces.
    const bool fma = ffshim::detect_cpu_caps().llvmpipe_fma();
    const ffshim::Arithmetic profiles[] = {arithmetic(ffshim::Profile::llvmpipe, fma),
                                           arithmetic(ffshim::Profile::softpipe, false),
                                           arithmetic(ffshim::Profile::spec, false)};
    std::size_t fragments = 0, mismatches = 0;
    for (const Case& c : default_suite()) {
        if (c.scene->shade_model != scene::Scene::Shade::Phong) continue;
        CAPTURE(c.id);
        auto captured = capture_shim_vertices(*c.scene);
        REQUIRE(captured);
        for (const ffshim::Arithmetic& ar : profiles) {
            for (std::size_t t = 0; 3 * t + 2 < captured->vertices.size(); t += 7) {
                const ffshim::VertexState& state = captured->states[captured->state_of[3 * t]];
                REQUIRE(state.per_pixel);
                ffshim::VertexStage stage;
                stage.configure(state, ar);
                ffshim::VertexOut out[3];
                stage.run(&captured->vertices[3 * t], out, 3);
                ffshim::FragmentLighting lighting;
                lighting.configure(state.lighting, ar, state.specular);
                ffshim::FragmentIn f;
                for (int i = 0; i < 4; ++i) {
                    const float w[3] = {i == 0 || i == 3 ? 1.0f : 0.0f, i == 1 || i == 3 ? 1.0f : 0.0f,
                                        i == 2 || i == 3 ? 1.0f : 0.0f};
                    const float n = w[0] + w[1] + w[2];
                    f.eye_position = (w[0] * out[0].eye_position + w[1] * out[1].eye_position + w[2] * out[2].eye_position) / n;
                    f.eye_normal = (w[0] * out[0].eye_normal + w[1] * out[1].eye_normal + w[2] * out[2].eye_normal) / n;
                    f.color = (w[0] * out[0].vertex_color + w[1] * out[1].vertex_color + w[2] * out[2].vertex_color) / n;
                    for (bool front : {true, false}) {
                        f.front = front;
                        ffshim::FaceTerms terms;
                        const bool traced = lighting.trace(f, terms);
                        ++fragments;
                        mismatches += !(traced && same_bits(terms.color[0], lighting.shade(f)));
                    }
                }
            }
        }
    }
    INFO(fragments << " fragments traced");
    CHECK(fragments > 1000);
    CHECK(mismatches == 0);
}

TEST_CASE("explain on a shade model phong case gives the per-fragment terms at the pixel", "[explain]") {
    // The terms at the pixel's centre from the interpolated attributes: their colour is the pixel's within the
    // rounding of the interpolation (the rasterizer interpolates in float).
    auto loaded = load_scene_file(test::source_path("scenes/suites/default/phong.json"));
    REQUIRE(loaded);
    const Case& c = loaded->front();
    REQUIRE(c.scene->shade_model == scene::Scene::Shade::Phong);
    Side sides[2];
    open_sides(sides, "shim:softpipe", "shim:llvmpipe");
    auto outcome = explain_pixel(c, c.width / 2, c.height / 2, sides, evaluate_options());
    REQUIRE(std::holds_alternative<Explanation>(outcome));
    const Explanation& e = std::get<Explanation>(outcome);
    REQUIRE(e.per_pixel);
    REQUIRE(e.fragment.has_value());
    REQUIRE(e.fragment->traced);
    CHECK(e.fragment->triangle == e.pixel[1].triangle);
    CHECK(!e.fragment->profile.lights.empty());
    for (int ch = 0; ch < 4; ++ch)
        CHECK_THAT(e.fragment->profile.color[0][ch], Catch::Matchers::WithinAbs(e.pixel[1].rgba[ch], 1e-4));
    const auto json = explanation_json(e);
    REQUIRE(json["fragment"].is_object());
    CHECK(json["fragment"]["lights"][0].contains("n_dot_h"));
    CHECK(json["fragment"]["spec"]["lights"].size() == json["fragment"]["lights"].size());
}

TEST_CASE("explain --json prints one document with the issue's keys and exits 0", "[explain][cli]") {
    const std::string spot = test::shell_quote(test::source_path("scenes/suites/default/spot.json"));
    auto r = test::run_ffconform("explain " + spot +
                                 " --case spot/cutoff=45,exponent=8 --pixel 48,48 --ref shim:softpipe --test shim:llvmpipe --json");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["schema"] == "ffconform-explain/1");
    CHECK(j["case"] == "spot/cutoff=45,exponent=8");
    CHECK(j["pixel"] == nlohmann::json({{"x", 48}, {"y", 48}}));
    CHECK(j["ref"]["backend"] == "shim:softpipe");
    CHECK(j["test"]["backend"] == "shim:llvmpipe");
    CHECK(j["profile"]["name"] == "shim:llvmpipe");
    const std::string verdict = j["verdict"];
    CHECK((verdict == "lighting" || verdict == "raster" || verdict == "both"));
    // Three vertices per covering triangle: one triangle, or two where the fill rules give the pixel to different ones.
    REQUIRE(j["vertices"].size() >= 3);
    CHECK(j["vertices"].size() % 3 == 0);
    CHECK((j["vertices"].size() == 3) == (j["ref"]["triangle"] == j["test"]["triangle"]));
    for (const auto& v : j["vertices"]) {
        REQUIRE(v["lights"].size() == 1);
        CHECK(v["lights"][0]["light"] == 0);
        CHECK(v["spec"]["lights"].size() == 1);
        CHECK(v["test_color"]["front"].is_array());
    }
}
