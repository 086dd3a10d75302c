#include "image_files.h"

#include "ffconform/install_layout.h"

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace ffc::detail {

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

const ImageCodec* image_codec(std::string& why_not) {
    if (ffconform_builtin_image_codec) return ffconform_builtin_image_codec();
    // Opened once, on the first file read or written, and kept for the life of the process.
    static const auto loaded = []() -> std::pair<const ImageCodec*, std::string> {
        const std::string path = image_codec_path();
        if (path.empty()) {
            return {nullptr, "cannot find ffconform's private folder (lib/ffconform) from the executable; set "
                             "FFCONFORM_IMAGE_CODEC to the image codec, libffconform_images.so"};
        }
        void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!module) {
            return {nullptr, std::string("cannot load the image codec: ") + ::dlerror() +
                                 "; reinstall ffconform, or set FFCONFORM_IMAGE_CODEC to its libffconform_images.so"};
        }
        using Entry = const ImageCodec* (*)();
        const auto entry = reinterpret_cast<Entry>(::dlsym(module, "ffconform_image_codec_module"));
        const ImageCodec* codec = entry ? entry() : nullptr;
        if (!codec || codec->version != kImageCodecVersion)
            return {nullptr, "\"" + path + "\" is not this ffconform's image codec (another build's?); reinstall ffconform"};
        return {codec, ""};
    }();
    why_not = loaded.second;
    return loaded.first;
}

Result<const ImageCodec*> codec_for(const std::string& path, const char* action) {
    std::string why_not;
    if (const ImageCodec* codec = image_codec(why_not)) return codec;
    return Error{path + ": error: cannot " + action + " image: " + why_not};
}

Status write_pixels(const std::string& path, int width, int height, int channels,
                    const std::vector<std::uint8_t>& u8_pixels, const std::vector<float>& float_pixels) {
    auto codec = codec_for(path, "write");
    if (!codec) return codec.error();
    const bool as_float = !float_pixels.empty();
    const std::string tmp = temp_name_for(path);
    // The pixels are straight alpha: untagged, OpenImageIO would un-premultiply them for PNG and TIFF (which
    // record it: PNG by definition, TIFF as ExtraSamples = unassociated). OpenEXR has no straight alpha:
    // write_image premultiplies for it, and nothing is tagged.
    const std::string reason =
        (*codec)->write(tmp, width, height, channels, lower_extension(path) != "exr",
                        as_float ? nullptr : u8_pixels.data(), as_float ? float_pixels.data() : nullptr);
    if (!reason.empty()) {
        std::remove(tmp.c_str());
        return Error{path + ": error: cannot write image: " + reason};
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        return Error{path + ": error: cannot write image: cannot rename the temporary file \"" + tmp + "\" onto it"};
    }
    return Ok{};
}

} // namespace ffc::detail
