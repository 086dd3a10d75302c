// The shim's vertex stage against the real Mesa 22.3 (libOSMesa), bit for bit: llvmpipe with and without
// FMA, and softpipe. Every float channel of every probe pixel must be identical (0 ulp; NaN == NaN).
#include "ffshim/light_class.h"
#include "ffshim/vertex_stage.h"
#include "shim_light/mesa_probe.h"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

using namespace ffshim;
using probe::ProbeSet;

namespace {

struct Tally {
    std::size_t channels = 0, exact = 0, pixels = 0, pixels_exact = 0;
    std::vector<std::string> first_mismatches;
};

bool same_bits(float a, float b) {
    if (std::isnan(a) && std::isnan(b)) return true;
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

std::string describe(const VertexState& st, const VertexIn& v, bool back) {
    std::ostringstream o;
    const LightingState& ls = st.lighting;
    o << "lv=" << ls.model.local_viewer << " 2s=" << ls.model.two_side << " sep=" << ls.model.separate_specular
      << " cm=" << ls.color_material << "/" << std::hex << ls.color_material_face << "/" << ls.color_material_mode
      << std::dec << " norm=" << ls.normalize << " resc=" << ls.rescale_normal << " back=" << back
      << " shin=" << ls.front.shininess << "/" << ls.back.shininess << " lights:";
    for (int i = 0; i < 8; ++i) {
        const Light& L = ls.lights[i];
        if (!L.enabled) continue;
        o << " [" << i << " w=" << L.position_eye.w << " cut=" << L.spot_cutoff << " exp=" << L.spot_exponent
          << " k=" << L.constant_attenuation << "," << L.linear_attenuation << "," << L.quadratic_attenuation << "]";
    }
    o << " n=(" << v.normal.x << "," << v.normal.y << "," << v.normal.z << ")";
    return o.str();
}

// The pixels the shim's vertex stage gives a probe set under `ar`, read as the probe reads Mesa's.
std::vector<glm::vec4> shim_pixels(VertexStage& stage, const ProbeSet& ps, const Arithmetic& ar) {
    stage.configure(ps.state, ar);
    std::vector<VertexOut> out(ps.vertices.size());
    stage.run(ps.vertices.data(), out.data(), out.size());
    std::vector<glm::vec4> pixels;
    for (const VertexOut& o : out) pixels.push_back(probe::expected_pixel(o, ps.state, ps.back));
    return pixels;
}

Tally compare(const probe::Driver& drv, const Arithmetic& ar, const std::vector<ProbeSet>& sets, std::string* renderer) {
    const probe::MesaResult mesa = probe::render_with_mesa(drv, sets);
    REQUIRE(mesa.ok);
    if (renderer) *renderer = mesa.renderer;
    Tally t;
    VertexStage stage;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        const ProbeSet& ps = sets[s];
        const std::vector<glm::vec4> pixels = shim_pixels(stage, ps, ar);
        for (std::size_t v = 0; v < pixels.size(); ++v) {
            const glm::vec4 want = mesa.pixels[s][v];
            const glm::vec4 got = pixels[v];
            bool all = true;
            for (int c = 0; c < 4; ++c) {
                ++t.channels;
                if (same_bits(want[c], got[c])) ++t.exact;
                else all = false;
            }
            ++t.pixels;
            if (all) ++t.pixels_exact;
            else if (t.first_mismatches.size() < 8) {
                char buf[256];
                std::snprintf(buf, sizeof buf, "set %zu vertex %zu: mesa (%.9g %.9g %.9g %.9g) shim (%.9g %.9g %.9g %.9g) ",
                              s, v, want.x, want.y, want.z, want.w, got.x, got.y, got.z, got.w);
                t.first_mismatches.push_back(buf + describe(ps.state, ps.vertices[v], ps.back));
            }
        }
    }
    return t;
}

void report(const char* what, const std::string& renderer, const Tally& t) {
    std::printf("[shim][light] %s (%s): %zu/%zu float channels exact (%.4f%%), %zu/%zu pixels exact\n", what,
                renderer.c_str(), t.exact, t.channels, t.channels ? 100.0 * double(t.exact) / double(t.channels) : 0.0,
                t.pixels_exact, t.pixels);
    for (const std::string& m : t.first_mismatches) std::printf("  mismatch: %s\n", m.c_str());
}

// ---- random states ---------------------------------------------------------------------------------------

struct Gen {
    std::mt19937 rng;
    explicit Gen(unsigned seed) : rng(seed) {}
    float uni(float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); }
    bool coin(double p = 0.5) { return std::bernoulli_distribution(p)(rng); }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }
    glm::vec4 color(float hi = 1.0f) { return {uni(0, hi), uni(0, hi), uni(0, hi), uni(0, 1)}; }
    glm::vec3 dir() {
        glm::vec3 d;
        do d = {uni(-1, 1), uni(-1, 1), uni(-1, 1)};
        while (glm::dot(d, d) < 0.01f);
        return d;
    }

    glm::mat4 modelview() {
        glm::mat4 m(1.0f);
        switch (pick(7)) {
        case 0: return m;
        case 1: return glm::translate(m, glm::vec3(uni(-2, 2), uni(-2, 2), uni(-6, -1)));
        case 2: return glm::rotate(glm::translate(m, glm::vec3(0, 0, uni(-5, -1))), uni(0, 6.28f), dir());
        case 3: return glm::rotate(m, uni(0, 6.28f), dir()); // length-preserving: maybe object-space lighting
        case 4: return glm::scale(glm::rotate(m, uni(0, 6.28f), dir()), glm::vec3(uni(0.3f, 3)));
        case 5: return glm::scale(glm::translate(m, glm::vec3(0, 0, -3)), glm::vec3(uni(0.2f, 3), uni(0.2f, 3), uni(0.2f, 3)));
        default: {
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) m[c][r] = uni(-2, 2);
            m[3] = glm::vec4(uni(-1, 1), uni(-1, 1), uni(-4, -1), 1);
            if (std::fabs(glm::determinant(m)) < 0.05f) m[0][0] += 1.5f;
            return m;
        }
        }
    }

    Light light() {
        Light L;
        L.enabled = true;
        L.ambient = color(0.5f);
        L.diffuse = color(coin(0.2) ? 2.0f : 1.0f);
        L.specular = color();
        const bool positional = coin(0.6);
        if (positional) {
            const float w = coin(0.8) ? 1.0f : uni(0.5f, 2.0f);
            L.position_eye = glm::vec4(uni(-4, 4), uni(-4, 4), uni(-4, 4), w);
        } else {
            L.position_eye = glm::vec4(dir() * uni(0.2f, 3), 0);
        }
        if (coin(0.5)) {
            L.spot_direction_eye = dir() * uni(0.3f, 3);
            const float cuts[] = {0.0f, 90.0f, 45.0f, 15.0f};
            L.spot_cutoff = coin(0.3) ? cuts[pick(4)] : uni(0, 90);
            const float exps[] = {0.0f, 128.0f, 1.0f};
            L.spot_exponent = coin(0.4) ? exps[pick(3)] : uni(0, 128);
        }
        if (coin(0.5)) {
            L.constant_attenuation = coin(0.2) ? 0.0f : uni(0, 2);
            L.linear_attenuation = coin(0.3) ? 0.0f : uni(0, 1);
            L.quadratic_attenuation = coin(0.3) ? 0.0f : uni(0, 0.5f);
            if (L.constant_attenuation + L.linear_attenuation + L.quadratic_attenuation == 0) L.constant_attenuation = 0.5f;
        }
        return L;
    }

    Material material() {
        Material m;
        m.ambient = color();
        m.diffuse = color();
        m.specular = color();
        m.emission = coin(0.3) ? color(0.3f) : glm::vec4(0, 0, 0, 1);
        const int s = pick(10);
        m.shininess = s < 2 ? 0.0f : s < 3 ? 128.0f : uni(0, 128);
        return m;
    }

    ProbeSet set(int verts) {
        ProbeSet ps;
        VertexState& st = ps.state;
        st.modelview = modelview();
        LightingState& ls = st.lighting;
        ls.enabled = true;
        const int nlights = 1 + pick(8);
        for (int k = 0; k < nlights; ++k) ls.lights[pick(8)] = light();
        ls.front = material();
        ls.back = material();
        ls.model.ambient = color(0.4f);
        ls.model.local_viewer = coin(0.3);
        ls.model.two_side = coin(0.4);
        ls.model.separate_specular = coin(0.3);
        if (coin(0.3)) {
            ls.color_material = true;
            const GLenum modes[] = {GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_EMISSION, GL_AMBIENT_AND_DIFFUSE};
            // GL_BACK alone is a known Mesa deviation (kKnownMesaDeviations): swept in its own test
            const GLenum faces[] = {GL_FRONT, GL_FRONT_AND_BACK};
            ls.color_material_mode = modes[pick(5)];
            ls.color_material_face = faces[pick(2)];
        }
        ls.normalize = coin(0.4);
        ls.rescale_normal = coin(0.3);
        ps.back = ls.model.two_side && coin(0.5);
        for (int v = 0; v < verts; ++v) {
            VertexIn vi;
            vi.position = glm::vec4(uni(-2, 2), uni(-2, 2), uni(-2, 2), 1);
            vi.normal = dir() * (coin(0.5) ? 1.0f : uni(0.2f, 3));
            if (coin(0.5)) vi.normal = glm::normalize(vi.normal);
            vi.color = color(1.2f);
            ps.vertices.push_back(vi);
        }
        return ps;
    }
};

