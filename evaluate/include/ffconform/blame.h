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

// BlameEntry (one share of a case's error) is in ffconform/report.h, with the CaseResult that holds it, and so is
// describe_blame ("GL_LIGHT1 spot: 91% of the error"), which the report writers use for the terminal line and
// the JUnit failure text.

struct BlameOptions {
    double timeout_s = 120.0; // per render and side
};

// The case's error attributed, sorted by share (largest first; ties by light, terms of no light first, then by
// term), the shares summing to 1; entries under 0.01% of the error are left out. Renders the case itself again
// and its edits on worker `job` of both sides (each side needs more than `job` workers; one not running is started
// with evaluate.executable; never the cache: the edited scenes are not suite cases; an isolated case in workers of
// its own). Any case may be blamed: one whose float and 8-bit frames agree everywhere gives a single entry, raster
// with share 1 and max_abs 0. An Error when a side fails to render a scene or has no worker `job`.
// Deterministic: the same frames give the same entries.
// Costs 2 renders per side for an unlit case; a lit one adds emission and scene ambient (where not black) and
// per light up to 7 (alone; with a cone or attenuation, without them and one or two factor probes; each colour term
// that is not black).
Result<std::vector<BlameEntry>> blame_case(const Case& c, Side (&sides)[2], std::size_t job, const BlameOptions& options,
                                           const EvaluateOptions& evaluate);

// The failing cases `run` blames: those of status fail (an xpass or an unstable case has no error to blame),
// worst first -- by max_abs_lsb, then pixels_differing, then coverage_mismatch, larger first; ties in report
// order -- at most `limit` of them. Indices into `results`.
std::vector<std::size_t> cases_to_blame(const std::vector<CaseResult>& results, std::size_t limit);

} // namespace ffc
