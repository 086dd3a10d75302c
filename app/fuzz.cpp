// `ffconform fuzz` (fuzz.h): flags in, the generator and the loop from scenes/ and evaluate/, files out.
#include "fuzz.h"

#include "run.h"

#include "ffconform/blame.h"
#include "ffconform/fuzz.h"
#include "ffconform/reduce.h"
#include "ffconform/fuzz_run.h"
#include "ffconform/json_writer.h"
#include "ffconform/version.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

namespace ffc {

namespace {

void print_error(const std::string& message) { std::fprintf(stderr, "ffconform: %s\n", message.c_str()); }

std::string describe_finding(const FuzzFinding& f, const std::string& cls, const FuzzOptions& o) {
    const CaseResult& r = f.result;
    std::string text = "ffconform fuzz --seed " + std::to_string(o.seed) + ", case " + r.id + ", --ref " + o.ref + " --test " + o.test + ": " + to_string(r.status);
    if (r.compared)
        text += ", " + std::to_string(r.metrics.pixels_differing) + " of " + std::to_string(r.metrics.pixels) +
                " px differ, max " + std::to_string(r.metrics.max_abs_lsb) + " LSB, " +
                std::to_string(r.metrics.coverage_mismatch) + " coverage mismatches";
    if (!r.message.empty()) text += " (" + r.message + ")";
    return text + ". Class: " + cls + ".";
}

JsonDocument finding_json(const FuzzFinding& f, const std::string& cls, const std::string& file) {
    const CaseResult& r = f.result;
    JsonDocument j = {{"id", r.id}, {"status", to_string(r.status)}, {"class", cls},
                      {"file", file}, {"message", r.message}};
    j["pixels"] = r.compared ? JsonDocument(r.metrics.pixels) : JsonDocument(nullptr);
    j["pixels_differing"] = r.compared ? JsonDocument(r.metrics.pixels_differing) : JsonDocument(nullptr);
    j["coverage_mismatch"] = r.compared ? JsonDocument(r.metrics.coverage_mismatch) : JsonDocument(nullptr);
    j["max_abs_lsb"] = r.compared ? JsonDocument(r.metrics.max_abs_lsb) : JsonDocument(nullptr);
    j["known_deviation"] = f.known_deviation.empty() ? JsonDocument(nullptr) : JsonDocument(f.known_deviation);
    JsonDocument blame = nullptr;
    if (r.blame) {
        blame = JsonDocument::array();
        for (const BlameEntry& b : *r.blame)
            blame.push_back({{"light", b.light ? JsonDocument(*b.light) : JsonDocument(nullptr)},
                             {"term", b.term},
                             {"share", b.share},
                             {"max_abs", b.max_abs}});
    }
    j["blame"] = blame;
    // explain's verdict (lighting, raster or both) is not in this build (branch explain): always null here.
    j["verdict"] = nullptr;
    j["reduced"] = nullptr; // set by the caller when the finding was reduced
    return j;
}

// Every generated scene as a scene file (--write-scenes), for `ffconform list --coverage DIR` and for rerunning one.
Status write_scenes(const std::vector<Case>& cases, const std::string& folder) {
    ReportFolder out;
    if (auto status = out.open(folder, "--write-scenes"); !status) return status;
    for (const Case& c : cases)
        if (auto status = out.write(c.scene->name + ".json", scene_file_text(*c.scene, "")); !status) return status;
    return Ok{};
}

} // namespace

int fuzz_command(const FuzzOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    if (o.illegal) {
        print_error("--illegal: error: needs the call-stream format and a worker request that runs a stream with "
                    "glGetError after each call (docs/calls.md, branch export), which this build does not have; "
                    "expected fuzz without --illegal");
        return kExitBadInput;
    }
    if (o.count == 0) return print_error("--count: error: \"0\" cases; expected a count of 1 or more"), kExitBadInput;
    std::vector<Case> cases;
    for (std::uint64_t i = o.first; i < o.first + o.count; ++i) {
        auto c = fuzz_case(o.seed, i);
        if (!c) return print_error(c.error().message), kExitBackend;
        cases.push_back(std::move(*c));
    }
    if (!o.write_scenes.empty())
        if (auto status = write_scenes(cases, o.write_scenes); !status)
            return print_error(status.error().message), kExitBadInput;
    if (!o.render) {
        std::printf("ffconform: fuzz --seed %llu: %zu scenes generated%s\n", (unsigned long long)o.seed, cases.size(),
                    o.write_scenes.empty() ? "" : (", written to " + o.write_scenes).c_str());
        return kExitPass;
    }

    ReportFolder out;
    if (auto status = out.open(o.out, "--out"); !status) return print_error(status.error().message), kExitBadInput;
    RunOptions run;
    run.ref = o.ref;
    run.test = o.test;
    run.executable = o.executable;
    run.timeout_s = o.timeout_s;
    RenderCache cache(o.cache_dir, !o.no_cache);
    const std::size_t cores = o.jobs > 0 ? std::size_t(o.jobs) : std::max(1u, std::thread::hardware_concurrency());
    const std::size_t jobs = std::max<std::size_t>(1, std::min(cores, cases.size()));
    Side sides[2];
    if (auto failed = open_run_sides(sides, run, cache, jobs)) return *failed;

    const EvaluateOptions evaluate{true, 1.0 / 65536.0, false, o.timeout_s, o.executable};
    std::size_t done = 0;
    std::vector<CaseResult> results =
        evaluate_cases(cases, sides, jobs, cache, evaluate, [&](std::size_t, const CaseResult& r) {
            ++done;
            if (r.status != CaseStatus::pass) std::printf("[%zu/%zu] %s\n", done, cases.size(), describe_case(r).c_str());
            else if (!o.quiet && done % 100 == 0) std::printf("[%zu/%zu] ...\n", done, cases.size());
            std::fflush(stdout);
        });
    // Findings: each reduced (known Mesa deviations and unstable cases apart), saved as a scene file with its class;
    // classes counted.
    std::vector<FuzzFinding> findings = fuzz_findings(cases, results);
    std::map<std::size_t, ReduceResult> reduced; // by finding
    std::map<std::size_t, bool> same_blame;       // reduced by reduce_case: the same top blame entry kept
    for (std::size_t k = 0; k < findings.size(); ++k) {
        FuzzFinding& f = findings[k];
        if (!f.known_deviation.empty() || f.result.status == CaseStatus::unstable) continue;
        // A mismatch is blamed (ffconform/blame.h), then reduced keeping its top entry (reduce_case); a case that was
        // not compared, or could not be blamed, is reduced keeping its status (reduce_finding).
        if (f.result.status == CaseStatus::fail) {
            auto blame = blame_case(cases[f.index], sides, 0, BlameOptions{o.timeout_s}, evaluate);
            if (blame) f.result.blame = std::move(*blame);
            else print_error(f.result.id + ": blame: " + blame.error().message);
        }
        if (o.reduce_steps == 0) continue;
        if (f.result.blame && !f.result.blame->empty()) {
            auto r = reduce_case(cases[f.index], sides, 0, evaluate, [](const ReduceStep&) {}, o.reduce_steps);
            if (r) {
                std::printf("ffconform: %s reduced in %zu steps (%zu kept%s), keeping %s\n", f.result.id.c_str(),
                            r->steps, r->kept, r->fixed_point ? "" : ", stopped at --reduce-steps",
                            describe_blame(r->top).c_str());
                reduced.emplace(k, ReduceResult{std::move(r->scene), r->steps, r->kept, r->fixed_point});
                same_blame[k] = true;
                continue;
            }
            print_error(f.result.id + ": reduce: " + r.error().message + "; reducing by status instead");
        }
        auto r = reduce_finding(cases[f.index], f.result, sides, 0, evaluate, o.reduce_steps);
        if (!r) {
            print_error(f.result.id + ": reduce: " + r.error().message);
            continue;
        }
        std::printf("ffconform: %s reduced in %zu steps (%zu kept%s)\n", f.result.id.c_str(), r->steps, r->kept,
                    r->fixed_point ? "" : ", stopped at --reduce-steps");
        reduced.emplace(k, std::move(*r));
    }
    for (auto& side : sides)
        for (auto& w : side.workers) w->stop();

    JsonDocument listed = JsonDocument::array();
    std::map<std::string, std::vector<std::string>> classes;
    std::size_t known = 0;
    bool write_failed = false;
    for (std::size_t k = 0; k < findings.size(); ++k) {
        const FuzzFinding& f = findings[k];
        const std::string cls = finding_class(f);
        const Case& c = cases[f.index];
        const std::string file = "findings/" + c.scene->name + ".json";
        const std::string original = "originals/" + c.scene->name + ".json";
        const auto r = reduced.find(k);
        std::string description = describe_finding(f, cls, o);
        Status written = Ok{};
        if (r != reduced.end()) {
            written = out.write(original, scene_file_text(*c.scene, description));
            description += " Reduced in " + std::to_string(r->second.steps) + " steps from " + original +
                           (same_blame.count(k) ? " (the same top blame entry)." : " (the same status).");
        }
        if (written) written = out.write(file, scene_file_text(r != reduced.end() ? r->second.scene : *c.scene, description));
        if (!written) {
            print_error(written.error().message);
            write_failed = true;
        }
        classes[cls].push_back(f.result.id);
        known += !f.known_deviation.empty();
        JsonDocument j = finding_json(f, cls, file);
        if (r != reduced.end())
            j["reduced"] = {{"original", original}, {"steps", r->second.steps}, {"kept", r->second.kept},
                            {"fixed_point", r->second.fixed_point}, {"same_blame", same_blame.count(k) > 0}};
        listed.push_back(std::move(j));
    }
    std::size_t passed = 0;
    for (const CaseResult& r : results) passed += r.status == CaseStatus::pass;
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    JsonDocument class_list = JsonDocument::array();
    std::vector<std::pair<std::string, std::vector<std::string>>> sorted(classes.begin(), classes.end());
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second.size() > b.second.size(); });
    for (const auto& [cls, ids] : sorted) class_list.push_back({{"class", cls}, {"count", ids.size()}, {"cases", ids}});
    JsonDocument summary = {{"schema", "ffconform-fuzz/1"},
                            {"tool_version", FFCONFORM_VERSION},
                            {"seed", o.seed},
                            {"first", o.first},
                            {"count", cases.size()},
                            {"ref", sides[0].identity.name},
                            {"test", sides[1].identity.name},
                            {"wall_ms", wall_ms},
                            {"summary",
                             {{"cases", cases.size()},
                              {"passed", passed},
                              {"findings", findings.size() - known},
                              {"known_deviations", known}}},
                            {"classes", class_list},
                            {"findings", listed}};
    if (auto status = out.write("fuzz.json", json_text(summary)); !status) {
        print_error(status.error().message);
        write_failed = true;
    }

    std::printf("ffconform: fuzz --seed %llu: %s vs %s: %zu cases, %zu passed, %zu findings, %zu known Mesa deviations "
                "(%.1f s)\n",
                (unsigned long long)o.seed, sides[0].identity.name.c_str(), sides[1].identity.name.c_str(), cases.size(),
                passed, findings.size() - known, known, wall_ms / 1000.0);
    for (const auto& [cls, ids] : sorted)
        std::printf("  %5zu  %s (first: %s)\n", ids.size(), cls.c_str(), ids.front().c_str());
    std::printf("ffconform: findings: %s/fuzz.json\n", out.root().c_str());
    const bool failing = findings.size() > known;
    std::printf("%s\n", failing ? "FAILURE" : "PASS");
    if (write_failed) return kExitBackend;
    return failing ? kExitFail : kExitPass;
}

} // namespace ffc
