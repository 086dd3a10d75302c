// Costs of the conformance loop's own parts, apart from the backends: comparing two frames, loading
// and expanding the default suite. Ratios between these and a backend's render time say where a run's
// time goes. Run: build/bench/bench_loop (never by ctest).
#include "ffconform/case.h"
#include "ffconform/compare.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <random>

namespace {

ffc::Image noisy_frame(int size, unsigned seed) {
    ffc::Image image;
    image.width = image.height = size;
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> byte(0, 255);
    image.rgba8.resize(image.pixel_count() * 4);
    image.rgba_float.resize(image.pixel_count() * 4);
    image.coverage.assign(image.pixel_count(), 1);
    for (std::size_t i = 0; i < image.rgba8.size(); ++i) {
        image.rgba8[i] = static_cast<std::uint8_t>(byte(random));
        image.rgba_float[i] = float(image.rgba8[i]) / 255.0f;
    }
    return image;
}

void BM_CompareFrames(benchmark::State& state) {
    const int size = static_cast<int>(state.range(0));
    const ffc::Image ref = noisy_frame(size, 1), test = noisy_frame(size, 2);
    for (auto _ : state) benchmark::DoNotOptimize(ffc::compare_frames(ref, test));
    state.SetItemsProcessed(state.iterations() * size * size);
}
BENCHMARK(BM_CompareFrames)->Arg(64)->Arg(256)->Arg(1024);

void BM_LoadDefaultSuite(benchmark::State& state) {
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(FFCONFORM_SUITES_DIR "/default"))
        files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    std::size_t cases = 0;
    for (auto _ : state) {
        cases = 0;
        for (const auto& file : files) cases += ffc::load_scene_file(file)->size();
    }
    state.counters["cases"] = double(cases);
}
BENCHMARK(BM_LoadDefaultSuite);

} // namespace

BENCHMARK_MAIN();
