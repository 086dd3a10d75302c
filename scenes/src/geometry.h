// Geometry generators: each object type becomes a plain triangle list (three vertices per triangle),
// front faces counter-clockwise seen from outside, with the normal kind the scene asks for.
#pragma once

#include "ffconform/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace ffc::geometry {

// Per-vertex attributes in object space, three consecutive vertices per triangle. Computed in double;
// replay rounds to float at the GL call.
struct TriangleList {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;   // unit length, never NaN
    std::vector<glm::dvec4> colors;    // empty unless the object has per-vertex colours
    std::vector<glm::dvec2> texcoords; // issue 19: the object kind's texture coordinate (s, t) of every vertex
    size_t triangle_count() const { return positions.size() / 3; }
};

// The triangles of `object` (its "transform" is not applied: replay issues it as GL matrix calls).
//
// Shapes: plane in z = 0 facing +z; sphere with poles on the z axis; cylinder and cone along +z from
// z = -height/2; torus around the z axis in the xy plane; cube centred at the origin.
// Normals:
//  - Face: each triangle's geometric normal normalize((p1 - p0) x (p2 - p0)) on its three vertices.
//  - VertexAverage: n_v = sum n_i / |sum n_i| over the unit face normals n_i of the triangles that share
//    vertex v. Vertices at the same point of a surface are one shared vertex (sphere seam and poles,
//    cylinder rims shared by side and cap, cube edges and corners; for "triangles", equal positions).
//  - Analytic: the exact surface normal at the vertex (cone apex: the normal at the middle of the
//    triangle's slice; cube and plane: the face's normal; triangles: the given normals).
// Degenerate points (sphere poles, a zero-radius cone end) are single vertices with fan triangles, so
// no zero-area triangle is emitted; user triangles of zero area get the normal (0, 0, 1).
TriangleList generate(const scene::Object& object);

} // namespace ffc::geometry
