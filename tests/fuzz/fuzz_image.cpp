// libFuzzer target: the image readers behind `ffconform diff`, and the diff itself. OpenImageIO is not
// instrumented; our code around it is: read_image (compare/image_io.h: channel expansion, flipping, EXR's
// alpha), and run_idiff (compare/idiff.h: reading both files as float, the union of sizes and channel
// counts, the statistics, the verdict, the difference image).
//
// Input: byte 0 picks the file's extension (OpenImageIO picks the reader by it), byte 1 the diff's options,
// byte 2 its threshold; the rest is the file's content, written to a temporary folder of this process.
// Promises checked: a file read_image accepts is a non-empty frame with consistent buffers, and survives a
// PNG round trip byte for byte; a file compared with itself passes; a verdict is one of idiff's exit codes.
#include "fuzz_check.h"

#include "ffconform/idiff.h"
#include "ffconform/image_io.h"

#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace fs = std::filesystem;

namespace {

const char* const kExtensions[] = {"png", "ppm", "pnm", "exr", "tif", "hdr", "jpg", "bmp"};
const double kThresholds[] = {1e-6, 0.0, 0.004, 0.5, 1.0, 1e30};
// A round trip through PNG costs a write and a read; frames of ffconform's size are what it matters for.
constexpr long kRoundTripMaxPixels = 64 * 64;

struct Workspace {
    fs::path dir;
    std::string reference; // a 3x2 RGBA8 frame as PNG: the other side of the diff
    Workspace() {
        // One thread: OpenImageIO's pool would make a run depend on scheduling.
        OIIO::attribute("threads", 1);
        OIIO::attribute("exr_threads", 0);
        std::string tmpl = (fs::temp_directory_path() / "ffconform-fuzz-image-XXXXXX").string();
        FUZZ_CHECK(::mkdtemp(tmpl.data()) != nullptr, "cannot make a temporary folder under %s",
                   fs::temp_directory_path().c_str());
        dir = tmpl;
        ffc::Image ref;
        ref.width = 3;
        ref.height = 2;
        ref.rgba8 = {0, 0, 0, 255, 255, 255, 255, 255, 128, 64, 32, 255, 1, 2, 3, 0, 200, 100, 50, 128, 9, 9, 9, 9};
        reference = (dir / "reference.png").string();
        auto written = ffc::write_image(ref, reference);
        FUZZ_CHECK(written.ok(), "cannot write the reference frame: %s", written.ok() ? "" : written.error().message.c_str());
    }
    ~Workspace() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

Workspace& workspace() {
    static Workspace w;
    return w;
}

bool is_verdict(int code) {
    return code == ffc::kIdiffPass || code == ffc::kIdiffWarning || code == ffc::kIdiffFailure ||
           code == ffc::kIdiffFileError;
}

void check_frame(const ffc::Image& img, const std::string& path, const Workspace& w) {
    FUZZ_CHECK(img.width > 0 && img.height > 0, "read_image gave a %dx%d frame", img.width, img.height);
    const std::size_t n = img.pixel_count();
    FUZZ_CHECK(img.rgba8.size() == n * 4, "rgba8 holds %zu bytes for %zu pixels", img.rgba8.size(), n);
    FUZZ_CHECK(img.rgba_float.empty() || img.rgba_float.size() == n * 4, "rgba_float holds %zu values for %zu pixels",
               img.rgba_float.size(), n);
    FUZZ_CHECK(img.coverage.empty(), "read_image filled coverage for %s", path.c_str());
    if (long(n) > kRoundTripMaxPixels) return;
    ffc::Image rgba8_only = img;
    rgba8_only.rgba_float.clear();
    const std::string copy = (w.dir / "round-trip.png").string();
    auto written = ffc::write_image(rgba8_only, copy);
    FUZZ_CHECK(written.ok(), "a frame read_image accepted cannot be written as PNG: %s",
               written.ok() ? "" : written.error().message.c_str());
    auto back = ffc::read_image(copy);
    FUZZ_CHECK(back.ok(), "the PNG written from it does not read: %s", back.ok() ? "" : back.error().message.c_str());
    FUZZ_CHECK(back->width == img.width && back->height == img.height && back->rgba8 == img.rgba8,
               "the PNG round trip changed the frame (%dx%d)", img.width, img.height);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 3) return 0;
    Workspace& w = workspace();
    const char* ext = kExtensions[data[0] % std::size(kExtensions)];
    const std::uint8_t opts = data[1];
    const double threshold = kThresholds[data[2] % std::size(kThresholds)];
    const std::string file = (w.dir / (std::string("input.") + ext)).string();
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data + 3), std::streamsize(size - 3));
        FUZZ_CHECK(bool(out), "cannot write %s", file.c_str());
    }

    auto frame = ffc::read_image(file);
    if (frame) check_frame(*frame, file, w);
    else FUZZ_CHECK(frame.error().message.find('\n') == std::string::npos, "a message of more than one line: %s",
                    frame.error().message.c_str());

    // The file against itself: whatever it holds, it does not differ from itself.
    ffc::IdiffOptions self;
    self.file_a = self.file_b = file;
    const ffc::IdiffOutcome same = ffc::run_idiff(self);
    FUZZ_CHECK(same.exit_code == ffc::kIdiffPass || same.exit_code == ffc::kIdiffFileError,
               "%s compared with itself exits %d", file.c_str(), same.exit_code);

    // The file against the reference frame, in the order and with the options the second byte picks.
    ffc::IdiffOptions o;
    const bool swap = opts & 1;
    o.file_a = swap ? w.reference : file;
    o.file_b = swap ? file : w.reference;
    o.fail = o.warn = threshold;
    o.fail_relative = (opts & 2) ? 0.01 : 0.0;
    o.fail_percent = (opts & 4) ? 50.0 : 0.0;
    o.hard_fail = (opts & 8) ? 0.1 : o.hard_fail;
    o.allow_failures = (opts & 16) ? 3 : 0;
    o.absolute = opts & 32;
    o.scale = (opts & 32) ? 64.0 : 1.0;
    o.verbose = opts & 64;
    o.quiet = (opts & 192) == 128;
    if (opts & 128) o.output = (w.dir / ((opts & 64) ? "diff.exr" : "diff.png")).string();
    const ffc::IdiffOutcome outcome = ffc::run_idiff(o);
    FUZZ_CHECK(is_verdict(outcome.exit_code), "run_idiff exits %d", outcome.exit_code);
    FUZZ_CHECK((outcome.exit_code == ffc::kIdiffFileError) == (same.exit_code == ffc::kIdiffFileError),
               "the file reads for one comparison and not for the other (exit %d, %d)", same.exit_code,
               outcome.exit_code);
    for (const ffc::IdiffOutcome* o : {&same, &outcome}) {
        for (const auto& line : o->lines)
            FUZZ_CHECK(line.find('\n') == std::string::npos, "an output line holds a newline: %s", line.c_str());
        for (const auto& line : o->error_lines)
            FUZZ_CHECK(line.find('\n') == std::string::npos, "an error line holds a newline: %s", line.c_str());
    }
    return 0;
}
