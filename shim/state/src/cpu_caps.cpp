#include "ffshim/cpu_caps.h"

#include <cstdlib>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace ffshim {

CpuFeatures detect_cpu_features() noexcept {
    CpuFeatures f;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init(); // callable before libgcc's constructor has run (a context made from a static initialiser)
    f.sse4_1 = __builtin_cpu_supports("sse4.1");
    f.avx = __builtin_cpu_supports("avx");
    f.avx2 = __builtin_cpu_supports("avx2");
    f.fma = __builtin_cpu_supports("fma");
    // clang 14's __builtin_cpu_supports knows no "f16c" (the fuzz preset builds with it): CPUID leaf 1, ECX
    // bit 29, counted only where AVX is usable, as libgcc's cpuinfo counts it.
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    f.f16c = f.avx && __get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx & bit_F16C) != 0;
    f.bmi2 = __builtin_cpu_supports("bmi2");
    f.avx512f = __builtin_cpu_supports("avx512f");
    f.avx512vl = __builtin_cpu_supports("avx512vl");
    f.avx512bw = __builtin_cpu_supports("avx512bw");
    f.avx512dq = __builtin_cpu_supports("avx512dq");
#endif
    return f;
}

CpuFeatures lower_by_override(CpuFeatures f, std::string_view o) noexcept {
    // u_cpu_detect.c: each name clears the first feature above its level; clearing a feature then clears
    // every feature that needs it (SSE4.1 before AVX, AVX before AVX2/F16C/FMA/AVX-512, AVX-512F before the
    // other AVX-512 subsets).
    const bool below_sse4_1 = o == "nosse" || o == "sse" || o == "sse2" || o == "sse3" || o == "ssse3";
    if (below_sse4_1) f.sse4_1 = false;
    if (below_sse4_1 || o == "sse4.1") f.avx = false;
    if (o == "avx") f.avx512f = false;
    if (!f.sse4_1) f.avx = false;
    if (!f.avx) f.avx2 = f.f16c = f.fma = f.avx512f = false;
    if (!f.avx512f) f.avx512vl = f.avx512bw = f.avx512dq = false;
    return f;
}

CpuCaps cpu_caps(const CpuFeatures& detected, const char* override_caps) noexcept {
    return {detected, override_caps ? lower_by_override(detected, override_caps) : detected};
}

CpuCaps detect_cpu_caps() noexcept { return cpu_caps(detect_cpu_features(), std::getenv("GALLIUM_OVERRIDE_CPU_CAPS")); }

std::vector<std::string> cpu_feature_names(const CpuFeatures& f) {
    std::vector<std::string> names;
    const std::pair<bool, const char*> all[] = {{f.sse4_1, "sse4.1"}, {f.avx, "avx"},         {f.avx2, "avx2"},
                                                {f.fma, "fma"},       {f.f16c, "f16c"},       {f.bmi2, "bmi2"},
                                                {f.avx512f, "avx512f"}, {f.avx512vl, "avx512vl"},
                                                {f.avx512bw, "avx512bw"}, {f.avx512dq, "avx512dq"}};
    for (const auto& [set, name] : all)
        if (set) names.emplace_back(name);
    return names;
}

} // namespace ffshim
