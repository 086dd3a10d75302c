#include "shim_light/mesa_probe.h"

#include <GL/osmesa.h>
#include <glm/gtc/type_ptr.hpp>

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace ffshim::probe {
namespace {

constexpr int kW = 256, kH = 256, kCell = 4;
constexpr int kPerRow = kW / kCell;
constexpr int kPerFrame = kPerRow * (kH / kCell);

void set_state(const VertexState& st) {
    const LightingState& ls = st.lighting;
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity(); // light positions/directions are given in eye coordinates
    for (int i = 0; i < 8; ++i) {
        const Light& L = ls.lights[i];
        const GLenum l = GL_LIGHT0 + i;
        glLightfv(l, GL_AMBIENT, glm::value_ptr(L.ambient));
        glLightfv(l, GL_DIFFUSE, glm::value_ptr(L.diffuse));
        glLightfv(l, GL_SPECULAR, glm::value_ptr(L.specular));
        glLightfv(l, GL_POSITION, glm::value_ptr(L.position_eye));
        glLightfv(l, GL_SPOT_DIRECTION, glm::value_ptr(L.spot_direction_eye));
        glLightf(l, GL_SPOT_EXPONENT, L.spot_exponent);
        glLightf(l, GL_SPOT_CUTOFF, L.spot_cutoff);
        glLightf(l, GL_CONSTANT_ATTENUATION, L.constant_attenuation);
        glLightf(l, GL_LINEAR_ATTENUATION, L.linear_attenuation);
        glLightf(l, GL_QUADRATIC_ATTENUATION, L.quadratic_attenuation);
        if (L.enabled) glEnable(l);
        else glDisable(l);
    }
    glDisable(GL_COLOR_MATERIAL);
    const Material* mats[2] = {&ls.front, &ls.back};
    const GLenum faces[2] = {GL_FRONT, GL_BACK};
    for (int f = 0; f < 2; ++f) {
        glMaterialfv(faces[f], GL_AMBIENT, glm::value_ptr(mats[f]->ambient));
        glMaterialfv(faces[f], GL_DIFFUSE, glm::value_ptr(mats[f]->diffuse));
        glMaterialfv(faces[f], GL_SPECULAR, glm::value_ptr(mats[f]->specular));
        glMaterialfv(faces[f], GL_EMISSION, glm::value_ptr(mats[f]->emission));
        glMaterialf(faces[f], GL_SHININESS, mats[f]->shininess);
    }
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(ls.model.ambient));
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, ls.model.local_viewer);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, ls.model.two_side);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                  ls.model.separate_specular ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
    glColorMaterial(ls.color_material_face, ls.color_material_mode);
    if (ls.color_material) glEnable(GL_COLOR_MATERIAL);
    if (ls.normalize) glEnable(GL_NORMALIZE);
    else glDisable(GL_NORMALIZE);
    if (ls.rescale_normal) glEnable(GL_RESCALE_NORMAL);
    else glDisable(GL_RESCALE_NORMAL);
    if (ls.enabled) glEnable(GL_LIGHTING);
    else glDisable(GL_LIGHTING);
    glLoadMatrixf(glm::value_ptr(st.modelview));
}

// Projection that, composed with the modelview, maps object offsets from the probe position p to
// window pixels around cell k: A * MV^-1 with A affine. Row 3 is exactly (0,0,0,1) so w stays 1.
glm::mat4 placement(const glm::mat4& mv, glm::vec3 p, int k) {
    const int cx = (k % kPerRow) * kCell + 1, cy = (k / kPerRow) * kCell + 1;
    const double a = 2.0 / kW;
    const double nx = (cx + 0.5) / kW * 2.0 - 1.0, ny = (cy + 1.1) / kH * 2.0 - 1.0;
    glm::dmat4 A(0.0);
    A[0][0] = a;
    A[1][1] = a;
    A[3][0] = nx - a * p.x;
    A[3][1] = ny - a * p.y;
    A[3][3] = 1.0;
    glm::dmat4 P = A * glm::inverse(glm::dmat4(mv));
    for (int c = 0; c < 4; ++c) P[c][3] = c == 3 ? 1.0 : 0.0;
    return glm::mat4(P);
}

