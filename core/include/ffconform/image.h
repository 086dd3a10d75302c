// A rendered frame as a backend hands it to the comparator.
#pragma once

#include <cstdint>
#include <vector>

namespace ffc {

// One frame. Rows are bottom-up (GL's order: row 0 is the bottom of the picture); image files are
// written top-down, so writers flip. Pixel (x, y) channel c lives at index (y * width + x) * 4 + c.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba8;   // RGBA, 8 bits per channel, width*height*4; always present
    std::vector<float> rgba_float;     // RGBA float readback (unclamped fragments), same layout; may be empty
    std::vector<std::uint8_t> coverage; // 1 where a fragment was written (stencil), else 0; may be empty
                                        // (empty = coverage unknown, every pixel counts as covered)

    bool empty() const { return width == 0 || height == 0; }
    std::size_t pixel_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

} // namespace ffc
