// ffconform diff against the real OpenImageIO 2.4.7 idiff: the same pairs, the same exit codes.
//
// Measured on /usr/bin/idiff (OpenImageIO 2.4.7.1):
//   identical 0 PASS; differences over -fail 2 FAILURE; over -fail but within -failpercent 1 WARNING
//   (when warnings exceed -warnpercent); failures <= -allowfailures 0 PASS, even past -hardfail;
//   warnings alone (no failure) 0 PASS; different sizes: compared over the union padded with 0,
//   2 FAILURE (no "different size" code 3); missing or non-image file 4; bad usage (unknown option,
//   missing value, not two files) 1; --help 0; -q prints only FAILURE, on stderr. A non-numeric value ("abc") is read as 0 by idiff;
//   ffconform rejects it with usage exit 1 (a deliberate deviation, tested below).
#include "ffconform/idiff.h"
#include "ffconform/image_io.h"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

fs::path idiff_dir() {
    fs::path dir = fs::path(FFCONFORM_BINARY_DIR) / "test-idiff";
    fs::create_directories(dir);
    return dir;
}

// 4x4 RGBA8 grey 128 with `changes` applied: {x, y (GL, bottom-up), channel, new value}.
struct Change {
    int x, y, c, v;
};
std::string make_png(const std::string& name, std::vector<Change> changes, int w = 4, int h = 4) {
    ffc::Image img;
    img.width = w;
    img.height = h;
    img.rgba8.assign(std::size_t(w * h * 4), 128);
    for (std::size_t i = 3; i < img.rgba8.size(); i += 4) img.rgba8[i] = 255;
    for (const auto& ch : changes) img.rgba8[std::size_t((ch.y * w + ch.x) * 4 + ch.c)] = std::uint8_t(ch.v);
    const std::string path = (idiff_dir() / name).string();
    auto s = ffc::write_image(img, path);
    REQUIRE(s.ok());
    return path;
}

// The installed idiff's path, "" when there is none. These tests exist to compare with it, so a machine
// without it fails them (require_idiff) instead of passing them unchecked: CI installs openimageio-tools.
const std::string& idiff_path() {
    static const std::string path = [] {
        std::string found;
        if (FILE* p = popen("command -v idiff 2>/dev/null", "r")) {
            char buf[4096];
            while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) found.append(buf, n);
            pclose(p);
        }
        while (!found.empty() && (found.back() == '\n' || found.back() == '\r')) found.pop_back();
        return found;
    }();
    return path;
}

void require_idiff() {
    if (idiff_path().empty())
        FAIL("idiff is not on PATH: these tests compare ffconform diff with OpenImageIO's idiff 2.4.7 and cannot "
             "pass without it; install it (Debian: apt-get install openimageio-tools) and run them again");
}

struct RealRun {
    int exit_code = -1;
    std::vector<std::string> lines;
};
RealRun run_real_idiff(const std::vector<std::string>& args) {
    std::string cmd = "'" + idiff_path() + "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " 2>/dev/null";
    RealRun r;
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    std::string text;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
    const int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) r.lines.push_back(line);
    return r;
}

std::vector<std::string> with_files(std::vector<std::string> options, const std::string& a, const std::string& b) {
    options.push_back(a);
    options.push_back(b);
    return options;
}

} // namespace

