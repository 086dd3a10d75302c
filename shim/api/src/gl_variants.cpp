// GL 1.0-1.5 entry points that are variants of others: every glVertex/glNormal/glColor/glTexCoord form,
// glRect, the integer light and material queries, the transposed matrix loads, glDrawRangeElements,
// glInterleavedArrays and the client attribute stack. Each converts its arguments as Mesa 22.3 does and calls
// the shim's own entry point, which records it in a display list, checks glBegin/glEnd and sets the errors
// (docs/mesa-facts.md, "Entry point variants").
#include "gl_common.h"

#include <array>
#include <cmath>

namespace ffshim::gl {
using namespace ffshim::api;

namespace {

// Mesa's integer-to-float conversions of colours and normals (main/macros.h), measured bit for bit
// against 22.3.6 (tests/test_shim_variants.cpp): signed types map (2x + 1) / (2^n - 1), unsigned x / (2^n -
// 1); 8 and 16 bits in float; ints as (2x + 1) in float times 1 / (2^32 - 2) in double, uints x times 1 /
// (2^32 - 1) in double.
float byte_to_float(GLbyte b) {
    return (2.0f * static_cast<float>(b) + 1.0f) * (1.0f / 255.0f);
}
float short_to_float(GLshort s) {
    return (2.0f * static_cast<float>(s) + 1.0f) * (1.0f / 65535.0f);
}
float ushort_to_float(GLushort u) {
    return static_cast<float>(u) * (1.0f / 65535.0f);
}
float int_to_float(GLint i) {
    return static_cast<float>((2.0f * static_cast<float>(i) + 1.0f) * (1.0f / 4294967294.0));
}
float uint_to_float(GLuint u) {
    return static_cast<float>(u * (1.0 / 4294967295.0));
}
template <typename T> float to_float(T v) {
    return static_cast<float>(v);
}

} // namespace

// glVertex: integers and doubles converted to float; 2 components give z = 0, w = 1; 3 give w = 1.
#define FF_VERTEX(suffix, T)                                                                                 \
    void Vertex2##suffix(T x, T y) {                                                                         \
        Vertex4f(to_float(x), to_float(y), 0.0f, 1.0f);                                                      \
    }                                                                                                        \
    void Vertex4##suffix(T x, T y, T z, T w) {                                                               \
        Vertex4f(to_float(x), to_float(y), to_float(z), to_float(w));                                        \
    }                                                                                                        \
    void Vertex2##suffix##v(const T* v) {                                                                    \
        Vertex4f(to_float(v[0]), to_float(v[1]), 0.0f, 1.0f);                                                \
    }                                                                                                        \
    void Vertex3##suffix##v(const T* v) {                                                                    \
        Vertex4f(to_float(v[0]), to_float(v[1]), to_float(v[2]), 1.0f);                                      \
    }                                                                                                        \
    void Vertex4##suffix##v(const T* v) {                                                                    \
        Vertex4f(to_float(v[0]), to_float(v[1]), to_float(v[2]), to_float(v[3]));                            \
    }
FF_VERTEX(s, GLshort)
FF_VERTEX(d, GLdouble)
#undef FF_VERTEX
void Vertex3s(GLshort x, GLshort y, GLshort z) {
    Vertex4f(to_float(x), to_float(y), to_float(z), 1.0f);
}
void Vertex3i(GLint x, GLint y, GLint z) {
    Vertex4f(to_float(x), to_float(y), to_float(z), 1.0f);
}
void Vertex4i(GLint x, GLint y, GLint z, GLint w) {
    Vertex4f(to_float(x), to_float(y), to_float(z), to_float(w));
}
void Vertex2iv(const GLint* v) {
    Vertex4f(to_float(v[0]), to_float(v[1]), 0.0f, 1.0f);
}
void Vertex3iv(const GLint* v) {
    Vertex4f(to_float(v[0]), to_float(v[1]), to_float(v[2]), 1.0f);
}
void Vertex4iv(const GLint* v) {
    Vertex4f(to_float(v[0]), to_float(v[1]), to_float(v[2]), to_float(v[3]));
}
void Vertex2fv(const GLfloat* v) {
    Vertex4f(v[0], v[1], 0.0f, 1.0f);
}

