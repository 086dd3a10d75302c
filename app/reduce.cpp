// `ffconform reduce`: choose the case, open both backends, reduce, write the scene file. The reduction is
// evaluate/ (ffconform/reduce.h).
#include "reduce.h"

#include "run.h" // select_cases, exit codes

#include "ffconform/as_triangles.h"
#include "ffconform/reduce.h"
#include "ffconform/report.h" // write_file_atomically

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace ffc {

namespace {

namespace fs = std::filesystem;

// "max 0 LSB, 0 of 4096 px differ, 0 coverage mismatches, tolerance 0 LSB, 0%": what `run` measured of the case.
std::string measured(const CaseResult& r) {
    char text[200];
    std::snprintf(text, sizeof text, "max %d LSB, %lld of %lld px differ, %lld coverage mismatches; tolerance %d LSB, %g%%",
                  r.metrics.max_abs_lsb, static_cast<long long>(r.metrics.pixels_differing),
                  static_cast<long long>(r.metrics.pixels), static_cast<long long>(r.metrics.coverage_mismatch),
                  r.tolerance.max_lsb, r.tolerance.max_percent);
    return text;
}

int fail(int code, const std::string& message) {
    std::fprintf(stderr, "ffconform: %s\n", message.c_str());
    return code;
}

// "1 light, 2 objects, 48 triangles, 64x64"
std::string size_text(const scene::Scene& s) {
    auto count = [](std::size_t n, const char* one, const char* many) {
        return std::to_string(n) + " " + (n == 1 ? one : many);
    };
    return count(s.lights.size(), "light", "lights") + ", " + count(s.objects.size(), "object", "objects") + ", " +
           count(triangle_count(s), "triangle", "triangles") + ", " + std::to_string(s.width) + "x" +
           std::to_string(s.height);
}

// The output may be any file but the input (nor a folder, nor in a folder that does not exist): checked before
// anything renders, so a reduction never ends in a file it cannot write.
std::optional<std::string> output_problem(const std::string& output, const std::string& input, const Case& c) {
    std::error_code ec;
    const fs::path out(output);
    const std::string at = "-o " + output + ": error: ";
    if (fs::is_directory(out, ec)) return at + "a folder; expected a file name for the reduced scene (small.json)";
    // A trace reduces to a trace, which `run` knows by its name.
    if (is_trace(c) && out.extension() != ".calls")
        return at + "the case is a trace, which reduces to a trace; expected a file name ending in .calls (small.calls)";
    if (!is_trace(c) && out.extension() == ".calls")
        return at + "the case is a scene, which reduces to a scene file; expected a file name not ending in .calls "
                    "(small.json)";
    for (const std::string& given : {input, c.source})
        if (fs::exists(out, ec) && fs::exists(given, ec) && fs::equivalent(out, given, ec))
            return at + "the input scene file \"" + given +
                   "\", which reduce never overwrites; expected another file name (small.json)";
    const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec))
        return at + "the folder \"" + parent.string() + "\" does not exist; expected a file in an existing folder";
    return std::nullopt;
}

// Both sides' backends, started (their identities are reported) with one worker each.
std::optional<int> open_sides(Side (&sides)[2], const ReduceCommandOptions& options) {
    const std::string* names[2] = {&options.ref, &options.test};
    for (int s = 0; s < 2; ++s) {
        Side& side = sides[s];
        side.label = s == 0 ? "ref" : "test";
        side.cache_frames = false;
        auto spec = parse_backend_name(*names[s]);
        if (!spec) return fail(kExitBadInput, "--" + side.label + ": " + spec.error().message);
        side.spec = *spec;
        side.workers.push_back(std::make_unique<Worker>());
        WorkerStart start = side.workers[0]->start(options.executable, side.spec.name, options.timeout_s);
        if (!start.ok) return fail(start.bad_input ? kExitBadInput : kExitBackend, "--" + side.label + ": " + start.message);
        side.identity = start.identity;
    }
    return std::nullopt;
}

Result<const Case*> choose_case(const std::vector<Case>& cases, const std::string& input, const std::string& id) {
    if (id.empty()) {
        if (cases.size() == 1) return &cases[0];
        return Error{input + ": error: holds " + std::to_string(cases.size()) +
                     " cases; expected --case ID naming one (`ffconform list " + input + "` prints them)"};
    }
    for (const Case& c : cases)
        if (c.id == id) return &c;
    return Error{input + ": error: --case \"" + id + "\": no such case; expected one of the ids `ffconform list " +
                 input + "` prints"};
}

