// Feedback and selection mode: glRenderMode, the feedback and selection buffers, the name stack and their queries,
// as Mesa 22.3 gives them (its feedback.c over the state tracker's draw pipeline, st_cb_feedback.c). What each call
// does, and where Mesa departs from the GL text, is measured in docs/mesa-facts.md, "Feedback and selection".
#include "gl_common.h"

#include <cmath>
#include <cstdint>

namespace ffshim::api {
namespace {

// What each feedback type writes per vertex (feedback.c's FB_3D, FB_4D, FB_COLOR, FB_TEXTURE).
struct FeedbackLayout {
    bool z = false, w = false, color = false, texture = false;
};

bool feedback_layout(GLenum type, FeedbackLayout& out) {
    switch (type) {
    case GL_2D: out = {}; return true;
    case GL_3D: out = {true, false, false, false}; return true;
    case GL_3D_COLOR: out = {true, false, true, false}; return true;
    case GL_3D_COLOR_TEXTURE: out = {true, false, true, true}; return true;
    case GL_4D_COLOR_TEXTURE: out = {true, true, true, true}; return true;
    default: return false;
    }
}

// One value into the feedback buffer: written while it fits, counted always (the count past the size is how
// glRenderMode knows to return -1).
void feedback_token(RenderModeState& r, GLfloat value) {
    if (r.feedback_count < r.feedback_size) r.feedback_buffer[r.feedback_count] = value;
    ++r.feedback_count;
}

class FeedbackWriter final : public FeedbackSink {
  public:
    explicit FeedbackWriter(RenderModeState& r) : r_(r) { feedback_layout(r.feedback_type, layout_); }
    void point(const FeedbackVertex& v) override {
        feedback_token(r_, static_cast<GLfloat>(GL_POINT_TOKEN));
        vertex(v);
    }
    // st_cb_feedback.c writes GL_LINE_RESET_TOKEN only when the draw module resets the line stipple, which it
    // never does here: every line is a GL_LINE_TOKEN (measured).
    void line(const FeedbackVertex& v0, const FeedbackVertex& v1) override {
        feedback_token(r_, static_cast<GLfloat>(GL_LINE_TOKEN));
        vertex(v0);
        vertex(v1);
    }
    void triangle(const FeedbackVertex& v0, const FeedbackVertex& v1, const FeedbackVertex& v2) override {
        feedback_token(r_, static_cast<GLfloat>(GL_POLYGON_TOKEN));
        feedback_token(r_, 3.0f);
        vertex(v0);
        vertex(v1);
        vertex(v2);
    }

  private:
    void vertex(const FeedbackVertex& v) {
        feedback_token(r_, v.window.x);
        feedback_token(r_, v.window.y);
        if (layout_.z) feedback_token(r_, v.window.z);
        if (layout_.w) feedback_token(r_, v.window.w);
        if (layout_.color)
            for (int k = 0; k < 4; ++k) feedback_token(r_, v.color[k]);
        if (layout_.texture)
            for (int k = 0; k < 4; ++k) feedback_token(r_, v.texcoord[k]);
    }
    RenderModeState& r_;
    FeedbackLayout layout_;
};

// feedback.c _mesa_update_hitflag: each vertex of a surviving primitive widens the pending hit's z range.
class HitRecorder final : public FeedbackSink {
  public:
    explicit HitRecorder(RenderModeState& r) : r_(r) {}
    void point(const FeedbackVertex& v) override { hit(v); }
    void line(const FeedbackVertex& v0, const FeedbackVertex& v1) override {
        hit(v0);
        hit(v1);
    }
    void triangle(const FeedbackVertex& v0, const FeedbackVertex& v1, const FeedbackVertex& v2) override {
        hit(v0);
        hit(v1);
        hit(v2);
    }

