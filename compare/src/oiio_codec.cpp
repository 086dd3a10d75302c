// The image codec over OpenImageIO (image_codec.h). Compiled twice: as the module libffconform_images.so,
// which exports ffconform_image_codec_module, and into ffconform_images_builtin, which defines
// ffconform_builtin_image_codec for programs that link OpenImageIO themselves.
#include "image_codec.h"

#include <OpenImageIO/imageio.h>

#include <memory>

namespace ffc::detail {
namespace {

// OpenImageIO's error text as one line: it joins the messages of a failed read with newlines ("JPEG error: ...\n
// JPEG error: ..."), and an ffconform error is one line. The lines are joined with "; ", a trailing newline dropped.
std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    std::string out;
    for (char ch : text) {
        if (ch == '\n') out += "; ";
        else if (ch != '\r') out += ch;
    }
    return out;
}

bool can_write_extension(const std::string& extension) {
    const bool known = std::unique_ptr<OIIO::ImageOutput>(OIIO::ImageOutput::create("probe." + extension)) != nullptr;
    if (!known) OIIO::geterror(); // drop OpenImageIO's pending message about the probe
    return known;
}

std::string read(const std::string& path, const ReadRequest& request, ImageHeader& header,
                 PixelBuffer<std::uint8_t>& u8, PixelBuffer<float>& floats) {
    OIIO::ImageSpec config;
    if (request.straight_alpha) config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, request.straight_alpha ? &config : nullptr);
    if (!in) return one_line(OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    header.width = spec.width;
    header.height = spec.height;
    header.depth = spec.depth;
    header.channels = spec.nchannels;
    const auto base = spec.format.basetype;
    header.sample = base == OIIO::TypeDesc::UINT8 ? ImageHeader::Sample::u8
                    : base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::HALF || base == OIIO::TypeDesc::DOUBLE
                        ? ImageHeader::Sample::floating
                        : ImageHeader::Sample::other;
    header.channel_names = spec.channelnames;
    if (request.accept) {
        if (std::string why = request.accept(header); !why.empty()) return why;
    }
    const std::size_t values = std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(std::max(1, spec.depth)) *
                               std::size_t(spec.nchannels);
    bool ok;
    if (header.sample == ImageHeader::Sample::u8) {
        u8.resize(values);
        ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, u8.data());
    } else {
        floats.resize(values);
        ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, floats.data());
    }
    if (!ok) return one_line(in->geterror());
    in->close();
    return "";
}

std::string write(const std::string& path, int width, int height, int channels, bool tag_straight_alpha,
                  const std::uint8_t* u8, const float* floats) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) return one_line(OIIO::geterror());
    OIIO::ImageSpec spec(width, height, channels, floats ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (channels == 4) spec.alpha_channel = 3;
    if (tag_straight_alpha) spec.attribute("oiio:UnassociatedAlpha", 1);
    if (!out->open(path, spec)) return one_line(out->geterror());
    const bool wrote = floats ? out->write_image(OIIO::TypeDesc::FLOAT, floats) : out->write_image(OIIO::TypeDesc::UINT8, u8);
    std::string reason = wrote ? std::string() : one_line(out->geterror());
    if (!out->close() && wrote) reason = one_line(out->geterror());
    if (reason.empty() && !wrote) reason = "write failed";
    return reason;
}

const ImageCodec kCodec{kImageCodecVersion, can_write_extension, read, write};

} // namespace
} // namespace ffc::detail

#ifdef FFCONFORM_IMAGE_CODEC_BUILTIN
extern "C" const ffc::detail::ImageCodec* ffconform_builtin_image_codec() { return &ffc::detail::kCodec; }
#else
extern "C" __attribute__((visibility("default"))) const ffc::detail::ImageCodec* ffconform_image_codec_module() {
    return &ffc::detail::kCodec;
}
#endif
