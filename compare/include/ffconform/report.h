// The run report: report.json (schema "ffconform-report/2", docs/report.schema.json; every key documented in
// docs/report.md) and junit.xml (valid against tests/junit.xsd, the Jenkins xUnit plugin's JUnit rules). Both are
// written to a temporary name and renamed, so a reader never sees half a file.
#pragma once

#include "ffconform/case.h"
#include "ffconform/compare.h"
#include "ffconform/error.h"
#include "ffconform/json_writer.h"

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ffc {

// A backend as reports name it (mirrors reference's BackendIdentity without depending on it).
struct ReportBackend {
    std::string name, library, renderer, version, driver;
    std::vector<std::string> cpu_caps;
};

// xfail: out of tolerance where the scene expects it (a known deviation, Case::expect.differ); does not
// fail the run. xpass: within tolerance where the scene expects a deviation: it is gone, and that fails
// the run (as pytest's strict xfail), so the scene's "expect" gets updated. unstable: a reference frame
// rendered twice (a fresh worker, another order: run --check-determinism) came out different; the case is not
// judged and its frame is never cached.
enum class CaseStatus { pass, fail, crash, timeout, error, xfail, xpass, unstable };
const char* to_string(CaseStatus status);

// run --check-determinism: the reference frame rendered again in a fresh worker, in another order.
struct DeterminismCheck {
    bool stable = true;
    std::int64_t pixels_differing = 0; // pixels whose 8-bit value or coverage differs between the two renders
    int max_abs_lsb = 0;               // the largest 8-bit difference between them
};

// run --baseline FILE: how a case's status compares with the known-failures file's entry for it.
// outcome: "pass" (not listed, passed), "new" (not listed, or listed with another status, and not passing),
// "known" (listed and its status as listed), "fixed" (listed as failing, now passing), "flaky" (listed as a flake:
// whatever it did is not counted), "skipped" (listed as skip: not run).
struct BaselineMatch {
    std::string outcome;
    std::string expected; // the listed status; "" when not listed
    std::string reason;   // the listed reason; "" when none
    std::string pattern;  // the listed case id glob that matched; "" when not listed
};

// Blame (ffconform/blame.h): one share of a failing case's error (report.json cases[].blame[], docs/report.md).
struct BlameEntry {
    std::optional<int> light; // GL_LIGHT0 + light (0..7), or none for terms of no one light
    // "emission", "scene_ambient", "ambient", "diffuse", "specular", "attenuation", "spot", "raster" (coverage or
    // interpolation: the lit vertex colours agree), "clamped" (a colour saturated on one side hides the term)
    std::string term;
    double share = 0.0;   // of the case's error, 0..1; the entries of one case sum to 1 (within rounding)
    double max_abs = 0.0; // the largest difference of one pixel's channel that the entry stands for, float colour
                          // units: |ref - test| of the term's renders as the light's factors let it through (of the
                          // frames, for raster and clamped)
    bool operator==(const BlameEntry&) const = default;
};
// "GL_LIGHT1 spot: 91% of the error", "raster: 100% of the error": an entry (the top one) as the terminal line
// and the JUnit failure text name it. Shares round to whole percent; under 1% reads "<1%".
std::string describe_blame(const BlameEntry& entry);
// A share of pixels as the reports print it, "1.17%": two decimals, four where two would round a difference to
// zero ("0.0012%").
std::string format_percent(double percent);

struct CaseResult {
    std::string id;
    std::string source;        // scene file
    CaseStatus status = CaseStatus::pass;
    std::string message;       // why it failed / crashed / errored; "" on pass
    std::string failed_side;   // "ref" or "test" for crash/timeout/error
    bool compared = false;     // metrics below are meaningful
    Comparison metrics;
    Tolerance tolerance;
    double ref_ms = 0.0, test_ms = 0.0; // render time (0 when served from the cache)
    bool ref_cached = false, test_cached = false;
    // "ref", "test", "diff", "heatmap", and "knife" (the knife-edge mask) and "pixels" (both frames' values for
    // report.html's inspector: report_html.h, pixels_sidecar_text) where written → path relative to the report folder
    std::map<std::string, std::string> images;
    // Knife edges (knife_edge.h): pixels drawn where a lighting decision sits on its threshold.
    bool knife_edge_measured = false;      // the case is lit and its mask was rendered
    std::int64_t knife_edge_pixels = 0;    // pixels of the mask
    std::int64_t knife_edge_differing = 0; // of those, pixels that differ (any 8-bit channel, or coverage)
    Comparison outside_knife_edge;         // the comparison with the mask's pixels left out
    // The scene's "expect" as it applied to this run's pair of backends (case.h, Expectation).
    bool expect_applies = false;             // an expectation named one of the run's backends
    std::vector<std::string> finite_checked; // backends whose float buffer had to hold no NaN/Inf
    std::optional<KnownDeviation> deviation; // the known deviation between the two (xfail/xpass judging)
    std::optional<DeterminismCheck> determinism; // set when the run checked it
    std::optional<BaselineMatch> baseline;       // set when the run had a baseline
    std::optional<std::vector<BlameEntry>> blame; // set when the case failed and was blamed (run, not --no-blame)
    // The worst pixel (metrics.max_at) explained (explain.h) as `ffconform explain --json` prints it: run explains
    // each case it blames; "" when not explained.
    std::string explain_json;
};

// The whole run's baseline figures (run --baseline FILE).
struct BaselineSummary {
    std::string file;
    std::int64_t new_failures = 0, fixed = 0, known = 0, flaky = 0, skipped = 0;
};

// The Mesa version the shim's profiles model (docs/mesa-facts.md) against the one loaded (GL_VERSION).
struct MesaVersionCheck {
    std::string modelled = "22.3.6";
    std::string loaded;   // the Mesa version in the loaded library's GL_VERSION
    bool matches = true;
};

// ffconform exec (issue 18): how the user's program ran on one side.
struct ExecSideReport {
    std::string backend;                    // the side's backend name
    bool started = false;                   // the program was executed
    std::optional<int> exit_status;         // where it exited
    std::string signal;                     // "SIGSEGV" where a signal ended it, else ""
    bool timed_out = false;
    std::int64_t frames_saved = 0;          // frames the capture layer saved (the cases' frames)
    std::optional<std::int64_t> frames_seen; // frames the layer saw, saved or not (its summary.json)
    std::vector<std::string> unimplemented; // entry points the shim reported as not implemented, in order
    std::vector<std::string> untraced;      // gl* names the frames called that the call-stream format does not hold
    std::string log;                        // the program's stdout and stderr, relative to the report folder
    // Per saved frame (frame N at N - 1): its call stream as the capture layer recorded it (docs/calls.md), relative
    // to the report folder; "" where the frame called something the format does not hold.
    std::vector<std::string> traces;
    std::string problem;                    // "" or one line: what went wrong with the program on this side
};
struct ExecReport {
    std::string program;           // as given
    std::vector<std::string> args; // after the program
    int frames_limit = 0;          // --frames
    ExecSideReport ref, test;
};

struct RunReport {
    std::string tool_version;
    ReportBackend ref, test;
    std::vector<CaseResult> cases;
    std::string shard;    // "I/N" when sharded, else ""
    double wall_ms = 0.0;
    std::string timestamp; // when the run started, ISO 8601 in UTC ("2026-12-17T12:40:00Z"); "" : when written
    std::string hostname;  // the machine that ran it; "" : gethostname() when written
    std::string out_dir;   // the report folder, absolute: CaseResult::images are relative to it
    double timeout_s = 0.0; // the run's --timeout (per case and backend), seconds
    std::optional<BaselineSummary> baseline;        // set when the run had a baseline
    std::optional<MesaVersionCheck> mesa_version;   // set when a side is a Mesa backend
    std::optional<ExecReport> exec;                 // set by ffconform exec: the program and how it ran
};

struct RunSummary {
    std::int64_t cases = 0, passed = 0, failed = 0, crashed = 0, errors = 0;
    std::int64_t xfailed = 0, xpassed = 0; // expected failures, and unexpected passes (which fail the run)
    std::int64_t timeouts = 0, unstable = 0;
    std::int64_t pixels = 0, pixels_differing = 0, coverage_mismatch = 0;
    int max_abs_lsb = 0;
    std::int64_t knife_edge_differing = 0; // differing pixels (of pixels_differing + coverage_mismatch) at knife edges
};
RunSummary summarize(const RunReport& report);

// The command's verdict, its last line: "ERROR" when a case that counts crashed, timed out or errored, else
// "FAILURE" when one failed, xpassed or was unstable, else "PASS". With a baseline (RunReport::baseline) only the
// cases whose outcome is "new" count (docs/baseline.md).
struct RunVerdict {
    std::int64_t broken = 0;  // counted crash, timeout and error cases (exit 3)
    std::int64_t failing = 0; // counted fail, xpass and unstable cases (exit 1)
    const char* text() const { return broken ? "ERROR" : failing ? "FAILURE" : "PASS"; }
};
RunVerdict run_verdict(const RunReport& report);
// Whether the verdict counts the case: not a pass or an xfail, and with a baseline, a new failure.
bool counts_against_run(const CaseResult& c);

// One line per case for people: "PASS spot/cutoff=45 (max 0 LSB, 0 of 4096 px differ)", then ": message"
// when the case has one (why it failed, or the known deviation).
std::string describe_case(const CaseResult& c);

// The documents as text (what the writers below write). report_json_document is report.json's document (report.html
// embeds it, so that both show the same figures).
JsonDocument report_json_document(const RunReport& report);
std::string report_json_text(const RunReport& report);
std::string junit_xml_text(const RunReport& report);
// A JUnit classname for a scene file: "ffconform." and the file's stem with every '.' made '_', so that
// "a.b.json" is class "ffconform.a_b" (a JUnit reader splits classnames at dots into package and class).
std::string junit_classname(const std::string& source);
// "2026-12-17T12:40:00Z": the current time, ISO 8601 in UTC.
std::string iso8601_now();

Status write_report_json(const RunReport& report, const std::string& path);
Status write_junit_xml(const RunReport& report, const std::string& path);

// Text for XML or HTML: & < > " ' as entities; control characters XML 1.0 forbids (all but tab, LF, CR) as '?'.
std::string xml_escape(std::string_view text);

// Writes `text` to path via a temporary file in the same folder and rename(2).
Status write_file_atomically(const std::string& path, const std::string& text);

} // namespace ffc
