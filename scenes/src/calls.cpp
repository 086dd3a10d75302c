// The call stream's vocabulary, its writer and its parser (calls.h; the format is docs/calls.md).
#include "ffconform/calls.h"

#include "ffconform/json.h"

#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <span>
#include <system_error>

namespace ffc::calls {

namespace {

using P = Param;

// Indexed by CallId.
const std::vector<CallInfo>& infos() {
    static const std::vector<CallInfo> table = {
        {CallId::Enable, "glEnable", {P::Enum}},
        {CallId::Disable, "glDisable", {P::Enum}},
        {CallId::ShadeModel, "glShadeModel", {P::Enum}},
        {CallId::FrontFace, "glFrontFace", {P::Enum}},
        {CallId::CullFace, "glCullFace", {P::Enum}},
        {CallId::DepthFunc, "glDepthFunc", {P::Enum}},
        {CallId::Viewport, "glViewport", {P::Int, P::Int, P::Int, P::Int}},
        {CallId::ClearColor, "glClearColor", {P::Float, P::Float, P::Float, P::Float}},
        {CallId::ClearDepth, "glClearDepth", {P::Double}},
        {CallId::ClearStencil, "glClearStencil", {P::Int}},
        {CallId::Clear, "glClear", {P::Bitfield}},
        {CallId::StencilFunc, "glStencilFunc", {P::Enum, P::Int, P::UInt}},
        {CallId::StencilOp, "glStencilOp", {P::Enum, P::Enum, P::Enum}},
        {CallId::MatrixMode, "glMatrixMode", {P::Enum}},
        {CallId::LoadIdentity, "glLoadIdentity", {}},
        {CallId::LoadMatrixf, "glLoadMatrixf", {P::Floats}},
        {CallId::MultMatrixf, "glMultMatrixf", {P::Floats}},
        {CallId::PushMatrix, "glPushMatrix", {}},
        {CallId::PopMatrix, "glPopMatrix", {}},
        {CallId::Translatef, "glTranslatef", {P::Float, P::Float, P::Float}},
        {CallId::Rotatef, "glRotatef", {P::Float, P::Float, P::Float, P::Float}},
        {CallId::Scalef, "glScalef", {P::Float, P::Float, P::Float}},
        {CallId::Frustum, "glFrustum", {P::Double, P::Double, P::Double, P::Double, P::Double, P::Double}},
        {CallId::Ortho, "glOrtho", {P::Double, P::Double, P::Double, P::Double, P::Double, P::Double}},
        {CallId::Lightf, "glLightf", {P::Enum, P::Enum, P::Float}},
        {CallId::Lightfv, "glLightfv", {P::Enum, P::Enum, P::Floats}},
        {CallId::LightModelf, "glLightModelf", {P::Enum, P::Float}},
        {CallId::LightModelfv, "glLightModelfv", {P::Enum, P::Floats}},
        {CallId::LightModeli, "glLightModeli", {P::Enum, P::Int}},
        {CallId::Materialf, "glMaterialf", {P::Enum, P::Enum, P::Float}},
        {CallId::Materialfv, "glMaterialfv", {P::Enum, P::Enum, P::Floats}},
        {CallId::ColorMaterial, "glColorMaterial", {P::Enum, P::Enum}},
        {CallId::Begin, "glBegin", {P::Enum}},
        {CallId::End, "glEnd", {}},
        {CallId::Color4f, "glColor4f", {P::Float, P::Float, P::Float, P::Float}},
        {CallId::Normal3f, "glNormal3f", {P::Float, P::Float, P::Float}},
        {CallId::Vertex3f, "glVertex3f", {P::Float, P::Float, P::Float}},
        {CallId::Vertex4f, "glVertex4f", {P::Float, P::Float, P::Float, P::Float}},
        {CallId::Finish, "glFinish", {}},
        {CallId::CreateShader, "glCreateShader", {P::Enum}, true},
        {CallId::ShaderSource, "glShaderSource", {P::Object, P::Int, P::Strings, P::IntsOrNull}},
        {CallId::CompileShader, "glCompileShader", {P::Object}},
        {CallId::CreateProgram, "glCreateProgram", {}, true},
        {CallId::AttachShader, "glAttachShader", {P::Object, P::Object}},
        {CallId::LinkProgram, "glLinkProgram", {P::Object}},
        {CallId::UseProgram, "glUseProgram", {P::Object}},
        {CallId::DeleteShader, "glDeleteShader", {P::Object}},
        {CallId::DeleteProgram, "glDeleteProgram", {P::Object}},
        // call-order probes (scene key "calls")
        {CallId::NewList, "glNewList", {P::UInt, P::Enum}},
        {CallId::EndList, "glEndList", {}},
        {CallId::CallList, "glCallList", {P::UInt}},
        {CallId::PushAttrib, "glPushAttrib", {P::Bitfield}},
        {CallId::PopAttrib, "glPopAttrib", {}},
        // evaluators
        {CallId::Map2f, "glMap2f", {P::Enum, P::Float, P::Float, P::Int, P::Int, P::Float, P::Float, P::Int, P::Int, P::Floats}},
        {CallId::MapGrid2f, "glMapGrid2f", {P::Int, P::Float, P::Float, P::Int, P::Float, P::Float}},
        {CallId::EvalMesh2, "glEvalMesh2", {P::Enum, P::Int, P::Int, P::Int, P::Int}},
        // Lines and points (issue 17)
        {CallId::LineWidth, "glLineWidth", {P::Float}},
        {CallId::PointSize, "glPointSize", {P::Float}},
        {CallId::LineStipple, "glLineStipple", {P::Int, P::UInt}},
        // Issue 17: user clip planes.
        {CallId::ClipPlane, "glClipPlane", {P::Enum, P::Doubles}},
        // Issue 17: scissor.
        {CallId::Scissor, "glScissor", {P::Int, P::Int, P::Int, P::Int}},
        // Issue 17: raster position and bitmaps.
        {CallId::RasterPos4f, "glRasterPos4f", {P::Float, P::Float, P::Float, P::Float}},
        {CallId::Bitmap, "glBitmap", {P::Int, P::Int, P::Float, P::Float, P::Float, P::Float, P::Bytes}},
        {CallId::PixelStorei, "glPixelStorei", {P::Enum, P::Int}},
        // Issue 17: fog.
        {CallId::Fogf, "glFogf", {P::Enum, P::Float}},
        {CallId::Fogfv, "glFogfv", {P::Enum, P::Floats}},
        {CallId::Fogi, "glFogi", {P::Enum, P::Int}},
        // Issue 17: alpha test and polygon stipple.
        {CallId::AlphaFunc, "glAlphaFunc", {P::Enum, P::Float}},
        {CallId::PolygonStipple, "glPolygonStipple", {P::Bytes}},
        // Issue 17: polygon mode and offset.
        {CallId::PolygonMode, "glPolygonMode", {P::Enum, P::Enum}},
        {CallId::PolygonOffset, "glPolygonOffset", {P::Float, P::Float}},
        // Issue 17: blending.
        {CallId::BlendFunc, "glBlendFunc", {P::Enum, P::Enum}},
        {CallId::BlendFuncSeparate, "glBlendFuncSeparate", {P::Enum, P::Enum, P::Enum, P::Enum}},
        {CallId::BlendEquationSeparate, "glBlendEquationSeparate", {P::Enum, P::Enum}},
        {CallId::BlendColor, "glBlendColor", {P::Float, P::Float, P::Float, P::Float}},
        {CallId::DepthMask, "glDepthMask", {P::Int}},
        // Issue 19: texturing (unit 0).
        {CallId::TexImage2D, "glTexImage2D", {P::Enum, P::Int, P::Int, P::Int, P::Int, P::Int, P::Enum, P::Enum, P::Pixels}},
        {CallId::TexParameteri, "glTexParameteri", {P::Enum, P::Enum, P::Int}},
        {CallId::TexParameterf, "glTexParameterf", {P::Enum, P::Enum, P::Float}},
        {CallId::TexParameterfv, "glTexParameterfv", {P::Enum, P::Enum, P::Floats}},
        {CallId::TexEnvi, "glTexEnvi", {P::Enum, P::Enum, P::Int}},
        {CallId::TexEnvf, "glTexEnvf", {P::Enum, P::Enum, P::Float}},
        {CallId::TexEnvfv, "glTexEnvfv", {P::Enum, P::Enum, P::Floats}},
        {CallId::TexGeni, "glTexGeni", {P::Enum, P::Enum, P::Int}},
        {CallId::TexGenfv, "glTexGenfv", {P::Enum, P::Enum, P::Floats}},
        {CallId::TexCoord2f, "glTexCoord2f", {P::Float, P::Float}},
        {CallId::GenTextures, "glGenTextures", {P::Int, P::Textures}},
        {CallId::BindTexture, "glBindTexture", {P::Enum, P::Texture}},
        {CallId::DeleteTextures, "glDeleteTextures", {P::Int, P::Textures}},
        {CallId::TexSubImage2D, "glTexSubImage2D", {P::Enum, P::Int, P::Int, P::Int, P::Int, P::Int, P::Enum, P::Enum, P::Pixels}},
        {CallId::TexCoord4f, "glTexCoord4f", {P::Float, P::Float, P::Float, P::Float}},
    };
    return table;
}

struct EnumName {
    std::int64_t value;
    const char* name;
};

// The names a stream writes. One name per value: where GL gives a value several names (0 is GL_POINTS,
// GL_ZERO, GL_FALSE and GL_NONE), the argument's own meaning decides (enum_text), else this table.
constexpr EnumName kEnums[] = {
    // capabilities
    {GL_LIGHTING, "GL_LIGHTING"}, {GL_LIGHT0, "GL_LIGHT0"}, {GL_LIGHT1, "GL_LIGHT1"}, {GL_LIGHT2, "GL_LIGHT2"},
    {GL_LIGHT3, "GL_LIGHT3"}, {GL_LIGHT4, "GL_LIGHT4"}, {GL_LIGHT5, "GL_LIGHT5"}, {GL_LIGHT6, "GL_LIGHT6"},
    {GL_LIGHT7, "GL_LIGHT7"}, {GL_DEPTH_TEST, "GL_DEPTH_TEST"}, {GL_CULL_FACE, "GL_CULL_FACE"},
    {GL_NORMALIZE, "GL_NORMALIZE"}, {GL_RESCALE_NORMAL, "GL_RESCALE_NORMAL"},
    {GL_COLOR_MATERIAL, "GL_COLOR_MATERIAL"}, {GL_STENCIL_TEST, "GL_STENCIL_TEST"}, {GL_BLEND, "GL_BLEND"},
    {GL_DITHER, "GL_DITHER"}, {GL_ALPHA_TEST, "GL_ALPHA_TEST"}, {GL_SCISSOR_TEST, "GL_SCISSOR_TEST"},
    {GL_FOG, "GL_FOG"}, {GL_TEXTURE_2D, "GL_TEXTURE_2D"}, {GL_POLYGON_OFFSET_FILL, "GL_POLYGON_OFFSET_FILL"},
    {GL_VERTEX_PROGRAM_TWO_SIDE, "GL_VERTEX_PROGRAM_TWO_SIDE"},
    // shading, faces, winding
    {GL_FLAT, "GL_FLAT"}, {GL_SMOOTH, "GL_SMOOTH"}, {GL_CW, "GL_CW"}, {GL_CCW, "GL_CCW"}, {GL_FRONT, "GL_FRONT"},
    {GL_BACK, "GL_BACK"}, {GL_FRONT_AND_BACK, "GL_FRONT_AND_BACK"},
    // comparison functions and stencil operations
    {GL_NEVER, "GL_NEVER"}, {GL_LESS, "GL_LESS"}, {GL_EQUAL, "GL_EQUAL"}, {GL_LEQUAL, "GL_LEQUAL"},
    {GL_GREATER, "GL_GREATER"}, {GL_NOTEQUAL, "GL_NOTEQUAL"}, {GL_GEQUAL, "GL_GEQUAL"}, {GL_ALWAYS, "GL_ALWAYS"},
    {GL_KEEP, "GL_KEEP"}, {GL_REPLACE, "GL_REPLACE"}, {GL_INCR, "GL_INCR"}, {GL_DECR, "GL_DECR"},
    {GL_INVERT, "GL_INVERT"},
    // matrices
    {GL_MODELVIEW, "GL_MODELVIEW"}, {GL_PROJECTION, "GL_PROJECTION"}, {GL_TEXTURE, "GL_TEXTURE"},
    // light, light model and material parameters
    {GL_AMBIENT, "GL_AMBIENT"}, {GL_DIFFUSE, "GL_DIFFUSE"}, {GL_SPECULAR, "GL_SPECULAR"},
    {GL_POSITION, "GL_POSITION"}, {GL_SPOT_DIRECTION, "GL_SPOT_DIRECTION"}, {GL_SPOT_EXPONENT, "GL_SPOT_EXPONENT"},
    {GL_SPOT_CUTOFF, "GL_SPOT_CUTOFF"}, {GL_CONSTANT_ATTENUATION, "GL_CONSTANT_ATTENUATION"},
    {GL_LINEAR_ATTENUATION, "GL_LINEAR_ATTENUATION"}, {GL_QUADRATIC_ATTENUATION, "GL_QUADRATIC_ATTENUATION"},
    {GL_EMISSION, "GL_EMISSION"}, {GL_SHININESS, "GL_SHININESS"}, {GL_AMBIENT_AND_DIFFUSE, "GL_AMBIENT_AND_DIFFUSE"},
    {GL_COLOR_INDEXES, "GL_COLOR_INDEXES"}, {GL_LIGHT_MODEL_AMBIENT, "GL_LIGHT_MODEL_AMBIENT"},
    {GL_LIGHT_MODEL_LOCAL_VIEWER, "GL_LIGHT_MODEL_LOCAL_VIEWER"}, {GL_LIGHT_MODEL_TWO_SIDE, "GL_LIGHT_MODEL_TWO_SIDE"},
    {GL_LIGHT_MODEL_COLOR_CONTROL, "GL_LIGHT_MODEL_COLOR_CONTROL"},
    {GL_SEPARATE_SPECULAR_COLOR, "GL_SEPARATE_SPECULAR_COLOR"}, {GL_SINGLE_COLOR, "GL_SINGLE_COLOR"},
    // primitives other than GL_POINTS (0) and GL_LINES (1), named by glBegin's argument
    {GL_LINE_LOOP, "GL_LINE_LOOP"}, {GL_LINE_STRIP, "GL_LINE_STRIP"}, {GL_TRIANGLES, "GL_TRIANGLES"},
    {GL_TRIANGLE_STRIP, "GL_TRIANGLE_STRIP"}, {GL_TRIANGLE_FAN, "GL_TRIANGLE_FAN"}, {GL_QUADS, "GL_QUADS"},
    {GL_QUAD_STRIP, "GL_QUAD_STRIP"}, {GL_POLYGON, "GL_POLYGON"},
    // shaders
    {GL_VERTEX_SHADER, "GL_VERTEX_SHADER"}, {GL_FRAGMENT_SHADER, "GL_FRAGMENT_SHADER"},
    // call-order probes: display list modes
    {GL_COMPILE, "GL_COMPILE"}, {GL_COMPILE_AND_EXECUTE, "GL_COMPILE_AND_EXECUTE"},
    // evaluators: glMap2f's targets, their enables, glEvalMesh2's modes
    {GL_MAP2_VERTEX_3, "GL_MAP2_VERTEX_3"}, {GL_MAP2_VERTEX_4, "GL_MAP2_VERTEX_4"}, {GL_MAP2_NORMAL, "GL_MAP2_NORMAL"},
    {GL_MAP2_COLOR_4, "GL_MAP2_COLOR_4"}, {GL_AUTO_NORMAL, "GL_AUTO_NORMAL"}, {GL_POINT, "GL_POINT"},
    {GL_LINE, "GL_LINE"}, {GL_FILL, "GL_FILL"},
    // Issue 17: user clip planes.
    {GL_CLIP_PLANE0, "GL_CLIP_PLANE0"}, {GL_CLIP_PLANE1, "GL_CLIP_PLANE1"}, {GL_CLIP_PLANE2, "GL_CLIP_PLANE2"},
    {GL_CLIP_PLANE3, "GL_CLIP_PLANE3"}, {GL_CLIP_PLANE4, "GL_CLIP_PLANE4"}, {GL_CLIP_PLANE5, "GL_CLIP_PLANE5"},
    {GL_CLIP_PLANE0 + 6, "GL_CLIP_PLANE6"}, {GL_CLIP_PLANE0 + 7, "GL_CLIP_PLANE7"},
    // Issue 17: raster position and bitmaps (glPixelStorei's pname).
    {GL_UNPACK_ALIGNMENT, "GL_UNPACK_ALIGNMENT"},
    // Issue 17: fog's parameters, modes and coordinate sources.
    {GL_FOG_MODE, "GL_FOG_MODE"}, {GL_FOG_DENSITY, "GL_FOG_DENSITY"}, {GL_FOG_START, "GL_FOG_START"},
    {GL_FOG_END, "GL_FOG_END"}, {GL_FOG_COLOR, "GL_FOG_COLOR"}, {GL_FOG_INDEX, "GL_FOG_INDEX"},
    {GL_FOG_COORD_SRC, "GL_FOG_COORD_SRC"}, {GL_LINEAR, "GL_LINEAR"}, {GL_EXP, "GL_EXP"}, {GL_EXP2, "GL_EXP2"},
    {GL_FOG_COORD, "GL_FOG_COORD"}, {GL_FRAGMENT_DEPTH, "GL_FRAGMENT_DEPTH"},
    // Issue 17: alpha test and polygon stipple (GL_ALPHA_TEST is a capability above).
    {GL_POLYGON_STIPPLE, "GL_POLYGON_STIPPLE"},
    // Issue 17: polygon offset's other enables.
    {GL_POLYGON_OFFSET_LINE, "GL_POLYGON_OFFSET_LINE"}, {GL_POLYGON_OFFSET_POINT, "GL_POLYGON_OFFSET_POINT"},
    // Issue 19: texture parameters and their values (GL_LINEAR is fog's above).
    {GL_TEXTURE_MAG_FILTER, "GL_TEXTURE_MAG_FILTER"}, {GL_TEXTURE_MIN_FILTER, "GL_TEXTURE_MIN_FILTER"},
    {GL_TEXTURE_WRAP_S, "GL_TEXTURE_WRAP_S"}, {GL_TEXTURE_WRAP_T, "GL_TEXTURE_WRAP_T"},
    {GL_TEXTURE_BORDER_COLOR, "GL_TEXTURE_BORDER_COLOR"}, {GL_TEXTURE_MIN_LOD, "GL_TEXTURE_MIN_LOD"},
    {GL_TEXTURE_MAX_LOD, "GL_TEXTURE_MAX_LOD"}, {GL_TEXTURE_BASE_LEVEL, "GL_TEXTURE_BASE_LEVEL"},
    {GL_TEXTURE_MAX_LEVEL, "GL_TEXTURE_MAX_LEVEL"}, {GL_TEXTURE_LOD_BIAS, "GL_TEXTURE_LOD_BIAS"},
    {GL_TEXTURE_PRIORITY, "GL_TEXTURE_PRIORITY"}, {GL_GENERATE_MIPMAP, "GL_GENERATE_MIPMAP"},
    {GL_NEAREST, "GL_NEAREST"}, {GL_NEAREST_MIPMAP_NEAREST, "GL_NEAREST_MIPMAP_NEAREST"},
    {GL_LINEAR_MIPMAP_NEAREST, "GL_LINEAR_MIPMAP_NEAREST"}, {GL_NEAREST_MIPMAP_LINEAR, "GL_NEAREST_MIPMAP_LINEAR"},
    {GL_LINEAR_MIPMAP_LINEAR, "GL_LINEAR_MIPMAP_LINEAR"}, {GL_CLAMP, "GL_CLAMP"}, {GL_REPEAT, "GL_REPEAT"},
    {GL_CLAMP_TO_EDGE, "GL_CLAMP_TO_EDGE"}, {GL_CLAMP_TO_BORDER, "GL_CLAMP_TO_BORDER"},
    {GL_MIRRORED_REPEAT, "GL_MIRRORED_REPEAT"},
    // Issue 19: the texture environment (GL_REPLACE and GL_BLEND are named above).
    {GL_TEXTURE_ENV, "GL_TEXTURE_ENV"}, {GL_TEXTURE_ENV_MODE, "GL_TEXTURE_ENV_MODE"},
    {GL_TEXTURE_ENV_COLOR, "GL_TEXTURE_ENV_COLOR"}, {GL_TEXTURE_FILTER_CONTROL, "GL_TEXTURE_FILTER_CONTROL"},
    {GL_MODULATE, "GL_MODULATE"}, {GL_DECAL, "GL_DECAL"}, {GL_ADD, "GL_ADD"},
    // Issue 19: texture coordinate generation.
    {GL_S, "GL_S"}, {GL_T, "GL_T"}, {GL_R, "GL_R"}, {GL_Q, "GL_Q"}, {GL_TEXTURE_GEN_S, "GL_TEXTURE_GEN_S"},
    {GL_TEXTURE_GEN_T, "GL_TEXTURE_GEN_T"}, {GL_TEXTURE_GEN_R, "GL_TEXTURE_GEN_R"}, {GL_TEXTURE_GEN_Q, "GL_TEXTURE_GEN_Q"},
    {GL_TEXTURE_GEN_MODE, "GL_TEXTURE_GEN_MODE"}, {GL_OBJECT_PLANE, "GL_OBJECT_PLANE"}, {GL_EYE_PLANE, "GL_EYE_PLANE"},
    {GL_OBJECT_LINEAR, "GL_OBJECT_LINEAR"}, {GL_EYE_LINEAR, "GL_EYE_LINEAR"}, {GL_SPHERE_MAP, "GL_SPHERE_MAP"},
    {GL_NORMAL_MAP, "GL_NORMAL_MAP"}, {GL_REFLECTION_MAP, "GL_REFLECTION_MAP"},
    // Issue 19: texel formats and types, internal formats, and glPixelStorei's other names.
    {GL_RED, "GL_RED"}, {GL_GREEN, "GL_GREEN"}, {GL_BLUE, "GL_BLUE"}, {GL_ALPHA, "GL_ALPHA"}, {GL_RGB, "GL_RGB"},
    {GL_RGBA, "GL_RGBA"}, {GL_BGR, "GL_BGR"}, {GL_BGRA, "GL_BGRA"}, {GL_LUMINANCE, "GL_LUMINANCE"},
    {GL_LUMINANCE_ALPHA, "GL_LUMINANCE_ALPHA"}, {GL_INTENSITY, "GL_INTENSITY"}, {GL_ALPHA8, "GL_ALPHA8"},
    {GL_LUMINANCE8, "GL_LUMINANCE8"}, {GL_LUMINANCE8_ALPHA8, "GL_LUMINANCE8_ALPHA8"}, {GL_INTENSITY8, "GL_INTENSITY8"},
    {GL_RGB8, "GL_RGB8"}, {GL_RGBA8, "GL_RGBA8"}, {GL_UNSIGNED_BYTE, "GL_UNSIGNED_BYTE"}, {GL_FLOAT, "GL_FLOAT"},
    {GL_UNPACK_ROW_LENGTH, "GL_UNPACK_ROW_LENGTH"}, {GL_UNPACK_SKIP_ROWS, "GL_UNPACK_SKIP_ROWS"},
    {GL_UNPACK_SKIP_PIXELS, "GL_UNPACK_SKIP_PIXELS"}, {GL_PACK_ALIGNMENT, "GL_PACK_ALIGNMENT"},
};

// Names the parser reads beyond kEnums (values with several names, and GL_TRUE/GL_FALSE for GLint arguments).
constexpr EnumName kAliases[] = {
    {GL_POINTS, "GL_POINTS"}, {GL_LINES, "GL_LINES"}, {GL_ZERO, "GL_ZERO"}, {GL_NONE, "GL_NONE"},
    {GL_FALSE, "GL_FALSE"}, {GL_TRUE, "GL_TRUE"},
};

constexpr EnumName kClearBits[] = {
    {GL_COLOR_BUFFER_BIT, "GL_COLOR_BUFFER_BIT"}, {GL_DEPTH_BUFFER_BIT, "GL_DEPTH_BUFFER_BIT"},
    {GL_STENCIL_BUFFER_BIT, "GL_STENCIL_BUFFER_BIT"}, {GL_ACCUM_BUFFER_BIT, "GL_ACCUM_BUFFER_BIT"},
};

// glPushAttrib's bits (call-order probes). GL_ALL_ATTRIB_BITS is written alone, before any other.
constexpr EnumName kAttribBits[] = {
    {static_cast<std::int64_t>(GL_ALL_ATTRIB_BITS) & 0xFFFFFFFF, "GL_ALL_ATTRIB_BITS"},
    {GL_CURRENT_BIT, "GL_CURRENT_BIT"}, {GL_POINT_BIT, "GL_POINT_BIT"}, {GL_LINE_BIT, "GL_LINE_BIT"},
    {GL_POLYGON_BIT, "GL_POLYGON_BIT"}, {GL_LIGHTING_BIT, "GL_LIGHTING_BIT"}, {GL_DEPTH_BUFFER_BIT, "GL_DEPTH_BUFFER_BIT"},
    {GL_ENABLE_BIT, "GL_ENABLE_BIT"}, {GL_TRANSFORM_BIT, "GL_TRANSFORM_BIT"}, {GL_COLOR_BUFFER_BIT, "GL_COLOR_BUFFER_BIT"},
    {GL_STENCIL_BUFFER_BIT, "GL_STENCIL_BUFFER_BIT"}, {GL_VIEWPORT_BIT, "GL_VIEWPORT_BIT"},
    // Issue 17: fog.
    {GL_FOG_BIT, "GL_FOG_BIT"},
    // Issue 17: alpha test and polygon stipple.
    {GL_POLYGON_STIPPLE_BIT, "GL_POLYGON_STIPPLE_BIT"},
    // Issue 19: texturing.
    {GL_TEXTURE_BIT, "GL_TEXTURE_BIT"},
};

// The bits a bitfield argument of `call` is written with.
std::span<const EnumName> bits_of(CallId call) {
    if (call == CallId::PushAttrib) return kAttribBits;
    return kClearBits;
}

const std::map<std::string, std::int64_t, std::less<>>& names_to_values() {
    static const auto table = [] {
        std::map<std::string, std::int64_t, std::less<>> m;
        for (const auto& e : kEnums) m.emplace(e.name, e.value);
        for (const auto& e : kAliases) m.emplace(e.name, e.value);
        for (const auto& e : kClearBits) m.emplace(e.name, e.value);
        return m;
    }();
    return table;
}

// The name an enum argument is written with, "" for none. Position `index` of `call`: glBegin's 0 and 1 are
// GL_POINTS and GL_LINES, glStencilOp's 0 is GL_ZERO.
std::string enum_text(CallId call, std::int64_t value) {
    if (call == CallId::Begin && value == GL_POINTS) return "GL_POINTS";
    if (call == CallId::Begin && value == GL_LINES) return "GL_LINES";
    if (call == CallId::StencilOp && value == GL_ZERO) return "GL_ZERO";
    return enum_name(value);
}

std::string bitfield_text(CallId call, std::int64_t value) {
    std::string text;
    std::int64_t rest = value;
    for (const auto& b : bits_of(call))
        if ((value & b.value) == b.value && (rest & b.value)) {
            if (!text.empty()) text += '|';
            text += b.name;
            rest &= ~b.value;
        }
    return rest || text.empty() ? std::string() : text;
}

void put_string(std::string& out, std::string_view s) {
    out += '"';
    for (unsigned char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
            if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += static_cast<char>(c);
            }
        }
    }
    out += '"';
}

