// Matrix stacks and the matrix commands, with Mesa's float arithmetic (src/mesa/math/m_matrix.c,
// src/mesa/main/matrix.c): products as matmul4, rotations built as _math_matrix_rotate builds them.
#include "gl_common.h"

#include "ffshim/light_math.h"

#include <cmath>

namespace ffshim::api {

namespace {

int stack_index(GLenum mode) {
    switch (mode) {
    case GL_MODELVIEW: return 0;
    case GL_PROJECTION: return 1;
    default: return 2; // GL_TEXTURE
    }
}

int max_depth(GLenum mode) {
    switch (mode) {
    case GL_MODELVIEW: return kMaxModelviewDepth;
    case GL_PROJECTION: return kMaxProjectionDepth;
    default: return kMaxTextureDepth;
    }
}

// matmul4: P(i,j) = A(i,0)*B(0,j) + A(i,1)*B(1,j) + A(i,2)*B(2,j) + A(i,3)*B(3,j), left to right.
void matmul4(float* p, const float* a, const float* b) {
    float r[16];
    for (int i = 0; i < 4; ++i) {
        const float ai0 = a[0 * 4 + i], ai1 = a[1 * 4 + i], ai2 = a[2 * 4 + i], ai3 = a[3 * 4 + i];
        for (int j = 0; j < 4; ++j)
            r[j * 4 + i] = ai0 * b[j * 4 + 0] + ai1 * b[j * 4 + 1] + ai2 * b[j * 4 + 2] + ai3 * b[j * 4 + 3];
    }
    std::memcpy(p, r, sizeof r);
}

namespace lm = ffshim::lightmath;

// matrix_multf's flags: the command's flag is or-ed in (and, for glMultMatrixf, MAT_DIRTY_FLAGS).
void mult(osmesa_context* c, const float* m, std::uint32_t flags) {
    top_flags(c) |= flags;
    float* t = &top(c)[0][0];
    matmul4(t, t, m);
    c->vertex_dirty = true;
}

} // namespace

glm::mat4& top(osmesa_context* c, GLenum mode) { return c->stacks[stack_index(mode)].back(); }
std::uint32_t& top_flags(osmesa_context* c, GLenum mode) { return c->stack_flags[stack_index(mode)].back(); }

void analyse_modelview(osmesa_context* c) {
    std::uint32_t& f = top_flags(c, GL_MODELVIEW);
    f = lm::MesaMatrix::analysed(&top(c, GL_MODELVIEW)[0][0], f).flags;
}

} // namespace ffshim::api

