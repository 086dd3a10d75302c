// ffconform diff: OpenImageIO 2.4.7 idiff's behaviour, measured on the installed binary (the
// probes are the pairs in tests/test_idiff.cpp). Our own code: only the observable behaviour is
// reproduced.
#include "ffconform/idiff.h"

#include "image_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>

namespace ffc {
namespace {

std::string fmt_g(double v, const char* spec = "%g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, v);
    return buf;
}

// Shortest text that reads back as the same float: how idiff 2.4.7 prints pixel values
// (128/255 -> "0.5019608", 230 * (1/255.f) -> "0.90196085").
std::string fmt_float(float v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::optional<double> parse_number(const std::string& s) {
    if (s == "inf" || s == "+inf" || s == "infinity") return std::numeric_limits<double>::infinity();
    double v = 0.0;
    const char* first = s.data() + (s.size() > 1 && s[0] == '+' ? 1 : 0);
    auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

// An image's values, top-down as in the file. An 8-bit file stays 8-bit (a quarter of the memory of its floats, and no
// conversion pass): OpenImageIO 2.4.7 reads such a file as floats by reading its bytes, associated alpha applied
// to them, and multiplying each by 1/255 in float, which value() does, bit for bit (every value under every alpha
// of an RGBA PNG, measured; tests/test_idiff.cpp checks it against OpenImageIO's float read).
struct Plane {
    int width = 0, height = 0, channels = 0;
    bool is_u8 = false;
    detail::PixelBuffer<float> floats;
    detail::PixelBuffer<std::uint8_t> bytes;
    std::vector<std::string> names;
    float value(std::size_t i) const { return is_u8 ? float(bytes[i]) * (1.0f / 255.0f) : floats[i]; }
    float at(int x, int y, int c) const {
        if (x >= width || y >= height || c >= channels) return 0.0f;
        return value((std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) + std::size_t(c));
    }
};

Result<Plane> read_plane(const std::string& path) {
    auto codec = detail::codec_for(path, "read");
    if (!codec) return codec.error();
    detail::ReadRequest request;
    request.accept = [](const detail::ImageHeader& h) -> std::string {
        if (h.width <= 0 || h.height <= 0 || h.channels <= 0) {
            return "it is " + std::to_string(h.width) + "x" + std::to_string(h.height) + " with " +
                   std::to_string(h.channels) + " channels; expected at least one pixel and one channel";
        }
        return detail::oversize_reason(h.width, h.height, h.depth, h.channels);
    };
    detail::ImageHeader header;
    Plane p;
    if (const std::string why = (*codec)->read(path, request, header, p.bytes, p.floats); !why.empty()) {
        return Error{path + ": error: cannot read image: " + why};
    }
    p.is_u8 = header.sample == detail::ImageHeader::Sample::u8;
    p.width = header.width;
    p.height = header.height * std::max(1, header.depth);
    p.channels = header.channels;
    p.names = header.channel_names;
    return p;
}

bool exceeds(double diff, float a, float b, double thresh, double relative) {
    return diff > thresh && diff > relative * (std::fabs(double(a)) + std::fabs(double(b))) * 0.5;
}

// What the statistics are made of, summed in idiff's order (row by row, pixel by pixel, channel by channel).
struct IdiffSums {
    double sum = 0.0, sum_sq = 0.0, max_err = 0.0;
    int max_x = -1, max_y = -1, max_c = -1;
    std::int64_t nwarn = 0, nfail = 0;
    // The largest magnitude of any value of either image, alpha included (NaN left out): the peak idiff's PSNR is
    // taken against.
    double peak = 0.0;
};

// Compares a and b over W x H x C, the union of their shapes, missing values being 0, and writes a - b into `diff`
// where it is not empty. SameShape (both images W x H x C, as every frame pair is): the values are read in
// storage order, without at()'s bounds checks; the sums are the same, in the same order.
template <bool SameShape>
IdiffSums sum_differences(const Plane& a, const Plane& b, int W, int H, int C, const IdiffOptions& o,
                          std::vector<float>& diff) {
    IdiffSums s;
    const bool keep = !diff.empty();
    std::size_t i = 0;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            bool warned = false, failed = false;
            for (int c = 0; c < C; ++c, ++i) {
                const float va = SameShape ? a.value(i) : a.at(x, y, c);
                const float vb = SameShape ? b.value(i) : b.at(x, y, c);
                const double d = std::fabs(double(va) - double(vb));
                if (keep) diff[i] = va - vb;
                s.sum += d;
                s.sum_sq += d * d;
                if (d > s.max_err) {
                    s.max_err = d, s.max_x = x, s.max_y = y, s.max_c = c;
                }
                s.peak = std::max({s.peak, std::fabs(double(va)), std::fabs(double(vb))});
                warned = warned || exceeds(d, va, vb, o.warn, o.warn_relative);
                failed = failed || exceeds(d, va, vb, o.fail, o.fail_relative);
            }
            s.nwarn += warned ? 1 : 0;
            s.nfail += failed ? 1 : 0;
        }
    }
    return s;
}

std::string values_of(const Plane& p, int x, int y) {
    std::string s;
    for (int c = 0; c < p.channels; ++c) s += (c ? ", " : "") + fmt_float(p.at(x, y, c));
    return s;
}

} // namespace

std::vector<std::string> idiff_usage() {
    return {
        "usage: ffconform diff [options] image1 image2   (the options and exit codes of OpenImageIO's idiff)",
        "    -v                    Verbose status messages",
        "    -q                    Quiet (minimal messages)",
        "    -a                    Compare all subimages/miplevels (frames have one)",
        "    -fail VAL             Failure absolute difference threshold (default: 1e-06)",
        "    -failrelative VAL     Failure relative threshold (default: 0)",
        "    -failpercent PERCENT  Allow this percentage of failures (default: 0)",
        "    -hardfail VAL         Fail if any one pixel exceeds this error (default: inf)",
        "    -allowfailures N      OK for this number of pixels to fail by any amount (default: 0)",
        "    -warn VAL             Warning absolute difference threshold (default: 1e-06)",
        "    -warnrelative VAL     Warning relative threshold (default: 0)",
        "    -warnpercent PERCENT  Allow this percentage of warnings (default: 0)",
        "    -hardwarn VAL         Warn if any one pixel exceeds this error (default: inf)",
        "    -o FILENAME           Output difference image",
        "    -od                   Output image only if nonzero difference",
        "    -abs                  Output image of absolute value, not signed difference",
        "    -scale FACTOR         Scale the output image by this factor (default: 1)",
        "exit status: 0 PASS (or --help), 1 WARNING (or bad usage), 2 FAILURE, 4 a file could not be read",
    };
}

Result<IdiffOptions> parse_idiff_args(const std::vector<std::string>& args) {
    IdiffOptions o;
    struct Valued {
        double* target;
        const char* expected;
    };
    const std::map<std::string, Valued> thresholds = {
        {"fail", {&o.fail, "a threshold such as 0.004"}},
        {"failrelative", {&o.fail_relative, "a relative threshold such as 0.01"}},
        {"failpercent", {&o.fail_percent, "a percentage such as 0.5"}},
        {"hardfail", {&o.hard_fail, "a threshold such as 0.1"}},
        {"warn", {&o.warn, "a threshold such as 0.004"}},
        {"warnrelative", {&o.warn_relative, "a relative threshold such as 0.01"}},
        {"warnpercent", {&o.warn_percent, "a percentage such as 0.5"}},
        {"hardwarn", {&o.hard_warn, "a threshold such as 0.1"}},
        {"scale", {&o.scale, "a factor such as 8"}},
    };
    const std::map<std::string, bool*> flags = {
        {"v", &o.verbose}, {"q", &o.quiet}, {"a", &o.all_subimages}, {"od", &o.output_only_if_different},
        {"abs", &o.absolute}, {"help", &o.help}, {"h", &o.help},
    };
    std::vector<std::string> files;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg.size() < 2 || arg[0] != '-') {
            files.push_back(arg);
            continue;
        }
        const std::string name = arg.substr(arg.size() > 2 && arg[1] == '-' ? 2 : 1);
        const std::string shown = "-" + name;
        auto next = [&](const char* expected) -> Result<std::string> {
            if (i + 1 >= args.size()) {
                return Error{"diff: " + shown + ": missing value; expected " + expected};
            }
            return args[++i];
        };
        if (auto f = flags.find(name); f != flags.end()) {
            *f->second = true;
        } else if (auto t = thresholds.find(name); t != thresholds.end()) {
            auto text = next(t->second.expected);
            if (!text) return text.error();
            auto v = parse_number(*text);
            if (!v) {
                return Error{"diff: " + shown + ": \"" + *text + "\" is not a number; expected " + t->second.expected};
            }
            *t->second.target = double(float(*v)); // idiff keeps its thresholds as float
        } else if (name == "allowfailures") {
            auto text = next("a pixel count such as 10");
            if (!text) return text.error();
            std::int64_t n = 0;
            auto [ptr, ec] = std::from_chars(text->data(), text->data() + text->size(), n);
            if (ec != std::errc() || ptr != text->data() + text->size() || text->empty() || n < 0) {
                return Error{"diff: -allowfailures: \"" + *text +
                             "\" is not a whole number of pixels; expected a pixel count such as 10"};
            }
            o.allow_failures = n;
        } else if (name == "o") {
            auto text = next("an output file name such as diff.exr");
            if (!text) return text.error();
            o.output = *text;
        } else if (name == "p") {
            return Error{"diff: -p: perceptual comparison is not supported; compare numerically with -fail and -warn"};
        } else {
            return Error{"diff: unknown option \"" + arg + "\"; expected one of -fail -failrelative -failpercent "
                         "-hardfail -allowfailures -warn -warnrelative -warnpercent -hardwarn -o -od -abs -scale -v -q -a"};
        }
    }
    if (o.help) return o;
    if (files.size() != 2) {
        std::string got;
        for (const auto& f : files) got += (got.empty() ? "" : ", ") + ("\"" + f + "\"");
        return Error{"diff: expected two image files (image1 image2), got " + std::to_string(files.size()) +
                     (got.empty() ? std::string() : ": " + got)};
    }
    o.file_a = files[0];
    o.file_b = files[1];
    return o;
}

