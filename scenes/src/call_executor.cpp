// execute_stream (calls.h): a parsed stream issued on a GlTable, call by call.
#include "ffconform/calls.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <unordered_map>

namespace ffc::calls {

namespace {

// The table slot of a call's entry point, by name; nullptr when the tables lack it.
void* entry_point(CallId id, const GlTable& gl, const GlslTable* glsl) {
    const char* name = call_info(id).name;
    GlTable g = gl;
    for (int i = 0; i < kGlTableSize; ++i)
        if (std::strcmp(name, kGlTableNames[i]) == 0) return gl_table_slots(g)[i];
    if (!glsl) return nullptr;
    GlslTable s = *glsl;
    for (int i = 0; i < kGlslTableSize; ++i)
        if (std::strcmp(name, kGlslTableNames[i]) == 0) return glsl_table_slots(s)[i];
    return nullptr;
}

// One call's arguments as the C types GL takes.
struct Args {
    const Call& call;
    const std::unordered_map<std::int64_t, GLuint>& objects;
    // A pointer argument padded with zeros to the most GL reads (16 floats), so an illegal call that names a
    // pname of more values than the stream gave reads zeros, not past the array.
    std::array<GLfloat, 16> floats{};

    std::int64_t i(std::size_t k) const { return std::get<std::int64_t>(call.args[k]); }
    GLenum e(std::size_t k) const { return static_cast<GLenum>(i(k)); }
    GLint n(std::size_t k) const { return static_cast<GLint>(i(k)); }
    GLuint u(std::size_t k) const { return static_cast<GLuint>(i(k)); }
    GLfloat f(std::size_t k) const { return std::get<float>(call.args[k]); }
    GLdouble d(std::size_t k) const { return std::get<double>(call.args[k]); }
    const GLfloat* fv(std::size_t k) {
        const auto& v = std::get<std::vector<float>>(call.args[k]);
        std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(v.size(), 16)), floats.begin());
        return floats.data();
    }
    // Issue 17: a Doubles argument (glClipPlane's 4), zeros past what the stream gave.
    std::array<GLdouble, 4> doubles{};
    const GLdouble* dv(std::size_t k) {
        const auto& v = std::get<std::vector<double>>(call.args[k]);
        std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(v.size(), 4)), doubles.begin());
        return doubles.data();
    }
    // Issue 17: a Bytes argument (glPolygonStipple's 128), zeros past what the stream gave.
    std::array<GLubyte, 128> bytes{};
    const GLubyte* bv(std::size_t k) {
        const auto& v = std::get<std::vector<std::int64_t>>(call.args[k]);
        for (std::size_t j = 0; j < std::min<std::size_t>(v.size(), 128); ++j) bytes[j] = static_cast<GLubyte>(v[j]);
        return bytes.data();
    }
    // The stream's object name as this GL named it; a name the stream never created is passed as written (an
    // illegal call keeps its illegal name).
    GLuint object(std::size_t k) const {
        auto it = objects.find(i(k));
        return it == objects.end() ? u(k) : it->second;
    }
};

// Issue 19: the pixel store the stream set (glPixelStorei), for how far GL may read a texel array.
struct Unpack {
    GLint row_length = 0, skip_rows = 0, skip_pixels = 0;
    void set(GLenum pname, GLint value) {
        if (value < 0) return; // GL refuses a negative value (GL_INVALID_VALUE) and keeps the old one
        if (pname == GL_UNPACK_ROW_LENGTH) row_length = value;
        if (pname == GL_UNPACK_SKIP_ROWS) skip_rows = value;
        if (pname == GL_UNPACK_SKIP_PIXELS) skip_pixels = value;
    }
};

