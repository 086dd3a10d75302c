// glPushAttrib / glPopAttrib of every attribute group on the shim against Mesa 22.3 in the same process: the same
// state is set (state A), one group is pushed, every piece of state is changed (state B), the group is popped, and
// every modelled piece of state is read back on both implementations. Which state a group restores, which it
// leaves at B, and the errors must be the same on both: a difference names the group and the query.
#include "shim_mesa_target.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

const bool kDriverSet = [] {
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    return true;
}();

// Entry points by name on one implementation.
struct Api {
    bool shim;
    template <class Fn> Fn get(const char* name) const {
        auto fn = gl_entry_point<Fn>(shim, name);
        REQUIRE(fn);
        return fn;
    }
};

// Every piece of state the test sets, to values that differ between variants 0 (state A) and 1 (state B), and from
// GL's defaults. Fog, blending, alpha test, polygon mode, offset and stipple and the raster position too (issue 17).
void set_state(const Api& api, int v) {
    const float f = float(v);
    const auto enable = api.get<void (*)(GLenum)>("glEnable");
    const auto disable = api.get<void (*)(GLenum)>("glDisable");
    const auto toggle = [&](GLenum cap, bool on) { on ? enable(cap) : disable(cap); };
    // GL_CURRENT_BIT: drawn once so that Mesa's vbo has flushed the values into its current state.
    api.get<void (*)(GLfloat, GLfloat, GLfloat, GLfloat)>("glColor4f")(0.25f + f / 2, 0.5f, 0.75f - f / 4, 1 - f / 8);
    api.get<void (*)(GLfloat, GLfloat, GLfloat)>("glNormal3f")(0.5f - f, 0.25f, 1);
    api.get<void (*)(GLenum)>("glBegin")(GL_POINTS);
    api.get<void (*)(GLfloat, GLfloat)>("glVertex2f")(5, 5);
    api.get<void (*)()>("glEnd")();
    // GL_POINT_BIT, GL_LINE_BIT
    api.get<void (*)(GLfloat)>("glPointSize")(2 + f);
    api.get<void (*)(GLfloat)>("glLineWidth")(3 + f);
    api.get<void (*)(GLint, GLushort)>("glLineStipple")(2 + v, GLushort(0xf0f0 + v));
    toggle(GL_LINE_STIPPLE, v == 1);
    // GL_POLYGON_BIT
    api.get<void (*)(GLenum)>("glCullFace")(v ? GL_FRONT : GL_FRONT_AND_BACK);
    api.get<void (*)(GLenum)>("glFrontFace")(v ? GL_CCW : GL_CW);
    toggle(GL_CULL_FACE, v == 0);
    // GL_LIGHTING_BIT
    api.get<void (*)(GLenum)>("glShadeModel")(v ? GL_SMOOTH : GL_FLAT);
    const float diffuse[4] = {0.5f, 0.25f + f / 4, 0.125f, 1};
    const float position[4] = {1, 2 - f, 3, f};
    api.get<void (*)(GLenum, GLenum, const GLfloat*)>("glLightfv")(GL_LIGHT1, GL_DIFFUSE, diffuse);
    api.get<void (*)(GLenum, GLenum, const GLfloat*)>("glLightfv")(GL_LIGHT1, GL_POSITION, position);
    api.get<void (*)(GLenum, GLenum, GLfloat)>("glLightf")(GL_LIGHT1, GL_SPOT_CUTOFF, 30 + 10 * f);
    const float ambient[4] = {0.125f, 0.25f, 0.375f + f / 8, 1};
    api.get<void (*)(GLenum, const GLfloat*)>("glLightModelfv")(GL_LIGHT_MODEL_AMBIENT, ambient);
    api.get<void (*)(GLenum, GLint)>("glLightModeli")(GL_LIGHT_MODEL_TWO_SIDE, 1 - v);
    const float material[4] = {0.75f - f / 4, 0.5f, 0.25f, 0.5f};
    api.get<void (*)(GLenum, GLenum, const GLfloat*)>("glMaterialfv")(GL_FRONT, GL_DIFFUSE, material);
    api.get<void (*)(GLenum, GLenum, GLfloat)>("glMaterialf")(GL_BACK, GL_SHININESS, 10 + 20 * f);
    api.get<void (*)(GLenum, GLenum)>("glColorMaterial")(v ? GL_BACK : GL_FRONT, v ? GL_SPECULAR : GL_EMISSION);
    toggle(GL_LIGHTING, v == 0);
    toggle(GL_LIGHT1, v == 0);
    toggle(GL_COLOR_MATERIAL, v == 1);
    // GL_DEPTH_BUFFER_BIT
    api.get<void (*)(GLenum)>("glDepthFunc")(v ? GL_GREATER : GL_LEQUAL);
    api.get<void (*)(GLboolean)>("glDepthMask")(GLboolean(v));
    api.get<void (*)(GLdouble)>("glClearDepth")(0.25 + f / 2);
    toggle(GL_DEPTH_TEST, v == 0);
    // GL_STENCIL_BUFFER_BIT
    api.get<void (*)(GLenum, GLint, GLuint)>("glStencilFunc")(v ? GL_NOTEQUAL : GL_LESS, 3 + v, 0x0fu + GLuint(v));
    api.get<void (*)(GLenum, GLenum, GLenum)>("glStencilOp")(v ? GL_INCR : GL_ZERO, GL_INVERT, v ? GL_DECR : GL_REPLACE);
    api.get<void (*)(GLuint)>("glStencilMask")(0x3cu + GLuint(v));
    api.get<void (*)(GLint)>("glClearStencil")(5 + v);
    toggle(GL_STENCIL_TEST, v == 1);
    // GL_VIEWPORT_BIT
    api.get<void (*)(GLint, GLint, GLsizei, GLsizei)>("glViewport")(1 + v, 2, 20 - v, 10 + v);
    api.get<void (*)(GLdouble, GLdouble)>("glDepthRange")(0.125 * f, 0.75 + f / 8);
    // GL_TRANSFORM_BIT
    api.get<void (*)(GLenum)>("glMatrixMode")(v ? GL_PROJECTION : GL_MODELVIEW);
    const double plane[4] = {1, -f, 0.5, 2 + f};
    api.get<void (*)(GLenum, const GLdouble*)>("glClipPlane")(GL_CLIP_PLANE0, plane);
    toggle(GL_CLIP_PLANE0, v == 0);
    toggle(GL_NORMALIZE, v == 1);
    toggle(GL_RESCALE_NORMAL, v == 0);
    // GL_COLOR_BUFFER_BIT
    api.get<void (*)(GLboolean, GLboolean, GLboolean, GLboolean)>("glColorMask")(GLboolean(v), 1, GLboolean(1 - v), 1);
    api.get<void (*)(GLfloat, GLfloat, GLfloat, GLfloat)>("glClearColor")(0.5f, f / 4, 0.25f, 1 - f / 2);
    toggle(GL_DITHER, v == 1);
    // GL_SCISSOR_BIT
    api.get<void (*)(GLint, GLint, GLsizei, GLsizei)>("glScissor")(3 - v, 4, 7 + v, 9);
    toggle(GL_SCISSOR_TEST, v == 0);
    // GL_LIST_BIT
    api.get<void (*)(GLuint)>("glListBase")(GLuint(40 + v));
    // GL_EVAL_BIT
    const float points[2][3] = {{0, 0, 0}, {1, f, 0}};
    api.get<void (*)(GLenum, GLfloat, GLfloat, GLint, GLint, const GLfloat*)>("glMap1f")(GL_MAP1_VERTEX_3, 0, 1, 3, 2,
                                                                                       &points[0][0]);
    api.get<void (*)(GLint, GLfloat, GLfloat)>("glMapGrid1f")(4 + v, f, 2 + f);
    toggle(GL_MAP1_VERTEX_3, v == 1);
    toggle(GL_AUTO_NORMAL, v == 0);
    // GL_FOG_BIT, GL_HINT_BIT
    api.get<void (*)(GLenum, GLint)>("glFogi")(GL_FOG_MODE, v ? GL_EXP : GL_LINEAR);
    api.get<void (*)(GLenum, GLfloat)>("glFogf")(GL_FOG_DENSITY, 0.5f + f);
    api.get<void (*)(GLenum, GLfloat)>("glFogf")(GL_FOG_START, 1 + f);
    api.get<void (*)(GLenum, GLfloat)>("glFogf")(GL_FOG_END, 5 + f);
    const float fog_color[4] = {0.25f, 0.5f - f / 4, 0.75f, 1};
    api.get<void (*)(GLenum, const GLfloat*)>("glFogfv")(GL_FOG_COLOR, fog_color);
    api.get<void (*)(GLenum, GLenum)>("glHint")(GL_FOG_HINT, v ? GL_NICEST : GL_FASTEST);
    toggle(GL_FOG, v == 0);
    // GL_COLOR_BUFFER_BIT: the alpha test and blending
    api.get<void (*)(GLenum, GLclampf)>("glAlphaFunc")(v ? GL_GREATER : GL_LESS, 0.25f + f / 2);
    api.get<void (*)(GLenum, GLenum)>("glBlendFunc")(v ? GL_ONE : GL_SRC_ALPHA, v ? GL_ZERO : GL_ONE_MINUS_SRC_ALPHA);
    api.get<void (*)(GLenum)>("glBlendEquation")(v ? GL_FUNC_SUBTRACT : GL_FUNC_ADD);
    api.get<void (*)(GLclampf, GLclampf, GLclampf, GLclampf)>("glBlendColor")(0.125f, 0.25f + f / 4, 0.5f, 1);
    toggle(GL_ALPHA_TEST, v == 1);
    toggle(GL_BLEND, v == 0);
    // GL_POLYGON_BIT, GL_POLYGON_STIPPLE_BIT
    api.get<void (*)(GLenum, GLenum)>("glPolygonMode")(GL_FRONT, v ? GL_LINE : GL_POINT);
    api.get<void (*)(GLenum, GLenum)>("glPolygonMode")(GL_BACK, v ? GL_FILL : GL_LINE);
    api.get<void (*)(GLfloat, GLfloat)>("glPolygonOffset")(1 + f, 2 + f);
    GLubyte pattern[128];
    for (int i = 0; i < 128; ++i) pattern[i] = static_cast<GLubyte>(v ? 0x55 + i : 0xf0 ^ i);
    api.get<void (*)(const GLubyte*)>("glPolygonStipple")(pattern);
    toggle(GL_POLYGON_OFFSET_FILL, v == 1);
    toggle(GL_POLYGON_OFFSET_LINE, v == 0);
    toggle(GL_POLYGON_STIPPLE, v == 1);
    // GL_CURRENT_BIT: the raster position (lit by the state above)
    api.get<void (*)(GLfloat, GLfloat, GLfloat)>("glRasterPos3f")(0.1f + f / 4, 0.2f, 0.3f);
}

