// Per-pixel lighting: the fragment shader of reference/src/phong_program.cpp, operation for operation,
// in the float arithmetic of the driver that runs it (see fragment_light.h).
//
// Operation order, as Mesa 22.3 compiles the GLSL (builtin_functions.cpp, nir_lower_alu_to_scalar,
// lp_bld_arit.c; docs/mesa-facts.md, "Lighting", for the same ops in vertex programs):
//   normalize(v) = v * rsq(dot(v, v)), rsq = 1/sqrt (lp_build_rsqrt: rcp of sqrt, each correctly rounded)
//   length(v) = sqrt(dot(v, v)); a / b a correctly rounded division
//   dot3 scalarised from the last component: (z*z' + y*y') + x*x' (llvmpipe); TGSI DP3 x, y, z (softpipe)
//   a * b + c never fused (llvmpipe lowers ffma); pow = lp_pow (llvmpipe) or powf (softpipe)
//   max(x, 0.0) returns the non-NaN operand; clamp(x, 0, 1) = min(max(x, 0), 1)
// Terms that read only uniforms (normalize(light position), normalize(spot direction)) are computed once in
// configure() with the same operations, which gives the same bits as computing them per fragment.
#include "ffshim/fragment_light.h"

#include "ffshim/light_class.h"
#include "ffshim/light_math.h"

#include "vertex_fast.h"

#include <algorithm>
#include <cmath>