// A Pixels argument as GL takes it: null, or the stream's bytes padded with zeros to the most GL may read for
// that size at any alignment and the stream's row length and skips (a stream's array holds exactly the bytes at its
// alignment without them: docs/calls.md), so that GL never reads past it.
struct Texels {
    std::vector<GLubyte> bytes;
    const GLvoid* pointer = nullptr;
    Texels(const Arg& arg, GLsizei width, GLsizei height, GLenum type, const Unpack& unpack) {
        const auto* v = std::get_if<std::vector<std::uint8_t>>(&arg);
        if (!v) return;
        std::size_t reach = 0;
        if (width > 0 && height > 0 && width <= (1 << 16) && height <= (1 << 16)) {
            const std::size_t pixel = type == GL_UNSIGNED_BYTE ? 4 : 16; // RGBA of bytes, or of 4-byte values
            const std::size_t row = static_cast<std::size_t>(std::max(unpack.row_length, width)) * pixel;
            const std::size_t stride = (row + 7) / 8 * 8;
            reach = (static_cast<std::size_t>(unpack.skip_rows) + static_cast<std::size_t>(height) + 1) * stride +
                    static_cast<std::size_t>(unpack.skip_pixels) * pixel;
        }
        bytes.assign(std::max(v->size(), reach), 0);
        std::copy(v->begin(), v->end(), bytes.begin());
        pointer = bytes.data();
    }
};

} // namespace

