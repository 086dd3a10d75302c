// Recorder (calls.h): GL tables whose functions append calls to the recorder current on the thread.
//
// A GlTable holds plain function pointers, with no room for a `this`: like a GL context, the recorder is
// current per thread, and the functions find it there.
#include "ffconform/calls.h"

#include <GL/glext.h>

#include <cstring>

namespace ffc::calls {

namespace {
thread_local Recorder* t_current = nullptr;
} // namespace

// The recorder's private parts, for the table functions below.
struct RecorderAccess {
    static void add(CallId id, std::vector<Arg> args, std::optional<std::uint32_t> ret = std::nullopt) {
        if (!t_current) return; // no recorder current: the call goes nowhere, as a GL call without a context
        Call call;
        call.id = id;
        call.args = std::move(args);
        call.ret = ret;
        if (is_gl20_call(id)) t_current->stream_.header.gl_version = "2.0";
        t_current->stream_.calls.push_back(std::move(call));
    }
    static std::uint32_t create() { return t_current ? t_current->next_object_++ : 0; }
    // Issue 17: GL_UNPACK_ALIGNMENT as the current recorder's calls set it (glBitmap's rows; issue 19: texels).
    static GLint unpack_alignment() { return t_current ? t_current->unpack_alignment_ : 4; }
    static void set_unpack_alignment(GLint a) {
        if (t_current) t_current->unpack_alignment_ = a;
    }
};

namespace {

using A = RecorderAccess;
Arg I(std::int64_t v) { return v; }
Arg F(GLfloat v) { return v; }
Arg D(GLdouble v) { return v; }
Arg Fs(const GLfloat* p, std::size_t n) { return std::vector<float>(p, p + n); }

// How many floats a pointer call reads for `pname` (what GL reads; an unknown pname reads none).
std::size_t light_floats(GLenum pname) {
    switch (pname) {
    case GL_AMBIENT: case GL_DIFFUSE: case GL_SPECULAR: case GL_POSITION: return 4;
    case GL_SPOT_DIRECTION: return 3;
    case GL_SPOT_EXPONENT: case GL_SPOT_CUTOFF: case GL_CONSTANT_ATTENUATION: case GL_LINEAR_ATTENUATION:
    case GL_QUADRATIC_ATTENUATION: return 1;
    default: return 0;
    }
}
std::size_t material_floats(GLenum pname) {
    switch (pname) {
    case GL_AMBIENT: case GL_DIFFUSE: case GL_SPECULAR: case GL_EMISSION: case GL_AMBIENT_AND_DIFFUSE: return 4;
    case GL_COLOR_INDEXES: return 3;
    case GL_SHININESS: return 1;
    default: return 0;
    }
}
std::size_t light_model_floats(GLenum pname) {
    return pname == GL_LIGHT_MODEL_AMBIENT ? 4
           : pname == GL_LIGHT_MODEL_LOCAL_VIEWER || pname == GL_LIGHT_MODEL_TWO_SIDE ||
                   pname == GL_LIGHT_MODEL_COLOR_CONTROL
               ? 1
               : 0;
}

// Issue 19: a texel array as the stream holds it: the bytes GL reads at the recorded alignment, or null (no
// pixels, or a type other than GL_UNSIGNED_BYTE).
Arg texels(GLsizei w, GLsizei h, GLenum format, GLenum type, const GLvoid* pixels) {
    if (!pixels || type != GL_UNSIGNED_BYTE) return std::monostate{};
    const auto* p = static_cast<const std::uint8_t*>(pixels);
    return std::vector<std::uint8_t>(p, p + texel_bytes(w, h, format, RecorderAccess::unpack_alignment()));
}

const GlTable& recording_gl() {
    static const GlTable table = [] {
        GlTable t;
        t.Enable = [](GLenum cap) { A::add(CallId::Enable, {I(cap)}); };
        t.Disable = [](GLenum cap) { A::add(CallId::Disable, {I(cap)}); };
        t.ShadeModel = [](GLenum mode) { A::add(CallId::ShadeModel, {I(mode)}); };
        t.FrontFace = [](GLenum mode) { A::add(CallId::FrontFace, {I(mode)}); };
        t.CullFace = [](GLenum mode) { A::add(CallId::CullFace, {I(mode)}); };
        t.DepthFunc = [](GLenum func) { A::add(CallId::DepthFunc, {I(func)}); };
        t.Viewport = [](GLint x, GLint y, GLsizei w, GLsizei h) { A::add(CallId::Viewport, {I(x), I(y), I(w), I(h)}); };
        t.ClearColor = [](GLclampf r, GLclampf g, GLclampf b, GLclampf a) {
            A::add(CallId::ClearColor, {F(r), F(g), F(b), F(a)});
        };
        t.ClearDepth = [](GLclampd d) { A::add(CallId::ClearDepth, {D(d)}); };
        t.ClearStencil = [](GLint s) { A::add(CallId::ClearStencil, {I(s)}); };
        t.Clear = [](GLbitfield mask) { A::add(CallId::Clear, {I(mask)}); };
        t.StencilFunc = [](GLenum func, GLint ref, GLuint mask) { A::add(CallId::StencilFunc, {I(func), I(ref), I(mask)}); };
        t.StencilOp = [](GLenum a, GLenum b, GLenum c) { A::add(CallId::StencilOp, {I(a), I(b), I(c)}); };
        t.MatrixMode = [](GLenum mode) { A::add(CallId::MatrixMode, {I(mode)}); };
        t.LoadIdentity = [] { A::add(CallId::LoadIdentity, {}); };
        t.LoadMatrixf = [](const GLfloat* m) { A::add(CallId::LoadMatrixf, {Fs(m, 16)}); };
        t.MultMatrixf = [](const GLfloat* m) { A::add(CallId::MultMatrixf, {Fs(m, 16)}); };
        t.PushMatrix = [] { A::add(CallId::PushMatrix, {}); };
        t.PopMatrix = [] { A::add(CallId::PopMatrix, {}); };
        t.Translatef = [](GLfloat x, GLfloat y, GLfloat z) { A::add(CallId::Translatef, {F(x), F(y), F(z)}); };
        t.Rotatef = [](GLfloat a, GLfloat x, GLfloat y, GLfloat z) { A::add(CallId::Rotatef, {F(a), F(x), F(y), F(z)}); };
        t.Scalef = [](GLfloat x, GLfloat y, GLfloat z) { A::add(CallId::Scalef, {F(x), F(y), F(z)}); };
        t.Frustum = [](GLdouble l, GLdouble r, GLdouble b, GLdouble tp, GLdouble n, GLdouble f) {
            A::add(CallId::Frustum, {D(l), D(r), D(b), D(tp), D(n), D(f)});
        };
        t.Ortho = [](GLdouble l, GLdouble r, GLdouble b, GLdouble tp, GLdouble n, GLdouble f) {
            A::add(CallId::Ortho, {D(l), D(r), D(b), D(tp), D(n), D(f)});
        };
        t.Lightf = [](GLenum light, GLenum pname, GLfloat v) { A::add(CallId::Lightf, {I(light), I(pname), F(v)}); };
        t.Lightfv = [](GLenum light, GLenum pname, const GLfloat* v) {
            A::add(CallId::Lightfv, {I(light), I(pname), Fs(v, light_floats(pname))});
        };
        t.LightModelf = [](GLenum pname, GLfloat v) { A::add(CallId::LightModelf, {I(pname), F(v)}); };
        t.LightModelfv = [](GLenum pname, const GLfloat* v) {
            A::add(CallId::LightModelfv, {I(pname), Fs(v, light_model_floats(pname))});
        };
        t.LightModeli = [](GLenum pname, GLint v) { A::add(CallId::LightModeli, {I(pname), I(v)}); };
        t.Materialf = [](GLenum face, GLenum pname, GLfloat v) { A::add(CallId::Materialf, {I(face), I(pname), F(v)}); };
        t.Materialfv = [](GLenum face, GLenum pname, const GLfloat* v) {
            A::add(CallId::Materialfv, {I(face), I(pname), Fs(v, material_floats(pname))});
        };
        t.ColorMaterial = [](GLenum face, GLenum mode) { A::add(CallId::ColorMaterial, {I(face), I(mode)}); };
        t.Begin = [](GLenum mode) { A::add(CallId::Begin, {I(mode)}); };
        t.End = [] { A::add(CallId::End, {}); };
        t.Color4f = [](GLfloat r, GLfloat g, GLfloat b, GLfloat a) { A::add(CallId::Color4f, {F(r), F(g), F(b), F(a)}); };
        t.Normal3f = [](GLfloat x, GLfloat y, GLfloat z) { A::add(CallId::Normal3f, {F(x), F(y), F(z)}); };
        t.Vertex3f = [](GLfloat x, GLfloat y, GLfloat z) { A::add(CallId::Vertex3f, {F(x), F(y), F(z)}); };
        t.Vertex4f = [](GLfloat x, GLfloat y, GLfloat z, GLfloat w) { A::add(CallId::Vertex4f, {F(x), F(y), F(z), F(w)}); };
        t.Finish = [] { A::add(CallId::Finish, {}); };
        // evaluators
        t.Map2f = [](GLenum target, GLfloat u1, GLfloat u2, GLint us, GLint uo, GLfloat v1, GLfloat v2, GLint vs, GLint vo,
                     const GLfloat* p) {
            A::add(CallId::Map2f, {I(target), F(u1), F(u2), I(us), I(uo), F(v1), F(v2), I(vs), I(vo),
                                   Fs(p, map2_point_floats(target, us, uo, vs, vo))});
        };
        t.MapGrid2f = [](GLint un, GLfloat u1, GLfloat u2, GLint vn, GLfloat v1, GLfloat v2) {
            A::add(CallId::MapGrid2f, {I(un), F(u1), F(u2), I(vn), F(v1), F(v2)});
        };
        t.EvalMesh2 = [](GLenum mode, GLint i1, GLint i2, GLint j1, GLint j2) {
            A::add(CallId::EvalMesh2, {I(mode), I(i1), I(i2), I(j1), I(j2)});
        };
        // Lines and points (issue 17)
        t.LineWidth = [](GLfloat w) { A::add(CallId::LineWidth, {F(w)}); };
        t.PointSize = [](GLfloat s) { A::add(CallId::PointSize, {F(s)}); };
        t.LineStipple = [](GLint factor, GLushort pattern) { A::add(CallId::LineStipple, {I(factor), I(pattern)}); };
        // Queries: answered, not recorded (docs/calls.md, "Queries").
        t.ReadPixels = [](GLint, GLint, GLsizei w, GLsizei h, GLenum, GLenum, GLvoid* pixels) {
            if (pixels && w > 0 && h > 0) std::memset(pixels, 0, static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
        };
        t.GetError = []() -> GLenum { return GL_NO_ERROR; };
        t.GetString = [](GLenum) -> const GLubyte* { return reinterpret_cast<const GLubyte*>("ffconform call recorder"); };
        // call-order probes
        t.NewList = [](GLuint list, GLenum mode) { A::add(CallId::NewList, {I(list), I(mode)}); };
        t.EndList = [] { A::add(CallId::EndList, {}); };
        t.CallList = [](GLuint list) { A::add(CallId::CallList, {I(list)}); };
        t.PushAttrib = [](GLbitfield mask) { A::add(CallId::PushAttrib, {I(mask)}); };
        t.PopAttrib = [] { A::add(CallId::PopAttrib, {}); };
        // Issue 17: user clip planes.
        t.ClipPlane = [](GLenum plane, const GLdouble* e) {
            A::add(CallId::ClipPlane, {I(plane), std::vector<double>(e, e + 4)});
        };
        // Issue 17: scissor.
        t.Scissor = [](GLint x, GLint y, GLsizei w, GLsizei h) { A::add(CallId::Scissor, {I(x), I(y), I(w), I(h)}); };
        // Issue 17: raster position and bitmaps; glBitmap records the bytes GL reads at the recorded alignment.
        t.RasterPos4f = [](GLfloat x, GLfloat y, GLfloat z, GLfloat w) {
            A::add(CallId::RasterPos4f, {F(x), F(y), F(z), F(w)});
        };
        t.PixelStorei = [](GLenum pname, GLint param) {
            if (pname == GL_UNPACK_ALIGNMENT && (param == 1 || param == 2 || param == 4 || param == 8))
                A::set_unpack_alignment(param);
            A::add(CallId::PixelStorei, {I(pname), I(param)});
        };
        t.Bitmap = [](GLsizei w, GLsizei h, GLfloat xo, GLfloat yo, GLfloat xm, GLfloat ym, const GLubyte* bits) {
            const std::size_t n = bits ? bitmap_bytes(w, h, A::unpack_alignment()) : 0;
            A::add(CallId::Bitmap, {I(w), I(h), F(xo), F(yo), F(xm), F(ym), std::vector<std::int64_t>(bits, bits + n)});
        };
        // Issue 17: fog.
        t.Fogf = [](GLenum pname, GLfloat v) { A::add(CallId::Fogf, {I(pname), F(v)}); };
        t.Fogfv = [](GLenum pname, const GLfloat* v) { A::add(CallId::Fogfv, {I(pname), Fs(v, pname == GL_FOG_COLOR ? 4 : 1)}); };
        t.Fogi = [](GLenum pname, GLint v) { A::add(CallId::Fogi, {I(pname), I(v)}); };
        // Issue 17: alpha test and polygon stipple.
        t.AlphaFunc = [](GLenum func, GLclampf ref) { A::add(CallId::AlphaFunc, {I(func), F(ref)}); };
        t.PolygonStipple = [](const GLubyte* mask) {
            A::add(CallId::PolygonStipple, {std::vector<std::int64_t>(mask, mask + 128)});
        };
        // Issue 17: polygon mode and offset.
        t.PolygonMode = [](GLenum face, GLenum mode) { A::add(CallId::PolygonMode, {I(face), I(mode)}); };
        t.PolygonOffset = [](GLfloat factor, GLfloat units) { A::add(CallId::PolygonOffset, {F(factor), F(units)}); };
        // Issue 17: blending.
        t.BlendFunc = [](GLenum s, GLenum d) { A::add(CallId::BlendFunc, {I(s), I(d)}); };
        t.BlendFuncSeparate = [](GLenum sr, GLenum dr, GLenum sa, GLenum da) {
            A::add(CallId::BlendFuncSeparate, {I(sr), I(dr), I(sa), I(da)});
        };
        t.BlendEquationSeparate = [](GLenum rgb, GLenum alpha) { A::add(CallId::BlendEquationSeparate, {I(rgb), I(alpha)}); };
        t.BlendColor = [](GLfloat r, GLfloat g, GLfloat b, GLfloat a) { A::add(CallId::BlendColor, {F(r), F(g), F(b), F(a)}); };
        t.DepthMask = [](GLboolean flag) { A::add(CallId::DepthMask, {I(flag)}); };
        // Issue 19: texturing. Texel arrays are the bytes GL reads at the recorded alignment (as glBitmap's rows);
        // a type other than GL_UNSIGNED_BYTE, which a stream does not hold, is recorded with null pixels.
        t.TexImage2D = [](GLenum target, GLint level, GLint internal, GLsizei w, GLsizei h, GLint border, GLenum format,
                          GLenum type, const GLvoid* pixels) {
            A::add(CallId::TexImage2D, {I(target), I(level), I(internal), I(w), I(h), I(border), I(format), I(type),
                                        texels(w, h, format, type, pixels)});
        };
        t.TexSubImage2D = [](GLenum target, GLint level, GLint x, GLint y, GLsizei w, GLsizei h, GLenum format,
                             GLenum type, const GLvoid* pixels) {
            A::add(CallId::TexSubImage2D, {I(target), I(level), I(x), I(y), I(w), I(h), I(format), I(type),
                                           texels(w, h, format, type, pixels)});
        };
        t.TexParameteri = [](GLenum target, GLenum pname, GLint v) { A::add(CallId::TexParameteri, {I(target), I(pname), I(v)}); };
        t.TexParameterf = [](GLenum target, GLenum pname, GLfloat v) { A::add(CallId::TexParameterf, {I(target), I(pname), F(v)}); };
        t.TexParameterfv = [](GLenum target, GLenum pname, const GLfloat* v) {
            A::add(CallId::TexParameterfv, {I(target), I(pname), Fs(v, pname == GL_TEXTURE_BORDER_COLOR ? 4 : 1)});
        };
        t.TexEnvi = [](GLenum target, GLenum pname, GLint v) { A::add(CallId::TexEnvi, {I(target), I(pname), I(v)}); };
        t.TexEnvf = [](GLenum target, GLenum pname, GLfloat v) { A::add(CallId::TexEnvf, {I(target), I(pname), F(v)}); };
        t.TexEnvfv = [](GLenum target, GLenum pname, const GLfloat* v) {
            A::add(CallId::TexEnvfv, {I(target), I(pname), Fs(v, pname == GL_TEXTURE_ENV_COLOR ? 4 : 1)});
        };
        t.TexGeni = [](GLenum coord, GLenum pname, GLint v) { A::add(CallId::TexGeni, {I(coord), I(pname), I(v)}); };
        t.TexGenfv = [](GLenum coord, GLenum pname, const GLfloat* v) {
            A::add(CallId::TexGenfv,
                   {I(coord), I(pname), Fs(v, pname == GL_OBJECT_PLANE || pname == GL_EYE_PLANE ? 4 : 1)});
        };
        t.TexCoord2f = [](GLfloat s, GLfloat tc) { A::add(CallId::TexCoord2f, {F(s), F(tc)}); };
        t.TexCoord4f = [](GLfloat s, GLfloat tc, GLfloat r, GLfloat q) {
            A::add(CallId::TexCoord4f, {F(s), F(tc), F(r), F(q)});
        };
        // Names from the count glCreate* take theirs from, recorded as given.
        t.GenTextures = [](GLsizei n, GLuint* textures) {
            std::vector<std::int64_t> names;
            for (GLsizei k = 0; k < n && textures; ++k) names.push_back(textures[k] = A::create());
            A::add(CallId::GenTextures, {I(n), std::move(names)});
        };
        t.BindTexture = [](GLenum target, GLuint texture) { A::add(CallId::BindTexture, {I(target), I(texture)}); };
        t.DeleteTextures = [](GLsizei n, const GLuint* textures) {
            A::add(CallId::DeleteTextures, {I(n), textures && n > 0 ? std::vector<std::int64_t>(textures, textures + n)
                                                                    : std::vector<std::int64_t>()});
        };
        return t;
    }();
    return table;
}

const GlslTable& recording_glsl() {
    static const GlslTable table = [] {
        GlslTable t;
        t.CreateShader = [](GLenum type) -> GLuint {
            const std::uint32_t name = A::create();
            A::add(CallId::CreateShader, {I(type)}, name);
            return name;
        };
        t.ShaderSource = [](GLuint shader, GLsizei count, const char* const* strings, const GLint* lengths) {
            std::vector<std::string> texts;
            std::vector<std::int64_t> sizes;
            for (GLsizei k = 0; k < count && strings; ++k) {
                if (lengths && lengths[k] >= 0) texts.emplace_back(strings[k], static_cast<std::size_t>(lengths[k]));
                else texts.emplace_back(strings[k]);
                if (lengths) sizes.push_back(lengths[k]);
            }
            A::add(CallId::ShaderSource,
                   {I(shader), I(count), std::move(texts), lengths ? Arg(std::move(sizes)) : Arg(std::monostate{})});
        };
        t.CompileShader = [](GLuint shader) { A::add(CallId::CompileShader, {I(shader)}); };
        t.CreateProgram = []() -> GLuint {
            const std::uint32_t name = A::create();
            A::add(CallId::CreateProgram, {}, name);
            return name;
        };
        t.AttachShader = [](GLuint program, GLuint shader) { A::add(CallId::AttachShader, {I(program), I(shader)}); };
        t.LinkProgram = [](GLuint program) { A::add(CallId::LinkProgram, {I(program)}); };
        t.UseProgram = [](GLuint program) { A::add(CallId::UseProgram, {I(program)}); };
        t.DeleteShader = [](GLuint shader) { A::add(CallId::DeleteShader, {I(shader)}); };
        t.DeleteProgram = [](GLuint program) { A::add(CallId::DeleteProgram, {I(program)}); };
        t.GetShaderiv = [](GLuint, GLenum, GLint* params) {
            if (params) *params = GL_TRUE;
        };
        t.GetShaderInfoLog = [](GLuint, GLsizei size, GLsizei* length, char* log) {
            if (length) *length = 0;
            if (log && size > 0) *log = '\0';
        };
        t.GetProgramiv = [](GLuint, GLenum, GLint* params) {
            if (params) *params = GL_TRUE;
        };
        t.GetProgramInfoLog = [](GLuint, GLsizei size, GLsizei* length, char* log) {
            if (length) *length = 0;
            if (log && size > 0) *log = '\0';
        };
        return t;
    }();
    return table;
}

} // namespace

Recorder::Recorder(Header header) { stream_.header = std::move(header); }

void Recorder::append(Call call) {
    if (is_gl20_call(call.id)) stream_.header.gl_version = "2.0";
    stream_.calls.push_back(std::move(call));
}
Recorder::~Recorder() {
    if (t_current == this) t_current = nullptr;
}

const GlTable& Recorder::gl() const { return recording_gl(); }
const GlslTable& Recorder::glsl() const { return recording_glsl(); }

void* Recorder::lookup(const char* name) {
    GlTable gl = recording_gl();
    GlslTable glsl = recording_glsl();
    for (int i = 0; i < kGlTableSize; ++i)
        if (std::strcmp(name, kGlTableNames[i]) == 0) return gl_table_slots(gl)[i];
    for (int i = 0; i < kGlslTableSize; ++i)
        if (std::strcmp(name, kGlslTableNames[i]) == 0) return glsl_table_slots(glsl)[i];
    return nullptr;
}

Recorder::Current::Current(Recorder& recorder) : previous_(t_current) { t_current = &recorder; }
Recorder::Current::~Current() { t_current = previous_; }

} // namespace ffc::calls
