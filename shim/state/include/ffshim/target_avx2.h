// A region of a file compiled for AVX2 and FMA, whatever the file's own flags: the shim's x86 paths that run
// only where cpu_caps.h found both. GCC spells it `#pragma GCC target`, which clang ignores; clang (the fuzz
// preset's compiler) spells it `#pragma clang attribute`. Open the region after the system headers it uses
// (<immintrin.h> and the standard library), so that only the shim's own functions get the attribute.
#pragma once

#if defined(__clang__)
#define FFSHIM_BEGIN_AVX2_FMA _Pragma("clang attribute push(__attribute__((target(\"avx2,fma\"))), apply_to = function)")
#define FFSHIM_END_AVX2_FMA _Pragma("clang attribute pop")
#else
#define FFSHIM_BEGIN_AVX2_FMA _Pragma("GCC push_options") _Pragma("GCC target(\"avx2,fma\")")
#define FFSHIM_END_AVX2_FMA _Pragma("GCC pop_options")
#endif
