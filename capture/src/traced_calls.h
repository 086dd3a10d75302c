// The GL calls the layer records into call streams (docs/capture.md, "Call streams"): every call of the
// ffconform-calls/1 format that a program issues (docs/calls.md, "Calls"; GlTable's entries, queries aside), and
// the variants normalised to one of them without changing a value. The X-macro is expanded by capture.cpp into
// exported wrappers; capture/cmake/make_trampolines.cmake reads the names from this file (one FFCAP_TRACE per line)
// so that they get no trampoline.
//
// FFCAP_TRACE(name, parameters, arguments, the recording call on GlTable t)
// clang-format off: a table, one entry per line
#define FFCAP_TRACED_CALLS(FFCAP_TRACE) \
FFCAP_TRACE(glEnable, (GLenum cap), (cap), t.Enable(cap)) \
FFCAP_TRACE(glDisable, (GLenum cap), (cap), t.Disable(cap)) \
FFCAP_TRACE(glShadeModel, (GLenum mode), (mode), t.ShadeModel(mode)) \
FFCAP_TRACE(glFrontFace, (GLenum mode), (mode), t.FrontFace(mode)) \
FFCAP_TRACE(glCullFace, (GLenum mode), (mode), t.CullFace(mode)) \
FFCAP_TRACE(glDepthFunc, (GLenum func), (func), t.DepthFunc(func)) \
FFCAP_TRACE(glViewport, (GLint x, GLint y, GLsizei w, GLsizei h), (x, y, w, h), t.Viewport(x, y, w, h)) \
FFCAP_TRACE(glClearColor, (GLclampf r, GLclampf g, GLclampf b, GLclampf a), (r, g, b, a), t.ClearColor(r, g, b, a)) \
FFCAP_TRACE(glClearDepth, (GLclampd d), (d), t.ClearDepth(d)) \
FFCAP_TRACE(glClearStencil, (GLint s), (s), t.ClearStencil(s)) \
FFCAP_TRACE(glClear, (GLbitfield mask), (mask), t.Clear(mask)) \
FFCAP_TRACE(glStencilFunc, (GLenum func, GLint ref, GLuint mask), (func, ref, mask), t.StencilFunc(func, ref, mask)) \
FFCAP_TRACE(glStencilOp, (GLenum f, GLenum zf, GLenum zp), (f, zf, zp), t.StencilOp(f, zf, zp)) \
FFCAP_TRACE(glMatrixMode, (GLenum mode), (mode), t.MatrixMode(mode)) \
FFCAP_TRACE(glLoadIdentity, (), (), t.LoadIdentity()) \
FFCAP_TRACE(glLoadMatrixf, (const GLfloat* m), (m), t.LoadMatrixf(m)) \
FFCAP_TRACE(glMultMatrixf, (const GLfloat* m), (m), t.MultMatrixf(m)) \
FFCAP_TRACE(glPushMatrix, (), (), t.PushMatrix()) \
FFCAP_TRACE(glPopMatrix, (), (), t.PopMatrix()) \
FFCAP_TRACE(glTranslatef, (GLfloat x, GLfloat y, GLfloat z), (x, y, z), t.Translatef(x, y, z)) \
FFCAP_TRACE(glRotatef, (GLfloat a, GLfloat x, GLfloat y, GLfloat z), (a, x, y, z), t.Rotatef(a, x, y, z)) \
FFCAP_TRACE(glScalef, (GLfloat x, GLfloat y, GLfloat z), (x, y, z), t.Scalef(x, y, z)) \
FFCAP_TRACE(glFrustum, (GLdouble l, GLdouble r, GLdouble b, GLdouble tp, GLdouble n, GLdouble f), \
            (l, r, b, tp, n, f), t.Frustum(l, r, b, tp, n, f)) \
FFCAP_TRACE(glOrtho, (GLdouble l, GLdouble r, GLdouble b, GLdouble tp, GLdouble n, GLdouble f), \
            (l, r, b, tp, n, f), t.Ortho(l, r, b, tp, n, f)) \
