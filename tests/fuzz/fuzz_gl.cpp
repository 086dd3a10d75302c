// libFuzzer target: GL 1.x call sequences on the shim's API. The bytes decode into a context (buffer type
// and size, depth and stencil bits, profile) and a sequence of calls with arguments, illegal ones included:
// Begin/End misuse, bad enums, NaN, Inf and huge values, matrix and attribute stack over- and underflow,
// every light and one past them, every shade model, display lists, client arrays, the shim's extensions,
// a second context and calls with none current. Each call goes to the shim through ffshim::lookup, as
// OSMesaGetProcAddress gives it, rendering into a buffer of at most 32x32 pixels.
//
// Promises checked, besides no sanitizer finding and no hang: glGetError returns only GL's error codes and
// one error at a time (Mesa keeps a single error flag, and so does the shim); glIsEnabled answers
// GL_TRUE or GL_FALSE; the matrix and attribute stack depths stay within [1, max] ([0, max] for attributes);
// glGetString answers a string for its four names.
//
// What is kept legal on the caller's side, since GL cannot check it: every pointer the calls pass points to
// memory of the size the call reads or writes (exact-size heap blocks, so ASan sees a read past them);
// array draws stay inside the client arrays; glGenLists asks for at most 1024 names (Mesa, too, makes a list
// per name); at most 8 list calls per input, and at most one of them compiled into a list, so nested lists
// cannot multiply the work without bound (see may_call_lists).
#include "fuzz_check.h"

#include "ffshim/api.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

namespace {

// The shim's entry points, by name as OSMesaGetProcAddress resolves them; decltype of GL's own prototypes
// gives their types (nothing links libGL).
#define FUZZ_GL_FUNCTIONS(X)                                                                                    \
    X(Enable) X(Disable) X(IsEnabled) X(ShadeModel) X(FrontFace) X(CullFace) X(DepthFunc) X(DepthMask)         \
    X(DepthRange) X(ColorMask) X(Viewport) X(ClearColor) X(ClearDepth) X(ClearStencil) X(Clear)               \
    X(StencilFunc) X(StencilOp) X(StencilMask) X(Hint) X(MatrixMode) X(LoadIdentity) X(LoadMatrixf)           \
    X(LoadMatrixd) X(MultMatrixf) X(MultMatrixd) X(PushMatrix) X(PopMatrix) X(Translatef) X(Translated)       \
    X(Rotatef) X(Rotated) X(Scalef) X(Scaled) X(Frustum) X(Ortho) X(Lightf) X(Lightfv) X(Lighti) X(Lightiv)  \
    X(GetLightfv) X(LightModelf) X(LightModelfv) X(LightModeli) X(LightModeliv) X(Materialf) X(Materialfv)    \
    X(Materiali) X(Materialiv) X(GetMaterialfv) X(ColorMaterial) X(Begin) X(End) X(Color3f) X(Color4f)        \
    X(Color4fv) X(Color3ub) X(Color4ub) X(Color4d) X(Normal3f) X(Normal3fv) X(Normal3d) X(Vertex2f)           \
    X(Vertex2i) X(Vertex3f) X(Vertex3d) X(Vertex4f) X(Vertex4fv) X(TexCoord2f) X(EnableClientState)          \
    X(DisableClientState) X(VertexPointer) X(NormalPointer) X(ColorPointer) X(TexCoordPointer)                \
    X(ArrayElement) X(DrawArrays) X(DrawElements) X(GenLists) X(NewList) X(EndList) X(CallList) X(CallLists)  \
    X(ListBase) X(DeleteLists) X(IsList) X(PushAttrib) X(PopAttrib) X(Flush) X(Finish) X(PixelStorei)         \
    X(ReadPixels) X(GetError) X(GetString) X(GetIntegerv) X(GetFloatv) X(GetDoublev) X(GetBooleanv)

struct Api {
#define FUZZ_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
    FUZZ_GL_FUNCTIONS(FUZZ_GL_MEMBER)
#undef FUZZ_GL_MEMBER
    decltype(&::OSMesaCreateContextExt) CreateContextExt = nullptr;
    decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;
    decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
    decltype(&::OSMesaPixelStore) PixelStore = nullptr;
    decltype(&::ffshim_select_profile) select_profile = nullptr;
    decltype(&::ffshim_set_per_pixel_lighting) per_pixel_lighting = nullptr;
    decltype(&::ffshim_set_specular_model) specular_model = nullptr;

