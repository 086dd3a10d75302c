// Frames to and from image files through the image codec (OpenImageIO). Files are top-down; frames bottom-up.
#include "ffconform/image_io.h"

#include "image_files.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace ffc {
namespace {

bool holds_float(const std::string& ext) { return ext == "exr" || ext == "tif" || ext == "tiff"; }
// OpenEXR's alpha is associated (premultiplied), and OpenImageIO reads every EXR that way: it has no
// tag for straight alpha in EXR (oiio:UnassociatedAlpha is not stored). Frames are straight, so an
// EXR gets c * a on the way out and c / a on the way in (docs/diff.md, "Alpha").
bool premultiplied(const std::string& ext) { return ext == "exr"; }
bool lacks_alpha(const std::string& ext) {
    return ext == "ppm" || ext == "pnm" || ext == "jpg" || ext == "jpeg" || ext == "hdr";
}

std::uint8_t u8_from_unit(float v) {
    if (!(v > 0.0f)) return 0; // NaN, negatives
    if (v >= 1.0f) return 255;
    return std::uint8_t(std::lround(double(v) * 255.0));
}

} // namespace

Status write_image(const Image& image, const std::string& path) {
    const std::string ext = detail::lower_extension(path);
    auto codec = detail::codec_for(path, "write");
    if (!codec) return codec.error();
    if (ext.empty() || !(*codec)->can_write_extension(ext)) {
        return Error{path + ": error: cannot write image: " +
                     (ext.empty() ? std::string("the name has no extension")
                                  : "unknown extension \"." + ext + "\"") +
                     "; use .png, .exr, .tif or .ppm"};
    }
    const std::size_t n = image.pixel_count();
    if (image.empty() || image.rgba8.size() != n * 4) {
        return Error{path + ": error: cannot write image: the frame is " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " with " + std::to_string(image.rgba8.size()) +
                     " RGBA8 bytes; expected a non-empty frame with width*height*4 bytes"};
    }
    const int channels = lacks_alpha(ext) ? 3 : 4;
    const bool as_float = holds_float(ext) && image.rgba_float.size() == n * 4;
    std::vector<std::uint8_t> u8;
    std::vector<float> f;
    if (as_float) f.resize(n * std::size_t(channels));
    else u8.resize(n * std::size_t(channels));
    for (int row = 0; row < image.height; ++row) {
        const int y = image.height - 1 - row;
        for (int x = 0; x < image.width; ++x) {
            const std::size_t src = (std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4;
            const std::size_t dst = (std::size_t(row) * std::size_t(image.width) + std::size_t(x)) * std::size_t(channels);
            for (int c = 0; c < channels; ++c) {
                if (as_float) f[dst + std::size_t(c)] = image.rgba_float[src + std::size_t(c)];
                else u8[dst + std::size_t(c)] = image.rgba8[src + std::size_t(c)];
            }
            if (as_float && channels == 4 && premultiplied(ext)) {
                for (int c = 0; c < 3; ++c) f[dst + std::size_t(c)] *= f[dst + 3];
            }
        }
    }
    return detail::write_pixels(path, image.width, image.height, channels, u8, f);
}

Result<Image> read_image(const std::string& path) {
    auto codec = detail::codec_for(path, "read");
    if (!codec) return codec.error();
    // Frames hold straight (unassociated) alpha, as GL's readback does: ask OpenImageIO not to
    // premultiply PNG/TIFF data on the way in (its default would change RGB wherever alpha < 1).
    detail::ReadRequest request;
    request.straight_alpha = true;
    request.accept = [](const detail::ImageHeader& h) -> std::string {
        if (h.width <= 0 || h.height <= 0 || h.channels <= 0 || h.depth > 1) {
            return "it is " + std::to_string(h.width) + "x" + std::to_string(h.height) + "x" + std::to_string(h.depth) +
                   " with " + std::to_string(h.channels) + " channels; expected a 2D image with 1 to 4 or more channels";
        }
        return detail::oversize_reason(h.width, h.height, h.depth, h.channels);
    };
    detail::ImageHeader spec;
    detail::PixelBuffer<std::uint8_t> raw8;
    detail::PixelBuffer<float> rawf;
    if (const std::string why = (*codec)->read(path, request, spec, raw8, rawf); !why.empty()) {
        return Error{path + ": error: cannot read image: " + why};
    }
    const int nch = spec.channels;
    const bool is_float = spec.sample == detail::ImageHeader::Sample::floating;
    const bool is_u8 = spec.sample == detail::ImageHeader::Sample::u8;
    const std::size_t n = std::size_t(spec.width) * std::size_t(spec.height);
    // Back to straight alpha (see premultiplied); where alpha is 0 the colour was lost and stays 0.
    if (premultiplied(detail::lower_extension(path)) && nch >= 4 && !rawf.empty()) {
        for (std::size_t i = 0; i < n; ++i) {
            float* px = &rawf[i * std::size_t(nch)];
            if (px[3] != 0.0f) {
                for (int c = 0; c < 3; ++c) px[c] /= px[3];
            }
        }
    }

    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.rgba8.resize(n * 4);
    if (is_float) img.rgba_float.resize(n * 4);
    // Expansion: 1 channel = grey, 2 = grey + alpha, 3 = RGB, 4+ = RGBA (extra channels dropped).
    auto source_channel = [nch](int c) -> int {
        if (nch == 1) return c < 3 ? 0 : -1;
        if (nch == 2) return c < 3 ? 0 : 1;
        if (nch == 3) return c < 3 ? c : -1;
        return c;
    };
    for (int row = 0; row < img.height; ++row) {
        const int y = img.height - 1 - row;
        for (int x = 0; x < img.width; ++x) {
            const std::size_t src = (std::size_t(row) * std::size_t(img.width) + std::size_t(x)) * std::size_t(nch);
            const std::size_t dst = (std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4;
            for (int c = 0; c < 4; ++c) {
                const int s = source_channel(c);
                if (is_u8) {
                    img.rgba8[dst + std::size_t(c)] = s < 0 ? 255 : raw8[src + std::size_t(s)];
                } else {
                    const float v = s < 0 ? 1.0f : rawf[src + std::size_t(s)];
                    img.rgba8[dst + std::size_t(c)] = u8_from_unit(v);
                    if (is_float) img.rgba_float[dst + std::size_t(c)] = v;
                }
            }
        }
    }
    return img;
}

} // namespace ffc
