// A helper of tests/capture: executes a frame's call stream (frame-NNNN.calls, docs/calls.md) on Mesa through
// the reference backend, from GL's initial state, and writes the frame as RGBA8, the bottom row first, as the
// capture layer writes frame-NNNN.rgba. usage: capture_replay STREAM OUT. Exit 0, or 1 with the error.
#include "ffconform/backend.h"
#include "ffconform/calls.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: capture_replay STREAM OUT\n");
        return 1;
    }
    std::ifstream in(argv[1], std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto stream = ffc::calls::parse_stream(text, argv[1]);
    if (!stream) {
        std::fprintf(stderr, "capture_replay: %s\n", stream.error().message.c_str());
        return 1;
    }
    auto spec = ffc::parse_backend_name("mesa");
    ffc::OpenError open_error;
    auto backend = spec ? ffc::open_osmesa_backend(*spec, open_error) : nullptr;
    if (!backend) {
        std::fprintf(stderr, "capture_replay: %s\n", open_error.message.c_str());
        return 1;
    }
    ffc::Image image = ffc::blank_image(stream->header.width, stream->header.height);
    std::vector<GLenum> errors;
    if (auto status = backend->execute_into(*stream, false, image, errors); !status) {
        std::fprintf(stderr, "capture_replay: %s\n", status.error().message.c_str());
        return 1;
    }
    std::ofstream out(argv[2], std::ios::binary);
    out.write(reinterpret_cast<const char*>(image.rgba8.data()),
              static_cast<std::streamsize>(image.rgba8.size()));
    return out ? 0 : 1;
}
