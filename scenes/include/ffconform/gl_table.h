// The GL 1.x entry points a case is replayed through.
//
// Every backend is driven by the same sequence of calls on this table: for Mesa the pointers are
// libOSMesa's own functions (dlsym), for the shim they are the shim's. Nothing else about a case
// reaches a backend (docs/architecture.md, "Data flow").
#pragma once

#include <GL/gl.h>

namespace ffc {

struct GlTable {
    // State
    void (*Enable)(GLenum cap) = nullptr;
    void (*Disable)(GLenum cap) = nullptr;
    void (*ShadeModel)(GLenum mode) = nullptr;
    void (*FrontFace)(GLenum mode) = nullptr;
    void (*CullFace)(GLenum mode) = nullptr;
    void (*DepthFunc)(GLenum func) = nullptr;
    void (*Viewport)(GLint x, GLint y, GLsizei width, GLsizei height) = nullptr;
    void (*ClearColor)(GLclampf r, GLclampf g, GLclampf b, GLclampf a) = nullptr;
    void (*ClearDepth)(GLclampd depth) = nullptr;
    void (*ClearStencil)(GLint s) = nullptr;
    void (*Clear)(GLbitfield mask) = nullptr;
    void (*StencilFunc)(GLenum func, GLint ref, GLuint mask) = nullptr;
    void (*StencilOp)(GLenum fail, GLenum zfail, GLenum zpass) = nullptr;
    // Matrices
    void (*MatrixMode)(GLenum mode) = nullptr;
    void (*LoadIdentity)() = nullptr;
    void (*LoadMatrixf)(const GLfloat* m) = nullptr;
    void (*MultMatrixf)(const GLfloat* m) = nullptr;
    void (*PushMatrix)() = nullptr;
    void (*PopMatrix)() = nullptr;
    void (*Translatef)(GLfloat x, GLfloat y, GLfloat z) = nullptr;
    void (*Rotatef)(GLfloat angle, GLfloat x, GLfloat y, GLfloat z) = nullptr;
    void (*Scalef)(GLfloat x, GLfloat y, GLfloat z) = nullptr;
    void (*Frustum)(GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f) = nullptr;
    void (*Ortho)(GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f) = nullptr;
    // Lighting and material
    void (*Lightf)(GLenum light, GLenum pname, GLfloat param) = nullptr;
    void (*Lightfv)(GLenum light, GLenum pname, const GLfloat* params) = nullptr;
    void (*LightModelf)(GLenum pname, GLfloat param) = nullptr;
    void (*LightModelfv)(GLenum pname, const GLfloat* params) = nullptr;
    void (*LightModeli)(GLenum pname, GLint param) = nullptr;
    void (*Materialf)(GLenum face, GLenum pname, GLfloat param) = nullptr;
    void (*Materialfv)(GLenum face, GLenum pname, const GLfloat* params) = nullptr;
    void (*ColorMaterial)(GLenum face, GLenum mode) = nullptr;
    // Immediate mode
    void (*Begin)(GLenum mode) = nullptr;
    void (*End)() = nullptr;
    void (*Color4f)(GLfloat r, GLfloat g, GLfloat b, GLfloat a) = nullptr;
    void (*Normal3f)(GLfloat x, GLfloat y, GLfloat z) = nullptr;
    void (*Vertex3f)(GLfloat x, GLfloat y, GLfloat z) = nullptr;
    void (*Vertex4f)(GLfloat x, GLfloat y, GLfloat z, GLfloat w) = nullptr;
    // Readback and errors
    void (*Finish)() = nullptr;
    void (*ReadPixels)(GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type,
                       GLvoid* pixels) = nullptr;
    GLenum (*GetError)() = nullptr;
    const GLubyte* (*GetString)(GLenum name) = nullptr;
    // call-order probes (scene key "calls"): display lists and the attribute stack
    void (*NewList)(GLuint list, GLenum mode) = nullptr;
    void (*EndList)() = nullptr;
    void (*CallList)(GLuint list) = nullptr;
    void (*PushAttrib)(GLbitfield mask) = nullptr;
    void (*PopAttrib)() = nullptr;
    // Evaluators (objects of type bezier_patch)
    void (*Map2f)(GLenum target, GLfloat u1, GLfloat u2, GLint ustride, GLint uorder, GLfloat v1, GLfloat v2,
                  GLint vstride, GLint vorder, const GLfloat* points) = nullptr;
    void (*MapGrid2f)(GLint un, GLfloat u1, GLfloat u2, GLint vn, GLfloat v1, GLfloat v2) = nullptr;
    void (*EvalMesh2)(GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2) = nullptr;
    // Lines and points (issue 17)
    void (*LineWidth)(GLfloat width) = nullptr;
    void (*PointSize)(GLfloat size) = nullptr;
    void (*LineStipple)(GLint factor, GLushort pattern) = nullptr;
    // Issue 17: user clip planes.
    void (*ClipPlane)(GLenum plane, const GLdouble* equation) = nullptr;
    // Issue 17: scissor.
    void (*Scissor)(GLint x, GLint y, GLsizei width, GLsizei height) = nullptr;
    // Issue 17: raster position and bitmaps.
    void (*RasterPos4f)(GLfloat x, GLfloat y, GLfloat z, GLfloat w) = nullptr;
    void (*Bitmap)(GLsizei width, GLsizei height, GLfloat xorig, GLfloat yorig, GLfloat xmove, GLfloat ymove,
                   const GLubyte* bitmap) = nullptr;
    void (*PixelStorei)(GLenum pname, GLint param) = nullptr;
    // Issue 17: fog.
    void (*Fogf)(GLenum pname, GLfloat param) = nullptr;
    void (*Fogfv)(GLenum pname, const GLfloat* params) = nullptr;
    void (*Fogi)(GLenum pname, GLint param) = nullptr;
    // Issue 17: alpha test and polygon stipple.
    void (*AlphaFunc)(GLenum func, GLclampf ref) = nullptr;
    void (*PolygonStipple)(const GLubyte* mask) = nullptr;
    // Issue 17: polygon mode and offset.
    void (*PolygonMode)(GLenum face, GLenum mode) = nullptr;
    void (*PolygonOffset)(GLfloat factor, GLfloat units) = nullptr;
    // Issue 17: blending (scene key blend; glDepthMask for objects with depth_write false).
    void (*BlendFunc)(GLenum src, GLenum dst) = nullptr;
    void (*BlendFuncSeparate)(GLenum src_rgb, GLenum dst_rgb, GLenum src_alpha, GLenum dst_alpha) = nullptr;
    void (*BlendEquationSeparate)(GLenum rgb, GLenum alpha) = nullptr;
    void (*BlendColor)(GLfloat r, GLfloat g, GLfloat b, GLfloat a) = nullptr;
    void (*DepthMask)(GLboolean flag) = nullptr;
    // Issue 19: texturing (scene key "texture": unit 0's default texture object).
    void (*TexImage2D)(GLenum target, GLint level, GLint internalformat, GLsizei width, GLsizei height, GLint border,
                       GLenum format, GLenum type, const GLvoid* pixels) = nullptr;
    void (*TexParameteri)(GLenum target, GLenum pname, GLint param) = nullptr;
    void (*TexParameterf)(GLenum target, GLenum pname, GLfloat param) = nullptr;
    void (*TexParameterfv)(GLenum target, GLenum pname, const GLfloat* params) = nullptr;
    void (*TexEnvi)(GLenum target, GLenum pname, GLint param) = nullptr;
    void (*TexEnvf)(GLenum target, GLenum pname, GLfloat param) = nullptr;
    void (*TexEnvfv)(GLenum target, GLenum pname, const GLfloat* params) = nullptr;
    void (*TexGeni)(GLenum coord, GLenum pname, GLint param) = nullptr;
    void (*TexGenfv)(GLenum coord, GLenum pname, const GLfloat* params) = nullptr;
    void (*TexCoord2f)(GLfloat s, GLfloat t) = nullptr;
    // Issue 19: the call stream's texture calls (docs/calls.md), which its executor issues through this table:
    // texture objects, a sub-image, the four-component texture coordinate.
    void (*GenTextures)(GLsizei n, GLuint* textures) = nullptr;
    void (*BindTexture)(GLenum target, GLuint texture) = nullptr;
    void (*DeleteTextures)(GLsizei n, const GLuint* textures) = nullptr;
    void (*TexSubImage2D)(GLenum target, GLint level, GLint xoffset, GLint yoffset, GLsizei width, GLsizei height,
                          GLenum format, GLenum type, const GLvoid* pixels) = nullptr;
    void (*TexCoord4f)(GLfloat s, GLfloat t, GLfloat r, GLfloat q) = nullptr;
};

// Names of every entry above, in declaration order, as GL exports them ("glEnable", ...).
// A backend that resolves symbols by name walks this list.
inline constexpr const char* kGlTableNames[] = {
    "glEnable",      "glDisable",     "glShadeModel",   "glFrontFace",     "glCullFace",   "glDepthFunc",
    "glViewport",    "glClearColor",  "glClearDepth",   "glClearStencil",  "glClear",      "glStencilFunc",
    "glStencilOp",   "glMatrixMode",  "glLoadIdentity", "glLoadMatrixf",   "glMultMatrixf", "glPushMatrix",
    "glPopMatrix",   "glTranslatef",  "glRotatef",      "glScalef",        "glFrustum",    "glOrtho",
    "glLightf",      "glLightfv",     "glLightModelf",  "glLightModelfv",  "glLightModeli", "glMaterialf",
    "glMaterialfv",  "glColorMaterial", "glBegin",      "glEnd",           "glColor4f",    "glNormal3f",
    "glVertex3f",    "glVertex4f",    "glFinish",       "glReadPixels",    "glGetError",   "glGetString",
    // call-order probes
    "glNewList",     "glEndList",     "glCallList",     "glPushAttrib",    "glPopAttrib",
    // evaluators
    "glMap2f", "glMapGrid2f", "glEvalMesh2",
    // Lines and points (issue 17)
    "glLineWidth",   "glPointSize",   "glLineStipple",
    // Issue 17: user clip planes.
    "glClipPlane",
    // Issue 17: scissor.
    "glScissor",
    // Issue 17: raster position and bitmaps.
    "glRasterPos4f", "glBitmap", "glPixelStorei",
    // Issue 17: fog.
    "glFogf", "glFogfv", "glFogi",
    // Issue 17: alpha test and polygon stipple.
    "glAlphaFunc", "glPolygonStipple",
    // Issue 17: polygon mode and offset.
    "glPolygonMode", "glPolygonOffset",
    // Issue 17: blending.
    "glBlendFunc", "glBlendFuncSeparate", "glBlendEquationSeparate", "glBlendColor", "glDepthMask",
    // Issue 19: texturing.
    "glTexImage2D", "glTexParameteri", "glTexParameterf", "glTexParameterfv", "glTexEnvi", "glTexEnvf", "glTexEnvfv",
    "glTexGeni", "glTexGenfv", "glTexCoord2f",
    // Issue 19: the call stream's texture calls.
    "glGenTextures", "glBindTexture", "glDeleteTextures", "glTexSubImage2D", "glTexCoord4f",
};

// The table viewed as an array of untyped slots, in the order of kGlTableNames.
inline void** gl_table_slots(GlTable& table) { return reinterpret_cast<void**>(&table); }
inline constexpr int kGlTableSize = sizeof(kGlTableNames) / sizeof(kGlTableNames[0]);
static_assert(sizeof(GlTable) == kGlTableSize * sizeof(void*), "kGlTableNames must list every GlTable entry");

} // namespace ffc
