// Issue 17: the current raster position (glRasterPos, glWindowPos), glBitmap and glDrawPixels as Mesa 22.3 computes
// and draws them (docs/mesa-facts.md, "Raster position, bitmaps and pixel rectangles").
//
// With the fixed-function vertex stage both drivers take Mesa's C path for glRasterPos (st_RasterPos hands the
// fixed-function case to _mesa_RasterPos in rastpos.c): the position transformed and tested against the view volume
// and the user clip planes on the CPU, and a lit raster colour from rastpos.c's own lighting (shade_rastpos), not
// from the driver's vertex program. Every sum here is that C code's, left to right, unfused (Mesa's C is built for
// baseline x86-64, without FMA), so the raster position and colour are the same bits on llvmpipe and softpipe.
#include "gl_common.h"

#include "ffshim/light_math.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <utility>

namespace ffshim::api {

namespace lm = ffshim::lightmath;

namespace {

using Vec3 = std::array<float, 3>;

float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// TRANSFORM_POINT (m_xform.h): q = M p, M column-major, each row's sum left to right.
glm::vec4 transform_point(const float* m, const glm::vec4& p) {
    glm::vec4 q;
    for (int i = 0; i < 4; ++i) q[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i] * p[3];
    return q;
}

// TRANSFORM_NORMAL (m_xform.h): the row vector n times M's upper 3x3 (n M, that is M's transpose times n).
Vec3 transform_normal(const float* m, const float* n) {
    return {n[0] * m[0] + n[1] * m[1] + n[2] * m[2], n[0] * m[4] + n[1] * m[5] + n[2] * m[6],
            n[0] * m[8] + n[1] * m[9] + n[2] * m[10]};
}

float clamp01(float v) { return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v); } // CLAMP(v, 0, 1): NaN passes through

// The lit raster colour (rastpos.c shade_rastpos, with the per-light values light.c's update derives first:
// compute_light_positions and _mesa_update_material). `vertex` is the object-space position glRasterPos was given,
// as Mesa passes it, and `normal` the normal it computed (not normalised); `eye_coords` is Mesa's _NeedEyeCoords:
// lights, eye z direction and normal in eye space, else in object space through the modelview and its inverse.
void shade_raster_pos(const LightingState& l, const lm::MesaMatrix& mv, bool eye_coords, const glm::vec4& vertex,
                      const float* normal, glm::vec4& color, glm::vec4& secondary) {
    const Material& mat = l.front; // rastpos.c lights the front face only
    float diffuse[4] = {mat.emission[0], mat.emission[1], mat.emission[2], clamp01(mat.diffuse[3])};
    for (int k = 0; k < 3; ++k) diffuse[k] = diffuse[k] + l.model.ambient[k] * mat.ambient[k]; // _BaseColor
    float specular[3] = {0, 0, 0};
    // _EyeZDir: (0, 0, 1) in eye space, or TRANSFORM_NORMAL of it by the modelview.
    const float eye_z[3] = {0, 0, 1};
    const Vec3 zdir = eye_coords ? Vec3{0, 0, 1} : transform_normal(mv.m.data(), eye_z);
    for (const Light& light : l.lights) {
        if (!light.enabled) continue;
        const bool positional = light.position_eye.w != 0.0f;
        const bool spot = light.spot_cutoff != 180.0f;
        const glm::vec4 pos = eye_coords ? light.position_eye : transform_point(mv.inv.data(), light.position_eye);
        float mat_ambient[3], mat_diffuse[3], mat_specular[3]; // _MatAmbient etc.: SCALE_3V
        for (int k = 0; k < 3; ++k) {
            mat_ambient[k] = light.ambient[k] * mat.ambient[k];
            mat_diffuse[k] = light.diffuse[k] * mat.diffuse[k];
            mat_specular[k] = light.specular[k] * mat.specular[k];
        }
        float spot_dir[3] = {0, 0, 0};
        if (spot) {
            // _NormSpotDirection: normalised (in object space: normalised, transformed, normalised again).
            float d[3] = {light.spot_direction_eye[0], light.spot_direction_eye[1], light.spot_direction_eye[2]};
            lm::normalize3_mesa(d);
            if (!eye_coords) {
                const Vec3 t = transform_normal(mv.m.data(), d);
                d[0] = t[0], d[1] = t[1], d[2] = t[2];
            }
            lm::normalize3_mesa(d);
            spot_dir[0] = d[0], spot_dir[1] = d[1], spot_dir[2] = d[2];
        }
        const float cos_cutoff = mesa_cos_cutoff(light.spot_cutoff);
        float vp[3];
        float attenuation = 1.0f;
        if (!positional) {
            vp[0] = pos[0], vp[1] = pos[1], vp[2] = pos[2]; // _VP_inf_norm
            lm::normalize3_mesa(vp);
            if (spot) {
                const float pv_dot_dir = -dot3(vp, spot_dir);
                attenuation = pv_dot_dir > cos_cutoff ? std::pow(pv_dot_dir, light.spot_exponent) : 0.0f;
            }
        } else {
            for (int k = 0; k < 3; ++k) vp[k] = pos[k] - vertex[k];
            const float d = std::sqrt(dot3(vp, vp));
            if (d > 1.0e-6f) {
                const float invd = 1.0f / d;
                for (float& v : vp) v = v * invd;
            }
            attenuation = 1.0f / (light.constant_attenuation +
                                  d * (light.linear_attenuation + d * light.quadratic_attenuation));
            if (spot) {
                const float pv_dot_dir = -dot3(vp, spot_dir);
                if (pv_dot_dir < cos_cutoff) continue;
                attenuation = attenuation * std::pow(pv_dot_dir, light.spot_exponent);
            }
        }
        if (attenuation < 1e-3f) continue;
        const float n_dot_vp = dot3(normal, vp);
        if (n_dot_vp < 0.0f) {
            for (int k = 0; k < 3; ++k) diffuse[k] = diffuse[k] + attenuation * mat_ambient[k];
            continue;
        }
        float contrib[3], spec_contrib[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k) contrib[k] = mat_ambient[k] + n_dot_vp * mat_diffuse[k];
        float h[3];
        if (l.model.local_viewer) {
            float v[3] = {vertex[0], vertex[1], vertex[2]};
            lm::normalize3_mesa(v);
            for (int k = 0; k < 3; ++k) h[k] = vp[k] - v[k];
            lm::normalize3_mesa(h);
        } else if (positional) {
            for (int k = 0; k < 3; ++k) h[k] = vp[k] + zdir[k];
            lm::normalize3_mesa(h);
        } else {
            // _h_inf_norm: normalize(_VP_inf_norm + _EyeZDir)
            for (int k = 0; k < 3; ++k) h[k] = vp[k] + zdir[k];
            lm::normalize3_mesa(h);
        }
        const float n_dot_h = dot3(normal, h);
        if (n_dot_h > 0.0f) {
            const float spec_coef = std::pow(n_dot_h, mat.shininess);
            if (spec_coef > 1.0e-10f) {
                float* into = l.model.separate_specular ? spec_contrib : contrib;
                for (int k = 0; k < 3; ++k) into[k] = into[k] + spec_coef * mat_specular[k];
            }
        }
        for (int k = 0; k < 3; ++k) {
            diffuse[k] = diffuse[k] + attenuation * contrib[k];
            specular[k] = specular[k] + attenuation * spec_contrib[k];
        }
    }
    color = {clamp01(diffuse[0]), clamp01(diffuse[1]), clamp01(diffuse[2]), clamp01(diffuse[3])};
    secondary = {clamp01(specular[0]), clamp01(specular[1]), clamp01(specular[2]), 1.0f};
}

// _mesa_RasterPos (rastpos.c) for the fixed-function vertex stage.
void raster_pos(osmesa_context* c, const glm::vec4& obj) {
    RasterPosState& rp = c->st.raster_pos;
    flush_current(c); // FLUSH_CURRENT: the current values are Mesa's ctx->Current from here on
    analyse_modelview(c);
    const lm::MesaMatrix mv = lm::MesaMatrix::analysed(&top(c, GL_MODELVIEW)[0][0], top_flags(c, GL_MODELVIEW));
    const glm::mat4& proj = top(c, GL_PROJECTION);
    const glm::vec4 eye = transform_point(mv.m.data(), obj);
    const glm::vec4 clip = transform_point(&proj[0][0], eye);
    // viewclip_point_z, viewclip_point_xy: outside where a coordinate is beyond +-w (depth clamp is not modelled).
    const auto outside = [&](int i) { return clip[i] > clip[3] || clip[i] < -clip[3]; };
    if (outside(2) || outside(0) || outside(1)) {
        rp.valid = false;
        return;
    }
    // userclip_point: the clip-space planes (_ClipUserPlane); outside where the dot, left to right, is below 0.
    RasterState planes;
    set_user_clip_planes(c, planes);
    for (unsigned m = planes.user_clip; m; m &= m - 1) {
        const float* p = planes.user_planes[__builtin_ctz(m)];
        if (clip[0] * p[0] + clip[1] * p[1] + clip[2] * p[2] + clip[3] * p[3] < 0.0f) {
            rp.valid = false;
            return;
        }
    }
    const float d = clip[3] == 0.0f ? 1.0f : 1.0f / clip[3];
    const float ndc[3] = {clip[0] * d, clip[1] * d, clip[2] * d};
    // _mesa_get_viewport_xform: half sizes in float, the depth terms in double rounded to float.
    const Viewport& vp = c->st.raster.viewport;
    const float half_w = 0.5f * static_cast<float>(vp.width), half_h = 0.5f * static_cast<float>(vp.height);
    const double n = vp.near_z, f = vp.far_z;
    const float scale[3] = {half_w, half_h, static_cast<float>(0.5 * (f - n))};
    const float translate[3] = {half_w + static_cast<float>(vp.x), half_h + static_cast<float>(vp.y),
                                static_cast<float>(0.5 * (n + f))};
    for (int k = 0; k < 3; ++k) rp.position[k] = ndc[k] * scale[k] + translate[k];
    rp.position[3] = clip[3];
    rp.distance = std::sqrt(eye[0] * eye[0] + eye[1] * eye[1] + eye[2] * eye[2]);
    const LightingState& l = c->st.lighting;
    if (l.enabled) {
        // Eye or object space (Mesa's _NeedEyeCoords), measured bit for bit on both drivers: eye space with a
        // positional light, a spot light, a local viewer, separate specular, or a modelview that does not preserve
        // lengths; else object space (the lights through the modelview's inverse, the normal as given). Each rule
        // was needed: without the spot and separate-specular terms, 10 of 200 random lit states differed by ulps.
        bool eye_coords = l.model.local_viewer || l.model.separate_specular || !mv.length_preserving();
        for (const Light& light : l.lights)
            if (light.enabled && (light.position_eye.w != 0.0f || light.spot_cutoff != 180.0f)) eye_coords = true;
        const float* obj_normal = &c->st.current_normal[0];
        const Vec3 eye_normal = transform_normal(mv.inv.data(), obj_normal);
        shade_raster_pos(l, mv, eye_coords, obj, eye_coords ? eye_normal.data() : obj_normal, rp.color,
                         rp.secondary_color);
    } else {
        rp.color = c->st.current_color;
        rp.secondary_color = {0, 0, 0, 1}; // the current secondary colour (not modelled: its initial value)
    }
    rp.texcoord = c->current_texcoord;
    rp.valid = true;
}

// window_pos3f (rastpos.c): the position as given, z clamped to [0,1] and mapped into the depth range, the current
// colour clamped.
void window_pos(osmesa_context* c, float x, float y, float z) {
    RasterPosState& rp = c->st.raster_pos;
    flush_current(c);
    const Viewport& vp = c->st.raster.viewport;
    rp.position = {x, y, clamp01(z) * (vp.far_z - vp.near_z) + vp.near_z, 1.0f};
    rp.valid = true;
    rp.distance = 0.0f;
    const glm::vec4& cc = c->st.current_color;
    rp.color = {clamp01(cc[0]), clamp01(cc[1]), clamp01(cc[2]), clamp01(cc[3])};
    rp.secondary_color = {0, 0, 0, 1};
    rp.texcoord = c->current_texcoord;
}

// A valid format and type of glDrawPixels that the shim does not draw: reported once per pair, as the stubs do.
void report_unmodelled(GLenum format, GLenum type) {
    static std::mutex m;
    static std::set<std::pair<GLenum, GLenum>> reported;
    const std::lock_guard<std::mutex> lock(m);
    if (!reported.insert({format, type}).second) return;
    std::fprintf(stderr, "ffshim: glDrawPixels(format 0x%04X, type 0x%04X) is not implemented; the frame may differ "
                 "from Mesa's\n", format, type);
}

bool is_pixel_format(GLenum f) {
    switch (f) {
    case GL_COLOR_INDEX: case GL_STENCIL_INDEX: case GL_DEPTH_COMPONENT: case GL_RED: case GL_GREEN: case GL_BLUE:
    case GL_ALPHA: case GL_RGB: case GL_RGBA: case GL_LUMINANCE: case GL_LUMINANCE_ALPHA: case GL_BGR: case GL_BGRA:
    case kAbgr:
        return true;
    default: return false;
    }
}

bool is_pixel_type(GLenum t) {
    switch (t) {
    case GL_BITMAP: case GL_UNSIGNED_BYTE: case GL_BYTE: case GL_UNSIGNED_SHORT: case GL_SHORT: case GL_UNSIGNED_INT:
    case GL_INT: case GL_FLOAT: case GL_UNSIGNED_BYTE_3_3_2: case GL_UNSIGNED_BYTE_2_3_3_REV:
    case GL_UNSIGNED_SHORT_5_6_5: case GL_UNSIGNED_SHORT_5_6_5_REV: case GL_UNSIGNED_SHORT_4_4_4_4:
    case GL_UNSIGNED_SHORT_4_4_4_4_REV: case GL_UNSIGNED_SHORT_5_5_5_1: case GL_UNSIGNED_SHORT_1_5_5_5_REV:
    case GL_UNSIGNED_INT_8_8_8_8: case GL_UNSIGNED_INT_8_8_8_8_REV: case GL_UNSIGNED_INT_10_10_10_2:
    case GL_UNSIGNED_INT_2_10_10_10_REV:
        return true;
    default: return false;
    }
}

// The bytes of one row of an unpacked image: GL_UNPACK_ALIGNMENT's padding (row length and skips are not modelled:
// glPixelStorei refuses them).
std::size_t unpack_row_bytes(std::size_t bytes, int alignment) {
    const std::size_t a = static_cast<std::size_t>(alignment);
    return (bytes + a - 1) / a * a;
}

} // namespace

