// The colour buffer a program gave OSMesaMakeCurrent, read as RGBA8.
#pragma once

#include "ffconform/error.h"

#include <GL/gl.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ffcap {

// What OSMesaMakeCurrent and OSMesaPixelStore said about the buffer.
struct Binding {
    const void* buffer = nullptr;
    GLenum format = 0; // the context's OSMESA_RGBA, OSMESA_BGRA, ...
    GLenum type =
        0; // OSMesaMakeCurrent's GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, GL_FLOAT, GL_UNSIGNED_SHORT_5_6_5
    int width = 0, height = 0;
    int row_length = 0; // OSMESA_ROW_LENGTH in pixels; 0: the width
    bool y_up = true;   // OSMESA_Y_UP: row 0 of the buffer is the bottom one
};

// The buffer's width * height pixels as RGBA8, the bottom row first, converted as Mesa's own
// glReadPixels(GL_RGBA, GL_UNSIGNED_BYTE) converts them (docs/capture.md, "Buffers"); alpha 255 where the
// format has none. An Error naming the format and type for a combination that is not read back.
ffc::Result<std::vector<std::uint8_t>> read_rgba8(const Binding& binding);

// "OSMESA_RGBA", "GL_UNSIGNED_BYTE"; "0x1234" for another value.
std::string format_name(GLenum format);
std::string type_name(GLenum type);

} // namespace ffcap
