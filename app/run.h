// `ffconform run`: load scenes, pick this shard's cases, render each on the reference and the test
// backend in worker processes (or take frames from the cache), compare, judge, report.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/case.h"
#include "ffconform/compare.h"
#include "ffconform/error.h"
#include "ffconform/evaluate.h"
#include "ffconform/install_layout.h" // suites_dir()
#include "ffconform/report.h"

#include <optional>
#include <string>
#include <vector>

namespace ffc {

// Exit codes of `ffconform run` (docs/architecture.md, "Exit codes").
enum ExitCode : int { kExitPass = 0, kExitFail = 1, kExitBadInput = 2, kExitBackend = 3 };

struct Shard {
    int index = 0; // 0-based
    int count = 1;
};
// Parses "I/N" (0 <= I < N). `what` names the input in the error ("--shard", "TEST_SHARD_INDEX").
Result<Shard> parse_shard(const std::string& text, const std::string& what);
// Whether a case belongs to a shard: by a hash of its id, so a case stays in its shard whatever else
// the suite holds, and the shards partition any set of cases exactly once.
// The shard CI asks for: Bazel's TEST_SHARD_INDEX/TEST_TOTAL_SHARDS, else GoogleTest's
// GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS; none when unset.
Result<std::optional<Shard>> shard_from_environment();
bool in_shard(const std::string& case_id, const Shard& shard);

struct RunOptions {
    std::vector<std::string> inputs;   // scene files, folders of them, or built-in suite names; empty: "default"
    std::string ref = "mesa:llvmpipe";
    std::string test = "shim";          // shim:llvmpipe
    std::optional<std::string> out;     // report folder; default: TEST_UNDECLARED_OUTPUTS_DIR or ./ffconform-out
    std::optional<std::string> junit_file, json_file; // --junit FILE, --json FILE: the reports also written there
    int jobs = 0;                       // 0: one per CPU core
    std::vector<std::string> filters;   // globs on case ids, any may match
    std::optional<Shard> shard;         // overrides the CI environment's
    bool keep_images = false;
    bool html_embed = false; // report.html carries its images and pixels sidecars (docs/report.md, "report.html")
    bool knife_edge = true;             // render each lit case's knife-edge mask and report those pixels apart
    double knife_edge_epsilon = 1.0 / 65536.0;
    bool ignore_knife_edge = false;     // judge the tolerance without the knife-edge pixels
    bool no_cache = false;
    std::string cache_dir;              // "" : $XDG_CACHE_HOME/ffconform
    std::optional<int> max_lsb;         // override every case's tolerance
    std::optional<double> max_percent;
    double timeout_s = 120.0;           // per case and backend
    bool quiet = false;                 // only the summary
    std::string executable;             // this program, for worker processes
    bool check_determinism = false;     // every reference frame rendered twice (docs/determinism.md)
    std::string baseline;               // known-failures file to judge against; "" none (docs/baseline.md)
    std::string write_baseline;         // file to record this run's failures in; "" none
    std::string update_baseline;        // both at once, on purpose, of one file; "" none
    // Blame (ffconform/blame.h): the failing cases' errors by light and term, worst first, at most blame_limit.
    bool blame = true;                  // false: --no-blame
    int blame_limit = 20;
};

// The cases the inputs name, filtered and sharded, in input order; every backend pattern of their
// "expect" is checked (check_backend_pattern). Errors are bad input (exit 2).
struct CaseSelection {
    std::vector<Case> cases;
    std::size_t before_filter = 0;
};
Result<CaseSelection> select_cases(const std::vector<std::string>& inputs, const std::vector<std::string>& filters,
                                   const std::optional<Shard>& shard);

// Runs and returns the exit code; prints progress and the summary.
int run_command(const RunOptions& options);

} // namespace ffc

// ---- shared with `ffconform fuzz` (app/fuzz.cpp): run's pieces, not copies of them -------------------------------
#include <memory>

namespace ffc {

// The sides of a run as `run` opens them: both backends parsed, identities from the cache or a first worker,
// `jobs` workers each (started when first used). Prints the error and returns the exit code on failure.
std::optional<int> open_run_sides(Side (&sides)[2], const RunOptions& options, const RenderCache& cache,
                                  std::size_t jobs);

// A folder ffconform writes as `run` writes its report folder: created if missing, refused if it holds a file
// ffconform did not write (its manifest lists those), its earlier files removed when it is opened.
class ReportFolder {
  public:
    ReportFolder();
    ~ReportFolder();
    // `flag` names the option in errors ("--out", "--write-scenes").
    Status open(const std::string& path, const std::string& flag);
    // Writes `text` to the relative path `rel` (folders made), listed in the manifest first.
    Status write(const std::string& rel, const std::string& text);
    std::string root() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// ---- shared with `ffconform exec` (app/exec.cpp): a run's report folder and reports, for cases judged elsewhere ----

// The report folder and reports of a run: `exec` judges its frames itself and reports them as run reports cases.
class RunOutput {
  public:
    RunOutput();
    ~RunOutput();
    // Checks the extra report paths (--junit, --json, XML_OUTPUT_FILE, GTEST_OUTPUT) and opens the report folder
    // (--out, TEST_UNDECLARED_OUTPUTS_DIR, ./ffconform-out) as run does; errors are bad input (nothing written).
    Status open(const RunOptions& options);
    std::string root() const;
    // Writes `text` to the relative path `rel` of the folder (listed in its manifest first).
    Status write(const std::string& rel, const std::string& text);
    // The case's ref, test, diff and heatmap PNGs and pixels sidecar (r.images); false on a failure (printed).
    bool write_case_images(const Image (&frames)[2], CaseResult& r);
    // What the report says before any case: the tool, both backends, the Mesa version check, the time, the folder.
    RunReport start_report(const RunOptions& options, const Side (&sides)[2], const std::string& started,
                           std::size_t case_count) const;
    // report.json, junit.xml, report.md, report.html and the extra reports, then the summary lines; the exit code.
    int finish(RunReport& report, const RunOptions& options);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ffc