    Api() {
        auto get = [](auto& slot, const char* name) {
            slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(ffshim::lookup(name));
            FUZZ_CHECK(slot != nullptr, "the shim has no %s", name);
        };
#define FUZZ_GL_LOOKUP(name) get(name, "gl" #name);
        FUZZ_GL_FUNCTIONS(FUZZ_GL_LOOKUP)
#undef FUZZ_GL_LOOKUP
        get(CreateContextExt, "OSMesaCreateContextExt");
        get(DestroyContext, "OSMesaDestroyContext");
        get(MakeCurrent, "OSMesaMakeCurrent");
        get(PixelStore, "OSMesaPixelStore");
        get(select_profile, "ffshim_select_profile");
        get(per_pixel_lighting, "ffshim_set_per_pixel_lighting");
        get(specular_model, "ffshim_set_specular_model");
    }
};

const Api& api() {
    static const Api a;
    return a;
}

// Arguments worth trying, picked by one byte; a byte past a table's end takes raw bits from the input.
const GLenum kEnums[] = {
    GL_LIGHTING, GL_LIGHT0, GL_LIGHT1, GL_LIGHT2, GL_LIGHT3, GL_LIGHT4, GL_LIGHT5, GL_LIGHT6, GL_LIGHT7,
    GL_LIGHT0 + 8, GL_NORMALIZE, GL_RESCALE_NORMAL, GL_COLOR_MATERIAL, GL_DEPTH_TEST, GL_CULL_FACE,
    GL_STENCIL_TEST, GL_SMOOTH, GL_FLAT, GL_CW, GL_CCW, GL_FRONT, GL_BACK, GL_FRONT_AND_BACK, GL_NEVER, GL_LESS,
    GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS, GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE,
    GL_COLOR, GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_POSITION, GL_SPOT_DIRECTION, GL_SPOT_EXPONENT,
    GL_SPOT_CUTOFF, GL_CONSTANT_ATTENUATION, GL_LINEAR_ATTENUATION, GL_QUADRATIC_ATTENUATION, GL_EMISSION,
    GL_SHININESS, GL_AMBIENT_AND_DIFFUSE, GL_COLOR_INDEXES, GL_LIGHT_MODEL_AMBIENT, GL_LIGHT_MODEL_LOCAL_VIEWER,
    GL_LIGHT_MODEL_TWO_SIDE, GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR, GL_SINGLE_COLOR,
    GL_POINTS, GL_LINES, GL_LINE_LOOP, GL_LINE_STRIP, GL_TRIANGLES, GL_TRIANGLE_STRIP, GL_TRIANGLE_FAN,
    GL_QUADS, GL_QUAD_STRIP, GL_POLYGON, GL_POLYGON + 1, GL_FLOAT, GL_DOUBLE, GL_INT, GL_SHORT,
    GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, GL_UNSIGNED_INT, GL_BYTE, GL_VERTEX_ARRAY, GL_NORMAL_ARRAY,
    GL_COLOR_ARRAY, GL_TEXTURE_COORD_ARRAY, GL_COMPILE, GL_COMPILE_AND_EXECUTE, GL_RGBA, GL_RGB,
    GL_DEPTH_COMPONENT, GL_STENCIL_INDEX, GL_ALPHA, GL_PACK_ALIGNMENT, GL_UNPACK_ALIGNMENT, GL_PACK_ROW_LENGTH,
    GL_PACK_SKIP_ROWS, GL_KEEP, GL_REPLACE, GL_INCR, GL_DECR, GL_INVERT, GL_ZERO, GL_VENDOR, GL_RENDERER,
    GL_VERSION, GL_EXTENSIONS, GL_MODELVIEW_MATRIX, GL_PROJECTION_MATRIX, GL_MODELVIEW_STACK_DEPTH,
    GL_PROJECTION_STACK_DEPTH, GL_MAX_LIGHTS, GL_VIEWPORT, GL_CURRENT_COLOR, GL_CURRENT_NORMAL, GL_MATRIX_MODE,
    GL_SHADE_MODEL, GL_MAX_MODELVIEW_STACK_DEPTH, GL_LIST_INDEX, GL_LIST_MODE, GL_MAX_LIST_NESTING,
    GL_ATTRIB_STACK_DEPTH, GL_DEPTH_RANGE, GL_COLOR_CLEAR_VALUE, GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST,
    GL_FASTEST, GL_DONT_CARE, GL_FRONT_FACE, GL_CULL_FACE_MODE, GL_DEPTH_FUNC, GL_COLOR_MATERIAL_FACE,
    GL_COLOR_MATERIAL_PARAMETER, GL_MAX_VIEWPORT_DIMS, GL_DEPTH_WRITEMASK, GL_COLOR_WRITEMASK,
    GL_STENCIL_FUNC, GL_2_BYTES, GL_3_BYTES, GL_4_BYTES, GL_COLOR_BUFFER_BIT, GL_DEPTH_BUFFER_BIT,
    GL_STENCIL_BUFFER_BIT, GL_DITHER, GL_BLEND, GL_TEXTURE_2D, GL_FOG, 0, 0xffffffffu,
};
const GLbitfield kMasks[] = {
    GL_COLOR_BUFFER_BIT, GL_DEPTH_BUFFER_BIT, GL_STENCIL_BUFFER_BIT,
    GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT, GL_LIGHTING_BIT, GL_ENABLE_BIT,
    GL_TRANSFORM_BIT, GL_CURRENT_BIT, GL_POLYGON_BIT, GL_VIEWPORT_BIT, GL_ALL_ATTRIB_BITS, 0, 0x80000000u,
};
const float kFloats[] = {
    0.0f, 1.0f, -1.0f, 0.5f, -0.5f, 2.0f, 0.25f, 0.1f, 3.0f, 8.0f, 45.0f, 90.0f, 90.0001f, 89.9999f, 180.0f,
    181.0f, -0.0001f, 128.0f, 128.0001f, 255.0f, 1e-7f, 1e-20f, 1e-38f, 1e-45f, 1e10f, 1e30f, -1e30f,
    std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(),
    -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), -0.0f, 1.0f + 1e-7f,
};
const GLint kInts[] = {
    0, 1, -1, 2, 3, 4, 5, 7, 8, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 255, 256, 1023, 1024,
    16384, 16385, -2, -64, 0x7fffffff, std::numeric_limits<GLint>::min(), 0x10000,
};
const char* const kProfiles[] = {"llvmpipe", "softpipe", "spec", "fast", "nonsense", nullptr};

