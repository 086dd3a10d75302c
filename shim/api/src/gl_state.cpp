// Enables, raster and fragment state, the attribute stack, errors and queries.
#include "gl_common.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ffshim::api {

namespace {

bool valid_func(GLenum f) { return f >= GL_NEVER && f <= GL_ALWAYS; }

bool valid_stencil_op(GLenum op) {
    switch (op) {
    case GL_KEEP: case GL_ZERO: case GL_REPLACE: case GL_INCR: case GL_DECR: case GL_INVERT:
    case GL_INCR_WRAP: case GL_DECR_WRAP: return true;
    default: return false;
    }
}

// The boolean behind an enable cap, or nullptr for a cap the shim does not know.
bool* cap_flag(osmesa_context* c, GLenum cap) {
    AttribState& s = c->st;
    if (cap >= GL_LIGHT0 && cap <= GL_LIGHT7) return &s.lighting.lights[cap - GL_LIGHT0].enabled;
    // Issue 17: user clip planes.
    if (cap >= GL_CLIP_PLANE0 && cap < GL_CLIP_PLANE0 + kMaxUserClipPlanes) return &s.clip_planes.enabled[cap - GL_CLIP_PLANE0];
    // Issue 17: the scissor test.
    if (cap == GL_SCISSOR_TEST) return &s.raster.scissor.enabled;
    // Issue 17: fog.
    if (cap == GL_FOG) return &s.raster.fog.enabled;
    // Issue 17: the alpha test and polygon stipple.
    if (cap == GL_ALPHA_TEST) return &s.raster.alpha_test.enabled;
    if (cap == GL_POLYGON_STIPPLE) return &s.raster.polygon_stipple;
    // Issue 17: polygon offset.
    if (cap == GL_POLYGON_OFFSET_FILL) return &s.raster.offset_fill;
    if (cap == GL_POLYGON_OFFSET_LINE) return &s.raster.offset_line;
    if (cap == GL_POLYGON_OFFSET_POINT) return &s.raster.offset_point;
    // Issue 17: blending.
    if (cap == GL_BLEND) return &s.raster.blend.enabled;
    // Issue 19: texturing.
    if (bool* f = texture_cap(c, cap)) return f;
    switch (cap) {
    case GL_LIGHTING: return &s.lighting.enabled;
    case GL_NORMALIZE: return &s.lighting.normalize;
    case GL_RESCALE_NORMAL: return &s.lighting.rescale_normal;
    case GL_COLOR_MATERIAL: return &s.lighting.color_material;
    case GL_DEPTH_TEST: return &s.raster.depth.enabled;
    case GL_STENCIL_TEST: return &s.raster.stencil.enabled;
    case GL_CULL_FACE: return &s.raster.cull;
    case GL_DITHER: return &s.dither;
    case GL_AUTO_NORMAL: return &s.auto_normal;
    // Lines and points (issue 17)
    case GL_LINE_STIPPLE: return &s.raster.line_stipple;
    default: return eval_cap(c, cap); // evaluators: GL_MAP1_* / GL_MAP2_* (gl_eval.cpp), else nullptr
    }
}

void set_cap(GLenum cap, bool on) {
    FF_CTX();
    FF_SAVE(set_cap(cap, on));
    FF_OUTSIDE_BEGIN_END();
    bool* f = cap_flag(c, cap);
    if (!f) FF_ERROR(GL_INVALID_ENUM);
    if (*f == on) return;
    *f = on;
    // Mesa's profiles keep the terms glMaterial stated since the last draw (Mesa 22.3 applies them after the enable's
    // copy); shim:spec follows the GL text: the enable copies the current colour into every tracked term.
    if (cap == GL_COLOR_MATERIAL && on)
        update_color_material(c, /*keep_pending=*/c->arithmetic.profile != ffshim::Profile::spec);
    c->vertex_dirty = true;
}

void restore(osmesa_context* c, GLbitfield mask, const AttribState& s) {
    AttribState& d = c->st;
    // GL_CURRENT_BIT: Mesa 22.3's vbo holds a glColor/glNormal issued outside glBegin/glEnd in its
    // vertex store until the next flush, and that flush lands after glPopAttrib's restore: such a value
    // survives the pop (it reads back, and draws, as last set). Values that glEnd already flushed into
    // ctx->Current are restored like the rest (measured: a colour set inside glBegin/glEnd, then
    // glFinish and glPopAttrib, draws and reads back as the pushed colour).
    if (mask & GL_CURRENT_BIT) {
        if (!c->current_color_pending) d.current_color = s.current_color;
        if (!c->current_normal_pending) d.current_normal = s.current_normal;
    }
    // The GL text has GL_LIGHTi's enables in the enable group as well as the lighting group; Mesa 22.3's pop of
    // GL_ENABLE_BIT leaves them as they are (its enable group has no light enables; test_shim_attrib measures it).
    // shim:spec follows the GL text.
    const bool light_enables = (mask & GL_LIGHTING_BIT) ||
                               ((mask & GL_ENABLE_BIT) && c->arithmetic.profile == ffshim::Profile::spec);
    if (mask & (GL_ENABLE_BIT | GL_LIGHTING_BIT)) {
        d.lighting.enabled = s.lighting.enabled;
        d.lighting.color_material = s.lighting.color_material;
    }
    if (light_enables)
        for (int i = 0; i < 8; ++i) d.lighting.lights[i].enabled = s.lighting.lights[i].enabled;
    if (mask & (GL_ENABLE_BIT | GL_TRANSFORM_BIT)) {
        d.lighting.normalize = s.lighting.normalize;
        d.lighting.rescale_normal = s.lighting.rescale_normal;
    }
    if (mask & (GL_ENABLE_BIT | GL_DEPTH_BUFFER_BIT)) d.raster.depth.enabled = s.raster.depth.enabled;
    if (mask & (GL_ENABLE_BIT | GL_STENCIL_BUFFER_BIT)) d.raster.stencil.enabled = s.raster.stencil.enabled;
    if (mask & (GL_ENABLE_BIT | GL_POLYGON_BIT)) d.raster.cull = s.raster.cull;
    if (mask & (GL_ENABLE_BIT | GL_COLOR_BUFFER_BIT)) d.dither = s.dither;
    if (mask & (GL_ENABLE_BIT | GL_EVAL_BIT)) d.auto_normal = s.auto_normal;
    // evaluators: the map enables (GL_ENABLE_BIT and GL_EVAL_BIT), the grids (GL_EVAL_BIT)
    if (mask & (GL_ENABLE_BIT | GL_EVAL_BIT)) d.eval.map1 = s.eval.map1, d.eval.map2 = s.eval.map2;
    if (mask & GL_EVAL_BIT) d.eval.grid1 = s.eval.grid1, d.eval.grid2 = s.eval.grid2;
    if (mask & GL_LIGHTING_BIT) {
        const bool enabled[9] = {d.lighting.enabled, d.lighting.lights[0].enabled, d.lighting.lights[1].enabled,
                                 d.lighting.lights[2].enabled, d.lighting.lights[3].enabled,
                                 d.lighting.lights[4].enabled, d.lighting.lights[5].enabled,
                                 d.lighting.lights[6].enabled, d.lighting.lights[7].enabled};
        const bool norm = d.lighting.normalize, rescale = d.lighting.rescale_normal;
        d.lighting = s.lighting;
        d.lighting.normalize = norm;
        d.lighting.rescale_normal = rescale;
        d.lighting.enabled = enabled[0];
        for (int i = 0; i < 8; ++i) d.lighting.lights[i].enabled = enabled[i + 1];
        d.shade_model = s.shade_model;
    }
    if (mask & GL_POLYGON_BIT) {
        d.raster.cull_face = s.raster.cull_face;
        d.raster.front_face = s.raster.front_face;
    }
    if (mask & GL_DEPTH_BUFFER_BIT) {
        d.raster.depth.func = s.raster.depth.func;
        d.raster.depth.write = s.raster.depth.write;
        d.clear.depth = s.clear.depth;
    }
    if (mask & GL_STENCIL_BUFFER_BIT) {
        const bool en = d.raster.stencil.enabled;
        d.raster.stencil = s.raster.stencil;
        d.raster.stencil.enabled = en;
        d.clear.stencil = s.clear.stencil;
    }
    if (mask & GL_VIEWPORT_BIT) d.raster.viewport = s.raster.viewport;
    // Lines and points (issue 17)
    if (mask & (GL_ENABLE_BIT | GL_LINE_BIT)) d.raster.line_stipple = s.raster.line_stipple;
    if (mask & GL_LINE_BIT) {
        d.raster.line_width = s.raster.line_width;
        d.raster.stipple_factor = s.raster.stipple_factor;
        d.raster.stipple_pattern = s.raster.stipple_pattern;
    }
    if (mask & GL_POINT_BIT) d.raster.point_size = s.raster.point_size;
    if (mask & GL_TRANSFORM_BIT) d.matrix_mode = s.matrix_mode;
    if (mask & GL_COLOR_BUFFER_BIT) {
        std::copy(std::begin(s.clear.color), std::end(s.clear.color), std::begin(d.clear.color));
        std::copy(std::begin(s.raster.color_write), std::end(s.raster.color_write), std::begin(d.raster.color_write));
    }
    // Issue 17, clip planes: GL_ENABLE_BIT and GL_TRANSFORM_BIT hold the enables, GL_TRANSFORM_BIT the eye planes.
    if (mask & (GL_ENABLE_BIT | GL_TRANSFORM_BIT))
        std::copy(std::begin(s.clip_planes.enabled), std::end(s.clip_planes.enabled), std::begin(d.clip_planes.enabled));
    if (mask & GL_TRANSFORM_BIT)
        std::copy(std::begin(s.clip_planes.eye), std::end(s.clip_planes.eye), std::begin(d.clip_planes.eye));
    // Issue 17, scissor: GL_ENABLE_BIT and GL_SCISSOR_BIT hold the enable, GL_SCISSOR_BIT the box.
    if (mask & (GL_ENABLE_BIT | GL_SCISSOR_BIT)) d.raster.scissor.enabled = s.raster.scissor.enabled;
    // Issue 17, polygon mode and offset (attrib.c): the offset enables in GL_ENABLE_BIT and GL_POLYGON_BIT; the modes,
    // factor and units in GL_POLYGON_BIT.
    if (mask & (GL_ENABLE_BIT | GL_POLYGON_BIT)) {
        d.raster.offset_fill = s.raster.offset_fill;
        d.raster.offset_line = s.raster.offset_line;
        d.raster.offset_point = s.raster.offset_point;
    }
    if (mask & GL_POLYGON_BIT) {
        d.raster.polygon_front = s.raster.polygon_front;
        d.raster.polygon_back = s.raster.polygon_back;
        d.raster.offset_factor = s.raster.offset_factor;
        d.raster.offset_units = s.raster.offset_units;
    }
    if (mask & GL_SCISSOR_BIT) {
        const bool enabled = d.raster.scissor.enabled;
        d.raster.scissor = s.raster.scissor;
        d.raster.scissor.enabled = enabled;
    }
    // GL_LIST_BIT: the display-list base (glListBase), which text drawing sets around glCallLists.
    if (mask & GL_LIST_BIT) d.list_base = s.list_base;
    // Issue 17, raster position: GL_CURRENT_BIT holds it (attrib.c copies the whole gl_current_attrib).
    if (mask & GL_CURRENT_BIT) d.raster_pos = s.raster_pos;
    // Issue 17, fog: GL_ENABLE_BIT and GL_FOG_BIT hold the enable, GL_FOG_BIT the rest (attrib.c), GL_HINT_BIT the hint.
    if (mask & (GL_ENABLE_BIT | GL_FOG_BIT)) d.raster.fog.enabled = s.raster.fog.enabled;
    if (mask & GL_FOG_BIT) {
        const bool enabled = d.raster.fog.enabled;
        d.raster.fog = s.raster.fog;
        d.raster.fog.enabled = enabled;
    }
    if (mask & GL_HINT_BIT) d.fog_hint = s.fog_hint;
    // Issue 17, alpha test and polygon stipple (Mesa 22.3's attrib.c): GL_ENABLE_BIT and GL_COLOR_BUFFER_BIT hold
    // the alpha test's enable, GL_COLOR_BUFFER_BIT its function and ref; GL_ENABLE_BIT and GL_POLYGON_BIT the
    // stipple's enable, GL_POLYGON_STIPPLE_BIT its pattern.
    if (mask & (GL_ENABLE_BIT | GL_COLOR_BUFFER_BIT)) d.raster.alpha_test.enabled = s.raster.alpha_test.enabled;
    if (mask & GL_COLOR_BUFFER_BIT) {
        d.raster.alpha_test.func = s.raster.alpha_test.func;
        d.raster.alpha_test.ref = s.raster.alpha_test.ref;
    }
    if (mask & (GL_ENABLE_BIT | GL_POLYGON_BIT)) d.raster.polygon_stipple = s.raster.polygon_stipple;
    if (mask & GL_POLYGON_STIPPLE_BIT)
        std::copy(std::begin(s.raster.stipple_rows), std::end(s.raster.stipple_rows), std::begin(d.raster.stipple_rows));
    // Issue 17, blending: GL_ENABLE_BIT and GL_COLOR_BUFFER_BIT hold GL_BLEND, GL_COLOR_BUFFER_BIT the factors,
    // equations and colour (Mesa's attrib.c).
    if (mask & (GL_ENABLE_BIT | GL_COLOR_BUFFER_BIT)) d.raster.blend.enabled = s.raster.blend.enabled;
    if (mask & GL_COLOR_BUFFER_BIT) {
        const bool enabled = d.raster.blend.enabled;
        d.raster.blend = s.raster.blend;
        d.raster.blend.enabled = enabled;
    }
    // Issue 19, texturing (attrib.c): GL_ENABLE_BIT and GL_TEXTURE_BIT hold the enables (GL_TEXTURE_2D, the texture
    // generation of s, t, r, q), GL_TEXTURE_BIT the binding, the environment and the generation modes and planes.
    if (mask & (GL_ENABLE_BIT | GL_TEXTURE_BIT)) {
        d.texture.enabled_2d = s.texture.enabled_2d;
        for (std::size_t k = 0; k < 4; ++k) d.texture.gen[k].enabled = s.texture.gen[k].enabled;
    }
    if (mask & GL_TEXTURE_BIT) {
        const TextureUnitState now = d.texture;
        d.texture = s.texture;
        d.texture.enabled_2d = now.enabled_2d;
        for (std::size_t k = 0; k < 4; ++k) d.texture.gen[k].enabled = now.gen[k].enabled;
        // A binding whose texture was deleted since the push restores to the default texture.
        if (d.texture.binding_2d != 0 && !c->textures.count(d.texture.binding_2d)) d.texture.binding_2d = 0;
        restore_texture_parameters(c, s.texture);
    }
    c->vertex_dirty = true;
}

enum class Kind { integer, floating, boolean, color };

// The values of a glGet pname; false for an unknown pname.
bool query(osmesa_context* c, GLenum pname, std::vector<double>& v, Kind& kind) {
    const AttribState& s = c->st;
    kind = Kind::integer;
    auto mat = [&](const glm::mat4& m) {
        kind = Kind::floating;
        const float* p = &m[0][0];
        v.assign(p, p + 16);
    };
    const bool float_fb = c->fb.format() == ColorFormat::rgba32f;
    if (bool* f = cap_flag(c, pname)) {
        kind = Kind::boolean;
        v = {*f ? 1.0 : 0.0};
        return true;
    }
    switch (pname) {
    case GL_RED_BITS: case GL_GREEN_BITS: case GL_BLUE_BITS: case GL_ALPHA_BITS:
        v = {float_fb ? 32.0 : 8.0}; return true;
    case GL_DEPTH_BITS: v = {double(c->depth_bits)}; return true; // 0, 16 or 24 (OSMesaCreateContextAttribs)
    case GL_STENCIL_BITS: v = {double(c->stencil_bits)}; return true; // 0 or 8
    case GL_ACCUM_RED_BITS: case GL_ACCUM_GREEN_BITS: case GL_ACCUM_BLUE_BITS: case GL_ACCUM_ALPHA_BITS:
        v = {double(c->accum_bits)}; return true; // 0 or 16, as Mesa's; the buffer itself is not modelled
    case GL_MODELVIEW_MATRIX: mat(c->stacks[0].back()); return true;
    case GL_PROJECTION_MATRIX: mat(c->stacks[1].back()); return true;
    case GL_TEXTURE_MATRIX: mat(c->stacks[2].back()); return true;
    // ARB_transpose_matrix (GL 1.3); Mesa 22.3 has no GL_TRANSPOSE_COLOR_MATRIX (GL_INVALID_ENUM).
    case GL_TRANSPOSE_MODELVIEW_MATRIX: mat(glm::transpose(c->stacks[0].back())); return true;
    case GL_TRANSPOSE_PROJECTION_MATRIX: mat(glm::transpose(c->stacks[1].back())); return true;
    case GL_TRANSPOSE_TEXTURE_MATRIX: mat(glm::transpose(c->stacks[2].back())); return true;
    // NV_light_max_exponent: Mesa's limits of glMaterial's shininess and glLight's spot exponent (floats).
    case GL_MAX_SHININESS_NV: case GL_MAX_SPOT_EXPONENT_NV: kind = Kind::floating; v = {128.0}; return true;
    case GL_MODELVIEW_STACK_DEPTH: v = {double(c->stacks[0].size())}; return true;
    case GL_PROJECTION_STACK_DEPTH: v = {double(c->stacks[1].size())}; return true;
    case GL_TEXTURE_STACK_DEPTH: v = {double(c->stacks[2].size())}; return true;
    case GL_MAX_MODELVIEW_STACK_DEPTH: v = {double(kMaxModelviewDepth)}; return true;
    case GL_MAX_PROJECTION_STACK_DEPTH: v = {double(kMaxProjectionDepth)}; return true;
    case GL_MAX_TEXTURE_STACK_DEPTH: v = {double(kMaxTextureDepth)}; return true;
    case GL_MAX_ATTRIB_STACK_DEPTH: v = {double(kMaxAttribDepth)}; return true;
    case GL_ATTRIB_STACK_DEPTH: v = {double(c->attrib_stack.size())}; return true;
    case GL_MAX_LIST_NESTING: v = {double(kMaxListNesting)}; return true;
    case GL_MAX_LIGHTS: v = {8.0}; return true;
    case GL_MAX_ELEMENTS_VERTICES: case GL_MAX_ELEMENTS_INDICES: v = {3000.0}; return true; // both drivers' (measured)
    case GL_MAX_VIEWPORT_DIMS: v = {double(kMaxViewport), double(kMaxViewport)}; return true;
    case GL_MATRIX_MODE: v = {double(s.matrix_mode)}; return true;
    case GL_VIEWPORT:
        v = {double(s.raster.viewport.x), double(s.raster.viewport.y), double(s.raster.viewport.width),
             double(s.raster.viewport.height)};
        return true;
    case GL_DEPTH_RANGE:
        kind = Kind::color;
        v = {s.raster.viewport.near_z, s.raster.viewport.far_z};
        return true;
    case GL_SHADE_MODEL: v = {double(s.shade_model)}; return true;
    // Lines and points (issue 17)
    case GL_LINE_WIDTH: kind = Kind::floating; v = {s.raster.line_width}; return true;
    case GL_POINT_SIZE: kind = Kind::floating; v = {s.raster.point_size}; return true;
    case GL_LINE_STIPPLE_PATTERN: v = {double(s.raster.stipple_pattern)}; return true;
    case GL_LINE_STIPPLE_REPEAT: v = {double(s.raster.stipple_factor)}; return true;
    case GL_FRONT_FACE: v = {double(s.raster.front_face)}; return true;
    // Issue 17: polygon mode and offset
    case GL_POLYGON_MODE: v = {double(s.raster.polygon_front), double(s.raster.polygon_back)}; return true;
    case GL_POLYGON_OFFSET_FACTOR: kind = Kind::floating; v = {s.raster.offset_factor}; return true;
    case GL_POLYGON_OFFSET_UNITS: kind = Kind::floating; v = {s.raster.offset_units}; return true;
    case GL_CULL_FACE_MODE: v = {double(s.raster.cull_face)}; return true;
    case GL_DEPTH_FUNC: v = {double(s.raster.depth.func)}; return true;
    case GL_DEPTH_WRITEMASK: kind = Kind::boolean; v = {s.raster.depth.write ? 1.0 : 0.0}; return true;
    case GL_DEPTH_CLEAR_VALUE: kind = Kind::color; v = {s.clear.depth}; return true;
    case GL_COLOR_CLEAR_VALUE:
        kind = Kind::color;
        v.assign(std::begin(s.clear.color), std::end(s.clear.color));
        return true;
    case GL_COLOR_WRITEMASK:
        kind = Kind::boolean;
        for (bool b : s.raster.color_write) v.push_back(b ? 1.0 : 0.0);
        return true;
    case GL_STENCIL_CLEAR_VALUE: v = {double(s.clear.stencil)}; return true;
    case GL_STENCIL_FUNC: v = {double(s.raster.stencil.func)}; return true;
    case GL_STENCIL_REF: v = {double(s.raster.stencil.ref)}; return true;
    case GL_STENCIL_VALUE_MASK: v = {double(s.raster.stencil.value_mask & 0xffu)}; return true;
    case GL_STENCIL_WRITEMASK: v = {double(s.raster.stencil.write_mask & 0xffu)}; return true;
    case GL_STENCIL_FAIL: v = {double(s.raster.stencil.fail)}; return true;
    case GL_STENCIL_PASS_DEPTH_FAIL: v = {double(s.raster.stencil.depth_fail)}; return true;
    case GL_STENCIL_PASS_DEPTH_PASS: v = {double(s.raster.stencil.depth_pass)}; return true;
    case GL_CURRENT_COLOR:
        kind = Kind::color;
        v = {s.current_color.r, s.current_color.g, s.current_color.b, s.current_color.a};
        return true;
    case GL_CURRENT_NORMAL:
        kind = Kind::floating;
        v = {s.current_normal.x, s.current_normal.y, s.current_normal.z};
        return true;
    case GL_LIGHT_MODEL_AMBIENT: {
        kind = Kind::color;
        const auto& a = s.lighting.model.ambient;
        v = {a.r, a.g, a.b, a.a};
        return true;
    }
    case GL_LIGHT_MODEL_LOCAL_VIEWER: kind = Kind::boolean; v = {s.lighting.model.local_viewer ? 1.0 : 0.0}; return true;
    case GL_LIGHT_MODEL_TWO_SIDE: kind = Kind::boolean; v = {s.lighting.model.two_side ? 1.0 : 0.0}; return true;
    case GL_LIGHT_MODEL_COLOR_CONTROL:
        v = {double(s.lighting.model.separate_specular ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR)};
        return true;
    case GL_COLOR_MATERIAL_FACE: v = {double(s.lighting.color_material_face)}; return true;
    case GL_COLOR_MATERIAL_PARAMETER: v = {double(s.lighting.color_material_mode)}; return true;
    case GL_LIST_INDEX: v = {double(c->lists.compiling)}; return true;
    case GL_LIST_MODE: v = {double(c->lists.compiling ? c->lists.mode : 0)}; return true;
    case GL_LIST_BASE: v = {double(c->st.list_base)}; return true;
    case GL_PACK_ALIGNMENT: v = {double(c->pack_alignment)}; return true;
    case GL_VERTEX_ARRAY: kind = Kind::boolean; v = {c->vertex_array.enabled ? 1.0 : 0.0}; return true;
    case GL_NORMAL_ARRAY: kind = Kind::boolean; v = {c->normal_array.enabled ? 1.0 : 0.0}; return true;
    case GL_COLOR_ARRAY: kind = Kind::boolean; v = {c->color_array.enabled ? 1.0 : 0.0}; return true;
    case GL_TEXTURE_COORD_ARRAY: kind = Kind::boolean; v = {c->texcoord_array.enabled ? 1.0 : 0.0}; return true;
    // i17-exports: the current texture coordinate, the client arrays' layout and the client attribute stack.
    case GL_CURRENT_TEXTURE_COORDS:
        kind = Kind::floating;
        v = {c->current_texcoord.s, c->current_texcoord.t, c->current_texcoord.p, c->current_texcoord.q};
        return true;
    case GL_VERTEX_ARRAY_SIZE: v = {double(c->vertex_array.size)}; return true;
    case GL_VERTEX_ARRAY_TYPE: v = {double(c->vertex_array.type)}; return true;
    case GL_VERTEX_ARRAY_STRIDE: v = {double(c->vertex_array.stride)}; return true;
    case GL_NORMAL_ARRAY_TYPE: v = {double(c->normal_array.type)}; return true;
    case GL_NORMAL_ARRAY_STRIDE: v = {double(c->normal_array.stride)}; return true;
    case GL_COLOR_ARRAY_SIZE: v = {double(c->color_array.size)}; return true;
    case GL_COLOR_ARRAY_TYPE: v = {double(c->color_array.type)}; return true;
    case GL_COLOR_ARRAY_STRIDE: v = {double(c->color_array.stride)}; return true;
    case GL_TEXTURE_COORD_ARRAY_SIZE: v = {double(c->texcoord_array.size)}; return true;
    case GL_TEXTURE_COORD_ARRAY_TYPE: v = {double(c->texcoord_array.type)}; return true;
    case GL_TEXTURE_COORD_ARRAY_STRIDE: v = {double(c->texcoord_array.stride)}; return true;
    case GL_CLIENT_ATTRIB_STACK_DEPTH: v = {double(c->client_attrib_stack.size())}; return true;
    case GL_MAX_CLIENT_ATTRIB_STACK_DEPTH: v = {double(kMaxClientAttribDepth)}; return true;
    // Issue 17: user clip planes.
    case GL_MAX_CLIP_PLANES: v = {double(kMaxUserClipPlanes)}; return true;
    // Issue 17: the scissor box.
    case GL_SCISSOR_BOX:
        v = {double(s.raster.scissor.x), double(s.raster.scissor.y), double(s.raster.scissor.width),
             double(s.raster.scissor.height)};
        return true;
    // Issue 17: fog.
    case GL_FOG_MODE: v = {double(s.raster.fog.mode)}; return true;
    case GL_FOG_DENSITY: kind = Kind::floating; v = {s.raster.fog.density}; return true;
    case GL_FOG_START: kind = Kind::floating; v = {s.raster.fog.start}; return true;
    case GL_FOG_END: kind = Kind::floating; v = {s.raster.fog.end}; return true;
    case GL_FOG_INDEX: kind = Kind::floating; v = {s.raster.fog.index}; return true;
    case GL_FOG_COORD_SRC: v = {double(s.raster.fog.coord_src)}; return true;
    case GL_FOG_HINT: v = {double(s.fog_hint)}; return true;
    case GL_FOG_COLOR: // clamped to [0, 1], a float buffer's too (measured: test_shim_fog)
        kind = Kind::color;
        for (float x : s.raster.fog.color) v.push_back(std::clamp(x, 0.0f, 1.0f));
        return true;
    // Issue 17: the alpha test's function and ref; the ref reads back clamped to [0,1] into either buffer (measured),
    // though the drivers compare against it as given where they compare floats.
    case GL_ALPHA_TEST_FUNC: v = {double(s.raster.alpha_test.func)}; return true;
    case GL_ALPHA_TEST_REF: kind = Kind::color; v = {std::clamp(s.raster.alpha_test.ref, 0.0f, 1.0f)}; return true;
    // Issue 17: blending. GL_BLEND_SRC and GL_BLEND_DST are the RGB factors; GL_BLEND_EQUATION the RGB equation.
    case GL_BLEND_SRC: case GL_BLEND_SRC_RGB: v = {double(s.raster.blend.src_rgb)}; return true;
    case GL_BLEND_DST: case GL_BLEND_DST_RGB: v = {double(s.raster.blend.dst_rgb)}; return true;
    case GL_BLEND_SRC_ALPHA: v = {double(s.raster.blend.src_alpha)}; return true;
    case GL_BLEND_DST_ALPHA: v = {double(s.raster.blend.dst_alpha)}; return true;
    case GL_BLEND_EQUATION_RGB: v = {double(s.raster.blend.equation_rgb)}; return true;
    case GL_BLEND_EQUATION_ALPHA: v = {double(s.raster.blend.equation_alpha)}; return true;
    case GL_BLEND_COLOR: {
        // Clamped to [0,1] on either buffer type (measured: Mesa 22.3 answers the clamped colour on a float buffer
        // too, though a float buffer's draw blends with the colour as given).
        kind = Kind::color;
        for (float x : s.raster.blend.color) v.push_back(std::clamp(x, 0.0f, 1.0f));
        return true;
    }
    default:
        if (eval_query(c, pname, v)) return kind = Kind::floating, true; // evaluators (gl_eval.cpp)
        if (feedback_query(c, pname, v)) return true;
        if (texture_query(c, pname, v)) return true; // issue 19
        // Issue 17: the raster position.
        if (raster_pos_query(c, pname, v)) {
            kind = pname == GL_CURRENT_RASTER_POSITION_VALID ? Kind::boolean
                   : pname == GL_CURRENT_RASTER_COLOR || pname == GL_CURRENT_RASTER_SECONDARY_COLOR ? Kind::color
                   : pname == GL_UNPACK_ALIGNMENT ? kind : Kind::floating;
            return true;
        }
        return false;
    }
}

GLint float_to_int_color(double f) {
    // FLOAT_TO_INT: maps [-1,1] to the full integer range.
    const double r = f * 2147483647.0;
    return static_cast<GLint>(std::clamp(r, -2147483648.0, 2147483647.0));
}

template <typename T, typename Convert>
void get(GLenum pname, T* params, Convert convert) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    std::vector<double> v;
    Kind kind;
    if (!query(c, pname, v, kind)) FF_ERROR(GL_INVALID_ENUM);
    // call-order probes: Mesa's get of a current value flushes its vbo (FLUSH_CURRENT) first.
    if (pname == GL_CURRENT_COLOR || pname == GL_CURRENT_NORMAL) flush_current(c);
    if (!params) return;
    for (std::size_t i = 0; i < v.size(); ++i) params[i] = convert(v[i], kind);
}

} // namespace

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

