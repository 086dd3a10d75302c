// Per-pixel lighting of the exact profiles (llvmpipe with and without FMA, softpipe) eight fragments at a time in
// AVX2 lanes: fragment_program.h's program and lp_pow_impl.h's pow instantiated on an eight-lane float whose
// operations are the scalar ones lane by lane (IEEE add, sub, mul, div, sqrt, each correctly rounded; no fusing but
// lp_pow's fused model), so every lane gets the scalar program's bits (tests/test_fragment_lanes.cpp). Compiled for
// AVX2 and FMA (ffshim/target_avx2.h); FragmentLighting runs it only where Arithmetic::cpu.avx2_fma().
#include "fragment_data.h"
#include "ffshim/target_avx2.h"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace ffshim::fragment_detail {

#if defined(__x86_64__)

FFSHIM_BEGIN_AVX2_FMA

namespace {

#include "lanes_f8.h"
#include "lp_pow_impl.h"
#include "fragment_program.h"

// ---- the models, as fragment_light.cpp's scalar ones ---------------------------------------------------

// llvmpipe's, its pow fused or not (Arithmetic::fma).
template <bool Fused>
struct LanesLlvmpipe {
    using F = float;
    using T = F8;
    static T dot3(const Vec3<T>& a, const Vec3<T>& b) { return dot3_llvmpipe(a, b); }
    static T pow(T x, F y) { return lp_pow_t<Fused>(x, y); }
    static T rsq(T x) { return rsq_div(x); }
};
using LanesLlvmpipeFma = LanesLlvmpipe<true>;
using LanesLlvmpipeNoFma = LanesLlvmpipe<false>;
struct LanesSoftpipe {
    using F = float;
    using T = F8;
    static T dot3(const Vec3<T>& a, const Vec3<T>& b) { return dot3_tgsi(a, b); }
    static T pow(T x, F y) { // powf, lane by lane
        alignas(32) float lanes[8];
        _mm256_store_ps(lanes, x.v);
        for (float& l : lanes) l = std::pow(l, y);
        return F8(_mm256_load_ps(lanes));
    }
    static T rsq(T x) { return rsq_div(x); }
};

template <class Ar>
void shade_lanes(const Data<float>& s, const float* const* varying, int n, bool front, float* const* rgba) noexcept {
    LightFn<Ar> fns[8] = {};
    for (int k = 0; k < s.count; ++k) fns[k] = pick<Ar>(s.light[k].kind, s.reflect);
    for (int j = 0; j < n; j += 8) { // the arrays are padded to eight
        auto load = [&](int k) { return F8(_mm256_loadu_ps(varying[k] + j)); };
        const Vec3<F8> position{load(0), load(1), load(2)};
        const Vec3<F8> normal{load(3), load(4), load(5)};
        const Vec4<F8> color{{load(6), load(7), load(8), load(9)}};
        const Vec4<F8> out = shade_core<Ar>(s, fns, position, normal, color, front, nullptr);
        for (int c = 0; c < 4; ++c) _mm256_storeu_ps(rgba[c] + j, out[c].v);
    }
}

} // namespace

SpanProgram span_program_avx2(LaneModel model) noexcept {
    switch (model) {
    case LaneModel::llvmpipe_fma: return &shade_lanes<LanesLlvmpipeFma>;
    case LaneModel::llvmpipe_no_fma: return &shade_lanes<LanesLlvmpipeNoFma>;
    case LaneModel::softpipe: return &shade_lanes<LanesSoftpipe>;
    }
    return nullptr;
}

FFSHIM_END_AVX2_FMA

#else

SpanProgram span_program_avx2(LaneModel) noexcept { return nullptr; }

#endif

} // namespace ffshim::fragment_detail
