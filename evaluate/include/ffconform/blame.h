// Blame: which light and which term of the lighting equation a failing case's error comes from. Both sides
// re-render the case with one light at a time and one term at a time (scene edits on the typed scene), on the
// float buffer, and the case's error is attributed to the renders whose sides disagree. `run` blames its
// failing cases (worst first, at most --blame-limit); `reduce` and `fuzz` use the top entry as a case's class.
#pragma once

#include "ffconform/case.h"
#include "ffconform/error.h"
#include "ffconform/evaluate.h"
#include "ffconform/report.h" // BlameEntry

#include <optional>
#include <string>
#include <vector>

namespace ffc {

// BlameEntry (one share of a case's error) is in ffconform/report.h, with the CaseResult that holds it.

// "GL_LIGHT1 spot: 91% of the error", "raster: 100% of the error": the top entry as the terminal line and JUnit
// failure text name it.
std::string describe_blame(const BlameEntry& top);

struct BlameOptions {
    double timeout_s = 120.0; // per render and side
};

// The case's error attributed, sorted by share (largest first). Renders on worker `job` of both sides (never
// the cache: the edited scenes are not suite cases). An Error when a side fails to render an edited scene.
Result<std::vector<BlameEntry>> blame_case(const Case& c, Side (&sides)[2], std::size_t job, const BlameOptions& options,
                                           const EvaluateOptions& evaluate);

} // namespace ffc