PixelLayout pixel_layout(GLenum format) {
    switch (format) {
    case GL_RGBA: return {4, {0, 1, 2, 3}};
    case GL_RGB: return {3, {0, 1, 2, 3}};
    case GL_LUMINANCE: return {1, {0, 1, 2, 3}};
    case GL_BGRA: return {4, {2, 1, 0, 3}};
    case GL_BGR: return {3, {2, 1, 0, 3}};
    case kAbgr: return {4, {3, 2, 1, 0}};
    default: return {};
    }
}

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

void RasterPos4f(GLfloat x, GLfloat y, GLfloat z, GLfloat w) {
    FF_CTX();
    FF_SAVE(RasterPos4f(x, y, z, w));
    FF_OUTSIDE_BEGIN_END();
    raster_pos(c, {x, y, z, w});
}
void RasterPos2f(GLfloat x, GLfloat y) { RasterPos4f(x, y, 0.0f, 1.0f); }
void RasterPos3f(GLfloat x, GLfloat y, GLfloat z) { RasterPos4f(x, y, z, 1.0f); }
void RasterPos2fv(const GLfloat* v) { RasterPos4f(v[0], v[1], 0.0f, 1.0f); }
void RasterPos3fv(const GLfloat* v) { RasterPos4f(v[0], v[1], v[2], 1.0f); }
void RasterPos4fv(const GLfloat* v) { RasterPos4f(v[0], v[1], v[2], v[3]); }
// The double, int and short forms convert each coordinate to float first (rastpos.c's rasterpos()).
void RasterPos2d(GLdouble x, GLdouble y) { RasterPos4f(GLfloat(x), GLfloat(y), 0.0f, 1.0f); }
void RasterPos3d(GLdouble x, GLdouble y, GLdouble z) { RasterPos4f(GLfloat(x), GLfloat(y), GLfloat(z), 1.0f); }
void RasterPos4d(GLdouble x, GLdouble y, GLdouble z, GLdouble w) {
    RasterPos4f(GLfloat(x), GLfloat(y), GLfloat(z), GLfloat(w));
}
void RasterPos2dv(const GLdouble* v) { RasterPos2d(v[0], v[1]); }
void RasterPos3dv(const GLdouble* v) { RasterPos3d(v[0], v[1], v[2]); }
void RasterPos4dv(const GLdouble* v) { RasterPos4d(v[0], v[1], v[2], v[3]); }
void RasterPos2i(GLint x, GLint y) { RasterPos4f(GLfloat(x), GLfloat(y), 0.0f, 1.0f); }
void RasterPos3i(GLint x, GLint y, GLint z) { RasterPos4f(GLfloat(x), GLfloat(y), GLfloat(z), 1.0f); }
void RasterPos4i(GLint x, GLint y, GLint z, GLint w) { RasterPos4f(GLfloat(x), GLfloat(y), GLfloat(z), GLfloat(w)); }
void RasterPos2iv(const GLint* v) { RasterPos2i(v[0], v[1]); }
void RasterPos3iv(const GLint* v) { RasterPos3i(v[0], v[1], v[2]); }
void RasterPos4iv(const GLint* v) { RasterPos4i(v[0], v[1], v[2], v[3]); }
void RasterPos2s(GLshort x, GLshort y) { RasterPos2i(x, y); }
void RasterPos3s(GLshort x, GLshort y, GLshort z) { RasterPos3i(x, y, z); }
void RasterPos4s(GLshort x, GLshort y, GLshort z, GLshort w) { RasterPos4i(x, y, z, w); }
void RasterPos2sv(const GLshort* v) { RasterPos2i(v[0], v[1]); }
void RasterPos3sv(const GLshort* v) { RasterPos3i(v[0], v[1], v[2]); }
void RasterPos4sv(const GLshort* v) { RasterPos4i(v[0], v[1], v[2], v[3]); }

