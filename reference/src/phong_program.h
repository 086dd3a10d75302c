// The GLSL (1.20, compatibility profile) program that renders shade_model "phong" on Mesa: the GL 1.x
// lighting equation (OpenGL 2.1 §2.14.1) evaluated per fragment on the interpolated eye-space normal
// (normalised per fragment) and position, reading lights and materials from GL's own state
// (gl_LightSource[], gl_FrontMaterial, gl_BackMaterial, gl_LightModel). Generated per PerPixelLighting
// (its specular model included: (n.h)^s, or (r.v)^s with r = 2(n.l)n - l), so only the enabled lights and
// the terms they need are in the program, as ffvertex_prog.c does for per-vertex lighting.
#pragma once

#include "ffconform/replay.h"

#include <string>

namespace ffc {

std::string phong_vertex_shader(const PerPixelLighting& lighting);
std::string phong_fragment_shader(const PerPixelLighting& lighting);

// Per-vertex lighting with lighting.specular_model (shade_model smooth or flat with specular_model "phong",
// beyond GL 1.x): a vertex shader that is Mesa 22.3's fixed-function vertex program (ffvertex_prog.c, eye-space
// lighting) operation for operation -- its normal transform, LIT, attenuation, strict spot cone, light products
// and scene colour from GL's state -- with only the specular base changed: r.v for the Phong reflection model
// (n.h for blinn, which reproduces fixed function). It writes gl_FrontColor/gl_BackColor (and the secondary
// colours with separate specular), clamped; fragments are fixed function (Gouraud or flat interpolation, colour
// sum). Two-sided lighting needs GL_VERTEX_PROGRAM_TWO_SIDE enabled. No fragment shader goes with it.
std::string specular_vertex_shader(const PerPixelLighting& lighting);

} // namespace ffc
