// `ffconform export SCENE [--case ID] --format c|calls [-o FILE]`: one case as its call stream (docs/calls.md) or
// as a standalone C program that issues the same calls on OSMesa (docs/reference.md, "export").
#pragma once

#include <string>
#include <vector>

namespace ffc {

struct ExportOptions {
    std::vector<std::string> inputs; // a scene file, folder or built-in suite
    std::string id;                  // --case; needed when the inputs hold several cases
    std::string format;              // "c" or "calls"
    std::string output;              // -o; "" : stdout
};

// Writes the export and returns the exit code: 0, or 2 on bad input (a bad format, no or an unknown case, an output
// that cannot be written), with one line on stderr.
int export_command(const ExportOptions& options);

} // namespace ffc