// The caller-side limits (see the header comment).
constexpr int kMaxSide = 32;          // largest buffer side
constexpr int kMaxRowLength = 64;     // largest OSMESA_ROW_LENGTH; the buffer is this wide
constexpr int kArrayVertices = 64;    // vertices each client array holds
constexpr int kArrayStride = 64;      // largest stride in bytes (the elements are at most 4 doubles: 32 bytes)
constexpr int kReadSide = 40;         // largest glReadPixels side: reaches past a 32x32 buffer
constexpr int kMaxCalls = 4096;       // calls decoded from one input
constexpr int kListCallBudget = 8;    // glCallList / glCallLists elements per input
constexpr GLsizei kMaxGenLists = 1024;

class Reader {
  public:
    Reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
    bool done() const { return p_ >= end_; }
    std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
    std::uint32_t u32() {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v = v << 8 | byte();
        return v;
    }
    GLenum enumeration() {
        const std::uint8_t b = byte();
        return b < std::size(kEnums) ? kEnums[b] : b < 250 ? GL_LIGHT0 + (b - std::size(kEnums)) % 16 : u32();
    }
    GLbitfield mask() {
        const std::uint8_t b = byte();
        return b < std::size(kMasks) ? kMasks[b] : u32();
    }
    float real() {
        const std::uint8_t b = byte();
        if (b < std::size(kFloats)) return kFloats[b];
        if (b < 200) return float(int(b) - 117) / 8.0f; // small values: where geometry lands on a 32x32 buffer
        float f;
        const std::uint32_t bits = u32();
        std::memcpy(&f, &bits, sizeof f);
        return f;
    }
    double real_d() {
        if (byte() < 240) return double(real());
        std::uint64_t bits = std::uint64_t(u32()) << 32 | u32();
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
    }
    GLint integer() {
        const std::uint8_t b = byte();
        if (b < std::size(kInts)) return kInts[b];
        if (b < 224) return GLint(b) - 128;
        return GLint(u32());
    }
    // A count or coordinate kept inside [-2, limit] (negative ones test GL's own checks).
    GLint bounded(GLint limit) {
        const GLint v = integer();
        return v < -2 ? -1 : v > limit ? v % (limit + 1) : v;
    }
    GLboolean boolean() { return byte() & 1; }