// glTexCoord: 1 component gives t = 0, r = 0, q = 1; 2 give r = 0, q = 1; 3 give q = 1.
#define FF_TEXCOORD(suffix, T)                                                                               \
    void TexCoord1##suffix(T s) {                                                                            \
        TexCoord4f(to_float(s), 0.0f, 0.0f, 1.0f);                                                           \
    }                                                                                                        \
    void TexCoord2##suffix(T s, T t) {                                                                       \
        TexCoord4f(to_float(s), to_float(t), 0.0f, 1.0f);                                                    \
    }                                                                                                        \
    void TexCoord3##suffix(T s, T t, T r) {                                                                  \
        TexCoord4f(to_float(s), to_float(t), to_float(r), 1.0f);                                             \
    }                                                                                                        \
    void TexCoord1##suffix##v(const T* v) {                                                                  \
        TexCoord4f(to_float(v[0]), 0.0f, 0.0f, 1.0f);                                                        \
    }                                                                                                        \
    void TexCoord2##suffix##v(const T* v) {                                                                  \
        TexCoord4f(to_float(v[0]), to_float(v[1]), 0.0f, 1.0f);                                              \
    }                                                                                                        \
    void TexCoord3##suffix##v(const T* v) {                                                                  \
        TexCoord4f(to_float(v[0]), to_float(v[1]), to_float(v[2]), 1.0f);                                    \
    }                                                                                                        \
    void TexCoord4##suffix##v(const T* v) {                                                                  \
        TexCoord4f(to_float(v[0]), to_float(v[1]), to_float(v[2]), to_float(v[3]));                          \
    }
FF_TEXCOORD(s, GLshort)
FF_TEXCOORD(i, GLint)
FF_TEXCOORD(d, GLdouble)
#undef FF_TEXCOORD
void TexCoord1f(GLfloat s) {
    TexCoord4f(s, 0.0f, 0.0f, 1.0f);
}
void TexCoord3f(GLfloat s, GLfloat t, GLfloat r) {
    TexCoord4f(s, t, r, 1.0f);
}
void TexCoord1fv(const GLfloat* v) {
    TexCoord4f(v[0], 0.0f, 0.0f, 1.0f);
}
void TexCoord2fv(const GLfloat* v) {
    TexCoord4f(v[0], v[1], 0.0f, 1.0f);
}
void TexCoord3fv(const GLfloat* v) {
    TexCoord4f(v[0], v[1], v[2], 1.0f);
}
void TexCoord4fv(const GLfloat* v) {
    TexCoord4f(v[0], v[1], v[2], v[3]);
}
void TexCoord4s(GLshort s, GLshort t, GLshort r, GLshort q) {
    TexCoord4f(to_float(s), to_float(t), to_float(r), to_float(q));
}
void TexCoord4i(GLint s, GLint t, GLint r, GLint q) {
    TexCoord4f(to_float(s), to_float(t), to_float(r), to_float(q));
}
void TexCoord4d(GLdouble s, GLdouble t, GLdouble r, GLdouble q) {
    TexCoord4f(to_float(s), to_float(t), to_float(r), to_float(q));
}

// glNormal: bytes, shorts and ints normalised as signed colours are; doubles converted.
void Normal3b(GLbyte x, GLbyte y, GLbyte z) {
    Normal3f(byte_to_float(x), byte_to_float(y), byte_to_float(z));
}
void Normal3bv(const GLbyte* v) {
    Normal3b(v[0], v[1], v[2]);
}
void Normal3s(GLshort x, GLshort y, GLshort z) {
    Normal3f(short_to_float(x), short_to_float(y), short_to_float(z));
}
void Normal3sv(const GLshort* v) {
    Normal3s(v[0], v[1], v[2]);
}
void Normal3i(GLint x, GLint y, GLint z) {
    Normal3f(int_to_float(x), int_to_float(y), int_to_float(z));
}
void Normal3iv(const GLint* v) {
    Normal3i(v[0], v[1], v[2]);
}
void Normal3dv(const GLdouble* v) {
    Normal3d(v[0], v[1], v[2]);
}

