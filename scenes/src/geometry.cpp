#include "geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace ffc::geometry {

namespace {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;
using scene::NormalKind;
using scene::Object;
using scene::ObjectType;
using scene::VertexColors;

struct Corner {
    int vertex;       // shared-vertex id (for VertexAverage)
    dvec3 analytic;   // exact surface normal at this corner
    dvec2 uv;
};

// Collects shared vertices and triangles of corners.
struct Mesh {
    std::vector<dvec3> points;
    std::vector<Corner> corners;  // 3 per triangle

    void reserve(std::size_t point_count, std::size_t triangle_count) {
        points.reserve(point_count);
        corners.reserve(3 * triangle_count);
    }
    int add(dvec3 p) {
        points.push_back(p);
        return static_cast<int>(points.size()) - 1;
    }
    void tri(Corner a, Corner b, Corner c) {
        corners.push_back(a);
        corners.push_back(b);
        corners.push_back(c);
    }
};

dvec3 safe_normalize(dvec3 v, dvec3 fallback) {
    double len = glm::length(v);
    if (!(len > 0) || !std::isfinite(len)) return fallback;
    return v / len;
}

void plane(const Object& o, Mesh& m) {
    const int nx = o.plane_divisions[0], ny = o.plane_divisions[1];
    const double w = o.plane_size[0], h = o.plane_size[1];
    std::vector<int> id(static_cast<size_t>((nx + 1) * (ny + 1)));
    m.reserve(id.size(), 2 * static_cast<size_t>(nx) * static_cast<size_t>(ny));
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
            id[static_cast<size_t>(j * (nx + 1) + i)] = m.add({-w / 2 + w * i / nx, -h / 2 + h * j / ny, 0});
    const dvec3 n{0, 0, 1};
    auto c = [&](int i, int j) {
        return Corner{id[static_cast<size_t>(j * (nx + 1) + i)], n, {double(i) / nx, double(j) / ny}};
    };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            m.tri(c(i, j), c(i + 1, j), c(i + 1, j + 1));
            m.tri(c(i, j), c(i + 1, j + 1), c(i, j + 1));
        }
}

void sphere(const Object& o, Mesh& m) {
    const int slices = o.slices, stacks = o.stacks;
    const double r = o.radius;
    m.reserve(static_cast<size_t>(slices) * static_cast<size_t>(stacks + 1), 2 * static_cast<size_t>(slices) * static_cast<size_t>(stacks));
    // Stack j at polar angle theta = pi j / stacks from +z; slice i at azimuth phi = 2 pi i / slices.
    auto dir = [&](int i, int j) {
        double theta = M_PI * j / stacks, phi = 2 * M_PI * i / slices;
        return dvec3{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    };
    const int north = m.add({0, 0, r});
    const int south = m.add({0, 0, -r});
    std::vector<int> ring(static_cast<size_t>(slices * (stacks + 1)), -1);
    for (int j = 1; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) ring[static_cast<size_t>(j * slices + i)] = m.add(r * dir(i, j));
    auto c = [&](int i, int j) {
        dvec2 uv{double(i) / slices, 1.0 - double(j) / stacks};
        if (j == 0) return Corner{north, {0, 0, 1}, uv};
        if (j == stacks) return Corner{south, {0, 0, -1}, uv};
        return Corner{ring[static_cast<size_t>(j * slices + i % slices)], dir(i, j), uv};
    };
    // A pole corner takes the u of the middle of its triangle's slice.
    auto pc = [&](int i, int j, int slice) {
        Corner k = c(i, j);
        if (j == 0 || j == stacks) k.uv.x = (slice + 0.5) / slices;
        return k;
    };
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            // (i, j) -> south (i, j+1) -> south-east (i+1, j+1) is counter-clockwise seen from outside;
            // the half of the quad that would have two corners on a pole is not emitted.
            if (j != stacks - 1) m.tri(pc(i, j, i), pc(i, j + 1, i), pc(i + 1, j + 1, i));
            if (j != 0) m.tri(pc(i, j, i), pc(i + 1, j + 1, i), pc(i + 1, j, i));
        }
}