TEST_CASE("ffconform diff exits with the same code as idiff 2.4.7 on every constructed pair", "[idiff]") {
    require_idiff();
    const std::string base = make_png("base.png", {});
    const std::string same = make_png("same.png", {});
    const std::string one_lsb = make_png("one_lsb.png", {{1, 1, 0, 129}});
    const std::string four_lsb = make_png("four_lsb.png", {{0, 0, 0, 129}, {1, 0, 0, 129}, {0, 1, 0, 129}, {1, 1, 0, 129}});
    const std::string huge = make_png("huge.png", {{0, 0, 0, 129}, {1, 0, 0, 129}, {0, 1, 0, 129}, {1, 1, 0, 129}, {3, 3, 0, 230}});
    const std::string wide = make_png("wide.png", {}, 5, 4);
    const std::string missing = (idiff_dir() / "no-such-file.png").string();
    const std::string not_image = (idiff_dir() / "not-an-image.png").string();
    std::ofstream(not_image) << "hello\n";

    struct Row {
        const char* what;
        std::vector<std::string> options;
        std::string a, b;
        int expected; // what idiff 2.4.7 returned when these tests were written
    };
    const std::vector<Row> rows = {
        {"identical", {}, base, same, 0},
        {"one pixel off by 1 LSB", {}, base, one_lsb, 2},
        {"1 LSB under a 0.004 fail threshold", {"-fail", "0.004"}, base, one_lsb, 0},
        {"1 LSB over a 0.00392 fail threshold", {"-fail", "0.00392"}, base, one_lsb, 2},
        {"many pixels off", {}, base, four_lsb, 2},
        {"one pixel hugely off, within -failpercent but past -hardfail", {"-failpercent", "50", "-hardfail", "0.35"}, base, huge, 2},
        {"-hardfail with no pixel over -fail", {"-fail", "0.5", "-hardfail", "0.1"}, base, huge, 0},
        {"-failpercent allowing, warnings over -warnpercent", {"-failpercent", "10"}, base, one_lsb, 1},
        {"-failpercent exactly at the failing share", {"-failpercent", "6.25"}, base, one_lsb, 1},
        {"-failpercent just under the failing share", {"-failpercent", "6.24"}, base, one_lsb, 2},
        {"-failpercent and -warnpercent allowing", {"-failpercent", "50", "-warnpercent", "50"}, base, huge, 0},
        {"-hardwarn past the largest error", {"-failpercent", "50", "-warnpercent", "50", "-hardwarn", "0.1"}, base, huge, 1},
        {"-allowfailures covering the failures", {"-allowfailures", "1"}, base, one_lsb, 0},
        {"-allowfailures too few", {"-allowfailures", "1"}, base, four_lsb, 2},
        {"-allowfailures past -hardfail", {"-allowfailures", "5", "-hardfail", "0.1"}, base, huge, 0},
        {"-warn only: warnings without failures", {"-fail", "0.5", "-warn", "0.01"}, base, huge, 0},
        {"-failrelative under the relative error", {"-failrelative", "0.56"}, base, huge, 2},
        {"-failrelative over the relative error", {"-failrelative", "0.58"}, base, huge, 0},
        {"two-dash spelling", {"--fail", "0.5"}, base, one_lsb, 0},
        {"-v on identical", {"-v"}, base, same, 0},
        {"-q on a failure", {"-q"}, base, huge, 2},
        {"size mismatch", {}, base, wide, 2},
        {"size mismatch, other order", {}, wide, base, 2},
        {"missing file", {}, base, missing, 4},
        {"non-image file", {}, base, not_image, 4},
    };
    for (const auto& row : rows) {
        CAPTURE(row.what, row.options);
        const auto args = with_files(row.options, row.a, row.b);
        const RealRun real = run_real_idiff(args);
        const ffc::IdiffOutcome ours = ffc::idiff_main(args);
        CHECK(real.exit_code == row.expected);
        CHECK(ours.exit_code == real.exit_code);
    }
}

TEST_CASE("ffconform diff prints the statistics lines idiff 2.4.7 prints, word for word", "[idiff]") {
    require_idiff();
    const std::string base = make_png("text_base.png", {});
    const std::string huge = make_png("text_huge.png", {{0, 0, 0, 129}, {1, 0, 0, 129}, {3, 3, 0, 230}});
    const std::string one_lsb = make_png("text_one.png", {{1, 1, 0, 129}});
    using Opts = std::vector<std::string>;
    const auto [options, b] = GENERATE_COPY(table<Opts, std::string>({
        {Opts{}, huge}, {Opts{"-v", "-fail", "0.004"}, one_lsb}, {Opts{"-failpercent", "10"}, one_lsb},
        {Opts{"-v"}, base}, {Opts{"-q"}, huge}, {Opts{"-q", "-failpercent", "50"}, huge}, {Opts{}, base},
    }));
    CAPTURE(options, b);
    const auto args = with_files(options, base, b);
    const RealRun real = run_real_idiff(args);
    const ffc::IdiffOutcome ours = ffc::idiff_main(args);
    CHECK(ours.lines == real.lines);
    CHECK(ours.exit_code == real.exit_code);
}

