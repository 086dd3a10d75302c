// A failing case reduced against both sides (ffconform/reduce.h, reduce_case): "still fails the same way" is out of
// the case's tolerance with the same top blame entry.
#include "ffconform/blame.h"
#include "ffconform/compare.h"
#include "ffconform/knife_edge.h"
#include "ffconform/reduce.h"

#include <cstring>
#include <memory>
#include <string>
#include <utility>

namespace ffc {

namespace {

const char* kind_name(RenderOutcome::Kind kind) {
    switch (kind) {
    case RenderOutcome::Kind::ok: return "ok";
    case RenderOutcome::Kind::error: return "error";
    case RenderOutcome::Kind::crash: return "crash";
    case RenderOutcome::Kind::timeout: return "timeout";
    }
    return "error";
}

// A candidate as a case: the original's id, source, tolerance and expectations, the candidate's scene.
Case candidate_case(const Case& original, const scene::Scene& candidate) {
    Case k = make_case(std::make_shared<const scene::Scene>(candidate), original.id, original.source);
    k.tolerance = original.tolerance;
    k.expect = original.expect;
    return k;
}

// What one candidate measured: whether it is out of tolerance, and how it fared, in words.
struct Judged {
    bool out_of_tolerance = false;
    std::string outcome;
};

std::string measured(const Comparison& m) {
    return "max " + std::to_string(m.max_abs_lsb) + " LSB, " + std::to_string(m.pixels_differing) + " px differ, " +
           std::to_string(m.coverage_mismatch) + " coverage";
}

// Renders the candidate on both sides (never the cache) and judges it against the case's tolerance, as
// evaluate_case does: with the knife-edge pixels left out when the run ignores them.
Judged judge(const Case& k, Side (&sides)[2], std::size_t job, const EvaluateOptions& evaluate) {
    Judged j;
    Image frames[2];
    for (int s = 0; s < 2; ++s) {
        RenderOutcome out = render_on_worker(sides[s], job, k.canonical, k.width, k.height, evaluate);
        if (out.kind != RenderOutcome::Kind::ok) {
            j.outcome = "fails another way (" + sides[s].label + " " + kind_name(out.kind) + ": " + out.message + ")";
            return j;
        }
        frames[s] = std::move(out.image);
    }
    CaseResult r;
    r.metrics = compare_frames(frames[0], frames[1]);
    const Comparison* judged = &r.metrics;
    if (evaluate.ignore_knife_edge) {
        if (has_knife_edges(*k.scene)) {
            RenderOutcome mask = render_knife_edge_mask_on_worker(sides[0], job, k, evaluate);
            if (mask.kind == RenderOutcome::Kind::ok) {
                measure_knife_edge(frames[0], frames[1], mask.image, r);
                if (r.knife_edge_measured) judged = &r.outside_knife_edge;
            }
        }
    }
    j.out_of_tolerance = !within_tolerance(*judged, k.tolerance);
    if (!j.out_of_tolerance) j.outcome = "passes (" + measured(*judged) + ")";
    return j;
}

bool same_class(const BlameEntry& a, const BlameEntry& b) { return a.light == b.light && a.term == b.term; }

// Both frames bit for bit: 8-bit colour, float colour and coverage.
bool same_image(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba8 == b.rgba8 && a.coverage == b.coverage &&
           a.rgba_float.size() == b.rgba_float.size() &&
           (a.rgba_float.empty() ||
            std::memcmp(a.rgba_float.data(), b.rgba_float.data(), a.rgba_float.size() * sizeof(float)) == 0);
}

} // namespace

Result<ReduceOutcome> reduce_case(const Case& c, Side (&shared)[2], std::size_t job, const EvaluateOptions& evaluate,
                                  const std::function<void(const ReduceStep&)>& on_step, std::size_t max_steps) {
    const BlameOptions blame_options{evaluate.timeout_s};
    // Whether a case fails the same way; `judged` says how it fared. An isolated case renders every candidate (and
    // its blame) in fresh workers, as evaluate_case renders the case.
    std::string last;
    auto blame_of = [&](const Case& k, std::optional<BlameEntry>& top) -> Status {
        Side own[2] = {side_for_one_case(shared[0]), side_for_one_case(shared[1])};
        Side(&sides)[2] = isolated(k) ? own : shared;
        const std::size_t on = isolated(k) ? 0 : job;
        const Judged j = judge(k, sides, on, evaluate);
        last = j.outcome;
        if (!j.out_of_tolerance) return Ok{};
        auto blame = blame_case(k, sides, on, blame_options, evaluate);
        if (!blame) {
            last = "fails, not blamed (" + blame.error().message + ")";
            return blame.error();
        }
        if (blame->empty()) {
            last = "fails, with no blame entry";
            return Ok{};
        }
        top = blame->front();
        return Ok{};
    };

    std::optional<BlameEntry> want;
    if (Status s = blame_of(c, want); !s)
        return Error{c.id + ": error: the case cannot be blamed: " + s.error().message};
    if (!want)
        return Error{c.id + ": error: the case does not fail on " + shared[0].spec.name + " vs " + shared[1].spec.name +
                     ": it " + last + "; expected a failing case to reduce"};
    const BlameEntry top = *want;
    BlameEntry kept_top = top; // of the scene in force

    StillFails still_fails = [&](const scene::Scene& candidate) -> Result<bool> {
        std::optional<BlameEntry> got;
        if (Status s = blame_of(candidate_case(c, candidate), got); !s) return false; // fails another way
        if (!got) return false;
        last = (same_class(*got, top) ? "still fails (" : "fails another way (") + describe_blame(*got) + ")";
        if (!same_class(*got, top)) return false;
        kept_top = *got; // a candidate that still fails is kept
        return true;
    };
    ReduceOptions options;
    options.max_steps = max_steps;
    // The frame on the reference, bit for bit, before a generated object is replaced by its triangles.
    options.same_frame = [&](const scene::Scene& a, const scene::Scene& b) -> Result<bool> {
        Image frames[2];
        const scene::Scene* scenes[2] = {&a, &b};
        for (int i = 0; i < 2; ++i) {
            const Case k = candidate_case(c, *scenes[i]);
            Side own[1] = {side_for_one_case(shared[0])};
            Side& side = isolated(k) ? own[0] : shared[0];
            RenderOutcome out = render_on_worker(side, isolated(k) ? 0 : job, k.canonical, k.width, k.height, evaluate);
            if (out.kind != RenderOutcome::Kind::ok) return false;
            frames[i] = std::move(out.image);
        }
        return same_image(frames[0], frames[1]);
    };
    auto step = [&](const ReduceStep& s) {
        ReduceStep told = s;
        if (told.outcome.empty() && !last.empty()) told.outcome = last;
        last.clear();
        on_step(told);
    };
    scene::Scene start = *c.scene;
    start.tolerance = c.tolerance; // the case's, so that `run` judges the reduced scene as this reduction did
    auto reduced = reduce_scene_steps(start, still_fails, step, options);
    if (!reduced) return reduced.error();
    ReduceOutcome out;
    out.scene = std::move(reduced->scene);
    out.top = top;
    out.reduced_top = kept_top;
    out.steps = reduced->steps;
    out.kept = reduced->kept;
    out.fixed_point = reduced->fixed_point;
    return out;
}

} // namespace ffc
