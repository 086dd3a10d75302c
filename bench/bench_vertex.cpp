// "Model only what a scene requires", measured: the vertex stage's specialised path (one compiled program
// per enabled light, chosen when state changes) against the generic one (a single program that tests the
// state's flags per light and vertex), on the same vertices, in one run. Both give the same bits
// (tests/test_shim_light_generic.cpp). Report the ratio generic / specialised per scenario.
// BM_SpecularModel: the lecture's question, what Blinn-Phong saves over the Phong reflection model per vertex:
// the same vertices lit with (n.h)^s and with (r.v)^s, r = 2(n.l)n - l (specular_model "phong"). Report the
// difference in ns per vertex per scenario (items_per_second is vertices per second). Measured (llvmpipe FMA
// profile, 2-core VM; instructions per vertex by callgrind, the light program without pow): with an infinite
// viewer r.v is just r.z = 2(n.l)n.z - l.z, cheaper than n.h, so Blinn-Phong saves nothing in eye space (98 vs 89
// instructions; ~56 vs ~54 ns per vertex), and with a point light or a local viewer it costs more (146 vs 109 and
// 145 vs 133: h is normalised per vertex, ~80 vs ~70 ns). Its one saving is Mesa's object-space lighting of
// directional lights (h computed once in C), which phong gives up: +20 instructions of normal transform per
// vertex (~55 vs ~57 ns). pow itself is data-dependent (its base is 0 more often with phong's narrower lobe).
//   build/bench/bench_vertex [--benchmark_filter=SpecularModel]
#include "ffshim/fragment_light.h"
#include "ffshim/vertex_stage.h"

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include <random>
#include <vector>

