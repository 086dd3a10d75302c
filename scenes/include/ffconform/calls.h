// The call stream (docs/calls.md): one frame of GL calls as JSON lines, the one call-stream format of the
// project. `export --format calls` writes it, `export --format c` is generated from it, the worker executes it
// (evaluate/worker.h), and later tracing and process protocols reuse it.
//
//   {"format":"ffconform-calls","version":1,"width":64,"height":64,"context":{...},"case":...}
//   {"call":"glEnable","args":["GL_LIGHT0"]}
//   {"call":"glCreateShader","args":["GL_VERTEX_SHADER"],"ret":1}
//   {"end":"frame"}
//
// Here: the stream as data, its text (writer and parser), a recording GlTable, and an executor that issues a
// stream on any GlTable.
#pragma once

#include "ffconform/error.h"
#include "ffconform/gl_table.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace ffc::calls {

inline constexpr const char* kFormatName = "ffconform-calls";
inline constexpr int kFormatVersion = 1;

// The GL 2.0 entry points a stream may hold beyond GlTable (the reference's phong programs), in the order of
// kGlslTableNames. Absent entries are null: a stream that calls one cannot be executed there.
struct GlslTable {
    GLuint (*CreateShader)(GLenum type) = nullptr;
    void (*ShaderSource)(GLuint shader, GLsizei count, const char* const* strings, const GLint* lengths) = nullptr;
    void (*CompileShader)(GLuint shader) = nullptr;
    GLuint (*CreateProgram)() = nullptr;
    void (*AttachShader)(GLuint program, GLuint shader) = nullptr;
    void (*LinkProgram)(GLuint program) = nullptr;
    void (*UseProgram)(GLuint program) = nullptr;
    void (*DeleteShader)(GLuint shader) = nullptr;
    void (*DeleteProgram)(GLuint program) = nullptr;
    // Queries: never in a stream (docs/calls.md, "Queries"); the recorder answers them, the executor does not
    // need them.
    void (*GetShaderiv)(GLuint shader, GLenum pname, GLint* params) = nullptr;
    void (*GetShaderInfoLog)(GLuint shader, GLsizei size, GLsizei* length, char* log) = nullptr;
    void (*GetProgramiv)(GLuint program, GLenum pname, GLint* params) = nullptr;
    void (*GetProgramInfoLog)(GLuint program, GLsizei size, GLsizei* length, char* log) = nullptr;
};
inline constexpr const char* kGlslTableNames[] = {
    "glCreateShader", "glShaderSource", "glCompileShader",  "glCreateProgram",  "glAttachShader",
    "glLinkProgram",  "glUseProgram",   "glDeleteShader",   "glDeleteProgram",  "glGetShaderiv",
    "glGetShaderInfoLog", "glGetProgramiv", "glGetProgramInfoLog",
};
inline constexpr int kGlslTableSize = sizeof(kGlslTableNames) / sizeof(kGlslTableNames[0]);
static_assert(sizeof(GlslTable) == kGlslTableSize * sizeof(void*), "kGlslTableNames must list every GlslTable entry");
inline void** glsl_table_slots(GlslTable& table) { return reinterpret_cast<void**>(&table); }

// Every call a version-1 stream may hold.
enum class CallId : std::uint8_t {
    Enable, Disable, ShadeModel, FrontFace, CullFace, DepthFunc, Viewport, ClearColor, ClearDepth, ClearStencil,
    Clear, StencilFunc, StencilOp, MatrixMode, LoadIdentity, LoadMatrixf, MultMatrixf, PushMatrix, PopMatrix,
    Translatef, Rotatef, Scalef, Frustum, Ortho, Lightf, Lightfv, LightModelf, LightModelfv, LightModeli, Materialf,
    Materialfv, ColorMaterial, Begin, End, Color4f, Normal3f, Vertex3f, Vertex4f, Finish,
    CreateShader, ShaderSource, CompileShader, CreateProgram, AttachShader, LinkProgram, UseProgram, DeleteShader,
    DeleteProgram,
    // call-order probes (scene key "calls")
    NewList, EndList, CallList, PushAttrib, PopAttrib,
    // evaluators (GL 1.0; objects of type bezier_patch)
    Map2f, MapGrid2f, EvalMesh2,
    // Lines and points (issue 17)
    LineWidth, PointSize, LineStipple,
    // Issue 17: user clip planes.
    ClipPlane,
    // Issue 17: scissor.
    Scissor,
    // Issue 17: raster position and bitmaps.
    RasterPos4f, Bitmap, PixelStorei,
    // Issue 17: fog.
    Fogf, Fogfv, Fogi,
    // Issue 17: alpha test and polygon stipple.
    AlphaFunc, PolygonStipple,
    // Issue 17: polygon mode and offset.
    PolygonMode, PolygonOffset,
    // Issue 17: blending.
    BlendFunc, BlendFuncSeparate, BlendEquationSeparate, BlendColor, DepthMask,
    // Issue 19: texturing (unit 0).
    TexImage2D, TexParameteri, TexParameterf, TexParameterfv, TexEnvi, TexEnvf, TexEnvfv, TexGeni, TexGenfv, TexCoord2f,
    GenTextures, BindTexture, DeleteTextures, TexSubImage2D, TexCoord4f,
    Count
};

