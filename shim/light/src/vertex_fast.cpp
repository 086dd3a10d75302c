// shim:fast's lighting, eight vertices per step (vertex_fast.h).
#include "vertex_fast.h"
#include "ffshim/target_avx2.h"

#include <algorithm>
#include <cmath>
#include <map>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace ffshim::fast_light {

std::shared_ptr<const PowTable> pow_table(float exponent) {
    thread_local std::map<float, std::shared_ptr<const PowTable>> kept;
    if (auto it = kept.find(exponent); it != kept.end()) return it->second;
    if (kept.size() >= 256) kept.clear(); // tables already handed out live on with their programs
    auto table = std::make_shared<PowTable>();
    table->exponent = exponent;
    for (int i = 0; i <= kPowTableSize; ++i)
        table->value[i] = exponent == 0.0f
                              ? 1.0f
                              : static_cast<float>(std::pow(double(i) / kPowTableSize, double(exponent)));
    table->value[kPowTableSize + 1] = table->value[kPowTableSize];
    kept.emplace(exponent, table);
    return table;
}

#if defined(__x86_64__)

FFSHIM_BEGIN_AVX2_FMA

#include "fast_lanes.h"

namespace {

using namespace lanes;

// One of M * (x, y, z, w) for column-major M: row r.
inline V row(const float m[16], int r, V x, V y, V z, V w) {
    return madd(splat(m[r]), x, madd(splat(m[4 + r]), y, madd(splat(m[8 + r]), z, mul(splat(m[12 + r]), w))));
}

// The lanes of one step, structure of arrays: what is read (position xyzw, normal xyz, colour rgba) and what is
// written back (clip xyzw, colour [face][which] rgba).
struct Lanes {
    V in[11];
    V out[4 + 16];
};

// Four-vectors of eight vertices to four lanes-vectors and back: rows[j] and rows[j + 4] share a 256-bit
// register (low and high half), then each half is a 4x4 transpose.
inline void transpose4(V& a, V& b, V& c, V& d) {
    const V t0 = _mm256_unpacklo_ps(a, b), t1 = _mm256_unpackhi_ps(a, b);
    const V t2 = _mm256_unpacklo_ps(c, d), t3 = _mm256_unpackhi_ps(c, d);
    a = _mm256_shuffle_ps(t0, t2, 0x44);
    b = _mm256_shuffle_ps(t0, t2, 0xee);
    c = _mm256_shuffle_ps(t1, t3, 0x44);
    d = _mm256_shuffle_ps(t1, t3, 0xee);
}
// x, y, z, w of the four floats at each of src[0..7].
inline void load_transposed(const float* const src[kLanes], V* xyzw) {
    for (int j = 0; j < 4; ++j)
        xyzw[j] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(src[j])), _mm_loadu_ps(src[j + 4]), 1);
    transpose4(xyzw[0], xyzw[1], xyzw[2], xyzw[3]);
}
// The inverse for the first `count` of dst[0..7].
inline void store_transposed(V x, V y, V z, V w, float* const dst[kLanes], std::size_t count) {
    transpose4(x, y, z, w);
    const V rows[4] = {x, y, z, w};
    for (std::size_t j = 0; j < count; ++j)
        _mm_storeu_ps(dst[j], j < 4 ? _mm256_castps256_ps128(rows[j]) : _mm256_extractf128_ps(rows[j - 4], 1));
}

// What a step's lights read: the transformed normal, eye position and viewer vector, the materials per face
// (the vertex colour where colour material tracks the term); and what they add to.
struct Surface {
    V3 eye, n, eye_hat;
    V3 material[2][4]; // [face] ambient, diffuse, specular, emission
    int faces = 1;
};
struct Sums {
    V3 primary[2], secondary[2];
};

// One light's terms on the step's eight vertices, added to `sums`.
void add_light(const Program& p, const Light& L, const Surface& s, Sums& sums) {
    const V one = splat(1.0f);
    V3 vp;
    V d2 = zero(), inv_d = zero();
    if (L.kind.positional) {
        vp = minus(splat3(L.position), s.eye);
        d2 = dot(vp, vp);
        inv_d = _mm256_rsqrt_ps(d2);
        vp = scale(vp, inv_d);
    } else {
        vp = splat3(L.vp_inf);
    }
    V att = one;
    const bool attenuates = L.kind.spot || L.kind.attenuated;
    if (L.kind.spot) {
        const V cos_angle = _mm256_xor_ps(dot(vp, splat3(L.spot_dir)), splat(-0.0f));
        att = select(greater(cos_angle, splat(L.cos_cutoff)), L.spot_pow ? pow_lookup(*L.spot_pow, cos_angle) : one);
    }
    if (L.kind.attenuated) {
        const V d = mul(d2, inv_d);
        const V denominator = madd(splat(L.k.z), d2, madd(splat(L.k.y), d, splat(L.k.x)));
        att = mul(att, _mm256_rcp_ps(denominator));
    }
    // shim:spec's limits: a NaN factor (a light at the vertex or 1e30 away: 0 * inf) drops the light's terms
    // instead of poisoning the sum; a zero denominator's +inf becomes 1e30 (the lit terms clamp to 1).
    if (attenuates) att = _mm256_min_ps(max0(att), splat(1e30f));
    const V nl = dot(s.n, vp);
    V nh = zero();
    if (p.shiny && p.reflect) {
        const V3 r = minus(scale(s.n, add(nl, nl)), vp);
        nh = p.local_viewer ? _mm256_xor_ps(dot(r, s.eye_hat), splat(-0.0f)) : r.z;
    } else if (p.shiny) {
        V3 h;
        if (p.local_viewer) h = normalized(minus(vp, s.eye_hat));
        else if (L.kind.positional) h = normalized({vp.x, vp.y, add(vp.z, one)});
        else h = splat3(L.half_inf);
        nh = dot(s.n, h);
    }
    for (int f = 0; f < s.faces; ++f) {
        const V x = f ? _mm256_xor_ps(nl, splat(-0.0f)) : nl;
        const V y = (f && !p.reflect) ? _mm256_xor_ps(nh, splat(-0.0f)) : nh;
        V diffuse = max0(x);
        V specular = select(greater(x, zero()), p.shiny ? pow_lookup(*p.shine_pow[f], y) : one);
        V3 ambient = times(splat3(L.color[0]), s.material[f][0]);
        if (attenuates) {
            diffuse = mul(diffuse, att);
            specular = mul(specular, att);
            ambient = scale(ambient, att);
        }
        V3& primary = sums.primary[f];
        primary = madd3(one, ambient, primary);
        primary = madd3(diffuse, times(splat3(L.color[1]), s.material[f][1]), primary);
        V3& to = p.separate ? sums.secondary[f] : primary;
        to = madd3(specular, times(splat3(L.color[2]), s.material[f][2]), to);
    }
}

