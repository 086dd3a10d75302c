// The fixed scenes of ffconform bench (bench_scenes.h).
#include "bench_scenes.h"

#include <utility>

namespace ffc {

namespace {

// The fixed scenes: a lit sphere (a spot and an attenuated point light, a highlight) and a plane under a
// spot (the cone edge). {TESS} becomes the tessellation, {SHADE} the shade model, {SIZE} the size.
struct BenchScene {
    const char* name;
    const char* text;
    std::vector<std::pair<std::string, std::string>>
        tessellations; // label, JSON fragment; the last is the finest
};

const std::vector<BenchScene>& bench_scenes() {
    static const std::vector<BenchScene> scenes = {
        {"sphere",
         R"({"name": "bench_sphere", "size": [{SIZE}, {SIZE}], "depth_test": true,
             "projection": [{"perspective": [40, 1, 1, 10]}], "modelview": [{"translate": [0, 0, -4]}],
             "lighting": true, "shade_model": "{SHADE}",
             "lights": [{"diffuse": [0.8, 0.7, 0.6, 1], "specular": [1, 1, 1, 1], "position": [1, 1, 2, 1],
                         "spot_direction": [-0.4, -0.4, -1], "spot_cutoff": 35, "spot_exponent": 6, "space": "camera"},
                        {"index": 1, "diffuse": [0.2, 0.3, 0.6, 1], "position": [-1.5, 0.5, 1, 1],
                         "linear_attenuation": 0.4, "space": "camera"}],
             "material": {"front_and_back": {"specular": [0.8, 0.8, 0.8, 1], "shininess": 40}},
             "objects": [{"type": "sphere", "radius": 1, {TESS}}]})",
         {{"6x3", R"("slices": 6, "stacks": 3)"},
          {"12x6", R"("slices": 12, "stacks": 6)"},
          {"24x12", R"("slices": 24, "stacks": 12)"},
          {"48x24", R"("slices": 48, "stacks": 24)"},
          {"96x48", R"("slices": 96, "stacks": 48)"}}},
        {"plane_spot",
         R"({"name": "bench_plane_spot", "size": [{SIZE}, {SIZE}],
             "projection": [{"frustum": [-0.5, 0.5, -0.5, 0.5, 1, 10]}], "modelview": [{"translate": [0, 0, -2.2]}],
             "lighting": true, "shade_model": "{SHADE}", "light_model": {"ambient": [0.05, 0.05, 0.05, 1]},
             "lights": [{"specular": [0.6, 0.6, 0.6, 1], "position": [0.2, 0, 1, 1], "spot_cutoff": 30,
                         "spot_exponent": 8, "space": "camera"}],
             "material": {"front_and_back": {"specular": [0.5, 0.5, 0.5, 1], "shininess": 24}},
             "objects": [{"type": "plane", "size": [3, 3], {TESS}}]})",
         {{"2x2", R"("divisions": [2, 2])"},
          {"8x8", R"("divisions": [8, 8])"},
          {"24x24", R"("divisions": [24, 24])"},
          {"64x64", R"("divisions": [64, 64])"},
          {"128x128", R"("divisions": [128, 128])"}}},
    };
    return scenes;
}

const char* const kShades[] = {"flat", "smooth", "phong"};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

std::string fill(const BenchScene& s, const std::string& tessellation, const std::string& shade, int size) {
    return replace_all(replace_all(replace_all(s.text, "{TESS}", tessellation), "{SHADE}", shade), "{SIZE}",
                       std::to_string(size));
}

} // namespace

std::vector<BenchConfig> bench_configs(int size) {
    std::vector<BenchConfig> configs;
    for (const BenchScene& s : bench_scenes())
        for (const auto& [label, tessellation] : s.tessellations)
            for (const char* shade : kShades)
                configs.push_back({s.name, label, shade, fill(s, tessellation, shade, size)});
    for (const BenchScene& s : bench_scenes()) {
        const auto& [label, finest] = s.tessellations.back();
        configs.push_back({s.name, label, "phong", fill(s, finest, "phong", size), true});
    }
    return configs;
}

} // namespace ffc
