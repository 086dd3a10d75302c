// Internal helpers shared by the writers: file-name extensions and the temp-name-then-rename rule.
#pragma once

#include "ffconform/error.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ffc::detail {

// Lower-case extension without the dot ("png"), or "" when the name has none.
std::string lower_extension(const std::string& path);

// The temporary name a writer uses before renaming: `path + ".tmp-<pid>.<ext>"`, so that
// OpenImageIO still chooses the format from the extension.
std::string temp_name_for(const std::string& path);

// Writes `channels`-channel pixels, top-down rows, as 8-bit (`float_pixels` empty) or float, to a
// temporary name and renames it onto `path`. Errors name the file and OpenImageIO's reason.
Status write_pixels(const std::string& path, int width, int height, int channels,
                    const std::vector<std::uint8_t>& u8_pixels, const std::vector<float>& float_pixels);

} // namespace ffc::detail
