// A fuzz target's entry point as a plain program: feeds each named file, and each file in each named
// folder (sorted, so a run is repeatable), to LLVMFuzzerTestOneInput once. The normal builds replay the
// seed corpora and every saved finding (tests/fuzz/regressions/<target>/) with it as CTest tests; a
// finding aborts, as it does under libFuzzer.
#include "fuzz_check.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::fprintf(stderr, "%s: error: cannot open the input\n", path.c_str());
        std::exit(2);
    }
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE|FOLDER...: runs the fuzz target once on each input\n", argv[0]);
        return 2;
    }
    std::vector<fs::path> inputs;
    for (int i = 1; i < argc; ++i) {
        const fs::path arg = argv[i];
        std::error_code ec;
        if (fs::is_directory(arg, ec)) {
            std::vector<fs::path> files;
            for (const auto& entry : fs::directory_iterator(arg))
                if (entry.is_regular_file()) files.push_back(entry.path());
            std::sort(files.begin(), files.end());
            inputs.insert(inputs.end(), files.begin(), files.end());
        } else if (fs::is_regular_file(arg, ec)) {
            inputs.push_back(arg);
        } else {
            std::fprintf(stderr, "%s: error: not a file or folder; expected an input or a folder of inputs\n", argv[i]);
            return 2;
        }
    }
    for (const auto& path : inputs) {
        const std::vector<std::uint8_t> bytes = read_file(path);
        // Print the input first: a finding aborts in the call below, and the log then names it.
        std::fprintf(stderr, "replaying %s (%zu bytes)\n", path.c_str(), bytes.size());
        // An empty file still gets a valid pointer, as libFuzzer gives it.
        static const std::uint8_t none = 0;
        LLVMFuzzerTestOneInput(bytes.empty() ? &none : bytes.data(), bytes.size());
    }
    std::fprintf(stderr, "replayed %zu inputs, no finding\n", inputs.size());
    return 0;
}
