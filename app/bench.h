// `ffconform bench`: the speed/accuracy trade, measured in one run on one machine. Each backend renders a
// fixed set of scenes at every shade model (flat, smooth, phong) and tessellation (coarse to fine); per
// configuration it reports the time per frame (the first frame apart: a new state's cost) and the error
// against the truth (shim:spec, phong, the finest tessellation): max LSB, RMSE, % pixels > 1 LSB.
// Output: a table on stdout, bench.csv, bench.json, pareto.svg (error against time, a panel per scene) and
// bench.html (the figure and the table; ffconform/bench_report.h) in --out.
#pragma once

#include <string>
#include <vector>

namespace ffc {

struct BenchOptions {
    std::vector<std::string> backends; // empty: mesa:llvmpipe mesa:softpipe shim:llvmpipe shim:softpipe shim:spec shim:fast
    int size = 128;                    // image width and height, pixels
    int repeat = 5;                    // frames after the first; the median is reported
    std::string out = "ffconform-bench";
    double timeout_s = 120.0;          // per frame
    // The CPU every worker is pinned to, so that every backend's frames run on the same core (two cores of a
    // shared VM can differ by 40%): kCpuAuto the highest-numbered CPU this process may use (CPU 0 usually takes
    // the most interrupts), kCpuUnpinned (-1) none.
    static constexpr int kCpuAuto = -1000, kCpuUnpinned = -1;
    int cpu = kCpuAuto;
};

// Exit codes as `run`: 0 done, 2 bad input (nothing written), 3 a backend failed to start or render.
int bench_command(const std::string& executable, const BenchOptions& options);

} // namespace ffc
