// Baselines (known-failures files, docs/baseline.md): parsing with one-line errors, which entry speaks for a
// case, each outcome, the text --write-baseline records; and the Mesa version check's parsing.
#include "ffconform/baseline.h"
#include "ffconform/mesa_version.h"

#include <catch2/catch.hpp>

using namespace ffc;

namespace {
Baseline parsed(const std::string& text) {
    auto b = parse_baseline(text, "known.txt");
    REQUIRE(b);
    return *b;
}
std::string error_of(const std::string& text) {
    auto b = parse_baseline(text, "known.txt");
    REQUIRE_FALSE(b);
    return b.error().message;
}
CaseResult result(const std::string& id, CaseStatus status, const std::string& message = "") {
    CaseResult r;
    r.id = id;
    r.status = status;
    r.message = message;
    return r;
}
} // namespace

TEST_CASE("a baseline holds one entry a line, with comments, blank lines and reasons", "[baseline]") {
    Baseline b = parsed("# known failures\n\nspot/* fail # the cone edge\n  two_side\tcrash\n#x\n"
                        "slow skip #  too slow  \n");
    REQUIRE(b.entries.size() == 3);
    CHECK(b.entries[0].pattern == "spot/*");
    CHECK(b.entries[0].status == "fail");
    CHECK(b.entries[0].reason == "the cone edge");
    CHECK(b.entries[0].line == 3);
    CHECK(b.entries[1].pattern == "two_side");
    CHECK(b.entries[1].status == "crash");
    CHECK(b.entries[1].reason.empty());
    // '#' starts a comment only at the line's start or after a blank.
    REQUIRE_FALSE(parse_baseline("x flaky#y\n", "k"));
    CHECK(b.entries[2].reason == "too slow");
    CHECK(b.entries[2].line == 6);
    CHECK(parsed("").entries.empty());
}

TEST_CASE("a bad baseline line is a one-line error naming the file, the line, the value and what is allowed",
          "[baseline]") {
    std::string e = error_of("ok fail\nspot/a failed # typo\n");
    CHECK(e.rfind("known.txt:2: error: \"failed\" is not a status; expected fail, crash, timeout, error, xpass, "
                  "unstable, flaky or skip", 0) == 0);
    CHECK(e.find('\n') == std::string::npos);
    CHECK(error_of("spot/a pass\n").find("a passing case is not listed") != std::string::npos);
    CHECK(error_of("\n\nspot/a\n").rfind("known.txt:3: error: \"spot/a\" has no status", 0) == 0);
    CHECK(error_of("spot/a fail crash\n").rfind("known.txt:1: error: \"crash\" after the status \"fail\"", 0) == 0);
    CHECK(error_of("a fail\na crash\n").rfind("known.txt:2: error: \"a\" is listed twice", 0) == 0);
    CHECK(load_baseline("/nonexistent/known.txt").error().message.rfind("--baseline /nonexistent/known.txt: error:", 0) ==
          0);
}

TEST_CASE("the exact id's entry speaks for a case before any glob, then the first matching glob", "[baseline]") {
    Baseline b = parsed("spot/* flaky\nspot/cutoff=45 fail\n*/cutoff=* crash\nlit[_]quad skip\n");
    REQUIRE(baseline_entry(b, "spot/cutoff=45"));
    CHECK(baseline_entry(b, "spot/cutoff=45")->status == "fail");
    CHECK(baseline_entry(b, "spot/cutoff=90")->status == "flaky");
    CHECK(baseline_entry(b, "other/cutoff=90")->status == "crash");
    CHECK(baseline_entry(b, "lit_quad")->status == "skip");
    CHECK(baseline_entry(b, "unlisted") == nullptr);
}

TEST_CASE("a case's baseline outcome: pass, new, known, fixed, flaky, skipped", "[baseline]") {
    Baseline b = parsed("a fail # why\nb crash\nc flaky\nd skip\ne unstable\n");
    CHECK(match_baseline(b, "z", CaseStatus::pass).outcome == "pass");
    CHECK(match_baseline(b, "z", CaseStatus::xfail).outcome == "pass");
    auto unlisted = match_baseline(b, "z", CaseStatus::fail);
    CHECK(unlisted.outcome == "new");
    CHECK(unlisted.expected.empty());
    auto known = match_baseline(b, "a", CaseStatus::fail);
    CHECK(known.outcome == "known");
    CHECK(known.expected == "fail");
    CHECK(known.reason == "why");
    CHECK(known.pattern == "a");
    // Listed with another failing status than it had: new.
    CHECK(match_baseline(b, "a", CaseStatus::crash).outcome == "new");
    CHECK(match_baseline(b, "b", CaseStatus::timeout).outcome == "new");
    CHECK(match_baseline(b, "e", CaseStatus::unstable).outcome == "known");
    CHECK(match_baseline(b, "a", CaseStatus::pass).outcome == "fixed");
    CHECK(match_baseline(b, "a", CaseStatus::xfail).outcome == "fixed");
    CHECK(match_baseline(b, "c", CaseStatus::crash).outcome == "flaky");
    CHECK(match_baseline(b, "c", CaseStatus::pass).outcome == "flaky");
    CHECK(match_baseline(b, "d", CaseStatus::pass).outcome == "skipped");
}

