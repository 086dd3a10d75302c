// Float against double: the error budget of each term of the lighting equation (OpenGL 2.1 section 2.14.1)
// as the llvmpipe profile computes it.
//
// Each term is swept densely and deterministically over its legal range and computed twice from the same
// float inputs: with the shim's own float code, and in double with std:: math (the spec's equation). The
// float side is never a copy of the shim's arithmetic: attenuation, spot factor and diffuse come out of
// VertexStage itself, fed a state whose output colour holds nothing but the term under test times a power
// of two (so exactly); the half vector and the specular power call the light_math functions the stage
// calls (normalize3_mesa as configure() builds STATE_LIGHT_HALF_VECTOR, lp_pow as LIT does).
//
// The error is counted in ulps of the float result: the number of floats between it and the double result
// rounded to float, on the float line Mesa's shaders run on (denormals flushed: every |x| < FLT_MIN is 0).
// Terms made of a cosine (n.L, the spot cosine, a component of h and the length |L+V| that h is divided
// by) lose all relative accuracy as that cosine goes to 0 -- the inputs' own float rounding is then the
// result -- so they are counted in ulps only where the cosine is at least kCosineFloor; every sample, that
// region included, counts towards their absolute error, which has a budget of its own.
//
// Reproduce: build/tests/test_error_budget prints the table (shim/README.md, "Error budget per term").
#include "ffshim/light_math.h"
#include "ffshim/vertex_stage.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using namespace ffshim;

namespace {

// ---- the budget ---------------------------------------------------------------------------------------
// Measured values, not derived bounds: each is the max this sweep measures with Mesa 22.3's llvmpipe
// arithmetic as the shim reproduces it (x86-64, glibc). A change that raises one needs a reason in the
// commit that raises it; one that lowers one should lower the constant.
constexpr std::uint64_t kUlpAttenuation = 4;
constexpr std::uint64_t kUlpSpot = 608;      // FMA; (s.d)^e amplifies the cosine's rounding e times
constexpr std::uint64_t kUlpSpotNoFma = 619; // GALLIUM_OVERRIDE_CPU_CAPS=sse4.1
constexpr std::uint64_t kUlpDiffuse = 14;
constexpr std::uint64_t kUlpHalfVector = 132;
constexpr std::uint64_t kUlpSpecular = 232;      // FMA: lp_pow, exp2(log2(x) * s) by polynomials
constexpr std::uint64_t kUlpSpecularNoFma = 263; // sse4.1
// Max absolute error over every sample, the region below kCosineFloor included (measured, rounded up in
// the third digit). Attenuation has none: it is counted in ulps everywhere and reaches 1e10.
constexpr double kAbsSpot = 5.14e-5; // both models: at cutoff 90, angle 90, e = 0.5 (sqrt of a cosine ~ 0)
constexpr double kAbsDiffuse = 2.67e-7;
constexpr double kAbsHalfVector = 1.45e-5; // L almost opposite V
constexpr double kAbsSpecular = 1.31e-5;
constexpr double kAbsSpecularNoFma = 1.39e-5;

constexpr double kCosineFloor = 1.0 / 16; // ulps are counted where the cosine is at least this
// Spot: llvmpipe's cone test is cosf(cutoff) < cos(angle) in float, the spec's cos(angle) >= cos(cutoff);
// the two may disagree only this close to the edge (in cosine). Those samples are counted apart.
constexpr double kConeEdge = 1e-7;
constexpr double kLit = 0x1p-100; // a spot factor this large is lit: no underflow takes it to 0

constexpr double kDeg = M_PI / 180.0;

// ---- measuring ----------------------------------------------------------------------------------------

// Position of x on the float line with denormals flushed: 0 for |x| < FLT_MIN, +-1 for +-FLT_MIN, ...
std::int64_t ftz_index(float x) {
    if (!(std::fabs(x) >= FLT_MIN)) return 0;
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    const std::int64_t magnitude = std::int64_t(bits & 0x7fffffffu) - 0x00800000 + 1;
    return (bits >> 31) ? -magnitude : magnitude;
}

std::uint64_t ulps(float f, double d) {
    const std::int64_t diff = ftz_index(f) - ftz_index(static_cast<float>(d));
    return static_cast<std::uint64_t>(diff < 0 ? -diff : diff);
}

using Inputs = std::array<double, 4>; // a sample's inputs, term by term (see each term's `where`)

struct Stats {
    long samples = 0;     // every sample of the sweep
    long ulp_samples = 0; // those counted in ulps
    std::uint64_t max_ulp = 0;
    Inputs ulp_at{};
    double max_abs = 0; // |float - double| over every sample
    long failures = 0;  // sanity violations
    std::string first_failure;
    long edge = 0;       // spot: samples where float and double disagree about the cone, near its edge
    double max_edge = 0; // ... and their largest |cos(angle) - cos(cutoff)|

