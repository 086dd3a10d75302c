// A trace as a case: load_trace_file / load_trace_text (case.h).
#include "ffconform/calls.h"
#include "ffconform/case.h"

#include <cctype>
#include <cstring>
#include <filesystem>

namespace ffc {

namespace {

// A case id as scenes allow them (scenes/README.md, "Sweeps"): [A-Za-z0-9_.:=,/+-], not empty.
bool usable_id(const std::string& id) {
    if (id.empty()) return false;
    for (char c : id)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_.:=,/+-", c))) return false;
    return true;
}

} // namespace

Result<Case> load_trace_text(std::string_view text, const std::string& origin) {
    auto stream = calls::parse_stream(text, origin);
    if (!stream) return stream.error();
    std::string id = stream->header.case_id;
    if (!usable_id(id)) id = std::filesystem::path(origin).stem().string();
    if (!usable_id(id)) id = "trace";
    auto scene = std::make_shared<Scene>();
    scene->name = id;
    scene->width = stream->header.width;
    scene->height = stream->header.height;
    Case c = make_case(std::move(scene), id, origin);
    c.input = CaseInput::trace;
    c.canonical = calls::write_stream(*stream);
    return c;
}

Result<Case> load_trace_file(const std::string& path) {
    auto text = read_input_file(path, "trace file");
    if (!text) return text.error();
    return load_trace_text(*text, path);
}

} // namespace ffc