template <class F> std::string real_text(F v) {
    if (std::isnan(v)) return "\"nan\"";
    if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

} // namespace

bool int_is_enum(CallId call, std::size_t index, const std::vector<Arg>& args) {
    const auto pname = [&] {
        const auto* p = args.size() > 1 ? std::get_if<std::int64_t>(&args[1]) : nullptr;
        return p ? *p : 0;
    };
    switch (call) {
    case CallId::TexParameteri:
        return index == 2 && (pname() == GL_TEXTURE_MIN_FILTER || pname() == GL_TEXTURE_MAG_FILTER ||
                              pname() == GL_TEXTURE_WRAP_S || pname() == GL_TEXTURE_WRAP_T);
    case CallId::TexEnvi: return index == 2 && pname() == GL_TEXTURE_ENV_MODE;
    case CallId::TexGeni: return index == 2 && pname() == GL_TEXTURE_GEN_MODE;
    case CallId::TexImage2D: {
        const auto* v = index == 2 ? std::get_if<std::int64_t>(&args[2]) : nullptr;
        return v && *v > 4;
    }
    default: return false;
    }
}

namespace {

void put_arg(std::string& out, const Call& c, std::size_t index, Param param, const Arg& arg) {
    const CallId call = c.id;
    if (std::holds_alternative<std::monostate>(arg)) {
        out += "null";
        return;
    }
    switch (param) {
    case Param::Enum: {
        const auto v = std::get<std::int64_t>(arg);
        const std::string name = enum_text(call, v);
        if (name.empty()) out += std::to_string(v);
        else put_string(out, name);
        return;
    }
    case Param::Bitfield: {
        const auto v = std::get<std::int64_t>(arg);
        const std::string text = bitfield_text(call, v);
        if (text.empty()) out += std::to_string(v);
        else put_string(out, text);
        return;
    }
    case Param::Int:
        // glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, ...) and the texture calls' modes take an enum through a GLint.
        if (call == CallId::LightModeli && index == 1) {
            const auto v = std::get<std::int64_t>(arg);
            if (v == GL_SEPARATE_SPECULAR_COLOR || v == GL_SINGLE_COLOR) return put_string(out, enum_name(v));
        } else if (int_is_enum(call, index, c.args)) {
            const auto v = std::get<std::int64_t>(arg);
            if (v > 1 && !enum_name(v).empty()) return put_string(out, enum_name(v));
        }
        [[fallthrough]];
    case Param::UInt:
    case Param::Object:
    case Param::Texture: out += std::to_string(std::get<std::int64_t>(arg)); return;
    case Param::Float: out += real_text(std::get<float>(arg)); return;
    case Param::Double: out += real_text(std::get<double>(arg)); return;
    case Param::Floats: {
        out += '[';
        const auto& v = std::get<std::vector<float>>(arg);
        for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + real_text(v[i]);
        out += ']';
        return;
    }
    case Param::Strings: {
        out += '[';
        const auto& v = std::get<std::vector<std::string>>(arg);
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) out += ',';
            put_string(out, v[i]);
        }
        out += ']';
        return;
    }
    case Param::Pixels: { // issue 19: texels
        out += '[';
        const auto& v = std::get<std::vector<std::uint8_t>>(arg);
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) out += ',';
            out += std::to_string(v[i]);
        }
        out += ']';
        return;
    }
    case Param::IntsOrNull:
    case Param::Textures: // issue 19
    case Param::Bytes: { // issue 17: glBitmap's rows, glPolygonStipple's pattern
        out += '[';
        const auto& v = std::get<std::vector<std::int64_t>>(arg);
        for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + std::to_string(v[i]);
        out += ']';
        return;
    }
    case Param::Doubles: { // issue 17
        out += '[';
        const auto& v = std::get<std::vector<double>>(arg);
        for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + real_text(v[i]);
        out += ']';
        return;
    }
    }
}

