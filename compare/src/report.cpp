#include "ffconform/report.h"

#include "ffconform/json_writer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace ffc {

const char* to_string(CaseStatus status) {
    switch (status) {
    case CaseStatus::pass: return "pass";
    case CaseStatus::fail: return "fail";
    case CaseStatus::crash: return "crash";
    case CaseStatus::timeout: return "timeout";
    case CaseStatus::error: return "error";
    case CaseStatus::xfail: return "xfail";
    case CaseStatus::xpass: return "xpass";
    case CaseStatus::unstable: return "unstable";
    }
    return "error";
}

RunSummary summarize(const RunReport& report) {
    RunSummary s;
    for (const auto& c : report.cases) {
        ++s.cases;
        switch (c.status) {
        case CaseStatus::pass: ++s.passed; break;
        case CaseStatus::fail: ++s.failed; break;
        case CaseStatus::crash: ++s.crashed; break;
        case CaseStatus::timeout: ++s.timeouts; break;
        case CaseStatus::unstable: ++s.unstable; break;
        case CaseStatus::error: ++s.errors; break;
        case CaseStatus::xfail: ++s.xfailed; break;
        case CaseStatus::xpass: ++s.xpassed; break;
        }
        if (!c.compared) continue;
        s.pixels += c.metrics.pixels;
        s.pixels_differing += c.metrics.pixels_differing;
        s.coverage_mismatch += c.metrics.coverage_mismatch;
        s.max_abs_lsb = std::max(s.max_abs_lsb, c.metrics.max_abs_lsb);
        s.knife_edge_differing += c.knife_edge_differing;
    }
    return s;
}

namespace {

std::string format_percent(double p) {
    char text[32];
    std::snprintf(text, sizeof text, p == 0.0 || p >= 0.01 ? "%.2f%%" : "%.4f%%", p);
    return text;
}

std::string pixel_text(const std::array<int, 4>& v) {
    char text[64];
    std::snprintf(text, sizeof text, "(%d,%d,%d,%d)", v[0], v[1], v[2], v[3]);
    return text;
}

std::string metrics_text(const CaseResult& c) {
    const Comparison& m = c.metrics;
    std::ostringstream out;
    out << "max " << m.max_abs_lsb << " LSB";
    if (m.max_at.x >= 0)
        out << " at (" << m.max_at.x << "," << m.max_at.y << ") channel " << "RGBA"[m.max_at.channel & 3]
            << ": ref " << pixel_text(m.max_at.ref) << " test " << pixel_text(m.max_at.test);
    out << "; " << m.pixels_differing << " of " << m.pixels << " px differ ("
        << format_percent(m.pixels ? 100.0 * double(m.pixels_differing) / double(m.pixels) : 0.0) << ")";
    out << "; coverage mismatch " << m.coverage_mismatch << " px";
    if (c.knife_edge_measured && c.knife_edge_differing > 0) {
        const Comparison& o = c.outside_knife_edge;
        out << "; " << c.knife_edge_differing << " of them at knife edges (" << c.knife_edge_pixels
            << " px), elsewhere max " << o.max_abs_lsb << " LSB, " << o.pixels_differing + o.coverage_mismatch << " px";
    }
    out << "; tolerance " << c.tolerance.max_lsb << " LSB, " << c.tolerance.max_percent << "%";
    return out.str();
}

nlohmann::ordered_json backend_json(const ReportBackend& b) {
    return {{"name", b.name},         {"library", b.library}, {"renderer", b.renderer},
            {"version", b.version},   {"driver", b.driver},   {"cpu_caps", b.cpu_caps}};
}

// JSON has no infinity: PSNR of equal channels is written as null.
nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }

nlohmann::ordered_json channel_json(const ChannelStats& s) {
    return {{"max_abs", number(s.max_abs)}, {"max_at", {s.max_x, s.max_y}}, {"ref_at_max", number(s.ref_at_max)},
            {"test_at_max", number(s.test_at_max)}, {"differing", s.differing}, {"mean_abs", number(s.mean_abs)},
            {"rmse", number(s.rmse)}, {"psnr", number(s.psnr)}};
}

std::string xml_escape(std::string_view text) {
    std::string out;
    for (char ch : text) {
        switch (ch) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default:
            // XML 1.0 forbids most control characters even when escaped.
            if (static_cast<unsigned char>(ch) < 0x20 && ch != '\n' && ch != '\t' && ch != '\r') out += '?';
            else out += ch;
        }
    }
    return out;
}

} // namespace