  private:
    void hit(const FeedbackVertex& v) {
        const float z = v.window.z;
        r_.hit = true;
        if (z < r_.hit_min_z) r_.hit_min_z = z;
        if (z > r_.hit_max_z) r_.hit_max_z = z;
    }
    RenderModeState& r_;
};

void select_record(RenderModeState& r, GLuint value) {
    if (r.select_count < r.select_size) r.select_buffer[r.select_count] = value;
    ++r.select_count;
}

// feedback.c write_hit_record scales z by (GLfloat)0xffffffffu, which is 2^32, in float, and converts the product
// with x86-64's cvttss2si to a 64-bit integer of which GLuint keeps the low 32 bits: z = 1 gives 2^32, hence 0.
GLuint hit_depth(float z) {
    const float scaled = 4294967296.0f * z;
    if (!(scaled > -9.2e18f && scaled < 9.2e18f)) return 0; // cvttss2si's 0x8000000000000000: low bits 0
    return static_cast<GLuint>(static_cast<std::uint64_t>(static_cast<std::int64_t>(scaled)));
}

void write_hit_record(RenderModeState& r) {
    const GLuint zmin = hit_depth(r.hit_min_z), zmax = hit_depth(r.hit_max_z);
    select_record(r, static_cast<GLuint>(r.name_depth));
    select_record(r, zmin);
    select_record(r, zmax);
    for (int i = 0; i < r.name_depth; ++i) select_record(r, r.names[static_cast<std::size_t>(i)]);
    ++r.hits;
    r.hit = false;
    r.hit_min_z = 1.0f;
    r.hit_max_z = -1.0f;
}

} // namespace

void feedback_vertices(osmesa_context* c, GLenum mode, std::span<const VertexOut> vertices, const RasterState& rs) {
    RenderModeState& r = c->render;
    if (r.mode == GL_SELECT) {
        HitRecorder sink(r);
        ffshim::feedback(c->fb, mode, vertices, {}, rs, c->arithmetic, c->feedback_clip_slots, sink);
        return;
    }
    // One texture coordinate per vertex where glVertex recorded them, else the current one for all (arrays,
    // display lists).
    std::vector<glm::vec4> texcoords;
    if (c->texcoords.size() != vertices.size()) texcoords.assign(vertices.size(), c->current_texcoord);
    FeedbackWriter sink(r);
    ffshim::feedback(c->fb, mode, vertices, texcoords.empty() ? std::span<const glm::vec4>(c->texcoords) : texcoords,
                     rs, c->arithmetic, c->feedback_clip_slots, sink);
}

bool feedback_query(const osmesa_context* c, GLenum pname, std::vector<double>& v) {
    const RenderModeState& r = c->render;
    switch (pname) {
    case GL_RENDER_MODE: v = {double(r.mode)}; return true;
    case GL_NAME_STACK_DEPTH: v = {double(r.name_depth)}; return true;
    case GL_MAX_NAME_STACK_DEPTH: v = {double(kMaxNameStackDepth)}; return true;
    case GL_FEEDBACK_BUFFER_SIZE: v = {double(r.feedback_size)}; return true;
    case GL_FEEDBACK_BUFFER_TYPE: v = {double(r.feedback_type)}; return true;
    case GL_SELECTION_BUFFER_SIZE: v = {double(r.select_size)}; return true;
    default: return false;
    }
}

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

GLint RenderMode(GLenum mode) {
    FF_CTX(0);
    FF_OUTSIDE_BEGIN_END(0); // executed, never compiled into a display list
    RenderModeState& r = c->render;
    // Leaving the old mode comes first, even when the new one is refused (feedback.c _mesa_RenderMode).
    GLint result = 0;
    switch (r.mode) {
    case GL_SELECT:
        if (r.hit) write_hit_record(r);
        result = r.select_count > r.select_size ? -1 : r.hits;
        r.select_count = 0;
        r.hits = 0;
        r.name_depth = 0;
        break;
    case GL_FEEDBACK:
        result = r.feedback_count > r.feedback_size ? -1 : r.feedback_count;
        r.feedback_count = 0;
        break;
    default: break;
    }
    switch (mode) {
    case GL_RENDER: break;
    // Without a buffer: GL_INVALID_OPERATION, and Mesa enters the mode all the same (measured).
    case GL_SELECT:
        if (r.select_size == 0) set_error(c, GL_INVALID_OPERATION);
        break;
    case GL_FEEDBACK:
        if (r.feedback_size == 0) set_error(c, GL_INVALID_OPERATION);
        break;
    default: FF_ERROR(GL_INVALID_ENUM, 0);
    }
    r.mode = mode;
    return result;
}

void FeedbackBuffer(GLsizei size, GLenum type, GLfloat* buffer) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    RenderModeState& r = c->render;
    if (r.mode == GL_FEEDBACK) FF_ERROR(GL_INVALID_OPERATION);
    if (size < 0) FF_ERROR(GL_INVALID_VALUE);
    if (!buffer && size > 0) {
        r.feedback_size = 0; // Mesa drops the old buffer too
        FF_ERROR(GL_INVALID_VALUE);
    }
    FeedbackLayout layout;
    if (!feedback_layout(type, layout)) FF_ERROR(GL_INVALID_ENUM);
    r.feedback_type = type;
    r.feedback_size = size;
    r.feedback_buffer = buffer;
    r.feedback_count = 0;
}

