// `ffconform fuzz`'s loop: the generated cases (ffconform/fuzz.h) evaluated on two sides as `run` evaluates a
// suite's (evaluate_case, a worker per job and side, the reference cache in front), and every case that does not
// pass made a finding with its class. The CLI (app/fuzz.cpp) writes the findings and the summary.
#pragma once

#include "ffconform/cache.h"
#include "ffconform/case.h"
#include "ffconform/evaluate.h"
#include "ffconform/reduce.h"
#include "ffconform/report.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ffc {

// Evaluates every case on worker `job` of both sides, `jobs` threads taking the next case in turn; `on_result` is
// called (serialised) as each case is judged, with its index. Results in case order.
std::vector<CaseResult> evaluate_cases(const std::vector<Case>& cases, Side (&sides)[2], std::size_t jobs,
                                       const RenderCache& cache, const EvaluateOptions& options,
                                       const std::function<void(std::size_t, const CaseResult&)>& on_result);

// A generated case that did not pass.
struct FuzzFinding {
    std::size_t index = 0;  // the case's position in the run's list of cases
    CaseResult result;
    // Where the scene hits a known Mesa departure from GL (known_mesa_deviation): that mesa-deviations scene's
    // name; a mismatch there is not the shim's to fix.
    std::string known_deviation;
    // explain's verdict ("lighting", "raster" or "both", verdict_name) at the case's max_at pixel, for a blamed
    // mismatch; "" where explain was not run or could not say (a coverage-only difference has no max_at).
    std::string verdict;
};

// The class a finding is counted under in the summary: "known Mesa deviation (mesa-deviations/NAME)" for a known
// deviation; "crash", "timeout", "error" or "unstable" for a case that was not compared; for a mismatch, its top
// blame entry ("GL_LIGHT1 spot") where the case was blamed (blame_case), else "mismatch (not blamed: ...)"; then
// explain's verdict where there is one ("GL_LIGHT1 spot, lighting").
std::string finding_class(const FuzzFinding& finding);

// A finding's scene reduced (reduce_scene_steps, ffconform/reduce.h): a candidate is kept while it still ends as the
// case did -- the same status (out of the case's tolerance, or the same crash, timeout or error on the same side),
// rendered on worker `job` of both sides without the cache or the knife-edge masks: for findings that reduce_case
// (the same top blame entry) cannot take -- a crash, timeout or error, or a mismatch blame could not split.
// At most `max_steps` candidates.
Result<ReduceResult> reduce_finding(const Case& c, const CaseResult& result, Side (&sides)[2], std::size_t job,
                                    const EvaluateOptions& options, std::size_t max_steps);

// The findings of a fuzz run's results, in case order.
std::vector<FuzzFinding> fuzz_findings(const std::vector<Case>& cases, const std::vector<CaseResult>& results);

} // namespace ffc
