// A case: one scene with every sweep axis fixed to a value. The unit that backends render and the
// comparator judges.
#pragma once

#include "ffconform/error.h"

#include <string>
#include <string_view>
#include <vector>

namespace ffc {

// What the comparator tolerates before a case fails. Set per scene (key "tolerance") or suite,
// overridable on the command line.
struct Tolerance {
    int max_lsb = 0;            // largest allowed |ref - test| of any 8-bit channel, in LSB (0..255)
    double max_percent = 0.0;   // largest allowed share of differing pixels, in percent (0..100)
};

struct Case {
    std::string id;        // stable, readable: "<scene name>" or "<scene name>/axis=value,axis=value"
    std::string source;    // the scene file it came from (or "<text>" origin)
    std::string canonical; // the resolved scene as canonical JSON (sorted keys, no sweep): what is sent
                           // to workers and hashed for the reference cache
    Tolerance tolerance;
    int width = 0;         // image size in pixels
    int height = 0;
};

// Reads a scene file and expands its sweeps into cases, in declaration order.
Result<std::vector<Case>> load_scene_file(const std::string& path);
// The same for scene text; `origin` names it in error messages.
Result<std::vector<Case>> load_scene_text(std::string_view text, const std::string& origin);

} // namespace ffc
