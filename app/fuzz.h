// `ffconform fuzz`: random legal scenes (ffconform/fuzz.h) rendered on a reference and a test backend as `run`
// renders a suite (ffconform/fuzz_run.h); every case that does not pass saved as a scene file with its class, and a
// summary of the classes printed and written as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ffc {

struct FuzzOptions {
    std::string ref = "mesa:llvmpipe";
    std::string test = "shim";
    std::uint64_t seed = 0;
    std::uint64_t count = 0;
    std::uint64_t first = 0;        // the index of the first case (--first K: cases K..K+count-1)
    std::string out = "ffconform-fuzz"; // findings and fuzz.json
    std::string write_scenes;       // "" none: else every generated scene as a scene file there
    bool render = true;             // false: generate (and write) only
    bool illegal = false;
    std::vector<std::string> replay; // --illegal --replay FILE...: call streams judged instead of generated ones
    std::size_t reduce_steps = 200; // candidates tried per finding (0: findings are saved unreduced)
    int jobs = 0;                   // 0: one per CPU core
    double timeout_s = 120.0;
    bool no_cache = false;
    std::string cache_dir;
    bool quiet = false;
    std::string executable;         // for worker processes
};

// Exit codes as run's: 0 no finding (known Mesa deviations apart), 1 a finding, 2 bad input, 3 a backend could not
// start or a file could not be written.
int fuzz_command(const FuzzOptions& options);

} // namespace ffc
