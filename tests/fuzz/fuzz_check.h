// What the fuzz targets share: an invariant check that reports and aborts (libFuzzer and the replay
// tests both read an abort as a finding), and the entry point every target defines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

// A broken promise of the code under test: says which, where, and aborts, so that libFuzzer saves the
// input and the replay test fails.
#define FUZZ_CHECK(cond, ...)                                                                                   \
    do {                                                                                                        \
        if (!(cond)) {                                                                                          \
            std::fprintf(stderr, "%s:%d: fuzz invariant broken: %s: ", __FILE__, __LINE__, #cond);             \
            std::fprintf(stderr, __VA_ARGS__);                                                                  \
            std::fputc('\n', stderr);                                                                           \
            std::abort();                                                                                       \
        }                                                                                                       \
    } while (0)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