FFCAP_TRACE(glLightf, (GLenum light, GLenum pname, GLfloat p), (light, pname, p), t.Lightf(light, pname, p)) \
FFCAP_TRACE(glLightfv, (GLenum light, GLenum pname, const GLfloat* p), (light, pname, p), t.Lightfv(light, pname, p)) \
FFCAP_TRACE(glLightModelf, (GLenum pname, GLfloat p), (pname, p), t.LightModelf(pname, p)) \
FFCAP_TRACE(glLightModelfv, (GLenum pname, const GLfloat* p), (pname, p), t.LightModelfv(pname, p)) \
FFCAP_TRACE(glLightModeli, (GLenum pname, GLint p), (pname, p), t.LightModeli(pname, p)) \
FFCAP_TRACE(glMaterialf, (GLenum face, GLenum pname, GLfloat p), (face, pname, p), t.Materialf(face, pname, p)) \
FFCAP_TRACE(glMaterialfv, (GLenum face, GLenum pname, const GLfloat* p), (face, pname, p), \
            t.Materialfv(face, pname, p)) \
FFCAP_TRACE(glColorMaterial, (GLenum face, GLenum mode), (face, mode), t.ColorMaterial(face, mode)) \
FFCAP_TRACE(glBegin, (GLenum mode), (mode), t.Begin(mode)) \
FFCAP_TRACE(glEnd, (), (), t.End()) \
FFCAP_TRACE(glColor4f, (GLfloat r, GLfloat g, GLfloat b, GLfloat a), (r, g, b, a), t.Color4f(r, g, b, a)) \
FFCAP_TRACE(glNormal3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z), t.Normal3f(x, y, z)) \
FFCAP_TRACE(glVertex3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z), t.Vertex3f(x, y, z)) \
FFCAP_TRACE(glVertex4f, (GLfloat x, GLfloat y, GLfloat z, GLfloat w), (x, y, z, w), t.Vertex4f(x, y, z, w)) \
FFCAP_TRACE(glNewList, (GLuint list, GLenum mode), (list, mode), t.NewList(list, mode)) \
FFCAP_TRACE(glEndList, (), (), t.EndList()) \
FFCAP_TRACE(glCallList, (GLuint list), (list), t.CallList(list)) \
FFCAP_TRACE(glPushAttrib, (GLbitfield mask), (mask), t.PushAttrib(mask)) \
FFCAP_TRACE(glPopAttrib, (), (), t.PopAttrib()) \
FFCAP_TRACE(glMap2f, (GLenum target, GLfloat u1, GLfloat u2, GLint us, GLint uo, GLfloat v1, GLfloat v2, GLint vs, \
            GLint vo, const GLfloat* p), (target, u1, u2, us, uo, v1, v2, vs, vo, p), \
            t.Map2f(target, u1, u2, us, uo, v1, v2, vs, vo, p)) \
FFCAP_TRACE(glMapGrid2f, (GLint un, GLfloat u1, GLfloat u2, GLint vn, GLfloat v1, GLfloat v2), \
            (un, u1, u2, vn, v1, v2), t.MapGrid2f(un, u1, u2, vn, v1, v2)) \
FFCAP_TRACE(glEvalMesh2, (GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2), (mode, i1, i2, j1, j2), \
            t.EvalMesh2(mode, i1, i2, j1, j2)) \
FFCAP_TRACE(glLineWidth, (GLfloat w), (w), t.LineWidth(w)) \
FFCAP_TRACE(glPointSize, (GLfloat s), (s), t.PointSize(s)) \
FFCAP_TRACE(glLineStipple, (GLint factor, GLushort pattern), (factor, pattern), t.LineStipple(factor, pattern)) \
FFCAP_TRACE(glClipPlane, (GLenum plane, const GLdouble* eq), (plane, eq), t.ClipPlane(plane, eq)) \
FFCAP_TRACE(glScissor, (GLint x, GLint y, GLsizei w, GLsizei h), (x, y, w, h), t.Scissor(x, y, w, h)) \
FFCAP_TRACE(glRasterPos4f, (GLfloat x, GLfloat y, GLfloat z, GLfloat w), (x, y, z, w), t.RasterPos4f(x, y, z, w)) \
FFCAP_TRACE(glBitmap, (GLsizei w, GLsizei h, GLfloat xo, GLfloat yo, GLfloat xm, GLfloat ym, const GLubyte* b), \
            (w, h, xo, yo, xm, ym, b), t.Bitmap(w, h, xo, yo, xm, ym, b)) \
