// Baselines: a known-failures file kept apart from the scene files (docs/baseline.md). One entry a line,
// "<case id glob> <status> [# reason]": status fail, crash, timeout, error, xpass or unstable (the case is
// expected to end so), flaky (any outcome accepted, counted apart) or skip (not run). `run --baseline FILE`
// matches each case against it; `run --write-baseline FILE` records a run's state in the same format.
#pragma once

#include "ffconform/error.h"
#include "ffconform/report.h"

#include <string>
#include <vector>

namespace ffc {

struct BaselineEntry {
    std::string pattern; // a case id glob (fnmatch: * ? [..], \ escapes)
    std::string status;  // fail crash timeout error xpass unstable flaky skip
    std::string reason;  // the text after '#', trimmed; "" when none
    int line = 0;        // 1-based, in the file
};

struct Baseline {
    std::string file; // as given, for messages
    std::vector<BaselineEntry> entries;
};

// Parses a baseline's text. A bad line is a one-line error "FILE:LINE: error: ..." naming the bad value and
// what is allowed.
Result<Baseline> parse_baseline(const std::string& text, const std::string& file);
// Reads and parses the file; a file that cannot be read is an error naming it.
Result<Baseline> load_baseline(const std::string& path);

// The entry that speaks for a case id: a line whose pattern is the id itself beats any glob; among globs,
// the first line of the file that matches. Null when none matches.
const BaselineEntry* baseline_entry(const Baseline& baseline, const std::string& case_id);

// Whether a status is a failure a baseline can list (not pass or xfail).
bool is_failing(CaseStatus status);

// How a case's status compares with the baseline (report.h, BaselineMatch).
BaselineMatch match_baseline(const Baseline& baseline, const std::string& case_id, CaseStatus status);

// A case id as a pattern that matches only itself (glob characters escaped).
std::string escape_glob(const std::string& case_id);

// The reason written for a case: the first words of its message (at most ~60 characters, one line).
std::string baseline_reason(const std::string& message);

// The text of a baseline recording `cases`: every failing case by its exact id, its status and the first
// words of its message (a fail without one: "max N LSB, P px differ, C coverage mismatches"). The flaky and skip entries of `kept` (the baseline the run used, if any) are kept, and
// so is every entry of it that no case of `cases` was matched by (a filtered or sharded run does not drop them).
std::string baseline_text(const std::vector<CaseResult>& cases, const Baseline* kept);

} // namespace ffc
