#include "ffconform/report_markdown.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sstream>
#include <unistd.h>

namespace ffc {

std::string markdown_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char ch : text) {
        // CommonMark lets a backslash escape any ASCII punctuation; these are the ones that start markup in running
        // text or a table cell: code spans, emphasis, links, HTML, GFM's cell separator and strikethrough, entities,
        // and GitHub's math.
        if (std::strchr("\\`*_[]<>|~&$", ch) && ch != '\0') out += '\\', out += ch;
        // A line break would end the table row (and a paragraph); other control characters are invisible.
        else if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) out += ' ';
        else out += ch;
    }
    return out;
}

namespace {

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", seconds);
    return text;
}

std::string count(std::int64_t n) { return std::to_string(n); }

// An image path relative to the report folder as a link destination: every byte outside RFC 3986's unreserved
// characters and '/' percent-encoded, so no id character can end the link or be read as markup.
std::string url_path(std::string_view path) {
    static const char* const kHex = "0123456789ABCDEF";
    std::string out;
    for (char ch : path) {
        const auto byte = static_cast<unsigned char>(ch);
        if (std::isalnum(byte) || std::strchr("-._~/", ch)) out += ch;
        else out += '%', out += kHex[byte >> 4], out += kHex[byte & 15];
    }
    return out;
}

// At most `limit` bytes of text, cut before a UTF-8 character that would not fit whole, then "…".
std::string shortened(const std::string& text, std::size_t limit) {
    if (text.size() <= limit) return text;
    std::size_t end = limit;
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
    return text.substr(0, end) + "…";
}

constexpr std::size_t kMessageBytes = 300; // a cell is one line of a table: the whole message is in report.json
constexpr const char* kNone = "—";        // a figure that does not apply (a case that was not compared)

// Worst first: a case that could not be judged (crash, timeout, error: the verdict ERROR), then by the largest
// difference, then by the share of pixels that differ; ties keep the run's order.
bool worse(const CaseResult* a, const CaseResult* b) {
    auto broken = [](const CaseResult& c) {
        return c.status == CaseStatus::crash || c.status == CaseStatus::timeout || c.status == CaseStatus::error;
    };
    if (broken(*a) != broken(*b)) return broken(*a);
    const int lsb_a = a->compared ? a->metrics.max_abs_lsb : -1, lsb_b = b->compared ? b->metrics.max_abs_lsb : -1;
    if (lsb_a != lsb_b) return lsb_a > lsb_b;
    const double pa = a->compared ? a->metrics.percent_differing() : -1.0;
    const double pb = b->compared ? b->metrics.percent_differing() : -1.0;
    return pa > pb;
}

std::string image_cell(const CaseResult& c, MarkdownImages images) {
    std::string cell;
    for (const char* kind : {"diff", "heatmap"}) {
        auto it = c.images.find(kind);
        if (it == c.images.end()) continue;
        if (!cell.empty()) cell += " ";
        cell += images == MarkdownImages::links ? "[" + std::string(kind) + "](" + url_path(it->second) + ")"
                                                : markdown_escape(it->second);
    }
    return cell.empty() ? kNone : cell;
}

std::string case_row(const CaseResult& c, MarkdownImages images) {
    const Comparison& m = c.metrics;
    const std::string message = (c.failed_side.empty() ? "" : c.failed_side + ": ") + c.message;
    std::ostringstream row;
    row << "| " << markdown_escape(c.id) << " | " << to_string(c.status) << " | "
        << (c.compared ? std::to_string(m.max_abs_lsb) : kNone) << " | "
        << (c.compared ? count(m.pixels_differing) : kNone) << " | "
        << (c.compared ? count(m.coverage_mismatch) : kNone) << " | "
        << (c.compared ? format_percent(m.percent_differing()) : kNone) << " | "
        << (c.blame && !c.blame->empty() ? markdown_escape(describe_blame(c.blame->front())) : kNone) << " | "
        << image_cell(c, images) << " | " << (message.empty() ? kNone : markdown_escape(shortened(message, kMessageBytes)))
        << " |\n";
    return row.str();
}

void backends_table(std::ostringstream& md, const RunReport& report) {
    md << "| | ref | test |\n|---|---|---|\n";
    auto row = [&](const char* what, auto field) {
        md << "| " << what << " | " << markdown_escape(field(report.ref)) << " | " << markdown_escape(field(report.test))
           << " |\n";
    };
    row("backend", [](const ReportBackend& b) { return b.name; });
    row("renderer", [](const ReportBackend& b) { return b.renderer; });
    row("version", [](const ReportBackend& b) { return b.version; });
    row("driver", [](const ReportBackend& b) { return b.driver; });
    row("library", [](const ReportBackend& b) { return b.library; });
    row("CPU features", [](const ReportBackend& b) {
        std::string caps;
        for (const auto& cap : b.cpu_caps) caps += (caps.empty() ? "" : " ") + cap;
        return caps;
    });
}

} // namespace

