// The signed difference and heatmap PNGs of compare.h. Frames are bottom-up; the files are top-down,
// so file row r holds frame row height - 1 - r.
#include "ffconform/compare.h"

#include "image_files.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace ffc {
namespace {

std::uint8_t to_u8(double v01) {
    return std::uint8_t(std::lround(std::clamp(v01, 0.0, 1.0) * 255.0));
}

Status check_sizes(const Image& ref, const Image& test, const std::string& path) {
    const std::size_t n = ref.pixel_count();
    if (ref.width != test.width || ref.height != test.height || ref.rgba8.size() != n * 4 ||
        test.rgba8.size() != n * 4 || ref.empty()) {
        return Error{path + ": error: cannot write a difference image of frames sized " +
                     std::to_string(ref.width) + "x" + std::to_string(ref.height) + " and " +
                     std::to_string(test.width) + "x" + std::to_string(test.height) +
                     "; both frames must be the same non-empty size with RGBA8 data"};
    }
    return Ok{};
}

bool coverage_mismatch(const Image& ref, const Image& test, std::size_t i) {
    const std::size_t n = ref.pixel_count();
    return ref.coverage.size() == n && test.coverage.size() == n &&
           (ref.coverage[i] != 0) != (test.coverage[i] != 0);
}

// Calls write_rgb(frame index, out pointer to 4 bytes) for every file pixel, top-down.
template <class F> std::vector<std::uint8_t> render_top_down(const Image& ref, F&& pixel) {
    std::vector<std::uint8_t> out(ref.pixel_count() * 4);
    for (int row = 0; row < ref.height; ++row) {
        const int y = ref.height - 1 - row; // GL row shown on this file row
        for (int x = 0; x < ref.width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(ref.width) + std::size_t(x);
            pixel(i, &out[(std::size_t(row) * std::size_t(ref.width) + std::size_t(x)) * 4]);
        }
    }
    return out;
}

} // namespace

Status write_signed_diff_png(const Image& ref, const Image& test, const std::string& path, double scale) {
    if (auto s = check_sizes(ref, test, path); !s) return s;
    auto pixels = render_top_down(ref, [&](std::size_t i, std::uint8_t* o) {
        if (coverage_mismatch(ref, test, i)) {
            o[0] = 255, o[1] = 0, o[2] = 255, o[3] = 255;
            return;
        }
        for (int c = 0; c < 3; ++c) {
            const double d = (double(test.rgba8[i * 4 + c]) - double(ref.rgba8[i * 4 + c])) / 255.0;
            o[c] = to_u8(0.5 + d * scale);
        }
        o[3] = 255;
    });
    return detail::write_pixels(path, ref.width, ref.height, 4, pixels, {});
}

Status write_heatmap_png(const Image& ref, const Image& test, const std::string& path) {
    if (auto s = check_sizes(ref, test, path); !s) return s;
    auto pixels = render_top_down(ref, [&](std::size_t i, std::uint8_t* o) {
        o[3] = 255;
        if (coverage_mismatch(ref, test, i)) {
            o[0] = 0, o[1] = 255, o[2] = 255;
            return;
        }
        int m = 0;
        for (int c = 0; c < 4; ++c) m = std::max(m, std::abs(int(test.rgba8[i * 4 + c]) - int(ref.rgba8[i * 4 + c])));
        const double t = std::sqrt(double(m) / 255.0);
        o[0] = to_u8(3.0 * t);
        o[1] = to_u8(3.0 * t - 1.0);
        o[2] = to_u8(3.0 * t - 2.0);
    });
    return detail::write_pixels(path, ref.width, ref.height, 4, pixels, {});
}

} // namespace ffc