struct Query {
    const char* name;
    GLenum pname;
    int count;
};
#define FF_QUERY(pname, count) Query{#pname, pname, count}
const Query kQueries[] = {
    FF_QUERY(GL_CURRENT_COLOR, 4),        FF_QUERY(GL_CURRENT_NORMAL, 3),
    FF_QUERY(GL_POINT_SIZE, 1),           FF_QUERY(GL_LINE_WIDTH, 1),
    FF_QUERY(GL_LINE_STIPPLE_PATTERN, 1), FF_QUERY(GL_LINE_STIPPLE_REPEAT, 1),
    FF_QUERY(GL_CULL_FACE_MODE, 1),       FF_QUERY(GL_FRONT_FACE, 1),
    FF_QUERY(GL_SHADE_MODEL, 1),          FF_QUERY(GL_LIGHT_MODEL_AMBIENT, 4),
    FF_QUERY(GL_LIGHT_MODEL_TWO_SIDE, 1), FF_QUERY(GL_COLOR_MATERIAL_FACE, 1),
    FF_QUERY(GL_COLOR_MATERIAL_PARAMETER, 1), FF_QUERY(GL_DEPTH_FUNC, 1),
    FF_QUERY(GL_DEPTH_WRITEMASK, 1),      FF_QUERY(GL_DEPTH_CLEAR_VALUE, 1),
    FF_QUERY(GL_STENCIL_FUNC, 1),         FF_QUERY(GL_STENCIL_REF, 1),
    FF_QUERY(GL_STENCIL_VALUE_MASK, 1),   FF_QUERY(GL_STENCIL_FAIL, 1),
    FF_QUERY(GL_STENCIL_PASS_DEPTH_FAIL, 1), FF_QUERY(GL_STENCIL_PASS_DEPTH_PASS, 1),
    FF_QUERY(GL_STENCIL_WRITEMASK, 1),    FF_QUERY(GL_STENCIL_CLEAR_VALUE, 1),
    FF_QUERY(GL_VIEWPORT, 4),             FF_QUERY(GL_DEPTH_RANGE, 2),
    FF_QUERY(GL_MATRIX_MODE, 1),          FF_QUERY(GL_COLOR_WRITEMASK, 4),
    FF_QUERY(GL_COLOR_CLEAR_VALUE, 4),    FF_QUERY(GL_SCISSOR_BOX, 4),
    FF_QUERY(GL_LIST_BASE, 1),            FF_QUERY(GL_MAP1_GRID_DOMAIN, 2),
    FF_QUERY(GL_MAP1_GRID_SEGMENTS, 1),
    FF_QUERY(GL_FOG_MODE, 1),             FF_QUERY(GL_FOG_DENSITY, 1),
    FF_QUERY(GL_FOG_START, 1),            FF_QUERY(GL_FOG_END, 1),
    FF_QUERY(GL_FOG_COLOR, 4),            FF_QUERY(GL_FOG_HINT, 1),
    FF_QUERY(GL_ALPHA_TEST_FUNC, 1),      FF_QUERY(GL_ALPHA_TEST_REF, 1),
    FF_QUERY(GL_BLEND_SRC, 1),            FF_QUERY(GL_BLEND_DST, 1),
    FF_QUERY(GL_BLEND_EQUATION, 1),       FF_QUERY(GL_BLEND_COLOR, 4),
    FF_QUERY(GL_POLYGON_MODE, 2),         FF_QUERY(GL_POLYGON_OFFSET_FACTOR, 1),
    FF_QUERY(GL_POLYGON_OFFSET_UNITS, 1), FF_QUERY(GL_CURRENT_RASTER_POSITION, 4),
    FF_QUERY(GL_CURRENT_RASTER_COLOR, 4), FF_QUERY(GL_CURRENT_RASTER_POSITION_VALID, 1),
    FF_QUERY(GL_CURRENT_RASTER_DISTANCE, 1),
};
const Query kCaps[] = {
    FF_QUERY(GL_LIGHTING, 1),      FF_QUERY(GL_LIGHT1, 1),       FF_QUERY(GL_COLOR_MATERIAL, 1),
    FF_QUERY(GL_NORMALIZE, 1),     FF_QUERY(GL_RESCALE_NORMAL, 1), FF_QUERY(GL_CULL_FACE, 1),
    FF_QUERY(GL_DEPTH_TEST, 1),    FF_QUERY(GL_STENCIL_TEST, 1), FF_QUERY(GL_LINE_STIPPLE, 1),
    FF_QUERY(GL_CLIP_PLANE0, 1),   FF_QUERY(GL_DITHER, 1),       FF_QUERY(GL_SCISSOR_TEST, 1),
    FF_QUERY(GL_MAP1_VERTEX_3, 1), FF_QUERY(GL_AUTO_NORMAL, 1),
    FF_QUERY(GL_FOG, 1),           FF_QUERY(GL_ALPHA_TEST, 1),   FF_QUERY(GL_BLEND, 1),
    FF_QUERY(GL_POLYGON_OFFSET_FILL, 1), FF_QUERY(GL_POLYGON_OFFSET_LINE, 1), FF_QUERY(GL_POLYGON_STIPPLE, 1),
};
#undef FF_QUERY