TEST_CASE("a size mismatch is compared over the union, named on stderr only, and fails", "[idiff]") {
    const std::string base = make_png("sz_base.png", {});
    const std::string wide = make_png("sz_wide.png", {}, 5, 4);
    const auto out = ffc::idiff_main({base, wide});
    CHECK(out.exit_code == ffc::kIdiffFailure);
    REQUIRE(out.lines.size() >= 3);
    CHECK(out.lines[1] == "  Mean error = 0.125294"); // idiff's text: no line of ours between
    CHECK(out.lines.back() == "FAILURE");
    // Percentages of the first image's 16 pixels, as idiff 2.4.7 prints them.
    CHECK(std::find(out.lines.begin(), out.lines.end(), "  4 pixels (25%) over 1e-06") != out.lines.end());
    REQUIRE(out.error_lines.size() == 1);
    CHECK(out.error_lines[0] == "diff: note: the sizes differ, 4x4x4 vs 5x4x4; compared over 5x4x4 with missing values "
                                "as 0, percentages of the first image's pixels (as idiff does)");
    const auto other_order = ffc::idiff_main({wide, base});
    CHECK(std::find(other_order.lines.begin(), other_order.lines.end(), "  4 pixels (20%) over 1e-06") !=
          other_order.lines.end());
}

TEST_CASE("float PSNR is taken against the images' peak magnitude, at least 1, as idiff 2.4.7 does", "[idiff]") {
    const fs::path dir = idiff_dir();
    auto exr = [&](const std::string& name, float r, float a) {
        ffc::Image img;
        img.width = img.height = 4;
        img.rgba8.assign(64, 128);
        img.rgba_float.assign(64, 0.5f);
        for (std::size_t i = 3; i < 64; i += 4) img.rgba_float[i] = a;
        img.rgba_float[0] = r;
        const std::string path = (dir / name).string();
        REQUIRE(ffc::write_image(img, path).ok());
        return path;
    };
    auto psnr_line = [](const ffc::IdiffOutcome& out) {
        for (const auto& l : out.lines)
            if (l.rfind("  Peak SNR = ", 0) == 0) return l;
        return std::string("(none)");
    };
    // One value of 64 off by d: RMS = d / 8.
    CHECK(psnr_line(ffc::idiff_main({exr("p_half.exr", 0.5f, 1), exr("p_six.exr", 0.6f, 1)})) ==
          "  Peak SNR = 38.0618"); // peak 1: 20 log10(1 / 0.0125)
    CHECK(psnr_line(ffc::idiff_main({exr("p_half2.exr", 0.5f, 1), exr("p_four.exr", 4.0f, 1)})) ==
          "  Peak SNR = 19.2216"); // peak 4: 20 log10(4 / 0.4375)
    CHECK(psnr_line(ffc::idiff_main({exr("p_neg.exr", -4.0f, 1), exr("p_neg_half.exr", -0.5f, 1)})) ==
          "  Peak SNR = 19.2216"); // |-4|
    CHECK(psnr_line(ffc::idiff_main({exr("p_small.exr", 0.2f, 0.2f), exr("p_small2.exr", 0.25f, 0.2f)})) ==
          "  Peak SNR = 58.0618"); // every value under 1 (the EXR holds 0.2 * 0.2 vs 0.25 * 0.2, premultiplied):
                                   // peak 1, not 0.2: 20 log10(1 / 0.00125)
}