  private:
    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

// An exact-size heap block: a read or write past `n` elements is an ASan finding.
template <class T> std::unique_ptr<T[]> block(std::size_t n, Reader* in = nullptr, T (Reader::*fill)() = nullptr) {
    std::unique_ptr<T[]> b(new T[n]);
    for (std::size_t i = 0; i < n; ++i) b[i] = in && fill ? (in->*fill)() : T{};
    return b;
}

bool is_error_code(GLenum e) {
    switch (e) {
    case GL_NO_ERROR: case GL_INVALID_ENUM: case GL_INVALID_VALUE: case GL_INVALID_OPERATION:
    case GL_STACK_OVERFLOW: case GL_STACK_UNDERFLOW: case GL_OUT_OF_MEMORY: return true;
    default: return false;
    }
}

void check_error(const Api& gl) {
    const GLenum e = gl.GetError();
    FUZZ_CHECK(is_error_code(e), "glGetError returned 0x%x", e);
}

struct Session {
    const Api& gl;
    Reader in;
    GLenum buffer_type = GL_UNSIGNED_BYTE;
    std::vector<std::uint8_t> buffer; // kMaxRowLength x kMaxSide pixels of 4 floats: any type, any size fits
    OSMesaContext ctx[2] = {nullptr, nullptr};
    int depth_bits[2] = {0, 0};
    int current = -1;
    // Client arrays: vertices, normals, colours, texture coordinates, each from its own block.
    std::vector<std::unique_ptr<std::uint8_t[]>> arrays;
    std::size_t array_bytes = std::size_t(kArrayVertices) * kArrayStride + 32;
    int list_calls = 0;          // list calls issued (kListCallBudget)
    int compiled_list_calls = 0; // ... of them into a list being compiled (may_call_lists)

    Session(const Api& api, const std::uint8_t* data, std::size_t size) : gl(api), in(data, size) {
        buffer.resize(std::size_t(kMaxRowLength) * kMaxSide * 16);
        // Floats in [-1, 1] wherever an array is read as floats at a stride of 4 bytes; other types and
        // strides read the same bytes otherwise. The input changes them with the "poke" call (93).
        for (int i = 0; i < 4; ++i) {
            arrays.push_back(block<std::uint8_t>(array_bytes));
            for (std::size_t k = 0; k + 4 <= array_bytes; k += 4) {
                const float f = std::sin(float(k / 4) * 0.7f + float(i));
                std::memcpy(&arrays.back()[k], &f, 4);
            }
        }
    }
    ~Session() {
        for (OSMesaContext c : ctx)
            if (c) gl.DestroyContext(c);
    }

    bool make(int which) {
        static const int kDepths[] = {0, 16, 24, 32};
        depth_bits[which] = kDepths[in.byte() % 4];
        ctx[which] = gl.CreateContextExt(OSMESA_RGBA, depth_bits[which], (in.byte() & 1) ? 8 : 0, 0, nullptr);
        FUZZ_CHECK(ctx[which] != nullptr, "OSMesaCreateContextExt(OSMESA_RGBA) failed");
        const char* profile = kProfiles[in.byte() % std::size(kProfiles)];
        const int selected = gl.select_profile(ctx[which], profile);
        const bool known = profile && std::strcmp(profile, "nonsense") != 0;
        FUZZ_CHECK(selected == (known ? 1 : 0), "ffshim_select_profile(\"%s\") returned %d", profile ? profile : "(null)",
                   selected);
        return bind(which);
    }

    bool bind(int which) {
        const GLsizei w = 1 + in.byte() % kMaxSide, h = 1 + in.byte() % kMaxSide;
        buffer_type = (in.byte() & 1) ? GL_FLOAT : GL_UNSIGNED_BYTE;
        const GLboolean ok = gl.MakeCurrent(ctx[which], buffer.data(), buffer_type, w, h);
        FUZZ_CHECK(ok == GL_TRUE, "OSMesaMakeCurrent of a %dx%d buffer failed", w, h);
        current = which;
        return true;
    }

    // Whether `n` list calls may be issued now. A list that calls lists more than once multiplies the work
    // by that at every level of nesting (a list calling itself twice runs 2^64 times under GL's nesting limit
    // of 64, in Mesa as in the shim), so at most one call per input may land in a list being compiled
    // (GL_LIST_INDEX nonzero; or unknown, inside glBegin/glEnd, where the query is refused).
    bool may_call_lists(GLsizei n) {
        GLint compiling = -1;
        gl.GetIntegerv(GL_LIST_INDEX, &compiling);
        if (compiling == 0) return true;
        if (compiled_list_calls + n > 1) return false;
        compiled_list_calls += n;
        return true;
    }

