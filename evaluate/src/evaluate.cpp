// Evaluation of one case (evaluate.h): render on both sides, compare, knife edges, expectations, verdict.
#include "ffconform/evaluate.h"

#include "ffconform/knife_edge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>

namespace ffc {

namespace {

CaseStatus status_of(RenderOutcome::Kind kind) {
    switch (kind) {
    case RenderOutcome::Kind::crash: return CaseStatus::crash;
    case RenderOutcome::Kind::timeout: return CaseStatus::timeout;
    default: return CaseStatus::error;
    }
}

} // namespace

bool within_tolerance(const Comparison& m, const Tolerance& tolerance) {
    std::int64_t over = m.coverage_mismatch;
    for (int d = std::max(0, tolerance.max_lsb + 1); d < 256; ++d) over += m.lsb_histogram[static_cast<std::size_t>(d)];
    if (over == 0) return true;
    return m.pixels > 0 && 100.0 * double(over) / double(m.pixels) <= tolerance.max_percent;
}

namespace {

struct Family {
    const char* name;
    BackendKind kind;
};
constexpr Family kFamilies[] = {
    {"mesa", BackendKind::mesa}, {"osmesa", BackendKind::osmesa}, {"shim", BackendKind::shim}};

// A pattern's backend name as parse_backend_name normalises it ("shim" -> "shim:llvmpipe"); "" for a family.
std::string normalised_name(const std::string& text) {
    if (text.ends_with(":*")) return "";
    if (auto spec = parse_backend_name(text)) return spec->name;
    return text == "shim" ? "shim:llvmpipe" : text; // a shim name in a build without the shim library
}

std::string value_text(float v) { return std::isnan(v) ? "NaN" : v > 0 ? "+Inf" : "-Inf"; }

} // namespace

Status check_backend_pattern(const BackendPattern& pattern) {
    const std::string& text = pattern.text;
    if (text.find('*') != std::string::npos) {
        for (const Family& f : kFamilies)
            if (text == std::string(f.name) + ":*") return Ok{};
        return Error{pattern.where + ": \"" + text +
                     "\" is not a backend family; expected mesa:*, osmesa:* or shim:*, or one backend's name"};
    }
    auto spec = parse_backend_name(text);
    if (spec) return Ok{};
    // Without the shim library no run can use a shim backend; the pattern is taken as written.
    if ((text == "shim" || text.starts_with("shim:")) && shim_library_path().empty()) return Ok{};
    return Error{pattern.where + ": " + spec.error().message + " (or a family: mesa:*, osmesa:*, shim:*)"};
}

bool pattern_matches(const BackendPattern& pattern, const BackendSpec& backend) {
    for (const Family& f : kFamilies)
        if (pattern.text == std::string(f.name) + ":*") return backend.kind == f.kind;
    return normalised_name(pattern.text) == backend.name;
}

AppliedExpectation apply_expectation(const Expectation& expect, const BackendSpec& ref,
                                     const BackendSpec& test) {
    AppliedExpectation applied;
    for (const BackendPattern& p : expect.finite) {
        applied.finite_ref = applied.finite_ref || pattern_matches(p, ref);
        applied.finite_test = applied.finite_test || pattern_matches(p, test);
    }
    for (const KnownDeviation& d : expect.differ) {
        const bool straight = pattern_matches(d.between[0], ref) && pattern_matches(d.between[1], test);
        const bool swapped = pattern_matches(d.between[1], ref) && pattern_matches(d.between[0], test);
        if (straight || swapped) {
            applied.deviation = d;
            break;
        }
    }
    return applied;
}

std::string known_deviation_text(const KnownDeviation& d) {
    return "known deviation (" + d.key + ", " + d.between[0].text + " vs " + d.between[1].text + "): " + d.why;
}

CaseVerdict judge_case(bool within, const Image& ref, const Image& test, const AppliedExpectation& expect,
                       const std::string& ref_name, const std::string& test_name) {
    for (int s = 0; s < 2; ++s) {
        if (!(s == 0 ? expect.finite_ref : expect.finite_test)) continue;
        if (auto bad = find_nonfinite(s == 0 ? ref : test)) {
            char at[160];
            std::snprintf(at, sizeof at, " at pixel (%d,%d) channel %c (%lld non-finite samples in the frame)",
                          bad->x, bad->y, "RGBA"[bad->channel & 3], static_cast<long long>(bad->samples));
            return {CaseStatus::fail, "expect.finite: " + (s == 0 ? ref_name : test_name) + " wrote " +
                                          value_text(bad->value) + at +
                                          "; expected no NaN or Inf in its float buffer"};
        }
    }
    if (!expect.deviation) return {within ? CaseStatus::pass : CaseStatus::fail, ""};
    const KnownDeviation& d = *expect.deviation;
    const std::string pair = d.between[0].text + " vs " + d.between[1].text;
    if (!within) return {CaseStatus::xfail, known_deviation_text(d)};
    return {CaseStatus::xpass, "the known deviation is gone: within tolerance, where " + d.key + " (" + pair +
                                   ") expects a difference (\"" + d.why + "\"); update the scene's expect"};
}

namespace {

// Starts the side's worker `job` if it is not running: the start's failure as a crash outcome, or nothing.
std::optional<RenderOutcome> start_worker(Side& side, std::size_t job, const EvaluateOptions& options) {
    Worker& worker = *side.workers[job];
    if (worker.running()) return std::nullopt;
    WorkerStart start = worker.start(options.executable, side.spec.name, options.timeout_s);
    if (start.ok) return std::nullopt;
    RenderOutcome failed;
    failed.kind = RenderOutcome::Kind::crash;
    failed.message = start.message;
    return failed;
}

} // namespace

RenderOutcome render_on_worker(Side& side, std::size_t job, const std::string& scene_text, int width, int height,
                               const EvaluateOptions& options) {
    Worker& worker = *side.workers[job];
    if (auto failed = start_worker(side, job, options)) return *failed;
    return worker.render(scene_text, width, height, options.timeout_s);
}

CallStreamOutcome render_call_stream_on_worker(Side& side, std::size_t job, const std::string& stream,
                                               const EvaluateOptions& options, bool errors_after_each_call) {
    Worker& worker = *side.workers[job];
    if (auto failed = start_worker(side, job, options)) {
        CallStreamOutcome result;
        result.frame = std::move(*failed);
        return result;
    }
    return worker.render_call_stream(stream, options.timeout_s, errors_after_each_call);
}

RenderOutcome render_knife_edge_mask_on_worker(Side& side, std::size_t job, const Case& c,
                                              const EvaluateOptions& options) {
    Worker& worker = *side.workers[job];
    if (auto failed = start_worker(side, job, options)) return *failed;
    return worker.render_knife_edge_mask(c.canonical, c.width, c.height, options.knife_edge_epsilon, options.timeout_s);
}

RenderOutcome render_points_on_worker(Side& side, std::size_t job, const std::string& scene_text, int width,
                                      int height, const std::vector<LitPoint>& points, const EvaluateOptions& options) {
    Worker& worker = *side.workers[job];
    if (auto failed = start_worker(side, job, options)) return *failed;
    return worker.render_points(scene_text, width, height, points, options.timeout_s);
}

RenderOutcome render_case_on_worker(Side& side, std::size_t job, const Case& c, const EvaluateOptions& options) {
    if (!is_trace(c)) return render_on_worker(side, job, c.canonical, c.width, c.height, options);
    return without_coverage(render_call_stream_on_worker(side, job, c.canonical, options, false).frame);
}

RenderOutcome without_coverage(RenderOutcome frame) {
    frame.image.coverage.clear();
    return frame;
}

SideFrame render_case(Side& side, std::size_t job, const Case& c, const RenderCache& cache,
                      const EvaluateOptions& options) {
    SideFrame frame;
    const bool cached = side.cache_frames;
    if (auto hit = cached ? cache.load(side.identity, c.canonical, c.width, c.height) : std::nullopt) {
        frame.ok = frame.cached = true;
        frame.outcome.image = std::move(*hit);
        return frame;
    }
    frame.outcome = render_case_on_worker(side, job, c, options);
    frame.ok = frame.outcome.kind == RenderOutcome::Kind::ok;
    if (frame.ok && cached) cache.store(side.identity, c.canonical, c.width, c.height, frame.outcome.image);
    return frame;
}

void measure_knife_edge(const Image& ref, const Image& test, const Image& mask, CaseResult& r) {
    if (mask.width != ref.width || mask.height != ref.height || ref.width != test.width || ref.height != test.height)
        return;
    Image outside = test; // the test frame with the mask's pixels set to the reference's
    const std::size_t n = ref.pixel_count();
    r.knife_edge_measured = true;
    for (std::size_t i = 0; i < n; ++i) {
        const bool on_mask = mask.rgba8[i * 4] > 127 && (mask.coverage.empty() || mask.coverage[i]);
        if (!on_mask) continue;
        ++r.knife_edge_pixels;
        bool differs = std::memcmp(&ref.rgba8[i * 4], &outside.rgba8[i * 4], 4) != 0;
        if (!ref.coverage.empty() && !outside.coverage.empty()) {
            differs = differs || ref.coverage[i] != outside.coverage[i];
            outside.coverage[i] = ref.coverage[i];
        }
        r.knife_edge_differing += differs;
        std::memcpy(&outside.rgba8[i * 4], &ref.rgba8[i * 4], 4);
        if (!ref.rgba_float.empty() && outside.rgba_float.size() == ref.rgba_float.size())
            std::memcpy(&outside.rgba_float[i * 4], &ref.rgba_float[i * 4], 4 * sizeof(float));
    }
    r.outside_knife_edge = compare_frames(ref, outside);
}

namespace {

// The knife-edge mask of the case on the reference side (cached under the case itself: deriving the mask
// scene costs more than reading its frame back), measured into `r`; false when the mask could not be made.
bool knife_edges(const Case& c, Side& ref_side, std::size_t job, const RenderCache& cache,
                 const EvaluateOptions& options, const Image& ref, const Image& test, CaseResult& r, Image* mask_out) {
    char epsilon[40];
    std::snprintf(epsilon, sizeof epsilon, "%.17g", options.knife_edge_epsilon);
    const std::string mask_key = std::string("knife-edge mask, epsilon ") + epsilon + ", of " + c.canonical;
    if (auto hit = cache.load(ref_side.identity, mask_key, c.width, c.height)) {
        measure_knife_edge(ref, test, *hit, r);
        if (mask_out) *mask_out = std::move(*hit);
        return true;
    }
    if (!has_knife_edges(*c.scene)) return true; // nothing can be a knife edge
    RenderOutcome mask = render_knife_edge_mask_on_worker(ref_side, job, c, options);
    if (mask.kind != RenderOutcome::Kind::ok) {
        r.failed_side = ref_side.label;
        r.message = "knife-edge mask: " + mask.message;
        return false;
    }
    cache.store(ref_side.identity, mask_key, c.width, c.height, mask.image);
    measure_knife_edge(ref, test, mask.image, r);
    if (mask_out) *mask_out = std::move(mask.image);
    return true;
}

} // namespace

Side side_for_one_case(const Side& side) {
    Side own;
    own.label = side.label;
    own.spec = side.spec;
    own.identity = side.identity;
    own.cache_frames = side.cache_frames;
    own.own_workers = true;
    own.workers.push_back(std::make_unique<Worker>());
    return own;
}

CaseResult evaluate_case(const Case& c, Side (&sides)[2], std::size_t job, const RenderCache& cache,
                         const EvaluateOptions& options, Image (&frames)[2], Image* mask) {
    if (isolated(c) && !(sides[0].own_workers && sides[1].own_workers)) {
        // Workers of its own on both sides, stopped when `own` goes (a side's one worker: the case's own).
        Side own[2] = {side_for_one_case(sides[0]), side_for_one_case(sides[1])};
        return evaluate_case(c, own, 0, cache, options, frames, mask);
    }
    CaseResult r;
    r.id = c.id;
    r.source = c.source;
    r.tolerance = c.tolerance;
    for (int s = 0; s < 2; ++s) {
        SideFrame frame = render_case(sides[s], job, c, cache, options);
        (s == 0 ? r.ref_ms : r.test_ms) = frame.cached ? 0.0 : frame.outcome.ms;
        (s == 0 ? r.ref_cached : r.test_cached) = frame.cached;
        if (!frame.ok) {
            r.status = status_of(frame.outcome.kind);
            r.failed_side = sides[s].label;
            r.message = frame.outcome.message;
            return r;
        }
        frames[s] = std::move(frame.outcome.image);
    }
    const Image& ref = frames[0];
    const Image& test = frames[1];
    r.metrics = compare_frames(ref, test);
    r.compared = true;
    // A trace has no typed scene to derive a knife-edge mask from.
    const bool mask_ok = !options.knife_edge || is_trace(c) || knife_edges(c, sides[0], job, cache, options, ref, test, r, mask);
    const Comparison& judged = options.ignore_knife_edge && r.knife_edge_measured ? r.outside_knife_edge : r.metrics;
    const AppliedExpectation expect = apply_expectation(c.expect, sides[0].spec, sides[1].spec);
    r.expect_applies = expect.applies();
    if (expect.finite_ref) r.finite_checked.push_back(sides[0].spec.name);
    if (expect.finite_test) r.finite_checked.push_back(sides[1].spec.name);
    r.deviation = expect.deviation;
    if (!mask_ok) {
        r.status = CaseStatus::error;
        return r;
    }
    CaseVerdict verdict = judge_case(within_tolerance(judged, c.tolerance), ref, test, expect, sides[0].spec.name,
                                     sides[1].spec.name);
    r.status = verdict.status;
    r.message = verdict.message;
    return r;
}

DeterminismCheck compare_renders(const Image& first, const Image& second) {
    DeterminismCheck d;
    if (first.width != second.width || first.height != second.height || first.rgba8.size() != second.rgba8.size()) {
        d.stable = false;
        d.pixels_differing = static_cast<std::int64_t>(std::max(first.pixel_count(), second.pixel_count()));
        d.max_abs_lsb = 255;
        return d;
    }
    const std::size_t n = first.pixel_count();
    const bool coverage = first.coverage.size() == n && second.coverage.size() == n;
    for (std::size_t i = 0; i < n; ++i) {
        int lsb = 0;
        for (int ch = 0; ch < 4; ++ch)
            lsb = std::max(lsb, std::abs(int(first.rgba8[i * 4 + ch]) - int(second.rgba8[i * 4 + ch])));
        const bool covered_apart = coverage && first.coverage[i] != second.coverage[i];
        if (lsb == 0 && !covered_apart) continue;
        ++d.pixels_differing;
        d.max_abs_lsb = std::max(d.max_abs_lsb, lsb);
    }
    d.stable = d.pixels_differing == 0;
    return d;
}

bool check_determinism(const Case& c, Side& check, std::size_t job, const Image& first, const EvaluateOptions& options,
                       CaseResult& r) {
    Side own;
    if (isolated(c)) own = side_for_one_case(check);
    RenderOutcome again = isolated(c) ? render_case_on_worker(own, 0, c, options)
                                      : render_case_on_worker(check, job, c, options);
    if (again.kind != RenderOutcome::Kind::ok) {
        r.status = status_of(again.kind);
        r.failed_side = check.label;
        r.message = "determinism check: the second render failed: " + again.message;
        return false;
    }
    r.determinism = compare_renders(first, again.image);
    if (r.determinism->stable) return true;
    char figures[200];
    std::snprintf(figures, sizeof figures, "%lld of %zu pixels differ, max %d LSB",
                  (long long)r.determinism->pixels_differing, first.pixel_count(), r.determinism->max_abs_lsb);
    const std::string was = to_string(r.status);
    r.message = std::string("the reference frame depends on what its worker rendered before: rendered again in a fresh "
                            "worker, in another order, ") +
                figures + "; not judged (it was " + was + ")" +
                (isolated(c) ? "; the case is isolated, so the renderer itself is not deterministic" : "");
    r.status = CaseStatus::unstable;
    return false;
}

} // namespace ffc
