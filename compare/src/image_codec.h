// The image codec: every OpenImageIO call ffconform makes, behind a table of functions in a module of its own
// (libffconform_images.so in the private folder, compare/src/oiio_codec.cpp). OpenImageIO's library pulls in
// some 260 shared libraries (codecs, OpenCV, GDAL, ...) whose symbol binding costs every process that links it
// about 0.3 s of CPU before main; the module is opened only when a file is read or written, so `ffconform
// --version`, a run that writes no image and the worker start at once. Programs that want OpenImageIO in process
// (the fuzz targets, for coverage) link ffconform_images_builtin instead, which defines
// ffconform_builtin_image_codec.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ffc::detail {

// An allocator whose resize leaves new elements uninitialised: a decoded image's buffer is written whole by the
// decoder, and zero-filling it first cost `ffconform diff` 16% of its time on a 2048x2048 pair (64 MB a plane).
template <class T>
struct UninitializedAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

// The pixels a read hands back: every element is written by the decoder before the read returns.
template <class T>
using PixelBuffer = std::vector<T, UninitializedAllocator<T>>;

// What a file says of itself before its pixels are read.
struct ImageHeader {
    int width = 0, height = 0, depth = 1, channels = 0;
    enum class Sample { u8, floating, other } sample = Sample::other; // floating: half, float or double
    std::vector<std::string> channel_names;
};

// How to read a file's pixels.
struct ReadRequest {
    bool straight_alpha = false; // ask the reader not to premultiply (PNG, TIFF)
    // Called with the header before the pixels are allocated: "" to go on, else why not (the read's result).
    std::function<std::string(const ImageHeader&)> accept;
};

// The table the module hands out. Every string result is "" on success, else the reason in one line.
struct ImageCodec {
    int version; // kImageCodecVersion: a module of another build is refused
    // Whether a file with this lower-case extension ("png") can be written.
    bool (*can_write_extension)(const std::string& extension);
    // Reads every channel of subimage 0, top-down rows: an 8-bit file into `u8`, any other into `floats`.
    std::string (*read)(const std::string& path, const ReadRequest& request, ImageHeader& header,
                        PixelBuffer<std::uint8_t>& u8, PixelBuffer<float>& floats);
    // Writes `channels`-channel top-down pixels to `path` as 8-bit (`floats` null) or float. Alpha is
    // channel 3 of 4; `tag_straight_alpha` records it as unassociated (PNG, TIFF).
    std::string (*write)(const std::string& path, int width, int height, int channels, bool tag_straight_alpha,
                         const std::uint8_t* u8, const float* floats);
};

inline constexpr int kImageCodecVersion = 3;

// The codec: the builtin one when linked in, else the module, opened on the first call. Null, with `why_not`
// set (one line: where it looked and the loader's reason), when it cannot be loaded.
const ImageCodec* image_codec(std::string& why_not);

} // namespace ffc::detail

// Defined by ffconform_images_builtin only (weak here): the codec compiled into the program.
extern "C" const ffc::detail::ImageCodec* ffconform_builtin_image_codec() __attribute__((weak));
// The module's one exported function.
extern "C" const ffc::detail::ImageCodec* ffconform_image_codec_module();
