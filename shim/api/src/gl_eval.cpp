// Evaluators: glMap1/glMap2 and their queries, glMapGrid, glEvalCoord, glEvalPoint and glEvalMesh, as Mesa 22.3
// runs them (main/eval.c for the maps and grids, vbo's EvalCoord and EvalMesh for the evaluation and the
// primitives, dlist.c for what a display list keeps; docs/mesa-facts.md, "Evaluators"). The arithmetic is
// ffshim/eval.h's. Evaluated vertices go through the ordinary glBegin/glEnd path with the evaluated attributes;
// the current colour, normal and texture coordinate stay as they were.
#include "gl_common.h"

#include <cmath>
#include <optional>
#include <vector>

namespace ffshim::api {

namespace {

using ffshim::EvalMap;

// The control points of a glMap call packed u major: point (i, j) is at points + i * ustride + j * vstride.
template <typename T>
std::vector<float> pack_points(const T* points, int comps, int ustride, int uorder, int vstride, int vorder) {
    std::vector<float> out;
    out.reserve(std::size_t(uorder) * vorder * comps);
    for (int i = 0; i < uorder; ++i)
        for (int j = 0; j < vorder; ++j) {
            const T* p = points + std::ptrdiff_t(i) * ustride + std::ptrdiff_t(j) * vstride;
            for (int k = 0; k < comps; ++k) out.push_back(static_cast<float>(p[k]));
        }
    return out;
}

// glMap1 / glMap2 after the begin/end check, with Mesa's checks in Mesa's order; `packed` the control points already
// packed, or nullptr where the caller passed none.
void set_map(osmesa_context* c, int dims, GLenum target, float u1, float u2, GLint ustride, GLint uorder, float v1,
             float v2, GLint vstride, GLint vorder, bool have_points, const std::vector<float>& packed) {
    if (u1 == u2) FF_ERROR(GL_INVALID_VALUE);
    if (dims == 2 && v1 == v2) FF_ERROR(GL_INVALID_VALUE);
    if (uorder < 1 || uorder > kMaxEvalOrder) FF_ERROR(GL_INVALID_VALUE);
    if (dims == 2 && (vorder < 1 || vorder > kMaxEvalOrder)) FF_ERROR(GL_INVALID_VALUE);
    if (dims == 1 && !have_points) FF_ERROR(GL_INVALID_VALUE); // glMap1 checks the pointer, glMap2 does not
    const int index = eval_target_index(target, dims);
    if (index < 0) FF_ERROR(GL_INVALID_ENUM);
    const int k = eval_components(index);
    if (ustride < k) FF_ERROR(GL_INVALID_VALUE);
    if (dims == 2 && vstride < k) FF_ERROR(GL_INVALID_VALUE);
    auto& maps = dims == 1 ? c->map1 : c->map2;
    maps[static_cast<std::size_t>(index)] =
        make_eval_map(index, dims, uorder, dims == 1 ? 1 : vorder, u1, u2, v1, v2, have_points ? packed.data() : nullptr);
}

template <typename T>
void map_call(osmesa_context* c, int dims, GLenum target, float u1, float u2, GLint ustride, GLint uorder, float v1,
              float v2, GLint vstride, GLint vorder, const T* points) {
    const int index = eval_target_index(target, dims);
    if (dims == 1) vorder = 1, vstride = 0;
    if (c->lists.compiling && !c->lists.replaying) {
        // A display list copies the points now, with the caller's strides, and replays glMap on the copy with the
        // strides of packed points (dlist.c): the errors come at execution, and a bad stride is none then.
        const int k = index < 0 ? 0 : eval_components(index);
        const bool copy = index >= 0 && points && uorder >= 1 && uorder <= kMaxEvalOrder && vorder >= 1 &&
                          vorder <= kMaxEvalOrder && ustride >= 0 && vstride >= 0;
        std::vector<float> packed;
        if (copy) packed = pack_points(points, k, ustride, uorder, vstride, vorder);
        const GLint us = dims == 1 ? k : k * vorder, vs = k;
        const bool negative_stride = points && (ustride < 0 || vstride < 0);
        if (record(c, [=] {
                osmesa_context* cc = current();
                if (!cc) return;
                if (cc->in_begin_end) return set_error(cc, GL_INVALID_OPERATION);
                // A negative stride: Mesa copies from before the caller's pointer; not modelled, the call fails.
                if (negative_stride) return set_error(cc, GL_INVALID_VALUE);
                set_map(cc, dims, target, u1, u2, us, uorder, v1, v2, vs, vorder, copy, packed);
            }))
            return;
    }
    FF_OUTSIDE_BEGIN_END();
    const bool usable = points && index >= 0 && uorder >= 1 && uorder <= kMaxEvalOrder && vorder >= 1 &&
                        vorder <= kMaxEvalOrder && ustride >= eval_components(index) &&
                        (dims == 1 || vstride >= eval_components(index));
    const std::vector<float> packed =
        usable ? pack_points(points, eval_components(index), ustride, uorder, vstride, vorder) : std::vector<float>{};
    set_map(c, dims, target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, points != nullptr, packed);
}

// The map of each attribute glEvalCoord evaluates, or nullptr (vbo_exec_eval_update: texture coordinates 4, 3, 2, 1
// in that order of priority, vertex 4 before 3; the index map is never evaluated).
struct ActiveMaps {
    EvalMap* color = nullptr;
    EvalMap* normal = nullptr;
    EvalMap* texcoord = nullptr;
    int texcoord_size = 0;
    EvalMap* vertex = nullptr;
    int vertex_size = 0;
};

ActiveMaps active_maps(osmesa_context* c, int dims) {
    const auto& on = dims == 1 ? c->st.eval.map1 : c->st.eval.map2;
    auto& maps = dims == 1 ? c->map1 : c->map2;
    ActiveMaps a;
    if (on[kEvalColor4]) a.color = &maps[kEvalColor4];
    for (int t = kEvalTexture4; t >= kEvalTexture1; --t)
        if (on[static_cast<std::size_t>(t)]) {
            a.texcoord = &maps[static_cast<std::size_t>(t)];
            a.texcoord_size = eval_components(t);
            break;
        }
    if (on[kEvalNormal]) a.normal = &maps[kEvalNormal];
    if (on[kEvalVertex4]) a.vertex = &maps[kEvalVertex4], a.vertex_size = 4;
    else if (on[kEvalVertex3]) a.vertex = &maps[kEvalVertex3], a.vertex_size = 3;
    return a;
}

// An evaluated colour under colour material: as after a glColor, the tracked terms follow the vertex colours, also
// those that a glMaterial before glEnable(GL_COLOR_MATERIAL) kept (measured: Mesa lights evaluated vertices with
// the evaluated colour's alpha as diffuse alpha there; gl_light.cpp update_color_material).
void evaluated_color(osmesa_context* c) {
    if (!c->st.lighting.color_material || c->st.lighting.color_material_kept == 0) return;
    c->st.lighting.color_material_kept = 0;
    c->vertex_dirty = true;
}

// An attribute evaluated into (0, 0, 0, 1) with its first `size` components replaced.
glm::vec4 evaluate1(EvalMap& m, float u, int size) {
    float data[4] = {0, 0, 0, 1};
    if (m.has_points) eval_horner_curve(m.points.data(), data, (u - m.u1) * m.du, unsigned(size), unsigned(m.uorder));
    return {data[0], data[1], data[2], data[3]};
}
glm::vec4 evaluate2(EvalMap& m, float u, float v, int size) {
    float data[4] = {0, 0, 0, 1};
    if (m.has_points)
        eval_horner_surface(m.points.data(), data, (u - m.u1) * m.du, (v - m.v1) * m.dv, unsigned(size),
                            unsigned(m.uorder), unsigned(m.vorder));
    return {data[0], data[1], data[2], data[3]};
}

void eval_coord1(osmesa_context* c, float u) {
    const ActiveMaps a = active_maps(c, 1);
    if (!a.vertex) return; // no vertex map: glEvalCoord1 does nothing
    if (a.color) {
        evaluated_color(c);
        vbo_color_attribute(c); // vbo_exec_do_EvalCoord: the evaluated colour is a vertex attribute
    }
    const glm::vec4 color = a.color ? evaluate1(*a.color, u, 4) : c->st.current_color;
    const glm::vec3 normal = a.normal ? glm::vec3(evaluate1(*a.normal, u, 3)) : c->st.current_normal;
    const glm::vec4 texcoord = a.texcoord ? evaluate1(*a.texcoord, u, a.texcoord_size) : c->current_texcoord;
    if (!a.vertex->has_points) return; // Mesa dereferences the missing points
    emit_vertex(c, evaluate1(*a.vertex, u, a.vertex_size), normal, color, texcoord);
}

void eval_coord2(osmesa_context* c, float u, float v) {
    const ActiveMaps a = active_maps(c, 2);
    if (!a.vertex) return;
    if (a.color) {
        evaluated_color(c);
        vbo_color_attribute(c); // vbo_exec_do_EvalCoord: the evaluated colour is a vertex attribute
    }
    const glm::vec4 color = a.color ? evaluate2(*a.color, u, v, 4) : c->st.current_color;
    glm::vec3 normal = a.normal ? glm::vec3(evaluate2(*a.normal, u, v, 3)) : c->st.current_normal;
    const glm::vec4 texcoord = a.texcoord ? evaluate2(*a.texcoord, u, v, a.texcoord_size) : c->current_texcoord;
    EvalMap& m = *a.vertex;
    if (!m.has_points) return;
    if (!c->st.auto_normal) return emit_vertex(c, evaluate2(m, u, v, a.vertex_size), normal, color, texcoord);
    // GL_AUTO_NORMAL: the point and its partial derivative directions by de Casteljau (not Horner: the point's bits
    // differ), with w folded in for a 4-component map, their cross product normalised in float (a zero product stays
    // zero), which replaces any MAP2_NORMAL value.
    float p[4] = {0, 0, 0, 1}, du[4] = {}, dv[4] = {};
    eval_de_casteljau_surface(m.points.data(), p, du, dv, (u - m.u1) * m.du, (v - m.v1) * m.dv,
                              unsigned(a.vertex_size), unsigned(m.uorder), unsigned(m.vorder));
    if (a.vertex_size == 4) {
        for (int k = 0; k < 3; ++k) du[k] = du[k] * p[3] - du[3] * p[k];
        for (int k = 0; k < 3; ++k) dv[k] = dv[k] * p[3] - dv[3] * p[k];
    }
    normal = {du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2], du[0] * dv[1] - du[1] * dv[0]};
    const float length2 = normal.x * normal.x + normal.y * normal.y + normal.z * normal.z;
    if (length2 != 0.0f) {
        const float inv = 1.0f / std::sqrt(length2);
        normal = {normal.x * inv, normal.y * inv, normal.z * inv};
    }
    emit_vertex(c, {p[0], p[1], p[2], p[3]}, normal, color, texcoord);
}

void eval_mesh1(osmesa_context* c, GLenum mode, GLint i1, GLint i2) {
    GLenum prim;
    switch (mode) {
    case GL_POINT: prim = GL_POINTS; break;
    case GL_LINE: prim = GL_LINE_STRIP; break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
    if (!c->st.eval.map1[kEvalVertex3] && !c->st.eval.map1[kEvalVertex4]) return;
    const float du = c->st.eval.grid1.du;
    float u = c->st.eval.grid1.u1 + static_cast<float>(i1) * du;
    begin_primitive(c, prim);
    for (GLint i = i1; i <= i2; ++i, u += du) eval_coord1(c, u);
    end_primitive(c);
}

// Mesa's loops: the parameters step by adding the grid's step (not i * step), a strip's second row is v + dv.
void eval_mesh2(osmesa_context* c, GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2) {
    if (mode != GL_POINT && mode != GL_LINE && mode != GL_FILL) FF_ERROR(GL_INVALID_ENUM);
    if (!c->st.eval.map2[kEvalVertex3] && !c->st.eval.map2[kEvalVertex4]) return;
    const ffshim::EvalGrid& g = c->st.eval.grid2;
    const float du = g.du, dv = g.dv;
    const float v1 = g.v1 + static_cast<float>(j1) * dv;
    const float u1 = g.u1 + static_cast<float>(i1) * du;
    float u, v;
    GLint i, j;
    switch (mode) {
    case GL_POINT:
        begin_primitive(c, GL_POINTS);
        for (v = v1, j = j1; j <= j2; ++j, v += dv)
            for (u = u1, i = i1; i <= i2; ++i, u += du) eval_coord2(c, u, v);
        end_primitive(c);
        break;
    case GL_LINE:
        for (v = v1, j = j1; j <= j2; ++j, v += dv) {
            begin_primitive(c, GL_LINE_STRIP);
            for (u = u1, i = i1; i <= i2; ++i, u += du) eval_coord2(c, u, v);
            end_primitive(c);
        }
        for (u = u1, i = i1; i <= i2; ++i, u += du) {
            begin_primitive(c, GL_LINE_STRIP);
            for (v = v1, j = j1; j <= j2; ++j, v += dv) eval_coord2(c, u, v);
            end_primitive(c);
        }
        break;
    default:
        for (v = v1, j = j1; j < j2; ++j, v += dv) {
            begin_primitive(c, GL_TRIANGLE_STRIP);
            for (u = u1, i = i1; i <= i2; ++i, u += du) {
                eval_coord2(c, u, v);
                eval_coord2(c, u, v + dv);
            }
            end_primitive(c);
        }
    }
}

// glGetMap: Mesa checks the target, then the query; the integer form rounds (lroundf).
template <typename T, typename Convert>
void get_map(GLenum target, GLenum query, T* v, Convert convert) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    int dims = 1, index = eval_target_index(target, 1);
    if (index < 0) dims = 2, index = eval_target_index(target, 2);
    if (index < 0) FF_ERROR(GL_INVALID_ENUM);
    const EvalMap& m = (dims == 1 ? c->map1 : c->map2)[static_cast<std::size_t>(index)];
    switch (query) {
    case GL_COEFF: {
        if (!m.has_points || !v) return;
        const std::size_t n = std::size_t(m.uorder) * m.vorder * eval_components(index);
        for (std::size_t i = 0; i < n; ++i) v[i] = convert(m.points[i]);
        return;
    }
    case GL_ORDER:
        if (!v) return;
        v[0] = static_cast<T>(m.uorder);
        if (dims == 2) v[1] = static_cast<T>(m.vorder);
        return;
    case GL_DOMAIN:
        if (!v) return;
        v[0] = convert(m.u1);
        v[1] = convert(m.u2);
        if (dims == 2) v[2] = convert(m.v1), v[3] = convert(m.v2);
        return;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
}

} // namespace

bool* eval_cap(osmesa_context* c, GLenum cap) {
    if (const int i = eval_target_index(cap, 1); i >= 0) return &c->st.eval.map1[static_cast<std::size_t>(i)];
    if (const int i = eval_target_index(cap, 2); i >= 0) return &c->st.eval.map2[static_cast<std::size_t>(i)];
    return nullptr;
}

bool eval_query(const osmesa_context* c, GLenum pname, std::vector<double>& v) {
    const ffshim::EvalAttrib& e = c->st.eval;
    switch (pname) {
    case GL_MAP1_GRID_DOMAIN: v = {e.grid1.u1, e.grid1.u2}; return true;
    case GL_MAP1_GRID_SEGMENTS: v = {double(e.grid1.un)}; return true;
    case GL_MAP2_GRID_DOMAIN: v = {e.grid2.u1, e.grid2.u2, e.grid2.v1, e.grid2.v2}; return true;
    case GL_MAP2_GRID_SEGMENTS: v = {double(e.grid2.un), double(e.grid2.vn)}; return true;
    case GL_MAX_EVAL_ORDER: v = {double(kMaxEvalOrder)}; return true;
    default: return false;
    }
}

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

void Map1f(GLenum target, GLfloat u1, GLfloat u2, GLint stride, GLint order, const GLfloat* points) {
    FF_CTX();
    map_call(c, 1, target, u1, u2, stride, order, 0.0f, 1.0f, 0, 1, points);
}
void Map1d(GLenum target, GLdouble u1, GLdouble u2, GLint stride, GLint order, const GLdouble* points) {
    FF_CTX();
    map_call(c, 1, target, static_cast<float>(u1), static_cast<float>(u2), stride, order, 0.0f, 1.0f, 0, 1, points);
}
void Map2f(GLenum target, GLfloat u1, GLfloat u2, GLint ustride, GLint uorder, GLfloat v1, GLfloat v2, GLint vstride,
           GLint vorder, const GLfloat* points) {
    FF_CTX();
    map_call(c, 2, target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, points);
}
void Map2d(GLenum target, GLdouble u1, GLdouble u2, GLint ustride, GLint uorder, GLdouble v1, GLdouble v2,
           GLint vstride, GLint vorder, const GLdouble* points) {
    FF_CTX();
    map_call(c, 2, target, static_cast<float>(u1), static_cast<float>(u2), ustride, uorder, static_cast<float>(v1),
             static_cast<float>(v2), vstride, vorder, points);
}

void MapGrid1f(GLint un, GLfloat u1, GLfloat u2) {
    FF_CTX();
    FF_SAVE(MapGrid1f(un, u1, u2));
    FF_OUTSIDE_BEGIN_END();
    if (un < 1) FF_ERROR(GL_INVALID_VALUE);
    ffshim::EvalGrid& g = c->st.eval.grid1;
    g.un = un;
    g.u1 = u1;
    g.u2 = u2;
    g.du = (u2 - u1) / static_cast<float>(un);
}
void MapGrid1d(GLint un, GLdouble u1, GLdouble u2) { MapGrid1f(un, static_cast<float>(u1), static_cast<float>(u2)); }

void MapGrid2f(GLint un, GLfloat u1, GLfloat u2, GLint vn, GLfloat v1, GLfloat v2) {
    FF_CTX();
    FF_SAVE(MapGrid2f(un, u1, u2, vn, v1, v2));
    FF_OUTSIDE_BEGIN_END();
    if (un < 1 || vn < 1) FF_ERROR(GL_INVALID_VALUE);
    ffshim::EvalGrid& g = c->st.eval.grid2;
    g.un = un;
    g.u1 = u1;
    g.u2 = u2;
    g.du = (u2 - u1) / static_cast<float>(un);
    g.vn = vn;
    g.v1 = v1;
    g.v2 = v2;
    g.dv = (v2 - v1) / static_cast<float>(vn);
}
void MapGrid2d(GLint un, GLdouble u1, GLdouble u2, GLint vn, GLdouble v1, GLdouble v2) {
    MapGrid2f(un, static_cast<float>(u1), static_cast<float>(u2), vn, static_cast<float>(v1), static_cast<float>(v2));
}

void EvalCoord1f(GLfloat u) {
    FF_CTX();
    FF_SAVE(EvalCoord1f(u));
    eval_coord1(c, u);
}
void EvalCoord1d(GLdouble u) { EvalCoord1f(static_cast<float>(u)); }
void EvalCoord1fv(const GLfloat* u) { EvalCoord1f(u[0]); }
void EvalCoord1dv(const GLdouble* u) { EvalCoord1f(static_cast<float>(u[0])); }

void EvalCoord2f(GLfloat u, GLfloat v) {
    FF_CTX();
    FF_SAVE(EvalCoord2f(u, v));
    eval_coord2(c, u, v);
}
void EvalCoord2d(GLdouble u, GLdouble v) { EvalCoord2f(static_cast<float>(u), static_cast<float>(v)); }
void EvalCoord2fv(const GLfloat* u) { EvalCoord2f(u[0], u[1]); }
void EvalCoord2dv(const GLdouble* u) { EvalCoord2f(static_cast<float>(u[0]), static_cast<float>(u[1])); }

// glEvalPoint: the step computed afresh from the grid's ends, the parameter i * step + u1 (not glEvalMesh's sums).
void EvalPoint1(GLint i) {
    FF_CTX();
    FF_SAVE(EvalPoint1(i));
    const ffshim::EvalGrid& g = c->st.eval.grid1;
    const float du = (g.u2 - g.u1) / static_cast<float>(g.un);
    eval_coord1(c, static_cast<float>(i) * du + g.u1);
}
void EvalPoint2(GLint i, GLint j) {
    FF_CTX();
    FF_SAVE(EvalPoint2(i, j));
    const ffshim::EvalGrid& g = c->st.eval.grid2;
    const float du = (g.u2 - g.u1) / static_cast<float>(g.un);
    const float dv = (g.v2 - g.v1) / static_cast<float>(g.vn);
    eval_coord2(c, static_cast<float>(i) * du + g.u1, static_cast<float>(j) * dv + g.v1);
}

void EvalMesh1(GLenum mode, GLint i1, GLint i2) {
    FF_CTX();
    FF_SAVE(EvalMesh1(mode, i1, i2));
    FF_OUTSIDE_BEGIN_END();
    eval_mesh1(c, mode, i1, i2);
}
void EvalMesh2(GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2) {
    FF_CTX();
    FF_SAVE(EvalMesh2(mode, i1, i2, j1, j2));
    FF_OUTSIDE_BEGIN_END();
    eval_mesh2(c, mode, i1, i2, j1, j2);
}

void GetMapfv(GLenum target, GLenum query, GLfloat* v) {
    get_map(target, query, v, [](float f) { return f; });
}
void GetMapdv(GLenum target, GLenum query, GLdouble* v) {
    get_map(target, query, v, [](float f) { return static_cast<double>(f); });
}
void GetMapiv(GLenum target, GLenum query, GLint* v) {
    get_map(target, query, v, [](float f) { return static_cast<GLint>(std::lround(f)); });
}

} // namespace ffshim::gl
