// The comparator: plain data about how two frames differ. Policy (tolerances, exit codes) is the
// caller's, as OpenImageIO's ImageBufAlgo::compare leaves it to idiff.
#pragma once

#include "ffconform/error.h"
#include "ffconform/image.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace ffc {

// Statistics of one channel over the pixels with the same coverage on both sides (both covered, or
// both uncovered: the clear colour must match too). Means, RMSE and PSNR divide by that count.
// Float statistics treat a NaN against a NaN (any payload) as equal, a NaN against anything else as
// differing by +inf (so max_abs, mean_abs, rmse become +inf and psnr -inf), +0 and -0 as equal, and
// +inf against +inf as equal.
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
    std::int64_t pixels_both_covered = 0; // pixels with the same coverage on both sides: reached on both,
                                          // or on neither (all pixels when either coverage is empty)
    std::int64_t pixels_differing = 0;    // of those, pixels with any 8-bit channel different
    std::int64_t coverage_mismatch = 0;   // pixels drawn on one side only (counted apart from shading)
    int max_abs_lsb = 0;                  // largest 8-bit difference over channels, both-covered pixels
    MaxAt max_at;
    std::array<ChannelStats, 4> lsb;      // per channel, 8-bit
    bool has_float = false;               // both frames carried float readback
    std::array<ChannelStats, 4> fp;       // per channel, float (absolute); meaningful only when has_float
    // lsb_histogram[d]: pixels with the same coverage whose largest 8-bit channel difference is d LSB
    // (d = 0..255); tolerances are judged on it ("how many pixels are more than N LSB off").
    std::array<std::int64_t, 256> lsb_histogram{};
    double max_abs_float = 0.0;
    std::int64_t float_pixels_differing = 0; // both-covered pixels with any float channel different (0 ulp bar)
    std::int64_t nonfinite_ref = 0;       // float samples that are NaN/Inf, per side, over every pixel
                                          // (coverage ignored); 0 unless has_float
    std::int64_t nonfinite_test = 0;

    double percent_differing() const {
        return pixels ? 100.0 * double(pixels_differing + coverage_mismatch) / double(pixels) : 0.0;
    }
};

// The first NaN or infinite sample of a frame's float buffer, in memory order (bottom row first, then x,
// channels R, G, B, A), and how many such samples there are.
struct NonFinite {
    int x = -1, y = -1, channel = -1; // GL coordinates: y = 0 is the bottom row; channel 0..3 = R, G, B, A
    float value = 0.0f;               // NaN, +inf or -inf
    std::int64_t samples = 0;         // non-finite samples in the whole frame
};
// Every pixel counts (coverage is not consulted). nullopt when every sample is finite, or the frame has
// no float buffer (8-bit values cannot be NaN or Inf).
std::optional<NonFinite> find_nonfinite(const Image& image);

// Compares two frames of the same size. Precondition: ref and test have equal width and height.
// Coverage: only when both frames carry coverage does a pixel covered on exactly one side count as a
// coverage mismatch; such pixels are left out of pixels_differing and every channel statistic.
// If the precondition is broken (sizes, or rgba8 not width*height*4), every pixel of ref counts as
// a coverage mismatch and nothing else is measured.
Comparison compare_frames(const Image& ref, const Image& test);

// Writes the signed difference (0.5 + (test - ref) * scale per RGB channel, alpha 1; coverage
// mismatches magenta) and a heatmap (max channel |difference| on a black→red→yellow→white ramp,
// coverage mismatches cyan), top-down PNGs via OpenImageIO. Files are written to a temporary name
// and renamed.
// Signed diff: differences in units of 1/255 (one LSB = 1/255), clamped to [0, 1], stored as
// round(v * 255), so equal pixels are (128, 128, 128, 255).
// Heatmap: m = largest |test - ref| over R, G, B, A in LSB; t = sqrt(m / 255) on a fixed scale (the
// same colour means the same difference in every case; 1 LSB is already visibly red, (48, 0, 0));
// t in [0, 1/3] black→red, [1/3, 2/3] red→yellow, [2/3, 1] yellow→white. Equal pixels are black.
// Coverage mismatch: (255, 0, 255) magenta in the diff, (0, 255, 255) cyan in the heatmap.
// Both frames must have the same size; otherwise an Error says so and nothing is written.
Status write_signed_diff_png(const Image& ref, const Image& test, const std::string& path, double scale = 8.0);
Status write_heatmap_png(const Image& ref, const Image& test, const std::string& path);

} // namespace ffc
