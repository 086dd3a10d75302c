// Reduce: delta debugging over the typed scene. A failing case shrinks -- lights and objects dropped, parameters put
// back to GL's initial state, tessellation lowered, raw triangle lists cut, the image shrunk -- keeping each
// candidate only while it still fails the same way (the same top blame entry). Deterministic: the same scene and
// backends give the same steps and the same result.
#pragma once

#include "ffconform/blame.h"
#include "ffconform/case.h"
#include "ffconform/error.h"
#include "ffconform/evaluate.h"

#include <functional>
#include <string>

namespace ffc {

// One candidate tried: what it changed ("lights[1] removed", "objects[0].slices 16 -> 8", "width 64 -> 32") and
// whether it was kept.
struct ReduceStep {
    std::string change;
    bool kept = false;
};

// Whether a candidate scene still fails the same way; an Error stops the reduction.
using StillFails = std::function<Result<bool>(const scene::Scene& candidate)>;

// The reduction of `start` under `still_fails` (which `start` must satisfy): every step reported to `on_step` in
// the order tried. The result satisfies `still_fails` and no single step the reducer knows makes it smaller.
Result<scene::Scene> reduce_scene(const scene::Scene& start, const StillFails& still_fails,
                                  const std::function<void(const ReduceStep&)>& on_step);

struct ReduceOutcome {
    scene::Scene scene;     // the reduced scene (a scene file's content: scene::to_dom)
    BlameEntry top;         // the top blame entry it keeps
    std::size_t steps = 0;  // candidates tried
    std::size_t kept = 0;   // of those, kept
};

// A failing case reduced against both sides: the candidate must stay out of the case's tolerance with the same
// top blame entry (light and term) as the case. An Error when the case does not fail to begin with.
Result<ReduceOutcome> reduce_case(const Case& c, Side (&sides)[2], std::size_t job, const EvaluateOptions& evaluate,
                                  const std::function<void(const ReduceStep&)>& on_step);

} // namespace ffc