// The GL 2.0 calls (glCreateShader .. glDeleteProgram): the stream needs a GL 2.0 context and the C program
// takes them through OSMesaGetProcAddress.
constexpr bool is_glsl_call(CallId id) { return id >= CallId::CreateShader && id <= CallId::DeleteProgram; }

// How an argument is written and what it is in C.
enum class Param : std::uint8_t {
    Enum,      // GLenum: a name ("GL_LIGHT0"), or an integer where the value has no name
    Bitfield,  // GLbitfield: names joined by '|' ("GL_COLOR_BUFFER_BIT|GL_DEPTH_BUFFER_BIT"), or an integer
    Int,       // GLint / GLsizei: an integer (a GL enum's name is read as its value)
    UInt,      // GLuint: an integer
    Float,     // GLfloat: the shortest text that reads back as the same float; "inf", "-inf", "nan"
    Double,    // GLdouble: the shortest text that reads back as the same double; "inf", "-inf", "nan"
    Floats,    // const GLfloat*: an array of floats
    Object,    // a shader or program name: the value the stream's own glCreate* returned ("ret")
    Strings,   // const char* const*: an array of strings
    IntsOrNull, // const GLint*: an array of integers, or null
    // Issue 17.
    Doubles,   // const GLdouble*: an array of doubles (glClipPlane's 4)
    // Issue 17: raster position and bitmaps; alpha test and polygon stipple.
    Bytes,     // const GLubyte*: an array of integers 0..255 (glBitmap's rows, glPolygonStipple's 128)
    // Issue 19: texturing.
    Texture,   // a texture name (GLuint): mapped, where the stream's own glGenTextures returned it, to this GL's
    Textures,  // GLuint*: an array of texture names (glGenTextures' answer, glDeleteTextures' names)
    Pixels     // const GLvoid*: texels as an array of integers 0..255, or null (glTexImage2D, glTexSubImage2D)
};

struct CallInfo {
    CallId id;
    const char* name;            // "glLightfv"
    std::vector<Param> params;
    bool returns_object = false; // glCreateShader, glCreateProgram: the line has "ret"
};
const CallInfo& call_info(CallId id);
// A GL 2.0 call (the GLSL ones: a stream that holds one needs "gl":"2.0"; C reaches it through OSMesaGetProcAddress).
inline bool is_gl20_call(CallId id) { return id >= CallId::CreateShader && id <= CallId::DeleteProgram; }
// glMap2f's points: the floats its strides and orders reach, or 0 where they are not a legal map.
std::size_t map2_point_floats(std::int64_t target, std::int64_t ustride, std::int64_t uorder, std::int64_t vstride,
                              std::int64_t vorder);
// Issue 17: the bytes glBitmap reads for a width x height bitmap at an unpack alignment (rows of ceil(width / 8)
// bytes, padded to the alignment); 0 for a negative size.
inline std::size_t bitmap_bytes(std::int64_t width, std::int64_t height, std::int64_t alignment) {
    if (width <= 0 || height <= 0 || alignment <= 0) return 0;
    const std::int64_t row = (width + 7) / 8, a = alignment;
    return static_cast<std::size_t>((row + a - 1) / a * a * height);
}
// Issue 19: the bytes glTexImage2D and glTexSubImage2D read for a width x height image of `format` with type
// GL_UNSIGNED_BYTE at an unpack alignment (rows of width x components bytes, each but the last padded to the
// alignment: GL reads no further than the last row's texels); 0 for a
// size below 1 or a format GL does not take for texels.
std::size_t texel_bytes(std::int64_t width, std::int64_t height, std::int64_t format, std::int64_t alignment);
// The most texel bytes a stream's call may hold: a 4096 x 4096 RGBA image.
inline constexpr std::size_t kMaxTexelBytes = std::size_t{4096} * 4096 * 4;
// The most texture names one glGenTextures or glDeleteTextures of a stream may hold.
inline constexpr std::int64_t kMaxTextureNames = 4096;