std::string header_text(const Header& h) {
    std::string out = "{\"format\":";
    put_string(out, kFormatName);
    out += ",\"version\":" + std::to_string(kFormatVersion) + ",\"width\":" + std::to_string(h.width) +
           ",\"height\":" + std::to_string(h.height) + ",\"context\":{\"gl\":";
    put_string(out, h.gl_version);
    out += ",\"color\":\"GL_RGBA\",\"type\":\"GL_UNSIGNED_BYTE\",\"depth_bits\":" + std::to_string(h.depth_bits) +
           ",\"stencil_bits\":" + std::to_string(h.stencil_bits) + "}";
    auto optional = [&](const char* key, const std::string& value) {
        out += ",\"";
        out += key;
        out += "\":";
        if (value.empty()) out += "null";
        else put_string(out, value);
    };
    optional("case", h.case_id);
    optional("scene", h.scene);
    optional("tool", h.tool_version);
    out += '}';
    return out;
}

// ---- parsing ------------------------------------------------------------------------------------------------

// Reads one stream's lines; the first error wins and stops it.
class StreamParser {
  public:
    StreamParser(std::string_view text, const std::string& origin) : text_(text), origin_(origin) {}

    Result<Stream> parse() {
        Stream stream;
        bool header = false, ended = false;
        json::Value fast;
        std::size_t at = 0;
        while (at < text_.size() && ok()) {
            std::size_t end = text_.find('\n', at);
            if (end == std::string_view::npos) end = text_.size();
            std::string_view line = text_.substr(at, end - at);
            at = end + 1;
            ++line_;
            if (ended) {
                fail(1, "a line after {\"end\":\"frame\"}; expected the stream to end there (version " +
                            std::to_string(kFormatVersion) + " holds one frame)");
                break;
            }
            // Call lines as the writer writes them take a fast path into one reused value (a stream holds a million
            // of them); any other line, and every error, goes through the JSON reader.
            const json::Value* value = &fast;
            Result<json::Value> parsed = json::Value();
            if (!(header && fast_call(line, fast))) {
                parsed = json::parse(line, origin_);
                if (!parsed) {
                    relocate(parsed.error().message);
                    break;
                }
                value = &*parsed;
            }
            if (!value->is(json::Type::Object)) {
                fail(value->loc.column, std::string("a line is ") + json::describe(value->type) +
                                            "; expected one JSON object per line");
                break;
            }
            if (!header) {
                header = true;
                read_header(*value, stream.header);
            } else if (value->find("end")) {
                read_end(*value);
                ended = true;
            } else if (auto call = read_call(*value)) {
                stream.calls.push_back(std::move(*call));
            }
        }
        if (ok() && !header)
            fail_at(1, 1, "the stream is empty; expected a first line {\"format\":\"ffconform-calls\",\"version\":1,...}");
        if (ok() && !ended)
            fail_at(line_ ? line_ : 1, 1,
                    "the stream ends without {\"end\":\"frame\"}; expected the frame to end with that line");
        if (!ok()) return Error{error_};
        return stream;
    }