void light_lanes(const Program& p, Lanes& lanes) {
    auto load = [&](int k) { return lanes.in[k]; };
    auto store = [&](int k, V v) { lanes.out[k] = v; };
    const V px = load(0), py = load(1), pz = load(2), pw = load(3);
    for (int r = 0; r < 4; ++r) store(r, row(p.mvp, r, px, py, pz, pw));
    Surface s;
    s.eye = {row(p.mv, 0, px, py, pz, pw), row(p.mv, 1, px, py, pz, pw), row(p.mv, 2, px, py, pz, pw)};
    const V3 normal_in{load(4), load(5), load(6)};
    s.n = {dot(normal_in, splat3({p.inv[0], p.inv[1], p.inv[2]})), dot(normal_in, splat3({p.inv[4], p.inv[5], p.inv[6]})),
           dot(normal_in, splat3({p.inv[8], p.inv[9], p.inv[10]}))};
    if (p.normalize) s.n = normalized(s.n);
    else if (p.normal_scale != 1.0f) s.n = scale(s.n, splat(p.normal_scale));
    s.eye_hat = p.local_viewer ? normalized(s.eye) : V3{zero(), zero(), zero()};
    const V3 vertex_rgb{load(7), load(8), load(9)};
    const V vertex_alpha = load(10);
    V alpha[2];
    for (int f = 0; f < 2; ++f) {
        for (int t = 0; t < 4; ++t)
            s.material[f][t] = (p.cm_mask >> (f * 4 + t)) & 1u ? vertex_rgb : splat3(glm::vec3(p.material[f][t]));
        alpha[f] = (p.cm_mask >> (f * 4 + 1)) & 1u ? vertex_alpha : splat(p.material[f][1].w);
    }
    s.faces = p.two_side ? 2 : 1;
    Sums sums;
    for (int f = 0; f < s.faces; ++f) { // the scene colour: ambient * material ambient + emission
        sums.primary[f] = madd3(splat(1.0f), times(splat3(p.lm_ambient), s.material[f][0]), s.material[f][3]);
        sums.secondary[f] = {zero(), zero(), zero()};
    }
    for (const Light& L : p.lights) add_light(p, L, s, sums);
    for (int f = 0; f < 2; ++f) {
        const int src = p.two_side ? f : 0;
        const int k = 4 + f * 8;
        const V3& primary = sums.primary[src];
        const V3& secondary = sums.secondary[src];
        store(k + 0, clamp01(primary.x));
        store(k + 1, clamp01(primary.y));
        store(k + 2, clamp01(primary.z));
        store(k + 3, clamp01(alpha[src]));
        store(k + 4, p.separate ? clamp01(secondary.x) : zero());
        store(k + 5, p.separate ? clamp01(secondary.y) : zero());
        store(k + 6, p.separate ? clamp01(secondary.z) : zero());
        store(k + 7, splat(1.0f));
    }
}

} // namespace

void run(const Program& program, const VertexIn* in, VertexOut* out, std::size_t n) {
    Lanes lanes;
    for (std::size_t base = 0; base < n; base += kLanes) {
        const std::size_t count = std::min<std::size_t>(kLanes, n - base);
        const float* position[kLanes];
        const float* normal[kLanes]; // xyz and the colour's r, which the w row ignores
        const float* color[kLanes];
        for (int j = 0; j < kLanes; ++j) {
            const VertexIn& v = in[base + std::min<std::size_t>(j, count - 1)]; // the tail repeats the last vertex
            position[j] = &v.position.x;
            normal[j] = &v.normal.x;
            color[j] = &v.color.x;
        }
        V normal_xyzw[4];
        load_transposed(position, lanes.in);
        load_transposed(normal, normal_xyzw);
        load_transposed(color, lanes.in + 7);
        lanes.in[4] = normal_xyzw[0];
        lanes.in[5] = normal_xyzw[1];
        lanes.in[6] = normal_xyzw[2];
        light_lanes(program, lanes);
        // clip and colour [face][which]; the per-pixel varyings of VertexOut are not read where this runs.
        float* dst[kLanes];
        for (int k = 0; k < 5; ++k) {
            for (std::size_t j = 0; j < count; ++j) {
                VertexOut& vo = out[base + j];
                dst[j] = k == 0 ? &vo.clip.x : &vo.color[(k - 1) / 2][(k - 1) % 2].x;
            }
            const V* rows = lanes.out + 4 * k;
            store_transposed(rows[0], rows[1], rows[2], rows[3], dst, count);
        }
    }
}

FFSHIM_END_AVX2_FMA

#else

void run(const Program&, const VertexIn*, VertexOut*, std::size_t) {}

#endif

} // namespace ffshim::fast_light