std::vector<ProbeSet> random_sets(unsigned seed, int sets, int verts) {
    Gen g(seed);
    std::vector<ProbeSet> out;
    for (int i = 0; i < sets; ++i) out.push_back(g.set(verts));
    return out;
}

} // namespace

// Known differences between Mesa 22.3 and GL that the shim does not reproduce, as data with a reason.
struct KnownDeviation {
    const char* what;
    const char* reason;
};
constexpr KnownDeviation kKnownMesaDeviations[] = {
    {"glColorMaterial(GL_BACK, mode) with mode != GL_EMISSION, back faces",
     "Mesa 22.3 (llvmpipe and softpipe) lights the tracked back term with the right red channel but "
     "undefined green/blue (0 or 1 on llvmpipe depending on vector width, other values on softpipe); the shim "
     "uses the vertex colour as GL specifies"},
};

struct DriverCase {
    const char* name;
    probe::Driver driver;
    Arithmetic arithmetic;
};
const DriverCase kDrivers[] = {
    {"llvmpipe (FMA)", {"llvmpipe", ""}, {Profile::llvmpipe, true}},
    {"llvmpipe (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)", {"llvmpipe", "sse4.1"}, {Profile::llvmpipe, false}},
    {"softpipe", {"softpipe", ""}, {Profile::softpipe, false}},
};