// glColor: each type normalised; 3 components give alpha 1.
#define FF_COLOR(suffix, T, conv)                                                                            \
    void Color3##suffix(T r, T g, T b) {                                                                     \
        Color4f(conv(r), conv(g), conv(b), 1.0f);                                                            \
    }                                                                                                        \
    void Color4##suffix(T r, T g, T b, T a) {                                                                \
        Color4f(conv(r), conv(g), conv(b), conv(a));                                                         \
    }                                                                                                        \
    void Color3##suffix##v(const T* v) {                                                                     \
        Color4f(conv(v[0]), conv(v[1]), conv(v[2]), 1.0f);                                                   \
    }                                                                                                        \
    void Color4##suffix##v(const T* v) {                                                                     \
        Color4f(conv(v[0]), conv(v[1]), conv(v[2]), conv(v[3]));                                             \
    }
FF_COLOR(b, GLbyte, byte_to_float)
FF_COLOR(s, GLshort, short_to_float)
FF_COLOR(us, GLushort, ushort_to_float)
FF_COLOR(i, GLint, int_to_float)
FF_COLOR(ui, GLuint, uint_to_float)
#undef FF_COLOR
void Color3ubv(const GLubyte* v) {
    Color3ub(v[0], v[1], v[2]);
}
void Color4ubv(const GLubyte* v) {
    Color4ub(v[0], v[1], v[2], v[3]);
}
void Color3dv(const GLdouble* v) {
    Color3d(v[0], v[1], v[2]);
}
void Color4dv(const GLdouble* v) {
    Color4d(v[0], v[1], v[2], v[3]);
}

// glRect: Mesa's is glBegin(GL_QUADS) with the four corners (x1,y1) (x2,y1) (x2,y2) (x1,y2) by glVertex2f,
// and GL_INVALID_OPERATION between glBegin and glEnd; a display list records the calls it makes.
void Rectf(GLfloat x1, GLfloat y1, GLfloat x2, GLfloat y2) {
    FF_CTX();
    if (!c->lists.compiling || c->lists.replaying) {
        FF_OUTSIDE_BEGIN_END();
    }
    Begin(GL_QUADS);
    Vertex2f(x1, y1);
    Vertex2f(x2, y1);
    Vertex2f(x2, y2);
    Vertex2f(x1, y2);
    End();
}
void Rectd(GLdouble x1, GLdouble y1, GLdouble x2, GLdouble y2) {
    Rectf(to_float(x1), to_float(y1), to_float(x2), to_float(y2));
}
void Recti(GLint x1, GLint y1, GLint x2, GLint y2) {
    Rectf(to_float(x1), to_float(y1), to_float(x2), to_float(y2));
}
void Rects(GLshort x1, GLshort y1, GLshort x2, GLshort y2) {
    Rectf(to_float(x1), to_float(y1), to_float(x2), to_float(y2));
}
void Rectfv(const GLfloat* a, const GLfloat* b) {
    Rectf(a[0], a[1], b[0], b[1]);
}
void Rectdv(const GLdouble* a, const GLdouble* b) {
    Rectd(a[0], a[1], b[0], b[1]);
}
void Rectiv(const GLint* a, const GLint* b) {
    Recti(a[0], a[1], b[0], b[1]);
}
void Rectsv(const GLshort* a, const GLshort* b) {
    Rects(a[0], a[1], b[0], b[1]);
}