// One answer of the read-back: its label and its bits.
struct Answer {
    std::string what;
    std::uint32_t bits;
};

std::vector<Answer> read_state(const Api& api) {
    std::vector<Answer> out;
    const auto add = [&](const std::string& what, float value) { out.push_back({what, std::bit_cast<std::uint32_t>(value)}); };
    const auto get_float = api.get<void (*)(GLenum, GLfloat*)>("glGetFloatv");
    for (const Query& q : kQueries) {
        float v[4] = {-7, -7, -7, -7};
        get_float(q.pname, v);
        for (int i = 0; i < q.count; ++i) add(std::string(q.name) + "[" + std::to_string(i) + "]", v[i]);
    }
    const auto is_enabled = api.get<GLboolean (*)(GLenum)>("glIsEnabled");
    for (const Query& q : kCaps) add(std::string("glIsEnabled ") + q.name, float(is_enabled(q.pname)));
    const auto get_light = api.get<void (*)(GLenum, GLenum, GLfloat*)>("glGetLightfv");
    float v[4];
    get_light(GL_LIGHT1, GL_DIFFUSE, v);
    for (int i = 0; i < 4; ++i) add("light 1 diffuse[" + std::to_string(i) + "]", v[i]);
    get_light(GL_LIGHT1, GL_POSITION, v);
    for (int i = 0; i < 4; ++i) add("light 1 position[" + std::to_string(i) + "]", v[i]);
    get_light(GL_LIGHT1, GL_SPOT_CUTOFF, v);
    add("light 1 spot cutoff", v[0]);
    const auto get_material = api.get<void (*)(GLenum, GLenum, GLfloat*)>("glGetMaterialfv");
    get_material(GL_FRONT, GL_DIFFUSE, v);
    for (int i = 0; i < 4; ++i) add("front diffuse[" + std::to_string(i) + "]", v[i]);
    get_material(GL_BACK, GL_SHININESS, v);
    add("back shininess", v[0]);
    double plane[4];
    api.get<void (*)(GLenum, GLdouble*)>("glGetClipPlane")(GL_CLIP_PLANE0, plane);
    for (int i = 0; i < 4; ++i) add("clip plane 0[" + std::to_string(i) + "]", float(plane[i]));
    GLubyte pattern[128];
    api.get<void (*)(GLubyte*)>("glGetPolygonStipple")(pattern);
    for (int i = 0; i < 128; i += 9) add("polygon stipple byte " + std::to_string(i), float(pattern[i]));
    add("glGetError", float(api.get<GLenum (*)()>("glGetError")()));
    return out;
}

