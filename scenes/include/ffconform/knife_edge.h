// Knife edges: where a lighting decision of the equation sits on its threshold, so that one ulp of
// difference between two implementations flips it (a spot cone edge: spot cosine against cos(cutoff);
// diffuse and specular switching on: n·L and n·H against 0). Pixels drawn from such places are counted
// and reported apart, so that a decision flip is named as such and does not drown real differences.
#pragma once

#include "ffconform/error.h"
#include "ffconform/scene.h"

#include <optional>
#include <string>
#include <string_view>

namespace ffc {

// Decisions within this distance of their threshold are knife edges (cosines and dot products of unit
// vectors: about 256 float ulps near 1).
inline constexpr double kDefaultKnifeEdgeEpsilon = 1.0 / 65536.0;

// Whether any pixel of the scene can be a knife edge: lighting on with a light.
inline bool has_knife_edges(const scene::Scene& scene) { return scene.lighting && !scene.lights.empty(); }

// The mask scene of a case's scene: the same frame and geometry with lighting
// off, every triangle white (1,1,1,1) when its lighting depends on a knife edge, black otherwise, on a
// black clear colour, so its red channel is the case's knife-edge mask pixel for pixel (the positions
// and transforms are the case's own, so the coverage is too). Evaluated in double per vertex in eye
// space for every enabled light: |n·L| < epsilon, |n·H| < epsilon (|r·V| with specular_model "phong",
// r = 2(n·L)n − L), and for spots |s − cos(cutoff)| < epsilon with s = −L·normalize(spot direction).
// Smooth and flat shading decide per vertex, so a triangle is marked when one of its vertices is;
// per-pixel shading (phong) decides per fragment, so a triangle is also marked when a decision changes
// sign between its vertices (a superset of the pixels concerned).
// Returns nullopt when no pixel can be a knife edge (has_knife_edges false): nothing to render.
std::optional<scene::Scene> knife_edge_case(const scene::Scene& scene, double epsilon = kDefaultKnifeEdgeEpsilon);

} // namespace ffc