void Enable(GLenum cap) { set_cap(cap, true); }
void Disable(GLenum cap) { set_cap(cap, false); }

GLboolean IsEnabled(GLenum cap) {
    FF_CTX(GL_FALSE);
    FF_OUTSIDE_BEGIN_END(GL_FALSE);
    if (cap == GL_VERTEX_ARRAY) return c->vertex_array.enabled;
    if (cap == GL_NORMAL_ARRAY) return c->normal_array.enabled;
    if (cap == GL_COLOR_ARRAY) return c->color_array.enabled;
    if (cap == GL_TEXTURE_COORD_ARRAY) return c->texcoord_array.enabled;
    bool* f = cap_flag(c, cap);
    if (!f) FF_ERROR(GL_INVALID_ENUM, GL_FALSE);
    return *f ? GL_TRUE : GL_FALSE;
}

void ShadeModel(GLenum mode) {
    FF_CTX();
    FF_SAVE(ShadeModel(mode));
    FF_OUTSIDE_BEGIN_END();
    if (mode != GL_FLAT && mode != GL_SMOOTH) FF_ERROR(GL_INVALID_ENUM);
    c->st.shade_model = mode;
}

void FrontFace(GLenum mode) {
    FF_CTX();
    FF_SAVE(FrontFace(mode));
    FF_OUTSIDE_BEGIN_END();
    if (mode != GL_CW && mode != GL_CCW) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.front_face = mode;
}