void cylinder(const Object& o, Mesh& m) {
    const int slices = o.slices, stacks = o.stacks;
    const double r0 = o.radius, r1 = o.top_radius, h = o.height;
    auto radius = [&](int j) { return j == stacks ? r1 : r0 + (r1 - r0) * j / stacks; };
    auto z_of = [&](int j) { return j == stacks ? h / 2 : -h / 2 + h * j / stacks; };
    auto phi = [&](double i) { return 2 * M_PI * i / slices; };
    // Side normal of the surface r(z) = r0 + (r1 - r0)(z + h/2)/h: proportional to (h cos, h sin, r0 - r1).
    auto side_normal = [&](double i) {
        return glm::normalize(dvec3{h * std::cos(phi(i)), h * std::sin(phi(i)), r0 - r1});
    };
    std::vector<int> id(static_cast<size_t>(slices * (stacks + 1)));
    for (int j = 0; j <= stacks; ++j) {
        double rj = radius(j);
        if (rj == 0) {
            int apex = m.add({0, 0, z_of(j)});
            for (int i = 0; i < slices; ++i) id[static_cast<size_t>(j * slices + i)] = apex;
        } else {
            for (int i = 0; i < slices; ++i)
                id[static_cast<size_t>(j * slices + i)] =
                    m.add({rj * std::cos(phi(i)), rj * std::sin(phi(i)), z_of(j)});
        }
    }
    auto c = [&](int i, int j, double normal_at) {
        return Corner{id[static_cast<size_t>(j * slices + i % slices)], side_normal(normal_at),
                      {double(i) / slices, double(j) / stacks}};
    };
    // At a zero-radius ring (apex) the normal is taken at the middle of the triangle's slice.
    auto at = [&](int i, int j, int slice) { return radius(j) == 0 ? slice + 0.5 : double(i); };
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            // (i, j) -> east (i+1, j) -> (i+1, j+1) is counter-clockwise seen from outside.
            if (radius(j) != 0) m.tri(c(i, j, at(i, j, i)), c(i + 1, j, at(i + 1, j, i)), c(i + 1, j + 1, at(i + 1, j + 1, i)));
            if (radius(j + 1) != 0) m.tri(c(i, j, at(i, j, i)), c(i + 1, j + 1, at(i + 1, j + 1, i)), c(i, j + 1, at(i, j + 1, i)));
        }
    if (!o.caps) return;
    auto cap_uv = [&](int i) { return dvec2{0.5 + 0.5 * std::cos(phi(i)), 0.5 + 0.5 * std::sin(phi(i))}; };
    if (r0 > 0) {
        Corner centre{m.add({0, 0, -h / 2}), {0, 0, -1}, {0.5, 0.5}};
        for (int i = 0; i < slices; ++i)
            m.tri(centre, Corner{id[static_cast<size_t>((i + 1) % slices)], {0, 0, -1}, cap_uv(i + 1)},
                  Corner{id[static_cast<size_t>(i)], {0, 0, -1}, cap_uv(i)});
    }
    if (r1 > 0) {
        Corner centre{m.add({0, 0, h / 2}), {0, 0, 1}, {0.5, 0.5}};
        auto top = [&](int i) { return id[static_cast<size_t>(stacks * slices + i % slices)]; };
        for (int i = 0; i < slices; ++i)
            m.tri(centre, Corner{top(i), {0, 0, 1}, cap_uv(i)}, Corner{top(i + 1), {0, 0, 1}, cap_uv(i + 1)});
    }
}

void torus(const Object& o, Mesh& m) {
    const int rings = o.rings, sides = o.sides;
    const double big = o.major_radius, small = o.minor_radius;
    auto normal = [&](int i, int k) {
        double phi = 2 * M_PI * i / rings, psi = 2 * M_PI * k / sides;
        return dvec3{std::cos(psi) * std::cos(phi), std::cos(psi) * std::sin(phi), std::sin(psi)};
    };
    std::vector<int> id(static_cast<size_t>(rings * sides));
    m.reserve(id.size(), 2 * id.size());
    for (int i = 0; i < rings; ++i)
        for (int k = 0; k < sides; ++k) {
            double phi = 2 * M_PI * i / rings;
            id[static_cast<size_t>(i * sides + k)] =
                m.add(dvec3{big * std::cos(phi), big * std::sin(phi), 0} + small * normal(i, k));
        }
    auto c = [&](int i, int k) {
        return Corner{id[static_cast<size_t>((i % rings) * sides + k % sides)], normal(i, k),
                      {double(i) / rings, double(k) / sides}};
    };
    for (int i = 0; i < rings; ++i)
        for (int k = 0; k < sides; ++k) {
            m.tri(c(i, k), c(i + 1, k), c(i + 1, k + 1));
            m.tri(c(i, k), c(i + 1, k + 1), c(i, k + 1));
        }
}

