// Developer diagnostic (not a test): per-feature exact-match rates against OSMesa.
#ifdef FFSHIM_LIGHT_DIAG
#include "ffshim/vertex_stage.h"
#include "shim_light/mesa_probe.h"
#include <glm/gtc/matrix_transform.hpp>
#include <bit>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
using namespace ffshim;
using probe::ProbeSet;
static std::mt19937 rng(7);
static float uni(float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); }
static glm::vec3 dir() { glm::vec3 d; do d = {uni(-1,1),uni(-1,1),uni(-1,1)}; while (glm::dot(d,d) < 0.01f); return d; }
static ProbeSet base(int n) {
    ProbeSet ps; auto& ls = ps.state.lighting; ls.enabled = true;
    ls.lights[0].enabled = true; ls.lights[0].diffuse = {0.7f,0.6f,0.5f,1}; ls.lights[0].specular = {0.6f,0.7f,0.8f,1};
    ls.lights[0].ambient = {0.1f,0.2f,0.3f,1}; ls.lights[0].position_eye = glm::vec4(glm::normalize(glm::vec3(0.3f,0.5f,1)),0);
    ls.front.specular = {0.5f,0.5f,0.5f,1}; ls.front.shininess = 0;
    for (int i = 0; i < n; ++i) { VertexIn v; v.position = {uni(-2,2),uni(-2,2),uni(-2,2),1}; v.normal = glm::normalize(dir()); v.color = {uni(0,1),uni(0,1),uni(0,1),uni(0,1)}; ps.vertices.push_back(v);} 
    return ps;
}
int main(int argc, char** argv) {
    std::vector<std::pair<std::string, std::function<void(ProbeSet&)>>> cats = {
        {"dir diffuse", [](ProbeSet&) {}},
        {"dir shiny", [](ProbeSet& p) { p.state.lighting.front.shininess = 30; }},
        {"pos", [](ProbeSet& p) { p.state.lighting.lights[0].position_eye = {1,2,3,1}; }},
        {"pos shiny", [](ProbeSet& p) { p.state.lighting.lights[0].position_eye = {1,2,3,1}; p.state.lighting.front.shininess = 30; }},
        {"pos atten", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.position_eye = {1,2,3,1}; L.constant_attenuation=0.5f; L.linear_attenuation=0.3f; L.quadratic_attenuation=0.1f; }},
        {"pos atten shiny", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.position_eye = {1,2,3,1}; L.constant_attenuation=0.5f; L.linear_attenuation=0.3f; L.quadratic_attenuation=0.1f; p.state.lighting.front.shininess = 30;}},
        {"spot", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.position_eye = {0,0,4,1}; L.spot_direction_eye = {0.1f,0.2f,-2}; L.spot_cutoff = 60; L.spot_exponent = 3; }},
        {"spot shiny", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.position_eye = {0,0,4,1}; L.spot_direction_eye = {0.1f,0.2f,-2}; L.spot_cutoff = 60; L.spot_exponent = 3; p.state.lighting.front.shininess = 30;}},
        {"dir spot", [](ProbeSet& p) { auto& L = p.state.lighting.lights[0]; L.spot_direction_eye = {0.1f,0.2f,-2}; L.spot_cutoff = 60; L.spot_exponent = 3; }},
        {"local viewer", [](ProbeSet& p) { p.state.lighting.model.local_viewer = true; p.state.lighting.front.shininess = 30; }},
        {"twoside back", [](ProbeSet& p) { p.state.lighting.model.two_side = true; p.back = true; p.state.lighting.back.shininess = 20; p.state.lighting.back.specular = {1,1,1,1}; }},
        {"twoside front", [](ProbeSet& p) { p.state.lighting.model.two_side = true; p.state.lighting.back.shininess = 20; }},
        {"separate", [](ProbeSet& p) { p.state.lighting.model.separate_specular = true; p.state.lighting.front.shininess = 30; }},
        {"cm amb+diff", [](ProbeSet& p) { p.state.lighting.color_material = true; }},
        {"cm spec", [](ProbeSet& p) { p.state.lighting.color_material = true; p.state.lighting.color_material_mode = GL_SPECULAR; p.state.lighting.front.shininess = 30; }},
        {"cm emission", [](ProbeSet& p) { p.state.lighting.color_material = true; p.state.lighting.color_material_mode = GL_EMISSION; }},
        {"cm back spec", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_SPECULAR; ls.color_material_face = GL_BACK; ls.model.two_side = true; p.back = true; ls.back.shininess = 20;}},
        {"cm back diff", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_DIFFUSE; ls.color_material_face = GL_BACK; ls.model.two_side = true; p.back = true;}},
        {"cm back amb", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_AMBIENT; ls.color_material_face = GL_BACK; ls.model.two_side = true; p.back = true;}},
        {"cm back spec front", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_SPECULAR; ls.color_material_face = GL_BACK; ls.model.two_side = true; ls.back.shininess = 20;}},
        {"cm f&b spec back", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_SPECULAR; ls.color_material_face = GL_FRONT_AND_BACK; ls.model.two_side = true; p.back = true; ls.back.shininess = 20;}},
        {"cm back spec shin0", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_SPECULAR; ls.color_material_face = GL_BACK; ls.model.two_side = true; p.back = true;}},
        {"cm back emis", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_EMISSION; ls.color_material_face = GL_BACK; ls.model.two_side = true; p.back = true;}},
        {"X cm back amb ctl", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_AMBIENT; ls.color_material_face = GL_BACK; ls.model.two_side = true; p.back = true;
            ls.model.ambient = {0,0,0,1}; ls.lights[0].ambient = {1,1,1,1}; ls.lights[0].diffuse = {0,0,0,1}; ls.lights[0].specular = {0,0,0,1}; ls.back.emission = {0,0,0,1};
            ls.back.ambient = {0.5f,0.6f,0.7f,1}; ls.front.ambient = {0.01f,0.02f,0.03f,1}; ls.front.diffuse = {0.04f, 0.05f, 0.06f, 0.5f}; ls.front.emission = {0.07f,0.08f,0.09f,1}; ls.front.specular = {0.11f,0.12f,0.13f,1};
            for (size_t i = 0; i < p.vertices.size(); ++i) p.vertices[i].color = {0.1f, 0.01f*float(i%5), 0.3f, 0.4f}; }},
        {"X nan colour unlit", [](ProbeSet& p) { p.state.lighting.enabled = false; for (auto& v : p.vertices) v.color = {NAN, -1, 2, INFINITY}; }},
        {"translate", [](ProbeSet& p) { p.state.modelview = glm::translate(glm::mat4(1), glm::vec3(0.5f,-0.3f,-3)); }},
        {"rotate (obj space)", [](ProbeSet& p) { p.state.modelview = glm::rotate(glm::mat4(1), 0.7f, glm::normalize(glm::vec3(1,2,3))); p.state.lighting.front.shininess = 30; }},
        {"scale", [](ProbeSet& p) { p.state.modelview = glm::scale(glm::mat4(1), glm::vec3(2,2,2)); }},
        {"scale normalize", [](ProbeSet& p) { p.state.modelview = glm::scale(glm::mat4(1), glm::vec3(2,0.5f,3)); p.state.lighting.normalize = true; }},
        {"scale rescale", [](ProbeSet& p) { p.state.modelview = glm::scale(glm::mat4(1), glm::vec3(2,2,2)); p.state.lighting.rescale_normal = true; }},
        {"general", [](ProbeSet& p) { glm::mat4 m(1); for (int c=0;c<3;++c) for (int r=0;r<3;++r) m[c][r] = uni(-2,2); m[0][0]+=2; m[3] = {0.2f,0.1f,-3,1}; p.state.modelview = m; }},
        {"lighting off", [](ProbeSet& p) { p.state.lighting.enabled = false; }},
        {"nonunit normal", [](ProbeSet& p) { for (auto& v : p.vertices) v.normal *= 1.7f; }},
        {"vcolor>1 cm spec", [](ProbeSet& p) { auto& ls = p.state.lighting; ls.color_material = true; ls.color_material_mode = GL_SPECULAR; ls.front.shininess = 30; for (auto& v : p.vertices) v.color *= 1.5f; }},
    };
    const char* drv = argc > 1 ? argv[1] : "llvmpipe";
    const char* caps = argc > 2 ? argv[2] : "";
    Arithmetic ar{std::strcmp(drv, "softpipe") == 0 ? Profile::softpipe : Profile::llvmpipe, std::strlen(caps) == 0};
    std::vector<ProbeSet> sets;
    for (auto& [name, f] : cats) { ProbeSet p = base(200); f(p); sets.push_back(p); }
    auto r = probe::render_with_mesa({drv, caps}, sets);
    if (!r.ok) { std::printf("%s\n", r.error.c_str()); return 1; }
    std::printf("%s\n", r.renderer.c_str());
    VertexStage st;
    for (size_t s = 0; s < sets.size(); ++s) {
        st.configure(sets[s].state, ar);
        std::vector<VertexOut> o(sets[s].vertices.size());
        st.run(sets[s].vertices.data(), o.data(), o.size());
        int ex = 0, tot = 0; int shown = 0;
        for (size_t v = 0; v < o.size(); ++v) {
            auto want = r.pixels[s][v]; auto got = probe::expected_pixel(o[v], sets[s].state, sets[s].back);
            bool ok = true;
            for (int c = 0; c < 4; ++c) { ++tot; bool e = std::bit_cast<uint32_t>(want[c]) == std::bit_cast<uint32_t>(got[c]) || (want[c]!=want[c] && got[c]!=got[c]); ex += e; ok &= e; }
            if (!ok && shown++ < (cats[s].first[0]=='X' ? 5 : 2)) std::printf("    v%zu mesa %.9g %.9g %.9g %.9g shim %.9g %.9g %.9g %.9g\n", v, want.x,want.y,want.z,want.w, got.x,got.y,got.z,got.w);
        }
        std::printf("%-22s %d/%d\n", cats[s].first.c_str(), ex, tot);
    }
}
#endif
