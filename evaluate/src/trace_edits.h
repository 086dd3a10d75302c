// Edits of a trace (a recorded call stream, docs/calls.md) for blame and explain: the stream's own calls
// rewritten so that a light, a term or the scene ambient is switched off wherever the program sets it, as
// blame's scene edits do on a typed scene (blame.cpp). Private to evaluate/.
#pragma once

#include "ffconform/calls.h"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace ffc::trace_edit {

constexpr int kLights = 8;

// A call's argument k as an integer (an enum, a name) or -1, as a float (a float array's first) or 0; a call made of
// its id and arguments; whether it is a glVertex.
std::int64_t int_arg(const calls::Call& c, std::size_t k);
float float_arg(const calls::Call& c, std::size_t k);
calls::Call make_call(calls::CallId id, std::vector<calls::Arg> args);
inline bool is_vertex(calls::CallId id) { return id == calls::CallId::Vertex3f || id == calls::CallId::Vertex4f; }

// What a trace does with its lights, read from every call of the stream (display lists included).
struct LightUse {
    bool lighting = false;               // glEnable(GL_LIGHTING) somewhere
    std::array<bool, kLights> enabled{}; // glEnable(GL_LIGHTi) somewhere
    // Whether the light's ambient, diffuse, specular may be other than black: GL's default (GL_LIGHT0's
    // diffuse and specular are white) or a glLightfv that sets a colour that is not black.
    std::array<std::array<bool, 3>, kLights> colour{};
    std::array<bool, kLights> spot{};       // a GL_SPOT_CUTOFF other than 180
    std::array<bool, kLights> attenuated{}; // an attenuation other than GL's (1, 0, 0)
};
LightUse light_use(const calls::Stream& stream);

// Every light's colours black but those of `keep` (none: every light), from the first call on.
void darken_lights(calls::Stream& stream, std::optional<int> keep);
// The light model's ambient black from the first call on.
void darken_scene_ambient(calls::Stream& stream);
// Of light `light`'s colours only term `term` (0 ambient, 1 diffuse, 2 specular) is kept; the others black.
void keep_term(calls::Stream& stream, int light, int term);
// Light `light` without its cone (GL_SPOT_CUTOFF 180) and, with `attenuation`, without its attenuation
// (GL's 1, 0, 0).
void strip_factors(calls::Stream& stream, int light, bool cone, bool attenuation);
// Blame's factor probe: light `light` alone with its ambient the grey `grey` and no diffuse or specular, no
// scene ambient, the material's ambient white on both faces and colour material off, so that the frame reads
// grey * attenuation * spot (plus what the all-dark render shows: emission and unlit draws).
void factor_probe(calls::Stream& stream, int light, float grey);

// "Which draw wrote this pixel": the stream drawn so that each pixel's colour names the trace line of the
// call that wrote it last -- unlit, flat (each primitive in its provoking vertex's colour), unblended,
// without fog, dither, alpha test or colour material, cleared to 0 (no line), and before each glVertex,
// glEvalMesh2 and glRasterPos4f a glColor4f of the line of that call (line_colour). Depth, stencil, culling,
// clipping, polygon mode and stipple stay, so the frame's coverage is the trace's.
calls::Stream line_index_stream(const calls::Stream& stream);
// Line n (1-based, the header is line 1) as an RGB colour exact through an RGBA8 buffer:
// n = r + 256 g + 65536 b.
std::array<float, 4> line_colour(std::size_t line);
// The line an RGBA8 pixel of the line-index stream's frame names; 0 where nothing drew.
std::size_t line_of_pixel(const std::uint8_t* rgba);

} // namespace ffc::trace_edit