std::string report_markdown_text(const RunReport& report, const MarkdownOptions& options) {
    const RunSummary s = summarize(report);
    const RunVerdict verdict = run_verdict(report);
    std::ostringstream md;
    md << "## ffconform run: " << verdict.text() << "\n\n";
    md << "**" << markdown_escape(report.ref.name) << "** (ref) vs **" << markdown_escape(report.test.name)
       << "** (test)" << (report.shard.empty() ? "" : ", shard " + markdown_escape(report.shard)) << ": "
       << s.cases << " cases";
    if (report.baseline)
        md << "; baseline " << markdown_escape(report.baseline->file) << ": " << report.baseline->new_failures
           << " new failures, " << report.baseline->fixed << " fixed, " << report.baseline->known << " known, "
           << report.baseline->flaky << " flaky, " << report.baseline->skipped << " skipped";
    md << ".\n\n";

    md << "| cases | passed | failed | xfail | xpass | unstable | crashed | timeouts | errors |\n"
       << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
       << "| " << s.cases << " | " << s.passed << " | " << s.failed << " | " << s.xfailed << " | " << s.xpassed << " | "
       << s.unstable << " | " << s.crashed << " | " << s.timeouts << " | " << s.errors << " |\n\n";

    md << "- Pixels: " << s.pixels_differing << " of " << s.pixels << " differ ("
       << format_percent(s.pixels ? 100.0 * double(s.pixels_differing) / double(s.pixels) : 0.0) << "), "
       << s.coverage_mismatch << " coverage mismatches (drawn on one side only); max " << s.max_abs_lsb << " LSB\n";
    md << "- Knife edges: " << s.knife_edge_differing
       << " of the differing pixels (a lighting decision on its threshold: spot cone edge, n.L or n.H = 0)\n";
    if (report.mesa_version && !report.mesa_version->matches)
        md << "- Mesa: the shim models " << markdown_escape(report.mesa_version->modelled) << "; the loaded library is "
           << markdown_escape(report.mesa_version->loaded) << "\n";
    md << "- Run: " << seconds_text(report.wall_ms / 1000.0) << ", started "
       << markdown_escape(report.timestamp.empty() ? iso8601_now() : report.timestamp) << ", timeout "
       << report.timeout_s << " s per case and side, ffconform " << markdown_escape(report.tool_version) << "\n";
    if (!report.out_dir.empty()) md << "- Report folder: " << markdown_escape(report.out_dir) << "\n";
    md << "\n";
    backends_table(md, report);
    md << "\n";

    std::vector<const CaseResult*> failing;
    for (const auto& c : report.cases)
        if (counts_against_run(c)) failing.push_back(&c);
    std::stable_sort(failing.begin(), failing.end(), worse);
    const char* what = report.baseline ? "New failures" : "Failing cases";
    md << "### " << what << " (" << failing.size() << ")\n\n";
    if (failing.empty()) {
        md << (report.baseline ? "None: every failure is listed in the baseline.\n"
                               : "None: every case passed or differed as its scene expects (xfail).\n");
        return md.str();
    }
    md << "| case | status | max LSB | differing px | coverage px | % of px | blame | images | message |\n"
       << "|---|---|---:|---:|---:|---:|---|---|---|\n";
    const std::size_t shown = std::min(failing.size(), options.max_cases);
    for (std::size_t i = 0; i < shown; ++i) md << case_row(*failing[i], options.images);
    if (failing.size() > shown)
        md << "\n... and " << failing.size() - shown << " more — see report.json\n";
    return md.str();
}

Status append_to_file(const std::string& path, const std::string& text) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) return Error{"cannot append to " + path + ": " + std::strerror(errno)};
    const std::string_view block = text;
    std::size_t done = 0;
    while (done < block.size()) {
        const ssize_t n = ::write(fd, block.data() + done, block.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = errno;
            ::close(fd);
            return Error{"cannot append to " + path + ": " + std::strerror(err)};
        }
        done += std::size_t(n);
    }
    if (::close(fd) != 0) return Error{"cannot append to " + path + ": " + std::strerror(errno)};
    return Ok{};
}

} // namespace ffc