// A trace reduces to a trace: the calls that still fail as it does (ffconform/reduce.h, reduce_trace).
int reduce_trace_command(const Case& c, Side (&sides)[2], const EvaluateOptions& evaluate, const CaseResult& first,
                         const std::string& pair, const ReduceCommandOptions& options) {
    std::size_t tried = 0;
    auto on_step = [&](const ReduceStep& step) {
        ++tried;
        if (options.quiet) return;
        std::printf("[%zu] %s%s%s — %s\n", tried, step.change.c_str(), step.outcome.empty() ? "" : ": ",
                    step.outcome.c_str(), step.kept ? "kept" : "dropped");
        std::fflush(stdout);
    };
    auto calls_of = [](const std::string& text) {
        std::size_t lines = 0;
        for (char ch : text) lines += ch == '\n';
        return lines >= 2 ? lines - 2 : 0; // less the header and the end of frame
    };
    std::printf("ffconform: reduce %s on %s (a trace of %zu calls, %dx%d): %s\n", c.id.c_str(), pair.c_str(),
                calls_of(c.canonical), c.width, c.height, measured(first).c_str());
    std::fflush(stdout);
    auto reduced = reduce_trace(c, sides, 0, evaluate, on_step, options.max_steps);
    for (auto& side : sides)
        for (auto& w : side.workers) w->stop();
    if (!reduced) return fail(kExitBackend, reduced.error().message);
    if (auto written = write_file_atomically(options.output, reduced->stream); !written)
        return fail(kExitBadInput, written.error().message);
    std::printf("ffconform: reduced %s from %zu to %zu calls in %zu steps (%zu kept%s): %s (the trace: %s) -> %s\n",
                c.id.c_str(), reduced->calls_before, reduced->calls_after, reduced->steps, reduced->kept,
                reduced->fixed_point ? "" : ", stopped at --max-steps", describe_blame(reduced->reduced_top).c_str(),
                describe_blame(reduced->top).c_str(), options.output.c_str());
    return kExitPass;
}

} // namespace

int reduce_command(const ReduceCommandOptions& options) {
    auto selection = select_cases({options.input}, {}, std::nullopt);
    if (!selection) return fail(kExitBadInput, selection.error().message);
    auto chosen = choose_case(selection->cases, options.input, options.id);
    if (!chosen) return fail(kExitBadInput, chosen.error().message);
    const Case& c = **chosen;
    if (auto problem = output_problem(options.output, options.input, c)) return fail(kExitBadInput, *problem);

    Side sides[2];
    if (auto failed = open_sides(sides, options)) return *failed;
    // The case itself first, as `run` judges it (no cache: a perturbed library's frames must not be another's).
    const EvaluateOptions evaluate{options.ignore_knife_edge, 1.0 / 65536.0, options.ignore_knife_edge,
                                   options.timeout_s, options.executable};
    Image frames[2];
    const RenderCache no_cache("", false);
    const CaseResult first = evaluate_case(c, sides, 0, no_cache, evaluate, frames);
    const std::string pair = sides[0].spec.name + " vs " + sides[1].spec.name;
    switch (first.status) {
    case CaseStatus::crash:
    case CaseStatus::timeout:
    case CaseStatus::error:
        return fail(kExitBackend, c.id + ": error: " + first.failed_side + " could not render the case: " + first.message);
    case CaseStatus::pass:
    case CaseStatus::xpass:
    case CaseStatus::unstable:
        return fail(kExitFail, c.id + ": error: does not fail on " + pair + " (" + measured(first) +
                                   "); nothing to reduce: expected a case out of tolerance");
    case CaseStatus::fail:
    case CaseStatus::xfail: break;
    }

    if (is_trace(c)) return reduce_trace_command(c, sides, evaluate, first, pair, options);

    std::size_t tried = 0;
    auto on_step = [&](const ReduceStep& step) {
        if (step.change.find(" back to its generator") == std::string::npos &&
            step.change.find("the frame differs") == std::string::npos)
            ++tried;
        if (options.quiet) return;
        std::printf("[%zu] %s%s%s — %s\n", tried, step.change.c_str(), step.outcome.empty() ? "" : ": ",
                    step.outcome.c_str(), step.kept ? "kept" : "dropped");
        std::fflush(stdout);
    };
    std::printf("ffconform: reduce %s on %s (%s): %s\n", c.id.c_str(), pair.c_str(), size_text(*c.scene).c_str(),
                measured(first).c_str());
    std::fflush(stdout);
    auto reduced = reduce_case(c, sides, 0, evaluate, on_step, options.max_steps);
    for (auto& side : sides)
        for (auto& w : side.workers) w->stop();
    if (!reduced) {
        // Only a case that cannot be blamed or a backend's failure gets here (the case was seen failing).
        return fail(kExitBackend, reduced.error().message);
    }

    scene::Scene small = reduced->scene;
    const std::string suffix = "-reduced";
    if (small.name.size() < suffix.size() || small.name.compare(small.name.size() - suffix.size(), suffix.size(), suffix))
        small.name += suffix;
    const std::string description = "Reduced by ffconform reduce from case \"" + c.id + "\" of " + c.source + " (" +
                                    pair + "): fails with " + describe_blame(reduced->reduced_top) + " (the case: " +
                                    describe_blame(reduced->top) + ").";
    if (auto written = write_file_atomically(options.output, scene_file_text(small, description)); !written)
        return fail(kExitBadInput, written.error().message);
    std::printf("ffconform: reduced %s to %s in %zu steps (%zu kept%s): %s (the case: %s) -> %s\n", c.id.c_str(),
                size_text(small).c_str(), reduced->steps, reduced->kept,
                reduced->fixed_point ? "" : ", stopped at --max-steps", describe_blame(reduced->reduced_top).c_str(),
                describe_blame(reduced->top).c_str(), options.output.c_str());
    return kExitPass;
}

} // namespace ffc
