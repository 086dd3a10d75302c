// report.md: the run's summary and its failing cases as GitHub-flavoured Markdown, for CI job pages (GitHub
// Actions' job summary, a merge request comment) and people. Written from the same RunReport as report.json and
// junit.xml (report.h); docs/report.md says what it holds.
#pragma once

#include "ffconform/error.h"
#include "ffconform/report.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace ffc {

// How the failing cases' images appear: links relative to the report folder (report.md, which sits in it), or
// their paths as text (a job summary, which is shown where those links would not resolve).
enum class MarkdownImages { links, paths };

struct MarkdownOptions {
    MarkdownImages images = MarkdownImages::links;
    std::size_t max_cases = 50; // rows of the failing cases' table; the rest are counted in a line below it
};

// The Markdown text: a heading with the verdict, the backends, the counts and figures, then the failing cases
// (worst first: crashed, timed out or errored, then by max LSB, then by the share of pixels that differ).
std::string report_markdown_text(const RunReport& report, const MarkdownOptions& options = {});

// Text made safe in Markdown running text and in a table cell: the characters that Markdown would read as markup
// (\ ` * _ [ ] < > | ~ & $) escaped with a backslash, line breaks, tabs and other control characters as spaces.
std::string markdown_escape(std::string_view text);

// Appends `text` to the file at path (made if missing; what it holds is kept), as GitHub Actions asks of
// $GITHUB_STEP_SUMMARY: every step, and every run within a step, adds to one job summary. Not atomic: a reader
// may see part of the text, which a job summary (read when the step ends) allows. The error's message is
// "cannot append to PATH: reason".
Status append_to_file(const std::string& path, const std::string& text);

} // namespace ffc
