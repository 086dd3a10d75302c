// Reading and writing frames as image files (any format OpenImageIO knows: PNG, EXR, TIFF, ...).
#pragma once

#include "ffconform/error.h"
#include "ffconform/image.h"

#include <string>

namespace ffc {

// Writes RGBA8 (PNG and other 8-bit formats) or float RGBA when the format holds floats and the
// frame has float data (EXR, TIFF with ".exr"/".tif"); flips to top-down. Temporary name, then rename.
Status write_image(const Image& image, const std::string& path);

// Reads an image file into a frame (bottom-up rows; 1-4 channels expanded to RGBA, alpha 1 when
// missing; rgba8 always filled; rgba_float filled when the file holds float or half data;
// coverage left empty). Errors name the file and what is wrong with it.
Result<Image> read_image(const std::string& path);

} // namespace ffc