TEST_CASE("bad usage exits 1 as idiff 2.4.7 does, with a message naming the bad value", "[idiff]") {
    using Args = std::vector<std::string>;
    const auto [args, message] = GENERATE(table<Args, std::string>({
        {Args{"-fail", "abc", "a.png", "b.png"}, "diff: -fail: \"abc\" is not a number; expected a threshold such as 0.004"},
        {Args{"a.png", "b.png", "-fail"}, "diff: -fail: missing value; expected a threshold such as 0.004"},
        {Args{"-allowfailures", "1.5", "a.png", "b.png"},
         "diff: -allowfailures: \"1.5\" is not a whole number of pixels; expected a pixel count such as 10"},
        {Args{"a.png"}, "diff: expected two image files (image1 image2), got 1: \"a.png\""},
        {Args{"a.png", "b.png", "c.png"}, "diff: expected two image files (image1 image2), got 3: \"a.png\", \"b.png\", \"c.png\""},
        {Args{"-zzz", "a.png", "b.png"},
         "diff: unknown option \"-zzz\"; expected one of -fail -failrelative -failpercent -hardfail -allowfailures "
         "-warn -warnrelative -warnpercent -hardwarn -o -od -abs -scale -v -q -a"},
    }));
    CAPTURE(args);
    const auto out = ffc::idiff_main(args);
    CHECK(out.exit_code == ffc::kIdiffUsage);
    REQUIRE(out.error_lines.size() == 1);
    CHECK(out.error_lines[0] == message);
}

TEST_CASE("the real idiff exits 1 for the same usage errors, except that it reads abc as 0", "[idiff]") {
    require_idiff();
    const std::string base = make_png("usage_base.png", {});
    CHECK(run_real_idiff({"-zzz", base, base}).exit_code == 1);
    CHECK(run_real_idiff({base, base, "-fail"}).exit_code == 1);
    CHECK(run_real_idiff({base}).exit_code == 1);
    CHECK(run_real_idiff({"--help"}).exit_code == 0);
    CHECK(ffc::idiff_main({"--help"}).exit_code == 0);
    CHECK(run_real_idiff({"-fail", "abc", base, base}).exit_code == 0); // the deviation: ours exits 1
}