void WindowPos3f(GLfloat x, GLfloat y, GLfloat z) {
    FF_CTX();
    FF_SAVE(WindowPos3f(x, y, z));
    FF_OUTSIDE_BEGIN_END();
    window_pos(c, x, y, z);
}
void WindowPos2f(GLfloat x, GLfloat y) { WindowPos3f(x, y, 0.0f); }
void WindowPos2fv(const GLfloat* v) { WindowPos3f(v[0], v[1], 0.0f); }
void WindowPos3fv(const GLfloat* v) { WindowPos3f(v[0], v[1], v[2]); }
void WindowPos2d(GLdouble x, GLdouble y) { WindowPos3f(GLfloat(x), GLfloat(y), 0.0f); }
void WindowPos3d(GLdouble x, GLdouble y, GLdouble z) { WindowPos3f(GLfloat(x), GLfloat(y), GLfloat(z)); }
void WindowPos2dv(const GLdouble* v) { WindowPos2d(v[0], v[1]); }
void WindowPos3dv(const GLdouble* v) { WindowPos3d(v[0], v[1], v[2]); }
void WindowPos2i(GLint x, GLint y) { WindowPos3f(GLfloat(x), GLfloat(y), 0.0f); }
void WindowPos3i(GLint x, GLint y, GLint z) { WindowPos3f(GLfloat(x), GLfloat(y), GLfloat(z)); }
void WindowPos2iv(const GLint* v) { WindowPos2i(v[0], v[1]); }
void WindowPos3iv(const GLint* v) { WindowPos3i(v[0], v[1], v[2]); }
void WindowPos2s(GLshort x, GLshort y) { WindowPos2i(x, y); }
void WindowPos3s(GLshort x, GLshort y, GLshort z) { WindowPos3i(x, y, z); }
void WindowPos2sv(const GLshort* v) { WindowPos2i(v[0], v[1]); }
void WindowPos3sv(const GLshort* v) { WindowPos3i(v[0], v[1], v[2]); }