  private:
    // {"call":"NAME","args":[ARG,...]} with numbers, plain strings (no escapes) and arrays of those, no spaces, as
    // the same json::Value the reader would give (locations included); false for anything else.
    static bool fast_call(std::string_view line, json::Value& out) {
        constexpr std::string_view kCall = "{\"call\":\"";
        constexpr std::string_view kArgs = "\",\"args\":[";
        if (line.substr(0, kCall.size()) != kCall) return false;
        const std::size_t name_end = line.find('"', kCall.size());
        if (name_end == std::string_view::npos || line.substr(name_end, kArgs.size()) != kArgs) return false;
        out.type = json::Type::Object;
        out.loc = {1, 1};
        out.keys = {"call", "args"};
        out.key_locs = {{1, 2}, {1, static_cast<int>(name_end) + 3}};
        out.items.resize(2);
        out.items[0].type = json::Type::String;
        out.items[0].loc = {1, static_cast<int>(kCall.size())};
        out.items[0].text = std::string(line.substr(kCall.size(), name_end - kCall.size()));
        if (out.items[0].text.find('\\') != std::string::npos) return false;
        std::size_t at = name_end + kArgs.size() - 1;
        if (!fast_array(line, at, out.items[1], 0)) return false;
        out.items[1].keys.clear();
        return line.substr(at) == "}";
    }

