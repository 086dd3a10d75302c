// A case: one scene with every sweep axis fixed to a value. The unit that backends render and the
// comparator judges.
#pragma once

#include "ffconform/error.h"
#include "ffconform/scene.h"

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ffc {

// A backend as a scene's "expect" names it: an exact backend name ("mesa:llvmpipe", "shim") or a family
// ("shim:*": every backend of that kind). scenes/ checks only that it is a string; evaluate/
// (ffconform/evaluate.h) checks and matches it with the backend-name parser (ffconform/backend.h).
struct BackendPattern {
    std::string text;  // as written
    std::string where; // "FILE:LINE:COL: error: KEYPATH" ("...: error: expect.finite[1]"): the start of an
                       // error message about it
};

// A known deviation: scene key "expect.differ[i]", an entry whose "cases" select this case (all of them
// when it has no "cases"). When the run's (ref, test) pair is `between` in either order, the case is
// judged inverted: out of tolerance is "xfail" (expected), within tolerance is "xpass" (the deviation is
// gone: a failure, so the scene gets updated).
struct KnownDeviation {
    std::array<BackendPattern, 2> between;
    std::string why; // the reason, quoted in reports
    std::string key; // "expect.differ[0]", for messages
};

// A property of an `ffconform curves` ramp (README.md, "Curve checks") that these backends are known to
// break: scene key "expect.broken[i]", for every case of the file. While the property stays broken the
// curves command reports it "xfail" with `why`; once it holds, "xpass", a failure, so the ramp gets updated.
// `ffconform run` does not read it. scenes/ checks the entry's shape; the curves command checks the
// property's name and the backend patterns, where it knows them.
struct KnownBreak {
    std::vector<BackendPattern> backends;
    std::string property;       // "steps", as the curves table names it
    std::string property_where; // "FILE:LINE:COL: error: expect.broken[0].property", for messages
    std::string why;            // the reason, quoted in reports
    std::string key;            // "expect.broken[0]", for messages
};

// What a scene expects of its cases beyond the tolerance (scene key "expect"). A judgement, not
// rendering state: it is not part of Case::canonical, so it changes no cache key.
struct Expectation {
    // Backends whose float buffer must hold no NaN or Inf ("expect.finite").
    std::vector<BackendPattern> finite;
    // The known deviations that apply to this case, in file order; the first whose pair matches a run
    // decides.
    std::vector<KnownDeviation> differ;
    // Curve properties known to break ("expect.broken"), in file order; read by `ffconform curves` only.
    std::vector<KnownBreak> broken;
    bool empty() const { return finite.empty() && differ.empty() && broken.empty(); }
};

using Scene = scene::Scene;

// What a case renders from. A scene: each backend replays the typed scene (replay.h). A trace: a recorded call
// stream (docs/calls.md; `ffconform exec` saves one per frame) that each backend executes as written; its `scene`
// is GL's initial state at the stream's size, which no backend renders, so scene-based tools (knife edges,
// explain's lighting terms) have nothing to read from it.
enum class CaseInput { scene, trace };

struct Case {
    std::string id;        // stable, readable: "<scene name>" or "<scene name>/axis=value,axis=value"
    std::string source;    // the scene file it came from (or "<text>" origin)
    std::shared_ptr<const Scene> scene; // the resolved scene (every sweep axis fixed); never null in a
                                        // loaded case
    CaseInput input = CaseInput::scene;
    std::string canonical; // canonical_text(*scene), derived once when the case is made; for a trace, the stream's
                           // canonical text (calls::write_stream). What is sent to workers and hashed for the
                           // reference cache (nothing parses it back but a worker)
    Tolerance tolerance;
    Expectation expect;
    int width = 0;         // image size in pixels
    int height = 0;
};

// A case of one scene: id and source as given, canonical text, tolerance and size derived from it.
Case make_case(std::shared_ptr<const Scene> scene, std::string id, std::string source);

// Reads a scene file and expands its sweeps into cases, in declaration order.
Result<std::vector<Case>> load_scene_file(const std::string& path);
// The same for scene text; `origin` names it in error messages.
Result<std::vector<Case>> load_scene_text(std::string_view text, const std::string& origin);
// A file's whole text; the error is one line, "PATH: error: cannot open KIND: reason" (a folder, a missing file,
// no permission) or "cannot read".
Result<std::string> read_input_file(const std::string& path, const std::string& kind);
// A trace file (a call stream, docs/calls.md) as one case: its id the header's "case" where that is a valid case id
// (`ffconform exec` writes "PROGRAM/frame=N"), else the file's name without ".calls"; the tolerance exact. The error
// is the parser's one line (FILE:LINE:COL: error: ...).
Result<Case> load_trace_file(const std::string& path);
// The same for a stream's text; `origin` names it in error messages and is the case's source.
Result<Case> load_trace_text(std::string_view text, const std::string& origin);
inline bool is_trace(const Case& c) { return c.input == CaseInput::trace; }

} // namespace ffc
