// Lights, light model, materials and colour material (Mesa 22.3 src/mesa/main/light.c and
// vbo_exec_api.c Materialfv): parameter checks, eye-space transforms at call time, tracking.
#include "gl_common.h"

#include <cmath>

namespace ffshim::api {

namespace {

constexpr unsigned kEmission = 1, kAmbient = 2, kDiffuse = 4, kSpecular = 8;

// Which material attributes of which faces colour material tracks (_ColorMaterialBitmask),
// as (face bits << 4) | attribute bits; 0 when off.
unsigned tracked(const LightingState& l) {
    if (!l.color_material) return 0;
    unsigned attr = 0;
    switch (l.color_material_mode) {
    case GL_EMISSION: attr = kEmission; break;
    case GL_AMBIENT: attr = kAmbient; break;
    case GL_DIFFUSE: attr = kDiffuse; break;
    case GL_SPECULAR: attr = kSpecular; break;
    case GL_AMBIENT_AND_DIFFUSE: attr = kAmbient | kDiffuse; break;
    default: break;
    }
    unsigned faces = 0;
    if (l.color_material_face != GL_BACK) faces |= 1;
    if (l.color_material_face != GL_FRONT) faces |= 2;
    return (faces << 4) | attr;
}

void set_material_attr(Material& m, unsigned attr, const glm::vec4& v) {
    if (attr & kEmission) m.emission = v;
    if (attr & kAmbient) m.ambient = v;
    if (attr & kDiffuse) m.diffuse = v;
    if (attr & kSpecular) m.specular = v;
}

float int_to_float(GLint i) { return static_cast<float>((2.0 * i + 1.0) / 4294967295.0); }

} // namespace

// _mesa_update_color_material: the tracked material attributes take the current colour. On glEnable the attributes
// glMaterial stated since the last draw keep their values: Mesa 22.3 applies those when its vbo flushes, after the
// enable's copy (measured on llvmpipe and softpipe alike: front diffuse 0.3 stated, colour material
// ambient_and_diffuse, no glColor: the diffuse stays 0.3 and the ambient becomes the current colour; found by
// `ffconform fuzz`, scenes/suites/fuzz-regressions/color-material-stated.json).
// Mesa's fixed-function lighting then reads those terms from the material, not from the colour, until the next glColor
// (LightingState::color_material_kept, in the vertex stage's bits: face*4 + {ambient, diffuse, specular, emission}).
void update_color_material(osmesa_context* c, bool keep_pending) {
    LightingState& l = c->st.lighting;
    l.color_material_kept = 0;
    const unsigned t = tracked(l);
    if (!t) return;
    const unsigned attr = t & 0xf, faces = t >> 4;
    for (unsigned f = 0; f < 2; ++f) {
        if (!(faces & (1u << f))) continue;
        const unsigned kept = keep_pending && !c->drawn_since_clear ? attr & c->pending_material[f] : 0u;
        set_material_attr(f == 0 ? l.front : l.back, attr & ~kept, c->st.current_color);
        const unsigned stage = (kept & kAmbient ? 1u : 0u) | (kept & kDiffuse ? 2u : 0u) | (kept & kSpecular ? 4u : 0u) |
                               (kept & kEmission ? 8u : 0u);
        l.color_material_kept |= stage << (4 * f);
    }
    c->vertex_dirty = true;
}

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

void Lightfv(GLenum light, GLenum pname, const GLfloat* params) {
    FF_CTX();
    if (!params) return;
    std::array<GLfloat, 4> p{params[0], 0, 0, 0};
    const int n = (pname == GL_AMBIENT || pname == GL_DIFFUSE || pname == GL_SPECULAR || pname == GL_POSITION) ? 4
                  : pname == GL_SPOT_DIRECTION                                                               ? 3
                                                                                                             : 1;
    for (int i = 1; i < n; ++i) p[i] = params[i];
    FF_SAVE(Lightfv(light, pname, p.data()));
    FF_OUTSIDE_BEGIN_END();
    if (light < GL_LIGHT0 || light > GL_LIGHT7) FF_ERROR(GL_INVALID_ENUM);
    Light& l = c->st.lighting.lights[light - GL_LIGHT0];
    const float* m = &top(c, GL_MODELVIEW)[0][0];
    switch (pname) {
    case GL_AMBIENT: l.ambient = {p[0], p[1], p[2], p[3]}; break;
    case GL_DIFFUSE: l.diffuse = {p[0], p[1], p[2], p[3]}; break;
    case GL_SPECULAR: l.specular = {p[0], p[1], p[2], p[3]}; break;
    case GL_POSITION:
        // TRANSFORM_POINT by the current modelview.
        for (int i = 0; i < 4; ++i)
            l.position_eye[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i] * p[3];
        break;
    case GL_SPOT_DIRECTION:
        // TRANSFORM_DIRECTION by the upper 3x3 of the modelview; Mesa analyses a dirty modelview first,
        // which replaces its flags by the analysed ones (light.c).
        analyse_modelview(c);
        for (int i = 0; i < 3; ++i) l.spot_direction_eye[i] = p[0] * m[i] + p[1] * m[4 + i] + p[2] * m[8 + i];
        break;
    case GL_SPOT_EXPONENT:
        if (p[0] < 0.0f || p[0] > 128.0f) FF_ERROR(GL_INVALID_VALUE);
        l.spot_exponent = p[0];
        break;
    case GL_SPOT_CUTOFF:
        if ((p[0] < 0.0f || p[0] > 90.0f) && p[0] != 180.0f) FF_ERROR(GL_INVALID_VALUE);
        l.spot_cutoff = p[0];
        break;
    case GL_CONSTANT_ATTENUATION:
        if (p[0] < 0.0f) FF_ERROR(GL_INVALID_VALUE);
        l.constant_attenuation = p[0];
        break;
    case GL_LINEAR_ATTENUATION:
        if (p[0] < 0.0f) FF_ERROR(GL_INVALID_VALUE);
        l.linear_attenuation = p[0];
        break;
    case GL_QUADRATIC_ATTENUATION:
        if (p[0] < 0.0f) FF_ERROR(GL_INVALID_VALUE);
        l.quadratic_attenuation = p[0];
        break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
    c->vertex_dirty = true;
}

void Lightf(GLenum light, GLenum pname, GLfloat param) {
    // _mesa_Lightf forwards (param, 0, 0, 0) to Lightfv, whatever the pname.
    const GLfloat p[4] = {param, 0, 0, 0};
    Lightfv(light, pname, p);
}

void Lightiv(GLenum light, GLenum pname, const GLint* params) {
    if (!params) return;
    GLfloat p[4] = {0, 0, 0, 0};
    switch (pname) {
    case GL_AMBIENT:
    case GL_DIFFUSE:
    case GL_SPECULAR:
        for (int i = 0; i < 4; ++i) p[i] = int_to_float(params[i]);
        break;
    case GL_POSITION:
        for (int i = 0; i < 4; ++i) p[i] = static_cast<GLfloat>(params[i]);
        break;
    case GL_SPOT_DIRECTION:
        for (int i = 0; i < 3; ++i) p[i] = static_cast<GLfloat>(params[i]);
        break;
    default: p[0] = static_cast<GLfloat>(params[0]); break;
    }
    Lightfv(light, pname, p);
}

void Lighti(GLenum light, GLenum pname, GLint param) {
    const GLint p[4] = {param, 0, 0, 0};
    Lightiv(light, pname, p);
}

void GetLightfv(GLenum light, GLenum pname, GLfloat* params) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    if (light < GL_LIGHT0 || light > GL_LIGHT7) FF_ERROR(GL_INVALID_ENUM);
    if (!params) return;
    const Light& l = c->st.lighting.lights[light - GL_LIGHT0];
    auto put = [params](const float* v, int n) {
        for (int i = 0; i < n; ++i) params[i] = v[i];
    };
    switch (pname) {
    case GL_AMBIENT: put(&l.ambient[0], 4); break;
    case GL_DIFFUSE: put(&l.diffuse[0], 4); break;
    case GL_SPECULAR: put(&l.specular[0], 4); break;
    case GL_POSITION: put(&l.position_eye[0], 4); break;
    case GL_SPOT_DIRECTION: put(&l.spot_direction_eye[0], 3); break;
    case GL_SPOT_EXPONENT: params[0] = l.spot_exponent; break;
    case GL_SPOT_CUTOFF: params[0] = l.spot_cutoff; break;
    case GL_CONSTANT_ATTENUATION: params[0] = l.constant_attenuation; break;
    case GL_LINEAR_ATTENUATION: params[0] = l.linear_attenuation; break;
    case GL_QUADRATIC_ATTENUATION: params[0] = l.quadratic_attenuation; break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

void LightModelfv(GLenum pname, const GLfloat* params) {
    FF_CTX();
    if (!params) return;
    std::array<GLfloat, 4> p{params[0], 0, 0, 0};
    if (pname == GL_LIGHT_MODEL_AMBIENT)
        for (int i = 1; i < 4; ++i) p[i] = params[i];
    FF_SAVE(LightModelfv(pname, p.data()));
    FF_OUTSIDE_BEGIN_END();
    LightModel& m = c->st.lighting.model;
    switch (pname) {
    case GL_LIGHT_MODEL_AMBIENT: m.ambient = {p[0], p[1], p[2], p[3]}; break;
    case GL_LIGHT_MODEL_LOCAL_VIEWER: m.local_viewer = p[0] != 0.0f; break;
    case GL_LIGHT_MODEL_TWO_SIDE: m.two_side = p[0] != 0.0f; break;
    case GL_LIGHT_MODEL_COLOR_CONTROL:
        if (p[0] == static_cast<GLfloat>(GL_SINGLE_COLOR))
            m.separate_specular = false;
        else if (p[0] == static_cast<GLfloat>(GL_SEPARATE_SPECULAR_COLOR))
            m.separate_specular = true;
        else
            FF_ERROR(GL_INVALID_ENUM);
        break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
    c->vertex_dirty = true;
}

void LightModelf(GLenum pname, GLfloat param) {
    const GLfloat p[4] = {param, 0, 0, 0};
    LightModelfv(pname, p);
}

void LightModeliv(GLenum pname, const GLint* params) {
    if (!params) return;
    GLfloat p[4] = {0, 0, 0, 0};
    if (pname == GL_LIGHT_MODEL_AMBIENT)
        for (int i = 0; i < 4; ++i) p[i] = int_to_float(params[i]);
    else
        p[0] = static_cast<GLfloat>(params[0]);
    LightModelfv(pname, p);
}

void LightModeli(GLenum pname, GLint param) {
    const GLint p[4] = {param, 0, 0, 0};
    LightModeliv(pname, p);
}

namespace {

void material(osmesa_context* c, GLenum face, GLenum pname, const std::array<GLfloat, 4>& p) {
    // glMaterial is legal between glBegin and glEnd.
    if (face != GL_FRONT && face != GL_BACK && face != GL_FRONT_AND_BACK) FF_ERROR(GL_INVALID_ENUM);
    unsigned attr = 0;
    switch (pname) {
    case GL_EMISSION: attr = kEmission; break;
    case GL_AMBIENT: attr = kAmbient; break;
    case GL_DIFFUSE: attr = kDiffuse; break;
    case GL_SPECULAR: attr = kSpecular; break;
    case GL_AMBIENT_AND_DIFFUSE: attr = kAmbient | kDiffuse; break;
    case GL_SHININESS:
        if (p[0] < 0.0f || p[0] > 128.0f) FF_ERROR(GL_INVALID_VALUE);
        break;
    case GL_COLOR_INDEXES: return; // colour-index lighting is not modelled
    default: FF_ERROR(GL_INVALID_ENUM);
    }
    unsigned faces = (face != GL_BACK ? 1u : 0u) | (face != GL_FRONT ? 2u : 0u);
    // vbo_exec_Materialfv: attributes tracked by colour material are masked out.
    const unsigned t = tracked(c->st.lighting);
    const glm::vec4 v{p[0], p[1], p[2], p[3]};
    if (c->in_begin_end) { // call-order probes: the attributes become per-vertex inputs of the draw
        unsigned bits = 0;
        for (unsigned f = 0; f < 2; ++f) {
            if (!(faces & (1u << f))) continue;
            unsigned a = attr;
            if (t && ((t >> 4) & (1u << f))) a &= ~(t & 0xfu);
            const unsigned stage = (a & kAmbient ? 1u : 0u) | (a & kDiffuse ? 2u : 0u) | (a & kSpecular ? 4u : 0u) |
                                   (a & kEmission ? 8u : 0u);
            bits |= stage << (4 * f);
            if (pname == GL_SHININESS) bits |= 0x100u << f;
        }
        if (bits) material_in_begin_end(c, bits);
    }
    for (unsigned f = 0; f < 2; ++f) {
        if (!(faces & (1u << f))) continue;
        Material& m = f == 0 ? c->st.lighting.front : c->st.lighting.back;
        unsigned a = attr;
        if (t && ((t >> 4) & (1u << f))) a &= ~(t & 0xfu);
        set_material_attr(m, a, v);
        if (!c->in_begin_end) c->pending_material[f] |= a;
        if (pname == GL_SHININESS) m.shininess = p[0];
    }
    if (c->in_begin_end && !c->material_runs.empty()) material_in_begin_end_set(c);
    c->vertex_dirty = true;
}

} // namespace

void Materialfv(GLenum face, GLenum pname, const GLfloat* params) {
    FF_CTX();
    if (!params) return;
    std::array<GLfloat, 4> p{params[0], 0, 0, 0};
    if (pname != GL_SHININESS)
        for (int i = 1; i < (pname == GL_COLOR_INDEXES ? 3 : 4); ++i) p[i] = params[i];
    FF_SAVE_AS(ListCall::material, Materialfv(face, pname, p.data()));
    material(c, face, pname, p);
    // GL_COMPILE_AND_EXECUTE: executed first, then the list's primitives before it flushed (save_Materialfv).
    if (c->lists.compiling) list_material_executed(c, face, pname, p.data());
}

void Materialf(GLenum face, GLenum pname, GLfloat param) {
    const GLfloat p[4] = {param, 0, 0, 0};
    Materialfv(face, pname, p);
}

void Materialiv(GLenum face, GLenum pname, const GLint* params) {
    if (!params) return;
    GLfloat p[4] = {0, 0, 0, 0};
    if (pname == GL_SHININESS || pname == GL_COLOR_INDEXES)
        for (int i = 0; i < (pname == GL_SHININESS ? 1 : 3); ++i) p[i] = static_cast<GLfloat>(params[i]);
    else
        for (int i = 0; i < 4; ++i) p[i] = int_to_float(params[i]);
    Materialfv(face, pname, p);
}

void Materiali(GLenum face, GLenum pname, GLint param) {
    const GLint p[4] = {param, 0, 0, 0};
    Materialiv(face, pname, p);
}

void GetMaterialfv(GLenum face, GLenum pname, GLfloat* params) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    flush_current(c); // _mesa_GetMaterialfv: FLUSH_VERTICES "update materials", then FLUSH_CURRENT
    if (face != GL_FRONT && face != GL_BACK) FF_ERROR(GL_INVALID_ENUM);
    if (!params) return;
    const Material& m = face == GL_FRONT ? c->st.lighting.front : c->st.lighting.back;
    auto put = [params](const glm::vec4& v) {
        for (int i = 0; i < 4; ++i) params[i] = v[i];
    };
    switch (pname) {
    case GL_AMBIENT: put(m.ambient); break;
    case GL_DIFFUSE: put(m.diffuse); break;
    case GL_SPECULAR: put(m.specular); break;
    case GL_EMISSION: put(m.emission); break;
    case GL_SHININESS: params[0] = m.shininess; break;
    case GL_COLOR_INDEXES: params[0] = 0; params[1] = 1; params[2] = 1; break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

void ColorMaterial(GLenum face, GLenum mode) {
    FF_CTX();
    FF_SAVE(ColorMaterial(face, mode));
    FF_OUTSIDE_BEGIN_END();
    if (face != GL_FRONT && face != GL_BACK && face != GL_FRONT_AND_BACK) FF_ERROR(GL_INVALID_ENUM);
    if (mode != GL_EMISSION && mode != GL_AMBIENT && mode != GL_DIFFUSE && mode != GL_SPECULAR &&
        mode != GL_AMBIENT_AND_DIFFUSE)
        FF_ERROR(GL_INVALID_ENUM);
    c->st.lighting.color_material_face = face;
    c->st.lighting.color_material_mode = mode;
    if (c->st.lighting.color_material) c->pending_material = {}; // _mesa_ColorMaterial flushes the vbo first
    update_color_material(c);
    c->vertex_dirty = true;
}

} // namespace ffshim::gl