struct Group {
    const char* name;
    GLbitfield mask;
};
#define FF_GROUP(mask) Group{#mask, mask}
const Group kGroups[] = {
    FF_GROUP(GL_CURRENT_BIT),        FF_GROUP(GL_POINT_BIT),         FF_GROUP(GL_LINE_BIT),
    FF_GROUP(GL_POLYGON_BIT),        FF_GROUP(GL_POLYGON_STIPPLE_BIT), FF_GROUP(GL_PIXEL_MODE_BIT),
    FF_GROUP(GL_LIGHTING_BIT),       FF_GROUP(GL_FOG_BIT),           FF_GROUP(GL_DEPTH_BUFFER_BIT),
    FF_GROUP(GL_ACCUM_BUFFER_BIT),   FF_GROUP(GL_STENCIL_BUFFER_BIT), FF_GROUP(GL_VIEWPORT_BIT),
    FF_GROUP(GL_TRANSFORM_BIT),      FF_GROUP(GL_ENABLE_BIT),        FF_GROUP(GL_COLOR_BUFFER_BIT),
    FF_GROUP(GL_HINT_BIT),           FF_GROUP(GL_EVAL_BIT),          FF_GROUP(GL_LIST_BIT),
    FF_GROUP(GL_TEXTURE_BIT),        FF_GROUP(GL_SCISSOR_BIT),       FF_GROUP(GL_ALL_ATTRIB_BITS),
};
#undef FF_GROUP

