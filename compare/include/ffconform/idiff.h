// `ffconform diff A B`: OpenImageIO 2.4 idiff's options, verdicts and exit codes, so that users can
// swap one for the other. The measuring is plain data; this header applies idiff's policy.
#pragma once

#include "ffconform/error.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace ffc {

// Exit codes, as idiff 2.4.7 returns them (measured against /usr/bin/idiff, see tests/test_idiff.cpp).
inline constexpr int kIdiffPass = 0;
inline constexpr int kIdiffWarning = 1;
inline constexpr int kIdiffFailure = 2;
inline constexpr int kIdiffFileError = 4;  // a file cannot be read (missing, not an image)
// idiff 2.4.7 exits with EXIT_FAILURE (1) for bad usage (unknown option, missing value, not two
// files): the same number as WARNING. We mirror it. --help exits 0.
inline constexpr int kIdiffUsage = 1;

// Thresholds are absolute differences of values in [0, 1] (8-bit files are read as v * (1/255.f)).
// Like idiff, they are held at float precision.
struct IdiffOptions {
    std::string file_a, file_b;
    double fail = 1e-6;           // -fail: a pixel fails when some channel differs by more
    double fail_relative = 0.0;   // -failrelative: ... and by more than this times mean(|a|, |b|)
    double fail_percent = 0.0;    // -failpercent: failing pixels allowed, percent of all pixels
    double hard_fail = std::numeric_limits<double>::infinity(); // -hardfail
    std::int64_t allow_failures = 0;                            // -allowfailures
    double warn = 1e-6;           // -warn
    double warn_relative = 0.0;   // -warnrelative
    double warn_percent = 0.0;    // -warnpercent
    double hard_warn = std::numeric_limits<double>::infinity(); // -hardwarn
    std::string output;           // -o: difference image (A - B), "" for none
    bool output_only_if_different = false; // -od
    bool absolute = false;        // -abs
    double scale = 1.0;           // -scale
    bool verbose = false;         // -v: print the statistics even on PASS
    bool quiet = false;           // -q: print only FAILURE, to standard error (as idiff 2.4.7 does)
    bool all_subimages = false;   // -a: accepted; ffconform frames have one subimage
    bool help = false;            // --help / -h
};

// What `ffconform diff` prints and returns. `lines` go to standard output, `error_lines` to
// standard error (complete messages without the "ffconform: " prefix).
struct IdiffOutcome {
    int exit_code = kIdiffPass;
    std::vector<std::string> lines;
    std::vector<std::string> error_lines;
};

// Parses everything after `diff`: idiff's spellings with one or two dashes, values as the next
// argument, two positional files. Unlike idiff 2.4.7, which reads "abc" as 0, a value that is not
// a number is an Error (exit kIdiffUsage, like idiff's other usage errors). -p (perceptual) is not
// supported and is an Error.
Result<IdiffOptions> parse_idiff_args(const std::vector<std::string>& args);

// Compares the two files as idiff 2.4.7 does and returns its verdict:
// - both read as float, subimage 0; different sizes or channel counts are compared over the union,
//   missing values being 0 (idiff 2.4.7 pads likewise, and so fails), and the percentages (printed,
//   -failpercent, -warnpercent) are of the first image's pixel count, as idiff's are; the size
//   difference is noted on standard error only (error_lines), so that standard output is idiff's;
// - PSNR = 20 log10(peak / RMS), peak = max(1, largest |value| of either image), as idiff 2.4.7;
// - a pixel warns/fails when any channel's |a - b| exceeds the threshold (and the relative one);
// - FAILURE when failures > fail_percent of all pixels or the largest error > hard_fail, else
//   WARNING when warnings > warn_percent or the largest error > hard_warn, else PASS; and PASS
//   whenever failures <= allow_failures (idiff 2.4.7 does exactly this: warnings alone never warn).
IdiffOutcome run_idiff(const IdiffOptions& options);

// parse_idiff_args then run_idiff; a parse error becomes exit kIdiffUsage with its message.
IdiffOutcome idiff_main(const std::vector<std::string>& args);

// The option table, one line per option, for --help.
std::vector<std::string> idiff_usage();

} // namespace ffc