void PassThrough(GLfloat token) {
    FF_CTX();
    FF_SAVE(PassThrough(token));
    FF_OUTSIDE_BEGIN_END();
    if (c->render.mode != GL_FEEDBACK) return;
    feedback_token(c->render, static_cast<GLfloat>(GL_PASS_THROUGH_TOKEN));
    feedback_token(c->render, token);
}

void SelectBuffer(GLsizei size, GLuint* buffer) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    RenderModeState& r = c->render;
    if (size < 0) FF_ERROR(GL_INVALID_VALUE);
    if (r.mode == GL_SELECT) FF_ERROR(GL_INVALID_OPERATION);
    r.select_buffer = buffer; // a null buffer is accepted, as in Mesa
    r.select_size = size;
    r.select_count = 0;
    r.hit = false;
    r.hit_min_z = 1.0f;
    r.hit_max_z = 0.0f;
}

void InitNames() {
    FF_CTX();
    FF_SAVE(InitNames());
    FF_OUTSIDE_BEGIN_END();
    RenderModeState& r = c->render;
    if (r.mode == GL_SELECT && r.hit) write_hit_record(r);
    // Outside selection mode, too, the stack is emptied.
    r.name_depth = 0;
    r.hit = false;
    r.hit_min_z = 1.0f;
    r.hit_max_z = 0.0f;
}

// The name calls outside selection mode: no error, no effect.
void LoadName(GLuint name) {
    FF_CTX();
    FF_SAVE(LoadName(name));
    FF_OUTSIDE_BEGIN_END();
    RenderModeState& r = c->render;
    if (r.mode != GL_SELECT) return;
    if (r.name_depth == 0) FF_ERROR(GL_INVALID_OPERATION);
    if (r.hit) write_hit_record(r);
    r.names[static_cast<std::size_t>(r.name_depth - 1)] = name;
}

void PushName(GLuint name) {
    FF_CTX();
    FF_SAVE(PushName(name));
    FF_OUTSIDE_BEGIN_END();
    RenderModeState& r = c->render;
    if (r.mode != GL_SELECT) return;
    if (r.hit) write_hit_record(r);
    if (r.name_depth >= kMaxNameStackDepth) FF_ERROR(GL_STACK_OVERFLOW);
    r.names[static_cast<std::size_t>(r.name_depth++)] = name;
}

void PopName() {
    FF_CTX();
    FF_SAVE(PopName());
    FF_OUTSIDE_BEGIN_END();
    RenderModeState& r = c->render;
    if (r.mode != GL_SELECT) return;
    if (r.hit) write_hit_record(r);
    if (r.name_depth == 0) FF_ERROR(GL_STACK_UNDERFLOW);
    --r.name_depth;
}

void GetPointerv(GLenum pname, GLvoid** params) {
    FF_CTX();
    FF_OUTSIDE_BEGIN_END();
    void* p = nullptr;
    switch (pname) {
    case GL_FEEDBACK_BUFFER_POINTER: p = c->render.feedback_buffer; break;
    case GL_SELECTION_BUFFER_POINTER: p = c->render.select_buffer; break;
    case GL_VERTEX_ARRAY_POINTER: p = const_cast<void*>(c->vertex_array.pointer); break;
    case GL_NORMAL_ARRAY_POINTER: p = const_cast<void*>(c->normal_array.pointer); break;
    case GL_COLOR_ARRAY_POINTER: p = const_cast<void*>(c->color_array.pointer); break;
    case GL_TEXTURE_COORD_ARRAY_POINTER: p = const_cast<void*>(c->texcoord_array.pointer); break;
    default: FF_ERROR(GL_INVALID_ENUM);
    }
    if (params) *params = p;
}

} // namespace ffshim::gl
