#include "ffconform/backend.h"

#include "ffshim/cpu_caps.h"

#include <cstdlib>
#include <set>

namespace ffc {

// llvmpipe's gallivm picks its vector width and whether it fuses multiply-adds from these features
// (util_get_cpu_caps); GALLIUM_OVERRIDE_CPU_CAPS lowers what it detects (docs/mesa-facts.md, "Raster
// (llvmpipe)"). The features come from the one place that decides them (ffshim/cpu_caps.h); the report
// lists those that change llvmpipe's arithmetic, as detected, and the override as set.
std::vector<std::string> arithmetic_cpu_caps() {
    static const std::set<std::string> kArithmetic = {"sse4.1", "avx", "avx2", "fma", "f16c", "avx512f"};
    std::vector<std::string> caps;
    for (const std::string& name : ffshim::cpu_feature_names(ffshim::detect_cpu_caps().detected))
        if (kArithmetic.count(name)) caps.push_back(name);
    if (const char* override_caps = std::getenv("GALLIUM_OVERRIDE_CPU_CAPS"); override_caps && *override_caps)
        caps.push_back(std::string("override=") + override_caps);
    if (const char* width = std::getenv("LP_NATIVE_VECTOR_WIDTH"); width && *width)
        caps.push_back(std::string("vector_width=") + width);
    return caps;
}

} // namespace ffc
