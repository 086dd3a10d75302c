#include "pixels.h"

#include <GL/osmesa.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace ffcap {
namespace {

// Where R, G, B and A sit among a pixel's components (-1: the format has no alpha).
struct Layout {
    int components;
    int r, g, b, a;
};

bool layout_of(GLenum format, Layout& out) {
    switch (format) {
    case OSMESA_RGBA:
        out = {4, 0, 1, 2, 3};
        return true;
    case OSMESA_BGRA:
        out = {4, 2, 1, 0, 3};
        return true;
    case OSMESA_ARGB:
        out = {4, 1, 2, 3, 0};
        return true;
    case OSMESA_RGB:
        out = {3, 0, 1, 2, -1};
        return true;
    case OSMESA_BGR:
        out = {3, 2, 1, 0, -1};
        return true;
    default:
        return false;
    }
}

// Component conversions to unorm8, as Mesa's readback (glReadPixels to GL_UNSIGNED_BYTE) does them; each is
// checked against Mesa by tests/capture (the "formats" case).
std::uint8_t from_ubyte(const unsigned char* p) {
    return *p;
}
// A 16-bit unorm narrowed to 8 bits: round(v * 255 / 65535), computed exactly in integers.
std::uint8_t from_ushort(const unsigned char* p) {
    std::uint16_t v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<std::uint8_t>((v * 255u + 32767u) / 65535u);
}
// A float clamped to [0, 1] (NaN reads as 0) and rounded to nearest: round(clamp(f) * 255).
std::uint8_t from_float(const unsigned char* p) {
    float f;
    std::memcpy(&f, p, sizeof f);
    if (!(f > 0.0f)) return 0;
    if (f >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::lrintf(f * 255.0f));
}
// A 5- or 6-bit field widened to 8 bits by repeating its top bits below it, as Mesa's unpacking of
// B5G6R5_UNORM does (6 bits 13 -> 52, where round(13 * 255 / 63) would be 53).
std::uint8_t widen(unsigned v, unsigned bits) {
    return static_cast<std::uint8_t>((v << (8 - bits)) | (v >> (2 * bits - 8)));
}

} // namespace

std::string format_name(GLenum format) {
    switch (format) {
    case OSMESA_COLOR_INDEX:
        return "OSMESA_COLOR_INDEX";
    case OSMESA_RGBA:
        return "OSMESA_RGBA";
    case OSMESA_BGRA:
        return "OSMESA_BGRA";
    case OSMESA_ARGB:
        return "OSMESA_ARGB";
    case OSMESA_RGB:
        return "OSMESA_RGB";
    case OSMESA_BGR:
        return "OSMESA_BGR";
    case OSMESA_RGB_565:
        return "OSMESA_RGB_565";
    default:
        break;
    }
    char text[16];
    std::snprintf(text, sizeof text, "0x%04x", static_cast<unsigned>(format));
    return text;
}

std::string type_name(GLenum type) {
    switch (type) {
    case GL_UNSIGNED_BYTE:
        return "GL_UNSIGNED_BYTE";
    case GL_UNSIGNED_SHORT:
        return "GL_UNSIGNED_SHORT";
    case GL_FLOAT:
        return "GL_FLOAT";
    case GL_UNSIGNED_SHORT_5_6_5:
        return "GL_UNSIGNED_SHORT_5_6_5";
    default:
        break;
    }
    char text[16];
    std::snprintf(text, sizeof text, "0x%04x", static_cast<unsigned>(type));
    return text;
}

ffc::Result<std::vector<std::uint8_t>> read_rgba8(const Binding& b) {
    if (b.buffer == nullptr || b.width <= 0 || b.height <= 0)
        return ffc::Error{"no colour buffer is bound (" + std::to_string(b.width) + "x" +
                          std::to_string(b.height) + ")"};
    const std::size_t width = static_cast<std::size_t>(b.width), height = static_cast<std::size_t>(b.height);
    const std::size_t row_pixels = b.row_length > b.width ? static_cast<std::size_t>(b.row_length) : width;
    std::vector<std::uint8_t> out(width * height * 4);
    const auto* base = static_cast<const unsigned char*>(b.buffer);

    if (b.format == OSMESA_RGB_565 && b.type == GL_UNSIGNED_SHORT_5_6_5) {
        // GL_UNSIGNED_SHORT_5_6_5 with GL_RGB: red in the top five bits, blue in the bottom five.
        for (std::size_t y = 0; y < height; ++y) {
            const std::size_t src_row = b.y_up ? y : height - 1 - y;
            const unsigned char* row = base + src_row * row_pixels * 2;
            std::uint8_t* dst = out.data() + y * width * 4;
            for (std::size_t x = 0; x < width; ++x) {
                std::uint16_t v;
                std::memcpy(&v, row + x * 2, sizeof v);
                dst[x * 4 + 0] = widen(v >> 11, 5);
                dst[x * 4 + 1] = widen((v >> 5) & 63u, 6);
                dst[x * 4 + 2] = widen(v & 31u, 5);
                dst[x * 4 + 3] = 255;
            }
        }
        return out;
    }

    Layout layout{};
    std::size_t component_bytes = 0;
    std::uint8_t (*convert)(const unsigned char*) = nullptr;
    switch (b.type) {
    case GL_UNSIGNED_BYTE:
        component_bytes = 1;
        convert = from_ubyte;
        break;
    case GL_UNSIGNED_SHORT:
        component_bytes = 2;
        convert = from_ushort;
        break;
    case GL_FLOAT:
        component_bytes = 4;
        convert = from_float;
        break;
    default:
        break;
    }
    if (!layout_of(b.format, layout) || convert == nullptr)
        return ffc::Error{
            "the colour buffer's format " + format_name(b.format) + " with type " + type_name(b.type) +
            " is not read back (the layer reads OSMESA_RGBA, OSMESA_BGRA, OSMESA_ARGB, OSMESA_RGB and "
            "OSMESA_BGR with GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT or GL_FLOAT, and OSMESA_RGB_565 with "
            "GL_UNSIGNED_SHORT_5_6_5)"};
    const std::size_t pixel_bytes = static_cast<std::size_t>(layout.components) * component_bytes;
    for (std::size_t y = 0; y < height; ++y) {
        const std::size_t src_row = b.y_up ? y : height - 1 - y;
        const unsigned char* row = base + src_row * row_pixels * pixel_bytes;
        std::uint8_t* dst = out.data() + y * width * 4;
        for (std::size_t x = 0; x < width; ++x) {
            const unsigned char* px = row + x * pixel_bytes;
            dst[x * 4 + 0] = convert(px + static_cast<std::size_t>(layout.r) * component_bytes);
            dst[x * 4 + 1] = convert(px + static_cast<std::size_t>(layout.g) * component_bytes);
            dst[x * 4 + 2] = convert(px + static_cast<std::size_t>(layout.b) * component_bytes);
            dst[x * 4 + 3] =
                layout.a < 0 ? 255 : convert(px + static_cast<std::size_t>(layout.a) * component_bytes);
        }
    }
    return out;
}

} // namespace ffcap