std::string describe_case(const CaseResult& c) {
    std::string head = to_string(c.status);
    for (char& ch : head) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (!c.compared) return head + " " + c.id + ": " + c.failed_side + ": " + c.message;
    return head + " " + c.id + " (" + metrics_text(c) + ")" + (c.message.empty() ? "" : ": " + c.message);
}

Status write_file_atomically(const std::string& path, const std::string& text) {
    std::string temp = path + ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) {
            std::remove(temp.c_str());
            return Error{path + ": error: cannot write the file"};
        }
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        std::remove(temp.c_str());
        return Error{path + ": error: cannot rename the finished file into place"};
    }
    return Ok{};
}

Status write_report_json(const RunReport& report, const std::string& path) {
    RunSummary s = summarize(report);
    nlohmann::ordered_json doc;
    doc["schema"] = "ffconform-report/1";
    doc["tool_version"] = report.tool_version;
    doc["ref"] = backend_json(report.ref);
    doc["test"] = backend_json(report.test);
    if (!report.shard.empty()) doc["shard"] = report.shard;
    doc["wall_ms"] = report.wall_ms;
    doc["summary"] = {{"cases", s.cases},
                      {"passed", s.passed},
                      {"failed", s.failed},
                      {"crashed", s.crashed + s.timeouts}, // schema 1: timeouts counted as crashed
                      {"errors", s.errors},
                      {"xfailed", s.xfailed},
                      {"xpassed", s.xpassed},
                      {"pixels", s.pixels},
                      {"pixels_differing", s.pixels_differing},
                      {"coverage_mismatch", s.coverage_mismatch},
                      {"max_abs_lsb", s.max_abs_lsb},
                      {"knife_edge_differing", s.knife_edge_differing}};
    auto& cases = doc["cases"] = nlohmann::ordered_json::array();
    for (const auto& c : report.cases) {
        nlohmann::ordered_json j;
        j["id"] = c.id;
        j["source"] = c.source;
        j["status"] = to_string(c.status);
        if (!c.message.empty()) j["message"] = c.message;
        if (!c.failed_side.empty()) j["failed_side"] = c.failed_side;
        const Comparison& m = c.metrics;
        j["max_abs_lsb"] = c.compared ? nlohmann::ordered_json(m.max_abs_lsb) : nullptr;
        j["pixels"] = m.pixels;
        j["pixels_differing"] = m.pixels_differing;
        j["coverage_mismatch"] = m.coverage_mismatch;
        j["max_at"] = m.max_at.x < 0 ? nlohmann::ordered_json(nullptr)
                                     : nlohmann::ordered_json{{"x", m.max_at.x}, {"y", m.max_at.y},
                                                              {"channel", std::string(1, "RGBA"[m.max_at.channel & 3])},
                                                              {"ref", m.max_at.ref}, {"test", m.max_at.test}};
        j["ref_ms"] = c.ref_ms;
        j["test_ms"] = c.test_ms;
        j["ref_cached"] = c.ref_cached;
        j["test_cached"] = c.test_cached;
        j["tolerance"] = {{"max_lsb", c.tolerance.max_lsb}, {"max_percent", c.tolerance.max_percent}};
        if (c.compared) {
            auto& ch = j["channels"];
            for (int i = 0; i < 4; ++i) ch[std::string(1, "RGBA"[i])] = channel_json(m.lsb[size_t(i)]);
            if (m.has_float) {
                auto& fp = j["float"];
                fp["max_abs"] = number(m.max_abs_float);
                fp["pixels_differing"] = m.float_pixels_differing;
                fp["nonfinite_ref"] = m.nonfinite_ref;
                fp["nonfinite_test"] = m.nonfinite_test;
                for (int i = 0; i < 4; ++i) fp["channels"][std::string(1, "RGBA"[i])] = channel_json(m.fp[size_t(i)]);
            }
        }
        if (c.knife_edge_measured) {
            const Comparison& o = c.outside_knife_edge;
            j["knife_edge"] = {{"pixels", c.knife_edge_pixels},
                               {"differing", c.knife_edge_differing},
                               {"outside", {{"max_abs_lsb", o.max_abs_lsb},
                                            {"pixels_differing", o.pixels_differing},
                                            {"coverage_mismatch", o.coverage_mismatch}}}};
        } else {
            j["knife_edge"] = nullptr;
        }
        if (c.expect_applies) {
            auto& e = j["expect"];
            e["finite"] = c.finite_checked;
            if (c.deviation)
                e["differ"] = {{"key", c.deviation->key},
                               {"between", {c.deviation->between[0].text, c.deviation->between[1].text}},
                               {"why", c.deviation->why}};
            else
                e["differ"] = nullptr;
        } else {
            j["expect"] = nullptr;
        }
        if (!c.images.empty()) j["images"] = c.images;
        cases.push_back(std::move(j));
    }
    return write_json_file(path, doc);
}

