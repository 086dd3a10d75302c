#include "oiio_files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace ffc::detail {

std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    std::string out;
    for (char ch : text) {
        if (ch == '\n') out += "; ";
        else if (ch != '\r') out += ch;
    }
    return out;
}

std::string oversize_reason(long long width, long long height, long long depth, long long channels) {
    // Each factor fits 31 bits (OpenImageIO's ints), so no product of two overflows; the third is checked apart.
    const long long pixels = width * height;
    if (pixels <= kMaxImagePixels && pixels * std::max(depth, 1LL) <= kMaxImagePixels &&
        pixels * std::max(depth, 1LL) * channels <= kMaxImageValues)
        return "";
    return "it claims " + std::to_string(width) + "x" + std::to_string(height) +
           (depth > 1 ? "x" + std::to_string(depth) : std::string()) + " pixels of " + std::to_string(channels) +
           " channels, more than the " + std::to_string(kMaxImagePixels) + " pixels and " +
           std::to_string(kMaxImageValues) + " values ffconform reads; expected an image of at most 8192x8192 pixels";
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string temp_name_for(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    return path + ".tmp-" + std::to_string(::getpid()) + (ext.empty() ? std::string() : ext);
}

Status write_pixels(const std::string& path, int width, int height, int channels,
                    const std::vector<std::uint8_t>& u8_pixels, const std::vector<float>& float_pixels) {
    const bool as_float = !float_pixels.empty();
    const std::string tmp = temp_name_for(path);
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) {
        return Error{path + ": error: cannot write image: " + one_line(OIIO::geterror())};
    }
    OIIO::ImageSpec spec(width, height, channels, as_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (channels == 4) spec.alpha_channel = 3;
    // The pixels are straight alpha: without this OpenImageIO would un-premultiply them for PNG and
    // TIFF (which record it: PNG by definition, TIFF as ExtraSamples = unassociated). OpenEXR has no
    // straight alpha: write_image premultiplies for it, and nothing is tagged.
    if (lower_extension(path) != "exr") spec.attribute("oiio:UnassociatedAlpha", 1);
    if (!out->open(tmp, spec)) {
        return Error{path + ": error: cannot write image: " + one_line(out->geterror())};
    }
    const bool wrote = as_float ? out->write_image(OIIO::TypeDesc::FLOAT, float_pixels.data())
                                : out->write_image(OIIO::TypeDesc::UINT8, u8_pixels.data());
    std::string reason = wrote ? std::string() : one_line(out->geterror());
    if (!out->close() && wrote) {
        reason = one_line(out->geterror());
    }
    out.reset();
    if (!reason.empty() || !wrote) {
        std::remove(tmp.c_str());
        return Error{path + ": error: cannot write image: " + (reason.empty() ? "write failed" : reason)};
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        return Error{path + ": error: cannot write image: cannot rename the temporary file \"" + tmp + "\" onto it"};
    }
    return Ok{};
}

} // namespace ffc::detail