TEST_CASE("diff -o writes A minus B, -abs its magnitude, -scale multiplies, -od skips an equal pair", "[idiff]") {
    const std::string base = make_png("o_base.png", {});
    const std::string brighter = make_png("o_bright.png", {{0, 0, 0, 154}}); // +26/255 at GL (0,0)
    const fs::path dir = idiff_dir();
    SECTION("signed: A - B is negative where B is brighter, written as 0 in a PNG") {
        const std::string out = (dir / "o_signed.png").string();
        ffc::idiff_main({"-o", out, base, brighter});
        auto img = ffc::read_image(out);
        REQUIRE(img.ok());
        CHECK(img->rgba8[0] == 0);
        CHECK(img->rgba8[4] == 0);
    }
    SECTION("absolute and scaled in EXR: 26/255 * 2 at the changed pixel, 0 elsewhere") {
        const std::string out = (dir / "o_abs.exr").string();
        ffc::idiff_main({"-o", out, "-abs", "-scale", "2", base, brighter});
        auto img = ffc::read_image(out);
        REQUIRE(img.ok());
        REQUIRE(img->rgba_float.size() == 64);
        CHECK_THAT(img->rgba_float[0], Catch::Matchers::WithinAbs(2.0 * 26.0 / 255.0, 1e-6));
        CHECK(img->rgba_float[4] == 0.0f);
    }
    SECTION("-od writes nothing for identical images") {
        const std::string out = (dir / "o_none.png").string();
        fs::remove(out);
        CHECK(ffc::idiff_main({"-o", out, "-od", base, base}).exit_code == 0);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("an 8-bit file compares as OpenImageIO's floats of it: every value under every alpha, exactly", "[idiff]") {
    // diff keeps an 8-bit file's bytes and converts each value as it compares; OpenImageIO converts when it reads
    // floats. A PNG with every red, green and blue value under every alpha (associated on reading, as idiff reads
    // it), against the float EXR oiiotool writes of it, must differ nowhere: a conversion that rounded one value
    // otherwise (bytes / 255 instead of bytes * (1 / 255): 378 of 1,024 values) shows as a max error above 0.
    const fs::path dir = idiff_dir();
    ffc::Image img;
    img.width = img.height = 256;
    img.rgba8.resize(std::size_t(256 * 256 * 4));
    for (int a = 0; a < 256; ++a)
        for (int v = 0; v < 256; ++v) {
            std::uint8_t* p = &img.rgba8[std::size_t((a * 256 + v) * 4)];
            p[0] = std::uint8_t(v), p[1] = std::uint8_t(255 - v), p[2] = std::uint8_t((v * 7) & 255), p[3] = std::uint8_t(a);
        }
    const std::string png = (dir / "every_value_alpha.png").string(), exr = (dir / "every_value_alpha.exr").string();
    REQUIRE(ffc::write_image(img, png).ok());
    std::filesystem::remove(exr);
    const std::string convert = "oiiotool '" + png + "' -d float -o '" + exr + "' 2>&1";
    INFO(convert);
    REQUIRE(std::system(convert.c_str()) == 0);
    const ffc::IdiffOutcome out = ffc::idiff_main({"-v", "-fail", "0", "-warn", "0", png, exr});
    CAPTURE(out.lines, out.error_lines);
    CHECK(out.exit_code == ffc::kIdiffPass);
    CHECK(std::find(out.lines.begin(), out.lines.end(), "  Max error  = 0") != out.lines.end());
    CHECK(std::find(out.lines.begin(), out.lines.end(), "  0 pixels (0%) over 0") != out.lines.end());
}

TEST_CASE("diff answers every check of tests/idiff/compare_text.sh as idiff 2.4.7 did: its recorded text and exit code",
          "[idiff]") {
    // In process, through idiff_main, whose lines the CLI prints as they are (compare_text.sh runs the CLI itself on
    // a sample of these checks, and the installed idiff on the same sample, to notice a new OpenImageIO).
    const fs::path source = fs::path(FFCONFORM_SOURCE_DIR) / "tests" / "idiff";
    const fs::path dir = idiff_dir() / "recorded-answers";
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& pair : fs::directory_iterator(source / "pairs")) fs::copy_file(pair.path(), dir / pair.path().filename());
    std::ofstream(dir / "not_an_image.png") << "hello\n";
    std::vector<std::pair<std::string, std::string>> answers; // key, recorded answer
    {
        std::ifstream in(source / "idiff-answers.txt");
        REQUIRE(in);
        for (std::string line; std::getline(in, line);) {
            if (line.rfind("#", 0) == 0) continue;
            if (line.rfind("> ", 0) == 0) answers.emplace_back(line.substr(2), "");
            else if (!answers.empty()) answers.back().second += line + "\n";
        }
    }
    REQUIRE(answers.size() >= 70);
    const fs::path before = fs::current_path();
    fs::current_path(dir); // the answers name the files as the checks give them, relative
    for (const auto& [key, recorded] : answers) {
        CAPTURE(key);
        const bool exit_only = key.rfind("rc ", 0) == 0; // a usage error: idiff prints its help, ours one line
        std::vector<std::string> args;
        std::istringstream words(exit_only ? key.substr(3) : key);
        for (std::string w; words >> w;) args.push_back(w);
        const ffc::IdiffOutcome out = ffc::idiff_main(args);
        std::string answer = "exit " + std::to_string(out.exit_code) + "\n";
        if (!exit_only)
            for (const auto& line : out.lines) answer += "| " + line + "\n";
        CHECK(answer == recorded);
    }
    fs::current_path(before);
}
