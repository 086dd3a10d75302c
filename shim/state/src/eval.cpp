// Evaluator arithmetic in Mesa 22.3's operation order (docs/mesa-facts.md, "Evaluators"). Every expression below is
// evaluated in float, left to right as written, without contraction (-ffp-contract=off): a Bernstein coefficient
// times a power times a control point is (c * t) * p, a blend is (s * a) + (t * b).
#include "ffshim/eval.h"

#include <algorithm>
#include <cstddef>

namespace ffshim {

namespace {

// 1 / i in float for i in 1 .. kMaxEvalOrder - 1 (Mesa's table of reciprocals, built once).
struct Reciprocals {
    std::array<float, kMaxEvalOrder> r{};
    constexpr Reciprocals() {
        for (int i = 1; i < kMaxEvalOrder; ++i) r[static_cast<std::size_t>(i)] = 1.0f / static_cast<float>(i);
    }
};
constexpr Reciprocals kReciprocal; // computed by the compiler (IEEE float division, as at run time)

// Horner's scheme along one parameter: `order` points of dim components, `stride` floats apart, at t, into out.
void horner(const float* cp, std::size_t stride, float* out, float t, unsigned dim, unsigned order) {
    if (order < 2) {
        for (unsigned k = 0; k < dim; ++k) out[k] = cp[k];
        return;
    }
    const float s = 1.0f - t;
    float coefficient = static_cast<float>(order - 1);
    for (unsigned k = 0; k < dim; ++k) out[k] = s * cp[k] + coefficient * t * cp[stride + k];
    float power = t * t;
    for (unsigned i = 2; i < order; ++i) {
        coefficient *= static_cast<float>(order - i);
        coefficient *= kReciprocal.r[i];
        const float* p = cp + i * stride;
        for (unsigned k = 0; k < dim; ++k) out[k] = s * out[k] + coefficient * power * p[k];
        power *= t;
    }
}

} // namespace

void eval_horner_curve(const float* cp, float* out, float t, unsigned dim, unsigned order) {
    horner(cp, dim, out, t, dim, order);
}

void eval_horner_surface(float* cn, float* out, float u, float v, unsigned dim, unsigned uorder, unsigned vorder) {
    float* curve = cn + std::size_t(uorder) * vorder * dim; // the scratch: one curve's control points
    const std::size_t row = std::size_t(vorder) * dim;      // from one u to the next
    if (vorder > uorder) {
        if (uorder < 2) return horner(cn, dim, out, v, dim, vorder);
        // The curve in v through the points of each column evaluated in u, then that curve at v.
        for (unsigned j = 0; j < vorder; ++j) horner(cn + std::size_t(j) * dim, row, curve + std::size_t(j) * dim, u, dim, uorder);
        return horner(curve, dim, out, v, dim, vorder);
    }
    if (vorder < 2) return horner(cn, dim, out, u, dim, uorder);
    // The curve in u through each row evaluated in v, then that curve at u.
    for (unsigned i = 0; i < uorder; ++i) horner(cn + i * row, dim, curve + std::size_t(i) * dim, v, dim, vorder);
    horner(curve, dim, out, u, dim, uorder);
}

void eval_de_casteljau_surface(float* cn, float* out, float* du, float* dv, float u, float v, unsigned dim,
                               unsigned uorder, unsigned vorder) {
    const float us = 1.0f - u, vs = 1.0f - v;
    const unsigned lower = std::min(uorder, vorder);
    const std::size_t row = std::size_t(vorder) * dim;
    float* net = cn + std::size_t(uorder) * vorder * dim; // the scratch: one component's uorder x vorder values
    // Control point (i, j), component k; scratch value (i, j). Both index the one buffer, as Mesa's do: an order-1
    // map read past its points reads the scratch (undefined in Mesa, whose scratch starts uninitialised).
    for (unsigned k = 0; k < dim; ++k) {
        const auto P = [&](unsigned i, unsigned j) -> float { return cn[i * row + std::size_t(j) * dim + k]; };
        const auto D = [&](unsigned i, unsigned j) -> float& { return net[std::size_t(i) * vorder + j]; };
        if (lower < 3) {
            if (uorder == vorder) {
                du[k] = vs * (P(1, 0) - P(0, 0)) + v * (P(1, 1) - P(0, 1));
                dv[k] = us * (P(0, 1) - P(0, 0)) + u * (P(1, 1) - P(1, 0));
                out[k] = us * (vs * P(0, 0) + v * P(0, 1)) + u * (vs * P(1, 0) + v * P(1, 1));
            } else if (lower == uorder) {
                // One step in u (row 0 the point, row 1 the u difference), then the steps in v.
                D(1, 0) = P(1, 0) - P(0, 0);
                D(0, 0) = us * P(0, 0) + u * P(1, 0);
                for (unsigned j = 0; j + 1 < vorder; ++j) {
                    D(1, j + 1) = P(1, j + 1) - P(0, j + 1);
                    D(1, j) = vs * D(1, j) + v * D(1, j + 1);
                    D(0, j + 1) = us * P(0, j + 1) + u * P(1, j + 1);
                    D(0, j) = vs * D(0, j) + v * D(0, j + 1);
                }
                for (unsigned h = lower; h + 1 < vorder; ++h)
                    for (unsigned j = 0; j < vorder - h; ++j) {
                        D(1, j) = vs * D(1, j) + v * D(1, j + 1);
                        D(0, j) = vs * D(0, j) + v * D(0, j + 1);
                    }
                dv[k] = D(0, 1) - D(0, 0);
                du[k] = vs * D(1, 0) + v * D(1, 1);
                out[k] = vs * D(0, 0) + v * D(0, 1);
            } else {
                // One step in v (column 0 the point, column 1 the v difference), then the steps in u.
                D(0, 1) = P(0, 1) - P(0, 0);
                D(0, 0) = vs * P(0, 0) + v * P(0, 1);
                for (unsigned i = 0; i + 1 < uorder; ++i) {
                    D(i + 1, 1) = P(i + 1, 1) - P(i + 1, 0);
                    D(i, 1) = us * D(i, 1) + u * D(i + 1, 1);
                    D(i + 1, 0) = vs * P(i + 1, 0) + v * P(i + 1, 1);
                    D(i, 0) = us * D(i, 0) + u * D(i + 1, 0);
                }
                for (unsigned h = lower; h + 1 < uorder; ++h)
                    for (unsigned i = 0; i < uorder - h; ++i) {
                        D(i, 1) = us * D(i, 1) + u * D(i + 1, 1);
                        D(i, 0) = us * D(i, 0) + u * D(i + 1, 0);
                    }
                du[k] = D(1, 0) - D(0, 0);
                dv[k] = us * D(0, 1) + u * D(1, 1);
                out[k] = us * D(0, 0) + u * D(1, 0);
            }
            continue;
        }
        // Both orders 3 or more: bilinear steps until a 2 x 2 net remains in the lower order's direction.
        for (unsigned i = 0; i + 1 < uorder; ++i) {
            D(i, 0) = us * P(i, 0) + u * P(i + 1, 0);
            for (unsigned j = 0; j + 1 < vorder; ++j) {
                D(i, j + 1) = us * P(i, j + 1) + u * P(i + 1, j + 1);
                D(i, j) = vs * D(i, j) + v * D(i, j + 1);
            }
        }
        for (unsigned h = 2; h + 1 < lower; ++h)
            for (unsigned i = 0; i < uorder - h; ++i) {
                D(i, 0) = us * D(i, 0) + u * D(i + 1, 0);
                for (unsigned j = 0; j < vorder - h; ++j) {
                    D(i, j + 1) = us * D(i, j + 1) + u * D(i + 1, j + 1);
                    D(i, j) = vs * D(i, j) + v * D(i, j + 1);
                }
            }
        if (uorder == vorder) {
            du[k] = vs * (D(1, 0) - D(0, 0)) + v * (D(1, 1) - D(0, 1));
            dv[k] = us * (D(0, 1) - D(0, 0)) + u * (D(1, 1) - D(1, 0));
            out[k] = us * (vs * D(0, 0) + v * D(0, 1)) + u * (vs * D(1, 0) + v * D(1, 1));
        } else if (lower == uorder) {
            // The last step in u (row 2 keeps the u difference), then linear steps in v.
            D(2, 0) = D(1, 0) - D(0, 0);
            D(0, 0) = us * D(0, 0) + u * D(1, 0);
            for (unsigned j = 0; j + 1 < vorder; ++j) {
                D(2, j + 1) = D(1, j + 1) - D(0, j + 1);
                D(2, j) = vs * D(2, j) + v * D(2, j + 1);
                D(0, j + 1) = us * D(0, j + 1) + u * D(1, j + 1);
                D(0, j) = vs * D(0, j) + v * D(0, j + 1);
            }
            for (unsigned h = lower; h + 1 < vorder; ++h)
                for (unsigned j = 0; j < vorder - h; ++j) {
                    D(2, j) = vs * D(2, j) + v * D(2, j + 1);
                    D(0, j) = vs * D(0, j) + v * D(0, j + 1);
                }
            dv[k] = D(0, 1) - D(0, 0);
            du[k] = vs * D(2, 0) + v * D(2, 1);
            out[k] = vs * D(0, 0) + v * D(0, 1);
        } else {
            // The last step in v (column 2 keeps the v difference), then linear steps in u.
            D(0, 2) = D(0, 1) - D(0, 0);
            D(0, 0) = vs * D(0, 0) + v * D(0, 1);
            for (unsigned i = 0; i + 1 < uorder; ++i) {
                D(i + 1, 2) = D(i + 1, 1) - D(i + 1, 0);
                D(i, 2) = us * D(i, 2) + u * D(i + 1, 2);
                D(i + 1, 0) = vs * D(i + 1, 0) + v * D(i + 1, 1);
                D(i, 0) = us * D(i, 0) + u * D(i + 1, 0);
            }
            for (unsigned h = lower; h + 1 < uorder; ++h)
                for (unsigned i = 0; i < uorder - h; ++i) {
                    D(i, 2) = us * D(i, 2) + u * D(i + 1, 2);
                    D(i, 0) = us * D(i, 0) + u * D(i + 1, 0);
                }
            du[k] = D(1, 0) - D(0, 0);
            dv[k] = us * D(0, 2) + u * D(1, 2);
            out[k] = us * D(0, 0) + u * D(1, 0);
        }
    }
}

namespace {

// The scratch Mesa allocates after a 2-D map's points: max(uorder, vorder) points for Horner, uorder * vorder values
// for de Casteljau (none for a 2 x 2 map, which de Casteljau evaluates without it). A 1-D map has none; this keeps
// one uorder * vorder net beside the points in any case, so that no read of an order-1 map leaves the buffer.
std::size_t scratch_floats(int dims, int uorder, int vorder, int comps) {
    if (dims == 1) return 0;
    const std::size_t horner_space = std::size_t(std::max(uorder, vorder)) * comps;
    const std::size_t casteljau_space = std::size_t(uorder) * vorder + std::size_t(uorder + 1) * vorder * comps;
    return std::max(horner_space, casteljau_space);
}

} // namespace

EvalMap make_eval_map(int index, int dims, int uorder, int vorder, float u1, float u2, float v1, float v2,
                      const float* packed) {
    EvalMap m;
    const int comps = eval_components(index);
    m.uorder = uorder;
    m.vorder = dims == 1 ? 1 : vorder;
    m.u1 = u1;
    m.u2 = u2;
    m.du = 1.0f / (u2 - u1);
    if (dims == 2) {
        m.v1 = v1;
        m.v2 = v2;
        m.dv = 1.0f / (v2 - v1);
    }
    const std::size_t n = std::size_t(m.uorder) * m.vorder * comps;
    m.points.assign(n + scratch_floats(dims, m.uorder, m.vorder, comps), 0.0f);
    if (packed) std::copy(packed, packed + n, m.points.begin());
    m.has_points = packed != nullptr;
    return m;
}

EvalMap initial_eval_map(int index, int dims) {
    // OpenGL 2.1 table 5.2: colour (1,1,1,1), index 1, normal (0,0,1), texture coordinates (0,0,0,1), vertex (0,0,0,1).
    static constexpr float kColor[4] = {1, 1, 1, 1}, kIndex[1] = {1}, kNormal[3] = {0, 0, 1}, kZeroW[4] = {0, 0, 0, 1};
    const float* initial = index == kEvalColor4 ? kColor : index == kEvalIndex ? kIndex : index == kEvalNormal ? kNormal : kZeroW;
    EvalMap m = make_eval_map(index, dims, 1, 1, 0.0f, 1.0f, 0.0f, 1.0f, initial);
    m.du = m.dv = 0.0f; // Mesa's initial maps never set the reciprocal
    return m;
}

std::array<EvalMap, kEvalTargets> initial_eval_maps(int dims) {
    std::array<EvalMap, kEvalTargets> maps;
    for (int i = 0; i < kEvalTargets; ++i) maps[static_cast<std::size_t>(i)] = initial_eval_map(i, dims);
    return maps;
}

} // namespace ffshim
