// The comparator: plain data about how two frames differ. Policy (tolerances, exit codes) is the
// caller's, as OpenImageIO's ImageBufAlgo::compare leaves it to idiff.
#pragma once

#include "ffconform/error.h"
#include "ffconform/image.h"

#include <array>
#include <cstdint>
#include <string>

namespace ffc {

// Statistics of one channel over the pixels both frames cover.
struct ChannelStats {
    double max_abs = 0.0;       // largest |test - ref|; LSB for 8-bit, absolute for float
    int max_x = -1, max_y = -1; // where it is (GL coordinates: y = 0 is the bottom row); -1 if none
    double ref_at_max = 0.0;    // both values at that pixel
    double test_at_max = 0.0;
    std::int64_t differing = 0; // pixels whose value differs at all
    double mean_abs = 0.0;      // mean |test - ref|
    double rmse = 0.0;          // root mean square of test - ref
    double psnr = 0.0;          // dB against the channel's peak (255 for 8-bit, 1 for float); +inf when equal
};

// Where the largest 8-bit difference is, with both pixels.
struct MaxAt {
    int x = -1, y = -1, channel = -1;
    std::array<int, 4> ref{0, 0, 0, 0};
    std::array<int, 4> test{0, 0, 0, 0};
};

struct Comparison {
    int width = 0, height = 0;
    std::int64_t pixels = 0;              // width * height
    std::int64_t pixels_both_covered = 0; // pixels a fragment reached on both sides (or all, if unknown)
    std::int64_t pixels_differing = 0;    // of those, pixels with any 8-bit channel different
    std::int64_t coverage_mismatch = 0;   // pixels drawn on one side only (counted apart from shading)
    int max_abs_lsb = 0;                  // largest 8-bit difference over channels, both-covered pixels
    MaxAt max_at;
    std::array<ChannelStats, 4> lsb;      // per channel, 8-bit
    bool has_float = false;               // both frames carried float readback
    std::array<ChannelStats, 4> fp;       // per channel, float (absolute)
    double max_abs_float = 0.0;
    std::int64_t float_pixels_differing = 0; // both-covered pixels with any float channel different (0 ulp bar)
    std::int64_t nonfinite_ref = 0;       // float samples that are NaN/Inf, per side
    std::int64_t nonfinite_test = 0;

    double percent_differing() const {
        return pixels ? 100.0 * double(pixels_differing + coverage_mismatch) / double(pixels) : 0.0;
    }
};

// Compares two frames of the same size. Precondition: ref and test have equal width and height.
Comparison compare_frames(const Image& ref, const Image& test);

// Writes the signed difference (0.5 + (test - ref) * scale per RGB channel, alpha 1; coverage
// mismatches magenta) and a heatmap (max channel |difference| on a black→red→yellow→white ramp,
// coverage mismatches cyan), top-down PNGs via OpenImageIO. Files are written to a temporary name
// and renamed.
Status write_signed_diff_png(const Image& ref, const Image& test, const std::string& path, double scale = 8.0);
Status write_heatmap_png(const Image& ref, const Image& test, const std::string& path);

} // namespace ffc