// _mesa_Bitmap (drawpix.c) and st_Bitmap: the window position floor(raster + 0.0001 - origin) in float, the raster
// colour where a bit is set (the first row the bottom one, each row's most significant bit first, rows padded to
// GL_UNPACK_ALIGNMENT), then the raster position moves by (xmove, ymove). An invalid raster position draws and
// moves nothing.
void Bitmap(GLsizei width, GLsizei height, GLfloat xorig, GLfloat yorig, GLfloat xmove, GLfloat ymove,
            const GLubyte* bitmap) {
    FF_CTX();
    if (c->lists.compiling) {
        // save_Bitmap keeps a copy of the image, unpacked as at the call.
        std::vector<GLubyte> copy;
        if (bitmap && width > 0 && height > 0)
            copy.assign(bitmap, bitmap + unpack_row_bytes((static_cast<std::size_t>(width) + 7) / 8,
                                                          c->unpack_alignment) * static_cast<std::size_t>(height));
        const int alignment = c->unpack_alignment;
        const bool compile_only = record(c, [=]() {
            osmesa_context* cc = current();
            const int saved = cc->unpack_alignment;
            cc->unpack_alignment = alignment;
            Bitmap(width, height, xorig, yorig, xmove, ymove, copy.empty() ? nullptr : copy.data());
            cc->unpack_alignment = saved;
        });
        if (compile_only) return;
    }
    FF_OUTSIDE_BEGIN_END();
    if (width < 0 || height < 0) FF_ERROR(GL_INVALID_VALUE);
    RasterPosState& rp = c->st.raster_pos;
    if (!rp.valid) return;
    analyse_modelview(c); // _mesa_Bitmap validates the state (_mesa_update_state): the modelview is analysed
    if (c->render.mode == GL_RENDER && bitmap && width > 0 && height > 0) {
        const float epsilon = 0.0001f;
        const int x = static_cast<int>(std::floor(rp.position[0] + epsilon - xorig));
        const int y = static_cast<int>(std::floor(rp.position[1] + epsilon - yorig));
        const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
        const std::size_t stride = unpack_row_bytes((w + 7) / 8, c->unpack_alignment);
        std::vector<std::uint8_t> mask(w * h);
        for (std::size_t j = 0; j < h; ++j)
            for (std::size_t i = 0; i < w; ++i) mask[j * w + i] = (bitmap[j * stride + i / 8] >> (7 - i % 8)) & 1u;
        const std::vector<glm::vec4> colors(w * h, rp.color);
        ffshim::draw_pixel_rect(c->fb, x, y, width, height, rp.position[2], colors, mask, c->st.raster,
                                c->arithmetic);
        c->drawn_since_clear = true;
    }
    rp.position[0] = rp.position[0] + xmove;
    rp.position[1] = rp.position[1] + ymove;
}