void CullFace(GLenum mode) {
    FF_CTX();
    FF_SAVE(CullFace(mode));
    FF_OUTSIDE_BEGIN_END();
    if (mode != GL_FRONT && mode != GL_BACK && mode != GL_FRONT_AND_BACK) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.cull_face = mode;
}

void DepthFunc(GLenum func) {
    FF_CTX();
    FF_SAVE(DepthFunc(func));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_func(func)) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.depth.func = func;
}

void DepthMask(GLboolean flag) {
    FF_CTX();
    FF_SAVE(DepthMask(flag));
    FF_OUTSIDE_BEGIN_END();
    c->st.raster.depth.write = flag != GL_FALSE;
}

void DepthRange(GLclampd n, GLclampd f) {
    FF_CTX();
    FF_SAVE(DepthRange(n, f));
    FF_OUTSIDE_BEGIN_END();
    c->st.raster.viewport.near_z = static_cast<float>(std::clamp(n, 0.0, 1.0));
    c->st.raster.viewport.far_z = static_cast<float>(std::clamp(f, 0.0, 1.0));
}

void ColorMask(GLboolean r, GLboolean g, GLboolean b, GLboolean a) {
    FF_CTX();
    FF_SAVE(ColorMask(r, g, b, a));
    FF_OUTSIDE_BEGIN_END();
    c->st.raster.color_write[0] = r;
    c->st.raster.color_write[1] = g;
    c->st.raster.color_write[2] = b;
    c->st.raster.color_write[3] = a;
}

