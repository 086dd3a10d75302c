// Issue 19: the images of a scene's texture (scene key "texture"): the generated pattern of level 0 and, with
// "mipmaps", each further level, as replay hands them to glTexImage2D (GL_RGBA, GL_UNSIGNED_BYTE).
#pragma once

#include "ffconform/error.h"
#include "ffconform/scene.h"

#include <cstdint>
#include <vector>

namespace ffc {

struct TextureLevelImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba; // width * height texels of 4 bytes, row 0 first (t = 0)
};

// Level 0 of the pattern (scenes/README.md, "texture"): checker cells of the two colours (the cell at (0, 0) the
// first), a gradient from the first colour at texel (0, 0) to the second at the far corner, or noise (each byte of
// each texel from a xorshift generator seeded by `seed`); colours to unorm8 by round(clamp(c, 0, 1) * 255). With
// mipmaps, every level down to 1 x 1, each texel the rounded mean of the 2 x 2 texels of the level above (edge texels
// repeated where that level is 1 wide or high). A file's image (any format OpenImageIO reads: 1 to 4 channels to
// RGBA, alpha 1 where it has none) is level 0 with its bottom row at t = 0; an error names the file where it cannot
// be read or is larger than 16384 texels a side.
Result<std::vector<TextureLevelImage>> texture_levels(const scene::Texture& texture);

} // namespace ffc