    // An array at line[at] == '['; at ends after its ']'.
    static bool fast_array(std::string_view line, std::size_t& at, json::Value& out, int depth) {
        out.type = json::Type::Array;
        out.loc = {1, static_cast<int>(at) + 1};
        out.items.clear();
        ++at;
        if (at < line.size() && line[at] == ']') return ++at, true;
        while (at < line.size()) {
            json::Value& item = out.items.emplace_back();
            const char c = line[at];
            if (c == '[') {
                if (depth > 0 || !fast_array(line, at, item, depth + 1)) return false;
            } else if (c == '"') {
                const std::size_t end = line.find('"', at + 1);
                if (end == std::string_view::npos) return false;
                item.type = json::Type::String;
                item.loc = {1, static_cast<int>(at) + 1};
                item.text = std::string(line.substr(at + 1, end - at - 1));
                for (unsigned char ch : item.text)
                    if (ch == '\\' || ch < 0x20) return false;
                at = end + 1;
            } else if (c == 'n' && line.substr(at, 4) == "null") {
                item.type = json::Type::Null;
                item.loc = {1, static_cast<int>(at) + 1};
                at += 4;
            } else {
                const std::size_t end = number_end(line, at);
                if (end == at) return false;
                item.type = json::Type::Number;
                item.loc = {1, static_cast<int>(at) + 1};
                item.text = std::string(line.substr(at, end - at));
                at = end;
            }
            if (at >= line.size()) return false;
            if (line[at] == ']') return ++at, true;
            if (line[at] != ',') return false;
            ++at;
        }
        return false;
    }

    // The end of a JSON number at line[at] (RFC 8259's grammar), or `at` when there is none.
    static std::size_t number_end(std::string_view line, std::size_t at) {
        std::size_t k = at;
        auto digit = [&](std::size_t i) { return i < line.size() && line[i] >= '0' && line[i] <= '9'; };
        if (k < line.size() && line[k] == '-') ++k;
        if (!digit(k)) return at;
        if (line[k] == '0') ++k;
        else while (digit(k)) ++k;
        if (k < line.size() && line[k] == '.') {
            if (!digit(++k)) return at;
            while (digit(k)) ++k;
        }
        if (k < line.size() && (line[k] == 'e' || line[k] == 'E')) {
            ++k;
            if (k < line.size() && (line[k] == '+' || line[k] == '-')) ++k;
            if (!digit(k)) return at;
            while (digit(k)) ++k;
        }
        return k;
    }

    bool ok() const { return error_.empty(); }
    void fail_at(int line, int column, const std::string& what) {
        if (ok()) error_ = origin_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + what;
    }
    void fail(int column, const std::string& what) { fail_at(line_, column, what); }
    // json::parse saw the line alone: its "ORIGIN:1:COL: ..." names line 1.
    void relocate(const std::string& message) {
        const std::string prefix = origin_ + ":1:";
        if (message.rfind(prefix, 0) == 0) error_ = origin_ + ":" + std::to_string(line_) + ":" + message.substr(prefix.size());
        else error_ = message;
    }

    static std::string quoted(const json::Value& v) {
        if (v.is(json::Type::String)) return "\"" + v.text + "\"";
        if (v.is(json::Type::Number)) return v.text;
        return json::canonical(v);
    }

    bool integer(const json::Value& v, std::int64_t low, std::int64_t high, std::int64_t& out, const std::string& what) {
        if (v.is(json::Type::Number)) {
            const char* b = v.text.data();
            const char* e = b + v.text.size();
            auto [p, ec] = std::from_chars(b, e, out);
            if (ec == std::errc() && p == e && out >= low && out <= high) return true;
        }
        fail(v.loc.column, what + " " + quoted(v) + " is not an integer from " + std::to_string(low) + " to " +
                               std::to_string(high) + "; expected one");
        return false;
    }

    template <class F> bool real(const json::Value& v, F& out, const char* type) {
        if (v.is(json::Type::String)) {
            if (v.text == "inf" || v.text == "-inf") {
                out = v.text[0] == '-' ? -std::numeric_limits<F>::infinity() : std::numeric_limits<F>::infinity();
                return true;
            }
            if (v.text == "nan") {
                out = std::numeric_limits<F>::quiet_NaN();
                return true;
            }
        } else if (v.is(json::Type::Number)) {
            const char* b = v.text.data();
            const char* e = b + v.text.size();
            auto [p, ec] = std::from_chars(b, e, out); // the text itself, rounded once to the argument's type
            if (ec == std::errc() && p == e) return true;
            fail(v.loc.column, std::string(type) + " " + quoted(v) + " is out of range; expected a finite " + type +
                                   " or \"inf\", \"-inf\"");
            return false;
        }
        fail(v.loc.column, std::string("argument ") + quoted(v) + " is not a number; expected a " + type +
                               " (a JSON number, or \"inf\", \"-inf\", \"nan\")");
        return false;
    }

    bool enum_value(const json::Value& v, std::int64_t& out) {
        if (v.is(json::Type::String)) {
            const auto& names = names_to_values();
            auto it = names.find(v.text);
            if (it != names.end()) {
                out = it->second;
                return true;
            }
            fail(v.loc.column, "unknown GL enum " + quoted(v) +
                                   "; expected a GL enum name the stream format knows (docs/calls.md, \"Enums\"), "
                                   "e.g. \"GL_LIGHT0\", or the value as an integer");
            return false;
        }
        return integer(v, 0, 0xFFFFFFFF, out, "enum");
    }

    bool bitfield_value(CallId call, const json::Value& v, std::int64_t& out) {
        if (!v.is(json::Type::String)) return integer(v, 0, 0xFFFFFFFF, out, "bitfield");
        out = 0;
        std::size_t at = 0;
        const auto& names = names_to_values();
        while (true) {
            std::size_t bar = v.text.find('|', at);
            std::string part = v.text.substr(at, bar == std::string::npos ? std::string::npos : bar - at);
            bool found = false;
            for (const auto& b : bits_of(call))
                if (part == b.name) {
                    out |= b.value;
                    found = true;
                }
            (void)names;
            if (!found) {
                std::string known;
                for (const auto& b : bits_of(call)) known += std::string(known.empty() ? "" : ", ") + b.name;
                fail(v.loc.column + 1 + static_cast<int>(at),
                     "unknown bit \"" + part + "\" in " + quoted(v) + "; expected " + known + " joined by '|'");
                return false;
            }
            if (bar == std::string::npos) return true;
            at = bar + 1;
        }
    }

