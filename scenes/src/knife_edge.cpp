// The knife-edge mask case (knife_edge.h).
#include "ffconform/knife_edge.h"

#include "geometry.h"
#include "ffconform/scene.h"

#include <glm/glm.hpp>

#include <cmath>

namespace ffc {

namespace {

using glm::dmat3;
using glm::dmat4;
using glm::dvec3;
using glm::dvec4;

dmat4 product(const std::vector<scene::MatrixOp>& ops) {
    dmat4 m(1.0);
    for (const auto& op : ops) {
        const auto a = scene::op_matrix(op);
        dmat4 o;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) o[c][r] = a[static_cast<std::size_t>(c * 4 + r)];
        m = m * o;
    }
    return m;
}

dvec3 unit(dvec3 v) {
    const double len = glm::length(v);
    return len > 0 && std::isfinite(len) ? v / len : dvec3(0);
}

struct EyeLight {
    dvec4 position;   // eye coordinates
    dvec3 direction;  // unit spot direction, eye coordinates
    bool spot = false;
    double cos_cutoff = -1;
};

// The decisions at one vertex, each as a signed distance from its threshold (n·L, n·H, s − cos cutoff); with
// specular_model "phong" r·V, r = 2(n·L)n − L, in place of n·H.
void decisions(const scene::Scene& s, const std::vector<EyeLight>& lights, dvec3 p, dvec3 n, std::vector<double>& out) {
    out.clear();
    const dvec3 v = s.local_viewer ? unit(-p) : dvec3(0, 0, 1);
    for (const EyeLight& l : lights) {
        const dvec3 to_light = l.position.w != 0 ? unit(dvec3(l.position) / l.position.w - p) : unit(dvec3(l.position));
        const double n_dot_l = glm::dot(n, to_light);
        out.push_back(n_dot_l);
        if (s.specular_model == scene::Scene::Specular::Phong)
            out.push_back(glm::dot(2.0 * n_dot_l * n - to_light, v));
        else
            out.push_back(glm::dot(n, unit(to_light + v)));
        if (l.spot) out.push_back(glm::dot(-to_light, l.direction) - l.cos_cutoff);
    }
}

} // namespace

std::optional<scene::Scene> knife_edge_case(const scene::Scene& s, double epsilon) {
    if (!has_knife_edges(s)) return std::nullopt;

    const dmat4 camera = product(s.modelview);
    std::vector<EyeLight> lights;
    for (const auto& l : s.lights) {
        const dmat4 at_call = l.space == scene::LightSpace::Camera ? camera
                              : l.space == scene::LightSpace::Ops  ? product(l.space_ops)
                                                                   : dmat4(1.0);
        EyeLight e;
        e.position = at_call * dvec4(l.position[0], l.position[1], l.position[2], l.position[3]);
        e.direction = unit(dmat3(at_call) * dvec3(l.spot_direction[0], l.spot_direction[1], l.spot_direction[2]));
        e.spot = scene::light_class(l).spot;
        e.cos_cutoff = std::cos(l.spot_cutoff * M_PI / 180.0);
        lights.push_back(e);
    }
    const bool per_pixel = s.shade_model == scene::Scene::Shade::Phong;

    // The mask scene: the case's own frame (size, projection, modelview, depth and culling) with everything about
    // lighting and colour put back to GL's initial state (unlit, a black clear colour), its objects then replaced
    // by the same triangles with per-vertex colours and their own transforms. Each reset is the field's value in a
    // default Scene, which is how the parser reads an absent key: the same scene as with_default of each key then
    // with_objects, without their trips through the scene's text (tests/test_coverage.cpp holds the two equal on
    // every case of the suites). Issues 17 and 19: the mask is drawn without fog and texture.
    const scene::Scene initial;
    scene::Scene mask = s;
    mask.lighting = initial.lighting;
    mask.lights = initial.lights;
    mask.light_model_ambient = initial.light_model_ambient;
    mask.local_viewer = initial.local_viewer;
    mask.two_side = initial.two_side;
    mask.separate_specular = initial.separate_specular;
    mask.material_front_and_back = initial.material_front_and_back;
    mask.material_front = initial.material_front;
    mask.material_back = initial.material_back;
    mask.color_material = initial.color_material;
    mask.color_material_face = initial.color_material_face;
    mask.color_material_mode = initial.color_material_mode;
    mask.normalize = initial.normalize;
    mask.rescale_normal = initial.rescale_normal;
    mask.shade_model = initial.shade_model;
    mask.specular_model = initial.specular_model;
    mask.color = initial.color;
    mask.clear_color = initial.clear_color;
    mask.tolerance = initial.tolerance;
    mask.fog = initial.fog;
    mask.texture = initial.texture;
    std::vector<double> d[3];
    std::vector<scene::Object> objects;
    for (const auto& object : s.objects) {
        if (object.type == scene::ObjectType::BezierPatch) { // evaluators: drawn black (no knife edge marked), still
            scene::Object patch = object;                    // hiding what is behind it
            patch.patch_colors = {};
            patch.color = scene::Vec4{0, 0, 0, 1};
            objects.push_back(std::move(patch));
            continue;
        }
        const geometry::TriangleList mesh = geometry::generate(object);
        const dmat4 modelview = camera * product(object.transform);
        const dmat3 normal_matrix = glm::transpose(glm::inverse(dmat3(modelview)));
        scene::Object triangles;
        triangles.type = scene::ObjectType::Triangles;
        triangles.normals = scene::NormalKind::Face;
        triangles.transform = object.transform;
        for (std::size_t t = 0; t + 2 < mesh.positions.size(); t += 3) {
            for (int c = 0; c < 3; ++c) {
                const dvec3 p = dvec3(modelview * dvec4(mesh.positions[t + c], 1.0));
                decisions(s, lights, p, unit(normal_matrix * mesh.normals[t + c]), d[c]);
            }
            bool edge = false;
            for (std::size_t q = 0; q < d[0].size() && !edge; ++q)
                for (int c = 0; c < 3 && !edge; ++c) {
                    edge = std::abs(d[c][q]) < epsilon;
                    if (per_pixel && c > 0) edge = edge || ((d[0][q] > 0) != (d[c][q] > 0));
                }
            const double f = edge ? 1.0 : 0.0;
            for (int c = 0; c < 3; ++c) {
                const dvec3& p = mesh.positions[t + c];
                triangles.positions.push_back({p.x, p.y, p.z});
                triangles.colors.push_back({f, f, f, 1});
            }
        }
        objects.push_back(std::move(triangles));
    }
    // The same number of triangles as the case's objects make, so within the parser's limit.
    mask.objects = std::move(objects);
    return mask;
}

} // namespace ffc
