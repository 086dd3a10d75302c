#include "ffconform/backend.h"

#include <cstdlib>

namespace ffc {

// llvmpipe's gallivm picks its vector width and whether it fuses multiply-adds from these features
// (util_get_cpu_caps); GALLIUM_OVERRIDE_CPU_CAPS replaces what it detects (MESA-FACTS.md, "Raster").
std::vector<std::string> arithmetic_cpu_caps() {
    std::vector<std::string> caps;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("sse4.1")) caps.emplace_back("sse4.1");
    if (__builtin_cpu_supports("avx")) caps.emplace_back("avx");
    if (__builtin_cpu_supports("avx2")) caps.emplace_back("avx2");
    if (__builtin_cpu_supports("fma")) caps.emplace_back("fma");
    if (__builtin_cpu_supports("f16c")) caps.emplace_back("f16c");
    if (__builtin_cpu_supports("avx512f")) caps.emplace_back("avx512f");
#endif
    if (const char* override_caps = std::getenv("GALLIUM_OVERRIDE_CPU_CAPS"); override_caps && *override_caps)
        caps.push_back(std::string("override=") + override_caps);
    if (const char* width = std::getenv("LP_NATIVE_VECTOR_WIDTH"); width && *width)
        caps.push_back(std::string("vector_width=") + width);
    return caps;
}

} // namespace ffc