TEST_CASE("Mesa lights random fixed-function states exactly as the shim's matching profile", "[shim][light][mesa]") {
    const auto d = GENERATE(range(0, 3));
    const DriverCase& dc = kDrivers[d];
    CAPTURE(dc.name);
    // Under the sanitizers a quarter of the states (20, from the same seed): each state is a new shader
    // compile for Mesa, which is not our code; the release build runs all 80.
#ifdef FFCONFORM_SANITIZED
    constexpr int kStates = 20;
#else
    constexpr int kStates = 80;
#endif
    const auto sets = random_sets(1234, kStates, 160);
    std::string renderer;
    const Tally t = compare(dc.driver, dc.arithmetic, sets, &renderer);
    report(dc.name, renderer, t);
    CHECK(t.exact == t.channels); // 0 ulp on every float channel
}

TEST_CASE("Mesa matches the shim on a long randomized sweep", "[shim][light][mesa][.slow]") {
    const auto d = GENERATE(range(0, 3));
    const DriverCase& dc = kDrivers[d];
    CAPTURE(dc.name);
    const auto sets = random_sets(987654, 1500, 128);
    std::string renderer;
    const Tally t = compare(dc.driver, dc.arithmetic, sets, &renderer);
    report(dc.name, renderer, t);
    CHECK(t.exact == t.channels);
}

