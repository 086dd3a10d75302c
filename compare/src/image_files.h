// Internal helpers shared by the readers and writers: the size limits, file-name extensions, the
// temp-name-then-rename rule, and the codec (image_codec.h) opened with a clear error.
#pragma once

#include "image_codec.h"

#include "ffconform/error.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ffc::detail {

// The largest image the readers take: 2^26 pixels (8192x8192; scenes are at most 4096x4096) and 2^28 values
// (pixels times channels, 16384x16384 grey). A header may claim any size in a few bytes ("P6 100000 100000
// 255"); the readers allocate the pixels before reading them, so a larger claim is an error, not bad_alloc.
inline constexpr long long kMaxImagePixels = 1LL << 26;
inline constexpr long long kMaxImageValues = 1LL << 28;

// "" when a width x height (x depth) image of `channels` channels is within those limits, else why not, as the
// end of a "cannot read image: " message.
std::string oversize_reason(long long width, long long height, long long depth, long long channels);

// Lower-case extension without the dot ("png"), or "" when the name has none.
std::string lower_extension(const std::string& path);

// The temporary name a writer uses before renaming: `path + ".tmp-<pid>.<ext>"`, so that
// OpenImageIO still chooses the format from the extension.
std::string temp_name_for(const std::string& path);

// The codec, or the one-line error of an `action` ("read", "write") on `path` when it cannot be loaded.
Result<const ImageCodec*> codec_for(const std::string& path, const char* action);

// Writes `channels`-channel pixels, top-down rows, as 8-bit (`float_pixels` empty) or float, to a
// temporary name and renames it onto `path`. Errors name the file and OpenImageIO's reason.
Status write_pixels(const std::string& path, int width, int height, int channels,
                    const std::vector<std::uint8_t>& u8_pixels, const std::vector<float>& float_pixels);

} // namespace ffc::detail