// State A, push `mask`, state B, pop; the state read back.
std::vector<Answer> push_change_pop(bool shim, GLbitfield mask) {
    OsmesaTarget target(shim, GL_FLOAT, 24, 16, "llvmpipe");
    const Api api{shim};
    set_state(api, 0);
    api.get<void (*)(GLbitfield)>("glPushAttrib")(mask);
    set_state(api, 1);
    api.get<void (*)()>("glPopAttrib")();
    return read_state(api);
}

} // namespace

TEST_CASE("Each glPushAttrib group restores on glPopAttrib what Mesa's restores and no more", "[shim][attrib]") {
    for (const Group& group : kGroups) {
        const auto mesa = push_change_pop(false, group.mask);
        const auto shim = push_change_pop(true, group.mask);
        REQUIRE(mesa.size() == shim.size());
        for (std::size_t i = 0; i < mesa.size(); ++i) {
            INFO(group.name << ": " << mesa[i].what << ": Mesa " << std::bit_cast<float>(mesa[i].bits) << ", the shim "
                            << std::bit_cast<float>(shim[i].bits));
            CHECK(mesa[i].bits == shim[i].bits);
        }
        // The pop restored something: A's values differ from B's in this group (else the test could not fail).
        if (group.mask == GL_ALL_ATTRIB_BITS) {
            const auto b = [&] {
                OsmesaTarget target(false, GL_FLOAT, 24, 16, "llvmpipe");
                set_state(Api{false}, 1);
                return read_state(Api{false});
            }();
            std::size_t restored = 0;
            for (std::size_t i = 0; i < b.size(); ++i) restored += b[i].bits != mesa[i].bits;
            CHECK(restored > 70);
        }
    }
}

TEST_CASE("shim:spec restores the light enables with GL_ENABLE_BIT as the GL text does where Mesa does not", "[shim][attrib]") {
    bool light1_on[2];
    for (int k = 0; k < 2; ++k) {
        OsmesaTarget target(true, GL_FLOAT, 8, 8, k == 0 ? "llvmpipe" : "spec");
        const Api api{true};
        set_state(api, 0); // GL_LIGHT1 on
        api.get<void (*)(GLbitfield)>("glPushAttrib")(GL_ENABLE_BIT);
        set_state(api, 1); // GL_LIGHT1 off
        api.get<void (*)()>("glPopAttrib")();
        light1_on[k] = api.get<GLboolean (*)(GLenum)>("glIsEnabled")(GL_LIGHT1);
    }
    CHECK_FALSE(light1_on[0]); // Mesa's: the enable group holds no light enables
    CHECK(light1_on[1]);       // the GL text's
}
