// Reduce: delta debugging over the typed scene. A failing case shrinks -- lights and objects dropped, parameters put
// back to GL's initial state, tessellation lowered, raw triangle lists cut, the image shrunk -- keeping each
// candidate only while it still fails the same way (the same top blame entry). Deterministic: the same scene and
// backends give the same steps and the same result.
#pragma once

#include "ffconform/blame.h"
#include "ffconform/case.h"
#include "ffconform/error.h"
#include "ffconform/evaluate.h"

#include <cstddef>
#include <functional>
#include <string>

namespace ffc {

// One candidate tried: what it changed ("lights[1] (GL_LIGHT3) removed", "objects[0].slices 16 -> 8",
// "size 64x64 -> 32x32") and whether it was kept. `outcome` says how the candidate fared where the predicate says
// more than yes or no (reduce_case: "still fails (GL_LIGHT0 spot: 88% of the error)", "passes (within tolerance)");
// "" from reduce_scene itself.
struct ReduceStep {
    std::string change;
    bool kept = false;
    std::string outcome;
};

// Whether a candidate scene still fails the same way; an Error stops the reduction.
using StillFails = std::function<Result<bool>(const scene::Scene& candidate)>;

// Whether two scenes draw the same frame bit for bit on a backend (reduce_case: on the reference). Asked before a
// generated object is replaced by its triangles (ffconform/as_triangles.h); an Error stops the reduction.
using SameFrame = std::function<Result<bool>(const scene::Scene& a, const scene::Scene& b)>;

struct ReduceOptions {
    std::size_t max_steps = 1000; // candidates tried (predicate calls) before the reduction stops where it is
    SameFrame same_frame;         // empty: a generated object is replaced by its triangles without a check
};

// The passes, in the order of each round; rounds repeat until one keeps nothing (a fixed point) or the step bound:
//  1. lights: ddmin over scene.lights (each kept light keeps its GL_LIGHTi: Light::index);
//  2. objects: ddmin over scene.objects;
//  3. image: width and height halved together, then each alone, while it still fails;
//  4. parameters: ddmin over the key paths the scene's DOM states (scene::to_dom; not its name, size, tolerance,
//     isolate, a light's index, an object's type or tessellation), each put back to GL's initial state
//     (scene::with_default);
//  5. tessellation: slices, stacks, rings, sides and divisions halved toward their minimum, one at a time;
//  6. triangles: ddmin over each "triangles" object's triangles (positions, normals and colours kept parallel); a
//     generated object becomes its triangles first (same_frame checked) and goes back to its generator when no
//     triangle could be cut.
// A candidate equal to the scene in force, or to one already tried, is not tried again (nor counted).
struct ReduceResult {
    scene::Scene scene;
    std::size_t steps = 0;   // candidates tried
    std::size_t kept = 0;    // of those, kept
    bool fixed_point = true; // false: stopped at options.max_steps
};

// The reduction of `start` under `still_fails` (which `start` must satisfy; it is not asked again): every step
// reported to `on_step` in the order tried. The result satisfies `still_fails` and, at a fixed point, no single step
// the reducer knows makes it smaller.
Result<ReduceResult> reduce_scene_steps(const scene::Scene& start, const StillFails& still_fails,
                                        const std::function<void(const ReduceStep&)>& on_step,
                                        const ReduceOptions& options = {});
// The same, the scene alone.
Result<scene::Scene> reduce_scene(const scene::Scene& start, const StillFails& still_fails,
                                  const std::function<void(const ReduceStep&)>& on_step);

struct ReduceOutcome {
    scene::Scene scene;       // the reduced scene (a scene file's content: scene::to_dom; scene_file_text)
    BlameEntry top;           // the case's top blame entry, whose light and term the reduction keeps
    BlameEntry reduced_top;   // the reduced scene's top entry: the same light and term, its own share
    std::size_t steps = 0;    // candidates tried
    std::size_t kept = 0;     // of those, kept
    bool fixed_point = true;  // false: stopped at the step bound
};

// A failing case reduced against both sides: the candidate must stay out of the case's tolerance (Case::tolerance,
// judged without the knife-edge pixels when evaluate.ignore_knife_edge) with the same top blame entry (light: the
// GL_LIGHTi index, and term) as the case. Candidates render on worker `job` of both sides, never through the cache
// (isolated cases in workers of their own). A candidate that a side cannot render fails another way and is dropped.
// An Error when the case does not fail to begin with (or cannot be blamed), naming what it measured. The reduced
// scene's tolerance is the case's.
Result<ReduceOutcome> reduce_case(const Case& c, Side (&sides)[2], std::size_t job, const EvaluateOptions& evaluate,
                                  const std::function<void(const ReduceStep&)>& on_step,
                                  std::size_t max_steps = ReduceOptions{}.max_steps);

// A failing trace (a recorded call stream, CaseInput::trace) reduced against both sides: delta debugging over its
// calls, in rounds of two passes until a round removes nothing -- (1) ddmin over the top level's units (a call
// outside glBegin/glEnd and display lists, a whole glBegin..glEnd, a whole glNewList..glEndList; the last glFinish
// stays), (2) ddmin over the vertices inside glBegin/glEnd, each with the attribute calls just before it. A candidate
// is kept while it stays out of the case's tolerance with the same top blame entry (light and term) as the trace,
// and GL raises no more errors on the reference than for the trace (so the state the remaining draws need stays:
// a glPopMatrix without its glPushMatrix, a glEndList without its glNewList raise one). Renders on worker `job` of
// both sides, never through the cache. An Error when the trace does not fail to begin with.
struct TraceReduceOutcome {
    std::string stream;            // the reduced trace's text (docs/calls.md), its header's case "<id>-reduced"
    BlameEntry top, reduced_top;   // as ReduceOutcome's
    std::size_t calls_before = 0, calls_after = 0;
    std::size_t steps = 0, kept = 0;
    bool fixed_point = true;
};
Result<TraceReduceOutcome> reduce_trace(const Case& c, Side (&sides)[2], std::size_t job,
                                        const EvaluateOptions& evaluate,
                                        const std::function<void(const ReduceStep&)>& on_step,
                                        std::size_t max_steps = ReduceOptions{}.max_steps);

// A scene as a scene file's text (scene::to_dom: what differs from GL's initial state), laid out for people: a key
// per line, a light or an object per line; `description` (when not "") after the name. `run`, `explain`, `export`
// and `reduce` take it.
std::string scene_file_text(const scene::Scene& scene, const std::string& description = "");

} // namespace ffc
