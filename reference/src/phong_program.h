// The GLSL (1.20, compatibility profile) program that renders shade_model "phong" on Mesa: the GL 1.x
// lighting equation (OpenGL 2.1 §2.14.1) evaluated per fragment on the interpolated eye-space normal
// (normalised per fragment) and position, reading lights and materials from GL's own state
// (gl_LightSource[], gl_FrontMaterial, gl_BackMaterial, gl_LightModel). Generated per PerPixelLighting,
// so only the enabled lights and the terms they need are in the program, as ffvertex_prog.c does for
// per-vertex lighting.
#pragma once

#include "ffconform/replay.h"

#include <string>

namespace ffc {

std::string phong_vertex_shader(const PerPixelLighting& lighting);
std::string phong_fragment_shader(const PerPixelLighting& lighting);

} // namespace ffc
