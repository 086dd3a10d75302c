// The shim in-process: time per frame of default-suite cases at a given size, per profile, so profiles
// compare side by side in one run without process or pipe overhead. A frame is one replay of the case,
// parsed once, into an RGBA8 buffer (what a program linked to the drop-in pays per frame).
// BM_Bench: `ffconform bench`'s flat and smooth configurations (128x128) on shim:llvmpipe and shim:fast, the
// same frames without the worker's second (float) replay, buffers and pipe: what the profiles themselves cost.
//   build/bench/bench_shim [--benchmark_filter=...]
#include "bench_scenes.h"
#include "ffconform/case.h"
#include "ffconform/gl_table.h"
#include "ffconform/replay.h"
#include "ffshim/api.h"

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <vector>

namespace {

using CreateFn = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using DestroyFn = void (*)(OSMesaContext);

ffc::Case load_case(const std::string& file, std::size_t index, int size) {
    std::ifstream in(std::string(FFCONFORM_SUITES_DIR) + "/default/" + file);
    nlohmann::json scene = nlohmann::json::parse(in);
    scene["size"] = {size, size};
    auto cases = ffc::load_scene_text(scene.dump(), file);
    return cases->at(index);
}

// Replays case `c` (its own size) once per iteration on the shim under `profile`.
void time_frames(benchmark::State& state, const char* profile, const ffc::Case& c) {
    const int size = c.width;
    ffc::GlTable gl;
    void** slots = ffc::gl_table_slots(gl);
    for (int i = 0; i < ffc::kGlTableSize; ++i) slots[i] = ffshim::lookup(ffc::kGlTableNames[i]);
    auto create = reinterpret_cast<CreateFn>(ffshim::lookup("OSMesaCreateContextExt"));
    auto make_current = reinterpret_cast<MakeCurrentFn>(ffshim::lookup("OSMesaMakeCurrent"));
    auto destroy = reinterpret_cast<DestroyFn>(ffshim::lookup("OSMesaDestroyContext"));
    auto push_attrib = reinterpret_cast<void (*)(GLbitfield)>(ffshim::lookup("glPushAttrib"));
    auto pop_attrib = reinterpret_cast<void (*)()>(ffshim::lookup("glPopAttrib"));
    std::vector<unsigned char> buffer(std::size_t(size) * std::size_t(c.height) * 4);
    OSMesaContext ctx = create(OSMESA_RGBA, 24, 8, 0, nullptr);
    ffshim_select_profile(ctx, profile);
    make_current(ctx, buffer.data(), GL_UNSIGNED_BYTE, size, c.height);
    auto prepared = ffc::prepare_case(*c.scene);
    for (auto _ : state) {
        gl.MatrixMode(GL_PROJECTION);
        gl.PushMatrix();
        gl.MatrixMode(GL_MODELVIEW);
        gl.PushMatrix();
        push_attrib(GL_ALL_ATTRIB_BITS);
        if (!ffc::replay_case(*prepared, gl)) state.SkipWithError("replay failed");
        pop_attrib();
        gl.MatrixMode(GL_PROJECTION);
        gl.PopMatrix();
        gl.MatrixMode(GL_MODELVIEW);
        gl.PopMatrix();
        benchmark::DoNotOptimize(buffer.data());
    }
    destroy(ctx);
}

void BM_ShimFrame(benchmark::State& state, const char* profile, const char* file, std::size_t index) {
    time_frames(state, profile, load_case(file, index, static_cast<int>(state.range(0))));
}

// BM_Bench/<profile>/<scene>/<tessellation>/<shade>, registered from bench_configs() in main.
void register_bench_configs() {
    for (const ffc::BenchConfig& b : ffc::bench_configs(128)) {
        if (b.truth || b.shade == "phong") continue;
        auto cases = ffc::load_scene_text(b.text, b.scene);
        if (!cases) continue;
        const ffc::Case c = (*cases)[0];
        for (const char* profile : {"llvmpipe", "fast"})
            benchmark::RegisterBenchmark(("BM_Bench/" + std::string(profile) + "/" + b.scene + "/" + b.tessellation + "/" + b.shade).c_str(),
                                         [profile, c](benchmark::State& state) { time_frames(state, profile, c); })
                ->Unit(benchmark::kMillisecond);
    }
}

#define FRAME(profile, file, index, label)                                                                   \
    BENCHMARK_CAPTURE(BM_ShimFrame, profile##_##label, #profile, file, index)->Arg(256)->Unit(benchmark::kMillisecond)

FRAME(llvmpipe, "spot.json", 3, spot);
FRAME(softpipe, "spot.json", 3, spot);
FRAME(spec, "spot.json", 3, spot);
FRAME(fast, "spot.json", 3, spot);
FRAME(llvmpipe, "eight-lights.json", 0, eight_lights);
FRAME(spec, "eight-lights.json", 0, eight_lights);
FRAME(fast, "eight-lights.json", 0, eight_lights);
FRAME(llvmpipe, "directional.json", 0, directional);
FRAME(spec, "directional.json", 0, directional);
FRAME(fast, "directional.json", 0, directional);

} // namespace

int main(int argc, char** argv) {
    register_bench_configs();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
