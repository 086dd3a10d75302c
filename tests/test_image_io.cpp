// read_image / write_image: round trips, orientation, channel expansion, error text.
#include "ffconform/image_io.h"

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;

namespace {

fs::path io_dir() {
    fs::path d = fs::path(FFCONFORM_BINARY_DIR) / "test-image-io";
    fs::create_directories(d);
    return d;
}

ffc::Image gradient(int w, int h) {
    ffc::Image img;
    img.width = w;
    img.height = h;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            img.rgba8.insert(img.rgba8.end(), {std::uint8_t(x * 40), std::uint8_t(y * 60), std::uint8_t(x + y), std::uint8_t(200 + x)});
            img.rgba_float.insert(img.rgba_float.end(), {0.1f * float(x), -1.5f + float(y), y ? 3.0e-8f : 1e6f, 1.0f});
        }
    return img;
}

} // namespace

TEST_CASE("a PNG round trip keeps 8-bit values exactly and stores GL row 0 as the last file row", "[image_io]") {
    const auto img = gradient(4, 3);
    const std::string path = (io_dir() / "round.png").string();
    REQUIRE(ffc::write_image(img, path).ok());
    auto back = ffc::read_image(path);
    REQUIRE(back.ok());
    CHECK(back->width == 4);
    CHECK(back->height == 3);
    CHECK(back->rgba8 == img.rgba8);
    CHECK(back->rgba_float.empty());
    CHECK(back->coverage.empty());

    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    REQUIRE(in);
    std::vector<std::uint8_t> raw(4 * 3 * 4);
    REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, raw.data()));
    // File row 2 (the last) is GL row 0: its G is 0; file row 0 is GL row 2: G = 120.
    CHECK(raw[(2 * 4 + 1) * 4 + 1] == 0);
    CHECK(raw[(0 * 4 + 1) * 4 + 1] == 120);
}

TEST_CASE("an EXR round trip keeps float values exactly, beyond half precision", "[image_io]") {
    const auto img = gradient(3, 2);
    const std::string path = (io_dir() / "round.exr").string();
    REQUIRE(ffc::write_image(img, path).ok());
    auto back = ffc::read_image(path);
    REQUIRE(back.ok());
    REQUIRE(back->rgba_float.size() == img.rgba_float.size());
    CHECK(back->rgba_float == img.rgba_float);
    // rgba8 derives from the floats: clamp to [0, 1], round(v * 255). x = 2: 0.2 -> 51.
    CHECK(back->rgba8[2 * 4] == 51);
    CHECK(back->rgba8[1] == 0);   // -1.5 clamps to 0
    CHECK(back->rgba8[2] == 255); // 1e6 clamps to 255
}

TEST_CASE("an EXR holds premultiplied alpha, as OpenEXR and OpenImageIO's readers expect, and reads back straight",
          "[image_io][alpha]") {
    ffc::Image img;
    img.width = 2;
    img.height = 1;
    img.rgba8 = {51, 102, 153, 128, 200, 100, 50, 0};
    img.rgba_float = {0.2f, 0.4f, 0.6f, 0.5f, 0.8f, 0.4f, 0.2f, 0.0f};
    const std::string path = (io_dir() / "alpha.exr").string();
    REQUIRE(ffc::write_image(img, path).ok());
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    std::vector<float> raw(8);
    REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, raw.data()));
    // What any OpenEXR reader sees: colour times alpha; alpha 0 leaves no colour.
    CHECK(raw == std::vector<float>{0.2f * 0.5f, 0.4f * 0.5f, 0.6f * 0.5f, 0.5f, 0.0f, 0.0f, 0.0f, 0.0f});
    auto back = ffc::read_image(path);
    REQUIRE(back.ok());
    REQUIRE(back->rgba_float.size() == 8);
    for (std::size_t i = 0; i < 4; ++i) CHECK_THAT(back->rgba_float[i], Catch::Matchers::WithinULP(img.rgba_float[i], 1));
    CHECK(std::vector<float>(back->rgba_float.begin() + 4, back->rgba_float.end()) == std::vector<float>{0, 0, 0, 0});
}

TEST_CASE("grey, grey-alpha and RGB files expand to RGBA", "[image_io]") {
    const auto [channels, expected] = GENERATE(table<int, std::array<int, 4>>({
        {1, {77, 77, 77, 255}}, {2, {77, 77, 77, 99}}, {3, {77, 99, 11, 255}},
    }));
    CAPTURE(channels);
    const std::string path = (io_dir() / ("ch" + std::to_string(channels) + ".png")).string();
    {
        auto out = OIIO::ImageOutput::create(path);
        REQUIRE(out);
        OIIO::ImageSpec spec(1, 1, channels, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:UnassociatedAlpha", 1); // store the bytes as given
        REQUIRE(out->open(path, spec));
        const std::uint8_t px[3] = {77, 99, 11};
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, px));
        out->close();
    }
    auto img = ffc::read_image(path);
    REQUIRE(img.ok());
    REQUIRE(img->rgba8.size() == 4);
    CHECK(std::array<int, 4>{img->rgba8[0], img->rgba8[1], img->rgba8[2], img->rgba8[3]} == expected);
}

TEST_CASE("a 16-bit PNG reads into rgba8 by rounding", "[image_io]") {
    const std::string path = (io_dir() / "sixteen.png").string();
    {
        auto out = OIIO::ImageOutput::create(path);
        REQUIRE(out);
        OIIO::ImageSpec spec(1, 1, 4, OIIO::TypeDesc::UINT16);
        spec.attribute("oiio:UnassociatedAlpha", 1);
        REQUIRE(out->open(path, spec));
        // 33025 / 65535 * 255 = 128.502 -> 129; 32767 -> 127.498 -> 127
        const std::uint16_t px[4] = {0, 65535, 33025, 32767};
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT16, px));
        out->close();
    }
    auto img = ffc::read_image(path);
    REQUIRE(img.ok());
    CHECK(std::array<int, 4>{img->rgba8[0], img->rgba8[1], img->rgba8[2], img->rgba8[3]} ==
          std::array<int, 4>{0, 255, 129, 127});
}

TEST_CASE("reading a missing file names it and OpenImageIO's reason", "[image_io]") {
    const std::string path = (io_dir() / "no-such.png").string();
    auto img = ffc::read_image(path);
    REQUIRE_FALSE(img.ok());
    CHECK(img.error().message == path + ": error: cannot read image: Could not open file \"" + path + "\"");
}

TEST_CASE("writing to an unknown extension names it and the formats that work", "[image_io]") {
    ffc::Image img;
    img.width = img.height = 1;
    img.rgba8 = {1, 2, 3, 4};
    auto s = ffc::write_image(img, "frame.zzz");
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message == "frame.zzz: error: cannot write image: unknown extension \".zzz\"; use .png, .exr, .tif or .ppm");
    CHECK_FALSE(fs::exists("frame.zzz"));
}
