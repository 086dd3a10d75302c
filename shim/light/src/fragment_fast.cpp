// shim:fast's per-pixel lighting, eight fragments per step (vertex_fast.h, "Per-pixel lighting").
#include "vertex_fast.h"
#include "ffshim/target_avx2.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace ffshim::fast_light {

namespace {
enum Term { kAmbient = 0, kDiffuse = 1, kSpecular = 2, kEmission = 3 };

glm::vec3 normalized_or_zero(glm::vec3 v) {
    const float length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    return length > 0.0f ? v / length : glm::vec3(0.0f);
}
} // namespace

FragmentProgram fragment_program(const LightingState& ls, SpecularModel specular) {
    FragmentProgram p;
    p.lighting = ls.enabled;
    p.two_side = ls.model.two_side;
    p.separate = ls.model.separate_specular;
    p.local_viewer = ls.model.local_viewer;
    p.reflect = specular == SpecularModel::phong;
    p.lm_ambient = glm::vec3(ls.model.ambient);
    const ffshim::Material* materials[2] = {&ls.front, &ls.back};
    for (int f = 0; f < 2; ++f) {
        const ffshim::Material& m = *materials[f];
        p.material[f][kAmbient] = m.ambient;
        p.material[f][kDiffuse] = m.diffuse;
        p.material[f][kSpecular] = m.specular;
        p.material[f][kEmission] = m.emission;
        if (m.shininess > 0.0f) p.shine_pow[f] = pow_table(m.shininess);
        p.tracked[f] = color_material_terms(ls, f ? GL_BACK : GL_FRONT);
    }
    for (const ffshim::Light& L : ls.lights) {
        if (!L.enabled) continue;
        FragmentLight u;
        // The program's keys, as the GLSL program that renders it on Mesa is chosen (ffshim/light_class.h).
        u.kind = classify_light(L);
        u.position = glm::vec3(L.position_eye);
        u.vp_dir = normalized_or_zero(u.position);
        u.spot_dir = normalized_or_zero(glm::vec3(L.spot_direction_eye));
        u.cos_cutoff = mesa_cos_cutoff(L.spot_cutoff);
        if (u.kind.spot && L.spot_exponent != 0.0f) u.spot_pow = pow_table(L.spot_exponent);
        u.k = {L.constant_attenuation, L.linear_attenuation, L.quadratic_attenuation};
        u.color[kAmbient] = glm::vec3(L.ambient);
        u.color[kDiffuse] = glm::vec3(L.diffuse);
        u.color[kSpecular] = glm::vec3(L.specular);
        p.lights.push_back(u);
    }
    return p;
}

#if defined(__x86_64__)

FFSHIM_BEGIN_AVX2_FMA

#include "fast_lanes.h"