    // How many floats a pointer argument must hold for this call and parameter name; 0: unknown pname, any count up
    // to `max` (an illegal call, which GL rejects without reading them).
    static std::size_t float_count(CallId call, std::int64_t pname, std::size_t& max) {
        max = 4;
        switch (call) {
        case CallId::LoadMatrixf:
        case CallId::MultMatrixf: max = 16; return 16;
        case CallId::Lightfv:
            switch (pname) {
            case GL_AMBIENT: case GL_DIFFUSE: case GL_SPECULAR: case GL_POSITION: return 4;
            case GL_SPOT_DIRECTION: return 3;
            case GL_SPOT_EXPONENT: case GL_SPOT_CUTOFF: case GL_CONSTANT_ATTENUATION: case GL_LINEAR_ATTENUATION:
            case GL_QUADRATIC_ATTENUATION: return 1;
            default: return 0;
            }
        case CallId::Materialfv:
            switch (pname) {
            case GL_AMBIENT: case GL_DIFFUSE: case GL_SPECULAR: case GL_EMISSION: case GL_AMBIENT_AND_DIFFUSE: return 4;
            case GL_COLOR_INDEXES: return 3;
            case GL_SHININESS: return 1;
            default: return 0;
            }
        case CallId::LightModelfv:
            switch (pname) {
            case GL_LIGHT_MODEL_AMBIENT: return 4;
            case GL_LIGHT_MODEL_LOCAL_VIEWER: case GL_LIGHT_MODEL_TWO_SIDE: case GL_LIGHT_MODEL_COLOR_CONTROL: return 1;
            default: return 0;
            }
        // Issue 17: fog.
        case CallId::Fogfv:
            switch (pname) {
            case GL_FOG_COLOR: return 4;
            case GL_FOG_MODE: case GL_FOG_DENSITY: case GL_FOG_START: case GL_FOG_END: case GL_FOG_INDEX:
            case GL_FOG_COORD_SRC: return 1;
            default: return 0;
            }
        // Issue 19: texturing.
        case CallId::TexParameterfv:
            switch (pname) {
            case GL_TEXTURE_BORDER_COLOR: return 4;
            case GL_TEXTURE_MIN_FILTER: case GL_TEXTURE_MAG_FILTER: case GL_TEXTURE_WRAP_S: case GL_TEXTURE_WRAP_T:
            case GL_TEXTURE_MIN_LOD: case GL_TEXTURE_MAX_LOD: case GL_TEXTURE_BASE_LEVEL: case GL_TEXTURE_MAX_LEVEL:
            case GL_TEXTURE_LOD_BIAS: case GL_TEXTURE_PRIORITY: case GL_GENERATE_MIPMAP: return 1;
            default: return 0;
            }
        case CallId::TexEnvfv:
            switch (pname) {
            case GL_TEXTURE_ENV_COLOR: return 4;
            case GL_TEXTURE_ENV_MODE: case GL_TEXTURE_LOD_BIAS: return 1;
            default: return 0;
            }
        case CallId::TexGenfv:
            switch (pname) {
            case GL_OBJECT_PLANE: case GL_EYE_PLANE: return 4;
            case GL_TEXTURE_GEN_MODE: return 1;
            default: return 0;
            }
        default: return 0;
        }
    }