Status write_junit_xml(const RunReport& report, const std::string& path) {
    RunSummary s = summarize(report);
    std::ostringstream x;
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", report.wall_ms / 1000.0);
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    // As pytest writes them: an xfail is <skipped type="xfail"> with its reason, an xpass a <failure>.
    const std::int64_t failures = s.failed + s.xpassed + s.unstable;
    x << "<testsuites name=\"ffconform\" tests=\"" << s.cases << "\" failures=\"" << failures << "\" errors=\""
      << s.crashed + s.timeouts + s.errors << "\" time=\"" << seconds << "\">\n";
    x << "  <testsuite name=\"ffconform\" tests=\"" << s.cases << "\" failures=\"" << failures << "\" errors=\""
      << s.crashed + s.timeouts + s.errors << "\" skipped=\"" << s.xfailed << "\" time=\"" << seconds << "\">\n";
    x << "    <properties>\n";
    auto property = [&](const std::string& name, const std::string& value) {
        x << "      <property name=\"" << xml_escape(name) << "\" value=\"" << xml_escape(value) << "\"/>\n";
    };
    for (const auto* side : {&report.ref, &report.test}) {
        std::string prefix = side == &report.ref ? "ref." : "test.";
        property(prefix + "name", side->name);
        property(prefix + "library", side->library);
        property(prefix + "renderer", side->renderer);
        property(prefix + "version", side->version);
        std::string caps;
        for (const auto& cap : side->cpu_caps) caps += (caps.empty() ? "" : ",") + cap;
        property(prefix + "cpu_caps", caps);
    }
    if (!report.shard.empty()) property("shard", report.shard);
    x << "    </properties>\n";
    for (const auto& c : report.cases) {
        std::string stem = std::filesystem::path(c.source).stem().string();
        std::snprintf(seconds, sizeof seconds, "%.3f", (c.ref_ms + c.test_ms) / 1000.0);
        x << "    <testcase classname=\"ffconform." << xml_escape(stem) << "\" name=\"" << xml_escape(c.id)
          << "\" time=\"" << seconds << "\">\n";
        std::string images;
        for (const auto& [kind, file] : c.images) images += "\n" + kind + ": " + file;
        if (c.status == CaseStatus::fail) {
            x << "      <failure message=\"" << xml_escape(c.message.empty() ? metrics_text(c) : c.message)
              << "\" type=\"" << (c.message.empty() ? "tolerance" : "finite") << "\">"
              << xml_escape(describe_case(c) + images) << "</failure>\n";
        } else if (c.status == CaseStatus::xpass) {
            x << "      <failure message=\"" << xml_escape(c.message) << "\" type=\"xpass\">"
              << xml_escape(describe_case(c)) << "</failure>\n";
        } else if (c.status == CaseStatus::xfail) {
            x << "      <skipped message=\"" << xml_escape(c.message) << "\" type=\"xfail\">"
              << xml_escape(describe_case(c) + images) << "</skipped>\n";
        } else if (c.status != CaseStatus::pass) {
            x << "      <error message=\"" << xml_escape(c.failed_side + ": " + c.message) << "\" type=\""
              << to_string(c.status) << "\">" << xml_escape(describe_case(c)) << "</error>\n";
        }
        if (!c.images.empty()) {
            x << "      <properties>\n";
            for (const auto& [kind, file] : c.images)
                x << "        <property name=\"image." << xml_escape(kind) << "\" value=\"" << xml_escape(file) << "\"/>\n";
            x << "      </properties>\n";
        }
        if (c.compared) x << "      <system-out>" << xml_escape(describe_case(c)) << "</system-out>\n";
        x << "    </testcase>\n";
    }
    x << "  </testsuite>\n</testsuites>\n";
    return write_file_atomically(path, x.str());
}

} // namespace ffc
