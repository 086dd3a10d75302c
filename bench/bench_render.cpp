// Render time per backend, side by side in one run: each backend in its own worker process (Mesa and
// the shim both call themselves libOSMesa.so.8, and a process can hold only one of them), the same
// cases, the same machine, interleaved so that load on the machine hits every backend alike.
//
//   bench_render [--repeat N] [--case GLOB] [--size PIXELS] [--mesa-disk-cache] BACKEND...
//
// For each case and backend, in a new worker process (its start timed, from exec until it says it is ready): the first frame of an unlit triangle at the same
// size (the process warms up: code pages, buffers), then the case's first frame (a fresh state in a warm
// process: llvmpipe compiles the state's shaders now), then the median of N more frames of the case
// (state already seen: llvmpipe's shader cache is warm). A frame is what `ffconform run` times: the case
// replayed twice (RGBA8 and float readback) plus coverage.
// Ratios are printed against the first backend named.
#include "ffconform/worker.h"

#include "ffconform/case.h"

#include <nlohmann/json.hpp>

#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

struct Timing {
    double start_ms = 0;   // the worker's start, until it says it is ready (Mesa's or the shim's load included)
    double process_ms = 0; // the warm-up frame: first frame of a fresh process
    double first_ms = 0;   // the case's first frame: a fresh state
    double median_ms = 0;  // the case again: a state seen before
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    int repeat = 9;
    int size = 0; // 0: each scene's own size
    std::string glob = "*";
    std::vector<std::string> backends;
    bool disk_cache = false; // Mesa's on-disk shader cache; off unless --mesa-disk-cache
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (arg == "--case" && i + 1 < argc) glob = argv[++i];
        else if (arg == "--size" && i + 1 < argc) size = std::max(1, std::atoi(argv[++i]));
        else if (arg == "--mesa-disk-cache") disk_cache = true;
        else if (arg.rfind("-", 0) == 0) {
            return std::fprintf(stderr,
                                "bench_render: unknown option \"%s\"; usage: bench_render [--repeat N] [--case GLOB] "
                                "[--size PIXELS] [--mesa-disk-cache] BACKEND...\n",
                                arg.c_str()),
                   2;
        } else backends.push_back(arg);
    }
    if (backends.empty()) backends = {"mesa:llvmpipe", "mesa:softpipe"};
    // A fresh state means llvmpipe compiles the state's shaders; its on-disk cache (on by default in
    // Mesa, filled by any earlier run on this machine) would replace that by a file read. The workers
    // inherit this environment.
    if (!disk_cache) ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    const std::string executable = FFCONFORM_EXECUTABLE;

    std::vector<ffc::Case> cases;
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(FFCONFORM_SUITES_DIR "/default"))
        if (entry.path().extension() == ".json") files.push_back(entry.path().string()); // not textures/
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
        // --size: the same scene at another image size (the viewport follows "size").
        std::ifstream in(file);
        nlohmann::json scene = nlohmann::json::parse(in);
        if (size) scene["size"] = {size, size};
        auto loaded = ffc::load_scene_text(scene.dump(), file);
        if (!loaded) return std::fprintf(stderr, "bench_render: %s\n", loaded.error().message.c_str()), 2;
        for (auto& c : *loaded)
            if (fnmatch(glob.c_str(), c.id.c_str(), 0) == 0) cases.push_back(std::move(c));
    }
    if (cases.empty()) return std::fprintf(stderr, "bench_render: no case matches \"%s\"\n", glob.c_str()), 2;

    std::printf("%-52s", "case");
    for (const auto& b : backends) std::printf(" %15s first/median ms", b.c_str());
    std::printf("\n");
    std::vector<std::vector<Timing>> all(backends.size());
    for (const auto& c : cases) {
        std::printf("%-52s", c.id.c_str());
        for (std::size_t b = 0; b < backends.size(); ++b) {
            // A new worker per case and backend: the first frame really meets a fresh state.
            ffc::Worker worker;
            const auto started = std::chrono::steady_clock::now();
            ffc::WorkerStart start = worker.start(executable, backends[b], 120);
            const double start_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
            if (!start.ok) return std::fprintf(stderr, "\nbench_render: %s\n", start.message.c_str()), 3;
            Timing t;
            std::vector<double> warm;
            const std::string warmup = "{\"objects\":[{\"positions\":[[-1,-1,0],[1,-1,0],[0,1,0]],\"type\":\"triangles\"}],"
                                       "\"size\":[" + std::to_string(c.width) + "," + std::to_string(c.height) + "]}";
            ffc::RenderOutcome first = worker.render(warmup, c.width, c.height, 120);
            if (first.kind != ffc::RenderOutcome::Kind::ok)
                return std::fprintf(stderr, "\nbench_render: warm-up on %s: %s\n", backends[b].c_str(), first.message.c_str()), 3;
            t.start_ms = start_ms;
            t.process_ms = first.ms;
            for (int r = 0; r <= repeat; ++r) {
                ffc::RenderOutcome out = worker.render(c.canonical, c.width, c.height, 120);
                if (out.kind != ffc::RenderOutcome::Kind::ok)
                    return std::fprintf(stderr, "\nbench_render: %s on %s: %s\n", c.id.c_str(), backends[b].c_str(),
                                        out.message.c_str()),
                           3;
                if (r == 0) t.first_ms = out.ms;
                else warm.push_back(out.ms);
            }
            t.median_ms = median(warm);
            all[b].push_back(t);
            std::printf(" %14.2f / %-14.2f", t.first_ms, t.median_ms);
            std::fflush(stdout);
        }
        std::printf("\n");
    }
    // Medians over all cases, and apart over the fixed-function ones and the phong ones (the reference
    // renders phong with a GLSL program, whose costs are of another kind).
    auto summarise = [&](const char* title, auto keep) {
        std::vector<std::size_t> picked;
        for (std::size_t i = 0; i < cases.size(); ++i)
            if (keep(cases[i])) picked.push_back(i);
        if (picked.empty()) return;
        std::printf("\nmedian over %zu %s (xR = %s time / this backend's time, median of per-case ratios):\n",
                    picked.size(), title, backends[0].c_str());
        for (std::size_t b = 0; b < backends.size(); ++b) {
            std::vector<double> starts, process, first, warm, ratio_process, ratio_first, ratio_warm;
            for (std::size_t i : picked) {
                const Timing& t = all[b][i];
                const Timing& base = all[0][i];
                starts.push_back(t.start_ms);
                process.push_back(t.process_ms);
                first.push_back(t.first_ms);
                warm.push_back(t.median_ms);
                ratio_process.push_back(base.process_ms / t.process_ms);
                ratio_first.push_back(base.first_ms / t.first_ms);
                ratio_warm.push_back(base.median_ms / t.median_ms);
            }
            std::printf("  %-16s fresh process %8.2f ms (x%.2f)   fresh state %8.2f ms (x%.2f)   warm %8.2f ms (x%.2f)\n",
                        backends[b].c_str(), median(process), median(ratio_process), median(first), median(ratio_first),
                        median(warm), median(ratio_warm));
            std::printf("  %-16s worker start %8.2f ms (exec until ready)\n", "", median(starts));
            if (b == 0) continue;
            // The cases this backend gains least on, warm: where the next speed-up is to be found.
            std::vector<std::size_t> order(picked.size());
            for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
            std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return ratio_warm[l] < ratio_warm[r]; });
            const auto under_2 = std::count_if(ratio_warm.begin(), ratio_warm.end(), [](double r) { return r < 2.0; });
            std::printf("  %-16s warm: lowest x%.2f, %td of %zu cases under x2; the five lowest:\n", "", ratio_warm[order[0]],
                        under_2, picked.size());
            for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k) {
                const std::size_t i = picked[order[k]];
                std::printf("  %-16s   %-52s %8.2f ms against %8.2f ms (x%.2f)\n", "", cases[i].id.c_str(),
                            all[b][i].median_ms, all[0][i].median_ms, ratio_warm[order[k]]);
            }
        }
    };
    auto is_phong = [](const ffc::Case& c) {
        return c.scene->shade_model == ffc::scene::Scene::Shade::Phong ||
               c.scene->specular_model == ffc::scene::Scene::Specular::Phong;
    };
    summarise("cases", [](const ffc::Case&) { return true; });
    summarise("fixed-function cases", [&](const ffc::Case& c) { return !is_phong(c); });
    summarise("phong cases", is_phong);
    std::printf("\nMesa's on-disk shader cache: %s\n",
                disk_cache ? "on (fresh state may load llvmpipe's compiled shaders from an earlier run)"
                           : "off (MESA_SHADER_CACHE_DISABLE=true: a fresh state is compiled, as on a new machine)");
    return 0;
}
