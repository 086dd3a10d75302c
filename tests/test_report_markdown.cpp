// report.md's text from a made-up run (the rendering in a Markdown viewer is tests/report_markdown_test.py's, on
// real runs): the escaping of what Markdown would misread, which cases the table lists and in what order, the cap,
// the baseline's rule, the verdict, the images as links or paths, and appending to a job summary file.
#include "ffconform/report_markdown.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;

namespace {

ffc::CaseResult failed_case(const std::string& id, int max_lsb, std::int64_t differing) {
    ffc::CaseResult c;
    c.id = id;
    c.status = ffc::CaseStatus::fail;
    c.compared = true;
    c.metrics.pixels = 100;
    c.metrics.max_abs_lsb = max_lsb;
    c.metrics.pixels_differing = differing;
    return c;
}

ffc::RunReport run_of(std::vector<ffc::CaseResult> cases) {
    ffc::RunReport r;
    r.tool_version = "test";
    r.ref.name = "mesa:llvmpipe";
    r.test.name = "shim";
    r.timestamp = "2026-12-17T12:40:00Z";
    r.cases = std::move(cases);
    return r;
}

// The table's rows: the lines that start with "| " after the failing cases' header.
std::vector<std::string> case_rows(const std::string& markdown) {
    std::vector<std::string> rows;
    std::istringstream in(markdown);
    bool in_table = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| case |", 0) == 0) in_table = true;
        else if (in_table && line.rfind("|---", 0) == 0) continue;
        else if (in_table && line.rfind("| ", 0) == 0) rows.push_back(line);
        else if (in_table) break;
    }
    return rows;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

TEST_CASE("markdown_escape backslash-escapes what Markdown reads as markup and makes line breaks spaces",
          "[report][markdown]") {
    auto [text, escaped] = GENERATE(table<std::string, std::string>({
        {"spot/cutoff=45,exponent=0", "spot/cutoff=45,exponent=0"},
        {"a|b", "a\\|b"},
        {"`code`", "\\`code\\`"},
        {"*bold* _it_", "\\*bold\\* \\_it\\_"},
        {"<script>&amp;", "\\<script\\>\\&amp;"},
        {"[link](x) ~del~ $math$ back\\slash", "\\[link\\](x) \\~del\\~ \\$math\\$ back\\\\slash"},
        {"two\nlines\r\tand\x01", "two lines  and "},
        {"GL_LIGHT1 spot: <1% of the error", "GL\\_LIGHT1 spot: \\<1% of the error"},
    }));
    CAPTURE(text);
    CHECK(ffc::markdown_escape(text) == escaped);
}

TEST_CASE("report.md lists the failing cases worst first and caps the table at 50 with a line counting the rest",
          "[report][markdown]") {
    std::vector<ffc::CaseResult> cases;
    for (int i = 0; i < 60; ++i) cases.push_back(failed_case("sweep/k=" + std::to_string(i), i % 7, i));
    ffc::CaseResult crash;
    crash.id = "misbehaving/crash";
    crash.status = ffc::CaseStatus::crash;
    crash.failed_side = "test";
    crash.message = "worker killed by signal 6 (SIGABRT)";
    cases.push_back(crash);
    ffc::CaseResult pass = failed_case("quad/pass", 0, 0), xfail = failed_case("quad/xfail", 9, 90);
    pass.status = ffc::CaseStatus::pass;
    xfail.status = ffc::CaseStatus::xfail;
    cases.push_back(pass);
    cases.push_back(xfail);
    const std::string md = ffc::report_markdown_text(run_of(cases));
    CAPTURE(md);
    CHECK(md.rfind("## ffconform run: ERROR\n", 0) == 0);
    CHECK(md.find("### Failing cases (61)\n") != std::string::npos);
    const auto rows = case_rows(md);
    REQUIRE(rows.size() == 50);
    // The crash first (the verdict ERROR), then by max LSB (6 down to 0), then by the share of pixels.
    CHECK(rows[0] == "| misbehaving/crash | crash | — | — | — | — | — | — | test: worker killed by signal 6 (SIGABRT) |");
    CHECK(rows[1] == "| sweep/k=55 | fail | 6 | 55 | 0 | 55.00% | — | — | — |");
    CHECK(rows[2] == "| sweep/k=48 | fail | 6 | 48 | 0 | 48.00% | — | — | — |");
    for (const auto& row : rows) {
        CHECK(row.find("quad/") == std::string::npos); // neither the pass nor the xfail
        CHECK(std::count(row.begin(), row.end(), '|') == 10);
    }
    CHECK(md.find("\n... and 11 more — see report.json\n") != std::string::npos);

    ffc::MarkdownOptions few;
    few.max_cases = 61;
    CHECK(case_rows(ffc::report_markdown_text(run_of(cases), few)).size() == 61);
    CHECK(ffc::report_markdown_text(run_of(cases), few).find("more — see report.json") == std::string::npos);
}

TEST_CASE("report.md's images are links relative to the report folder, or their paths as text for a job summary",
          "[report][markdown]") {
    auto c = failed_case("light/pos=0:0:1,k=1+2", 3, 4);
    c.images = {{"ref", "images/light/pos=0_0_1,k=1+2.ref.png"}, {"diff", "images/light/pos=0_0_1,k=1+2.diff.png"},
                {"heatmap", "images/light/pos=0_0_1,k=1+2.heatmap.png"}};
    c.blame = std::vector<ffc::BlameEntry>{{1, "spot", 0.914, 0.1}, {std::nullopt, "raster", 0.086, 0.01}};
    const auto links = case_rows(ffc::report_markdown_text(run_of({c})));
    REQUIRE(links.size() == 1);
    CHECK(links[0] == "| light/pos=0:0:1,k=1+2 | fail | 3 | 4 | 0 | 4.00% | GL\\_LIGHT1 spot: 91% of the error | "
                      "[diff](images/light/pos%3D0_0_1%2Ck%3D1%2B2.diff.png) "
                      "[heatmap](images/light/pos%3D0_0_1%2Ck%3D1%2B2.heatmap.png) | — |");
    ffc::MarkdownOptions summary;
    summary.images = ffc::MarkdownImages::paths;
    const auto paths = case_rows(ffc::report_markdown_text(run_of({c}), summary));
    REQUIRE(paths.size() == 1);
    CHECK(paths[0].find("| images/light/pos=0\\_0\\_1,k=1+2.diff.png images/light/pos=0\\_0\\_1,k=1+2.heatmap.png |") !=
          std::string::npos);
}

TEST_CASE("with a baseline report.md lists only the new failures and the verdict counts only them",
          "[report][markdown][baseline]") {
    auto known = failed_case("quad/known", 5, 5), fresh = failed_case("quad/new", 1, 1);
    known.baseline = ffc::BaselineMatch{"known", "fail", "tracked", "quad/known"};
    fresh.baseline = ffc::BaselineMatch{"new", "", "", ""};
    auto report = run_of({known, fresh});
    report.baseline = ffc::BaselineSummary{"known-failures.txt", 1, 0, 1, 0, 0};
    CHECK(std::string(ffc::run_verdict(report).text()) == "FAILURE");
    std::string md = ffc::report_markdown_text(report);
    CHECK(md.find("baseline known-failures.txt: 1 new failures, 0 fixed, 1 known") != std::string::npos);
    CHECK(md.find("### New failures (1)\n") != std::string::npos);
    auto rows = case_rows(md);
    REQUIRE(rows.size() == 1);
    CHECK(rows[0].rfind("| quad/new |", 0) == 0);

    report.cases.pop_back();
    report.baseline->new_failures = 0;
    CHECK(std::string(ffc::run_verdict(report).text()) == "PASS");
    md = ffc::report_markdown_text(report);
    CHECK(md.rfind("## ffconform run: PASS\n", 0) == 0);
    CHECK(md.find("None: every failure is listed in the baseline.\n") != std::string::npos);
    CHECK(case_rows(md).empty());
}

TEST_CASE("the verdict is ERROR before FAILURE before PASS as the exit status is 3 before 1 before 0",
          "[report][markdown]") {
    using Row = std::tuple<ffc::CaseStatus, const char*>;
    auto [status, verdict] = GENERATE(table<ffc::CaseStatus, const char*>({
        Row{ffc::CaseStatus::pass, "PASS"},
        Row{ffc::CaseStatus::xfail, "PASS"},
        Row{ffc::CaseStatus::fail, "FAILURE"},
        Row{ffc::CaseStatus::xpass, "FAILURE"},
        Row{ffc::CaseStatus::unstable, "FAILURE"},
        Row{ffc::CaseStatus::crash, "ERROR"},
        Row{ffc::CaseStatus::timeout, "ERROR"},
        Row{ffc::CaseStatus::error, "ERROR"},
    }));
    auto c = failed_case("a", 1, 1);
    c.status = status;
    CAPTURE(ffc::to_string(status));
    CHECK(std::string(ffc::run_verdict(run_of({failed_case("b", 0, 0), c})).text()) ==
          (std::string(verdict) == "PASS" ? "FAILURE" : verdict)); // b fails too
    auto passing = failed_case("b", 0, 0);
    passing.status = ffc::CaseStatus::pass;
    CHECK(std::string(ffc::run_verdict(run_of({passing, c})).text()) == verdict);
}

TEST_CASE("append_to_file keeps what the file holds and makes a missing file and names a missing folder in its error",
          "[report][markdown]") {
    std::string pattern = (fs::temp_directory_path() / "ffconform-markdown-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    const fs::path dir = pattern;
    const std::string file = (dir / "summary.md").string();
    std::ofstream(file) << "earlier\n";
    REQUIRE(bool(ffc::append_to_file(file, "## one\n")));
    REQUIRE(bool(ffc::append_to_file(file, "## two\n")));
    CHECK(slurp(file) == "earlier\n## one\n## two\n");
    const std::string fresh = (dir / "fresh.md").string();
    REQUIRE(bool(ffc::append_to_file(fresh, "x")));
    CHECK(slurp(fresh) == "x");
    const std::string missing = (dir / "no-folder" / "s.md").string();
    auto status = ffc::append_to_file(missing, "x");
    REQUIRE_FALSE(status);
    CHECK(status.error().message == "cannot append to " + missing + ": No such file or directory");
    fs::remove_all(dir);
}