void Viewport(GLint x, GLint y, GLsizei width, GLsizei height) {
    FF_CTX();
    FF_SAVE(Viewport(x, y, width, height));
    FF_OUTSIDE_BEGIN_END();
    if (width < 0 || height < 0) FF_ERROR(GL_INVALID_VALUE);
    ffshim::Viewport& v = c->st.raster.viewport;
    v.x = std::clamp(x, kViewportBoundsMin, kViewportBoundsMax);
    v.y = std::clamp(y, kViewportBoundsMin, kViewportBoundsMax);
    v.width = std::min(width, kMaxViewport);
    v.height = std::min(height, kMaxViewport);
}

void ClearColor(GLclampf r, GLclampf g, GLclampf b, GLclampf a) {
    FF_CTX();
    FF_SAVE(ClearColor(r, g, b, a));
    FF_OUTSIDE_BEGIN_END();
    c->st.clear.color[0] = r;
    c->st.clear.color[1] = g;
    c->st.clear.color[2] = b;
    c->st.clear.color[3] = a;
}

void ClearDepth(GLclampd depth) {
    FF_CTX();
    FF_SAVE(ClearDepth(depth));
    FF_OUTSIDE_BEGIN_END();
    c->st.clear.depth = std::clamp(depth, 0.0, 1.0);
}