namespace {

using namespace lanes;

// normalized() with one Newton step on the rsqrt estimate (relative error ~2^-22 instead of 1.5 * 2^-12): a
// fragment's n.h goes through pow with exponents up to 128, which turned the estimate's error into up to 4.6
// LSB at highlights (1.07 LSB with the step, at no measurable cost in `ffconform bench`).
inline V3 normalized_refined(const V3& a) {
    const V d = dot(a, a);
    const V r = _mm256_rsqrt_ps(d);
    return scale(a, mul(mul(splat(0.5f), r), sub(splat(3.0f), mul(d, mul(r, r)))));
}

// The fragment's values every light reads, and what the lights add to.
struct Fragment {
    V3 n, v, toward_eye;
    V3 m[4]; // ambient, diffuse, specular, emission
    const PowTable* shine = nullptr;
    V3 primary, specular;
};

// x^e from the table for x in [0, 1] (1 where the table is null: exponent 0); x above 1 is an estimate's
// excess.
inline V pow_or_one(const PowTable* table, V x) {
    return table ? pow_lookup(*table, _mm256_min_ps(splat(1.0f), x))
                 : splat(1.0f); // min(1, NaN) keeps NaN -> 0
}

void add_light(const FragmentProgram& p, const FragmentLight& L, Fragment& fr) {
    const V one = splat(1.0f);
    V3 vp;
    V att = one;
    if (L.kind.positional) {
        vp = minus(splat3(L.position), fr.v);
        const V d2 = dot(vp, vp);
        const V inv_d = _mm256_rsqrt_ps(d2);
        vp = scale(vp, inv_d);
        if (L.kind.attenuated) {
            const V d = mul(d2, inv_d);
            att = _mm256_rcp_ps(madd(madd(splat(L.k.z), d, splat(L.k.y)), d, splat(L.k.x)));
        }
    } else {
        vp = splat3(L.vp_dir);
    }
    if (L.kind.spot) {
        const V spot_cos = _mm256_xor_ps(dot(vp, splat3(L.spot_dir)), splat(-0.0f));
        const V inside = _mm256_cmp_ps(spot_cos, splat(L.cos_cutoff), _CMP_GE_OQ);
        att = select(inside, mul(att, pow_or_one(L.spot_pow.get(), spot_cos)));
    }
    // A NaN factor (a light at the fragment: 0 * inf) drops the light's terms; +inf becomes 1e30.
    if (L.kind.positional || L.kind.spot) att = _mm256_min_ps(max0(att), splat(1e30f));
    const V n_dot_vp = max0(dot(fr.n, vp));
    V n_dot_h;
    if (p.reflect) {
        const V3 r = minus(scale(fr.n, add(n_dot_vp, n_dot_vp)), vp);
        n_dot_h = max0(p.local_viewer ? dot(r, fr.toward_eye) : r.z);
    } else {
        n_dot_h = max0(dot(fr.n, normalized_refined({add(vp.x, fr.toward_eye.x), add(vp.y, fr.toward_eye.y),
                                                     add(vp.z, fr.toward_eye.z)})));
    }
    const V spec_factor = select(greater(n_dot_vp, zero()), pow_or_one(fr.shine, n_dot_h));
    const V3 lit = madd3(n_dot_vp, times(splat3(L.color[kDiffuse]), fr.m[kDiffuse]),
                         times(splat3(L.color[kAmbient]), fr.m[kAmbient]));
    fr.primary = madd3(att, lit, fr.primary);
    fr.specular =
        madd3(mul(att, spec_factor), times(splat3(L.color[kSpecular]), fr.m[kSpecular]), fr.specular);
}

// Fragments j0..j0+7 (their arrays hold them all).
void shade8(const FragmentProgram& p, const float* const* varying, int j0, bool front, float* const* rgba) {
    auto load = [&](int k) { return _mm256_loadu_ps(varying[k] + j0); };
    auto store = [&](int c, V x) { _mm256_storeu_ps(rgba[c] + j0, x); };
    const V3 color{load(6), load(7), load(8)};
    const V alpha = load(9);
    if (!p.lighting) {
        store(0, clamp01(color.x));
        store(1, clamp01(color.y));
        store(2, clamp01(color.z));
        store(3, clamp01(alpha));
        return;
    }
    Fragment fr;
    fr.n = normalized_refined({load(3), load(4), load(5)});
    const int face = (p.two_side && !front) ? 1 : 0;
    if (face) fr.n = scale(fr.n, splat(-1.0f));
    for (int t = 0; t < 4; ++t)
        fr.m[t] = (p.tracked[face] >> t) & 1u ? color : splat3(glm::vec3(p.material[face][t]));
    const V diffuse_alpha = (p.tracked[face] >> kDiffuse) & 1u ? alpha : splat(p.material[face][kDiffuse].w);
    fr.shine = p.shine_pow[face].get();
    fr.v = {load(0), load(1), load(2)};
    fr.toward_eye = p.local_viewer ? normalized(scale(fr.v, splat(-1.0f))) : V3{zero(), zero(), splat(1.0f)};
    fr.primary = madd3(splat(1.0f), times(splat3(p.lm_ambient), fr.m[kAmbient]), fr.m[kEmission]);
    fr.specular = {zero(), zero(), zero()};
    for (const FragmentLight& L : p.lights)
        add_light(p, L, fr);
    const V* primary[3] = {&fr.primary.x, &fr.primary.y, &fr.primary.z};
    const V* specular[3] = {&fr.specular.x, &fr.specular.y, &fr.specular.z};
    for (int c = 0; c < 3; ++c)
        store(c, p.separate ? add(clamp01(*primary[c]), clamp01(*specular[c]))
                            : clamp01(add(*primary[c], *specular[c])));
    store(3, clamp01(diffuse_alpha));
}

} // namespace

void shade_fragments(const FragmentProgram& p, const float* const* varying, int n, bool front,
                     float* const* rgba) {
    for (int j = 0; j < n; j += 8)
        shade8(p, varying, j, front, rgba); // the arrays are padded to eight
}

FFSHIM_END_AVX2_FMA

#else

void shade_fragments(const FragmentProgram&, const float* const*, int, bool, float* const*) {}

#endif

} // namespace ffshim::fast_light