void emit(const VertexIn& v, glm::vec3 offset) {
    glColor4fv(glm::value_ptr(v.color));
    glNormal3fv(glm::value_ptr(v.normal));
    glVertex4f(v.position.x + offset.x, v.position.y + offset.y, v.position.z + offset.z, v.position.w);
}

int child(const Driver& drv, const std::vector<ProbeSet>& sets, float* outbuf, char* renderer) {
    setenv("GALLIUM_DRIVER", drv.gallium_driver.c_str(), 1);
    if (drv.override_cpu_caps.empty()) unsetenv("GALLIUM_OVERRIDE_CPU_CAPS");
    else setenv("GALLIUM_OVERRIDE_CPU_CAPS", drv.override_cpu_caps.c_str(), 1);
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (!ctx) return 2;
    std::vector<float> fb(std::size_t(kW) * kH * 4);
    if (!OSMesaMakeCurrent(ctx, fb.data(), GL_FLOAT, kW, kH)) return 3;
    std::strncpy(renderer, reinterpret_cast<const char*>(glGetString(GL_RENDERER)), 255);
    glViewport(0, 0, kW, kH);
    glDisable(GL_DITHER);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glShadeModel(GL_FLAT);
    glClearColor(-1, -1, -1, -1);
    std::size_t o = 0;
    for (const ProbeSet& s : sets) {
        set_state(s.state);
        for (std::size_t base = 0; base < s.vertices.size(); base += kPerFrame) {
            glClear(GL_COLOR_BUFFER_BIT);
            const std::size_t end = std::min(s.vertices.size(), base + kPerFrame);
            for (std::size_t i = base; i < end; ++i) {
                const int k = int(i - base);
                const VertexIn& v = s.vertices[i];
                glMatrixMode(GL_PROJECTION);
                glLoadMatrixf(glm::value_ptr(placement(s.state.modelview, glm::vec3(v.position), k)));
                const glm::vec3 left{-1.5f, -1.2f, 0}, right{1.5f, -1.2f, 0};
                glBegin(GL_TRIANGLES);
                emit(v, s.back ? right : left);
                emit(v, s.back ? left : right);
                emit(v, glm::vec3(0));
                glEnd();
            }
            glFinish();
            for (std::size_t i = base; i < end; ++i) {
                const int k = int(i - base);
                const int cx = (k % kPerRow) * kCell + 1, cy = (k / kPerRow) * kCell + 1;
                std::memcpy(outbuf + 4 * (o + i), &fb[(std::size_t(cy) * kW + cx) * 4], 16);
            }
        }
        o += s.vertices.size();
    }
    if (glGetError() != GL_NO_ERROR) return 4;
    OSMesaDestroyContext(ctx);
    return 0;
}

} // namespace

MesaResult render_with_mesa(const Driver& driver, const std::vector<ProbeSet>& sets) {
    MesaResult r;
    std::size_t total = 0;
    for (const ProbeSet& s : sets) total += s.vertices.size();
    const std::size_t bytes = 256 + total * 16 + 16;
    void* mem = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) {
        r.error = "mmap failed";
        return r;
    }
    char* renderer = static_cast<char*>(mem);
    std::memset(renderer, 0, 256);
    float* pixels = reinterpret_cast<float*>(static_cast<char*>(mem) + 256);
    const pid_t pid = fork();
    if (pid == 0) _exit(child(driver, sets, pixels, renderer));
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        r.error = "OSMesa child failed (status " + std::to_string(status) + ")";
    } else {
        r.ok = true;
        r.renderer = renderer;
        std::size_t o = 0;
        for (const ProbeSet& s : sets) {
            std::vector<glm::vec4> px(s.vertices.size());
            std::memcpy(px.data(), pixels + 4 * o, 16 * s.vertices.size());
            o += s.vertices.size();
            r.pixels.push_back(std::move(px));
        }
    }
    munmap(mem, bytes);
    return r;
}

glm::vec4 expected_pixel(const VertexOut& out, const VertexState& state, bool back) {
    const int f = back ? 1 : 0;
    glm::vec4 c = out.color[f][0];
    if (state.lighting.enabled && state.lighting.model.separate_specular) {
        c.x = c.x + out.color[f][1].x;
        c.y = c.y + out.color[f][1].y;
        c.z = c.z + out.color[f][1].z;
    }
    return c;
}

} // namespace ffshim::probe
