// The fixed scenes of `ffconform bench` (bench.h), as scene text per configuration: shared by the bench and
// by bench/bench_shim.cpp, which times the same configurations in-process (no worker, no pipe).
#pragma once

#include <string>
#include <vector>

namespace ffc {

struct BenchConfig {
    std::string scene, tessellation, shade; // e.g. "sphere", "24x12", "smooth"
    std::string text;                       // the scene file's JSON, one case
    bool truth = false; // the scene's truth (shade "phong", finest tessellation), not a row
};

// Every configuration, scene by scene, tessellation coarse to fine, shade flat, smooth, phong; then each
// scene's truth. `size`: image width and height in pixels.
std::vector<BenchConfig> bench_configs(int size);

} // namespace ffc
