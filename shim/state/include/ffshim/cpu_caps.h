// The CPU features the shim depends on, decided once: when a context is created (the drop-in's
// OSMesaCreateContext*), from CPUID and GALLIUM_OVERRIDE_CPU_CAPS, then carried in its Arithmetic to the
// vertex, fragment and raster stages, which ask nothing of the CPU themselves. Two questions, two answers:
//   - which of the shim's compiled code paths this CPU executes (CpuCaps::detected, CPUID only: an
//     override never makes an instruction legal or illegal);
//   - which arithmetic Mesa's llvmpipe uses, and so the Mesa profiles reproduce (CpuCaps::mesa: what
//     util_cpu_caps holds after u_cpu_detect.c's check_cpu_caps_override).
// Plain functions of plain data, so that ffconform's report of Mesa's caps (reference/) can ask the same
// object: detect_cpu_caps() and cpu_feature_names().
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ffshim {

// x86 features, as util_cpu_caps names them (has_sse4_1, has_avx, ...), and BMI2 for the shim's own
// sixteen-pixel loop. All false elsewhere than x86.
struct CpuFeatures {
    bool sse4_1 = false, avx = false, avx2 = false, fma = false, f16c = false, bmi2 = false;
    bool avx512f = false, avx512vl = false, avx512bw = false, avx512dq = false;

    // The shim's code compiled for AVX2 + FMA (shim:fast, the fused raster loops, lp_pow's vfmadd) runs.
    constexpr bool avx2_fma() const noexcept { return avx2 && fma; }
    // ... and its code compiled for AVX-512 F, VL, BW, DQ with BMI2 (shim:fast's sixteen-pixel loop).
    constexpr bool avx512() const noexcept { return avx2_fma() && bmi2 && avx512f && avx512vl && avx512bw && avx512dq; }
    constexpr bool operator==(const CpuFeatures&) const = default;
};

struct CpuCaps {
    CpuFeatures detected; // CPUID: what this CPU executes
    CpuFeatures mesa;     // detected, lowered by GALLIUM_OVERRIDE_CPU_CAPS as Mesa lowers util_cpu_caps

    // llvmpipe fuses multiply-adds (viewport, interpolation, lp_pow) where Mesa sees FMA, which it clears
    // with AVX ("sse4.1" and below): the Mesa profiles' Arithmetic::fma.
    constexpr bool llvmpipe_fma() const noexcept { return mesa.avx && mesa.fma && detected.fma; }
    // shim:fast's sixteen-pixel loop: AVX-512 that Mesa would see too ("avx" turns it off, as for Mesa) and
    // that this CPU executes: Arithmetic::avx512.
    constexpr bool fast_avx512() const noexcept {
        return llvmpipe_fma() && mesa.avx512f && mesa.avx512vl && mesa.avx512bw && mesa.avx512dq && detected.avx512();
    }
    constexpr bool operator==(const CpuCaps&) const = default;
};

// CPUID's answer (__builtin_cpu_supports), nothing overridden.
CpuFeatures detect_cpu_features() noexcept;

// check_cpu_caps_override: a level name clears every feature above it -- "nosse", "sse", "sse2", "sse3",
// "ssse3" and "sse4.1" clear AVX and with it AVX2, F16C, FMA and AVX-512 (and "ssse3" and below SSE4.1
// too); "avx" clears AVX-512 only. It never adds a feature the CPU lacks; any other value (or none, or
// empty) changes nothing, as in Mesa. BMI2 is not Mesa's to clear.
CpuFeatures lower_by_override(CpuFeatures detected, std::string_view override_caps) noexcept;

// Both answers for a CPU and an override value (nullptr: the variable unset).
CpuCaps cpu_caps(const CpuFeatures& detected, const char* override_caps) noexcept;

// This CPU under this process's GALLIUM_OVERRIDE_CPU_CAPS: what a context is created with.
CpuCaps detect_cpu_caps() noexcept;

// The set features by util_cpu_caps' names, in this order: "sse4.1", "avx", "avx2", "fma", "f16c", "bmi2",
// "avx512f", "avx512vl", "avx512bw", "avx512dq" (for reports).
std::vector<std::string> cpu_feature_names(const CpuFeatures& features);

} // namespace ffshim
