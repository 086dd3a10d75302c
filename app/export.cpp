// `ffconform export` (export.h): select one case, record its call stream, write it or its C program.
#include "export.h"

#include "run.h"

#include "ffconform/calls.h"
#include "ffconform/case_stream.h"
#include "ffconform/report.h"
#include "ffconform/version.h"

#include <cstdio>
#include <filesystem>

namespace ffc {

namespace {

int fail(const std::string& message) {
    std::fprintf(stderr, "ffconform: %s\n", message.c_str());
    return kExitBadInput;
}

// A few of the ids, for an error that asks for one.
std::string some_ids(const std::vector<Case>& cases) {
    std::string list;
    const std::size_t shown = std::min<std::size_t>(cases.size(), 4);
    for (std::size_t k = 0; k < shown; ++k) list += (k ? ", " : "") + cases[k].id;
    if (cases.size() > shown) list += ", ... (`ffconform list` prints all " + std::to_string(cases.size()) + ")";
    return list;
}

// The PPM the C program writes without an argument: the case id as a file name ("spot/cutoff=45" ->
// "spot_cutoff_45.ppm").
std::string ppm_name(const std::string& id) {
    std::string name;
    for (char c : id) {
        const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                          c == '.' || c == '_';
        name += keep ? c : '_';
    }
    return (name.empty() ? "frame" : name) + ".ppm";
}

} // namespace

int export_command(const ExportOptions& options) {
    // One line in the house form, "INPUT: error: what was wrong, the bad value quoted, and what would be right".
    if (options.format != "c" && options.format != "calls")
        return fail(options.format.empty()
                        ? "export: error: no --format; expected --format c (a C program) or --format calls (the call stream)"
                        : "--format: error: \"" + options.format + "\" is not a format export writes; expected c (a C "
                                                                "program) or calls (the call stream)");
    auto selection = select_cases(options.inputs, {}, std::nullopt);
    if (!selection) return fail(selection.error().message);
    const auto& cases = selection->cases;
    const std::string inputs = options.inputs.size() == 1 ? options.inputs[0] : "the inputs";
    const Case* chosen = nullptr;
    for (const auto& c : cases)
        if (options.id.empty() ? cases.size() == 1 : c.id == options.id) chosen = &c;
    if (!chosen && options.id.empty())
        return fail(inputs + ": error: holds " + std::to_string(cases.size()) +
                    " cases and export writes one; expected --case ID naming one: " + some_ids(cases));
    if (!chosen)
        return fail("--case: error: \"" + options.id + "\" is no case of " + inputs + "; expected one of " +
                    some_ids(cases));
    if (!options.output.empty()) {
        std::error_code ec;
        if (std::filesystem::equivalent(options.output, chosen->source, ec))
            return fail("-o: error: \"" + options.output + "\" is the input file itself; expected another file");
    }

    calls::Header header;
    header.case_id = chosen->id;
    header.scene = chosen->source;
    header.tool_version = std::string("ffconform ") + FFCONFORM_VERSION;
    // A trace is its stream already (its header kept: it says where the frame came from).
    auto stream = is_trace(*chosen) ? calls::parse_stream(chosen->canonical, chosen->source)
                                    : record_case_stream(*chosen->scene, header);
    if (!stream) return fail(chosen->id + ": " + stream.error().message);
    const std::string text = options.format == "calls" ? calls::write_stream(*stream)
                                                       : calls::write_c_program(*stream, ppm_name(chosen->id));
    if (options.output.empty()) {
        std::fwrite(text.data(), 1, text.size(), stdout);
        return std::fflush(stdout) == 0 ? kExitPass : kExitBadInput;
    }
    if (auto written = write_file_atomically(options.output, text); !written) return fail(written.error().message);
    return kExitPass;
}

} // namespace ffc