namespace {
// The error a float query sets, taken back out of the context: the integer query sets it itself (first error
// kept) and, as Mesa's, writes nothing after one.
template <typename Query> GLenum error_of(osmesa_context* c, Query&& query) {
    const GLenum before = c->error;
    c->error = GL_NO_ERROR;
    query();
    const GLenum error = c->error;
    c->error = before;
    return error;
}
// FLOAT_TO_INT: colours map [-1, 1] to the full int range, truncated (in double).
GLint float_to_int(float f) {
    return static_cast<GLint>(2147483647.0 * static_cast<double>(f));
}
} // namespace

// glGetLightiv: colours as FLOAT_TO_INT, every other value truncated to an integer, as Mesa's.
void GetLightiv(GLenum light, GLenum pname, GLint* params) {
    GLfloat f[4] = {};
    FF_CTX();
    if (!params) return GetLightfv(light, pname, nullptr);
    if (const GLenum error = error_of(c, [&] { GetLightfv(light, pname, f); }); error != GL_NO_ERROR)
        FF_ERROR(error);
    int n = 1;
    switch (pname) {
    case GL_AMBIENT:
    case GL_DIFFUSE:
    case GL_SPECULAR:
        for (int i = 0; i < 4; ++i)
            params[i] = float_to_int(f[i]);
        return;
    case GL_POSITION:
        n = 4;
        break;
    case GL_SPOT_DIRECTION:
        n = 3;
        break;
    default:
        break;
    }
    for (int i = 0; i < n; ++i)
        params[i] = static_cast<GLint>(f[i]);
}

// glGetMaterialiv: colours as FLOAT_TO_INT, the shininess rounded to the nearest integer, as Mesa's.
void GetMaterialiv(GLenum face, GLenum pname, GLint* params) {
    GLfloat f[4] = {};
    FF_CTX();
    if (!params) return GetMaterialfv(face, pname, nullptr);
    if (const GLenum error = error_of(c, [&] { GetMaterialfv(face, pname, f); }); error != GL_NO_ERROR)
        FF_ERROR(error);
    if (pname == GL_SHININESS) {
        params[0] = static_cast<GLint>(std::lround(f[0]));
        return;
    }
    if (pname == GL_COLOR_INDEXES) {
        for (int i = 0; i < 3; ++i)
            params[i] = static_cast<GLint>(std::lround(f[i]));
        return;
    }
    for (int i = 0; i < 4; ++i)
        params[i] = float_to_int(f[i]);
}

// The transposed loads: Mesa transposes (the double forms into floats) and loads or multiplies the float
// matrix.
namespace {
template <typename T> std::array<GLfloat, 16> transposed(const T* m) {
    std::array<GLfloat, 16> t;
    for (int i = 0; i < 16; ++i)
        t[i] = static_cast<GLfloat>(m[(i % 4) * 4 + i / 4]);
    return t;
}
} // namespace
void LoadTransposeMatrixf(const GLfloat* m) {
    if (m) LoadMatrixf(transposed(m).data());
}
void LoadTransposeMatrixd(const GLdouble* m) {
    if (m) LoadMatrixf(transposed(m).data());
}
void MultTransposeMatrixf(const GLfloat* m) {
    if (m) MultMatrixf(transposed(m).data());
}
void MultTransposeMatrixd(const GLdouble* m) {
    if (m) MultMatrixf(transposed(m).data());
}

// glDrawRangeElements: end < start is GL_INVALID_VALUE; then glDrawElements (the range is a hint).
void DrawRangeElements(GLenum mode, GLuint start, GLuint end, GLsizei count, GLenum type,
                       const GLvoid* indices) {
    FF_CTX();
    if (end < start) FF_ERROR(GL_INVALID_VALUE);
    DrawElements(mode, count, type, indices);
}