namespace ffshim::gl {
using namespace ffshim::api;

void MatrixMode(GLenum mode) {
    FF_CTX();
    FF_SAVE(MatrixMode(mode));
    FF_OUTSIDE_BEGIN_END();
    if (mode != GL_MODELVIEW && mode != GL_PROJECTION && mode != GL_TEXTURE) FF_ERROR(GL_INVALID_ENUM);
    c->st.matrix_mode = mode;
}

void LoadIdentity() {
    FF_CTX();
    FF_SAVE(LoadIdentity());
    FF_OUTSIDE_BEGIN_END();
    top(c) = glm::mat4(1.0f);
    top_flags(c) = 0; // _math_matrix_set_identity: no geometry flags, nothing dirty
    c->vertex_dirty = true;
}

void LoadMatrixf(const GLfloat* m) {
    FF_CTX();
    if (!m) return;
    std::array<GLfloat, 16> a;
    std::memcpy(a.data(), m, sizeof a);
    FF_SAVE(LoadMatrixf(a.data()));
    FF_OUTSIDE_BEGIN_END();
    std::memcpy(&top(c)[0][0], a.data(), sizeof a);
    top_flags(c) = lm::kMatGeneral | lm::kMatDirtyFlags; // _math_matrix_loadf
    c->vertex_dirty = true;
}

void LoadMatrixd(const GLdouble* m) {
    if (!m) return;
    GLfloat f[16];
    for (int i = 0; i < 16; ++i) f[i] = static_cast<GLfloat>(m[i]);
    LoadMatrixf(f);
}

void MultMatrixf(const GLfloat* m) {
    FF_CTX();
    if (!m) return;
    std::array<GLfloat, 16> a;
    std::memcpy(a.data(), m, sizeof a);
    FF_SAVE(MultMatrixf(a.data()));
    FF_OUTSIDE_BEGIN_END();
    mult(c, a.data(), lm::kMatGeneral | lm::kMatDirtyFlags); // _math_matrix_mul_floats
}

void MultMatrixd(const GLdouble* m) {
    if (!m) return;
    GLfloat f[16];
    for (int i = 0; i < 16; ++i) f[i] = static_cast<GLfloat>(m[i]);
    MultMatrixf(f);
}

void PushMatrix() {
    FF_CTX();
    FF_SAVE(PushMatrix());
    FF_OUTSIDE_BEGIN_END();
    auto& s = c->stacks[stack_index(c->st.matrix_mode)];
    if (static_cast<int>(s.size()) >= max_depth(c->st.matrix_mode)) FF_ERROR(GL_STACK_OVERFLOW);
    // _math_matrix_push_copy analyses the matrix before it copies it (so that a glPopMatrix with nothing changed is a
    // no-op): from here on both the top and its copy carry analysed flags, and a glScale or glRotate after the push
    // adds to those (docs/mesa-facts.md, "Matrix flags": D3 of docs/programs.md).
    auto& f = c->stack_flags[stack_index(c->st.matrix_mode)];
    f.back() = lm::MesaMatrix::analysed(&s.back()[0][0], f.back()).flags;
    s.push_back(s.back());
    f.push_back(f.back()); // the copy keeps the flags
}

void PopMatrix() {
    FF_CTX();
    FF_SAVE(PopMatrix());
    FF_OUTSIDE_BEGIN_END();
    auto& s = c->stacks[stack_index(c->st.matrix_mode)];
    if (s.size() <= 1) FF_ERROR(GL_STACK_UNDERFLOW);
    s.pop_back();
    c->stack_flags[stack_index(c->st.matrix_mode)].pop_back();
    c->vertex_dirty = true;
}

void Translatef(GLfloat x, GLfloat y, GLfloat z) {
    FF_CTX();
    FF_SAVE(Translatef(x, y, z));
    FF_OUTSIDE_BEGIN_END();
    // _math_matrix_translate: m[12+i] = m[i]*x + m[4+i]*y + m[8+i]*z + m[12+i].
    float* m = &top(c)[0][0];
    for (int i = 0; i < 4; ++i) m[12 + i] = m[i] * x + m[4 + i] * y + m[8 + i] * z + m[12 + i];
    top_flags(c) |= lm::kMatTranslation;
    c->vertex_dirty = true;
}

void Translated(GLdouble x, GLdouble y, GLdouble z) {
    Translatef(static_cast<GLfloat>(x), static_cast<GLfloat>(y), static_cast<GLfloat>(z));
}

void Scalef(GLfloat x, GLfloat y, GLfloat z) {
    FF_CTX();
    FF_SAVE(Scalef(x, y, z));
    FF_OUTSIDE_BEGIN_END();
    float* m = &top(c)[0][0];
    for (int i = 0; i < 4; ++i) {
        m[i] *= x;
        m[4 + i] *= y;
        m[8 + i] *= z;
    }
    // _math_matrix_scale: uniform when the factors agree within 1e-8
    const bool uniform = std::fabs(x - y) < 1e-8f && std::fabs(x - z) < 1e-8f;
    top_flags(c) |= uniform ? lm::kMatUniformScale : lm::kMatGeneralScale;
    c->vertex_dirty = true;
}

void Scaled(GLdouble x, GLdouble y, GLdouble z) {
    Scalef(static_cast<GLfloat>(x), static_cast<GLfloat>(y), static_cast<GLfloat>(z));
}

void Rotatef(GLfloat angle, GLfloat x, GLfloat y, GLfloat z) {
    FF_CTX();
    FF_SAVE(Rotatef(angle, x, y, z));
    FF_OUTSIDE_BEGIN_END();
    if (angle == 0.0f) return; // _mesa_Rotatef
    // _math_matrix_rotate: sinf/cosf of angle * pi / 180; axis-aligned rotations get exact 0/1
    // entries, the general case normalises the axis with sqrtf.
    const float rad = static_cast<float>(angle * M_PI / 180.0);
    const float s = std::sin(rad); // sinf/cosf of the angle rounded to float (measured on 22.3.6)
    const float co = std::cos(rad);
    float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    auto M = [&m](int row, int col) -> float& { return m[col * 4 + row]; };
    bool optimized = false;
    if (x == 0.0f && y == 0.0f && z != 0.0f) { // about z only
        optimized = true;
        M(0, 0) = co;
        M(1, 1) = co;
        M(0, 1) = z < 0.0f ? s : -s;
        M(1, 0) = z < 0.0f ? -s : s;
    } else if (x == 0.0f && z == 0.0f && y != 0.0f) { // about y only
        optimized = true;
        M(0, 0) = co;
        M(2, 2) = co;
        M(0, 2) = y < 0.0f ? -s : s;
        M(2, 0) = y < 0.0f ? s : -s;
    } else if (y == 0.0f && z == 0.0f && x != 0.0f) { // about x only
        optimized = true;
        M(1, 1) = co;
        M(2, 2) = co;
        M(1, 2) = x < 0.0f ? s : -s;
        M(2, 1) = x < 0.0f ? -s : s;
    }
    if (!optimized) {
        const float mag = std::sqrt(x * x + y * y + z * z);
        if (mag <= 1.0e-4f) return;
        x /= mag;
        y /= mag;
        z /= mag;
        const float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, zx = z * x;
        const float xs = x * s, ys = y * s, zs = z * s;
        const float one_c = 1.0f - co;
        M(0, 0) = (one_c * xx) + co;
        M(0, 1) = (one_c * xy) - zs;
        M(0, 2) = (one_c * zx) + ys;
        M(1, 0) = (one_c * xy) + zs;
        M(1, 1) = (one_c * yy) + co;
        M(1, 2) = (one_c * yz) - xs;
        M(2, 0) = (one_c * zx) - ys;
        M(2, 1) = (one_c * yz) + xs;
        M(2, 2) = (one_c * zz) + co;
    }
    mult(c, m, lm::kMatRotation);
}

void Rotated(GLdouble angle, GLdouble x, GLdouble y, GLdouble z) {
    Rotatef(static_cast<GLfloat>(angle), static_cast<GLfloat>(x), static_cast<GLfloat>(y), static_cast<GLfloat>(z));
}

void Frustum(GLdouble ld, GLdouble rd, GLdouble bd, GLdouble td, GLdouble nd, GLdouble fd) {
    FF_CTX();
    FF_SAVE(Frustum(ld, rd, bd, td, nd, fd));
    FF_OUTSIDE_BEGIN_END();
    if (nd <= 0.0 || fd <= 0.0 || nd == fd || ld == rd || td == bd) FF_ERROR(GL_INVALID_VALUE);
    // _math_matrix_frustum on the values rounded to float.
    const float l = static_cast<float>(ld), r = static_cast<float>(rd), b = static_cast<float>(bd);
    const float t = static_cast<float>(td), n = static_cast<float>(nd), f = static_cast<float>(fd);
    const float x = (2.0f * n) / (r - l);
    const float y = (2.0f * n) / (t - b);
    const float a = (r + l) / (r - l);
    const float bb = (t + b) / (t - b);
    const float cc = -(f + n) / (f - n);
    const float d = -(2.0f * f * n) / (f - n);
    float m[16] = {x, 0, 0, 0, 0, y, 0, 0, a, bb, cc, -1.0f, 0, 0, d, 0};
    mult(c, m, lm::kMatPerspective);
}

void Ortho(GLdouble ld, GLdouble rd, GLdouble bd, GLdouble td, GLdouble nd, GLdouble fd) {
    FF_CTX();
    FF_SAVE(Ortho(ld, rd, bd, td, nd, fd));
    FF_OUTSIDE_BEGIN_END();
    if (ld == rd || bd == td || nd == fd) FF_ERROR(GL_INVALID_VALUE);
    // _math_float_ortho on the values rounded to float.
    const float l = static_cast<float>(ld), r = static_cast<float>(rd), b = static_cast<float>(bd);
    const float t = static_cast<float>(td), n = static_cast<float>(nd), f = static_cast<float>(fd);
    float m[16] = {2.0f / (r - l), 0, 0, 0, 0, 2.0f / (t - b), 0, 0, 0, 0, -2.0f / (f - n), 0,
                   -(r + l) / (r - l), -(t + b) / (t - b), -(f + n) / (f - n), 1.0f};
    mult(c, m, lm::kMatGeneralScale | lm::kMatTranslation);
}

} // namespace ffshim::gl
