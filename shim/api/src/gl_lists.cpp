// Display lists: recorded closures of the compiled calls (src/mesa/main/dlist.c semantics for
// GL_COMPILE and GL_COMPILE_AND_EXECUTE; queries, client state and glFinish are never compiled).
#include "gl_common.h"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace ffshim::api {

namespace {

// The primitives GL_COMPILE_AND_EXECUTE deferred, run now in the order compiled (vbo_save_api.c compile_vertex_list:
// the vertex list compiled since the last flush is executed through the immediate-mode path when the list flushes).
void flush_deferred(osmesa_context* c) {
    ListState& l = c->lists;
    if (l.deferred.empty()) return;
    std::vector<ListCommand> cmds;
    cmds.swap(l.deferred);
    const bool was = l.replaying;
    l.replaying = true;
    for (const ListCommand& cmd : cmds) cmd();
    l.replaying = was;
}

// Mesa's display-list compiler defers the primitives of GL_COMPILE_AND_EXECUTE; shim:spec executes every command as
// it is compiled, as GL says.
bool defers_primitives(const osmesa_context* c) {
    return c->lists.mode == GL_COMPILE_AND_EXECUTE && c->arithmetic.profile != ffshim::Profile::spec;
}

} // namespace

// Mesa 22.3 in GL_COMPILE_AND_EXECUTE (measured: docs/mesa-facts.md, "Display lists compiled and executed"): the
// vertices of glBegin/glEnd, glRect and the array draws go into the list's vertex store and are executed when the list
// next flushes it: at a compiled state call, before the call runs (SAVE_FLUSH_VERTICES), or at glEndList. glMaterial
// outside glBegin/glEnd runs before it flushes (save_Materialfv), so the primitives before it take its material.
// Calls that are not compiled (queries, glFlush, glFinish) flush nothing.
bool record(osmesa_context* c, ListCommand cmd, ListCall kind) {
    ListState& l = c->lists;
    if (!l.compiling || l.replaying) return false;
    if (!defers_primitives(c)) {
        l.pending.push_back(std::move(cmd));
        return l.mode == GL_COMPILE;
    }
    const bool waits = l.in_primitive || kind == ListCall::begin || kind == ListCall::primitive;
    if (kind == ListCall::begin) l.in_primitive = true;
    if (kind == ListCall::end) l.in_primitive = false;
    if (waits) {
        l.pending.push_back(cmd);
        l.deferred.push_back(std::move(cmd));
        return true;
    }
    if (kind != ListCall::material) flush_deferred(c);
    l.pending.push_back(std::move(cmd));
    return false;
}

void list_material_executed(osmesa_context* c, GLenum face, GLenum pname, const GLfloat* params) {
    ListState& l = c->lists;
    if (!l.compiling || l.replaying || l.in_primitive || !defers_primitives(c)) return;
    int attr = 0, args = 4;
    switch (pname) {
    case GL_EMISSION: attr = 0; break;
    case GL_AMBIENT: attr = 1; break;
    case GL_DIFFUSE: attr = 2; break;
    case GL_SPECULAR: attr = 3; break;
    case GL_AMBIENT_AND_DIFFUSE: attr = 1; break;
    case GL_SHININESS: attr = 4, args = 1; break;
    case GL_COLOR_INDEXES: attr = 5, args = 3; break;
    default: return; // a compile error: nothing stored, nothing flushed
    }
    if (face != GL_FRONT && face != GL_BACK && face != GL_FRONT_AND_BACK) return;
    const int attrs = pname == GL_AMBIENT_AND_DIFFUSE ? 2 : 1;
    glm::vec4 v{0.0f};
    for (int k = 0; k < args; ++k) v[k] = params[k];
    bool changed = false;
    for (int a = attr; a < attr + attrs; ++a)
        for (int f = 0; f < 2; ++f) {
            if ((f == 0 && face == GL_BACK) || (f == 1 && face == GL_FRONT)) continue;
            const std::size_t i = static_cast<std::size_t>(2 * a + f);
            bool same = l.compiled_material_size[i] == args;
            for (int k = 0; same && k < args; ++k)
                same = std::bit_cast<std::uint32_t>(l.compiled_material[i][k]) == std::bit_cast<std::uint32_t>(v[k]);
            if (same) continue;
            l.compiled_material_size[i] = args;
            l.compiled_material[i] = v;
            changed = true;
        }
    if (changed) flush_deferred(c);
}

namespace {

void execute(osmesa_context* c, GLuint list) {
    auto it = c->lists.lists.find(list);
    if (it == c->lists.lists.end()) return;
    if (c->lists.call_depth >= kMaxListNesting) return;
    const std::vector<ListCommand> cmds = it->second; // a list may delete or redefine itself
    const bool was = c->lists.replaying;
    c->lists.replaying = true;
    ++c->lists.call_depth;
    for (const ListCommand& cmd : cmds) cmd();
    --c->lists.call_depth;
    c->lists.replaying = was;
}

// The first name of count consecutive unused names, as Mesa's name table finds it: the name after the highest
// ever used (deleting never lowers it) while that leaves room below the largest key, else the lowest run of
// unused names in 1 .. kLargestListKey - 1; 0 when there is none.
GLuint free_name_block(const ListState& state, GLuint count) {
    if (kLargestListKey - count > state.highest_name) return state.highest_name + 1;
    GLuint start = 1;
    for (const auto& [name, commands] : state.lists) {
        if (name >= kLargestListKey) break;
        if (name >= start && name - start >= count) return start;
        if (name >= start) start = name + 1;
    }
    return kLargestListKey - start >= count ? start : 0;
}

} // namespace

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