    void add(float f, double d, const Inputs& in, bool count_ulp) {
        ++samples;
        max_abs = std::max(max_abs, std::fabs(double(f) - d));
        if (!count_ulp) return;
        ++ulp_samples;
        const std::uint64_t u = ulps(f, d);
        if (u > max_ulp) {
            max_ulp = u;
            ulp_at = in;
        }
    }
    void fail(const char* what, const Inputs& in) {
        if (failures++ > 0) return;
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s at (%.9g, %.9g, %.9g, %.9g)", what, in[0], in[1], in[2], in[3]);
        first_failure = buf;
    }
};

glm::dvec3 unit(glm::dvec3 v) {
    return v / std::sqrt(glm::dot(v, v));
}
glm::vec3 to_float(glm::dvec3 v) {
    return glm::vec3(v);
}
glm::dvec3 to_double(glm::vec3 v) {
    return glm::dvec3(v);
}

// The unit vector at angle theta from the unit vector a, at azimuth phi around it.
glm::dvec3 at_angle(glm::dvec3 a, double theta, double phi) {
    const glm::dvec3 helper = std::fabs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 e1 = unit(glm::cross(a, helper)), e2 = glm::cross(a, e1);
    return std::cos(theta) * a + std::sin(theta) * (std::cos(phi) * e1 + std::sin(phi) * e2);
}

// One light (GL_LIGHT0) and a material that contribute nothing; each sweep switches on its own term.
VertexState dark_state() {
    VertexState st;
    LightingState& ls = st.lighting;
    ls.enabled = true;
    ls.model.ambient = {0, 0, 0, 1};
    ls.front.ambient = ls.front.diffuse = ls.front.specular = ls.front.emission = {0, 0, 0, 1};
    Light& L = ls.lights[0];
    L.enabled = true;
    L.ambient = L.diffuse = L.specular = {0, 0, 0, 1};
    return st;
}

std::vector<VertexOut> run_stage(const VertexState& st, Arithmetic ar, const std::vector<VertexIn>& in) {
    VertexStage stage;
    stage.configure(st, ar);
    std::vector<VertexOut> out(in.size());
    stage.run(in.data(), out.data(), in.size());
    return out;
}

// A term in [0, 1] (give or take rounding) read from a colour that holds (term, term / 2): red, unless the
// clamp to 1 may have cut it, then twice green. Both clamped means NaN (which llvmpipe clamps to 1) or
// a term >= 2: returned as NaN.
float read_unit_term(glm::vec4 c) {
    if (c.x < 1.0f) return c.x;
    if (c.y < 1.0f) return 2.0f * c.y;
    return NAN;
}

const glm::vec3 kLightPos{0.5f, -1.25f, 2.0f}; // the positional lights of the attenuation and spot sweeps

// ---- attenuation 1/(k0 + k1 d + k2 d^2) -----------------------------------------------------------------
// A positional light at kLightPos, vertices at d in [1e-3, 1e3] (log-spaced) from it in three directions,
// k0, k1, k2 from sets with 0. Colour material tracks the ambient, so that each vertex's colour 2^s scales
// the term into [1/4, 1/2): red = att * 2^s, exactly. Inputs: (d, k0, k1, k2).
Stats attenuation(Arithmetic ar) {
    Stats st;
    const float k0s[] = {0.0f, 0.1f, 1.0f, 2.5f}, k1s[] = {0.0f, 0.01f, 0.3f, 1.0f};
    const float k2s[] = {0.0f, 1e-4f, 0.05f, 1.0f};
    const glm::dvec3 dirs[] = {{0, 0, 1}, unit({1, 1, 1}), unit({0.6, -0.8, 0.05})};
    constexpr int kSteps = 2000;
    VertexState vs = dark_state();
    vs.lighting.color_material = true;
    vs.lighting.color_material_mode = GL_AMBIENT;
    Light& L = vs.lighting.lights[0];
    L.position_eye = glm::vec4(kLightPos, 1.0f);
    L.ambient = {1, 1, 1, 1};
    for (float k0 : k0s)
        for (float k1 : k1s)
            for (float k2 : k2s) {
                L.constant_attenuation = k0;
                L.linear_attenuation = k1;
                L.quadratic_attenuation = k2;
                const bool zero = k0 == 0 && k1 == 0 && k2 == 0;
                std::vector<VertexIn> in;
                std::vector<int> scale;
                std::vector<double> want, dist;
                for (const glm::dvec3& u : dirs)
                    for (int i = 0; i <= kSteps; ++i) {
                        const double d = 1e-3 * std::pow(10.0, 6.0 * i / kSteps);
                        VertexIn v;
                        v.position = glm::vec4(to_float(to_double(kLightPos) - d * u), 1.0f);
                        const double D = glm::length(to_double(kLightPos) - to_double(glm::vec3(v.position)));
                        const double att = 1.0 / (double(k0) + double(k1) * D + double(k2) * D * D);
                        const int s = zero ? 0 : -std::ilogb(att) - 2;
                        v.color = {std::ldexp(1.0f, s), 0, 0, 1};
                        in.push_back(v);
                        scale.push_back(s);
                        want.push_back(att);
                        dist.push_back(D);
                    }
                const std::vector<VertexOut> out = run_stage(vs, ar, in);
                for (std::size_t j = 0; j < in.size(); ++j) {
                    const float red = out[j].color[0][0].x;
                    const Inputs where{dist[j], k0, k1, k2};
                    if (zero) {
                        // 1/0: the spec's limit (att -> inf) clamps the lit term to 1, and so must the float
                        if (red != 1.0f) st.fail("attenuation (0,0,0): lit term not 1", where);
                        continue;
                    }
                    // finite and positive: a NaN or infinity would have been clamped to 1
                    if (!(red > 0.0f && red < 1.0f)) st.fail("attenuation not finite and positive", where);
                    st.add(std::ldexp(red, -scale[j]), want[j], where, true);
                }
            }
    return st;
}

// ---- spot factor (s.d)^e inside the cone, 0 outside ------------------------------------------------------
// A spot light at kLightPos, cutoffs 5..90 degrees, exponents 0..128, two axes; vertices 3 units away at
// angles 0..cutoff+5 degrees off the axis (step 0.05, two azimuths). Red = spot, green = spot / 2.
// Inputs: (angle in degrees, cutoff, exponent, cos(angle)).
Stats spot(Arithmetic ar) {
    Stats st;
    const float exponents[] = {0, 0.5f, 1, 2, 3.7f, 8, 16, 32, 64, 100, 128};
    const glm::vec3 axes[] = {{0, 0, -1}, {0.3f, -0.5f, -0.8f}}; // the second not of unit length
    const double azimuths[] = {0.3, 2.2};
    constexpr double kStepDeg = 0.05, kRadius = 3;
    VertexState vs = dark_state();
    vs.lighting.front.ambient = {1, 1, 1, 1};
    Light& L = vs.lighting.lights[0];
    L.position_eye = glm::vec4(kLightPos, 1.0f);
    L.ambient = {1, 0.5f, 0, 1};
    for (const glm::vec3& axis : axes) {
        const glm::dvec3 a = unit(to_double(axis));
        L.spot_direction_eye = axis;
        for (int cutoff = 5; cutoff <= 90; cutoff += 5) {
            L.spot_cutoff = float(cutoff);
            const double cos_cutoff = cutoff == 90 ? 0.0 : std::cos(cutoff * kDeg);
            // the same vertices serve every exponent: angles 0..cutoff+5 degrees
            const int steps = int(std::lround((cutoff + 5) / kStepDeg));
            std::vector<VertexIn> in;
            std::vector<double> cosines, angles;
            for (double phi : azimuths)
                for (int i = 0; i <= steps; ++i) {
                    VertexIn v;
                    const glm::dvec3 w = at_angle(a, i * kStepDeg * kDeg, phi);
                    v.position = glm::vec4(to_float(to_double(kLightPos) + kRadius * w), 1.0f);
                    in.push_back(v);
                    cosines.push_back(
                        glm::dot(unit(to_double(glm::vec3(v.position)) - to_double(kLightPos)), a));
                    angles.push_back(i * kStepDeg);
                }
            for (float e : exponents) {
                L.spot_exponent = e;
                const std::vector<VertexOut> out = run_stage(vs, ar, in);
                for (std::size_t j = 0; j < in.size(); ++j) {
                    const double c = cosines[j];
                    const bool inside = c >= cos_cutoff;
                    const double want = inside ? std::pow(std::clamp(c, 0.0, 1.0), double(e)) : 0.0;
                    const float got = read_unit_term(out[j].color[0][0]);
                    const Inputs where{angles[j], double(cutoff), double(e), c};
                    if (std::isnan(got)) {
                        st.fail("spot not finite", where);
                        continue;
                    }
                    // Float and double on opposite sides of the cone: allowed near its edge only (counted
                    // apart). Elsewhere 0 where the spec says 0, and lit where it says lit -- unless the
                    // spec's value is small enough for pow to underflow to 0 (then it is counted in ulps).
                    const bool dark = got == 0.0f && ftz_index(static_cast<float>(want)) != 0;
                    if ((inside && dark) || (!inside && got != 0.0f)) {
                        if (std::fabs(c - cos_cutoff) <= kConeEdge) {
                            ++st.samples;
                            ++st.edge;
                            st.max_edge = std::max(st.max_edge, std::fabs(c - cos_cutoff));
                            continue;
                        }
                        if (!inside || want >= kLit) {
                            st.fail(inside ? "spot dark inside the cone" : "spot lit outside the cone",
                                    where);
                            continue;
                        }
                    }
                    st.add(got, want, where, c >= kCosineFloor);
                }
            }
        }
    }
    return st;
}

// ---- diffuse max(n.L, 0) -------------------------------------------------------------------------------
// Directional and positional lights along four directions; normals at angles 0..95 degrees from L (step
// 0.05, three azimuths), of lengths 1, 0.3 and 7.5 and normalised by the stage (GL_NORMALIZE). Red = n.L,
// green = n.L / 2. Inputs: (angle in degrees, |n| before normalisation, positional, n.L).
Stats diffuse(Arithmetic ar) {
    Stats st;
    const glm::vec3 dirs[] = {{0, 0, 1}, {0.3f, 0.4f, 1}, {-0.6f, 0.2f, 0.5f}, {0.9f, -0.1f, -0.3f}};
    const double azimuths[] = {0.1, 1.9, 3.7};
    const float lengths[] = {1.0f, 0.3f, 7.5f};
    constexpr double kStepDeg = 0.05;
    const int steps = int(std::lround(95.0 / kStepDeg));
    VertexState vs = dark_state();
    vs.lighting.normalize = true;
    vs.lighting.front.diffuse = {1, 1, 1, 1};
    Light& L = vs.lighting.lights[0];
    L.diffuse = {1, 0.5f, 0, 1};
    for (const glm::vec3& dir : dirs)
        for (int positional = 0; positional < 2; ++positional) {
            // positional: the light 3 units from the vertex at the origin, so VP is the light position
            const glm::vec3 pos = positional ? 3.0f * dir : dir;
            L.position_eye = glm::vec4(pos, positional ? 1.0f : 0.0f);
            const glm::dvec3 l = unit(to_double(pos));
            std::vector<VertexIn> in;
            std::vector<double> dots, angles;
            for (float len : lengths)
                for (double phi : azimuths)
                    for (int i = 0; i <= steps; ++i) {
                        VertexIn v;
                        v.normal = to_float(double(len) * at_angle(l, i * kStepDeg * kDeg, phi));
                        in.push_back(v);
                        dots.push_back(glm::dot(unit(to_double(v.normal)), l));
                        angles.push_back(i * kStepDeg);
                    }
            const std::vector<VertexOut> out = run_stage(vs, ar, in);
            for (std::size_t j = 0; j < in.size(); ++j) {
                const float got = read_unit_term(out[j].color[0][0]);
                const double want = std::max(dots[j], 0.0);
                const Inputs where{angles[j], glm::length(to_double(in[j].normal)), double(positional),
                                   dots[j]};
                if (std::isnan(got)) {
                    st.fail("diffuse not finite", where);
                    continue;
                }
                // 0 where the spec says 0: n.L < 0 beyond the rounding of the inputs
                if (dots[j] < -1e-6 && got != 0.0f) st.fail("diffuse lit from behind", where);
                st.add(got, want, where, want >= kCosineFloor);
            }
        }
    return st;
}

// ---- half vector normalize(normalize(L) + V) -----------------------------------------------------------
// Directional light, infinite viewer: configure() builds STATE_LIGHT_HALF_VECTOR in C with NORMALIZE_3FV,
// vp = normalize(L), h = normalize(vp + eye_z); eye_z is (0,0,1) in eye space and the modelview's z column
// in object space. L over the sphere (Fibonacci points, lengths 1, 0.04 and 40), four V. Each component is
// a sample. Inputs: (angle between L and V in degrees, component, |L|, h component).
Stats half_vector() {
    Stats st;
    constexpr int kPoints = 20000;
    const glm::dvec3 views[] = {{0, 0, 1}, unit({0.3, -0.2, 0.9}), unit({-0.7, 0.7, 0.1}), {0, -1, 0}};
    const float lengths[] = {1.0f, 0.04f, 40.0f};
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    auto half = [](glm::vec3 Lf, glm::vec3 V) {
        float h[3] = {Lf.x, Lf.y, Lf.z};
        lightmath::normalize3_mesa(h);
        h[0] = h[0] + V.x;
        h[1] = h[1] + V.y;
        h[2] = h[2] + V.z;
        lightmath::normalize3_mesa(h);
        return glm::vec3(h[0], h[1], h[2]);
    };
    for (const glm::dvec3& view : views) {
        const glm::vec3 V = to_float(view);
        const glm::dvec3 v = unit(to_double(V));
        // L = -V: h has no direction; the shim:spec's limit is 0 and so is normalize3_mesa's (for a V it
        // leaves as it is, so that vp + V is exactly 0)
        float vp[3] = {-V.x, -V.y, -V.z};
        lightmath::normalize3_mesa(vp);
        if (glm::vec3(vp[0], vp[1], vp[2]) == -V && half(-V, V) != glm::vec3(0.0f))
            st.fail("h(-V, V) is not 0", {180, 0, 1, 0});
        for (float len : lengths)
            for (int i = 0; i < kPoints; ++i) {
                const double z = 1.0 - (2.0 * i + 1.0) / kPoints, r = std::sqrt(1.0 - z * z);
                const glm::dvec3 p{r * std::cos(golden * i), r * std::sin(golden * i), z};
                const glm::vec3 Lf = to_float(double(len) * p);
                const glm::vec3 h = half(Lf, V);
                const glm::dvec3 sum = unit(to_double(Lf)) + v;
                const glm::dvec3 want = unit(sum);
                const double angle =
                    std::acos(std::clamp(glm::dot(unit(to_double(Lf)), v), -1.0, 1.0)) / kDeg;
                const double len_h = glm::length(to_double(h));
                if (!(std::fabs(len_h - 1.0) <= 1e-6)) st.fail("|h| not 1", {angle, -1, double(len), len_h});
                // |L+V| is the cosine h is divided by: as it goes to 0 (L -> -V), h loses its direction
                const bool conditioned = glm::length(sum) >= kCosineFloor;
                for (int c = 0; c < 3; ++c) {
                    const Inputs where{angle, double(c), double(len), want[c]};
                    if (!std::isfinite(h[c])) st.fail("h not finite", where);
                    st.add(h[c], want[c], where, conditioned && std::fabs(want[c]) >= kCosineFloor);
                }
            }
    }
    return st;
}

// ---- specular power (n.h)^s ----------------------------------------------------------------------------
// lp_pow, as LIT computes pow(max(n.h, 0), clamp(s, -128, 128)): n.h in (0, 1] (log-spaced from 2^-20,
// linear over [0.9, 1], and the 64 floats below 1), shininess 0..128 in steps of 1/4. Inputs: (n.h, s).
Stats specular_power(bool fma) {
    Stats st;
    std::vector<float> xs;
    for (int i = 0; i <= 2000; ++i)
        xs.push_back(float(std::pow(2.0, -20.0 * (2000 - i) / 2000)));
    for (int i = 0; i < 2000; ++i)
        xs.push_back(float(0.9 + 0.1 * i / 2000));
    float below_one = 1.0f;
    for (int i = 0; i < 64; ++i)
        xs.push_back(below_one = std::nextafter(below_one, 0.0f));
    for (int si = 0; si <= 512; ++si) {
        const float s = float(si) / 4;
        const Inputs zero{0, s, 0, 0};
        // 0 where the spec says 0: 0^s for s > 0 (0^0: the spec's 1, llvmpipe's 0, README's departures)
        if (s > 0 && lightmath::lp_pow(0.0f, s, fma) != 0.0f) st.fail("pow(0, s) not 0", zero);
        for (float x : xs) {
            const float got = lightmath::lp_pow(x, s, fma);
            const double want = std::pow(double(x), double(s));
            const Inputs where{x, s, 0, 0};
            if (!(got >= 0.0f && got <= 1.0f)) st.fail("pow not in [0, 1]", where);
            if ((x == 1.0f || s == 0) && got != 1.0f) st.fail("pow(1, s) or pow(x, 0) not 1", where);
            st.add(got, want, where, true);
        }
    }
    return st;
}

// ---- the table -----------------------------------------------------------------------------------------

struct Term {
    const char* name;
    Stats stats;
    std::uint64_t budget_ulp;
    double budget_abs; // < 0: none (counted in ulps everywhere)
    std::string (*where)(const Inputs&);
};

template <class... A> std::string format(const char* fmt, A... a) {
    char buf[240];
    std::snprintf(buf, sizeof buf, fmt, a...);
    return buf;
}

std::string where_attenuation(const Inputs& in) {
    return format("d=%.6g k=(%g, %g, %g)", in[0], in[1], in[2], in[3]);
}
std::string where_spot(const Inputs& in) {
    return format("angle=%.2f cutoff=%g e=%g", in[0], in[1], in[2]);
}
std::string where_diffuse(const Inputs& in) {
    return format("angle=%.2f |n|=%.2g %s", in[0], in[1], in[2] != 0 ? "point" : "directional");
}
std::string where_half(const Inputs& in) {
    return format("angle(L,V)=%.2f h.%c |L|=%g", in[0], "xyz"[int(in[1])], in[2]);
}
std::string where_specular(const Inputs& in) {
    return format("n.h=%.9g s=%g", in[0], in[1]);
}

} // namespace

