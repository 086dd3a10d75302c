// `ffconform curves` (README.md, "Curve checks"): the flags and the command; the model, the ramps and the
// judge are ffconform/curves.h.
#pragma once

#include "ffconform/curves.h"
#include "ffconform/error.h"

#include <array>
#include <string>
#include <vector>

namespace ffc {

struct CurvesOptions {
    std::vector<std::string> inputs;   // ramps: scene files, folders, built-in suites; empty: "curves"
    std::vector<std::string> backends; // empty: the five (mesa, shim) x (llvmpipe, softpipe), shim:spec
    std::string json;                  // --json FILE; "" writes none
    double timeout_s = 120.0;          // per step and backend
    std::string executable;            // this program, for worker processes
};

// Prints the table, writes --json, returns the exit code: 0 every property holds on every backend,
// 1 some property is broken unexpectedly or an expected break is gone, 2 bad input, 3 a backend could not
// start or render.
int curves_command(const CurvesOptions& options);

} // namespace ffc
