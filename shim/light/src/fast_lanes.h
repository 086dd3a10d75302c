// shim:fast's eight-lane arithmetic (AVX2 and FMA), shared by its vertex lighting (vertex_fast.cpp) and its
// per-pixel lighting (fragment_fast.cpp). Included inside namespace ffshim::fast_light and inside a
// `#pragma GCC target("avx2,fma")` region, after <immintrin.h>, <algorithm>, <cmath> and vertex_fast.h
// (PowTable).
#pragma once

namespace lanes {

using V = __m256;
constexpr int kLanes = 8;

inline V splat(float x) {
    return _mm256_set1_ps(x);
}
inline V zero() {
    return _mm256_setzero_ps();
}
inline V add(V a, V b) {
    return _mm256_add_ps(a, b);
}
inline V sub(V a, V b) {
    return _mm256_sub_ps(a, b);
}
inline V mul(V a, V b) {
    return _mm256_mul_ps(a, b);
}
// a*b + c
inline V madd(V a, V b, V c) {
    return _mm256_fmadd_ps(a, b, c);
}
// max/min hand on their second operand when the first is NaN: the possibly-NaN value goes first.
inline V max0(V x) {
    return _mm256_max_ps(x, zero());
}
inline V clamp01(V x) {
    return _mm256_min_ps(_mm256_max_ps(x, zero()), splat(1.0f));
}
// x where mask, else 0
inline V select(V mask, V x) {
    return _mm256_and_ps(mask, x);
}
inline V greater(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_GT_OQ);
}

struct V3 {
    V x, y, z;
};
inline V3 splat3(glm::vec3 v) {
    return {splat(v.x), splat(v.y), splat(v.z)};
}
inline V dot(const V3& a, const V3& b) {
    return madd(a.x, b.x, madd(a.y, b.y, mul(a.z, b.z)));
}
inline V3 scale(const V3& a, V s) {
    return {mul(a.x, s), mul(a.y, s), mul(a.z, s)};
}
inline V3 minus(const V3& a, const V3& b) {
    return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)};
}
inline V3 times(const V3& a, const V3& b) {
    return {mul(a.x, b.x), mul(a.y, b.y), mul(a.z, b.z)};
}
inline V3 madd3(V s, const V3& a, const V3& c) {
    return {madd(s, a.x, c.x), madd(s, a.y, c.y), madd(s, a.z, c.z)};
}
inline V3 normalized(const V3& a) {
    return scale(a, _mm256_rsqrt_ps(dot(a, a)));
}

// x^e: for x in [0, 1] the two neighbouring samples, linearly interpolated; below 0 (and NaN) 0; above 1 (a
// normal longer than 1 without GL_NORMALIZE) powf, lane by lane (rare).
inline V pow_lookup(const PowTable& table, V x) {
    const V f = mul(clamp01(x), splat(static_cast<float>(kPowTableSize)));
    const __m256i i = _mm256_cvttps_epi32(f);
    const V t = sub(f, _mm256_cvtepi32_ps(i));
    const V a = _mm256_i32gather_ps(table.value.data(), i, 4);
    const V b = _mm256_i32gather_ps(table.value.data() + 1, i, 4);
    V result = madd(t, sub(b, a), a);
    if (const int above = _mm256_movemask_ps(greater(x, splat(1.0f)))) {
        alignas(32) float xs[kLanes], rs[kLanes];
        _mm256_store_ps(xs, x);
        _mm256_store_ps(rs, result);
        for (int lane = 0; lane < kLanes; ++lane)
            if (above & (1 << lane)) rs[lane] = std::min(std::pow(xs[lane], table.exponent), 3.0e38f);
        result = _mm256_load_ps(rs);
    }
    return result;
}

} // namespace lanes