TEST_CASE("Each lighting term's float error against double stays within its measured budget",
          "[shim][light][budget]") {
    const Arithmetic fma{Profile::llvmpipe, true}, no_fma{Profile::llvmpipe, false};
    std::vector<Term> terms;
    terms.push_back({"attenuation", attenuation(fma), kUlpAttenuation, -1, where_attenuation});
    terms.push_back({"spot", spot(fma), kUlpSpot, kAbsSpot, where_spot});
    terms.push_back({"spot, no FMA", spot(no_fma), kUlpSpotNoFma, kAbsSpot, where_spot});
    terms.push_back({"diffuse n.L", diffuse(fma), kUlpDiffuse, kAbsDiffuse, where_diffuse});
    terms.push_back({"half vector", half_vector(), kUlpHalfVector, kAbsHalfVector, where_half});
    terms.push_back({"specular (n.h)^s", specular_power(true), kUlpSpecular, kAbsSpecular, where_specular});
    terms.push_back(
        {"specular, no FMA", specular_power(false), kUlpSpecularNoFma, kAbsSpecularNoFma, where_specular});

    std::printf("Error budget per term (float vs double, max ulp; llvmpipe profile)\n");
    std::printf("%-17s %8s %8s %7s %6s  %-38s %s\n", "term", "samples", "in ulps", "max ulp", "budget", "at",
                "max |err|");
    for (const Term& t : terms) {
        const Stats& s = t.stats;
        const std::string abs = t.budget_abs < 0 ? "-" : format("%.3g", s.max_abs);
        std::printf("%-17s %8ld %8ld %7llu %6llu  %-38s %s\n", t.name, s.samples, s.ulp_samples,
                    static_cast<unsigned long long>(s.max_ulp), static_cast<unsigned long long>(t.budget_ulp),
                    t.where(s.ulp_at).c_str(), abs.c_str());
    }
    std::printf("ulps where the cosine >= 1/16; spot: %ld samples (no FMA: %ld) lit on one side only, "
                "within %.2g of the cone edge\n",
                terms[1].stats.edge, terms[2].stats.edge,
                std::max(terms[1].stats.max_edge, terms[2].stats.max_edge));

    // Each term against its sanity checks and its two budgets; a failure names every term that breaks one.
    std::string insane, over_ulp, over_abs;
    for (const Term& t : terms) {
        const Stats& s = t.stats;
        if (s.failures != 0 || s.ulp_samples == 0)
            insane += format("%s: %ld failures, first: %s; ", t.name, s.failures, s.first_failure.c_str());
        if (s.max_ulp > t.budget_ulp)
            over_ulp +=
                format("%s: %llu ulp > budget %llu; ", t.name, static_cast<unsigned long long>(s.max_ulp),
                       static_cast<unsigned long long>(t.budget_ulp));
        if (t.budget_abs >= 0 && s.max_abs > t.budget_abs)
            over_abs += format("%s: |err| %.9g > budget %g; ", t.name, s.max_abs, t.budget_abs);
    }
    CHECK(insane == std::string());
    REQUIRE(over_ulp == std::string()); // every term's max ulp <= its budget
    REQUIRE(over_abs == std::string()); // every cosine term's max |err| <= its budget
}