    void step();
    void finish();
};

void Session::step() {
    const std::uint8_t op = in.byte();
    switch (op % 96) {
    case 0: gl.Enable(in.enumeration()); break;
    case 1: gl.Disable(in.enumeration()); break;
    case 2: {
        const GLboolean v = gl.IsEnabled(in.enumeration());
        FUZZ_CHECK(v == GL_TRUE || v == GL_FALSE, "glIsEnabled returned %d", v);
        break;
    }
    case 3: gl.ShadeModel(in.enumeration()); break;
    case 4: gl.FrontFace(in.enumeration()); break;
    case 5: gl.CullFace(in.enumeration()); break;
    case 6: gl.DepthFunc(in.enumeration()); break;
    case 7: gl.DepthMask(in.boolean()); break;
    case 8: { const double n = in.real_d(); gl.DepthRange(n, in.real_d()); break; }
    case 9: { const GLboolean r = in.boolean(), g = in.boolean(), b = in.boolean(); gl.ColorMask(r, g, b, in.boolean()); break; }
    case 10: {
        const GLint x = in.integer(), y = in.integer(), w = in.integer();
        gl.Viewport(x, y, w, in.integer());
        break;
    }
    case 11: { const float r = in.real(), g = in.real(), b = in.real(); gl.ClearColor(r, g, b, in.real()); break; }
    case 12: gl.ClearDepth(in.real_d()); break;
    case 13: gl.ClearStencil(in.integer()); break;
    case 14: gl.Clear(in.mask()); break;
    case 15: { const GLenum f = in.enumeration(); const GLint r = in.integer(); gl.StencilFunc(f, r, in.u32()); break; }
    case 16: { const GLenum a = in.enumeration(), b = in.enumeration(); gl.StencilOp(a, b, in.enumeration()); break; }
    case 17: gl.StencilMask(in.u32()); break;
    case 18: { const GLenum t = in.enumeration(); gl.Hint(t, in.enumeration()); break; }
    case 19: gl.MatrixMode(in.enumeration()); break;
    case 20: gl.LoadIdentity(); break;
    case 21: { auto m = block<float>(16, &in, &Reader::real); gl.LoadMatrixf(m.get()); break; }
    case 22: { auto m = block<double>(16, &in, &Reader::real_d); gl.LoadMatrixd(m.get()); break; }
    case 23: { auto m = block<float>(16, &in, &Reader::real); gl.MultMatrixf(m.get()); break; }
    case 24: { auto m = block<double>(16, &in, &Reader::real_d); gl.MultMatrixd(m.get()); break; }
    case 25: case 26: gl.PushMatrix(); break;
    case 27: case 28: gl.PopMatrix(); break;
    case 29: { const float x = in.real(), y = in.real(); gl.Translatef(x, y, in.real()); break; }
    case 30: { const double x = in.real_d(), y = in.real_d(); gl.Translated(x, y, in.real_d()); break; }
    case 31: { const float a = in.real(), x = in.real(), y = in.real(); gl.Rotatef(a, x, y, in.real()); break; }
    case 32: { const double a = in.real_d(), x = in.real_d(), y = in.real_d(); gl.Rotated(a, x, y, in.real_d()); break; }
    case 33: { const float x = in.real(), y = in.real(); gl.Scalef(x, y, in.real()); break; }
    case 34: { const double x = in.real_d(), y = in.real_d(); gl.Scaled(x, y, in.real_d()); break; }
    case 35: case 36: {
        double v[6];
        for (double& d : v) d = in.real_d();
        (op % 96 == 35 ? gl.Frustum : gl.Ortho)(v[0], v[1], v[2], v[3], v[4], v[5]);
        break;
    }
    case 37: { const GLenum l = in.enumeration(), p = in.enumeration(); gl.Lightf(l, p, in.real()); break; }
    case 38: case 39: {
        const GLenum l = in.enumeration(), p = in.enumeration();
        auto v = block<float>(4, &in, &Reader::real);
        gl.Lightfv(l, p, v.get());
        break;
    }
    case 40: { const GLenum l = in.enumeration(), p = in.enumeration(); gl.Lighti(l, p, in.integer()); break; }
    case 41: {
        const GLenum l = in.enumeration(), p = in.enumeration();
        auto v = block<GLint>(4, &in, &Reader::integer);
        gl.Lightiv(l, p, v.get());
        break;
    }
    case 42: {
        const GLenum l = in.enumeration(), p = in.enumeration();
        auto v = block<float>(4);
        gl.GetLightfv(l, p, v.get());
        break;
    }
    case 43: { const GLenum p = in.enumeration(); gl.LightModelf(p, in.real()); break; }
    case 44: { const GLenum p = in.enumeration(); auto v = block<float>(4, &in, &Reader::real); gl.LightModelfv(p, v.get()); break; }
    case 45: { const GLenum p = in.enumeration(); gl.LightModeli(p, in.integer()); break; }
    case 46: { const GLenum p = in.enumeration(); auto v = block<GLint>(4, &in, &Reader::integer); gl.LightModeliv(p, v.get()); break; }
    case 47: { const GLenum f = in.enumeration(), p = in.enumeration(); gl.Materialf(f, p, in.real()); break; }
    case 48: case 49: {
        const GLenum f = in.enumeration(), p = in.enumeration();
        auto v = block<float>(4, &in, &Reader::real);
        gl.Materialfv(f, p, v.get());
        break;
    }
    case 50: { const GLenum f = in.enumeration(), p = in.enumeration(); gl.Materiali(f, p, in.integer()); break; }
    case 51: {
        const GLenum f = in.enumeration(), p = in.enumeration();
        auto v = block<GLint>(4, &in, &Reader::integer);
        gl.Materialiv(f, p, v.get());
        break;
    }
    case 52: { const GLenum f = in.enumeration(), p = in.enumeration(); auto v = block<float>(4); gl.GetMaterialfv(f, p, v.get()); break; }
    case 53: { const GLenum f = in.enumeration(); gl.ColorMaterial(f, in.enumeration()); break; }
    case 54: case 55: gl.Begin(in.enumeration()); break;
    case 56: case 57: gl.End(); break;
    case 58: { const float r = in.real(), g = in.real(); gl.Color3f(r, g, in.real()); break; }
    case 59: { const float r = in.real(), g = in.real(), b = in.real(); gl.Color4f(r, g, b, in.real()); break; }
    case 60: { auto v = block<float>(4, &in, &Reader::real); gl.Color4fv(v.get()); break; }
    case 61: { const GLubyte r = in.byte(), g = in.byte(), b = in.byte(); gl.Color4ub(r, g, b, in.byte()); break; }
    case 62: { const double r = in.real_d(), g = in.real_d(), b = in.real_d(); gl.Color4d(r, g, b, in.real_d()); break; }
    case 63: case 64: { const float x = in.real(), y = in.real(); gl.Normal3f(x, y, in.real()); break; }
    case 65: { const double x = in.real_d(), y = in.real_d(); gl.Normal3d(x, y, in.real_d()); break; }
    case 66: case 67: case 68: { const float x = in.real(), y = in.real(); gl.Vertex3f(x, y, in.real()); break; }
    case 69: { const float x = in.real(), y = in.real(), z = in.real(); gl.Vertex4f(x, y, z, in.real()); break; }
    case 70: { const GLint x = in.integer(); gl.Vertex2i(x, in.integer()); break; }
    case 71: { const double x = in.real_d(), y = in.real_d(); gl.Vertex3d(x, y, in.real_d()); break; }
    case 72: {
        const int which = in.byte() % 4;
        static const GLenum kArrays[] = {GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, GL_COLOR_ARRAY, GL_TEXTURE_COORD_ARRAY};
        const GLenum a = (in.byte() & 7) ? kArrays[which] : in.enumeration();
        (in.byte() & 1 ? gl.EnableClientState : gl.DisableClientState)(a);
        break;
    }
    case 73: {
        // Pointer calls: size, type and stride as given (GL checks them), the pointer into our block, whose
        // room covers kArrayVertices elements of up to 4 doubles at any stride up to kArrayStride.
        const int which = in.byte() % 4;
        const GLint size = in.bounded(5);
        const GLenum type = in.enumeration();
        const GLint stride_in = in.integer();
        const GLsizei stride = stride_in > kArrayStride ? stride_in % (kArrayStride + 1) : stride_in;
        const void* ptr = arrays[std::size_t(which)].get();
        if (which == 0) gl.VertexPointer(size, type, stride, ptr);
        else if (which == 1) gl.NormalPointer(type, stride, ptr);
        else if (which == 2) gl.ColorPointer(size, type, stride, ptr);
        else gl.TexCoordPointer(size, type, stride, ptr);
        break;
    }
    case 74: gl.ArrayElement(in.byte() % kArrayVertices); break;
    case 75: {
        const GLenum mode = in.enumeration();
        GLint first = in.bounded(kArrayVertices);
        GLsizei count = in.bounded(kArrayVertices);
        if (first >= 0 && count >= 0 && first + count > kArrayVertices) count = kArrayVertices - first;
        gl.DrawArrays(mode, first, count);
        break;
    }
    case 76: {
        const GLenum mode = in.enumeration();
        const GLsizei count = in.bounded(kArrayVertices);
        static const GLenum kTypes[] = {GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, GL_UNSIGNED_INT, GL_FLOAT};
        const GLenum type = kTypes[in.byte() % 4];
        const std::size_t n = count > 0 ? std::size_t(count) : 1;
        // Indices inside the arrays, in a block of exactly `count` of them.
        if (type == GL_UNSIGNED_BYTE) {
            auto idx = block<GLubyte>(n);
            for (std::size_t i = 0; i < n; ++i) idx[i] = GLubyte(in.byte() % kArrayVertices);
            gl.DrawElements(mode, count, type, idx.get());
        } else if (type == GL_UNSIGNED_SHORT) {
            auto idx = block<GLushort>(n);
            for (std::size_t i = 0; i < n; ++i) idx[i] = GLushort(in.byte() % kArrayVertices);
            gl.DrawElements(mode, count, type, idx.get());
        } else {
            auto idx = block<GLuint>(n);
            for (std::size_t i = 0; i < n; ++i) idx[i] = GLuint(in.byte() % kArrayVertices);
            gl.DrawElements(mode, count, type, idx.get());
        }
        break;
    }
    case 77: {
        GLint range = in.integer();
        if (range > kMaxGenLists) range %= kMaxGenLists + 1;
        gl.GenLists(range);
        break;
    }
    case 78: { const GLuint list = GLuint(in.bounded(16)); gl.NewList(list, in.enumeration()); break; }
    case 79: gl.EndList(); break;
    case 80: {
        if (list_calls >= kListCallBudget || !may_call_lists(1)) break;
        ++list_calls;
        gl.CallList(GLuint(in.bounded(16)));
        break;
    }
    case 81: {
        GLsizei n = std::min<GLsizei>(in.bounded(4), kListCallBudget - list_calls);
        if (n > 0 && !may_call_lists(n)) n = 0;
        if (n > 0) list_calls += n;
        const GLenum type = in.enumeration();
        auto names = block<std::uint8_t>(std::size_t(std::max<GLsizei>(n, 0)) * 4 + 1, &in, &Reader::byte);
        gl.CallLists(n, type, names.get());
        break;
    }
    case 82: gl.ListBase(GLuint(in.integer())); break;
    case 83: { const GLuint list = GLuint(in.integer()); gl.DeleteLists(list, in.integer()); break; }
    case 84: { const GLboolean v = gl.IsList(GLuint(in.bounded(16))); FUZZ_CHECK(v == GL_TRUE || v == GL_FALSE, "glIsList returned %d", v); break; }
    case 85: gl.PushAttrib(in.mask()); break;
    case 86: gl.PopAttrib(); break;
    case 87: (in.byte() & 1 ? gl.Flush : gl.Finish)(); break;
    case 88: { const GLenum p = in.enumeration(); gl.PixelStorei(p, in.integer()); break; }
    case 89: {
        const GLint x = in.bounded(kReadSide), y = in.bounded(kReadSide);
        const GLsizei w = in.bounded(kReadSide), h = in.bounded(kReadSide);
        const GLenum format = in.enumeration(), type = in.enumeration();
        // Room for any format and type at any pack alignment: 4 components of 4 bytes, rows padded to 8.
        const std::size_t room = std::size_t(std::max(w, 0)) * std::size_t(std::max(h, 0)) * 16 + std::size_t(std::max(h, 0)) * 8 + 1;
        auto pixels = block<std::uint8_t>(room);
        gl.ReadPixels(x, y, w, h, format, type, pixels.get());
        break;
    }
    case 90: check_error(gl); break;
    case 91: {
        const GLenum name = in.enumeration();
        const GLubyte* s = gl.GetString(name);
        if (s) FUZZ_CHECK(std::strlen(reinterpret_cast<const char*>(s)) < 4096, "glGetString(0x%x) is not a short string", name);
        break;
    }
    case 92: {
        // Queries into 16 values: the most any GL 1.x query answers (a matrix).
        const GLenum p = in.enumeration();
        switch (in.byte() % 4) {
        case 0: { auto v = block<GLint>(16); gl.GetIntegerv(p, v.get()); break; }
        case 1: { auto v = block<GLfloat>(16); gl.GetFloatv(p, v.get()); break; }
        case 2: { auto v = block<GLdouble>(16); gl.GetDoublev(p, v.get()); break; }
        default: { auto v = block<GLboolean>(16); gl.GetBooleanv(p, v.get()); break; }
        }
        break;
    }
    case 93: {
        // The shim's extensions and OSMesa's pixel store.
        switch (in.byte() % 5) {
        case 0: gl.per_pixel_lighting(in.boolean()); break;
        case 1: gl.specular_model(in.integer() % 3); break;
        case 2: gl.PixelStore(OSMESA_ROW_LENGTH, in.bounded(kMaxRowLength)); break;
        case 3: gl.PixelStore(OSMESA_Y_UP, in.integer()); break;
        default: {
            // Poke: one float into a client array.
            auto& a = arrays[in.byte() % 4];
            const std::size_t at = (std::size_t(in.byte()) << 8 | in.byte()) % (array_bytes - 3);
            const float f = in.real();
            std::memcpy(&a[at], &f, 4);
            break;
        }
        }
        break;
    }
    case 94: {
        // The other context: made on first use, then bound (a new size, perhaps a new buffer type).
        const int other = current == 0 ? 1 : 0;
        if (!ctx[other]) make(other);
        else bind(other);
        break;
    }
    case 95: {
        // No context at all for a while: every call must do nothing (and GetError answer GL_NO_ERROR).
        if (in.byte() & 1) {
            gl.MakeCurrent(nullptr, nullptr, 0, 0, 0);
            const GLenum e = gl.GetError();
            FUZZ_CHECK(e == GL_NO_ERROR, "glGetError with no current context returned 0x%x", e);
            current = -1;
        } else if (current >= 0) {
            bind(current);
        } else {
            bind(ctx[1] ? 1 : 0);
        }
        break;
    }
    }
}

void Session::finish() {
    if (current < 0) bind(0);
    gl.End(); // whatever a sequence left open: the queries below are illegal inside glBegin/glEnd
    gl.EndList();
    gl.Finish();
    const GLenum first = gl.GetError();
    FUZZ_CHECK(is_error_code(first), "glGetError returned 0x%x", first);
    const GLenum second = gl.GetError();
    FUZZ_CHECK(second == GL_NO_ERROR, "glGetError returned 0x%x, then 0x%x: the flag was not cleared", first, second);
    GLint depth = 0, max_depth = 0;
    gl.GetIntegerv(GL_MODELVIEW_STACK_DEPTH, &depth);
    gl.GetIntegerv(GL_MAX_MODELVIEW_STACK_DEPTH, &max_depth);
    FUZZ_CHECK(depth >= 1 && depth <= max_depth, "modelview stack depth %d of %d", depth, max_depth);
    gl.GetIntegerv(GL_PROJECTION_STACK_DEPTH, &depth);
    gl.GetIntegerv(GL_MAX_PROJECTION_STACK_DEPTH, &max_depth);
    FUZZ_CHECK(depth >= 1 && depth <= max_depth, "projection stack depth %d of %d", depth, max_depth);
    gl.GetIntegerv(GL_ATTRIB_STACK_DEPTH, &depth);
    gl.GetIntegerv(GL_MAX_ATTRIB_STACK_DEPTH, &max_depth);
    FUZZ_CHECK(depth >= 0 && depth <= max_depth, "attribute stack depth %d of %d", depth, max_depth);
    for (GLenum cap : {GLenum(GL_LIGHTING), GLenum(GL_LIGHT0), GLenum(GL_LIGHT7), GLenum(GL_DEPTH_TEST),
                       GLenum(GL_CULL_FACE), GLenum(GL_NORMALIZE), GLenum(GL_COLOR_MATERIAL)}) {
        const GLboolean v = gl.IsEnabled(cap);
        FUZZ_CHECK(v == GL_TRUE || v == GL_FALSE, "glIsEnabled(0x%x) returned %d", cap, v);
    }
    for (GLenum name : {GLenum(GL_VENDOR), GLenum(GL_RENDERER), GLenum(GL_VERSION), GLenum(GL_EXTENSIONS)})
        FUZZ_CHECK(gl.GetString(name) != nullptr, "glGetString(0x%x) returned null outside glBegin/glEnd", name);
    check_error(gl);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Session s(api(), data, size);
    s.make(0);
    for (int calls = 0; calls < kMaxCalls && !s.in.done(); ++calls) s.step();
    s.finish();
    return 0;
}
