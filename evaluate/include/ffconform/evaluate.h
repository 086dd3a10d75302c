// Evaluation: what happens to one case between the backends and the reports. Render it on each side (a
// worker process per job, the reference cache in front), measure the knife edges, apply the tolerance
// and the scene's expectations, and return a plain CaseResult. `run` calls it per case; `curves`, `bench`
// and `render` use its workers and judgement. Policy about output (images, reports, exit codes) is the
// caller's.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/cache.h"
#include "ffconform/case.h"
#include "ffconform/compare.h"
#include "ffconform/error.h"
#include "ffconform/report.h"
#include "ffconform/worker.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ffc {

// Whether a case passes: no more than max_percent of its pixels are over max_lsb or differ in coverage.
bool within_tolerance(const Comparison& metrics, const Tolerance& tolerance);

// A scene's backend pattern (case.h, BackendPattern) is an exact backend name that parse_backend_name
// accepts ("shim" and "shim:llvmpipe" are the same backend), or "KIND:*" with KIND mesa, osmesa or shim:
// every backend of that kind. The error is one line: the pattern's file, line, column and key, the bad
// value and what would be right. (Where the build has no shim library, shim names are taken as written:
// no run here can use them.)
Status check_backend_pattern(const BackendPattern& pattern);
// Whether a checked pattern names the backend.
bool pattern_matches(const BackendPattern& pattern, const BackendSpec& backend);

// What a case's expectations say about a run of `ref` against `test`.
struct AppliedExpectation {
    bool finite_ref = false, finite_test = false; // that side's float buffer must hold no NaN/Inf
    std::optional<KnownDeviation> deviation;      // the first expect.differ entry whose pair is (ref, test)
                                                  // in either order
    bool applies() const { return finite_ref || finite_test || deviation.has_value(); }
};
AppliedExpectation apply_expectation(const Expectation& expect, const BackendSpec& ref,
                                     const BackendSpec& test);

// The verdict on a compared case. A NaN or Inf in the float buffer of a side that must be finite fails the
// case, whatever else holds ("expect.finite: shim:spec wrote NaN at pixel (3,5) channel G ..."). Otherwise
// `within` (the tolerance) decides: pass/fail, or, where a known deviation applies, xfail/xpass.
// An xfail's message: "known deviation (expect.differ[0], mesa:* vs shim:spec): why".
std::string known_deviation_text(const KnownDeviation& d);
struct CaseVerdict {
    CaseStatus status = CaseStatus::pass;
    std::string message; // "" on pass
};
CaseVerdict judge_case(bool within, const Image& ref, const Image& test, const AppliedExpectation& expect,
                       const std::string& ref_name, const std::string& test_name);

// One side of the comparison: a backend, its identity and a worker per job (started when first used).
struct Side {
    std::string label; // "ref" / "test"
    BackendSpec spec;
    BackendIdentity identity;
    std::vector<std::unique_ptr<Worker>> workers;
    // false: the side's frames neither come from nor go to the cache (run --check-determinism's reference,
    // whose frames are cached only once they are shown stable). Knife-edge masks are cached either way.
    bool cache_frames = true;
    bool own_workers = false; // the workers were started for one case alone (side_for_one_case)
};

// How a case is evaluated (the CLI's run flags that concern one case).
struct EvaluateOptions {
    bool knife_edge = true;             // render each lit case's knife-edge mask and report those pixels apart
    double knife_edge_epsilon = 1.0 / 65536.0;
    bool ignore_knife_edge = false;     // judge the tolerance without the knife-edge pixels
    double timeout_s = 120.0;           // per case and backend
    std::string executable;             // this program, for worker processes
};

// A rendered frame of one side, and whether it came from the cache.
struct SideFrame {
    bool ok = false;
    bool cached = false;
    RenderOutcome outcome;
};
// Renders `scene_text` (a canonical text) on the side's worker `job`, starting it if it is not running.
RenderOutcome render_on_worker(Side& side, std::size_t job, const std::string& scene_text, int width, int height,
                               const EvaluateOptions& options);