void cube(const Object& o, Mesh& m) {
    const int d = o.cube_divisions;
    const double half = o.cube_size / 2;
    // Each face: outward normal n and in-face axes u, v with u x v = n.
    static const int kFaces[6][3][3] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
    };
    // Lattice coordinates in -d..d (step 2) identify points shared by faces (edges and corners).
    std::map<std::tuple<int, int, int>, int> shared;
    for (const auto& f : kFaces) {
        dvec3 n(f[0][0], f[0][1], f[0][2]);
        auto vertex = [&](int a, int b) {
            int q[3];
            for (int k = 0; k < 3; ++k) q[k] = f[0][k] * d + f[1][k] * (2 * a - d) + f[2][k] * (2 * b - d);
            auto key = std::make_tuple(q[0], q[1], q[2]);
            auto it = shared.find(key);
            if (it != shared.end()) return it->second;
            int v = m.add(dvec3{q[0] * half / d, q[1] * half / d, q[2] * half / d});
            shared.emplace(key, v);
            return v;
        };
        auto c = [&](int a, int b) { return Corner{vertex(a, b), n, {double(a) / d, double(b) / d}}; };
        for (int b = 0; b < d; ++b)
            for (int a = 0; a < d; ++a) {
                m.tri(c(a, b), c(a + 1, b), c(a + 1, b + 1));
                m.tri(c(a, b), c(a + 1, b + 1), c(a, b + 1));
            }
    }
}

void triangles(const Object& o, Mesh& m) {
    std::map<scene::Vec3, int> shared;
    for (size_t i = 0; i < o.positions.size(); ++i) {
        const auto& p = o.positions[i];
        auto [it, fresh] = shared.emplace(p, 0);
        if (fresh) it->second = m.add({p[0], p[1], p[2]});
        dvec3 n(0, 0, 1);
        if (!o.given_normals.empty()) {
            const auto& g = o.given_normals[i];
            n = dvec3(g[0], g[1], g[2]);  // sent as given: GL normalizes only when asked (GL_NORMALIZE)
        }
        m.corners.push_back(Corner{it->second, n, {0, 0}});
    }
}

} // namespace

TriangleList generate(const Object& o) {
    Mesh m;
    switch (o.type) {
    case ObjectType::Plane: plane(o, m); break;
    case ObjectType::Sphere: sphere(o, m); break;
    case ObjectType::Cylinder:
    case ObjectType::Cone: cylinder(o, m); break;
    case ObjectType::Torus: torus(o, m); break;
    case ObjectType::Cube: cube(o, m); break;
    case ObjectType::Triangles: triangles(o, m); break;
    case ObjectType::BezierPatch: break; // evaluated by GL at replay (glEvalMesh2): no triangles generated here
    }

    TriangleList out;
    const size_t n = m.corners.size();
    out.positions.reserve(n);
    out.normals.reserve(n);
    std::vector<dvec3> face(n / 3);
    for (size_t t = 0; t < n / 3; ++t) {
        const dvec3& a = m.points[static_cast<size_t>(m.corners[3 * t].vertex)];
        const dvec3& b = m.points[static_cast<size_t>(m.corners[3 * t + 1].vertex)];
        const dvec3& c = m.points[static_cast<size_t>(m.corners[3 * t + 2].vertex)];
        face[t] = safe_normalize(glm::cross(b - a, c - a), {0, 0, 1});
    }
    std::vector<dvec3> sum;
    if (o.normals == NormalKind::VertexAverage) {
        sum.assign(m.points.size(), dvec3(0));
        for (size_t k = 0; k < n; ++k) sum[static_cast<size_t>(m.corners[k].vertex)] += face[k / 3];
    }
    for (size_t k = 0; k < n; ++k) {
        const Corner& c = m.corners[k];
        out.positions.push_back(m.points[static_cast<size_t>(c.vertex)]);
        switch (o.normals) {
        case NormalKind::Face: out.normals.push_back(face[k / 3]); break;
        case NormalKind::VertexAverage:
            out.normals.push_back(safe_normalize(sum[static_cast<size_t>(c.vertex)], face[k / 3]));
            break;
        case NormalKind::Analytic: out.normals.push_back(c.analytic); break;
        }
    }

    for (const Corner& c : m.corners) out.texcoords.push_back(c.uv); // issue 19
    if (o.type == ObjectType::Triangles && !o.colors.empty()) {
        for (const auto& c : o.colors) out.colors.push_back({c[0], c[1], c[2], c[3]});
    } else if (o.vertex_colors == VertexColors::Uv) {
        for (const Corner& c : m.corners) out.colors.push_back({c.uv.x, c.uv.y, 1 - c.uv.x, 1});
    } else if (o.vertex_colors == VertexColors::Normal) {
        for (const dvec3& nn : out.normals) out.colors.push_back(dvec4(nn * 0.5 + 0.5, 1));
    } else if (o.vertex_colors == VertexColors::Position) {
        dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (const dvec3& p : out.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        for (const dvec3& p : out.positions) {
            dvec4 col(0, 0, 0, 1);
            // A flat extent (the plane's z) maps to 0.5 rather than dividing by zero.
            for (int k = 0; k < 3; ++k) col[k] = hi[k] > lo[k] ? (p[k] - lo[k]) / (hi[k] - lo[k]) : 0.5;
            out.colors.push_back(col);
        }
    }
    return out;
}

} // namespace ffc::geometry