    bool arg(const CallInfo& info, std::size_t index, const json::Value& v, const std::vector<Arg>& before, Arg& out) {
        const Param param = info.params[index];
        std::int64_t i = 0;
        switch (param) {
        case Param::Enum:
            if (!enum_value(v, i)) return false;
            out = i;
            return true;
        case Param::Bitfield:
            if (!bitfield_value(info.id, v, i)) return false;
            out = i;
            return true;
        case Param::Int:
            if (v.is(json::Type::String)) { // a GL enum's name passed through a GLint
                if (!enum_value(v, i)) return false;
            } else if (!integer(v, std::numeric_limits<GLint>::min(), std::numeric_limits<GLint>::max(), i, "GLint")) {
                return false;
            }
            out = i;
            return true;
        case Param::UInt:
        case Param::Object:
        case Param::Texture:
            if (!integer(v, 0, 0xFFFFFFFF, i,
                         param == Param::Object ? "object name" : param == Param::Texture ? "texture name" : "GLuint"))
                return false;
            out = i;
            return true;
        case Param::Textures: { // issue 19: n names, none for a negative n (GL raises GL_INVALID_VALUE)
            const std::int64_t n = std::get<std::int64_t>(before[0]);
            if (n > kMaxTextureNames) {
                fail(v.loc.column - 2 - static_cast<int>(std::to_string(n).size()),
                     std::string(info.name) + " n " + std::to_string(n) + " is more names than a stream holds; expected "
                                              "at most " + std::to_string(kMaxTextureNames));
                return false;
            }
            const std::size_t want = n > 0 ? static_cast<std::size_t>(n) : 0;
            if (!v.is(json::Type::Array) || v.items.size() != want) {
                fail(v.loc.column, std::string(info.name) + " takes " + std::to_string(want) + " texture name" +
                                       (want == 1 ? "" : "s") + " for n " + std::to_string(n) + ", not " +
                                       (v.is(json::Type::Array) ? std::to_string(v.items.size()) : quoted(v)) +
                                       "; expected an array of " + std::to_string(want));
                return false;
            }
            std::vector<std::int64_t> names(want);
            for (std::size_t k = 0; k < want; ++k)
                if (!integer(v.items[k], 0, 0xFFFFFFFF, names[k], "texture name")) return false;
            out = std::move(names);
            return true;
        }
        case Param::Pixels: { // issue 19: the bytes GL reads at the stream's GL_UNPACK_ALIGNMENT, or null
            if (v.is(json::Type::Null)) {
                out = std::monostate{};
                return true;
            }
            const bool sub = info.id == CallId::TexSubImage2D;
            const auto n = [&](std::size_t k) { return std::get<std::int64_t>(before[k]); };
            const std::int64_t width = n(sub ? 4 : 3), height = n(sub ? 5 : 4), format = n(6), type = n(7);
            if (type != GL_UNSIGNED_BYTE) {
                fail(v.loc.column, std::string(info.name) + " pixels of type " + enum_text(info.id, type) +
                                       (enum_name(type).empty() ? std::to_string(type) : std::string()) +
                                       " are not held by a stream; expected null (a stream holds GL_UNSIGNED_BYTE "
                                       "texels only)");
                return false;
            }
            const std::size_t want = texel_bytes(width, height, format, unpack_alignment_);
            if (want > kMaxTexelBytes) {
                fail(v.loc.column, std::string(info.name) + " of " + std::to_string(width) + "x" +
                                       std::to_string(height) + " reads " + std::to_string(want) +
                                       " bytes, more than a stream holds; expected at most " +
                                       std::to_string(kMaxTexelBytes) + " (4096x4096 GL_RGBA)");
                return false;
            }
            if (!v.is(json::Type::Array) || v.items.size() != want) {
                const std::string name = enum_name(format);
                fail(v.loc.column,
                     std::string(info.name) + " pixels hold " +
                         (v.is(json::Type::Array) ? std::to_string(v.items.size()) + " bytes" : quoted(v)) +
                         ", not the " + std::to_string(want) + " GL reads for " + std::to_string(width) + "x" +
                         std::to_string(height) + " " + (name.empty() ? std::to_string(format) : name) +
                         " GL_UNSIGNED_BYTE at GL_UNPACK_ALIGNMENT " + std::to_string(unpack_alignment_) +
                         "; expected an array of " + std::to_string(want) + " integers 0..255, or null");
                return false;
            }
            std::vector<std::uint8_t> bytes(want);
            for (std::size_t k = 0; k < want; ++k) {
                const json::Value& b = v.items[k];
                // The common case without the general reader: one to three digits.
                if (b.is(json::Type::Number) && !b.text.empty() && b.text.size() <= 3 &&
                    std::all_of(b.text.begin(), b.text.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
                    (b.text.size() == 1 || b.text[0] != '0')) {
                    const int x = std::stoi(b.text);
                    if (x <= 255) {
                        bytes[k] = static_cast<std::uint8_t>(x);
                        continue;
                    }
                }
                if (!integer(b, 0, 255, i, "GLubyte")) return false;
                bytes[k] = static_cast<std::uint8_t>(i);
            }
            out = std::move(bytes);
            return true;
        }
        case Param::Float: {
            float f = 0;
            if (!real(v, f, "GLfloat")) return false;
            out = f;
            return true;
        }
        case Param::Double: {
            double d = 0;
            if (!real(v, d, "GLdouble")) return false;
            out = d;
            return true;
        }
        case Param::Floats: {
            if (!v.is(json::Type::Array)) {
                fail(v.loc.column, "argument " + quoted(v) + " is not an array; expected an array of floats (" +
                                       std::string(info.name) + " takes a pointer)");
                return false;
            }
            std::size_t max = 4;
            const std::int64_t pname = index > 0 && std::holds_alternative<std::int64_t>(before[index - 1])
                                           ? std::get<std::int64_t>(before[index - 1])
                                           : 0;
            std::size_t want = float_count(info.id, pname, max);
            if (info.id == CallId::Map2f) { // evaluators: the points the strides and orders reach
                const auto n = [&](std::size_t k) { return std::get<std::int64_t>(before[k]); };
                want = map2_point_floats(n(0), n(3), n(4), n(7), n(8));
                max = want ? want : 30 * 30 * 4;
            }
            if ((want && v.items.size() != want) || v.items.size() > max) {
                fail(v.loc.column,
                     std::string(info.name) + " " + (index > 0 ? enum_text(info.id, pname) + " " : std::string()) +
                         "takes " + std::to_string(want ? want : max) + " floats" + (want ? "" : " at most") +
                         ", not " + std::to_string(v.items.size()) + "; expected an array of " +
                         std::to_string(want ? want : max));
                return false;
            }
            std::vector<float> floats(v.items.size());
            for (std::size_t k = 0; k < floats.size(); ++k)
                if (!real(v.items[k], floats[k], "GLfloat")) return false;
            out = std::move(floats);
            return true;
        }
        case Param::Strings: {
            std::vector<std::string> strings;
            if (v.is(json::Type::Array))
                for (const auto& s : v.items) {
                    if (!s.is(json::Type::String)) break;
                    strings.push_back(s.text);
                }
            if (!v.is(json::Type::Array) || strings.size() != v.items.size()) {
                fail(v.loc.column, "argument " + quoted(v) + " is not an array of strings; expected one (" +
                                       std::string(info.name) + " takes const char* const*)");
                return false;
            }
            out = std::move(strings);
            return true;
        }
        case Param::IntsOrNull: {
            if (v.is(json::Type::Null)) {
                out = std::monostate{};
                return true;
            }
            if (!v.is(json::Type::Array)) {
                fail(v.loc.column, "argument " + quoted(v) + " is neither null nor an array; expected null or an "
                                                             "array of integers");
                return false;
            }
            std::vector<std::int64_t> ints(v.items.size());
            for (std::size_t k = 0; k < ints.size(); ++k)
                if (!integer(v.items[k], std::numeric_limits<GLint>::min(), std::numeric_limits<GLint>::max(),
                             ints[k], "GLint"))
                    return false;
            out = std::move(ints);
            return true;
        }
        case Param::Doubles: { // issue 17: glClipPlane's equation, exactly 4
            if (!v.is(json::Type::Array) || v.items.size() != 4) {
                fail(v.loc.column, "argument " + quoted(v) + " is not an array of 4 doubles; expected one (" +
                                       std::string(info.name) + " takes const GLdouble[4])");
                return false;
            }
            std::vector<double> doubles(4);
            for (std::size_t k = 0; k < 4; ++k)
                if (!real(v.items[k], doubles[k], "GLdouble")) return false;
            out = std::move(doubles);
            return true;
        }
        case Param::Bytes: { // issue 17: glPolygonStipple's pattern (exactly 128), glBitmap's rows (at most 4096)
            const bool stipple = std::string_view(info.name) == "glPolygonStipple";
            if (!v.is(json::Type::Array) || (stipple ? v.items.size() != 128 : v.items.size() > 4096)) {
                fail(v.loc.column, "argument " + quoted(v) +
                                       (stipple ? " is not an array of 128 integers 0..255; expected one ("
                                                : " is not an array of at most 4096 bytes; expected one (") +
                                       std::string(info.name) +
                                       (stipple ? " takes const GLubyte[128])" : " takes const GLubyte*)"));
                return false;
            }
            std::vector<std::int64_t> bytes(v.items.size());
            for (std::size_t k = 0; k < bytes.size(); ++k)
                if (!integer(v.items[k], 0, 255, bytes[k], "GLubyte")) return false;
            out = std::move(bytes);
            return true;
        }
        }
        return false;
    }

    // Keys other than `allowed` are an error: a misspelt key must not be read as absent.
    bool only_keys(const json::Value& v, std::initializer_list<std::string_view> allowed, const char* what) {
        for (std::size_t k = 0; k < v.keys.size(); ++k) {
            bool known = false;
            for (auto a : allowed) known = known || v.keys[k] == a;
            if (!known) {
                std::string list;
                for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
                fail(v.key_locs[k].column, "unknown key \"" + v.keys[k] + "\" in " + what + "; expected " + list);
                return false;
            }
        }
        return true;
    }

    void read_header(const json::Value& v, Header& h) {
        const json::Value* format = v.find("format");
        if (!format || !format->is(json::Type::String) || format->text != kFormatName) {
            fail(format ? format->loc.column : v.loc.column,
                 std::string("the first line is not a call stream's header") +
                     (format ? " (format " + quoted(*format) + ")" : std::string(" (no \"format\")")) +
                     "; expected {\"format\":\"ffconform-calls\",\"version\":1,...}");
            return;
        }
        if (!only_keys(v, {"format", "version", "width", "height", "context", "case", "scene", "tool"}, "the header"))
            return;
        std::int64_t n = 0;
        const json::Value* version = v.find("version");
        if (!version) return fail(v.loc.column, "the header has no \"version\"; expected \"version\":1");
        if (!integer(*version, 1, std::numeric_limits<int>::max(), n, "version")) return;
        if (n != kFormatVersion)
            return fail(version->loc.column, "version " + version->text + " is newer than this reader's " +
                                                 std::to_string(kFormatVersion) +
                                                 "; expected version 1 (a newer ffconform reads it)");
        for (auto [key, out] : {std::pair<const char*, int*>{"width", &h.width}, {"height", &h.height}}) {
            const json::Value* x = v.find(key);
            if (!x) return fail(v.loc.column, std::string("the header has no \"") + key + "\"; expected the frame's size");
            if (!integer(*x, 1, 4096, n, key)) return; // a scene's limit (its "size")
            *out = static_cast<int>(n);
        }
        const json::Value* context = v.find("context");
        if (!context || !context->is(json::Type::Object))
            return fail(context ? context->loc.column : v.loc.column,
                        "the header has no \"context\" object; expected \"context\":{\"gl\":\"1.2\",\"color\":"
                        "\"GL_RGBA\",\"type\":\"GL_UNSIGNED_BYTE\",\"depth_bits\":24,\"stencil_bits\":8}");
        if (!only_keys(*context, {"gl", "color", "type", "depth_bits", "stencil_bits"}, "\"context\"")) return;
        if (const json::Value* gl = context->find("gl")) {
            if (!gl->is(json::Type::String) || (gl->text != "1.2" && gl->text != "2.0"))
                return fail(gl->loc.column, "GL version " + quoted(*gl) + " is not one a stream needs; expected "
                                                                         "\"1.2\" or \"2.0\"");
            h.gl_version = gl->text;
        }
        for (auto [key, want] : {std::pair<const char*, const char*>{"color", "GL_RGBA"}, {"type", "GL_UNSIGNED_BYTE"}})
            if (const json::Value* x = context->find(key); x && !(x->is(json::Type::String) && x->text == want))
                return fail(x->loc.column, std::string("context ") + key + " " + quoted(*x) + " is not supported; expected \"" +
                                               want + "\"");
        for (auto [key, out] : {std::pair<const char*, int*>{"depth_bits", &h.depth_bits}, {"stencil_bits", &h.stencil_bits}})
            if (const json::Value* x = context->find(key)) {
                if (!integer(*x, 0, 32, n, key)) return;
                *out = static_cast<int>(n);
            }
        for (auto [key, out] : {std::pair<const char*, std::string*>{"case", &h.case_id}, {"scene", &h.scene},
                                {"tool", &h.tool_version}})
            if (const json::Value* x = v.find(key); x && !x->is(json::Type::Null)) {
                if (!x->is(json::Type::String))
                    return fail(x->loc.column, std::string("\"") + key + "\" is " + json::describe(x->type) +
                                                   "; expected a string or null");
                *out = x->text;
            }
    }

    void read_end(const json::Value& v) {
        if (!only_keys(v, {"end"}, "the end of frame")) return;
        const json::Value* end = v.find("end");
        if (!end->is(json::Type::String) || end->text != "frame")
            fail(end->loc.column, "\"end\" is " + quoted(*end) + "; expected {\"end\":\"frame\"}");
    }

    std::optional<Call> read_call(const json::Value& v) {
        if (!only_keys(v, {"call", "args", "ret"}, "a call")) return std::nullopt;
        const json::Value* name = v.find("call");
        if (!name || !name->is(json::Type::String)) {
            fail(name ? name->loc.column : v.loc.column,
                 "a line without a \"call\" name; expected {\"call\":\"glEnable\",\"args\":[...]} or {\"end\":\"frame\"}");
            return std::nullopt;
        }
        const CallInfo* info = find_call(name->text);
        if (!info) {
            fail(name->loc.column, "unknown call " + quoted(*name) + "; expected a GL call of ffconform-calls/" +
                                       std::to_string(kFormatVersion) +
                                       " (docs/calls.md, \"Calls\"): a reader issues no call it does not know");
            return std::nullopt;
        }
        Call call;
        call.id = info->id;
        call.line = line_;
        call.args.reserve(info->params.size());
        const json::Value* args = v.find("args");
        if (!args || !args->is(json::Type::Array)) {
            fail(args ? args->loc.column : v.loc.column,
                 std::string(info->name) + " has no \"args\" array; expected \"args\":[...] (empty for none)");
            return std::nullopt;
        }
        if (args->items.size() != info->params.size()) {
            fail(args->loc.column, std::string(info->name) + " takes " + std::to_string(info->params.size()) +
                                       " argument" + (info->params.size() == 1 ? "" : "s") + ", not " +
                                       std::to_string(args->items.size()) + "; expected " +
                                       std::to_string(info->params.size()));
            return std::nullopt;
        }
        for (std::size_t k = 0; k < args->items.size(); ++k) {
            Arg a;
            if (!arg(*info, k, args->items[k], call.args, a)) return std::nullopt;
            call.args.push_back(std::move(a));
        }
        // Issue 19: the unpack alignment the texel counts of later calls are checked at (GL takes 1, 2, 4 and 8).
        if (info->id == CallId::PixelStorei && std::get<std::int64_t>(call.args[0]) == GL_UNPACK_ALIGNMENT) {
            const auto a = std::get<std::int64_t>(call.args[1]);
            if (a == 1 || a == 2 || a == 4 || a == 8) unpack_alignment_ = static_cast<int>(a);
        }
        if (info->id == CallId::ShaderSource) {
            const auto count = std::get<std::int64_t>(call.args[1]);
            const auto& strings = std::get<std::vector<std::string>>(call.args[2]);
            const auto* lengths = std::get_if<std::vector<std::int64_t>>(&call.args[3]);
            if (count >= 0 && (static_cast<std::size_t>(count) != strings.size() ||
                               (lengths && lengths->size() != strings.size()))) {
                fail(args->items[1].loc.column,
                     "glShaderSource count " + std::to_string(count) + " does not match its " +
                         std::to_string(strings.size()) + " strings" + (lengths ? " and lengths" : "") +
                         "; expected as many strings (and lengths) as the count");
                return std::nullopt;
            }
            if (lengths)
                for (std::size_t k = 0; k < lengths->size(); ++k)
                    if ((*lengths)[k] > static_cast<std::int64_t>(strings[k].size())) {
                        fail(args->items[3].loc.column, "glShaderSource length " + std::to_string((*lengths)[k]) +
                                                            " is longer than its string; expected at most " +
                                                            std::to_string(strings[k].size()));
                        return std::nullopt;
                    }
        }
        const json::Value* ret = v.find("ret");
        if (info->returns_object && !ret) {
            fail(v.loc.column, std::string(info->name) + " has no \"ret\"; expected the object name it returned, "
                                                         "which later calls use");
            return std::nullopt;
        }
        if (!info->returns_object && ret) {
            fail(ret->loc.column, std::string(info->name) + " returns nothing; expected no \"ret\"");
            return std::nullopt;
        }
        if (ret) {
            std::int64_t r = 0;
            if (!integer(*ret, 0, 0xFFFFFFFF, r, "ret")) return std::nullopt;
            call.ret = static_cast<std::uint32_t>(r);
        }
        return call;
    }

    std::string_view text_;
    std::string origin_;
    int line_ = 0;
    std::string error_;
    int unpack_alignment_ = 4; // issue 19: GL_UNPACK_ALIGNMENT as the stream's calls so far set it
};

} // namespace

