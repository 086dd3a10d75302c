// shim:spec: the GL 1.x lighting equation (OpenGL 2.1, section 2.14.1) in double precision with the
// spec's own conditions: spot cone test >=, 0^0 = 1, exact attenuation, unit VP and h, colours clamped
// to [0, 1] and rounded to float at the end. Degenerate inputs have defined limits (vertex_stage.h) so
// that no NaN or infinity reaches the output.
#include "light_spec.h"

#include "ffshim/light_class.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace ffshim::spec {
namespace {

using dvec3 = glm::dvec3;
using dvec4 = glm::dvec4;
using dmat4 = glm::dmat4;

// Unit vector, or the zero vector when v has no usable length (zero, NaN or infinite).
dvec3 unit(dvec3 v) {
    const double len = std::sqrt(glm::dot(v, v));
    if (!(len > 0.0) || !std::isfinite(len)) return dvec3(0.0);
    return v / len;
}

double clamp01(double x) { return std::isnan(x) ? 0.0 : std::clamp(x, 0.0, 1.0); }

glm::vec4 to_float(dvec4 c) {
    return glm::vec4(static_cast<float>(clamp01(c.x)), static_cast<float>(clamp01(c.y)),
                     static_cast<float>(clamp01(c.z)), static_cast<float>(clamp01(c.w)));
}

dvec3 rgb(glm::vec4 v) { return dvec3(v.x, v.y, v.z); }

struct FaceMaterial {
    dvec3 ambient, diffuse, specular, emission;
    double alpha, shininess;
};

} // namespace

