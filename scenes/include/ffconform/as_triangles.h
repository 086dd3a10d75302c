// A generated object (plane, sphere, cylinder, cone, torus, cube) as the "triangles" object that holds exactly
// the triangles its generator makes: positions, normals and colours per vertex, its transform and colour. Replay
// issues the same calls for both (the same glColor, glNormal and glVertex values in the same order), so a backend
// draws the same frame; `reduce` uses it to cut a mesh below its generator's minimum tessellation.
#pragma once

#include "ffconform/scene.h"

#include <cstddef>

namespace ffc {

// `object` itself when it is already a "triangles" object.
scene::Object as_triangles(const scene::Object& object);

// The triangles replay draws for the scene's objects (the generators' counts, a "triangles" object's own).
std::size_t triangle_count(const scene::Scene& scene);

} // namespace ffc
