// Scalar building blocks of the vertex stage whose float results must match Mesa 22.3 bit for bit:
// gallivm's pow/exp2/log2 polynomials, Mesa's matrix analysis and inversion (src/mesa/math/m_matrix.c,
// src/util/u_math.c) and the C-side normalisations (NORMALIZE_3FV). Exposed so that tests can check
// each piece on its own. Every function documents the operation order it reproduces.
#pragma once

#include <array>
#include <cstdint>

namespace ffshim::lightmath {

// ---- gallivm (lp_bld_arit.c, Mesa 22.3) ----------------------------------------------------------

// log2 with edge cases (lp_build_log2_safe): x < 0 -> NaN, x == +-0 -> -inf, x >= inf -> inf; otherwise
// exponent + y*P(y^2) with y = (m-1)/(m+1), m the mantissa in [1,2), P the degree-4 minimax polynomial.
// NaN input is NOT special-cased (its exponent/mantissa bits go through the polynomial), as in gallivm.
// fma: whether the multiply-adds (lp_build_mad) are fused, i.e. whether the CPU has FMA.
float lp_log2_safe(float x, bool fma) noexcept;

// exp2: x clamped to [-126.99999, 128] (NaN kept), 2^floor(x) built in the exponent bits times the
// degree-5 polynomial of the fraction (lp_build_exp2).
float lp_exp2(float x, bool fma) noexcept;

// pow as llvmpipe builds it (lp_build_pow): x == 0 ? 0 : exp2(log2_safe(x) * y). So pow(0, 0) == 0.
// Fused (fma) through std::fma: libm's fmaf, on any CPU.
float lp_pow(float x, float y, bool fma) noexcept;
// lp_pow(x, y, true) compiled for the CPU's FMA instructions: the same bits, faster. Only where the CPU has
// FMA (Arithmetic::cpu.fma); the caller decides, from its Arithmetic.
float lp_pow_fma_hw(float x, float y) noexcept;

// ---- Mesa C-side helpers ---------------------------------------------------------------------------

// NORMALIZE_3FV: len = x*x + y*y + z*z (left to right, float); if (len != 0) v *= 1.0f / sqrtf(len).
void normalize3_mesa(float v[3]) noexcept;

// ---- Mesa GLmatrix (m_matrix.c) --------------------------------------------------------------------

// Geometry flags, as MAT_FLAG_* in m_matrix.c.
enum MatFlag : std::uint32_t {
    kMatGeneral = 0x1,
    kMatRotation = 0x2,
    kMatTranslation = 0x4,
    kMatUniformScale = 0x8,
    kMatGeneralScale = 0x10,
    kMatGeneral3D = 0x20,
    kMatPerspective = 0x40,
    kMatSingular = 0x80,
    // MAT_DIRTY_FLAGS: the geometry flags are not to be trusted (glLoadMatrix, glMultMatrix), so the next
    // analysis starts from scratch; without it, analyse_from_flags reads the flags the matrix commands set.
    kMatDirtyFlags = 0x200,
};
enum class MatType : std::uint8_t { general, identity, no_rot_3d, perspective, rot_2d, no_rot_2d, rot_3d };

struct MesaMatrix {
    std::array<float, 16> m{};   // column-major, as GL
    std::array<float, 16> inv{}; // Mesa's inverse (identity when singular)
    std::uint32_t flags = 0;     // geometry flags after analysis
    MatType type = MatType::identity;

    // A matrix loaded with glLoadMatrixf: flags GENERAL|DIRTY, so Mesa analyses it from scratch
    // (analyse_from_scratch, with its 1e-6 tolerances) and inverts it with the routine its type
    // selects (inv_mat_tab). glRotate/glScale-built matrices carry flags from their history instead:
    // analysed() below (docs/mesa-facts.md, "Matrix flags").
    static MesaMatrix loaded(const float m[16]) noexcept;
    // A matrix with the flags its commands left (the shim's matrix stacks keep them as Mesa's GLmatrix does):
    // with kMatDirtyFlags, as loaded(); without, _math_matrix_analyse's analyse_from_flags picks the type from
    // the flags, so that a glRotate'd and uniformly glScale'd modelview is angle-preserving and inverted by
    // scaling its transpose, where analyse_from_scratch would call it a general 3D matrix.
    static MesaMatrix analysed(const float m[16], std::uint32_t flags) noexcept;

    bool length_preserving() const noexcept; // _math_matrix_is_length_preserving
    bool is_3d() const noexcept;             // TEST_MAT_FLAGS(MAT_FLAGS_3D)
};

// _math_matrix_mul_matrix(dest, a, b): dest = a * b, matmul34 when the union of the flags is 3D,
// else matmul4; sums left to right, unfused.
std::array<float, 16> mesa_matmul(const MesaMatrix& a, const MesaMatrix& b) noexcept;

// util_invert_mat4x4 (Gauss-Jordan with partial pivoting, float). Returns false when singular.
bool mesa_invert_general(float out[16], const float m[16]) noexcept;

} // namespace ffshim::lightmath