TEST_CASE("a written baseline lists every failing case by its exact id, reads back and matches them as known",
          "[baseline]") {
    std::vector<CaseResult> cases{result("ok", CaseStatus::pass), result("xf", CaseStatus::xfail, "known deviation"),
                                  result("spot/cutoff=[45]", CaseStatus::fail, "max 255 LSB at (3,4): ref 1 2 3 4"),
                                  result("boom", CaseStatus::crash, "worker killed by signal 6 (SIGABRT)\nmore")};
    CaseResult plain = result("plain", CaseStatus::fail);
    plain.compared = true;
    plain.metrics.max_abs_lsb = 7;
    plain.metrics.pixels_differing = 12;
    plain.metrics.coverage_mismatch = 3;
    cases.push_back(plain);
    const std::string text = baseline_text(cases, nullptr);
    Baseline b = parsed(text);
    REQUIRE(b.entries.size() == 3);
    CHECK(b.entries[2].reason == "max 7 LSB, 12 px differ, 3 coverage mismatches");
    CHECK(b.entries[0].pattern == "spot/cutoff=\\[45\\]");
    CHECK(b.entries[0].status == "fail");
    CHECK(b.entries[0].reason == "max 255 LSB at (3,4): ref 1 2 3 4");
    CHECK(b.entries[1].reason == "worker killed by signal 6 (SIGABRT)");
    for (const auto& c : cases) {
        CAPTURE(c.id);
        CHECK(match_baseline(b, c.id, c.status).outcome == (is_failing(c.status) ? "known" : "pass"));
    }
    // The escaped id matches only itself.
    CHECK(baseline_entry(b, "spot/cutoff=4") == nullptr);
}

TEST_CASE("rewriting a baseline keeps its flaky and skip entries and the entries no case of the run matched",
          "[baseline]") {
    Baseline old = parsed("f* flaky # races\ns skip\nother/* fail # not in this shard\ngone fail\n");
    std::vector<CaseResult> cases{result("f1", CaseStatus::crash), result("gone", CaseStatus::pass),
                                  result("new_one", CaseStatus::fail, "max 3 LSB")};
    Baseline b = parsed(baseline_text(cases, &old));
    std::vector<std::string> lines;
    for (const auto& e : b.entries) lines.push_back(e.pattern + " " + e.status);
    CHECK(lines == std::vector<std::string>{"f* flaky", "s skip", "other/* fail", "new_one fail"});
    CHECK(b.entries[0].reason == "races");
}

TEST_CASE("the message's first words are the reason", "[baseline]") {
    CHECK(baseline_reason("") == "");
    CHECK(baseline_reason("max 12 LSB at (1,2)") == "max 12 LSB at (1,2)");
    const std::string longer = baseline_reason(std::string(30, 'a') + " " + std::string(30, 'b') + " c");
    CHECK(longer == std::string(30, 'a'));
    CHECK(baseline_reason(std::string(100, 'x')).size() == 80);
}

TEST_CASE("the Mesa version is read from GL_VERSION", "[mesa-version]") {
    CHECK(mesa_version_in("4.5 (Compatibility Profile) Mesa 22.3.6") == "22.3.6");
    CHECK(mesa_version_in("4.5 (Compatibility Profile) Mesa 23.1.0-devel (git-1234)") == "23.1.0-devel");
    CHECK(mesa_version_in("2.1 Mesa 7.0") == "7.0");
    CHECK(mesa_version_in("1.5 fake") == "");
    CHECK(mesa_version_in("Mesa Project") == "");
}

TEST_CASE("the Mesa version check is set for Mesa sides only and prefers a mismatch", "[mesa-version]") {
    BackendSpec mesa{"mesa:llvmpipe", BackendKind::mesa, "llvmpipe", "libOSMesa.so.8"};
    BackendSpec other{"osmesa:/x.so", BackendKind::osmesa, "", "/x.so"};
    BackendSpec shim{"shim:llvmpipe", BackendKind::shim, "llvmpipe", ""};
    BackendIdentity same, newer, none;
    same.version = "4.5 (Compatibility Profile) Mesa 22.3.6";
    newer.version = "4.5 (Compatibility Profile) Mesa 24.0.1";
    none.version = "1.5 fake";
    auto ok = check_mesa_version(mesa, same, shim, same);
    REQUIRE(ok);
    CHECK(ok->matches);
    CHECK(ok->loaded == "22.3.6");
    CHECK(ok->modelled == "22.3.6");
    auto off = check_mesa_version(mesa, same, other, newer);
    REQUIRE(off);
    CHECK_FALSE(off->matches);
    CHECK(off->loaded == "24.0.1");
    CHECK_FALSE(check_mesa_version(other, none, shim, same)); // a shim side is not Mesa, whatever it says
    CHECK(mesa_version_warning(*off, "--test osmesa:/x.so").find("Mesa 24.0.1") != std::string::npos);
}