void ClearStencil(GLint s) {
    FF_CTX();
    FF_SAVE(ClearStencil(s));
    FF_OUTSIDE_BEGIN_END();
    c->st.clear.stencil = s;
}

void StencilFunc(GLenum func, GLint ref, GLuint mask) {
    FF_CTX();
    FF_SAVE(StencilFunc(func, ref, mask));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_func(func)) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.stencil.func = func;
    c->st.raster.stencil.ref = ref;
    c->st.raster.stencil.value_mask = mask;
}

void StencilOp(GLenum fail, GLenum zfail, GLenum zpass) {
    FF_CTX();
    FF_SAVE(StencilOp(fail, zfail, zpass));
    FF_OUTSIDE_BEGIN_END();
    if (!valid_stencil_op(fail) || !valid_stencil_op(zfail) || !valid_stencil_op(zpass)) FF_ERROR(GL_INVALID_ENUM);
    c->st.raster.stencil.fail = fail;
    c->st.raster.stencil.depth_fail = zfail;
    c->st.raster.stencil.depth_pass = zpass;
}

void StencilMask(GLuint mask) {
    FF_CTX();
    FF_SAVE(StencilMask(mask));
    FF_OUTSIDE_BEGIN_END();
    c->st.raster.stencil.write_mask = mask;
}

