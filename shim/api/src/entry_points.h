// Every GL entry point the shim implements, as one X-macro list: X(return type, name without the
// "gl" prefix, parameter list, argument list). The static library defines them as
// ffshim::gl::<name>; the shared library wraps each in an exported extern "C" gl<name>; lookup()
// and OSMesaGetProcAddress map "gl<name>" to them.
#pragma once

#include <GL/gl.h>

#define FFSHIM_GL_ENTRY_POINTS(X)                                                                              \
    X(void, Enable, (GLenum cap), (cap))                                                                       \
    X(void, Disable, (GLenum cap), (cap))                                                                      \
    X(GLboolean, IsEnabled, (GLenum cap), (cap))                                                               \
    X(void, ShadeModel, (GLenum mode), (mode))                                                                 \
    X(void, FrontFace, (GLenum mode), (mode))                                                                  \
    X(void, CullFace, (GLenum mode), (mode))                                                                   \
    X(void, DepthFunc, (GLenum func), (func))                                                                  \
    X(void, DepthMask, (GLboolean flag), (flag))                                                               \
    X(void, DepthRange, (GLclampd n, GLclampd f), (n, f))                                                      \
    X(void, ColorMask, (GLboolean r, GLboolean g, GLboolean b, GLboolean a), (r, g, b, a))                     \
    X(void, Viewport, (GLint x, GLint y, GLsizei width, GLsizei height), (x, y, width, height))                \
    X(void, ClearColor, (GLclampf r, GLclampf g, GLclampf b, GLclampf a), (r, g, b, a))                        \
    X(void, ClearDepth, (GLclampd depth), (depth))                                                             \
    X(void, ClearStencil, (GLint s), (s))                                                                      \
    X(void, Clear, (GLbitfield mask), (mask))                                                                  \
    X(void, StencilFunc, (GLenum func, GLint ref, GLuint mask), (func, ref, mask))                             \
    X(void, StencilOp, (GLenum fail, GLenum zfail, GLenum zpass), (fail, zfail, zpass))                        \
    X(void, StencilMask, (GLuint mask), (mask))                                                                \
    X(void, Hint, (GLenum target, GLenum mode), (target, mode))                                                \
    X(void, MatrixMode, (GLenum mode), (mode))                                                                 \
    X(void, LoadIdentity, (), ())                                                                              \
    X(void, LoadMatrixf, (const GLfloat* m), (m))                                                              \
    X(void, LoadMatrixd, (const GLdouble* m), (m))                                                             \
    X(void, MultMatrixf, (const GLfloat* m), (m))                                                              \
    X(void, MultMatrixd, (const GLdouble* m), (m))                                                             \
    X(void, PushMatrix, (), ())                                                                                \
    X(void, PopMatrix, (), ())                                                                                 \
    X(void, Translatef, (GLfloat x, GLfloat y, GLfloat z), (x, y, z))                                          \
    X(void, Translated, (GLdouble x, GLdouble y, GLdouble z), (x, y, z))                                       \
    X(void, Rotatef, (GLfloat angle, GLfloat x, GLfloat y, GLfloat z), (angle, x, y, z))                       \
    X(void, Rotated, (GLdouble angle, GLdouble x, GLdouble y, GLdouble z), (angle, x, y, z))                   \
    X(void, Scalef, (GLfloat x, GLfloat y, GLfloat z), (x, y, z))                                              \
    X(void, Scaled, (GLdouble x, GLdouble y, GLdouble z), (x, y, z))                                           \
    X(void, Frustum, (GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f), (l, r, b, t, n, f)) \
    X(void, Ortho, (GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f), (l, r, b, t, n, f))   \
    X(void, Lightf, (GLenum light, GLenum pname, GLfloat param), (light, pname, param))                        \
    X(void, Lightfv, (GLenum light, GLenum pname, const GLfloat* params), (light, pname, params))              \
    X(void, Lighti, (GLenum light, GLenum pname, GLint param), (light, pname, param))                          \
    X(void, Lightiv, (GLenum light, GLenum pname, const GLint* params), (light, pname, params))                \
    X(void, GetLightfv, (GLenum light, GLenum pname, GLfloat* params), (light, pname, params))                 \
    X(void, LightModelf, (GLenum pname, GLfloat param), (pname, param))                                        \
    X(void, LightModelfv, (GLenum pname, const GLfloat* params), (pname, params))                              \
    X(void, LightModeli, (GLenum pname, GLint param), (pname, param))                                          \
    X(void, LightModeliv, (GLenum pname, const GLint* params), (pname, params))                                \
    X(void, Materialf, (GLenum face, GLenum pname, GLfloat param), (face, pname, param))                       \
    X(void, Materialfv, (GLenum face, GLenum pname, const GLfloat* params), (face, pname, params))             \
    X(void, Materiali, (GLenum face, GLenum pname, GLint param), (face, pname, param))                         \
    X(void, Materialiv, (GLenum face, GLenum pname, const GLint* params), (face, pname, params))               \
    X(void, GetMaterialfv, (GLenum face, GLenum pname, GLfloat* params), (face, pname, params))                \
    X(void, ColorMaterial, (GLenum face, GLenum mode), (face, mode))                                           \
    X(void, Begin, (GLenum mode), (mode))                                                                      \
    X(void, End, (), ())                                                                                       \
    X(void, Color3f, (GLfloat r, GLfloat g, GLfloat b), (r, g, b))                                             \
    X(void, Color3fv, (const GLfloat* v), (v))                                                                 \
    X(void, Color4f, (GLfloat r, GLfloat g, GLfloat b, GLfloat a), (r, g, b, a))                               \
    X(void, Color4fv, (const GLfloat* v), (v))                                                                 \
    X(void, Color3ub, (GLubyte r, GLubyte g, GLubyte b), (r, g, b))                                            \
    X(void, Color4ub, (GLubyte r, GLubyte g, GLubyte b, GLubyte a), (r, g, b, a))                              \
    X(void, Color3d, (GLdouble r, GLdouble g, GLdouble b), (r, g, b))                                          \
    X(void, Color4d, (GLdouble r, GLdouble g, GLdouble b, GLdouble a), (r, g, b, a))                           \
    X(void, Normal3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z))                                            \
    X(void, Normal3fv, (const GLfloat* v), (v))                                                                \
    X(void, Normal3d, (GLdouble x, GLdouble y, GLdouble z), (x, y, z))                                         \
    X(void, Vertex2f, (GLfloat x, GLfloat y), (x, y))                                                          \
    X(void, Vertex2i, (GLint x, GLint y), (x, y))                                                              \
    X(void, Vertex3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z))                                            \
    X(void, Vertex3fv, (const GLfloat* v), (v))                                                                \
    X(void, Vertex3d, (GLdouble x, GLdouble y, GLdouble z), (x, y, z))                                         \
    X(void, Vertex4f, (GLfloat x, GLfloat y, GLfloat z, GLfloat w), (x, y, z, w))                              \
    X(void, Vertex4fv, (const GLfloat* v), (v))                                                                \
    X(void, TexCoord2f, (GLfloat s, GLfloat t), (s, t))                                                        \
    X(void, TexCoord4f, (GLfloat s, GLfloat t, GLfloat r, GLfloat q), (s, t, r, q))                            \
    X(void, EnableClientState, (GLenum array), (array))                                                        \
    X(void, DisableClientState, (GLenum array), (array))                                                       \
    X(void, VertexPointer, (GLint size, GLenum type, GLsizei stride, const GLvoid* ptr), (size, type, stride, ptr)) \
    X(void, NormalPointer, (GLenum type, GLsizei stride, const GLvoid* ptr), (type, stride, ptr))              \
    X(void, ColorPointer, (GLint size, GLenum type, GLsizei stride, const GLvoid* ptr), (size, type, stride, ptr))  \
    X(void, TexCoordPointer, (GLint size, GLenum type, GLsizei stride, const GLvoid* ptr), (size, type, stride, ptr)) \
    X(void, ArrayElement, (GLint i), (i))                                                                      \
    X(void, DrawArrays, (GLenum mode, GLint first, GLsizei count), (mode, first, count))                       \
    X(void, DrawElements, (GLenum mode, GLsizei count, GLenum type, const GLvoid* indices), (mode, count, type, indices)) \
    X(GLuint, GenLists, (GLsizei range), (range))                                                              \
    X(void, NewList, (GLuint list, GLenum mode), (list, mode))                                                 \
    X(void, EndList, (), ())                                                                                   \
    X(void, CallList, (GLuint list), (list))                                                                   \
    X(void, CallLists, (GLsizei n, GLenum type, const GLvoid* lists), (n, type, lists))                        \
    X(void, ListBase, (GLuint base), (base))                                                                   \
    X(void, DeleteLists, (GLuint list, GLsizei range), (list, range))                                          \
    X(GLboolean, IsList, (GLuint list), (list))                                                                \
    X(void, PushAttrib, (GLbitfield mask), (mask))                                                             \
    X(void, PopAttrib, (), ())                                                                                 \
    X(void, Flush, (), ())                                                                                     \
    X(void, Finish, (), ())                                                                                    \
    X(void, PixelStorei, (GLenum pname, GLint param), (pname, param))                                          \
    X(void, ReadPixels, (GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type, GLvoid* pixels), (x, y, width, height, format, type, pixels)) \
    X(GLenum, GetError, (), ())                                                                                \
    X(const GLubyte*, GetString, (GLenum name), (name))                                                        \
    X(void, GetIntegerv, (GLenum pname, GLint* params), (pname, params))                                       \
    X(void, GetFloatv, (GLenum pname, GLfloat* params), (pname, params))                                       \
    X(void, GetDoublev, (GLenum pname, GLdouble* params), (pname, params))                                     \
    X(void, GetBooleanv, (GLenum pname, GLboolean* params), (pname, params))                                   \
    X(void, GetPointerv, (GLenum pname, GLvoid** params), (pname, params))                                     \
    X(GLint, RenderMode, (GLenum mode), (mode))                                                                \
    X(void, FeedbackBuffer, (GLsizei size, GLenum type, GLfloat* buffer), (size, type, buffer))                \
    X(void, PassThrough, (GLfloat token), (token))                                                             \
    X(void, SelectBuffer, (GLsizei size, GLuint* buffer), (size, buffer))                                      \
    X(void, InitNames, (), ())                                                                                 \
    X(void, PushName, (GLuint name), (name))                                                                   \
    X(void, PopName, (), ())                                                                                   \
    X(void, LoadName, (GLuint name), (name))                                                                    \
    /* i17-exports: the variants of GL 1.0-1.5 entry points (gl_variants.cpp) */                                \
    X(void, Vertex2s, (GLshort x, GLshort y), (x, y))                                                           \
    X(void, Vertex3s, (GLshort x, GLshort y, GLshort z), (x, y, z))                                             \
    X(void, Vertex4s, (GLshort x, GLshort y, GLshort z, GLshort w), (x, y, z, w))                               \
    X(void, Vertex2sv, (const GLshort* v), (v))                                                                 \
    X(void, Vertex3sv, (const GLshort* v), (v))                                                                 \
    X(void, Vertex4sv, (const GLshort* v), (v))                                                                 \
    X(void, Vertex2d, (GLdouble x, GLdouble y), (x, y))                                                         \
    X(void, Vertex4d, (GLdouble x, GLdouble y, GLdouble z, GLdouble w), (x, y, z, w))                           \
    X(void, Vertex2dv, (const GLdouble* v), (v))                                                                \
    X(void, Vertex3dv, (const GLdouble* v), (v))                                                                \
    X(void, Vertex4dv, (const GLdouble* v), (v))                                                                \
    X(void, Vertex3i, (GLint x, GLint y, GLint z), (x, y, z))                                                   \
    X(void, Vertex4i, (GLint x, GLint y, GLint z, GLint w), (x, y, z, w))                                       \
    X(void, Vertex2iv, (const GLint* v), (v))                                                                   \
    X(void, Vertex3iv, (const GLint* v), (v))                                                                   \
    X(void, Vertex4iv, (const GLint* v), (v))                                                                   \
    X(void, Vertex2fv, (const GLfloat* v), (v))                                                                 \
    X(void, TexCoord1s, (GLshort s), (s))                                                                       \
    X(void, TexCoord2s, (GLshort s, GLshort t), (s, t))                                                         \
    X(void, TexCoord3s, (GLshort s, GLshort t, GLshort r), (s, t, r))                                           \
    X(void, TexCoord4s, (GLshort s, GLshort t, GLshort r, GLshort q), (s, t, r, q))                             \
    X(void, TexCoord1sv, (const GLshort* v), (v))                                                               \
    X(void, TexCoord2sv, (const GLshort* v), (v))                                                               \
    X(void, TexCoord3sv, (const GLshort* v), (v))                                                               \
    X(void, TexCoord4sv, (const GLshort* v), (v))                                                               \
    X(void, TexCoord1i, (GLint s), (s))                                                                         \
    X(void, TexCoord2i, (GLint s, GLint t), (s, t))                                                             \
    X(void, TexCoord3i, (GLint s, GLint t, GLint r), (s, t, r))                                                 \
    X(void, TexCoord4i, (GLint s, GLint t, GLint r, GLint q), (s, t, r, q))                                     \
    X(void, TexCoord1iv, (const GLint* v), (v))                                                                 \
    X(void, TexCoord2iv, (const GLint* v), (v))                                                                 \
    X(void, TexCoord3iv, (const GLint* v), (v))                                                                 \
    X(void, TexCoord4iv, (const GLint* v), (v))                                                                 \
    X(void, TexCoord1d, (GLdouble s), (s))                                                                      \
    X(void, TexCoord2d, (GLdouble s, GLdouble t), (s, t))                                                       \
    X(void, TexCoord3d, (GLdouble s, GLdouble t, GLdouble r), (s, t, r))                                        \
    X(void, TexCoord4d, (GLdouble s, GLdouble t, GLdouble r, GLdouble q), (s, t, r, q))                         \
    X(void, TexCoord1dv, (const GLdouble* v), (v))                                                              \
    X(void, TexCoord2dv, (const GLdouble* v), (v))                                                              \
    X(void, TexCoord3dv, (const GLdouble* v), (v))                                                              \
    X(void, TexCoord4dv, (const GLdouble* v), (v))                                                              \
    X(void, TexCoord1f, (GLfloat s), (s))                                                                       \
    X(void, TexCoord3f, (GLfloat s, GLfloat t, GLfloat r), (s, t, r))                                           \
    X(void, TexCoord1fv, (const GLfloat* v), (v))                                                               \
    X(void, TexCoord2fv, (const GLfloat* v), (v))                                                               \
    X(void, TexCoord3fv, (const GLfloat* v), (v))                                                               \
    X(void, TexCoord4fv, (const GLfloat* v), (v))                                                               \
    X(void, Normal3b, (GLbyte x, GLbyte y, GLbyte z), (x, y, z))                                                \
    X(void, Normal3bv, (const GLbyte* v), (v))                                                                  \
    X(void, Normal3s, (GLshort x, GLshort y, GLshort z), (x, y, z))                                             \
    X(void, Normal3sv, (const GLshort* v), (v))                                                                 \
    X(void, Normal3i, (GLint x, GLint y, GLint z), (x, y, z))                                                   \
    X(void, Normal3iv, (const GLint* v), (v))                                                                   \
    X(void, Normal3dv, (const GLdouble* v), (v))                                                                \
    X(void, Color3b, (GLbyte r, GLbyte g, GLbyte b), (r, g, b))                                                 \
    X(void, Color4b, (GLbyte r, GLbyte g, GLbyte b, GLbyte a), (r, g, b, a))                                    \
    X(void, Color3bv, (const GLbyte* v), (v))                                                                   \
    X(void, Color4bv, (const GLbyte* v), (v))                                                                   \
    X(void, Color3s, (GLshort r, GLshort g, GLshort b), (r, g, b))                                              \
    X(void, Color4s, (GLshort r, GLshort g, GLshort b, GLshort a), (r, g, b, a))                                \
    X(void, Color3sv, (const GLshort* v), (v))                                                                  \
    X(void, Color4sv, (const GLshort* v), (v))                                                                  \
    X(void, Color3us, (GLushort r, GLushort g, GLushort b), (r, g, b))                                          \
    X(void, Color4us, (GLushort r, GLushort g, GLushort b, GLushort a), (r, g, b, a))                           \
    X(void, Color3usv, (const GLushort* v), (v))                                                                \
    X(void, Color4usv, (const GLushort* v), (v))                                                                \
    X(void, Color3i, (GLint r, GLint g, GLint b), (r, g, b))                                                    \
    X(void, Color4i, (GLint r, GLint g, GLint b, GLint a), (r, g, b, a))                                        \
    X(void, Color3iv, (const GLint* v), (v))                                                                    \
    X(void, Color4iv, (const GLint* v), (v))                                                                    \
    X(void, Color3ui, (GLuint r, GLuint g, GLuint b), (r, g, b))                                                \
    X(void, Color4ui, (GLuint r, GLuint g, GLuint b, GLuint a), (r, g, b, a))                                   \
    X(void, Color3uiv, (const GLuint* v), (v))                                                                  \
    X(void, Color4uiv, (const GLuint* v), (v))                                                                  \
    X(void, Color3ubv, (const GLubyte* v), (v))                                                                 \
    X(void, Color4ubv, (const GLubyte* v), (v))                                                                 \
    X(void, Color3dv, (const GLdouble* v), (v))                                                                 \
    X(void, Color4dv, (const GLdouble* v), (v))                                                                 \
    X(void, Rectf, (GLfloat x1, GLfloat y1, GLfloat x2, GLfloat y2), (x1, y1, x2, y2))                          \
    X(void, Rectfv, (const GLfloat* v1, const GLfloat* v2), (v1, v2))                                           \
    X(void, Rectd, (GLdouble x1, GLdouble y1, GLdouble x2, GLdouble y2), (x1, y1, x2, y2))                      \
    X(void, Rectdv, (const GLdouble* v1, const GLdouble* v2), (v1, v2))                                         \
    X(void, Recti, (GLint x1, GLint y1, GLint x2, GLint y2), (x1, y1, x2, y2))                                  \
    X(void, Rectiv, (const GLint* v1, const GLint* v2), (v1, v2))                                               \
    X(void, Rects, (GLshort x1, GLshort y1, GLshort x2, GLshort y2), (x1, y1, x2, y2))                          \
    X(void, Rectsv, (const GLshort* v1, const GLshort* v2), (v1, v2))                                           \
    X(void, GetLightiv, (GLenum light, GLenum pname, GLint* params), (light, pname, params))                    \
    X(void, GetMaterialiv, (GLenum face, GLenum pname, GLint* params), (face, pname, params))                   \
    X(void, LoadTransposeMatrixf, (const GLfloat* m), (m))                                                      \
    X(void, LoadTransposeMatrixd, (const GLdouble* m), (m))                                                     \
    X(void, MultTransposeMatrixf, (const GLfloat* m), (m))                                                      \
    X(void, MultTransposeMatrixd, (const GLdouble* m), (m))                                                     \
    X(void, DrawRangeElements, (GLenum mode, GLuint start, GLuint end, GLsizei count, GLenum type, const GLvoid* indices), (mode, start, end, count, type, indices)) \
    X(void, InterleavedArrays, (GLenum format, GLsizei stride, const GLvoid* pointer), (format, stride, pointer)) \
    X(void, PushClientAttrib, (GLbitfield mask), (mask))                                                        \
    X(void, PopClientAttrib, (), ())                                                                            \
    /* evaluators (gl_eval.cpp) */                                                                             \
    X(void, Map1f, (GLenum target, GLfloat u1, GLfloat u2, GLint stride, GLint order, const GLfloat* points), (target, u1, u2, stride, order, points)) \
    X(void, Map1d, (GLenum target, GLdouble u1, GLdouble u2, GLint stride, GLint order, const GLdouble* points), (target, u1, u2, stride, order, points)) \
    X(void, Map2f, (GLenum target, GLfloat u1, GLfloat u2, GLint ustride, GLint uorder, GLfloat v1, GLfloat v2, GLint vstride, GLint vorder, const GLfloat* points), (target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, points)) \
    X(void, Map2d, (GLenum target, GLdouble u1, GLdouble u2, GLint ustride, GLint uorder, GLdouble v1, GLdouble v2, GLint vstride, GLint vorder, const GLdouble* points), (target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, points)) \
    X(void, MapGrid1f, (GLint un, GLfloat u1, GLfloat u2), (un, u1, u2))                                       \
    X(void, MapGrid1d, (GLint un, GLdouble u1, GLdouble u2), (un, u1, u2))                                     \
    X(void, MapGrid2f, (GLint un, GLfloat u1, GLfloat u2, GLint vn, GLfloat v1, GLfloat v2), (un, u1, u2, vn, v1, v2)) \
    X(void, MapGrid2d, (GLint un, GLdouble u1, GLdouble u2, GLint vn, GLdouble v1, GLdouble v2), (un, u1, u2, vn, v1, v2)) \
    X(void, EvalCoord1f, (GLfloat u), (u))                                                                     \
    X(void, EvalCoord1d, (GLdouble u), (u))                                                                    \
    X(void, EvalCoord1fv, (const GLfloat* u), (u))                                                             \
    X(void, EvalCoord1dv, (const GLdouble* u), (u))                                                            \
    X(void, EvalCoord2f, (GLfloat u, GLfloat v), (u, v))                                                       \
    X(void, EvalCoord2d, (GLdouble u, GLdouble v), (u, v))                                                     \
    X(void, EvalCoord2fv, (const GLfloat* u), (u))                                                             \
    X(void, EvalCoord2dv, (const GLdouble* u), (u))                                                            \
    X(void, EvalPoint1, (GLint i), (i))                                                                        \
    X(void, EvalPoint2, (GLint i, GLint j), (i, j))                                                            \
    X(void, EvalMesh1, (GLenum mode, GLint i1, GLint i2), (mode, i1, i2))                                      \
    X(void, EvalMesh2, (GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2), (mode, i1, i2, j1, j2))          \
    X(void, GetMapfv, (GLenum target, GLenum query, GLfloat* v), (target, query, v))                           \
    X(void, GetMapdv, (GLenum target, GLenum query, GLdouble* v), (target, query, v))                          \
    X(void, GetMapiv, (GLenum target, GLenum query, GLint* v), (target, query, v))                           \
    /* Lines and points (issue 17): gl_state.cpp */                                                            \
    X(void, LineWidth, (GLfloat width), (width))                                                               \
    X(void, PointSize, (GLfloat size), (size))                                                                 \
    X(void, LineStipple, (GLint factor, GLushort pattern), (factor, pattern))                                 \
    /* Issue 17: clip planes and fragment operations (gl_fragops.cpp). */                                       \
    X(void, ClipPlane, (GLenum plane, const GLdouble* equation), (plane, equation))                           \
    X(void, GetClipPlane, (GLenum plane, GLdouble* equation), (plane, equation))                               \
    X(void, Scissor, (GLint x, GLint y, GLsizei width, GLsizei height), (x, y, width, height)) \
    /* Issue 17: raster position, bitmaps and pixel rectangles (gl_raster_pos.cpp). */ \
    X(void, RasterPos2s, (GLshort x, GLshort y), (x, y)) \
    X(void, RasterPos2sv, (const GLshort* v), (v)) \
    X(void, RasterPos2i, (GLint x, GLint y), (x, y)) \
    X(void, RasterPos2iv, (const GLint* v), (v)) \
    X(void, RasterPos2f, (GLfloat x, GLfloat y), (x, y)) \
    X(void, RasterPos2fv, (const GLfloat* v), (v)) \
    X(void, RasterPos2d, (GLdouble x, GLdouble y), (x, y)) \
    X(void, RasterPos2dv, (const GLdouble* v), (v)) \
    X(void, RasterPos3s, (GLshort x, GLshort y, GLshort z), (x, y, z)) \
    X(void, RasterPos3sv, (const GLshort* v), (v)) \
    X(void, RasterPos3i, (GLint x, GLint y, GLint z), (x, y, z)) \
    X(void, RasterPos3iv, (const GLint* v), (v)) \
    X(void, RasterPos3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z)) \
    X(void, RasterPos3fv, (const GLfloat* v), (v)) \
    X(void, RasterPos3d, (GLdouble x, GLdouble y, GLdouble z), (x, y, z)) \
    X(void, RasterPos3dv, (const GLdouble* v), (v)) \
    X(void, RasterPos4s, (GLshort x, GLshort y, GLshort z, GLshort w), (x, y, z, w)) \
    X(void, RasterPos4sv, (const GLshort* v), (v)) \
    X(void, RasterPos4i, (GLint x, GLint y, GLint z, GLint w), (x, y, z, w)) \
    X(void, RasterPos4iv, (const GLint* v), (v)) \
    X(void, RasterPos4f, (GLfloat x, GLfloat y, GLfloat z, GLfloat w), (x, y, z, w)) \
    X(void, RasterPos4fv, (const GLfloat* v), (v)) \
    X(void, RasterPos4d, (GLdouble x, GLdouble y, GLdouble z, GLdouble w), (x, y, z, w)) \
    X(void, RasterPos4dv, (const GLdouble* v), (v)) \
    X(void, WindowPos2s, (GLshort x, GLshort y), (x, y)) \
    X(void, WindowPos2sv, (const GLshort* v), (v)) \
    X(void, WindowPos2i, (GLint x, GLint y), (x, y)) \
    X(void, WindowPos2iv, (const GLint* v), (v)) \
    X(void, WindowPos2f, (GLfloat x, GLfloat y), (x, y)) \
    X(void, WindowPos2fv, (const GLfloat* v), (v)) \
    X(void, WindowPos2d, (GLdouble x, GLdouble y), (x, y)) \
    X(void, WindowPos2dv, (const GLdouble* v), (v)) \
    X(void, WindowPos3s, (GLshort x, GLshort y, GLshort z), (x, y, z)) \
    X(void, WindowPos3sv, (const GLshort* v), (v)) \
    X(void, WindowPos3i, (GLint x, GLint y, GLint z), (x, y, z)) \
    X(void, WindowPos3iv, (const GLint* v), (v)) \
    X(void, WindowPos3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z)) \
    X(void, WindowPos3fv, (const GLfloat* v), (v)) \
    X(void, WindowPos3d, (GLdouble x, GLdouble y, GLdouble z), (x, y, z)) \
    X(void, WindowPos3dv, (const GLdouble* v), (v)) \
    X(void, Bitmap, (GLsizei width, GLsizei height, GLfloat xorig, GLfloat yorig, GLfloat xmove, GLfloat ymove, const GLubyte* bitmap), (width, height, xorig, yorig, xmove, ymove, bitmap)) \
    X(void, DrawPixels, (GLsizei width, GLsizei height, GLenum format, GLenum type, const GLvoid* pixels), (width, height, format, type, pixels)) \
    /* Issue 17: fog (gl_fog.cpp). */                                                                          \
    X(void, Fogf, (GLenum pname, GLfloat param), (pname, param))                                               \
    X(void, Fogfv, (GLenum pname, const GLfloat* params), (pname, params))                                     \
    X(void, Fogi, (GLenum pname, GLint param), (pname, param))                                                 \
    X(void, Fogiv, (GLenum pname, const GLint* params), (pname, params)) \
    /* Issue 17: alpha test and polygon stipple (gl_fragtests.cpp). */                                          \
    X(void, AlphaFunc, (GLenum func, GLclampf ref), (func, ref))                                               \
    X(void, PolygonStipple, (const GLubyte* mask), (mask))                                                     \
    X(void, GetPolygonStipple, (GLubyte* mask), (mask)) \
    /* Issue 17: polygon mode and offset (gl_polygon.cpp). */                                                   \
    X(void, PolygonMode, (GLenum face, GLenum mode), (face, mode))                                             \
    X(void, PolygonOffset, (GLfloat factor, GLfloat units), (factor, units)) \
    /* Issue 17: blending (gl_blend.cpp). */                                                                   \
    X(void, BlendFunc, (GLenum src, GLenum dst), (src, dst))                                                   \
    X(void, BlendFuncSeparate, (GLenum src_rgb, GLenum dst_rgb, GLenum src_alpha, GLenum dst_alpha), (src_rgb, dst_rgb, src_alpha, dst_alpha)) \
    X(void, BlendEquation, (GLenum mode), (mode))                                                              \
    X(void, BlendEquationSeparate, (GLenum rgb, GLenum alpha), (rgb, alpha))                                   \
    X(void, BlendColor, (GLfloat r, GLfloat g, GLfloat b, GLfloat a), (r, g, b, a)) \
    /* Issue 19: texturing (gl_texture.cpp). */                                                             \
    X(void, GenTextures, (GLsizei n, GLuint* textures), (n, textures))                                         \
    X(void, DeleteTextures, (GLsizei n, const GLuint* textures), (n, textures))                                \
    X(GLboolean, IsTexture, (GLuint texture), (texture))                                                       \
    X(void, BindTexture, (GLenum target, GLuint texture), (target, texture))                                   \
    X(void, TexImage2D, (GLenum target, GLint level, GLint internalformat, GLsizei width, GLsizei height, GLint border, GLenum format, GLenum type, const GLvoid* pixels), (target, level, internalformat, width, height, border, format, type, pixels)) \
    X(void, TexSubImage2D, (GLenum target, GLint level, GLint xoffset, GLint yoffset, GLsizei width, GLsizei height, GLenum format, GLenum type, const GLvoid* pixels), (target, level, xoffset, yoffset, width, height, format, type, pixels)) \
    X(void, TexParameterf, (GLenum target, GLenum pname, GLfloat param), (target, pname, param))              \
    X(void, TexParameterfv, (GLenum target, GLenum pname, const GLfloat* params), (target, pname, params))    \
    X(void, TexParameteri, (GLenum target, GLenum pname, GLint param), (target, pname, param))                \
    X(void, TexParameteriv, (GLenum target, GLenum pname, const GLint* params), (target, pname, params))      \
    X(void, GetTexParameterfv, (GLenum target, GLenum pname, GLfloat* params), (target, pname, params))       \
    X(void, GetTexParameteriv, (GLenum target, GLenum pname, GLint* params), (target, pname, params))         \
    X(void, GetTexLevelParameteriv, (GLenum target, GLint level, GLenum pname, GLint* params), (target, level, pname, params)) \
    X(void, GetTexLevelParameterfv, (GLenum target, GLint level, GLenum pname, GLfloat* params), (target, level, pname, params)) \
    X(void, TexEnvf, (GLenum target, GLenum pname, GLfloat param), (target, pname, param))                    \
    X(void, TexEnvfv, (GLenum target, GLenum pname, const GLfloat* params), (target, pname, params))          \
    X(void, TexEnvi, (GLenum target, GLenum pname, GLint param), (target, pname, param))                      \
    X(void, TexEnviv, (GLenum target, GLenum pname, const GLint* params), (target, pname, params))            \
    X(void, GetTexEnvfv, (GLenum target, GLenum pname, GLfloat* params), (target, pname, params))             \
    X(void, GetTexEnviv, (GLenum target, GLenum pname, GLint* params), (target, pname, params))               \
    X(void, TexGenf, (GLenum coord, GLenum pname, GLfloat param), (coord, pname, param))                      \
    X(void, TexGenfv, (GLenum coord, GLenum pname, const GLfloat* params), (coord, pname, params))            \
    X(void, TexGeni, (GLenum coord, GLenum pname, GLint param), (coord, pname, param))                        \
    X(void, TexGeniv, (GLenum coord, GLenum pname, const GLint* params), (coord, pname, params))              \
    X(void, TexGend, (GLenum coord, GLenum pname, GLdouble param), (coord, pname, param))                     \
    X(void, TexGendv, (GLenum coord, GLenum pname, const GLdouble* params), (coord, pname, params))           \
    X(void, GetTexGenfv, (GLenum coord, GLenum pname, GLfloat* params), (coord, pname, params))               \
    X(void, GetTexGeniv, (GLenum coord, GLenum pname, GLint* params), (coord, pname, params))                 \
    /* Issue 18: the extension names of those core entry points whose extensions GL_EXTENSIONS lists, as Mesa exports them (gl_variants.cpp). */ \
    X(void, BlendColorEXT, (GLfloat r, GLfloat g, GLfloat b, GLfloat a), (r, g, b, a)) \
    X(void, BlendEquationEXT, (GLenum mode), (mode)) \
    X(void, BlendFuncSeparateEXT, (GLenum src_rgb, GLenum dst_rgb, GLenum src_alpha, GLenum dst_alpha), (src_rgb, dst_rgb, src_alpha, dst_alpha)) \
    X(void, DrawRangeElementsEXT, (GLenum mode, GLuint start, GLuint end, GLsizei count, GLenum type, const GLvoid* indices), (mode, start, end, count, type, indices)) \
    X(void, LoadTransposeMatrixfARB, (const GLfloat* m), (m)) \
    X(void, LoadTransposeMatrixdARB, (const GLdouble* m), (m)) \
    X(void, MultTransposeMatrixfARB, (const GLfloat* m), (m)) \
    X(void, MultTransposeMatrixdARB, (const GLdouble* m), (m)) \
    X(void, WindowPos2sARB, (GLshort x, GLshort y), (x, y)) \
    X(void, WindowPos2svARB, (const GLshort* v), (v)) \
    X(void, WindowPos2iARB, (GLint x, GLint y), (x, y)) \
    X(void, WindowPos2ivARB, (const GLint* v), (v)) \
    X(void, WindowPos2fARB, (GLfloat x, GLfloat y), (x, y)) \
    X(void, WindowPos2fvARB, (const GLfloat* v), (v)) \
    X(void, WindowPos2dARB, (GLdouble x, GLdouble y), (x, y)) \
    X(void, WindowPos2dvARB, (const GLdouble* v), (v)) \
    X(void, WindowPos3sARB, (GLshort x, GLshort y, GLshort z), (x, y, z)) \
    X(void, WindowPos3svARB, (const GLshort* v), (v)) \
    X(void, WindowPos3iARB, (GLint x, GLint y, GLint z), (x, y, z)) \
    X(void, WindowPos3ivARB, (const GLint* v), (v)) \
    X(void, WindowPos3fARB, (GLfloat x, GLfloat y, GLfloat z), (x, y, z)) \
    X(void, WindowPos3fvARB, (const GLfloat* v), (v)) \
    X(void, WindowPos3dARB, (GLdouble x, GLdouble y, GLdouble z), (x, y, z)) \
    X(void, WindowPos3dvARB, (const GLdouble* v), (v))

#define FFSHIM_DECLARE_GL(ret, name, params, args) ret name params;

namespace ffshim::gl {
FFSHIM_GL_ENTRY_POINTS(FFSHIM_DECLARE_GL)
} // namespace ffshim::gl