// glInterleavedArrays: the arrays of one of GL's fourteen layouts (OpenGL 2.1 table 2.5), enabled or disabled
// as the layout has them; a stride of 0 is the layout's own size.
void InterleavedArrays(GLenum format, GLsizei stride, const GLvoid* pointer) {
    FF_CTX();
    if (stride < 0) FF_ERROR(GL_INVALID_VALUE);
    struct Layout {
        GLenum format;
        int tex, color, vertex; // components (0: no array)
        GLenum color_type;
        bool normal;
        int color_at, normal_at, vertex_at, size; // byte offsets and the layout's size
    };
    constexpr int f = sizeof(GLfloat), ub4 = 4 * sizeof(GLubyte);
    static constexpr Layout kLayouts[] = {
        {GL_V2F, 0, 0, 2, 0, false, 0, 0, 0, 2 * f},
        {GL_V3F, 0, 0, 3, 0, false, 0, 0, 0, 3 * f},
        {GL_C4UB_V2F, 0, 4, 2, GL_UNSIGNED_BYTE, false, 0, 0, ub4, ub4 + 2 * f},
        {GL_C4UB_V3F, 0, 4, 3, GL_UNSIGNED_BYTE, false, 0, 0, ub4, ub4 + 3 * f},
        {GL_C3F_V3F, 0, 3, 3, GL_FLOAT, false, 0, 0, 3 * f, 6 * f},
        {GL_N3F_V3F, 0, 0, 3, 0, true, 0, 0, 3 * f, 6 * f},
        {GL_C4F_N3F_V3F, 0, 4, 3, GL_FLOAT, true, 0, 4 * f, 7 * f, 10 * f},
        {GL_T2F_V3F, 2, 0, 3, 0, false, 0, 0, 2 * f, 5 * f},
        {GL_T4F_V4F, 4, 0, 4, 0, false, 0, 0, 4 * f, 8 * f},
        {GL_T2F_C4UB_V3F, 2, 4, 3, GL_UNSIGNED_BYTE, false, 2 * f, 0, ub4 + 2 * f, ub4 + 5 * f},
        {GL_T2F_C3F_V3F, 2, 3, 3, GL_FLOAT, false, 2 * f, 0, 5 * f, 8 * f},
        {GL_T2F_N3F_V3F, 2, 0, 3, 0, true, 0, 2 * f, 5 * f, 8 * f},
        {GL_T2F_C4F_N3F_V3F, 2, 4, 3, GL_FLOAT, true, 2 * f, 6 * f, 9 * f, 12 * f},
        {GL_T4F_C4F_N3F_V4F, 4, 4, 4, GL_FLOAT, true, 4 * f, 8 * f, 11 * f, 15 * f},
    };
    const Layout* l = nullptr;
    for (const Layout& candidate : kLayouts)
        if (candidate.format == format) l = &candidate;
    if (!l) FF_ERROR(GL_INVALID_ENUM);
    const GLsizei s = stride == 0 ? l->size : stride;
    const auto* base = static_cast<const char*>(pointer);
    if (l->tex) {
        EnableClientState(GL_TEXTURE_COORD_ARRAY);
        TexCoordPointer(l->tex, GL_FLOAT, s, base);
    } else {
        DisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    if (l->color) {
        EnableClientState(GL_COLOR_ARRAY);
        ColorPointer(l->color, l->color_type, s, base + l->color_at);
    } else {
        DisableClientState(GL_COLOR_ARRAY);
    }
    if (l->normal) {
        EnableClientState(GL_NORMAL_ARRAY);
        NormalPointer(GL_FLOAT, s, base + l->normal_at);
    } else {
        DisableClientState(GL_NORMAL_ARRAY);
    }
    EnableClientState(GL_VERTEX_ARRAY);
    VertexPointer(l->vertex, GL_FLOAT, s, base + l->vertex_at);
}

// The client attribute stack: the vertex arrays (GL_CLIENT_VERTEX_ARRAY_BIT) and the pixel store state the
// shim keeps (GL_CLIENT_PIXEL_STORE_BIT); 16 deep (Mesa's MAX_CLIENT_ATTRIB_STACK_DEPTH). Client state:
// executed at once, also while a display list is compiled.
void PushClientAttrib(GLbitfield mask) {
    FF_CTX();
    if (c->client_attrib_stack.size() >= static_cast<std::size_t>(kMaxClientAttribDepth))
        FF_ERROR(GL_STACK_OVERFLOW);
    ClientAttribEntry e;
    e.mask = mask;
    e.arrays = {c->vertex_array, c->normal_array, c->color_array, c->texcoord_array};
    e.pack_alignment = c->pack_alignment;
    c->client_attrib_stack.push_back(e);
}

void PopClientAttrib() {
    FF_CTX();
    if (c->client_attrib_stack.empty()) FF_ERROR(GL_STACK_UNDERFLOW);
    const ClientAttribEntry e = c->client_attrib_stack.back();
    c->client_attrib_stack.pop_back();
    if (e.mask & GL_CLIENT_VERTEX_ARRAY_BIT) {
        c->vertex_array = e.arrays[0];
        c->normal_array = e.arrays[1];
        c->color_array = e.arrays[2];
        c->texcoord_array = e.arrays[3];
    }
    if (e.mask & GL_CLIENT_PIXEL_STORE_BIT) c->pack_alignment = e.pack_alignment;
}

// Issue 18: the extension names of core entry points (EXT_blend_color, EXT_blend_minmax, EXT_blend_func_separate,
// EXT_draw_range_elements, ARB_transpose_matrix, ARB_window_pos), the same functions under the names Mesa exports
// for them; GL_EXTENSIONS lists those extensions (gl_state.cpp).
void BlendColorEXT(GLfloat r, GLfloat g, GLfloat b, GLfloat a) { BlendColor(r, g, b, a); }
void BlendEquationEXT(GLenum mode) { BlendEquation(mode); }
void BlendFuncSeparateEXT(GLenum src_rgb, GLenum dst_rgb, GLenum src_alpha, GLenum dst_alpha) {
    BlendFuncSeparate(src_rgb, dst_rgb, src_alpha, dst_alpha);
}
void DrawRangeElementsEXT(GLenum mode, GLuint start, GLuint end, GLsizei count, GLenum type, const GLvoid* indices) {
    DrawRangeElements(mode, start, end, count, type, indices);
}
void LoadTransposeMatrixfARB(const GLfloat* m) { LoadTransposeMatrixf(m); }
void LoadTransposeMatrixdARB(const GLdouble* m) { LoadTransposeMatrixd(m); }
void MultTransposeMatrixfARB(const GLfloat* m) { MultTransposeMatrixf(m); }
void MultTransposeMatrixdARB(const GLdouble* m) { MultTransposeMatrixd(m); }
void WindowPos2sARB(GLshort x, GLshort y) { WindowPos2s(x, y); }
void WindowPos2svARB(const GLshort* v) { WindowPos2sv(v); }
void WindowPos2iARB(GLint x, GLint y) { WindowPos2i(x, y); }
void WindowPos2ivARB(const GLint* v) { WindowPos2iv(v); }
void WindowPos2fARB(GLfloat x, GLfloat y) { WindowPos2f(x, y); }
void WindowPos2fvARB(const GLfloat* v) { WindowPos2fv(v); }
void WindowPos2dARB(GLdouble x, GLdouble y) { WindowPos2d(x, y); }
void WindowPos2dvARB(const GLdouble* v) { WindowPos2dv(v); }
void WindowPos3sARB(GLshort x, GLshort y, GLshort z) { WindowPos3s(x, y, z); }
void WindowPos3svARB(const GLshort* v) { WindowPos3sv(v); }
void WindowPos3iARB(GLint x, GLint y, GLint z) { WindowPos3i(x, y, z); }
void WindowPos3ivARB(const GLint* v) { WindowPos3iv(v); }
void WindowPos3fARB(GLfloat x, GLfloat y, GLfloat z) { WindowPos3f(x, y, z); }
void WindowPos3fvARB(const GLfloat* v) { WindowPos3fv(v); }
void WindowPos3dARB(GLdouble x, GLdouble y, GLdouble z) { WindowPos3d(x, y, z); }
void WindowPos3dvARB(const GLdouble* v) { WindowPos3dv(v); }

} // namespace ffshim::gl