std::size_t map2_point_floats(std::int64_t target, std::int64_t ustride, std::int64_t uorder, std::int64_t vstride,
                              std::int64_t vorder) {
    int k = 0;
    switch (target) {
    case GL_MAP2_VERTEX_3: case GL_MAP2_NORMAL: case GL_MAP2_TEXTURE_COORD_3: k = 3; break;
    case GL_MAP2_VERTEX_4: case GL_MAP2_COLOR_4: case GL_MAP2_TEXTURE_COORD_4: k = 4; break;
    case GL_MAP2_TEXTURE_COORD_2: k = 2; break;
    case GL_MAP2_INDEX: case GL_MAP2_TEXTURE_COORD_1: k = 1; break;
    default: return 0;
    }
    if (uorder < 1 || uorder > 30 || vorder < 1 || vorder > 30 || ustride < k || vstride < k) return 0;
    return static_cast<std::size_t>((uorder - 1) * ustride + (vorder - 1) * vstride + k);
}

std::size_t texel_bytes(std::int64_t width, std::int64_t height, std::int64_t format, std::int64_t alignment) {
    int components = 0;
    switch (format) {
    case GL_RED: case GL_GREEN: case GL_BLUE: case GL_ALPHA: case GL_LUMINANCE: case GL_INTENSITY:
    case GL_DEPTH_COMPONENT: components = 1; break;
    case GL_LUMINANCE_ALPHA: case GL_RG: components = 2; break;
    case GL_RGB: case GL_BGR: components = 3; break;
    case GL_RGBA: case GL_BGRA: case GL_ABGR_EXT: components = 4; break;
    default: return 0;
    }
    if (width <= 0 || height <= 0 || alignment <= 0 || width > (1 << 16) || height > (1 << 16)) return 0;
    // Every row but the last padded to the alignment: GL starts each row on a multiple of it and reads no further
    // than the last row's texels (OpenGL 2.1, "Unpacking").
    const std::int64_t row = width * components, a = alignment;
    return static_cast<std::size_t>((row + a - 1) / a * a * (height - 1) + row);
}

const CallInfo& call_info(CallId id) { return infos()[static_cast<std::size_t>(id)]; }

const CallInfo* find_call(std::string_view name) {
    for (const auto& info : infos())
        if (name == info.name) return &info;
    return nullptr;
}

std::string enum_name(std::int64_t value) {
    for (const auto& e : kEnums)
        if (e.value == value) return e.name;
    return {};
}

std::string float_text(float v) {
    std::string t = real_text(v);
    return t[0] == '"' ? t.substr(1, t.size() - 2) : t;
}

std::string double_text(double v) {
    std::string t = real_text(v);
    return t[0] == '"' ? t.substr(1, t.size() - 2) : t;
}

std::string write_call(const Call& call) {
    const CallInfo& info = call_info(call.id);
    std::string out = "{\"call\":\"";
    out += info.name;
    out += "\",\"args\":[";
    for (std::size_t k = 0; k < call.args.size(); ++k) {
        if (k) out += ',';
        put_arg(out, call, k, k < info.params.size() ? info.params[k] : Param::Int, call.args[k]);
    }
    out += ']';
    if (call.ret) out += ",\"ret\":" + std::to_string(*call.ret);
    out += '}';
    return out;
}

std::string write_stream(const Stream& stream) {
    std::string out = header_text(stream.header) + '\n';
    for (const Call& call : stream.calls) out += write_call(call) + '\n';
    out += "{\"end\":\"frame\"}\n";
    return out;
}

Result<Stream> parse_stream(std::string_view text, const std::string& origin) {
    return StreamParser(text, origin).parse();
}

std::string gl_error_name(GLenum error) {
    switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case kErrorNotChecked: return "not checked";
    default: {
        char text[32];
        std::snprintf(text, sizeof text, "GL error 0x%04X", error);
        return text;
    }
    }
}

} // namespace ffc::calls
