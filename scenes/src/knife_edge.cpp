// The knife-edge mask case (knife_edge.h).
#include "ffconform/knife_edge.h"

#include "geometry.h"
#include "json.h"
#include "scene.h"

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

json::Value number(double v) { return json::Value::make_number(v); }
json::Value array(std::initializer_list<double> values) {
    json::Value a;
    a.type = json::Type::Array;
    for (double v : values) a.items.push_back(number(v));
    return a;
}

} // namespace

Result<std::optional<std::string>> knife_edge_case(std::string_view canonical, double epsilon) {
    const std::string origin = "<case>";
    auto root = json::parse(canonical, origin);
    if (!root) return root.error();
    auto parsed = scene::parse_scene(*root, origin, "case");
    if (!parsed) return parsed.error();
    const scene::Scene& s = *parsed;
    if (!s.lighting || s.lights.empty()) return std::optional<std::string>();

    const dmat4 camera = product(s.modelview);
    std::vector<EyeLight> lights;
    for (const auto& l : s.lights) {
        const dmat4 at_call = l.space == scene::LightSpace::Camera ? camera
                              : l.space == scene::LightSpace::Ops  ? product(l.space_ops)
                                                                   : dmat4(1.0);
        EyeLight e;
        e.position = at_call * dvec4(l.position[0], l.position[1], l.position[2], l.position[3]);
        e.direction = unit(dmat3(at_call) * dvec3(l.spot_direction[0], l.spot_direction[1], l.spot_direction[2]));
        e.spot = l.position[3] != 0 && l.spot_cutoff != 180;
        e.cos_cutoff = std::cos(l.spot_cutoff * M_PI / 180.0);
        lights.push_back(e);
    }
    const bool per_pixel = s.shade_model == scene::Scene::Shade::Phong;

    // The mask scene: the case's own frame, unlit, its objects as the same triangles with per-vertex colours.
    json::Value mask = *root;
    for (const char* key : {"lighting", "lights", "light_model", "material", "color_material", "normalize",
                            "rescale_normal", "shade_model", "specular_model", "color", "description", "tolerance"})
        mask.erase(key);
    if (json::Value* clear = mask.find("clear_color")) *clear = array({0, 0, 0, 0});
    json::Value* objects = mask.find("objects");
    if (!objects) return std::optional<std::string>();
    std::vector<double> d[3];
    for (std::size_t k = 0; k < s.objects.size() && k < objects->items.size(); ++k) {
        const auto& object = s.objects[k];
        const geometry::TriangleList mesh = geometry::generate(object);
        const dmat4 modelview = camera * product(object.transform);
        const dmat3 normal_matrix = glm::transpose(glm::inverse(dmat3(modelview)));
        json::Value triangles = json::Value::make_object();
        triangles.keys = {"type", "positions", "colors"};
        triangles.items = {json::Value::make_string("triangles"), json::Value{}, json::Value{}};
        triangles.items[1].type = triangles.items[2].type = json::Type::Array;
        triangles.key_locs.resize(3);
        if (const json::Value* transform = objects->items[k].find("transform")) {
            triangles.keys.push_back("transform");
            triangles.items.push_back(*transform);
            triangles.key_locs.emplace_back();
        }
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
                triangles.items[1].items.push_back(array({p.x, p.y, p.z}));
                triangles.items[2].items.push_back(array({f, f, f, 1}));
            }
        }
        objects->items[k] = std::move(triangles);
    }
    return std::optional<std::string>(json::canonical(mask));
}

} // namespace ffc