// nullptr when the stream format has no call of that name.
const CallInfo* find_call(std::string_view name);

// One argument's value. Enum, Bitfield, Int, UInt and Object are integers (an illegal value is kept as written).
// Textures are integers too (std::vector<std::int64_t>); Pixels are bytes (std::vector<std::uint8_t>) or null.
using Arg = std::variant<std::int64_t, float, double, std::vector<float>, std::vector<std::string>,
                         std::vector<std::int64_t>, std::monostate /* null */, std::vector<double> /* Doubles */,
                         std::vector<std::uint8_t> /* Pixels */>;

struct Call {
    CallId id = CallId::Finish;
    std::vector<Arg> args;
    std::optional<std::uint32_t> ret; // the object name the call returned when recorded
    int line = 0;                     // 1-based line in the text it was parsed from; 0 when recorded
};

// Issue 19: a GLint argument that carries a GL enum and is written by its name where the value has one (beyond 1)
// (docs/calls.md, "Arguments"): the texture calls' enum-valued parameters (glTexParameteri's filters and wrap modes,
// glTexEnvi's GL_TEXTURE_ENV_MODE, glTexGeni's GL_TEXTURE_GEN_MODE) and glTexImage2D's internal format past 4 (1 to
// 4 are component counts). `args`: the call's arguments (the pname decides).
bool int_is_enum(CallId call, std::size_t index, const std::vector<Arg>& args);

// The first line: what the frame needs.
struct Header {
    int width = 0, height = 0;  // the framebuffer, and glReadPixels' rectangle at the end of the frame
    int depth_bits = 24, stencil_bits = 8; // OSMesaCreateContextExt(OSMESA_RGBA, depth, stencil, 0, NULL)
    std::string gl_version = "1.2";  // the GL version the calls need: "1.2", or "2.0" with GLSL calls
    // Where the frame came from, for people; may be empty.
    std::string case_id, scene, tool_version;
};

struct Stream {
    Header header;
    std::vector<Call> calls; // in order; the frame ends after the last (docs/calls.md, "End of frame")
};

// The stream as text: the header line, one line per call, {"end":"frame"}, each ending in '\n'. Compact,
// keys in the documented order; parse_stream(write_stream(s)) == s, and write_stream(parse_stream(t)) == t
// for every t that write_stream wrote.
std::string write_stream(const Stream& stream);
// One call's line, without the '\n'.
std::string write_call(const Call& call);

// Parses a stream. Errors are one line: "ORIGIN:LINE:COL: error: what was wrong, the bad value quoted, and what
// would be right" (an unknown call, a bad argument, a missing header or end of frame, a newer version).
Result<Stream> parse_stream(std::string_view text, const std::string& origin);

// GL enum names as the stream writes them: "GL_LIGHT0", or "" for a value without a name here.
std::string enum_name(std::int64_t value);
// Shortest round-trip texts ("0.5", "1e-30", "inf", "nan"), as the stream writes floats and doubles.
std::string float_text(float v);
std::string double_text(double v);

// The stream as a standalone C program (OSMesa and GL only): it issues exactly the stream's calls on an OSMesa
// context of the header's size and writes the frame as a binary PPM (P6, rows top-down) to argv[1], by default
// `default_ppm` ("" gives "frame.ppm"). GL 2.0 calls go through OSMesaGetProcAddress. `cc -o case case.c
// -lOSMesa` builds it, warnings-clean with -std=c99 -pedantic -Wall -Wextra; docs/calls.md, "As a C program".
std::string write_c_program(const Stream& stream, const std::string& default_ppm);

// ---- recording -------------------------------------------------------------------------------------------

// A GlTable (and GlslTable) whose entries append the calls made through them to a Stream, in order, and draw
// nothing. Queries are answered, not recorded: glGetError gives GL_NO_ERROR, glGetString a fixed text, glGet*iv
// GL_TRUE (a shader compiles, a program links), glReadPixels zeros; glCreate* give 1, 2, 3, ..., and so does
// glGenTextures, from the same count (issue 19; it records the names it gave). Recording is
// per thread: the tables' functions append to the recorder current on the calling thread (one at a time,
// the way a GL context is current), so a Recorder must be current while its tables are called.
class Recorder {
  public:
    explicit Recorder(Header header);
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    const GlTable& gl() const;
    const GlslTable& glsl() const;
    // Where GlslTable's functions are, by name (for code that resolves its own entry points, as GlslLighting
    // does); nullptr for a name the recorder does not have.
    static void* lookup(const char* name);