namespace {

// A base state for the extreme cases: one light, a shiny material, unit normals.
ProbeSet extreme_base() {
    Gen g(99);
    ProbeSet ps;
    LightingState& ls = ps.state.lighting;
    ls.enabled = true;
    Light& L = ls.lights[0];
    L.enabled = true;
    L.ambient = {0.1f, 0.2f, 0.3f, 1};
    L.diffuse = {0.9f, 0.8f, 0.7f, 1};
    L.specular = {1, 1, 1, 1};
    L.position_eye = {1, 2, 3, 1};
    ls.front.specular = {0.6f, 0.5f, 0.4f, 1};
    ls.front.shininess = 20;
    for (int i = 0; i < 48; ++i) {
        VertexIn v;
        v.position = {g.uni(-2, 2), g.uni(-2, 2), g.uni(-2, 2), 1};
        v.normal = glm::normalize(g.dir());
        v.color = g.color();
        ps.vertices.push_back(v);
    }
    return ps;
}

struct Extreme {
    const char* name;
    void (*apply)(ProbeSet&);
};

const Extreme kExtremes[] = {
    {"shininess 0 (degenerate LIT)", [](ProbeSet& p) { p.state.lighting.front.shininess = 0; }},
    {"shininess 0 with attenuation (LIT exponent = n.L)",
     [](ProbeSet& p) { p.state.lighting.front.shininess = 0; p.state.lighting.lights[0].linear_attenuation = 0.3f; }},
    {"front shininess 0, back 128, two-sided (pow(x, 0) per vertex)",
     [](ProbeSet& p) { auto& ls = p.state.lighting; ls.front.shininess = 0; ls.back.shininess = 128; ls.model.two_side = true; }},
    {"shininess 128", [](ProbeSet& p) { p.state.lighting.front.shininess = 128; }},
    {"spot exponent 0", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.spot_cutoff = 60; L.spot_direction_eye = {-1, -2, -3}; }},
    {"spot exponent 128", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.spot_cutoff = 60; L.spot_exponent = 128; L.spot_direction_eye = {-1, -2, -3}; }},
    {"cutoff 0", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.spot_cutoff = 0; L.spot_direction_eye = {-1, -2, -3}; }},
    {"cutoff 90", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.spot_cutoff = 90; L.spot_exponent = 2; L.spot_direction_eye = {-1, -2, -3}; }},
    {"cutoff 180 with a spot direction", [](ProbeSet& p) { p.state.lighting.lights[0].spot_direction_eye = {5, 0, 0}; }},
    {"attenuation (0,0,0)", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.constant_attenuation = 0; }},
    {"light at the vertex", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.position_eye = p.vertices[0].position; L.linear_attenuation = 0.5f; L.spot_cutoff = 45; for (auto& v : p.vertices) v.position = p.vertices[0].position; }},
    {"light at the vertex, no attenuation", [](ProbeSet& p) { p.state.lighting.lights[0].position_eye = p.vertices[0].position; for (auto& v : p.vertices) v.position = p.vertices[0].position; }},
    {"positional light at 1e30", [](ProbeSet& p) { p.state.lighting.lights[0].position_eye = {1e30f, 2e30f, 1e30f, 1}; p.state.lighting.lights[0].linear_attenuation = 0.1f; }},
    {"directional light at 1e30", [](ProbeSet& p) { p.state.lighting.lights[0].position_eye = {1e30f, 2e30f, 1e30f, 0}; }},
    {"spot light at 1e30", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.position_eye = {0, 0, 1e30f, 1}; L.spot_cutoff = 10; L.spot_direction_eye = {0, 0, -1}; }},
    {"normals 1e-30", [](ProbeSet& p) { for (auto& v : p.vertices) v.normal *= 1e-30f; }},
    {"normals 1e-30 with NORMALIZE", [](ProbeSet& p) { p.state.lighting.normalize = true; for (auto& v : p.vertices) v.normal *= 1e-30f; }},
    {"normals 1e30", [](ProbeSet& p) { for (auto& v : p.vertices) v.normal *= 1e30f; }},
    {"normals 1e30 with NORMALIZE", [](ProbeSet& p) { p.state.lighting.normalize = true; for (auto& v : p.vertices) v.normal *= 1e30f; }},
    {"zero-length normal", [](ProbeSet& p) { for (auto& v : p.vertices) v.normal = {0, 0, 0}; }},
    {"zero-length normal with NORMALIZE", [](ProbeSet& p) { p.state.lighting.normalize = true; for (auto& v : p.vertices) v.normal = {0, 0, 0}; }},
    {"RESCALE_NORMAL with uniform scale 3", [](ProbeSet& p) { p.state.lighting.rescale_normal = true; p.state.modelview = glm::scale(glm::mat4(1), glm::vec3(3)); }},
    {"NORMALIZE and RESCALE with non-uniform scale", [](ProbeSet& p) { p.state.lighting.rescale_normal = true; p.state.lighting.normalize = true; p.state.modelview = glm::scale(glm::mat4(1), glm::vec3(3, 0.5f, 2)); }},
    {"rotation: object-space lighting, directional shiny", [](ProbeSet& p) { p.state.lighting.lights[0].position_eye = {1, 2, 3, 0}; p.state.modelview = glm::rotate(glm::mat4(1), 1.1f, glm::vec3(0.3f, 0.9f, 0.1f)); }},
    {"8 lights", [](ProbeSet& p) { Gen g(5); for (int i = 1; i < 8; ++i) p.state.lighting.lights[i] = g.light(); }},
    {"NaN and out-of-range vertex colours, lighting off", [](ProbeSet& p) { p.state.lighting.enabled = false; for (auto& v : p.vertices) v.color = {NAN, -1, 2, INFINITY}; }},
    {"denormal colours and light products flush to zero", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.lights[0].diffuse = {1e-20f, 1e-19f, 3e-19f, 1}; ls.front.diffuse = {1e-20f, 1e-20f, 2e-19f, 1}; ls.front.emission = {1e-40f, 0, 0, 1}; ls.model.ambient = {0, 0, 0, 1}; }},
    {"denormal vertex colours, lighting off", [](ProbeSet& p) { p.state.lighting.enabled = false; for (auto& v : p.vertices) v.color = {1e-40f, -3e-39f, 1.17549435e-38f, 5e-45f}; }},
    {"colour material GL_EMISSION on the back face", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_face = GL_BACK; ls.color_material_mode = GL_EMISSION; ls.model.two_side = true; p.back = true; }},
};

} // namespace

