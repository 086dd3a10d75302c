// Issue 17: blending's GL calls (glBlendFunc, glBlendFuncSeparate, glBlendEquation, glBlendEquationSeparate,
// glBlendColor), with Mesa 22.3's errors (main/blend.c): an unknown factor or equation is GL_INVALID_ENUM and changes
// nothing, every call is GL_INVALID_OPERATION between glBegin and glEnd. The arithmetic is the raster stage's
// (raster/src/rs_blend.cpp).
#include "gl_common.h"

namespace ffshim::api {

namespace {

// Mesa's legal source and destination factors with the extensions both drivers expose (EXT_blend_color,
// NV_blend_square, ARB_blend_func_extended: SRC_ALPHA_SATURATE is a destination factor too). The dual-source
// factors (GL_SRC1_*) are not modelled: GL_INVALID_ENUM here.
bool valid_factor(GLenum f) {
    switch (f) {
    case GL_ZERO: case GL_ONE:
    case GL_SRC_COLOR: case GL_ONE_MINUS_SRC_COLOR: case GL_DST_COLOR: case GL_ONE_MINUS_DST_COLOR:
    case GL_SRC_ALPHA: case GL_ONE_MINUS_SRC_ALPHA: case GL_DST_ALPHA: case GL_ONE_MINUS_DST_ALPHA:
    case GL_SRC_ALPHA_SATURATE:
    case GL_CONSTANT_COLOR: case GL_ONE_MINUS_CONSTANT_COLOR: case GL_CONSTANT_ALPHA: case GL_ONE_MINUS_CONSTANT_ALPHA:
        return true;
    default: return false;
    }
}

bool valid_equation(GLenum e) {
    switch (e) {
    case GL_FUNC_ADD: case GL_FUNC_SUBTRACT: case GL_FUNC_REVERSE_SUBTRACT: case GL_MIN: case GL_MAX: return true;
    default: return false;
    }
}

void set_blend_func(osmesa_context* c, GLenum src_rgb, GLenum dst_rgb, GLenum src_alpha, GLenum dst_alpha) {
    Blend& b = c->st.raster.blend;
    b.src_rgb = src_rgb;
    b.dst_rgb = dst_rgb;
    b.src_alpha = src_alpha;
    b.dst_alpha = dst_alpha;
}

} // namespace

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

void BlendFuncSeparate(GLenum src_rgb, GLenum dst_rgb, GLenum src_alpha, GLenum dst_alpha) {
    FF_CTX();
    FF_SAVE(BlendFuncSeparate(src_rgb, dst_rgb, src_alpha, dst_alpha));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_factor(src_rgb) || !valid_factor(dst_rgb) || !valid_factor(src_alpha) || !valid_factor(dst_alpha))
        FF_ERROR(GL_INVALID_ENUM);
    set_blend_func(c, src_rgb, dst_rgb, src_alpha, dst_alpha);
}

void BlendFunc(GLenum src, GLenum dst) {
    FF_CTX();
    FF_SAVE(BlendFunc(src, dst));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_factor(src) || !valid_factor(dst)) FF_ERROR(GL_INVALID_ENUM);
    set_blend_func(c, src, dst, src, dst);
}

void BlendEquationSeparate(GLenum rgb, GLenum alpha) {
    FF_CTX();
    FF_SAVE(BlendEquationSeparate(rgb, alpha));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_equation(rgb) || !valid_equation(alpha)) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.blend.equation_rgb = rgb;
    c->st.raster.blend.equation_alpha = alpha;
}

void BlendEquation(GLenum mode) {
    FF_CTX();
    FF_SAVE(BlendEquation(mode));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_equation(mode)) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.blend.equation_rgb = c->st.raster.blend.equation_alpha = mode;
}

// Kept as given (Mesa's BlendColorUnclamped); a unorm8 buffer's draw clamps it.
void BlendColor(GLfloat r, GLfloat g, GLfloat b, GLfloat a) {
    FF_CTX();
    FF_SAVE(BlendColor(r, g, b, a));
    FF_OUTSIDE_BEGIN_END();
    float* col = c->st.raster.blend.color;
    col[0] = r, col[1] = g, col[2] = b, col[3] = a;
}

} // namespace ffshim::gl
