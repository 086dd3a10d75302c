// `ffconform fuzz`'s loop (fuzz_run.h).
#include "ffconform/fuzz_run.h"

#include "ffconform/fuzz.h"

#include <memory>

#include <atomic>
#include <mutex>
#include <thread>

namespace ffc {

std::vector<CaseResult> evaluate_cases(const std::vector<Case>& cases, Side (&sides)[2], std::size_t jobs,
                                       const RenderCache& cache, const EvaluateOptions& options,
                                       const std::function<void(std::size_t, const CaseResult&)>& on_result) {
    std::vector<CaseResult> results(cases.size());
    std::atomic<std::size_t> next{0};
    std::mutex report_mutex;
    auto work = [&](std::size_t job) {
        for (std::size_t i; (i = next.fetch_add(1)) < cases.size();) {
            Image frames[2];
            results[i] = evaluate_case(cases[i], sides, job, cache, options, frames);
            std::lock_guard lock(report_mutex);
            if (on_result) on_result(i, results[i]);
        }
    };
    jobs = std::max<std::size_t>(1, std::min({jobs, sides[0].workers.size(), sides[1].workers.size()}));
    std::vector<std::thread> threads;
    for (std::size_t j = 1; j < jobs; ++j) threads.emplace_back(work, j);
    work(0);
    for (auto& t : threads) t.join();
    return results;
}

std::string finding_class(const FuzzFinding& f) {
    if (!f.known_deviation.empty()) return "known Mesa deviation (mesa-deviations/" + f.known_deviation + ")";
    switch (f.result.status) {
    case CaseStatus::crash:
    case CaseStatus::timeout:
    case CaseStatus::error:
    case CaseStatus::unstable: return to_string(f.result.status);
    default: break;
    }
    if (f.result.blame && !f.result.blame->empty()) {
        const BlameEntry& top = f.result.blame->front();
        return (top.light ? "GL_LIGHT" + std::to_string(*top.light) + " " : std::string()) + top.term +
               (f.verdict.empty() ? std::string() : ", " + f.verdict);
    }
    return "mismatch (not blamed: blame_case failed or was not run)";
}

Result<ReduceResult> reduce_finding(const Case& c, const CaseResult& result, Side (&sides)[2], std::size_t job,
                                    const EvaluateOptions& options, std::size_t max_steps) {
    const RenderCache no_cache("", false);
    EvaluateOptions quick = options;
    quick.knife_edge = false;
    quick.ignore_knife_edge = false;
    const StillFails still_fails = [&](const scene::Scene& candidate) -> Result<bool> {
        const Case k = make_case(std::make_shared<const scene::Scene>(candidate), c.id, c.source);
        Image frames[2];
        const CaseResult r = evaluate_case(k, sides, job, no_cache, quick, frames);
        return r.status == result.status && r.failed_side == result.failed_side;
    };
    ReduceOptions reduce;
    reduce.max_steps = max_steps;
    return reduce_scene_steps(*c.scene, still_fails, [](const ReduceStep&) {}, reduce);
}

std::vector<FuzzFinding> fuzz_findings(const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
    std::vector<FuzzFinding> findings;
    for (std::size_t i = 0; i < results.size() && i < cases.size(); ++i) {
        const CaseResult& r = results[i];
        if (r.status == CaseStatus::pass || r.status == CaseStatus::xfail) continue;
        FuzzFinding f;
        f.index = i;
        f.result = r;
        if (cases[i].scene) f.known_deviation = known_mesa_deviation(*cases[i].scene);
        findings.push_back(std::move(f));
    }
    return findings;
}

} // namespace ffc