FFCAP_TRACE(glPixelStorei, (GLenum pname, GLint p), (pname, p), record_pixel_store(t, pname, p)) \
FFCAP_TRACE(glFogf, (GLenum pname, GLfloat p), (pname, p), t.Fogf(pname, p)) \
FFCAP_TRACE(glFogfv, (GLenum pname, const GLfloat* p), (pname, p), t.Fogfv(pname, p)) \
FFCAP_TRACE(glFogi, (GLenum pname, GLint p), (pname, p), t.Fogi(pname, p)) \
FFCAP_TRACE(glAlphaFunc, (GLenum func, GLclampf ref), (func, ref), t.AlphaFunc(func, ref)) \
FFCAP_TRACE(glPolygonStipple, (const GLubyte* mask), (mask), t.PolygonStipple(mask)) \
FFCAP_TRACE(glPolygonMode, (GLenum face, GLenum mode), (face, mode), t.PolygonMode(face, mode)) \
FFCAP_TRACE(glPolygonOffset, (GLfloat factor, GLfloat units), (factor, units), t.PolygonOffset(factor, units)) \
FFCAP_TRACE(glBlendFunc, (GLenum s, GLenum d), (s, d), t.BlendFunc(s, d)) \
FFCAP_TRACE(glBlendFuncSeparate, (GLenum sr, GLenum dr, GLenum sa, GLenum da), (sr, dr, sa, da), \
            t.BlendFuncSeparate(sr, dr, sa, da)) \
FFCAP_TRACE(glBlendEquationSeparate, (GLenum rgb, GLenum alpha), (rgb, alpha), t.BlendEquationSeparate(rgb, alpha)) \
FFCAP_TRACE(glBlendColor, (GLfloat r, GLfloat g, GLfloat b, GLfloat a), (r, g, b, a), t.BlendColor(r, g, b, a)) \
FFCAP_TRACE(glDepthMask, (GLboolean flag), (flag), t.DepthMask(flag)) \
/* Issue 19: texturing. Texels only of GL_UNSIGNED_BYTE (or none) and at the initial row length and skips, which */ \
/* the stream's byte counts assume (record_texels); glGenTextures is wrapped in capture.cpp (it records the names */ \
/* the library gave, after the call). */ \
FFCAP_TRACE(glTexImage2D, (GLenum target, GLint level, GLint internal, GLsizei w, GLsizei h, GLint border, \
            GLenum format, GLenum type, const GLvoid* pixels), (target, level, internal, w, h, border, format, type, \
            pixels), record_texels(w, h, format, type, pixels) ? \
            t.TexImage2D(target, level, internal, w, h, border, format, type, pixels) : not_recorded()) \
FFCAP_TRACE(glTexSubImage2D, (GLenum target, GLint level, GLint x, GLint y, GLsizei w, GLsizei h, GLenum format, \
            GLenum type, const GLvoid* pixels), (target, level, x, y, w, h, format, type, pixels), \
            record_texels(w, h, format, type, pixels) ? \
            t.TexSubImage2D(target, level, x, y, w, h, format, type, pixels) : not_recorded()) \
FFCAP_TRACE(glTexParameteri, (GLenum target, GLenum pname, GLint p), (target, pname, p), \
            t.TexParameteri(target, pname, p)) \
FFCAP_TRACE(glTexParameterf, (GLenum target, GLenum pname, GLfloat p), (target, pname, p), \
            t.TexParameterf(target, pname, p)) \
FFCAP_TRACE(glTexParameterfv, (GLenum target, GLenum pname, const GLfloat* p), (target, pname, p), \
            t.TexParameterfv(target, pname, p)) \
FFCAP_TRACE(glTexEnvi, (GLenum target, GLenum pname, GLint p), (target, pname, p), t.TexEnvi(target, pname, p)) \
FFCAP_TRACE(glTexEnvf, (GLenum target, GLenum pname, GLfloat p), (target, pname, p), t.TexEnvf(target, pname, p)) \
FFCAP_TRACE(glTexEnvfv, (GLenum target, GLenum pname, const GLfloat* p), (target, pname, p), \
            t.TexEnvfv(target, pname, p)) \
FFCAP_TRACE(glTexGeni, (GLenum coord, GLenum pname, GLint p), (coord, pname, p), t.TexGeni(coord, pname, p)) \
FFCAP_TRACE(glTexGenfv, (GLenum coord, GLenum pname, const GLfloat* p), (coord, pname, p), \
            t.TexGenfv(coord, pname, p)) \