    // Makes this recorder the current one on this thread until the returned guard goes.
    class Current {
      public:
        explicit Current(Recorder& recorder);
        ~Current();
        Current(const Current&) = delete;
        Current& operator=(const Current&) = delete;

      private:
        Recorder* previous_;
    };

    // The calls recorded so far.
    const Stream& stream() const { return stream_; }
    // Issue 19: appends a call as the tables do, for a caller that issued it on a GL of its own and records what
    // that GL answered (the capture layer's glGenTextures records the names the program got).
    void append(Call call);
    Stream take() { return std::move(stream_); }

  private:
    friend struct RecorderAccess;
    Stream stream_;
    std::uint32_t next_object_ = 1;
    int unpack_alignment_ = 4; // GL_UNPACK_ALIGNMENT as its glPixelStorei set it (glBitmap's rows, texels)
};

// ---- executing -------------------------------------------------------------------------------------------

struct ExecuteOptions {
    bool errors_after_each_call = false; // glGetError after every call, into ExecuteResult::errors
};
// glGetError is itself illegal between glBegin and glEnd (it would raise GL_INVALID_OPERATION), so it is not
// called after glBegin or the calls up to glEnd: their entries read kErrorNotChecked, and the error after
// glEnd covers them.
inline constexpr GLenum kErrorNotChecked = 0xFFFFFFFFu;
// A glGetError value as its name ("GL_INVALID_ENUM", "GL_NO_ERROR"), kErrorNotChecked as "not checked", any other
// value as "GL error 0x0123": the one wording of GL errors in fuzz findings and replay's errors.
std::string gl_error_name(GLenum error);
struct ExecuteResult {
    std::vector<GLenum> errors; // with errors_after_each_call: one per call, in order
    // The objects the stream's glCreateShader / glCreateProgram made, as this GL named them (the caller may
    // delete them: a stream need not).
    std::vector<GLuint> shaders, programs;
    // Issue 19: the texture names this GL's glGenTextures gave the stream, and the other names it bound (as written),
    // in order without repeats: the caller may delete them so that the next stream finds none of them.
    std::vector<GLuint> textures;
    bool inside_begin = false; // the stream ended between glBegin and glEnd (an illegal stream may)
};

// Issues the stream's calls on `gl` (and `glsl` for GL 2.0 calls; may be null when none is needed), in order,
// mapping the object names the stream recorded ("ret") to the ones this GL returns. The caller owns the
// context, made current on a framebuffer of the header's size, and reads the frame back afterwards.
// Errors (nothing issued): a call whose entry point the tables lack. With errors_after_each_call, glGetError is
// called once before the first call, so an earlier error is not blamed on the stream.
Result<ExecuteResult> execute_stream(const Stream& stream, const GlTable& gl, const GlslTable* glsl,
                                     const ExecuteOptions& options = {});

} // namespace ffc::calls

// ---- a scene's stated calls (scene key "calls"; call-order probes) -----------------------------------------

namespace ffc::scene {
struct Scene;
}

namespace ffc::calls {

// One stated call as replay issues it, with its place (scene::StateCall's).
struct PlacedCall {
    Call call;
    int before_object = 0; // vertex < 0: before this object (objects.size(): after the last)
    int object = -1;       // vertex >= 0: inside this object's glBegin/glEnd, before this vertex
    int vertex = -1;
};

// The scene's "calls" in the order replay issues them: by place (before object 0, inside object 0 by vertex,
// before object 1, ...), in the order written within a place. Checked as the call stream checks a call (the name,
// the count and types of the arguments), and for what a case needs to render the same on every backend and in any
// order of cases: only the state calls the format lists (scenes/README.md, "Calls"); inside glBegin/glEnd only
// glMaterialf/fv, glColor4f, glNormal3f and glCallList; glNewList/glEndList in pairs, not nested, not inside
// glBegin/glEnd; glCallList of a list this case made before; glPushAttrib/glPopAttrib balanced; a vertex index
// within the object (`vertex_counts`: each object's vertex count, or empty to skip that check). Errors are one line,
// "ORIGIN:LINE:COL: error: calls[i]: what was wrong".
Result<std::vector<PlacedCall>> scene_calls(const scene::Scene& scene, const std::string& origin,
                                            const std::vector<std::size_t>& vertex_counts);

} // namespace ffc::calls
