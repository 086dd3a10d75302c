// An eight-lane float (AVX2) whose operations are the scalar ones lane by lane: IEEE add, sub, mul, div and sqrt, each
// correctly rounded, comparisons ordered as C++'s, no fusing but mad<true>'s. Instantiating a scalar model's template
// on F8 (lp_pow_impl.h, fragment_program.h, rs_fog.cpp's factor) gives every lane the scalar code's bits.
// Included, as lp_pow_impl.h is, inside an AVX2+FMA region (ffshim/target_avx2.h) and the includer's namespace.
#pragma once

// ---- eight lanes of float --------------------------------------------------------------------------

struct F8 {
    __m256 v;
    F8() = default;
    F8(float x) : v(_mm256_set1_ps(x)) {} // a uniform, broadcast (implicit: mixed expressions read as the scalar's)
    explicit F8(__m256 x) : v(x) {}
};
struct M8 { // a comparison's lanes: all ones where true
    __m256 v;
};

inline F8 operator+(F8 a, F8 b) { return F8(_mm256_add_ps(a.v, b.v)); }
inline F8 operator-(F8 a, F8 b) { return F8(_mm256_sub_ps(a.v, b.v)); }
inline F8 operator*(F8 a, F8 b) { return F8(_mm256_mul_ps(a.v, b.v)); }
inline F8 operator/(F8 a, F8 b) { return F8(_mm256_div_ps(a.v, b.v)); }
inline F8 operator-(F8 a) { return F8(_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))); } // the sign bit, as -x
// Ordered compares, as C++'s on float: false where a lane is NaN.
inline M8 operator<(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline M8 operator>(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline M8 operator>=(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
inline M8 operator==(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
inline M8 operator|(M8 a, M8 b) { return {_mm256_or_ps(a.v, b.v)}; }

inline F8 sel(M8 m, F8 a, F8 b) { return F8(_mm256_blendv_ps(b.v, a.v, m.v)); }
inline bool any(M8 m) { return _mm256_movemask_ps(m.v) != 0; }
inline M8 is_nan(F8 x) { return {_mm256_cmp_ps(x.v, x.v, _CMP_UNORD_Q)}; }
inline F8 vsqrt(F8 x) { return F8(_mm256_sqrt_ps(x.v)); }
inline F8 floor_of(F8 x) { return F8(_mm256_round_ps(x.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)); }
// std::fmax(x, 0) (glibc): maxss's rule, x > 0 ? x : +0, so NaN and -0 give +0; std::fmin(y, 1) likewise
// y < 1 ? y : 1, NaN never reaching it.
inline F8 max0(F8 x) { return F8(_mm256_max_ps(x.v, _mm256_setzero_ps())); }
inline F8 sat(F8 x) { return F8(_mm256_min_ps(max0(x).v, _mm256_set1_ps(1.0f))); }
template <bool Fma>
inline F8 mad(F8 a, F8 b, F8 c) {
    if constexpr (Fma) return F8(_mm256_fmadd_ps(a.v, b.v, c.v));
    else return a * b + c;
}
// lp_pow_impl.h's bit steps, as its scalar ones.
inline F8 exponent_of(F8 x) {
    const __m256i bits = _mm256_castps_si256(x.v);
    const __m256i e = _mm256_srli_epi32(_mm256_and_si256(bits, _mm256_set1_epi32(0x7f800000)), 23);
    return F8(_mm256_cvtepi32_ps(_mm256_sub_epi32(e, _mm256_set1_epi32(127))));
}
inline F8 mantissa_of(F8 x) {
    const __m256i bits = _mm256_castps_si256(x.v);
    return F8(_mm256_castsi256_ps(
        _mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f800000))));
}
inline F8 pow2_of_int(F8 i) {
    const __m256i k = _mm256_add_epi32(_mm256_cvttps_epi32(i.v), _mm256_set1_epi32(127));
    return F8(_mm256_castsi256_ps(_mm256_slli_epi32(k, 23)));
}
