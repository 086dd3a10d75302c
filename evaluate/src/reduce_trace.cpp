// A failing trace reduced against both sides (ffconform/reduce.h, reduce_trace): delta debugging over the
// calls of a recorded call stream, keeping a candidate only while it fails as the trace does and GL raises no
// error the trace did not.
#include "ffconform/blame.h"
#include "ffconform/calls.h"
#include "ffconform/compare.h"
#include "ffconform/reduce.h"

#include "ddmin.h"
#include "trace_edits.h"

#include <cstring>
#include <set>
#include <string>
#include <utility>

namespace ffc {

namespace {

using calls::Call;
using calls::CallId;
using calls::Stream;

// Spans of calls that go or stay together: [first, last] in the stream.
struct Unit {
    std::size_t first = 0, last = 0;
};

// The removable units of the top level: a call outside glBegin/glEnd and display lists; a whole
// glBegin..glEnd; a whole glNewList..glEndList. The stream's last glFinish stays (the frame ends there).
std::vector<Unit> top_units(const Stream& s) {
    std::vector<Unit> units;
    std::size_t end = s.calls.size();
    if (end > 0 && s.calls[end - 1].id == CallId::Finish) --end;
    for (std::size_t i = 0; i < end; ++i) {
        Unit u{i, i};
        const CallId open = s.calls[i].id;
        if (open == CallId::Begin || open == CallId::NewList) {
            const CallId close = open == CallId::Begin ? CallId::End : CallId::EndList;
            std::size_t j = i + 1;
            while (j < end && s.calls[j].id != close)
                ++j;
            u.last = j < end ? j : end - 1;
        }
        units.push_back(u);
        i = u.last;
    }
    return units;
}

using trace_edit::is_vertex;

// The vertices inside glBegin/glEnd (display lists' included), each with the attribute calls just before it
// since the previous vertex or the glBegin: removing one keeps the primitive's other vertices as they were.
std::vector<Unit> vertex_units(const Stream& s) {
    std::vector<Unit> units;
    bool inside = false;
    std::size_t group = 0;
    for (std::size_t i = 0; i < s.calls.size(); ++i) {
        const CallId id = s.calls[i].id;
        if (id == CallId::Begin) {
            inside = true;
            group = i + 1;
        } else if (id == CallId::End) {
            inside = false;
        } else if (inside && is_vertex(id)) {
            units.push_back({group, i});
            group = i + 1;
        }
    }
    return units;
}

Stream without(const Stream& s, const std::vector<Unit>& units, const std::vector<std::size_t>& removed) {
    std::vector<bool> drop(s.calls.size(), false);
    for (std::size_t r : removed)
        for (std::size_t k = units[r].first; k <= units[r].last; ++k)
            drop[k] = true;
    Stream out;
    out.header = s.header;
    for (std::size_t k = 0; k < s.calls.size(); ++k)
        if (!drop[k]) out.calls.push_back(s.calls[k]);
    return out;
}

// "lines 12-40, 77" of the stream in force (its calls' 1-based lines: the header is line 1).
std::string lines_text(const std::vector<Unit>& units, const std::vector<std::size_t>& removed) {
    std::string out;
    std::size_t shown = 0;
    for (std::size_t r : removed) {
        if (shown++ == 4) {
            out += ", ...";
            break;
        }
        const Unit& u = units[r];
        out += (out.empty() ? "" : ", ") + std::to_string(u.first + 2) +
               (u.last > u.first ? "-" + std::to_string(u.last + 2) : "");
    }
    return out;
}

std::size_t gl_errors(const std::vector<std::uint32_t>& errors) {
    std::size_t n = 0;
    for (std::uint32_t e : errors)
        n += e != GL_NO_ERROR && e != calls::kErrorNotChecked;
    return n;
}

bool same_class(const BlameEntry& a, const BlameEntry& b) {
    return a.light == b.light && a.term == b.term;
}

std::int64_t first_int(const Call& c) { return trace_edit::int_arg(c, 0); }

// The top-level units that draw (a glBegin..glEnd, glCallList, glEvalMesh2, glBitmap) but wrote none of the
// pixels whose last writer is at one of `lines`: positions in `units`. A writer inside a display list keeps
// the list and every glCallList that reaches it, through the lists that call it.
std::vector<std::size_t> idle_draws(const Stream& s, const std::vector<Unit>& units,
                                    const std::set<std::size_t>& lines) {
    std::vector<std::size_t> unit_of(s.calls.size(), units.size());
    for (std::size_t u = 0; u < units.size(); ++u)
        for (std::size_t k = units[u].first; k <= units[u].last; ++k)
            unit_of[k] = u;
    std::set<std::size_t> needed;
    std::set<std::int64_t> lists;
    for (std::size_t line : lines) {
        if (line < 2 || line - 2 >= s.calls.size()) continue;
        const std::size_t u = unit_of[line - 2];
        if (u == units.size()) continue;
        needed.insert(u);
        if (s.calls[units[u].first].id == CallId::NewList) lists.insert(first_int(s.calls[units[u].first]));
    }
    // Lists that call a needed list are needed too.
    for (bool grew = true; grew;) {
        grew = false;
        for (std::size_t u = 0; u < units.size(); ++u) {
            const Call& open = s.calls[units[u].first];
            if (open.id != CallId::NewList || lists.count(first_int(open))) continue;
            for (std::size_t k = units[u].first; k <= units[u].last; ++k)
                if (s.calls[k].id == CallId::CallList && lists.count(first_int(s.calls[k]))) {
                    lists.insert(first_int(open));
                    needed.insert(u);
                    grew = true;
                    break;
                }
        }
    }
    std::vector<std::size_t> idle;
    for (std::size_t u = 0; u < units.size(); ++u) {
        const Call& open = s.calls[units[u].first];
        const bool draws = open.id == CallId::Begin || open.id == CallId::CallList ||
                           open.id == CallId::EvalMesh2 || open.id == CallId::Bitmap;
        if (!draws || needed.count(u)) continue;
        if (open.id == CallId::CallList && lists.count(first_int(open))) continue;
        idle.push_back(u);
    }
    return idle;
}

} // namespace

Result<TraceReduceOutcome> reduce_trace(const Case& c, Side (&sides)[2], std::size_t job,
                                        const EvaluateOptions& evaluate,
                                        const std::function<void(const ReduceStep&)>& on_step,
                                        std::size_t max_steps) {
    auto parsed = calls::parse_stream(c.canonical, c.source);
    if (!parsed) return parsed.error();
    const BlameOptions blame_options{evaluate.timeout_s};
    std::string last;
    // The pixels where the trace itself differs: a candidate must still differ at one of them, so that the
    // reduction stays on the trace's own mismatch (a candidate without the camera or the lit object may fail
    // somewhere else, in the same light and term).
    std::vector<bool> differs_at;
    // How a stream fares: GL errors on the reference, out of tolerance, the top blame entry (none: it passes
    // or fails another way; `last` says how).
    auto fares = [&](const Stream& stream, std::size_t& errors, std::optional<BlameEntry>& top) -> Status {
        const std::string text = calls::write_stream(stream);
        Image frames[2];
        for (int s = 0; s < 2; ++s) {
            CallStreamOutcome out = render_call_stream_on_worker(sides[s], job, text, evaluate, s == 0);
            if (out.frame.kind != RenderOutcome::Kind::ok) {
                last = "fails another way (" + sides[s].label + ": " + out.frame.message + ")";
                return Ok{};
            }
            if (s == 0) errors = gl_errors(out.errors);
            frames[s] = std::move(out.frame.image);
            frames[s].coverage.clear();
        }
        const Comparison m = compare_frames(frames[0], frames[1]);
        if (within_tolerance(m, c.tolerance)) {
            last = "passes (max " + std::to_string(m.max_abs_lsb) + " LSB, " +
                   std::to_string(m.pixels_differing) + " px differ)";
            return Ok{};
        }
        const std::vector<std::uint8_t>&a = frames[0].rgba8, &b = frames[1].rgba8;
        const std::size_t pixels = a.size() / 4;
        if (differs_at.empty()) {
            differs_at.assign(pixels, false);
            for (std::size_t p = 0; p < pixels; ++p)
                differs_at[p] = std::memcmp(&a[4 * p], &b[4 * p], 4) != 0;
        } else {
            bool overlap = false;
            for (std::size_t p = 0; p < pixels && p < differs_at.size() && !overlap; ++p)
                overlap = differs_at[p] && std::memcmp(&a[4 * p], &b[4 * p], 4) != 0;
            if (!overlap) {
                last = "fails elsewhere (no pixel that differs in the trace differs)";
                return Ok{};
            }
        }
        Case k = c;
        k.canonical = text;
        auto blame = blame_case(k, sides, job, blame_options, evaluate);
        if (!blame) return blame.error();
        if (!blame->empty()) top = blame->front();
        return Ok{};
    };

    std::size_t errors_at_start = 0;
    std::optional<BlameEntry> want;
    if (Status s = fares(*parsed, errors_at_start, want); !s)
        return Error{c.id + ": error: the trace cannot be blamed: " + s.error().message};
    if (!want)
        return Error{c.id + ": error: the trace does not fail on " + sides[0].spec.name + " vs " +
                     sides[1].spec.name + ": it " + last + "; expected a failing trace to reduce"};

    TraceReduceOutcome result;
    result.top = result.reduced_top = *want;
    result.calls_before = parsed->calls.size();
    Stream current = *parsed;
    std::set<std::string> tried;
    auto bounded = [&] { return result.steps >= max_steps; };
    auto attempt = [&](const Stream& candidate, const std::string& change) -> Result<bool> {
        const std::string text = calls::write_stream(candidate);
        if (tried.count(text) || bounded()) return false;
        tried.insert(text);
        ++result.steps;
        std::size_t errors = 0;
        std::optional<BlameEntry> got;
        last.clear();
        if (Status s = fares(candidate, errors, got); !s) return s.error();
        bool kept = false;
        if (got) {
            kept = same_class(*got, result.top) && errors <= errors_at_start;
            last = !same_class(*got, result.top) ? "fails another way (" + describe_blame(*got) + ")"
                   : errors > errors_at_start    ? "fails, but GL raises " + std::to_string(errors) +
                                                    " errors on the reference where the trace raises " +
                                                    std::to_string(errors_at_start)
                                              : "still fails (" + describe_blame(*got) + ")";
        }
        on_step(ReduceStep{change, kept, last});
        if (!kept) return false;
        ++result.kept;
        result.reduced_top = *got;
        current = candidate;
        return true;
    };
    // First, in one step: every draw that wrote none of the differing pixels last, on either side (the trace
    // drawn with each vertex in the colour of its line: trace_edits.h).
    {
        const Stream index = trace_edit::line_index_stream(current);
        const std::string text = calls::write_stream(index);
        std::set<std::size_t> lines;
        for (int s = 0; s < 2; ++s) {
            CallStreamOutcome out = render_call_stream_on_worker(sides[s], job, text, evaluate, false);
            if (out.frame.kind != RenderOutcome::Kind::ok) continue;
            const std::vector<std::uint8_t>& rgba = out.frame.image.rgba8;
            for (std::size_t p = 0; p < differs_at.size() && 4 * p + 3 < rgba.size(); ++p)
                if (differs_at[p]) lines.insert(trace_edit::line_of_pixel(&rgba[4 * p]));
        }
        const std::vector<Unit> units = top_units(current);
        const std::vector<std::size_t> idle = idle_draws(current, units, lines);
        if (!idle.empty()) {
            auto kept = attempt(without(current, units, idle),
                                std::to_string(idle.size()) + " draws of " + std::to_string(units.size()) +
                                    " calls that wrote none of the differing pixels removed");
            if (!kept) return kept.error();
        }
    }
    for (;;) {
        const std::size_t size_at_round = current.calls.size();
        for (int pass = 0; pass < 2 && !bounded(); ++pass) {
            const Stream base = current;
            const std::vector<Unit> units = pass == 0 ? top_units(base) : vertex_units(base);
            const char* what = pass == 0 ? "calls" : "vertices";
            Status s = ddmin(
                units.size(),
                [&](const std::vector<std::size_t>& removed,
                    const std::vector<std::size_t>&) -> Result<bool> {
                    return attempt(without(base, units, removed),
                                   std::to_string(removed.size()) + " " + what + " of " +
                                       std::to_string(units.size()) + " removed (lines " +
                                       lines_text(units, removed) + ")");
                },
                bounded);
            if (!s) return s.error();
        }
        if (bounded()) {
            result.fixed_point = false;
            break;
        }
        if (current.calls.size() == size_at_round) break;
    }
    current.header.case_id = c.id + "-reduced";
    result.calls_after = current.calls.size();
    result.stream = calls::write_stream(current);
    return result;
}

} // namespace ffc