TEST_CASE("Mesa and the shim agree bit for bit on extreme lighting inputs, NaN and Inf included", "[shim][light][mesa]") {
    std::vector<ProbeSet> sets;
    for (const Extreme& e : kExtremes) {
        ProbeSet p = extreme_base();
        e.apply(p);
        sets.push_back(p);
    }
    const auto d = GENERATE(range(0, 3));
    const DriverCase& dc = kDrivers[d];
    CAPTURE(dc.name);
    const probe::MesaResult mesa = probe::render_with_mesa(dc.driver, sets);
    REQUIRE(mesa.ok);
    VertexStage stage;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        CAPTURE(kExtremes[s].name);
        const std::vector<glm::vec4> got = shim_pixels(stage, sets[s], dc.arithmetic);
        std::size_t exact = 0;
        for (std::size_t v = 0; v < got.size(); ++v)
            for (int c = 0; c < 4; ++c) exact += same_bits(mesa.pixels[s][v][c], got[v][c]);
        CHECK(exact == 4 * got.size()); // 0 ulp, NaN == NaN
    }
}

TEST_CASE("The spot cone test is strict: cos(cutoff) equal to the vertex's spot cosine lights nothing", "[shim][light][mesa]") {
    // Light straight above the vertices, pointing down: the spot cosine s of each vertex is computed with
    // the shim's own float steps; cutoffs are then chosen whose cosf lands one ulp below, on, and one
    // ulp above s. Mesa and the shim must agree on each (strict '<').
    ProbeSet base = extreme_base();
    base.vertices.resize(1);
    base.vertices[0].position = {0.3f, -0.2f, 0, 1};
    base.vertices[0].normal = {0, 0, 1};
    Light& L = base.state.lighting.lights[0];
    L.position_eye = {0, 0, 2, 1};
    L.spot_direction_eye = {0, 0, -1};
    L.spot_exponent = 0;
    // s = dot(-VP, (0,0,-1)) = VP.z with VP = normalize(P - V) in Mesa's order
    const glm::vec3 d{0.0f - 0.3f, 0.0f + 0.2f, 2.0f - 0.0f};
    const float d2 = (d.z * d.z + d.y * d.y) + d.x * d.x;
    const float r = 1.0f / std::sqrt(d2);
    // -VP = -(d * r); dot3 order (z, y, x) against (0, 0, -1)
    const float spot = ((-(d.z * r)) * -1.0f + (-(d.y * r)) * 0.0f) + (-(d.x * r)) * 0.0f;
    std::vector<ProbeSet> sets;
    std::vector<int> relation; // -1: cos(cutoff) < s (lit), 0: equal, +1: greater (dark)
    float up = static_cast<float>(std::acos(double(spot)) * 180.0 / M_PI), down = up;
    for (int k = 0; k < 64; ++k) {
        for (float cut : {up, down}) {
            const float cc = std::cos(static_cast<float>(double(cut) * M_PI / 180.0));
            ProbeSet p = base;
            p.state.lighting.lights[0].spot_cutoff = cut;
            sets.push_back(p);
            relation.push_back(cc < spot ? -1 : cc == spot ? 0 : 1);
        }
        up = std::nextafter(up, 90.0f);
        down = std::nextafter(down, 0.0f);
    }
    CAPTURE(spot);
    REQUIRE(std::count(relation.begin(), relation.end(), 0) > 0); // at least one exact tie
    const auto d_i = GENERATE(range(0, 3));
    const DriverCase& dc = kDrivers[d_i];
    CAPTURE(dc.name);
    const probe::MesaResult mesa = probe::render_with_mesa(dc.driver, sets);
    REQUIRE(mesa.ok);
    VertexStage stage;
    std::size_t exact = 0, ties = 0, ties_dark = 0;
    for (std::size_t i = 0; i < sets.size(); ++i) {
        stage.configure(sets[i].state, dc.arithmetic);
        VertexOut out;
        stage.run(sets[i].vertices.data(), &out, 1);
        const glm::vec4 got = probe::expected_pixel(out, sets[i].state, false);
        bool all = true;
        for (int ch = 0; ch < 4; ++ch) all &= same_bits(mesa.pixels[i][0][ch], got[ch]);
        exact += all;
        if (relation[i] == 0) {
            ++ties;
            // spot off: only the scene colour remains
            const glm::vec4 scene = sets[i].state.lighting.model.ambient * sets[i].state.lighting.front.ambient;
            ties_dark += std::fabs(mesa.pixels[i][0].x - scene.x) < 1e-6f;
        }
    }
    CHECK(exact == sets.size());
    CHECK(ties_dark == ties); // Mesa: cos(cutoff) == s is outside the cone
}