// _mesa_DrawPixels and st_DrawPixels for GL_RGB, GL_RGBA, GL_LUMINANCE, GL_BGR, GL_BGRA and GL_ABGR_EXT of
// GL_UNSIGNED_BYTE or GL_FLOAT (the last three as their components reordered to RGBA, bit for bit on both drivers:
// docs/mesa-facts.md, "Raster position, bitmaps and pixel rectangles"): the image
// as a texture drawn at the rounded raster position (util_iround: half away from zero), one texel per pixel (pixel
// zoom 1), at the raster position's depth. Other valid formats and types: reported, GL_INVALID_OPERATION.
void DrawPixels(GLsizei width, GLsizei height, GLenum format, GLenum type, const GLvoid* pixels) {
    FF_CTX();
    const PixelLayout layout = pixel_layout(format);
    const int comps = layout.components;
    const std::size_t texel = type == GL_FLOAT ? 4 : 1;
    const auto row_bytes = [&](int alignment) {
        return unpack_row_bytes(static_cast<std::size_t>(width) * static_cast<std::size_t>(comps) * texel, alignment);
    };
    if (c->lists.compiling) {
        // save_DrawPixels keeps a copy of the image.
        std::vector<std::uint8_t> copy;
        const bool modelled = comps && (type == GL_UNSIGNED_BYTE || type == GL_FLOAT);
        if (modelled && pixels && width > 0 && height > 0) {
            const auto* p = static_cast<const std::uint8_t*>(pixels);
            copy.assign(p, p + row_bytes(c->unpack_alignment) * static_cast<std::size_t>(height));
        }
        const int alignment = c->unpack_alignment;
        const bool compile_only = record(c, [=]() {
            osmesa_context* cc = current();
            const int saved = cc->unpack_alignment;
            cc->unpack_alignment = alignment;
            DrawPixels(width, height, format, type, copy.empty() ? pixels : copy.data());
            cc->unpack_alignment = saved;
        });
        if (compile_only) return;
    }
    FF_OUTSIDE_BEGIN_END();
    if (width < 0 || height < 0) FF_ERROR(GL_INVALID_VALUE);
    analyse_modelview(c); // _mesa_DrawPixels validates the state (_mesa_update_state): the modelview is analysed
    if (!is_pixel_format(format) || !is_pixel_type(type)) FF_ERROR(GL_INVALID_ENUM);
    if (!comps || (type != GL_UNSIGNED_BYTE && type != GL_FLOAT)) {
        report_unmodelled(format, type);
        FF_ERROR(GL_INVALID_OPERATION);
    }
    const RasterPosState& rp = c->st.raster_pos;
    if (!rp.valid || c->render.mode != GL_RENDER || width == 0 || height == 0 || !pixels) return;
    const auto iround = [](float f) { return static_cast<int>(f >= 0.0f ? f + 0.5f : f - 0.5f); };
    const int x = iround(rp.position[0]), y = iround(rp.position[1]);
    const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
    const std::size_t stride = row_bytes(c->unpack_alignment);
    std::vector<glm::vec4> colors(w * h);
    const auto* base = static_cast<const std::uint8_t*>(pixels);
    for (std::size_t j = 0; j < h; ++j) {
        const std::uint8_t* row = base + j * stride;
        for (std::size_t i = 0; i < w; ++i) {
            float v[4] = {0, 0, 0, 1};
            for (int k = 0; k < comps; ++k) {
                const std::size_t at = (i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(k)) * texel;
                float& channel = v[layout.channel[static_cast<std::size_t>(k)]];
                if (type == GL_FLOAT) std::memcpy(&channel, row + at, 4);
                else channel = static_cast<float>(row[at]) * (1.0f / 255.0f); // ubyte_to_float
            }
            if (comps == 1) v[1] = v[2] = v[0];
            colors[j * w + i] = {v[0], v[1], v[2], v[3]};
        }
    }
    ffshim::draw_pixel_rect(c->fb, x, y, width, height, rp.position[2], colors, {}, c->st.raster, c->arithmetic);
    c->drawn_since_clear = true;
}

} // namespace ffshim::gl

namespace ffshim::api {

bool raster_pos_query(const osmesa_context* c, GLenum pname, std::vector<double>& v) {
    const RasterPosState& rp = c->st.raster_pos;
    switch (pname) {
    case GL_CURRENT_RASTER_POSITION: v.assign(&rp.position[0], &rp.position[0] + 4); return true;
    case GL_CURRENT_RASTER_COLOR: v.assign(&rp.color[0], &rp.color[0] + 4); return true;
    case GL_CURRENT_RASTER_SECONDARY_COLOR: v.assign(&rp.secondary_color[0], &rp.secondary_color[0] + 4); return true;
    case GL_CURRENT_RASTER_TEXTURE_COORDS: v.assign(&rp.texcoord[0], &rp.texcoord[0] + 4); return true;
    case GL_CURRENT_RASTER_DISTANCE: v = {rp.distance}; return true;
    case GL_CURRENT_RASTER_POSITION_VALID: v = {rp.valid ? 1.0 : 0.0}; return true;
    case GL_UNPACK_ALIGNMENT: v = {double(c->unpack_alignment)}; return true;
    default: return false;
    }
}

} // namespace ffshim::api