GLuint GenLists(GLsizei range) {
    FF_CTX(0);
    FF_OUTSIDE_BEGIN_END(0);
    if (range < 0) FF_ERROR(GL_INVALID_VALUE, 0);
    if (range == 0) return 0;
    const GLuint count = static_cast<GLuint>(range);
    // More names than memory could hold: Mesa would try to allocate them all (docs/mesa-facts.md).
    if (count > kMaxGeneratedListNames) FF_ERROR(GL_OUT_OF_MEMORY, 0);
    const GLuint base = free_name_block(c->lists, count);
    if (base == 0) return 0;
    for (GLuint i = 0; i < count; ++i) c->lists.lists[base + i];
    c->lists.highest_name = std::max(c->lists.highest_name, base + count - 1);
    return base;
}

void NewList(GLuint list, GLenum mode) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    if (list == 0) FF_ERROR(GL_INVALID_VALUE);
    if (mode != GL_COMPILE && mode != GL_COMPILE_AND_EXECUTE) FF_ERROR(GL_INVALID_ENUM);
    if (c->lists.compiling) FF_ERROR(GL_INVALID_OPERATION);
    c->lists.compiling = list;
    c->lists.mode = mode;
    c->lists.pending.clear();
    c->lists.deferred.clear();
    c->lists.in_primitive = false;
    c->lists.compiled_material_size = {};
}

void EndList() {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    if (!c->lists.compiling) FF_ERROR(GL_INVALID_OPERATION);
    flush_deferred(c); // _mesa_EndList flushes the list's vertices (in GL_COMPILE_AND_EXECUTE: runs them)
    c->lists.in_primitive = false;
    c->lists.lists[c->lists.compiling] = std::move(c->lists.pending);
    c->lists.highest_name = std::max(c->lists.highest_name, c->lists.compiling);
    c->lists.pending.clear();
    c->lists.compiling = 0;
    c->lists.mode = 0;
}

void CallList(GLuint list) {
    FF_CTX();
    // save_CallList: after it the compiler no longer knows the material (invalidate_saved_current_state).
    if (c->lists.compiling && !c->lists.replaying) c->lists.compiled_material_size = {};
    FF_SAVE(CallList(list));
    if (list == 0) FF_ERROR(GL_INVALID_VALUE);
    execute(c, list);
}

void CallLists(GLsizei n, GLenum type, const GLvoid* lists) {
    FF_CTX();
    if (n < 0) FF_ERROR(GL_INVALID_VALUE);
    if (type != GL_UNSIGNED_BYTE && type != GL_UNSIGNED_SHORT && type != GL_UNSIGNED_INT && type != GL_BYTE &&
        type != GL_SHORT && type != GL_INT)
        FF_ERROR(GL_INVALID_ENUM);
    for (GLsizei i = 0; i < n && lists; ++i) {
        long v = 0;
        switch (type) {
        case GL_UNSIGNED_BYTE: v = static_cast<const GLubyte*>(lists)[i]; break;
        case GL_BYTE: v = static_cast<const GLbyte*>(lists)[i]; break;
        case GL_UNSIGNED_SHORT: v = static_cast<const GLushort*>(lists)[i]; break;
        case GL_SHORT: v = static_cast<const GLshort*>(lists)[i]; break;
        case GL_UNSIGNED_INT: v = static_cast<long>(static_cast<const GLuint*>(lists)[i]); break;
        default: v = static_cast<const GLint*>(lists)[i]; break;
        }
        CallList(static_cast<GLuint>(c->st.list_base + v));
    }
}

void ListBase(GLuint base) {
    FF_CTX();
    FF_SAVE(ListBase(base));
    FF_OUTSIDE_BEGIN_END();
    c->st.list_base = base;
}

void DeleteLists(GLuint list, GLsizei range) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    if (range < 0) FF_ERROR(GL_INVALID_VALUE);
    // Mesa deletes the names list <= name < list + range in GLuint arithmetic: a range that wraps past the
    // last name deletes nothing. Only the names in use are visited, so a huge range costs no more than a small.
    const GLuint end = list + static_cast<GLuint>(range);
    if (end <= list) return;
    auto& lists = c->lists.lists;
    lists.erase(lists.lower_bound(list), lists.lower_bound(end));
}

GLboolean IsList(GLuint list) {
    FF_CTX(GL_FALSE);
    FF_OUTSIDE_BEGIN_END(GL_FALSE);
    return c->lists.lists.count(list) ? GL_TRUE : GL_FALSE;
}

} // namespace ffshim::gl
