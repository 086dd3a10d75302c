// A case as a call stream (ffconform/calls.h, docs/calls.md): the calls the Mesa reference issues for it.
#pragma once

#include "ffconform/calls.h"
#include "ffconform/error.h"
#include "ffconform/scene.h"

namespace ffc {

// Records the frame the Mesa reference renders for `scene` (its RGBA8 pass; the float pass repeats the same
// calls): replay_case on a calls::Recorder, with shade_model and specular_model "phong" through the reference's
// own GLSL programs (GlslLighting), so their compiling, linking and glUseProgram are calls of the stream too.
// `header`'s size is set from the scene; its case, scene and tool fields are kept. Errors: what replay_case says.
Result<calls::Stream> record_case_stream(const scene::Scene& scene, calls::Header header = {});

} // namespace ffc