TEST_CASE("Mesa's GL_BACK-only colour material differs from GL only in green and blue (known deviation)", "[shim][light][mesa]") {
    // kKnownMesaDeviations[0]: the shim follows GL; this measures that Mesa's difference stays confined.
    INFO(kKnownMesaDeviations[0].what << ": " << kKnownMesaDeviations[0].reason);
    Gen g(4321);
    std::vector<ProbeSet> sets;
    for (GLenum mode : {GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_AMBIENT_AND_DIFFUSE}) {
        ProbeSet p = g.set(64);
        p.state.lighting.color_material = true;
        p.state.lighting.color_material_face = GL_BACK;
        p.state.lighting.color_material_mode = mode;
        p.state.lighting.model.two_side = true;
        p.back = true;
        sets.push_back(p);
    }
    const auto d = GENERATE(range(0, 3));
    const DriverCase& dc = kDrivers[d];
    CAPTURE(dc.name);
    const probe::MesaResult mesa = probe::render_with_mesa(dc.driver, sets);
    REQUIRE(mesa.ok);
    VertexStage stage;
    std::size_t red_alpha_exact = 0, green_blue_exact = 0, n = 0;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        stage.configure(sets[s].state, dc.arithmetic);
        std::vector<VertexOut> out(sets[s].vertices.size());
        stage.run(sets[s].vertices.data(), out.data(), out.size());
        for (std::size_t v = 0; v < out.size(); ++v, ++n) {
            const glm::vec4 got = probe::expected_pixel(out[v], sets[s].state, true);
            red_alpha_exact += same_bits(mesa.pixels[s][v].x, got.x) && same_bits(mesa.pixels[s][v].w, got.w);
            green_blue_exact += same_bits(mesa.pixels[s][v].y, got.y) && same_bits(mesa.pixels[s][v].z, got.z);
        }
    }
    std::printf("[shim][light] known deviation, %s: GL_BACK colour material red+alpha exact %zu/%zu, green+blue exact %zu/%zu\n",
                dc.name, red_alpha_exact, n, green_blue_exact, n);
    CHECK(red_alpha_exact == n); // 0 ulp where Mesa is defined
    CHECK(green_blue_exact < n); // still deviating: if this fails, Mesa changed, drop the deviation
}