FFCAP_TRACE(glTexCoord2f, (GLfloat s, GLfloat tc), (s, tc), t.TexCoord2f(s, tc)) \
FFCAP_TRACE(glTexCoord4f, (GLfloat s, GLfloat tc, GLfloat r, GLfloat q), (s, tc, r, q), t.TexCoord4f(s, tc, r, q)) \
FFCAP_TRACE(glBindTexture, (GLenum target, GLuint texture), (target, texture), t.BindTexture(target, texture)) \
FFCAP_TRACE(glDeleteTextures, (GLsizei n, const GLuint* textures), (n, textures), \
            n <= ffc::calls::kMaxTextureNames ? t.DeleteTextures(n, textures) : not_recorded()) \
/* Normalised: GL's own definitions of these variants (the GL 1.x spec, "Vertex Specification": a missing */ \
/* colour alpha is 1, a missing z 0; integers are converted to float, exact below 2^24), checked against */ \
/* Mesa by tests/capture ("a frame's call stream reproduces it"). */ \
FFCAP_TRACE(glColor3f, (GLfloat r, GLfloat g, GLfloat b), (r, g, b), t.Color4f(r, g, b, 1.0f)) \
FFCAP_TRACE(glColor3fv, (const GLfloat* v), (v), t.Color4f(v[0], v[1], v[2], 1.0f)) \
FFCAP_TRACE(glColor4fv, (const GLfloat* v), (v), t.Color4f(v[0], v[1], v[2], v[3])) \
FFCAP_TRACE(glNormal3fv, (const GLfloat* v), (v), t.Normal3f(v[0], v[1], v[2])) \
FFCAP_TRACE(glVertex2f, (GLfloat x, GLfloat y), (x, y), t.Vertex3f(x, y, 0.0f)) \
FFCAP_TRACE(glVertex2fv, (const GLfloat* v), (v), t.Vertex3f(v[0], v[1], 0.0f)) \
FFCAP_TRACE(glVertex3fv, (const GLfloat* v), (v), t.Vertex3f(v[0], v[1], v[2])) \
FFCAP_TRACE(glVertex4fv, (const GLfloat* v), (v), t.Vertex4f(v[0], v[1], v[2], v[3])) \
/* Issue 19: a missing r is 0 and q 1 (GL 1.x, "Vertex Specification"). */ \
FFCAP_TRACE(glTexCoord2fv, (const GLfloat* v), (v), t.TexCoord2f(v[0], v[1])) \
FFCAP_TRACE(glTexCoord3f, (GLfloat s, GLfloat tc, GLfloat r), (s, tc, r), t.TexCoord4f(s, tc, r, 1.0f)) \
FFCAP_TRACE(glTexCoord4fv, (const GLfloat* v), (v), t.TexCoord4f(v[0], v[1], v[2], v[3])) \
FFCAP_TRACE(glTexCoord2i, (GLint s, GLint tc), (s, tc), exact_int(s) && exact_int(tc) ? \
            t.TexCoord2f(static_cast<GLfloat>(s), static_cast<GLfloat>(tc)) : not_recorded()) \
FFCAP_TRACE(glVertex2i, (GLint x, GLint y), (x, y), exact_int(x) && exact_int(y) ? \
            t.Vertex3f(static_cast<GLfloat>(x), static_cast<GLfloat>(y), 0.0f) : not_recorded()) \
/* Unsigned bytes as Mesa's vbo takes them (UBYTE_TO_FLOAT: u / 255.0f, a float division). */ \
FFCAP_TRACE(glColor3ub, (GLubyte r, GLubyte g, GLubyte b), (r, g, b), \
            t.Color4f(r / 255.0f, g / 255.0f, b / 255.0f, 1.0f)) \
FFCAP_TRACE(glColor4ub, (GLubyte r, GLubyte g, GLubyte b, GLubyte a), (r, g, b, a), \
            t.Color4f(r / 255.0f, g / 255.0f, b / 255.0f, a / 255.0f)) \
FFCAP_TRACE(glColor3ubv, (const GLubyte* v), (v), t.Color4f(v[0] / 255.0f, v[1] / 255.0f, v[2] / 255.0f, 1.0f)) \
FFCAP_TRACE(glColor4ubv, (const GLubyte* v), (v), \
            t.Color4f(v[0] / 255.0f, v[1] / 255.0f, v[2] / 255.0f, v[3] / 255.0f)) \
FFCAP_TRACE(glVertex3i, (GLint x, GLint y, GLint z), (x, y, z), exact_int(x) && exact_int(y) && exact_int(z) ? \
            t.Vertex3f(static_cast<GLfloat>(x), static_cast<GLfloat>(y), static_cast<GLfloat>(z)) : not_recorded()) \