namespace ffshim {
namespace {

namespace lm = lightmath;

template <class F>
using V3 = glm::vec<3, F>;
template <class F>
using V4 = glm::vec<4, F>;

// ---- arithmetic models ---------------------------------------------------------------------------

struct LlvmpipeFma {
    using F = float;
    static F dot3(V3<F> a, V3<F> b) { return (a.z * b.z + a.y * b.y) + a.x * b.x; }
    static F pow(F x, F y) { return lm::lp_pow_fma_hw(x, y); } // Arithmetic::cpu.fma only
    static F rsq(F x) { return 1.0f / std::sqrt(x); }
};
// The fused model on a CPU without FMA (asked for by hand): libm's fmaf, the same bits.
struct LlvmpipeFmaLibm : LlvmpipeFma {
    static F pow(F x, F y) { return lm::lp_pow(x, y, true); }
};
struct LlvmpipeNoFma {
    using F = float;
    static F dot3(V3<F> a, V3<F> b) { return (a.z * b.z + a.y * b.y) + a.x * b.x; }
    static F pow(F x, F y) { return lm::lp_pow(x, y, false); }
    static F rsq(F x) { return 1.0f / std::sqrt(x); }
};
struct Softpipe {
    using F = float;
    static F dot3(V3<F> a, V3<F> b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
    static F pow(F x, F y) { return std::pow(x, y); }
    static F rsq(F x) { return 1.0f / std::sqrt(x); }
};
// The oracle: the program's equation in double precision; a zero-length vector normalises to 0.
struct Spec {
    using F = double;
    static F dot3(V3<F> a, V3<F> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
    static F pow(F x, F y) { return std::pow(x, y); }
    static F rsq(F x) { return x > 0.0 ? 1.0 / std::sqrt(x) : 0.0; }
};

template <class Ar, class F = typename Ar::F>
V3<F> normalize(V3<F> v) {
    const F r = Ar::rsq(Ar::dot3(v, v));
    return {v.x * r, v.y * r, v.z * r};
}
template <class F>
F max0(F x) { return std::fmax(x, F(0)); } // max(x, 0.0): NaN -> 0
template <class F>
F sat(F x) { return std::fmin(std::fmax(x, F(0)), F(1)); }

// ---- resolved state ------------------------------------------------------------------------------

enum Term { kAmbient = 0, kDiffuse = 1, kSpecular = 2, kEmission = 3 };

template <class F>
struct LightU {
    V3<F> position{0};  // gl_LightSource[i].position.xyz (EyePosition as glLight stored it)
    V3<F> vp_dir{0};    // directional: normalize(position.xyz)
    V3<F> spot_dir{0};  // normalize(spotDirection)
    F cos_cutoff = 0;   // spotCosCutoff (Mesa's _CosCutoff)
    F spot_exponent = 0;
    F k0 = 1, k1 = 0, k2 = 0;
    V4<F> color[3];     // ambient, diffuse, specular
    int index = 0;      // GL_LIGHTi
    LightClass kind;
};

template <class F>
struct FaceU {
    V4<F> material[4]; // ambient, diffuse, specular, emission
    F shininess = 0;
    unsigned tracked = 0; // bit Term: colour material replaces it by the interpolated colour
};

// One fragment's values shared by every light.
template <class F>
struct Frag {
    V3<F> n, v, toward_eye;
    bool local_viewer;
    V4<F> m[4]; // ma, md, ms, me
    F shininess;
    V4<F> primary;
    V3<F> specular;
    FaceTerms* trace = nullptr; // FragmentLighting::trace only (the Trace programs write each light's terms)
};

template <class F>
struct Data {
    bool lighting = false;
    bool two_side = false;
    bool separate = false;
    bool local_viewer = false;
    bool reflect = false; // SpecularModel::phong
    V4<F> lm_ambient{0};
    FaceU<F> face[2];
    int count = 0;
    LightU<F> light[8];
    void (*fn[8])(const LightU<F>&, Frag<F>&) = {};
    void (*traced[8])(const LightU<F>&, Frag<F>&) = {}; // the same programs recording their terms
};

// One light, specialised as the generator specialises the program (phong_program.cpp). Reflect: the Phong
// reflection model's (r.v)^s in place of GL's (n.h)^s (specular_model "phong").
template <class Ar, bool Positional, bool Spot, bool Atten, bool Reflect = false, bool Trace = false>
void light_program(const LightU<typename Ar::F>& L, Frag<typename Ar::F>& fr) {
    using F = typename Ar::F;
    V3<F> vp;
    F att = 1;
    [[maybe_unused]] F trace_d = 0, trace_att = 1, trace_spot_cos = 0, trace_spot = 1;
    if constexpr (Positional) {
        vp = V3<F>{L.position.x - fr.v.x, L.position.y - fr.v.y, L.position.z - fr.v.z};
        const F d = std::sqrt(Ar::dot3(vp, vp));
        vp = V3<F>{vp.x / d, vp.y / d, vp.z / d};
        if constexpr (Atten) att = F(1) / ((L.k0 + L.k1 * d) + (L.k2 * d) * d);
        if constexpr (Trace) trace_d = d, trace_att = att;
    } else {
        vp = L.vp_dir;
    }
    if constexpr (Spot) {
        const F spot_cos = Ar::dot3(-vp, L.spot_dir);
        if constexpr (Trace) trace_spot_cos = spot_cos;
        if (spot_cos >= L.cos_cutoff) {
            const F factor = L.spot_exponent == F(0) ? F(1) : Ar::pow(max0(spot_cos), L.spot_exponent);
            att = att * factor;
            if constexpr (Trace) trace_spot = factor;
        } else {
            att = 0;
            if constexpr (Trace) trace_spot = 0;
        }
    }
    const V3<F>& n = fr.n;
    const F n_dot_vp = max0(Ar::dot3(n, vp));
    F n_dot_h;
    if constexpr (Reflect) {
        // vec3 r = (2.0 * n_dot_vp) * n - vp; max(r.z, 0.0) for the infinite viewer's (0, 0, 1), else
        // max(dot(r, toward_eye), 0.0). n_dot_vp is clamped, which changes r only where n_dot_vp <= 0, and there
        // the specular term is 0 anyway.
        const F t = F(2) * n_dot_vp;
        const V3<F> r{t * n.x - vp.x, t * n.y - vp.y, t * n.z - vp.z};
        n_dot_h = max0(fr.local_viewer ? Ar::dot3(r, fr.toward_eye) : r.z);
    } else {
        const V3<F> h = normalize<Ar>(V3<F>{vp.x + fr.toward_eye.x, vp.y + fr.toward_eye.y, vp.z + fr.toward_eye.z});
        n_dot_h = max0(Ar::dot3(n, h));
    }
    const F spec_factor = n_dot_vp > F(0) ? (fr.shininess == F(0) ? F(1) : Ar::pow(n_dot_h, fr.shininess)) : F(0);
    // primary += att * (L.ambient * ma + n_dot_vp * L.diffuse * md)
    // With att the literal 1.0 (no attenuation, no spot) Mesa's compiler folds 1.0 * (...) and the sum comes
    // out as (primary + ambient) + diffuse; otherwise primary + att * (ambient + diffuse). Both measured
    // bit for bit against llvmpipe (tests/test_shim_phong.cpp, float framebuffer).
    for (int c = 0; c < 4; ++c) {
        const F ambient = L.color[kAmbient][c] * fr.m[kAmbient][c];
        const F diffuse = (n_dot_vp * L.color[kDiffuse][c]) * fr.m[kDiffuse][c];
        if constexpr (!Spot && !Atten) fr.primary[c] = (fr.primary[c] + ambient) + diffuse;
        else fr.primary[c] = fr.primary[c] + att * (ambient + diffuse);
    }
    const F s = att * spec_factor;
    for (int c = 0; c < 3; ++c) fr.specular[c] = fr.specular[c] + s * (L.color[kSpecular][c] * fr.m[kSpecular][c]);
    if constexpr (Trace) {
        // The program's values; the contributions as the products it adds (rounded as they were).
        LightTerms t;
        t.light = L.index;
        t.positional = L.kind.positional;
        t.spotlight = L.kind.spot;
        t.attenuated = Atten;
        t.vp = glm::dvec3(vp);
        t.distance = double(trace_d);
        t.attenuation = double(trace_att);
        t.spot_cos = double(trace_spot_cos);
        t.cos_cutoff = Spot ? double(L.cos_cutoff) : -1.0;
        t.spot = double(trace_spot);
        t.n_dot_l = double(n_dot_vp);
        t.n_dot_h = double(n_dot_h);
        t.specular_power = double(spec_factor);
        for (int c = 0; c < 3; ++c) {
            t.ambient[c] = double(att * (L.color[kAmbient][c] * fr.m[kAmbient][c]));
            t.diffuse[c] = double(att * ((n_dot_vp * L.color[kDiffuse][c]) * fr.m[kDiffuse][c]));
            t.specular[c] = double(s * (L.color[kSpecular][c] * fr.m[kSpecular][c]));
        }
        fr.trace->lights.push_back(t);
    }
}

template <class Ar>
using LightFn = void (*)(const LightU<typename Ar::F>&, Frag<typename Ar::F>&);

template <class Ar, bool Reflect, bool Trace>
LightFn<Ar> pick(bool positional, bool spot, bool atten) {
    if (!positional)
        return spot ? &light_program<Ar, false, true, false, Reflect, Trace>
                    : &light_program<Ar, false, false, false, Reflect, Trace>;
    if (spot)
        return atten ? &light_program<Ar, true, true, true, Reflect, Trace>
                     : &light_program<Ar, true, true, false, Reflect, Trace>;
    return atten ? &light_program<Ar, true, false, true, Reflect, Trace>
                 : &light_program<Ar, true, false, false, Reflect, Trace>;
}
template <class Ar, bool Trace = false> LightFn<Ar> pick(const LightClass& kind, bool reflect) {
    return reflect ? pick<Ar, true, Trace>(kind.positional, kind.spot, kind.attenuated)
                   : pick<Ar, false, Trace>(kind.positional, kind.spot, kind.attenuated);
}

// One fragment. Trace: FragmentLighting::trace's variant, which runs the recording programs and fills `trace`.
template <class Ar, bool Trace = false>
glm::vec4 shade_program(const Data<typename Ar::F>& s, const FragmentIn& in, [[maybe_unused]] FaceTerms* trace) {
    using F = typename Ar::F;
    const V4<F> color(in.color);
    if (!s.lighting) return glm::vec4(sat(color.x), sat(color.y), sat(color.z), sat(color.w));
    Frag<F> fr;
    fr.n = normalize<Ar>(V3<F>(in.eye_normal));
    const int f = (s.two_side && !in.front) ? 1 : 0;
    if (f) fr.n = -fr.n;
    const FaceU<F>& face = s.face[f];
    for (int t = 0; t < 4; ++t) fr.m[t] = (face.tracked & (1u << t)) ? color : face.material[t];
    fr.shininess = face.shininess;
    fr.v = V3<F>(in.eye_position);
    fr.toward_eye = s.local_viewer ? normalize<Ar>(-fr.v) : V3<F>{0, 0, 1};
    fr.local_viewer = s.local_viewer;
    // primary = me + gl_LightModel.ambient * ma
    for (int c = 0; c < 4; ++c) fr.primary[c] = fr.m[kEmission][c] + s.lm_ambient[c] * fr.m[kAmbient][c];
    fr.specular = V3<F>{0};
    if constexpr (Trace) {
        fr.trace = trace;
        trace->scene = glm::dvec3(fr.primary.x, fr.primary.y, fr.primary.z);
        for (int k = 0; k < s.count; ++k) s.traced[k](s.light[k], fr);
    } else {
        for (int k = 0; k < s.count; ++k) s.fn[k](s.light[k], fr);
    }
    fr.primary.w = fr.m[kDiffuse].w;
    glm::vec4 out;
    if (s.separate) {
        for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(sat(fr.primary[c]) + sat(fr.specular[c]));
        out.w = static_cast<float>(sat(fr.primary.w));
    } else {
        for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(sat(fr.primary[c] + fr.specular[c]));
        out.w = static_cast<float>(sat(fr.primary.w));
    }
    if constexpr (Trace) {
        // primary: the sum before the clamp; secondary: the specular sum, which the program adds to it (separate
        // specular: after each is clamped); color[0]: the fragment's colour.
        trace->primary = glm::dvec3(fr.primary.x, fr.primary.y, fr.primary.z);
        trace->secondary = glm::dvec3(fr.specular.x, fr.specular.y, fr.specular.z);
        trace->color[0] = out;
        trace->color[1] = glm::vec4(0, 0, 0, 1);
    }
    return out;
}

template <class Ar> glm::vec4 shade_untraced(const Data<typename Ar::F>& s, const FragmentIn& in) {
    return shade_program<Ar>(s, in, nullptr);
}
template <class Ar> glm::vec4 shade_traced(const Data<typename Ar::F>& s, const FragmentIn& in, FaceTerms& trace) {
    return shade_program<Ar, true>(s, in, &trace);
}

template <class Ar>
void configure_data(Data<typename Ar::F>& s, const LightingState& ls, SpecularModel specular) {
    using F = typename Ar::F;
    s = Data<F>{};
    s.reflect = specular == SpecularModel::phong;
    s.lighting = ls.enabled;
    s.two_side = ls.model.two_side;
    s.separate = ls.model.separate_specular;
    s.local_viewer = ls.model.local_viewer;
    s.lm_ambient = V4<F>(ls.model.ambient);
    const Material* mats[2] = {&ls.front, &ls.back};
    for (int f = 0; f < 2; ++f) {
        FaceU<F>& face = s.face[f];
        face.material[kAmbient] = V4<F>(mats[f]->ambient);
        face.material[kDiffuse] = V4<F>(mats[f]->diffuse);
        face.material[kSpecular] = V4<F>(mats[f]->specular);
        face.material[kEmission] = V4<F>(mats[f]->emission);
        face.shininess = F(mats[f]->shininess);
        face.tracked = color_material_terms(ls, f ? GL_BACK : GL_FRONT); // phong_program.cpp tracks()
    }
    for (int i = 0; i < 8; ++i) {
        const Light& L = ls.lights[i];
        if (!L.enabled) continue;
        LightU<F>& u = s.light[s.count];
        u.position = V3<F>(glm::vec3(L.position_eye));
        u.vp_dir = normalize<Ar>(u.position);
        u.spot_dir = normalize<Ar>(V3<F>(L.spot_direction_eye));
        u.cos_cutoff = F(mesa_cos_cutoff(L.spot_cutoff)); // as the vertex stage
        u.spot_exponent = F(L.spot_exponent);
        u.k0 = F(L.constant_attenuation);
        u.k1 = F(L.linear_attenuation);
        u.k2 = F(L.quadratic_attenuation);
        u.color[kAmbient] = V4<F>(L.ambient);
        u.color[kDiffuse] = V4<F>(L.diffuse);
        u.color[kSpecular] = V4<F>(L.specular);
        // The GLSL program's keys, as the per-vertex programs' (ffshim/light_class.h): the program that renders
        // per-pixel lighting on Mesa is chosen by the same classification.
        u.index = i;
        u.kind = classify_light(L);
        s.fn[s.count] = pick<Ar>(u.kind, s.reflect);
        s.traced[s.count] = pick<Ar, true>(u.kind, s.reflect);
        ++s.count;
    }
}

} // namespace

struct FragmentLighting::Impl {
    Data<float> f;
    Data<double> d;
    std::unique_ptr<fast_light::FragmentProgram> fast; // shim:fast on a CPU with AVX2 and FMA
    glm::vec4 (*shade_f)(const Data<float>&, const FragmentIn&) = nullptr;
    glm::vec4 (*shade_d)(const Data<double>&, const FragmentIn&) = nullptr;
    glm::vec4 (*trace_f)(const Data<float>&, const FragmentIn&, FaceTerms&) = nullptr;
    glm::vec4 (*trace_d)(const Data<double>&, const FragmentIn&, FaceTerms&) = nullptr;
};

FragmentLighting::FragmentLighting() : impl_(std::make_unique<Impl>()) { configure(LightingState{}, Arithmetic{}); }
FragmentLighting::~FragmentLighting() = default;
FragmentLighting::FragmentLighting(FragmentLighting&&) noexcept = default;
FragmentLighting& FragmentLighting::operator=(FragmentLighting&&) noexcept = default;

void FragmentLighting::configure(const LightingState& lighting, const Arithmetic& arithmetic, SpecularModel specular) {
    Impl& s = *impl_;
    s.shade_f = nullptr;
    s.shade_d = nullptr;
    s.trace_f = nullptr;
    s.trace_d = nullptr;
    s.fast.reset();
    if (arithmetic.profile == Profile::fast && arithmetic.fma && arithmetic.cpu.avx2_fma()) {
        s.fast = std::make_unique<fast_light::FragmentProgram>(fast_light::fragment_program(lighting, specular));
        return;
    }
    auto choose = [&](auto tag) {
        using Ar = decltype(tag);
        configure_data<Ar>(s.f, lighting, specular);
        s.shade_f = &shade_untraced<Ar>;
        s.trace_f = &shade_traced<Ar>;
    };
    switch (arithmetic.profile) {
    case Profile::spec:
        configure_data<Spec>(s.d, lighting, specular);
        s.shade_d = &shade_untraced<Spec>;
        s.trace_d = &shade_traced<Spec>;
        break;
    case Profile::softpipe: choose(Softpipe{}); break;
    case Profile::llvmpipe:
    case Profile::fast: // without AVX2 and FMA, per-pixel lighting is llvmpipe's in shim:fast
    default:
        if (arithmetic.fma && arithmetic.cpu.fma) choose(LlvmpipeFma{});
        else if (arithmetic.fma) choose(LlvmpipeFmaLibm{});
        else choose(LlvmpipeNoFma{});
        break;
    }
}

glm::vec4 FragmentLighting::shade(const FragmentIn& fragment) const noexcept {
    if (impl_->fast) { // one fragment as a span of one, its padding copies of it
        const float v[10] = {fragment.eye_position.x, fragment.eye_position.y, fragment.eye_position.z,
                             fragment.eye_normal.x,   fragment.eye_normal.y,   fragment.eye_normal.z,
                             fragment.color.r,        fragment.color.g,        fragment.color.b,
                             fragment.color.a};
        float lanes[10][8], c[4][8];
        const float* varying[10];
        for (int k = 0; k < 10; ++k) {
            std::fill(lanes[k], lanes[k] + 8, v[k]);
            varying[k] = lanes[k];
        }
        float* const rgba[4] = {c[0], c[1], c[2], c[3]};
        fast_light::shade_fragments(*impl_->fast, varying, 1, fragment.front, rgba);
        return {c[0][0], c[1][0], c[2][0], c[3][0]};
    }
    return impl_->shade_d ? impl_->shade_d(impl_->d, fragment) : impl_->shade_f(impl_->f, fragment);
}

void FragmentLighting::shade_span(const float* const* varying, int n, bool front, float* const* rgba) const noexcept {
    if (impl_->fast) return fast_light::shade_fragments(*impl_->fast, varying, n, front, rgba);
    FragmentShader::shade_span(varying, n, front, rgba);
}

bool FragmentLighting::trace(const FragmentIn& fragment, FaceTerms& trace) const {
    if (impl_->fast) return false;
    FaceTerms fresh;
    if (impl_->trace_d) impl_->trace_d(impl_->d, fragment, fresh);
    else if (impl_->trace_f) impl_->trace_f(impl_->f, fragment, fresh);
    else return false;
    trace = std::move(fresh);
    return true;
}

} // namespace ffshim