IdiffOutcome run_idiff(const IdiffOptions& o) {
    IdiffOutcome out;
    if (o.help) {
        out.lines = idiff_usage();
        out.exit_code = kIdiffPass; // idiff 2.4.7 exits 0 after --help
        return out;
    }
    if (!o.quiet) out.lines.push_back("Comparing \"" + o.file_a + "\" and \"" + o.file_b + "\"");
    auto a = read_plane(o.file_a);
    if (!a) {
        out.error_lines.push_back(a.error().message);
        out.exit_code = kIdiffFileError;
        return out;
    }
    auto b = read_plane(o.file_b);
    if (!b) {
        out.error_lines.push_back(b.error().message);
        out.exit_code = kIdiffFileError;
        return out;
    }
    // The statistics run over the union of the two sizes and channel counts, missing values being 0;
    // the pixel count that the percentages (printed and -failpercent/-warnpercent) are taken of is the
    // first image's (idiff 2.4.7: 4 failing pixels of a 4x4 vs a 5x4 image are "25%", of 5x4 vs 4x4 "20%").
    const int W = std::max(a->width, b->width), H = std::max(a->height, b->height);
    const int C = std::max(a->channels, b->channels);
    const std::int64_t npels = std::int64_t(W) * H;
    const std::int64_t npels_a = std::int64_t(a->width) * a->height;

    // The difference image is kept only when it is written (-o): at 4096x4096 RGBA it is 256 MB to fill.
    std::vector<float> diff(o.output.empty() ? 0 : std::size_t(npels) * std::size_t(C));
    const IdiffSums s = a->width == b->width && a->height == b->height && a->channels == b->channels
                            ? sum_differences<true>(*a, *b, W, H, C, o, diff)
                            : sum_differences<false>(*a, *b, W, H, C, o, diff);
    const double sum = s.sum, sum_sq = s.sum_sq, max_err = s.max_err;
    const int max_x = s.max_x, max_y = s.max_y, max_c = s.max_c;
    const std::int64_t nwarn = s.nwarn, nfail = s.nfail;
    const double nvals = double(npels) * double(C);
    const double mean = nvals > 0 ? sum / nvals : 0.0;
    const double rms = nvals > 0 ? std::sqrt(sum_sq / nvals) : 0.0;
    // PSNR against the images' peak: 1, or the largest magnitude of any value (alpha included) of
    // either image when that is larger (idiff 2.4.7 on float files: 0.5 vs 4.0 in one pixel of 4x4
    // RGBA gives RMS 0.4375 and "Peak SNR = 19.2216" = 20 log10(4 / 0.4375)).
    const double peak = std::max(1.0, s.peak);
    const double psnr = rms == 0.0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(peak / rms);

    int verdict = kIdiffPass;
    if (double(nfail) > o.fail_percent / 100.0 * double(npels_a) || max_err > o.hard_fail) verdict = kIdiffFailure;
    else if (double(nwarn) > o.warn_percent / 100.0 * double(npels_a) || max_err > o.hard_warn) verdict = kIdiffWarning;
    if (nfail <= o.allow_failures) verdict = kIdiffPass; // idiff 2.4.7: this overrides everything above

    if (a->width != b->width || a->height != b->height || a->channels != b->channels) {
        // Not in idiff's text: said on standard error, so that standard output stays idiff's.
        out.error_lines.push_back("diff: note: the sizes differ, " + std::to_string(a->width) + "x" +
                                  std::to_string(a->height) + "x" + std::to_string(a->channels) + " vs " +
                                  std::to_string(b->width) + "x" + std::to_string(b->height) + "x" +
                                  std::to_string(b->channels) + "; compared over " + std::to_string(W) + "x" +
                                  std::to_string(H) + "x" + std::to_string(C) +
                                  " with missing values as 0, percentages of the first image's pixels (as idiff does)");
    }
    if (!o.quiet && (o.verbose || verdict != kIdiffPass)) {
        // idiff 2.4.7 -a names the first image's size before the statistics.
        if (o.all_subimages) {
            out.lines.push_back(std::to_string(a->width) + " x " + std::to_string(a->height) + ", " +
                                std::to_string(a->channels) + " channels");
        }
        out.lines.push_back("  Mean error = " + fmt_g(mean));
        out.lines.push_back("  RMS error = " + fmt_g(rms));
        out.lines.push_back("  Peak SNR = " + fmt_g(psnr));
        if (max_c >= 0) {
            std::string cname = max_c < a->channels ? a->names[std::size_t(max_c)]
                                : max_c < b->channels ? b->names[std::size_t(max_c)] : std::to_string(max_c);
            out.lines.push_back("  Max error  = " + fmt_g(max_err) + " @ (" + std::to_string(max_x) + ", " +
                                std::to_string(max_y) + ", " + cname + ")  values are " +
                                values_of(*a, max_x, max_y) + " vs " + values_of(*b, max_x, max_y));
        } else {
            out.lines.push_back("  Max error  = 0");
        }
        auto over = [&](std::int64_t n, double t) {
            return "  " + std::to_string(n) + " pixels (" +
                   fmt_g(npels_a ? 100.0 * double(n) / double(npels_a) : 0.0, "%.3g") + "%) over " + fmt_g(t);
        };
        out.lines.push_back(over(nwarn, o.warn));
        out.lines.push_back(over(nfail, o.fail));
    }

    if (!o.output.empty() && (!o.output_only_if_different || max_err > 0.0)) {
        for (auto& v : diff) {
            if (o.absolute) v = std::fabs(v);
            v = float(double(v) * o.scale);
        }
        const std::string ext = detail::lower_extension(o.output);
        Status written = Ok{};
        if (ext == "exr" || ext == "tif" || ext == "tiff") {
            written = detail::write_pixels(o.output, W, H, C, {}, diff);
        } else {
            std::vector<std::uint8_t> u8(diff.size());
            for (std::size_t i = 0; i < diff.size(); ++i) {
                const float v = diff[i];
                u8[i] = !(v > 0.0f) ? 0 : v >= 1.0f ? 255 : std::uint8_t(std::lround(double(v) * 255.0));
            }
            written = detail::write_pixels(o.output, W, H, C, u8, {});
        }
        // idiff 2.4.7 keeps its verdict when the difference image cannot be written; so do we.
        if (!written) out.error_lines.push_back(written.error().message);
    }

    // idiff 2.4.7 -q prints only FAILURE, and on standard error.
    if (verdict == kIdiffFailure) (o.quiet ? out.error_lines : out.lines).push_back("FAILURE");
    else if (!o.quiet) out.lines.push_back(verdict == kIdiffWarning ? "WARNING" : "PASS");
    out.exit_code = verdict;
    return out;
}

IdiffOutcome idiff_main(const std::vector<std::string>& args) {
    auto options = parse_idiff_args(args);
    if (!options) {
        IdiffOutcome out;
        out.exit_code = kIdiffUsage;
        out.error_lines.push_back(options.error().message);
        return out;
    }
    return run_idiff(*options);
}

} // namespace ffc