TEST_CASE("A directional light with a spot cutoff below 180 is a spotlight on Mesa, as in the spec", "[shim][light][mesa]") {
    // ffshim/light_class.h: the spot factor applies whatever GL_POSITION's w is, against VP = the light's
    // direction; attenuation never applies to a directional light. Two light directions, the spot direction
    // along the light, 20 degrees off it and reversed, cutoffs 10..90, exponents 0 and 8; a plane's vertices
    // (normal +z) and a few tilted normals, a shiny material and a light with an ambient term, so that
    // every term the spot factor scales shows.
    struct Row {
        glm::vec3 to_light; // GL_POSITION xyz, w = 0
        const char* aim;
        float cutoff, exponent;
        double spot; // the spec's spot factor, in double
    };
    std::vector<Row> rows;
    std::vector<ProbeSet> sets;
    const glm::dvec3 lights[] = {{0, 0, 1}, glm::dvec3(1, 2, 2) / 3.0};
    const glm::dvec3 perps[] = {{1, 0, 0}, glm::dvec3(2, -1, 0) / std::sqrt(5.0)};
    Gen g(777);
    for (int l = 0; l < 2; ++l) {
        const glm::dvec3 down = -lights[l]; // the direction the light travels: -VP
        const double a = 20.0 * M_PI / 180.0;
        const struct {
            const char* name;
            glm::dvec3 dir;
        } aims[] = {{"along the light", down}, {"20 degrees off", std::cos(a) * down + std::sin(a) * perps[l]},
                    {"reversed", -down}};
        for (const auto& aim : aims)
            for (float cutoff : {10.0f, 30.0f, 45.0f, 60.0f, 90.0f})
                for (float exponent : {0.0f, 8.0f}) {
                    ProbeSet p;
                    LightingState& ls = p.state.lighting;
                    ls.enabled = true;
                    ls.model.ambient = {0.1f, 0.1f, 0.1f, 1};
                    ls.front.ambient = {0.5f, 0.4f, 0.3f, 1};
                    ls.front.diffuse = {0.8f, 0.7f, 0.6f, 1};
                    ls.front.specular = {0.5f, 0.5f, 0.5f, 1};
                    ls.front.emission = {0.05f, 0, 0, 1};
                    ls.front.shininess = 16;
                    Light& L = ls.lights[0];
                    L.enabled = true;
                    L.ambient = {0.3f, 0.3f, 0.3f, 1};
                    L.diffuse = {1, 1, 1, 1};
                    L.specular = {1, 1, 1, 1};
                    L.position_eye = glm::vec4(glm::vec3(lights[l]), 0);
                    L.spot_direction_eye = glm::vec3(aim.dir);
                    L.spot_cutoff = cutoff;
                    L.spot_exponent = exponent;
                    L.linear_attenuation = 0.5f; // never applies to a directional light
                    for (int v = 0; v < 16; ++v) {
                        VertexIn vi;
                        vi.position = {g.uni(-1, 1), g.uni(-1, 1), 0, 1};
                        vi.normal = v < 8 ? glm::vec3(0, 0, 1) : glm::normalize(glm::vec3(g.uni(-0.5f, 0.5f), g.uni(-0.5f, 0.5f), 1));
                        vi.color = g.color();
                        p.vertices.push_back(vi);
                    }
                    const double c = glm::dot(down, glm::normalize(aim.dir));
                    const double spot = c >= std::cos(double(cutoff) * M_PI / 180.0) ? std::pow(c, double(exponent)) : 0.0;
                    rows.push_back({glm::vec3(lights[l]), aim.name, cutoff, exponent, spot});
                    sets.push_back(p);
                }
    }
    const auto d = GENERATE(range(0, 3));
    const DriverCase& dc = kDrivers[d];
    CAPTURE(dc.name);
    const probe::MesaResult mesa = probe::render_with_mesa(dc.driver, sets);
    REQUIRE(mesa.ok);
    VertexStage stage;
    std::size_t discriminating = 0;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        const Row& r = rows[s];
        CAPTURE(s, r.to_light.x, r.to_light.y, r.to_light.z, r.aim, r.cutoff, r.exponent, r.spot);
        const std::vector<glm::vec4> got = shim_pixels(stage, sets[s], dc.arithmetic);
        // The other rule -- no spot factor for a directional light -- renders as cutoff 180 does.
        ProbeSet no_spot = sets[s];
        no_spot.state.lighting.lights[0].spot_cutoff = 180.0f;
        const std::vector<glm::vec4> unspotted = shim_pixels(stage, no_spot, dc.arithmetic);
        std::size_t exact = 0, as_unspotted = 0, scene_only = 0;
        const LightingState& ls = sets[s].state.lighting;
        const glm::vec4 scene = ls.front.emission + ls.model.ambient * ls.front.ambient;
        for (std::size_t v = 0; v < got.size(); ++v) {
            const glm::vec4 m = mesa.pixels[s][v];
            bool all = true, same_as_unspotted = true;
            for (int c = 0; c < 4; ++c) {
                all &= same_bits(m[c], got[v][c]);
                same_as_unspotted &= same_bits(m[c], unspotted[v][c]);
            }
            exact += all;
            as_unspotted += same_as_unspotted;
            scene_only += std::fabs(m.x - scene.x) < 1e-6f && std::fabs(m.y - scene.y) < 1e-6f &&
                          std::fabs(m.z - scene.z) < 1e-6f;
        }
        CHECK(exact == got.size()); // the shim's profile, bit for bit
        if (r.spot == 0.0) {
            CHECK(scene_only == got.size()); // outside the cone: the light's ambient goes too
        }
        if (std::fabs(r.spot - 1.0) > 1e-6) {
            ++discriminating;
            CHECK(as_unspotted == 0); // Mesa's pixels are not what ignoring the spot gives
        }
    }
    CHECK(discriminating == 32); // 2 lights x (reversed: 10; 20 degrees off: cutoff 10 both exponents, 8 at 30..90)
}

TEST_CASE("classify_light: a directional light can be a spotlight and is never attenuated, for Mesa and the spec", "[shim][light]") {
    for (LightRules rules : {LightRules::mesa, LightRules::spec}) {
        CAPTURE(rules == LightRules::spec);
        CHECK(classify_light(0.0, 45.0, 1.0, 0.0, 0.0, rules) == LightClass{false, true, false});
        CHECK(classify_light(0.0, 180.0, 1.0, 0.5, 0.0, rules) == LightClass{false, false, false});
        CHECK(classify_light(1.0, 180.0, 1.0, 0.0, 0.0, rules) == LightClass{true, false, false});
        CHECK(classify_light(2.0, 0.0, 0.0, 0.0, 1.0, rules) == LightClass{true, true, true});
    }
}
