// `ffconform reduce` (docs/reference.md, "reduce"): the flags and the command; the reduction is ffconform/reduce.h.
#pragma once

#include <cstddef>
#include <string>

namespace ffc {

struct ReduceCommandOptions {
    std::string input;               // a scene file (or a folder or built-in suite that holds the case)
    std::string id;                  // --case; "" when the input holds one case
    std::string ref = "mesa:llvmpipe";
    std::string test = "shim";
    std::string output;              // -o: the reduced scene file (a trace: the reduced trace, *.calls)
    double timeout_s = 120.0;        // per render and backend
    std::size_t max_steps = 1000;    // candidates tried before the reduction stops where it is
    bool ignore_knife_edge = false;  // judge the tolerance without the knife-edge pixels, as run --ignore-knife-edge
    bool quiet = false;              // the first and last lines only
    std::string executable;          // this program, for worker processes
};

// Reduces the case and writes the scene file; returns the exit code: 0 written, 1 the case does not fail on these
// backends (nothing written), 2 bad input or usage, 3 a backend could not start or render the case.
int reduce_command(const ReduceCommandOptions& options);

} // namespace ffc
