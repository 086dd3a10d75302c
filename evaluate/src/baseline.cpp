#include "ffconform/baseline.h"

#include <fnmatch.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace ffc {

namespace {

constexpr const char* kStatuses[] = {"fail", "crash", "timeout", "error", "xpass", "unstable", "flaky", "skip"};
constexpr const char* kAllowed = "fail, crash, timeout, error, xpass, unstable, flaky or skip";

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string trim(const std::string& s) {
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b])) ++b;
    while (e > b && is_space(s[e - 1])) --e;
    return s.substr(b, e - b);
}

std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

bool has_glob(const std::string& pattern) { return pattern.find_first_of("*?[\\") != std::string::npos; }

} // namespace

Result<Baseline> parse_baseline(const std::string& text, const std::string& file) {
    Baseline baseline;
    baseline.file = file;
    std::istringstream in(text);
    int number = 0;
    std::set<std::string> seen;
    for (std::string line; std::getline(in, line);) {
        ++number;
        const std::string where = file + ":" + std::to_string(number) + ": error: ";
        // A comment starts at a '#' that begins the line or follows a blank.
        std::string body = line, reason;
        for (std::size_t i = 0; i < line.size(); ++i)
            if (line[i] == '#' && (i == 0 || is_space(line[i - 1]))) {
                body = line.substr(0, i);
                reason = trim(line.substr(i + 1));
                break;
            }
        const auto w = words(body);
        if (w.empty()) continue; // blank or comment only
        if (w.size() == 1)
            return Error{where + "\"" + trim(body) + "\" has no status; expected \"<case id glob> <status> [# reason]\" "
                         "with status " + kAllowed};
        if (w.size() > 2)
            return Error{where + "\"" + w[2] + "\" after the status \"" + w[1] +
                         "\"; expected \"<case id glob> <status> [# reason]\" (a reason goes after '#')"};
        if (std::find_if(std::begin(kStatuses), std::end(kStatuses), [&](const char* s) { return w[1] == s; }) ==
            std::end(kStatuses))
            return Error{where + "\"" + w[1] + "\" is not a status; expected " + kAllowed +
                         (w[1] == "pass" || w[1] == "xfail" ? " (a passing case is not listed)" : "")};
        if (!seen.insert(w[0]).second)
            return Error{where + "\"" + w[0] + "\" is listed twice; expected one line per case id glob"};
        baseline.entries.push_back({w[0], w[1], reason, number});
    }
    return baseline;
}

Result<Baseline> load_baseline(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{"--baseline " + path + ": error: cannot read the file; expected a baseline file "
                          "(an empty one is a valid baseline)"};
    std::ostringstream text;
    text << in.rdbuf();
    return parse_baseline(text.str(), path);
}

const BaselineEntry* baseline_entry(const Baseline& baseline, const std::string& case_id) {
    for (const auto& e : baseline.entries)
        if (e.pattern == case_id) return &e;
    for (const auto& e : baseline.entries)
        if (has_glob(e.pattern) && ::fnmatch(e.pattern.c_str(), case_id.c_str(), 0) == 0) return &e;
    return nullptr;
}

bool is_failing(CaseStatus status) { return status != CaseStatus::pass && status != CaseStatus::xfail; }

BaselineMatch match_baseline(const Baseline& baseline, const std::string& case_id, CaseStatus status) {
    BaselineMatch m;
    const BaselineEntry* e = baseline_entry(baseline, case_id);
    if (e) {
        m.expected = e->status;
        m.reason = e->reason;
        m.pattern = e->pattern;
    }
    if (!e) m.outcome = is_failing(status) ? "new" : "pass";
    else if (e->status == "skip") m.outcome = "skipped";
    else if (e->status == "flaky") m.outcome = "flaky";
    else if (!is_failing(status)) m.outcome = "fixed";
    else m.outcome = e->status == to_string(status) ? "known" : "new";
    return m;
}

std::string escape_glob(const std::string& case_id) {
    std::string out;
    for (char c : case_id) {
        if (c == '*' || c == '?' || c == '[' || c == ']' || c == '\\') out += '\\';
        out += c;
    }
    return out;
}

std::string baseline_reason(const std::string& message) {
    std::string first = message.substr(0, message.find('\n'));
    std::string out;
    for (const auto& w : words(first)) {
        if (!out.empty() && out.size() + 1 + w.size() > 60) break;
        out += (out.empty() ? "" : " ") + w;
    }
    if (out.size() > 80) out = out.substr(0, 80);
    return out;
}

namespace {
// What a written entry says of the case: its message's first words, or for a plain fail (no message) its figures.
std::string case_reason(const CaseResult& c) {
    if (!c.message.empty() || !c.compared) return baseline_reason(c.message);
    return "max " + std::to_string(c.metrics.max_abs_lsb) + " LSB, " + std::to_string(c.metrics.pixels_differing) +
           " px differ, " + std::to_string(c.metrics.coverage_mismatch) + " coverage mismatches";
}
} // namespace

std::string baseline_text(const std::vector<CaseResult>& cases, const Baseline* kept) {
    std::string text = "# ffconform baseline: known failures, one per line: <case id glob> <status> [# reason]\n"
                       "# (docs/baseline.md). Written by `ffconform run --write-baseline`.\n";
    std::set<const BaselineEntry*> matched;
    if (kept)
        for (const auto& c : cases)
            if (const BaselineEntry* e = baseline_entry(*kept, c.id)) matched.insert(e);
    std::set<std::string> written;
    auto entry_line = [](const BaselineEntry& e) {
        return e.pattern + " " + e.status + (e.reason.empty() ? "" : " # " + e.reason) + "\n";
    };
    if (kept)
        for (const auto& e : kept->entries)
            if (e.status == "flaky" || e.status == "skip" || !matched.count(&e)) {
                text += entry_line(e);
                written.insert(e.pattern);
            }
    for (const auto& c : cases) {
        if (!is_failing(c.status)) continue;
        if (kept)
            if (const BaselineEntry* e = baseline_entry(*kept, c.id); e && (e->status == "flaky" || e->status == "skip"))
                continue; // the kept entry speaks for it
        const std::string pattern = escape_glob(c.id);
        if (!written.insert(pattern).second) continue;
        text += entry_line({pattern, to_string(c.status), case_reason(c), 0});
    }
    return text;
}

} // namespace ffc