/* The raster position: a missing z is 0, w 1 (Mesa's glRasterPos2f/2i/3f call its float rasterpos so). */ \
FFCAP_TRACE(glRasterPos2f, (GLfloat x, GLfloat y), (x, y), t.RasterPos4f(x, y, 0.0f, 1.0f)) \
FFCAP_TRACE(glRasterPos3f, (GLfloat x, GLfloat y, GLfloat z), (x, y, z), t.RasterPos4f(x, y, z, 1.0f)) \
FFCAP_TRACE(glRasterPos2i, (GLint x, GLint y), (x, y), exact_int(x) && exact_int(y) ? \
            t.RasterPos4f(static_cast<GLfloat>(x), static_cast<GLfloat>(y), 0.0f, 1.0f) : not_recorded()) \
/* glRect as Mesa draws it: glBegin(GL_QUADS), the corners by glVertex2f, glEnd (record_rect). */ \
FFCAP_TRACE(glRectf, (GLfloat x1, GLfloat y1, GLfloat x2, GLfloat y2), (x1, y1, x2, y2), record_rect(t, x1, y1, x2, y2)) \
FFCAP_TRACE(glRecti, (GLint x1, GLint y1, GLint x2, GLint y2), (x1, y1, x2, y2), \
            exact_int(x1) && exact_int(y1) && exact_int(x2) && exact_int(y2) ? \
            record_rect(t, static_cast<GLfloat>(x1), static_cast<GLfloat>(y1), static_cast<GLfloat>(x2), \
                        static_cast<GLfloat>(y2)) : not_recorded()) \
/* Doubles: Mesa rounds each to float before anything else (its vbo's glVertex3d and glNormal3d, and */ \
/* _mesa_Translated, _mesa_Scaled, _mesa_Rotated, _mesa_MultMatrixd, _mesa_LoadMatrixd call the float entry */ \
/* points with (GLfloat) casts), so the stream holds the floats Mesa computes with. */ \
FFCAP_TRACE(glVertex2d, (GLdouble x, GLdouble y), (x, y), t.Vertex3f(f(x), f(y), 0.0f)) \
FFCAP_TRACE(glVertex3d, (GLdouble x, GLdouble y, GLdouble z), (x, y, z), t.Vertex3f(f(x), f(y), f(z))) \
FFCAP_TRACE(glVertex3dv, (const GLdouble* v), (v), t.Vertex3f(f(v[0]), f(v[1]), f(v[2]))) \
FFCAP_TRACE(glNormal3d, (GLdouble x, GLdouble y, GLdouble z), (x, y, z), t.Normal3f(f(x), f(y), f(z))) \
FFCAP_TRACE(glColor3d, (GLdouble r, GLdouble g, GLdouble b), (r, g, b), t.Color4f(f(r), f(g), f(b), 1.0f)) \
FFCAP_TRACE(glTexCoord2d, (GLdouble s, GLdouble tc), (s, tc), t.TexCoord2f(f(s), f(tc))) \
FFCAP_TRACE(glColor3dv, (const GLdouble* v), (v), t.Color4f(f(v[0]), f(v[1]), f(v[2]), 1.0f)) \
FFCAP_TRACE(glMapGrid2d, (GLint un, GLdouble u1, GLdouble u2, GLint vn, GLdouble v1, GLdouble v2), \
            (un, u1, u2, vn, v1, v2), t.MapGrid2f(un, f(u1), f(u2), vn, f(v1), f(v2))) \
FFCAP_TRACE(glNormal3dv, (const GLdouble* v), (v), t.Normal3f(f(v[0]), f(v[1]), f(v[2]))) \
FFCAP_TRACE(glTranslated, (GLdouble x, GLdouble y, GLdouble z), (x, y, z), t.Translatef(f(x), f(y), f(z))) \
FFCAP_TRACE(glScaled, (GLdouble x, GLdouble y, GLdouble z), (x, y, z), t.Scalef(f(x), f(y), f(z))) \
FFCAP_TRACE(glRotated, (GLdouble a, GLdouble x, GLdouble y, GLdouble z), (a, x, y, z), \
            t.Rotatef(f(a), f(x), f(y), f(z))) \
FFCAP_TRACE(glMultMatrixd, (const GLdouble* m), (m), t.MultMatrixf(floats16(m).data())) \
FFCAP_TRACE(glLoadMatrixd, (const GLdouble* m), (m), t.LoadMatrixf(floats16(m).data()))
// clang-format on
