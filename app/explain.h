// `ffconform explain` (docs/reference.md, "explain"): the flags and the command; the work is ffconform/explain.h.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace ffc {

struct ExplainFlags {
    std::string scene;                 // a scene file (or a built-in suite's scene, as run takes it)
    std::string case_id;               // --case; "" when the scene has one case
    std::string pixel;                 // --pixel X,Y (y counted from the bottom row, as run's max_at)
    std::string ref = "mesa:llvmpipe";
    std::string test = "shim";
    bool json = false;
    double timeout_s = 120.0;          // per render and backend
    std::string executable;            // this program, for worker processes
};

// Registers the subcommand and its flag table on `app`.
CLI::App* add_explain(CLI::App& app, ExplainFlags& flags);

// Prints the explanation (a table, or --json); returns the exit code: 0 explained, 2 bad input (no such case,
// a pixel outside the image, a bad backend name), 3 a backend could not start or render.
int explain_command(const ExplainFlags& flags);

} // namespace ffc