void Hint(GLenum target, GLenum mode) {
    FF_CTX();
    FF_SAVE(Hint(target, mode));
    FF_OUTSIDE_BEGIN_END();
    if (mode != GL_FASTEST && mode != GL_NICEST && mode != GL_DONT_CARE) FF_ERROR(GL_INVALID_ENUM);
    switch (target) {
    case GL_PERSPECTIVE_CORRECTION_HINT: case GL_POINT_SMOOTH_HINT: case GL_LINE_SMOOTH_HINT:
    case GL_POLYGON_SMOOTH_HINT: return; // accepted; llvmpipe ignores them
    case GL_FOG_HINT: c->st.fog_hint = mode; return; // issue 17: kept for glGet; changes nothing drawn (measured)
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

void PushAttrib(GLbitfield mask) {
    FF_CTX();
    FF_SAVE(PushAttrib(mask));
    FF_OUTSIDE_BEGIN_END();
    if (static_cast<int>(c->attrib_stack.size()) >= kMaxAttribDepth) FF_ERROR(GL_STACK_OVERFLOW);
    c->attrib_stack.push_back({mask, c->st});
    if (mask & GL_TEXTURE_BIT) save_texture_parameters(c, c->attrib_stack.back().saved.texture); // issue 19
}

void PopAttrib() {
    FF_CTX();
    FF_SAVE(PopAttrib());
    FF_OUTSIDE_BEGIN_END();
    if (c->attrib_stack.empty()) FF_ERROR(GL_STACK_UNDERFLOW);
    const AttribEntry e = c->attrib_stack.back();
    c->attrib_stack.pop_back();
    restore(c, e.mask, e.saved);
}

void PixelStorei(GLenum pname, GLint param) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    switch (pname) {
    case GL_PACK_ALIGNMENT:
    case GL_UNPACK_ALIGNMENT:
        if (param != 1 && param != 2 && param != 4 && param != 8) FF_ERROR(GL_INVALID_VALUE);
        if (pname == GL_PACK_ALIGNMENT) c->pack_alignment = param;
        if (pname == GL_UNPACK_ALIGNMENT) c->unpack_alignment = param; // Issue 17: glBitmap, glDrawPixels
        return;
    case GL_PACK_ROW_LENGTH: case GL_PACK_SKIP_ROWS: case GL_PACK_SKIP_PIXELS:
    case GL_UNPACK_ROW_LENGTH: case GL_UNPACK_SKIP_ROWS: case GL_UNPACK_SKIP_PIXELS:
        if (param < 0) FF_ERROR(GL_INVALID_VALUE);
        if (param != 0) FF_ERROR(GL_INVALID_OPERATION); // only the defaults are modelled
        return;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

GLenum GetError() {
    FF_CTX(GL_NO_ERROR);
    FF_OUTSIDE_BEGIN_END(0);
    const GLenum e = c->error;
    c->error = GL_NO_ERROR;
    return e;
}

// GL_EXTENSIONS: the extensions of Mesa 22.3's list (llvmpipe's and softpipe's alike) whose entry points and enums
// the shim implements as Mesa does, in Mesa's order and form (space-separated, a space after the last). Each is
// checked by test_shim_programs ("glGetString(GL_EXTENSIONS) names ..."): GL_EXT_abgr and GL_EXT_bgra (the formats in
// glDrawPixels and glReadPixels), GL_EXT_blend_color, GL_EXT_blend_minmax, GL_EXT_blend_subtract,
// GL_EXT_blend_func_separate and GL_NV_blend_square (gl_blend.cpp), GL_EXT_draw_range_elements,
// GL_EXT_rescale_normal, GL_EXT_separate_specular_color, GL_ARB_transpose_matrix, GL_NV_light_max_exponent,
// GL_ARB_window_pos (gl_raster_pos.cpp) and GL_EXT_stencil_wrap; the EXT and ARB names of their entry points are
// gl_variants.cpp's. Texturing, fog coordinates, secondary colours, point parameters, buffer objects and shaders are
// not modelled, so none of their extensions is listed.
constexpr const char* kExtensions =
    "GL_EXT_abgr GL_EXT_bgra GL_EXT_blend_color GL_EXT_blend_minmax GL_EXT_blend_subtract GL_EXT_draw_range_elements "
    "GL_EXT_rescale_normal GL_EXT_separate_specular_color GL_ARB_transpose_matrix GL_EXT_blend_func_separate "
    "GL_NV_blend_square GL_NV_light_max_exponent GL_ARB_window_pos GL_EXT_stencil_wrap ";

const GLubyte* GetString(GLenum name) {
    FF_CTX(nullptr);
    FF_OUTSIDE_BEGIN_END(nullptr);
    switch (name) {
    case GL_VENDOR: return reinterpret_cast<const GLubyte*>("ffconform");
    case GL_RENDERER: return reinterpret_cast<const GLubyte*>(c->renderer.c_str());
    case GL_VERSION: return reinterpret_cast<const GLubyte*>("1.5 ffshim");
    case GL_EXTENSIONS: return reinterpret_cast<const GLubyte*>(kExtensions);
    default: FF_ERROR(GL_INVALID_ENUM, nullptr);
    }
}

void GetIntegerv(GLenum pname, GLint* params) {
    get(pname, params, [](double v, Kind k) {
        if (k == Kind::color) return float_to_int_color(v);
        return static_cast<GLint>(std::lround(v));
    });
}

void GetFloatv(GLenum pname, GLfloat* params) {
    get(pname, params, [](double v, Kind) { return static_cast<GLfloat>(v); });
}

void GetDoublev(GLenum pname, GLdouble* params) {
    get(pname, params, [](double v, Kind) { return v; });
}

void GetBooleanv(GLenum pname, GLboolean* params) {
    get(pname, params, [](double v, Kind) { return static_cast<GLboolean>(v != 0.0 ? GL_TRUE : GL_FALSE); });
}

// Lines and points (issue 17). Mesa 22.3 (lines.c, points.c): a width or size <= 0 is GL_INVALID_VALUE, any
// other is kept as given (each driver clamps it when drawing); the stipple factor is clamped to [1, 256].
void LineWidth(GLfloat width) {
    FF_CTX();
    FF_SAVE(LineWidth(width));
    FF_OUTSIDE_BEGIN_END();
    if (width <= 0.0f) FF_ERROR(GL_INVALID_VALUE);
    c->st.raster.line_width = width;
}

void PointSize(GLfloat size) {
    FF_CTX();
    FF_SAVE(PointSize(size));
    FF_OUTSIDE_BEGIN_END();
    if (size <= 0.0f) FF_ERROR(GL_INVALID_VALUE);
    c->st.raster.point_size = size;
}

void LineStipple(GLint factor, GLushort pattern) {
    FF_CTX();
    FF_SAVE(LineStipple(factor, pattern));
    FF_OUTSIDE_BEGIN_END();
    c->st.raster.stipple_factor = std::clamp(factor, 1, 256);
    c->st.raster.stipple_pattern = pattern;
}

} // namespace ffshim::gl