namespace {

// What run() derives from the state once per call.
struct Derived {
    dmat4 mv, mvp;
    glm::dmat3 normal_matrix;
    double rescale = 1.0;
    unsigned cm_mask = 0; // bit face*4 + {ambient, diffuse, specular, emission}
};

Derived derive(const VertexState& state) {
    Derived d;
    d.mv = dmat4(state.modelview);
    const dmat4 proj(state.projection);
    d.mvp = proj * d.mv;
    const double det = glm::determinant(d.mv);
    const bool singular = !(std::fabs(det) > 0.0) || !std::isfinite(det);
    const dmat4 inv = singular ? dmat4(0.0) : glm::inverse(d.mv);
    // n_eye = n^T * M^-1 (upper 3x3), i.e. the inverse transpose applied to n
    d.normal_matrix = glm::transpose(glm::dmat3(inv));
    // RESCALE_NORMAL factor (section 2.11.3): 1/sqrt(m'31^2 + m'32^2 + m'33^2) of M^-1
    const double rescale_len = std::sqrt(inv[0][2] * inv[0][2] + inv[1][2] * inv[1][2] + inv[2][2] * inv[2][2]);
    d.rescale = rescale_len > 0.0 ? 1.0 / rescale_len : 1.0;
    const LightingState& ls = state.lighting;
    if (ls.color_material) {
        unsigned t = 0;
        switch (ls.color_material_mode) {
        case GL_AMBIENT: t = 1; break;
        case GL_DIFFUSE: t = 2; break;
        case GL_SPECULAR: t = 4; break;
        case GL_EMISSION: t = 8; break;
        case GL_AMBIENT_AND_DIFFUSE: t = 3; break;
        default: break;
        }
        if (ls.color_material_face != GL_BACK) d.cm_mask |= t;
        if (ls.color_material_face != GL_FRONT) d.cm_mask |= t << 4;
    }
    return d;
}

void light_vertex(const Derived& d, const VertexState& state, const VertexIn& vi, VertexOut& vo, VertexTrace* trace) {
    const LightingState& ls = state.lighting;
    const unsigned cm_mask = d.cm_mask;
    vo = VertexOut{};
    const dvec4 pos(vi.position);
    const dvec4 clip = d.mvp * pos;
    vo.clip = glm::vec4(clip);
    const dvec4 eye4 = d.mv * pos;
    const dvec3 V = dvec3(eye4) / (eye4.w != 0.0 ? eye4.w : 1.0);
    dvec3 normal = d.normal_matrix * dvec3(vi.normal);
    if (trace) {
        trace->eye_position = eye4;
        trace->normal = normal;
        trace->lit = ls.enabled && !state.per_pixel;
        trace->faces = ls.model.two_side ? 2 : 1;
    }
    if (ls.normalize) normal = unit(normal);
    else if (ls.rescale_normal) normal *= d.rescale;
    if (!std::isfinite(glm::dot(normal, normal))) normal = dvec3(0.0);
    if (trace) trace->unit_normal = normal;
    if (state.per_pixel && !trace) {
        // The phong program's varyings: (MV * position).xyz, the inverse transpose times the normal
        // (no NORMALIZE/RESCALE), the unclamped colour. Lighting happens per fragment.
        vo.eye_position = glm::vec3(dvec3(eye4));
        vo.eye_normal = glm::vec3(d.normal_matrix * dvec3(vi.normal));
        vo.vertex_color = vi.color;
        vo.color[0][0] = vo.color[1][0] = to_float(dvec4(vi.color));
        return;
    }
    if (!ls.enabled) {
        const glm::vec4 c = to_float(dvec4(vi.color));
        vo.color[0][0] = vo.color[1][0] = c;
        if (trace) trace->color[0][0] = trace->color[1][0] = c;
        return;
    }
    const int faces = ls.model.two_side ? 2 : 1;
    for (int f = 0; f < faces; ++f) {
        const Material& m = f ? ls.back : ls.front;
        auto pick = [&](int term, glm::vec4 value) {
            return (cm_mask & (1u << (f * 4 + term))) ? rgb(vi.color) : rgb(value);
        };
        FaceMaterial fm{pick(0, m.ambient), pick(1, m.diffuse), pick(2, m.specular), pick(3, m.emission),
                        (cm_mask & (1u << (f * 4 + 1))) ? double(vi.color.w) : double(m.diffuse.w),
                        double(m.shininess)};
        const dvec3 nrm = f ? -normal : normal;
        dvec3 primary = fm.emission + fm.ambient * rgb(ls.model.ambient);
        dvec3 secondary(0.0);
        FaceTerms* ft = trace ? &trace->face[f] : nullptr;
        if (ft) ft->scene = primary;
        for (int li = 0; li < 8; ++li) {
            const Light& L = ls.lights[li];
            if (!L.enabled) continue;
            const dvec4 P(L.position_eye);
            // The spec's conditions: att_i for w != 0 only, spot_i for cutoff != 180 whatever w is.
            const LightClass kind = classify_light(L, LightRules::spec);
            dvec3 VP;
            double att = 1.0, dist = 0.0;
            if (!kind.positional) {
                VP = unit(dvec3(P));
            } else {
                // The equation itself for every positional light, (1, 0, 0) included (exactly 1 at a
                // finite distance), rather than kind.attenuated's shortcut: the oracle stays literal.
                const dvec3 dv = dvec3(P) / P.w - V;
                dist = std::sqrt(glm::dot(dv, dv));
                VP = unit(dv);
                const double den = double(L.constant_attenuation) + double(L.linear_attenuation) * dist +
                                   double(L.quadratic_attenuation) * dist * dist;
                att = (den > 1.0 / kMaxAttenuation) ? 1.0 / den : kMaxAttenuation;
                if (std::isnan(att)) att = kMaxAttenuation;
            }
            double spot = 1.0, spot_cos = 0.0, cos_cutoff = -1.0;
            if (kind.spot) {
                const double c = glm::dot(-VP, unit(dvec3(L.spot_direction_eye)));
                cos_cutoff = L.spot_cutoff == 90.0f ? 0.0 : std::cos(double(L.spot_cutoff) * M_PI / 180.0);
                spot_cos = c;
                // '>=' with kConeSlack: a vertex exactly on the cone edge must not fall out through the
                // double rounding of cos() and of the normalised vectors
                spot = (c >= cos_cutoff - kConeSlack) ? std::pow(std::clamp(c, 0.0, 1.0), double(L.spot_exponent))
                                                      : 0.0;
            }
            const double ndotl = glm::dot(nrm, VP);
            const double diff = std::max(ndotl, 0.0);
            const dvec3 eye_dir = ls.model.local_viewer ? unit(-V) : dvec3(0, 0, 1);
            double ndoth;
            if (state.specular == SpecularModel::phong) {
                // The Phong reflection model (beyond GL): r = 2(n.VP)n - VP, (r.v)^s in place of (n.h)^s
                const dvec3 r = 2.0 * ndotl * nrm - VP;
                ndoth = std::max(glm::dot(r, eye_dir), 0.0);
            } else {
                const dvec3 h = unit(VP + eye_dir);
                ndoth = std::max(glm::dot(nrm, h), 0.0);
            }
            const double fi = diff != 0.0 ? 1.0 : 0.0;
            const double spec = fi * std::pow(ndoth, fm.shininess); // pow(0, 0) == 1
            const double k = att * spot;
            const dvec3 a = k * (fm.ambient * rgb(L.ambient));
            const dvec3 dd = k * (diff * fm.diffuse * rgb(L.diffuse));
            primary += k * (fm.ambient * rgb(L.ambient) + diff * fm.diffuse * rgb(L.diffuse));
            const dvec3 s = k * spec * fm.specular * rgb(L.specular);
            if (ls.model.separate_specular) secondary += s;
            else primary += s;
            if (ft) {
                LightTerms t;
                t.light = li;
                t.positional = kind.positional;
                t.spotlight = kind.spot;
                t.attenuated = kind.positional;
                t.vp = VP;
                t.distance = dist;
                t.attenuation = att;
                t.spot_cos = spot_cos;
                t.cos_cutoff = cos_cutoff;
                t.spot = spot;
                t.n_dot_l = ndotl;
                t.n_dot_h = ndoth;
                t.specular_power = spec;
                t.ambient = a;
                t.diffuse = dd;
                t.specular = s;
                ft->lights.push_back(t);
            }
        }
        vo.color[f][0] = to_float(dvec4(primary, fm.alpha));
        vo.color[f][1] = ls.model.separate_specular ? to_float(dvec4(secondary, 1.0)) : glm::vec4(0, 0, 0, 1);
        if (ft) {
            ft->primary = primary;
            ft->secondary = secondary;
            ft->color[0] = vo.color[f][0];
            ft->color[1] = vo.color[f][1];
        }
    }
    if (faces == 1) {
        vo.color[1][0] = vo.color[0][0];
        vo.color[1][1] = vo.color[0][1];
    }
    if (trace)
        for (int f = 0; f < 2; ++f)
            for (int w = 0; w < 2; ++w) trace->color[f][w] = vo.color[f][w];
}

} // namespace

void run(const VertexState& state, const VertexIn* in, VertexOut* out, std::size_t n) {
    const Derived d = derive(state);
    for (std::size_t v = 0; v < n; ++v) light_vertex(d, state, in[v], out[v], nullptr);
}

void run_one(const VertexState& state, const VertexIn& in, VertexOut& out, VertexTrace* trace) {
    light_vertex(derive(state), state, in, out, trace);
}

} // namespace ffshim::spec