namespace {

enum Scenario { kOneDirectional, kSpotAttenuated, kEightMixed };

ffshim::VertexState scenario(int which) {
    ffshim::VertexState vs;
    vs.modelview[3] = glm::vec4(0, 0, -3, 1);
    auto& l = vs.lighting;
    l.enabled = true;
    l.front.specular = {0.5f, 0.5f, 0.5f, 1};
    l.front.shininess = 24;
    auto light = [&](int i, glm::vec4 position) -> ffshim::Light& {
        ffshim::Light& L = l.lights[std::size_t(i)];
        L.enabled = true;
        L.diffuse = L.specular = {0.6f, 0.6f, 0.6f, 1};
        L.position_eye = position;
        return L;
    };
    switch (which) {
    case kOneDirectional: light(0, {1, 1, 1, 0}); break;
    case kSpotAttenuated: {
        ffshim::Light& L = light(0, {0, 0, 1, 1});
        L.spot_cutoff = 30;
        L.spot_exponent = 8;
        L.linear_attenuation = 0.5f;
        break;
    }
    case kEightMixed:
        for (int i = 0; i < 8; ++i) {
            ffshim::Light& L = light(i, {float(i % 3) - 1, float(i % 2), 1, i % 2 ? 1.0f : 0.0f});
            if (i % 4 == 1) L.spot_cutoff = 40;
            if (i % 4 == 3) L.quadratic_attenuation = 0.3f;
        }
        break;
    }
    return vs;
}

void BM_VertexStage(benchmark::State& state, ffshim::Profile profile, bool fma, ffshim::Specialisation specialise) {
    const ffshim::VertexState vs = scenario(static_cast<int>(state.range(0)));
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<ffshim::VertexIn> in(4096);
    for (auto& v : in) {
        v.position = {u(rng), u(rng), u(rng), 1};
        v.normal = {u(rng), u(rng), 1};
    }
    std::vector<ffshim::VertexOut> out(in.size());
    ffshim::VertexStage stage;
    stage.configure(vs, {profile, fma}, specialise);
    for (auto _ : state) {
        stage.run(in.data(), out.data(), in.size());
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}

// Scenarios of BM_SpecularModel: one light with a specular power of 24.
enum SpecularScenario {
    kDirectionalObjectSpace, // directional, infinite viewer, rigid modelview: Mesa's blinn lights in object space
                             // with the half vector computed once in C; phong needs eye space (normal transform)
    kDirectionalEyeSpace,    // the same with a scaled modelview, so both light in eye space: the specular term alone
    kPoint,                  // a point light: blinn normalises h per vertex, phong forms r per vertex
    kPointLocalViewer,       // and a local viewer (v = -normalize(V) per vertex for both)
};

void BM_SpecularModel(benchmark::State& state, ffshim::SpecularModel model) {
    ffshim::VertexState vs = scenario(kOneDirectional);
    vs.specular = model;
    const auto which = static_cast<SpecularScenario>(state.range(0));
    if (which == kDirectionalEyeSpace) vs.modelview = glm::scale(vs.modelview, glm::vec3(1.25f));
    if (which == kPoint || which == kPointLocalViewer) vs.lighting.lights[0].position_eye = {1, 1, 1, 1};
    vs.lighting.model.local_viewer = which == kPointLocalViewer;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<ffshim::VertexIn> in(4096);
    for (auto& v : in) {
        v.position = {u(rng), u(rng), u(rng), 1};
        v.normal = glm::normalize(glm::vec3(u(rng), u(rng), 1));
    }
    std::vector<ffshim::VertexOut> out(in.size());
    ffshim::VertexStage stage;
    stage.configure(vs, {ffshim::Profile::llvmpipe, true});
    for (auto _ : state) {
        stage.run(in.data(), out.data(), in.size());
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}

// BM_FragmentSpecularModel: the same question per pixel (shade model "phong"), on the fragment stage of the
// llvmpipe profile: 4096 fragments of a point light and one directional light, (n.h)^s against (r.v)^s.
// Arg: 0 infinite viewer, 1 local viewer. Measured (callgrind, instructions per fragment with pow, toggled on
// FragmentLighting::shade): blinn 688 / phong 608 (infinite viewer), 712 / 657 (local viewer); ~76 / ~73 ns and
// ~90 / ~82 ns. Per pixel both vectors are formed per fragment, and h needs a normalisation that r does not, so
// Blinn-Phong saves nothing there either.
void BM_FragmentSpecularModel(benchmark::State& state, ffshim::SpecularModel model) {
    ffshim::VertexState vs = scenario(kOneDirectional);
    vs.lighting.lights[1] = vs.lighting.lights[0];
    vs.lighting.lights[1].position_eye = {1, 1, 1, 1};
    vs.lighting.model.local_viewer = state.range(0) == 1;
    ffshim::FragmentLighting lighting;
    lighting.configure(vs.lighting, {ffshim::Profile::llvmpipe, true}, model);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<ffshim::FragmentIn> in(4096);
    for (auto& f : in) {
        f.eye_position = {u(rng), u(rng), u(rng) - 3.0f};
        f.eye_normal = glm::vec3(u(rng), u(rng), 1);
    }
    for (auto _ : state)
        for (const auto& f : in) benchmark::DoNotOptimize(lighting.shade(f));
    state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}

using ffshim::Profile;
using ffshim::Specialisation;
// Arg: 0 one directional light, 1 one attenuated spot, 2 eight mixed lights.
BENCHMARK_CAPTURE(BM_VertexStage, llvmpipe_specialised, Profile::llvmpipe, true, Specialisation::per_state)->DenseRange(0, 2);
BENCHMARK_CAPTURE(BM_VertexStage, llvmpipe_generic, Profile::llvmpipe, true, Specialisation::generic)->DenseRange(0, 2);
BENCHMARK_CAPTURE(BM_VertexStage, softpipe_specialised, Profile::softpipe, false, Specialisation::per_state)->DenseRange(0, 2);
BENCHMARK_CAPTURE(BM_VertexStage, softpipe_generic, Profile::softpipe, false, Specialisation::generic)->DenseRange(0, 2);
BENCHMARK_CAPTURE(BM_VertexStage, fast, Profile::fast, true, Specialisation::per_state)->DenseRange(0, 2);
// Arg: 0 directional (blinn in object space), 1 directional in eye space, 2 point light, 3 point light + local viewer.
BENCHMARK_CAPTURE(BM_SpecularModel, blinn, ffshim::SpecularModel::blinn)->DenseRange(0, 3);
BENCHMARK_CAPTURE(BM_SpecularModel, phong, ffshim::SpecularModel::phong)->DenseRange(0, 3);
BENCHMARK_CAPTURE(BM_FragmentSpecularModel, blinn, ffshim::SpecularModel::blinn)->DenseRange(0, 1);
BENCHMARK_CAPTURE(BM_FragmentSpecularModel, phong, ffshim::SpecularModel::phong)->DenseRange(0, 1);

} // namespace

BENCHMARK_MAIN();
