// The shim in-process: time per frame of default-suite cases at a given size, per profile, so profiles
// compare side by side in one run without process or pipe overhead. A frame is one replay of the case,
// parsed once, into an RGBA8 buffer (what a program linked to the drop-in pays per frame).
//   build/bench/bench_shim [--benchmark_filter=...]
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

void BM_ShimFrame(benchmark::State& state, const char* profile, const char* file, std::size_t index) {
    const int size = static_cast<int>(state.range(0));
    const ffc::Case c = load_case(file, index, size);
    ffc::GlTable gl;
    void** slots = ffc::gl_table_slots(gl);
    for (int i = 0; i < ffc::kGlTableSize; ++i) slots[i] = ffshim::lookup(ffc::kGlTableNames[i]);
    auto create = reinterpret_cast<CreateFn>(ffshim::lookup("OSMesaCreateContextExt"));
    auto make_current = reinterpret_cast<MakeCurrentFn>(ffshim::lookup("OSMesaMakeCurrent"));
    auto destroy = reinterpret_cast<DestroyFn>(ffshim::lookup("OSMesaDestroyContext"));
    auto push_attrib = reinterpret_cast<void (*)(GLbitfield)>(ffshim::lookup("glPushAttrib"));
    auto pop_attrib = reinterpret_cast<void (*)()>(ffshim::lookup("glPopAttrib"));
    std::vector<unsigned char> buffer(std::size_t(size) * std::size_t(size) * 4);
    OSMesaContext ctx = create(OSMESA_RGBA, 24, 8, 0, nullptr);
    ffshim_select_profile(ctx, profile);
    make_current(ctx, buffer.data(), GL_UNSIGNED_BYTE, size, size);
    auto prepared = ffc::prepare_case(c.canonical);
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

BENCHMARK_MAIN();