// The case's knife-edge mask (Worker::render_knife_edge_mask, options.knife_edge_epsilon) on the side's worker `job`,
// starting it if it is not running; for a case with has_knife_edges.
RenderOutcome render_knife_edge_mask_on_worker(Side& side, std::size_t job, const Case& c,
                                              const EvaluateOptions& options);
// ffconform explain: the case's vertices drawn lit as points (Worker::render_points) on the side's worker `job`,
// starting it if it is not running.
RenderOutcome render_points_on_worker(Side& side, std::size_t job, const std::string& scene_text, int width,
                                      int height, const std::vector<LitPoint>& points, const EvaluateOptions& options);
// Executes a call stream's text (docs/calls.md) on the side's worker `job`, starting it if it is not running: the
// frame (RGBA8, float, coverage) and, with errors_after_each_call, glGetError after each call of the RGBA8 pass.
// A stream that does not parse, or needs what the backend lacks, is an `error` outcome naming it; a crash or hang
// of the driver a `crash` or `timeout` outcome (options.timeout_s), after which the worker restarts on next use.
CallStreamOutcome render_call_stream_on_worker(Side& side, std::size_t job, const std::string& stream,
                                               const EvaluateOptions& options, bool errors_after_each_call = true);
// The case's frame rendered on the side's worker `job` (never the cache): a scene's canonical text rendered, a
// trace's stream executed (without glGetError after each call). A trace's frame has no coverage: the stencil
// buffer that a case's replay fills with 1 where a fragment was drawn is the program's own in a trace.
RenderOutcome render_case_on_worker(Side& side, std::size_t job, const Case& c, const EvaluateOptions& options);
// The outcome with its image's coverage dropped (a trace's frame; blame's renders of a trace's edits).
RenderOutcome without_coverage(RenderOutcome frame);
// Whether a case renders in workers of its own: its scene says "isolate" (docs/determinism.md). evaluate_case and
// check_determinism then start a worker per side for the case alone (its knife-edge mask renders after it in the
// reference's) and stop them after; its frames are cached like any other (a fresh worker's frame is the case's own).
inline bool isolated(const Case& c) { return c.scene && !c.scene->isolate.empty(); }
// A copy of the side (backend, identity, cache use) with one worker of its own, not started yet.
Side side_for_one_case(const Side& side);
// The case's frame on the side: from the cache, else rendered and stored (a side with cache_frames false:
// rendered, not cached).
SideFrame render_case(Side& side, std::size_t job, const Case& c, const RenderCache& cache,
                      const EvaluateOptions& options);

// Knife edges: the mask's pixels (red > 0.5 where the mask case drew) counted, their differences counted, and
// the comparison repeated with them left out (made equal on both sides), into `result`.
void measure_knife_edge(const Image& ref, const Image& test, const Image& mask, CaseResult& result);

// The whole evaluation of one case on worker `job` of both sides: the frames (kept in `frames` for the
// caller's images), the comparison, the knife edges, the expectations and the verdict. `mask`, when given, receives
// the knife-edge mask (the reference's render of knife_edge_case: red > 0.5 on an edge; left empty when none).
CaseResult evaluate_case(const Case& c, Side (&sides)[2], std::size_t job, const RenderCache& cache,
                         const EvaluateOptions& options, Image (&frames)[2], Image* mask = nullptr);

// run --check-determinism. Two renders of one frame compared: pixels whose 8-bit value or coverage differs,
// and the largest 8-bit difference.
DeterminismCheck compare_renders(const Image& first, const Image& second);
// The case's reference frame rendered again on `check` (a side of fresh workers that render the cases in
// another order; never the cache; an isolated case in a worker of its own) and compared with `first`, the frame
// the case was judged on: fills r.determinism. A frame that differs makes the case `unstable` (its verdict is
// void: the message says what it was); a second render that fails makes it crash/timeout/error on "ref".
// Returns whether the frame was shown stable.
bool check_determinism(const Case& c, Side& check, std::size_t job, const Image& first, const EvaluateOptions& options,
                       CaseResult& r);

} // namespace ffc
