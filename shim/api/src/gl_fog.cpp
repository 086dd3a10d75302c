// Issue 17: glFog and its state as Mesa 22.3 keeps it (fog.c _mesa_Fogfv; docs/mesa-facts.md, "Fog"). What a draw
// computes from it is the raster stage's (shim/raster/src/rs_fog.cpp).
#include "gl_common.h"

namespace ffshim::gl {
using namespace ffshim::api;

namespace {

// How many values glFog's pname takes (GL_FOG_COLOR 4, the rest 1); 0 for a pname Mesa does not know.
int fog_values(GLenum pname) {
    switch (pname) {
    case GL_FOG_COLOR: return 4;
    case GL_FOG_MODE: case GL_FOG_DENSITY: case GL_FOG_START: case GL_FOG_END: case GL_FOG_INDEX:
    case GL_FOG_COORD_SRC: return 1;
    default: return 0;
    }
}

// glInteger's colour to float, as glLightiv's (INT_TO_FLOAT).
float fog_int_to_float(GLint i) { return static_cast<float>((2.0 * i + 1.0) / 4294967295.0); }

} // namespace

void Fogfv(GLenum pname, const GLfloat* params) {
    FF_CTX();
    if (!params) return;
    std::array<GLfloat, 4> p{params[0], 0, 0, 0};
    for (int i = 1; i < fog_values(pname); ++i) p[i] = params[i];
    FF_SAVE(Fogfv(pname, p.data()));
    FF_OUTSIDE_BEGIN_END();
    Fog& f = c->st.raster.fog;
    switch (pname) {
    case GL_FOG_MODE: {
        const GLenum m = static_cast<GLenum>(static_cast<GLint>(p[0]));
        if (m != GL_LINEAR && m != GL_EXP && m != GL_EXP2) FF_ERROR(GL_INVALID_ENUM);
        f.mode = m;
        break;
    }
    case GL_FOG_DENSITY:
        if (p[0] < 0.0f) FF_ERROR(GL_INVALID_VALUE); // a NaN density is kept, as Mesa's `< 0` test lets it through
        f.density = p[0];
        break;
    case GL_FOG_START: f.start = p[0]; break;
    case GL_FOG_END: f.end = p[0]; break;
    case GL_FOG_INDEX: f.index = p[0]; break;
    case GL_FOG_COLOR: std::copy(p.begin(), p.end(), f.color); break;
    case GL_FOG_COORD_SRC: {
        const GLenum s = static_cast<GLenum>(static_cast<GLint>(p[0]));
        if (s != GL_FOG_COORD && s != GL_FRAGMENT_DEPTH) FF_ERROR(GL_INVALID_ENUM);
        f.coord_src = s;
        break;
    }
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

void Fogf(GLenum pname, GLfloat param) {
    const GLfloat p[4] = {param, 0, 0, 0};
    Fogfv(pname, p);
}

void Fogiv(GLenum pname, const GLint* params) {
    if (!params) return;
    GLfloat p[4] = {static_cast<GLfloat>(params[0]), 0, 0, 0};
    if (pname == GL_FOG_COLOR)
        for (int i = 0; i < 4; ++i) p[i] = fog_int_to_float(params[i]);
    Fogfv(pname, p);
}

void Fogi(GLenum pname, GLint param) {
    const GLfloat p[4] = {static_cast<GLfloat>(param), 0, 0, 0};
    Fogfv(pname, p);
}

} // namespace ffshim::gl