Result<ExecuteResult> execute_stream(const Stream& stream, const GlTable& gl, const GlslTable* glsl,
                                     const ExecuteOptions& options) {
    for (const Call& call : stream.calls)
        if (!entry_point(call.id, gl, glsl))
            return Error{"line " + std::to_string(call.line) + ": the stream calls " + call_info(call.id).name +
                         ", which this GL does not provide; expected a GL " + stream.header.gl_version +
                         " implementation"};
    if (options.errors_after_each_call && !gl.GetError)
        return Error{"glGetError is missing from the table; errors after each call need it"};

    ExecuteResult result;
    std::unordered_map<std::int64_t, GLuint> objects{{0, 0}};
    bool inside_begin = false; // after glBegin, before glEnd
    GLint unpack_alignment = 4; // Issue 17: GL_UNPACK_ALIGNMENT as the stream set it (glBitmap's rows)
    // Issue 19: the stream's texture names (its glGenTextures' answers) as this GL named them; the row length and
    // skips its glPixelStorei set (how far a texel array may be read).
    std::unordered_map<std::int64_t, GLuint> textures{{0, 0}};
    Unpack unpack;
    const auto texture = [&](std::int64_t name) {
        auto it = textures.find(name);
        return it == textures.end() ? static_cast<GLuint>(name) : it->second;
    };
    const auto keep = [&](GLuint name) { // a name the caller may delete afterwards, once
        if (name != 0 && std::find(result.textures.begin(), result.textures.end(), name) == result.textures.end())
            result.textures.push_back(name);
    };
    if (options.errors_after_each_call) {
        result.errors.reserve(stream.calls.size());
        while (gl.GetError() != GL_NO_ERROR) {
        }
    }
    for (const Call& call : stream.calls) {
        Args a{call, objects};
        switch (call.id) {
        case CallId::Enable: gl.Enable(a.e(0)); break;
        case CallId::Disable: gl.Disable(a.e(0)); break;
        case CallId::ShadeModel: gl.ShadeModel(a.e(0)); break;
        case CallId::FrontFace: gl.FrontFace(a.e(0)); break;
        case CallId::CullFace: gl.CullFace(a.e(0)); break;
        case CallId::DepthFunc: gl.DepthFunc(a.e(0)); break;
        case CallId::Viewport: gl.Viewport(a.n(0), a.n(1), a.n(2), a.n(3)); break;
        case CallId::ClearColor: gl.ClearColor(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::ClearDepth: gl.ClearDepth(a.d(0)); break;
        case CallId::ClearStencil: gl.ClearStencil(a.n(0)); break;
        case CallId::Clear: gl.Clear(static_cast<GLbitfield>(a.i(0))); break;
        case CallId::StencilFunc: gl.StencilFunc(a.e(0), a.n(1), a.u(2)); break;
        case CallId::StencilOp: gl.StencilOp(a.e(0), a.e(1), a.e(2)); break;
        case CallId::MatrixMode: gl.MatrixMode(a.e(0)); break;
        case CallId::LoadIdentity: gl.LoadIdentity(); break;
        case CallId::LoadMatrixf: gl.LoadMatrixf(a.fv(0)); break;
        case CallId::MultMatrixf: gl.MultMatrixf(a.fv(0)); break;
        case CallId::PushMatrix: gl.PushMatrix(); break;
        case CallId::PopMatrix: gl.PopMatrix(); break;
        case CallId::Translatef: gl.Translatef(a.f(0), a.f(1), a.f(2)); break;
        case CallId::Rotatef: gl.Rotatef(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::Scalef: gl.Scalef(a.f(0), a.f(1), a.f(2)); break;
        case CallId::Frustum: gl.Frustum(a.d(0), a.d(1), a.d(2), a.d(3), a.d(4), a.d(5)); break;
        case CallId::Ortho: gl.Ortho(a.d(0), a.d(1), a.d(2), a.d(3), a.d(4), a.d(5)); break;
        case CallId::Lightf: gl.Lightf(a.e(0), a.e(1), a.f(2)); break;
        case CallId::Lightfv: gl.Lightfv(a.e(0), a.e(1), a.fv(2)); break;
        case CallId::LightModelf: gl.LightModelf(a.e(0), a.f(1)); break;
        case CallId::LightModelfv: gl.LightModelfv(a.e(0), a.fv(1)); break;
        case CallId::LightModeli: gl.LightModeli(a.e(0), a.n(1)); break;
        case CallId::Materialf: gl.Materialf(a.e(0), a.e(1), a.f(2)); break;
        case CallId::Materialfv: gl.Materialfv(a.e(0), a.e(1), a.fv(2)); break;
        case CallId::ColorMaterial: gl.ColorMaterial(a.e(0), a.e(1)); break;
        case CallId::Begin: gl.Begin(a.e(0)); break;
        case CallId::End: gl.End(); break;
        case CallId::Color4f: gl.Color4f(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::Normal3f: gl.Normal3f(a.f(0), a.f(1), a.f(2)); break;
        case CallId::Vertex3f: gl.Vertex3f(a.f(0), a.f(1), a.f(2)); break;
        case CallId::Vertex4f: gl.Vertex4f(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::Finish: gl.Finish(); break;
        // evaluators
        case CallId::Map2f:
        { // all its points (fv keeps 16): an illegal call's shorter array is read no further than GL reads it
            const auto& points = std::get<std::vector<float>>(call.args[9]);
            static const GLfloat kNone[4] = {};
            gl.Map2f(a.e(0), a.f(1), a.f(2), a.n(3), a.n(4), a.f(5), a.f(6), a.n(7), a.n(8),
                     points.empty() ? kNone : points.data());
            break;
        }
        case CallId::MapGrid2f: gl.MapGrid2f(a.n(0), a.f(1), a.f(2), a.n(3), a.f(4), a.f(5)); break;
        case CallId::EvalMesh2: gl.EvalMesh2(a.e(0), a.n(1), a.n(2), a.n(3), a.n(4)); break;
        case CallId::CreateShader: {
            const GLuint name = glsl->CreateShader(a.e(0));
            if (call.ret) objects[*call.ret] = name;
            if (name) result.shaders.push_back(name);
            break;
        }
        case CallId::ShaderSource: {
            const auto& texts = std::get<std::vector<std::string>>(call.args[2]);
            std::vector<const char*> strings;
            for (const auto& t : texts) strings.push_back(t.c_str());
            std::vector<GLint> lengths;
            if (const auto* l = std::get_if<std::vector<std::int64_t>>(&call.args[3]))
                for (auto x : *l) lengths.push_back(static_cast<GLint>(x));
            const bool has_lengths = std::holds_alternative<std::vector<std::int64_t>>(call.args[3]);
            glsl->ShaderSource(a.object(0), a.n(1), strings.data(), has_lengths ? lengths.data() : nullptr);
            break;
        }
        case CallId::CompileShader: glsl->CompileShader(a.object(0)); break;
        case CallId::CreateProgram: {
            const GLuint name = glsl->CreateProgram();
            if (call.ret) objects[*call.ret] = name;
            if (name) result.programs.push_back(name);
            break;
        }
        case CallId::AttachShader: glsl->AttachShader(a.object(0), a.object(1)); break;
        case CallId::LinkProgram: glsl->LinkProgram(a.object(0)); break;
        case CallId::UseProgram: glsl->UseProgram(a.object(0)); break;
        case CallId::DeleteShader: glsl->DeleteShader(a.object(0)); break;
        case CallId::DeleteProgram: glsl->DeleteProgram(a.object(0)); break;
        // call-order probes
        case CallId::NewList: gl.NewList(a.u(0), a.e(1)); break;
        case CallId::EndList: gl.EndList(); break;
        case CallId::CallList: gl.CallList(a.u(0)); break;
        case CallId::PushAttrib: gl.PushAttrib(static_cast<GLbitfield>(a.i(0))); break;
        case CallId::PopAttrib: gl.PopAttrib(); break;
        // Lines and points (issue 17)
        case CallId::LineWidth: gl.LineWidth(a.f(0)); break;
        case CallId::PointSize: gl.PointSize(a.f(0)); break;
        case CallId::LineStipple: gl.LineStipple(a.n(0), static_cast<GLushort>(a.u(1))); break;
        // Issue 17: user clip planes.
        case CallId::ClipPlane: gl.ClipPlane(a.e(0), a.dv(1)); break;
        // Issue 17: scissor.
        case CallId::Scissor: gl.Scissor(a.n(0), a.n(1), a.n(2), a.n(3)); break;
        // Issue 17: raster position and bitmaps. glBitmap's rows are passed padded with zeros to what GL reads at
        // the stream's GL_UNPACK_ALIGNMENT, so a short array reads zeros, not past it.
        case CallId::RasterPos4f: gl.RasterPos4f(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::PixelStorei:
            if (a.e(0) == GL_UNPACK_ALIGNMENT && (a.n(1) == 1 || a.n(1) == 2 || a.n(1) == 4 || a.n(1) == 8))
                unpack_alignment = a.n(1);
            unpack.set(a.e(0), a.n(1));
            gl.PixelStorei(a.e(0), a.n(1));
            break;
        case CallId::Bitmap: {
            const auto& v = std::get<std::vector<std::int64_t>>(call.args[6]);
            std::vector<GLubyte> bits(std::max(v.size(), bitmap_bytes(a.n(0), a.n(1), unpack_alignment)));
            for (std::size_t k = 0; k < v.size(); ++k) bits[k] = static_cast<GLubyte>(v[k]);
            gl.Bitmap(a.n(0), a.n(1), a.f(2), a.f(3), a.f(4), a.f(5), bits.data());
            break;
        }
        // Issue 17: fog.
        case CallId::Fogf: gl.Fogf(a.e(0), a.f(1)); break;
        case CallId::Fogfv: gl.Fogfv(a.e(0), a.fv(1)); break;
        case CallId::Fogi: gl.Fogi(a.e(0), a.n(1)); break;
        // Issue 17: alpha test and polygon stipple.
        case CallId::AlphaFunc: gl.AlphaFunc(a.e(0), a.f(1)); break;
        case CallId::PolygonStipple: gl.PolygonStipple(a.bv(0)); break;
        // Issue 17: polygon mode and offset.
        case CallId::PolygonMode: gl.PolygonMode(a.e(0), a.e(1)); break;
        case CallId::PolygonOffset: gl.PolygonOffset(a.f(0), a.f(1)); break;
        // Issue 17: blending.
        case CallId::BlendFunc: gl.BlendFunc(a.e(0), a.e(1)); break;
        case CallId::BlendFuncSeparate: gl.BlendFuncSeparate(a.e(0), a.e(1), a.e(2), a.e(3)); break;
        case CallId::BlendEquationSeparate: gl.BlendEquationSeparate(a.e(0), a.e(1)); break;
        case CallId::BlendColor: gl.BlendColor(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::DepthMask: gl.DepthMask(static_cast<GLboolean>(a.n(0))); break;
        // Issue 19: texturing.
        case CallId::TexImage2D: {
            const Texels texels(call.args[8], a.n(3), a.n(4), a.e(7), unpack);
            gl.TexImage2D(a.e(0), a.n(1), a.n(2), a.n(3), a.n(4), a.n(5), a.e(6), a.e(7), texels.pointer);
            break;
        }
        case CallId::TexSubImage2D: {
            const Texels texels(call.args[8], a.n(4), a.n(5), a.e(7), unpack);
            gl.TexSubImage2D(a.e(0), a.n(1), a.n(2), a.n(3), a.n(4), a.n(5), a.e(6), a.e(7), texels.pointer);
            break;
        }
        case CallId::TexParameteri: gl.TexParameteri(a.e(0), a.e(1), a.n(2)); break;
        case CallId::TexParameterf: gl.TexParameterf(a.e(0), a.e(1), a.f(2)); break;
        case CallId::TexParameterfv: gl.TexParameterfv(a.e(0), a.e(1), a.fv(2)); break;
        case CallId::TexEnvi: gl.TexEnvi(a.e(0), a.e(1), a.n(2)); break;
        case CallId::TexEnvf: gl.TexEnvf(a.e(0), a.e(1), a.f(2)); break;
        case CallId::TexEnvfv: gl.TexEnvfv(a.e(0), a.e(1), a.fv(2)); break;
        case CallId::TexGeni: gl.TexGeni(a.e(0), a.e(1), a.n(2)); break;
        case CallId::TexGenfv: gl.TexGenfv(a.e(0), a.e(1), a.fv(2)); break;
        case CallId::TexCoord2f: gl.TexCoord2f(a.f(0), a.f(1)); break;
        case CallId::TexCoord4f: gl.TexCoord4f(a.f(0), a.f(1), a.f(2), a.f(3)); break;
        case CallId::GenTextures: {
            // Fresh names from this GL, each taking the place of the name the stream recorded at its position.
            const auto& recorded = std::get<std::vector<std::int64_t>>(call.args[1]);
            const GLsizei n = a.n(0);
            std::vector<GLuint> names(static_cast<std::size_t>(std::clamp<GLsizei>(n, 1, GLsizei(kMaxTextureNames))));
            gl.GenTextures(n > GLsizei(kMaxTextureNames) ? GLsizei(kMaxTextureNames) : n, names.data());
            for (std::size_t k = 0; n > 0 && k < names.size(); ++k) {
                if (k < recorded.size()) textures[recorded[k]] = names[k];
                keep(names[k]);
            }
            break;
        }
        case CallId::BindTexture: {
            const GLuint name = texture(a.i(1));
            if (!textures.count(a.i(1))) keep(name); // bound as written: GL made it, the caller may delete it
            gl.BindTexture(a.e(0), name);
            break;
        }
        case CallId::DeleteTextures: {
            const auto& recorded = std::get<std::vector<std::int64_t>>(call.args[1]);
            const GLsizei n = a.n(0);
            std::vector<GLuint> names(std::max<std::size_t>(recorded.size(), 1));
            for (std::size_t k = 0; k < recorded.size(); ++k) names[k] = texture(recorded[k]);
            gl.DeleteTextures(n > 0 ? std::min<GLsizei>(n, GLsizei(recorded.size())) : n, names.data());
            break;
        }
        case CallId::Count: break;
        }
        if (call.id == CallId::Begin) inside_begin = true;
        if (call.id == CallId::End) inside_begin = false;
        if (options.errors_after_each_call) result.errors.push_back(inside_begin ? kErrorNotChecked : gl.GetError());
    }
    result.inside_begin = inside_begin;
    return result;
}

} // namespace ffc::calls
