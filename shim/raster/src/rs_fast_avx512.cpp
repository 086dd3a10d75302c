// shim:fast's AVX-512 raster: the sixteen-pixel loop. This file is compiled for AVX2, FMA, BMI2 and AVX-512 F, VL, BW
// and DQ (CMakeLists.txt) and runs only where Arithmetic::avx512 and Arithmetic::cpu allow it (fast_loop_for).
#include "rs_fast.h"
#include "rs_fast_walk.h"

#include <immintrin.h>

#include <cstdint>

namespace ffshim::raster {
namespace {

// fast_loop sixteen pixels per step, on CPUs with AVX-512 (Arithmetic::avx512): the same edge functions, depth,
// colours and stores pixel for pixel, in 512-bit lanes under mask registers (masked loads and stores of whole
// blocks; the stencil's bytes, too, so no bound on the plane's end is needed). One block per row for triangles up to
// sixteen pixels wide.
// GCC 12's AVX-512 intrinsics pass an undefined vector as their merge source (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Sixteen lanes of AVX-512 for walk_blocks: a mask register's bit per covered lane.
struct Lanes16 {
    using Int = __m512i;
    using Float = __m512;
    using Mask = __mmask16;
    static constexpr int kWidth = 16;
    static Int lane() { return _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }
    static Int splat(std::int32_t v) { return _mm512_set1_epi32(v); }
    static Int add(Int a, Int b) { return _mm512_add_epi32(a, b); }
    static Int lane_times(std::int32_t step) { return _mm512_mullo_epi32(lane(), splat(step)); }
    static Float columns(int x0) { return _mm512_cvtepi32_ps(add(splat(x0), lane())); }
    static Float splat_f(float v) { return _mm512_set1_ps(v); }
    static Float add_f(Float a, Float b) { return _mm512_add_ps(a, b); }
    static Float madd_f(Float a, Float b, Float c) { return _mm512_fmadd_ps(a, b, c); }
    static Mask inside(const Int (&ve)[3]) {
        const Int zero = _mm512_setzero_si512();
        const Mask k = _mm512_mask_cmpgt_epi32_mask(_mm512_cmpgt_epi32_mask(ve[0], zero), ve[1], zero);
        return _mm512_mask_cmpgt_epi32_mask(k, ve[2], zero);
    }
    static Mask first_lanes(int n) { return static_cast<Mask>((1u << n) - 1); } // 1 <= n <= 16
    static Mask both(Mask a, Mask b) { return static_cast<Mask>(a & b); }
    static bool none(Mask m) { return m == 0; }
};

template <bool Rgba8, GLenum Func, bool ReplaceStencil>
void fast_loop16(const FragmentOps& f, const FastTriangle& t) {
    std::uint32_t* const depth_plane = f.depth_plane;
    std::uint8_t* const stencil_plane = f.stencil_plane;
    std::uint8_t* const color8 = f.color8;
    float* const color32f = f.color32f;
    const bool write_z = f.depth && f.depth_write;
    const auto shade_block = [&](std::size_t i, __mmask16 inside, __m512 fx, __m512 fy, const __m512 (&row)[4]) {
        // z24_lanes in sixteen lanes: the same operations.
        const __m512 z = _mm512_fmadd_ps(_mm512_set1_ps(t.cz.dady), fy,
                                         _mm512_fmadd_ps(_mm512_set1_ps(t.cz.dadx), fx, _mm512_set1_ps(t.cz.a0)));
        const __m512 scaled = _mm512_mul_ps(_mm512_min_ps(_mm512_set1_ps(1.0f), z), _mm512_set1_ps(16777215.0f));
        const __m512i z24 = _mm512_cvtps_epi32(_mm512_max_ps(scaled, _mm512_setzero_ps()));
        std::uint32_t* depth = depth_plane + i;
        __mmask16 pass = inside;
        if constexpr (Func != GL_ALWAYS) { // unorm24 values: the signed compare is the unsigned one
            const __m512i d = _mm512_maskz_loadu_epi32(inside, depth);
            pass = Func == GL_LESS ? _mm512_mask_cmpgt_epi32_mask(inside, d, z24)
                                   : _mm512_mask_cmpge_epi32_mask(inside, d, z24);
        }
        if (write_z) _mm512_mask_storeu_epi32(depth, pass, z24);
        if (pass == 0) return;
        if constexpr (ReplaceStencil) {
            const __m128i s = _mm_maskz_loadu_epi8(pass, stencil_plane + i);
            const __m128i keep = _mm_set1_epi8(static_cast<char>(~f.write_mask));
            const __m128i put = _mm_set1_epi8(static_cast<char>(f.ref & f.write_mask));
            _mm_mask_storeu_epi8(stencil_plane + i, pass, _mm_or_si128(_mm_and_si128(s, keep), put));
        }
        __m512 v[4];
        for (int ch = 0; ch < 4; ++ch) v[ch] = _mm512_fmadd_ps(_mm512_set1_ps(t.color.dadx[ch]), fx, row[ch]);
        if constexpr (Rgba8) {
            __m512i u[4];
            for (int ch = 0; ch < 4; ++ch) u[ch] = _mm512_cvtps_epi32(_mm512_min_ps(_mm512_set1_ps(255.0f), v[ch]));
            const __m512i rg = _mm512_packs_epi32(u[0], u[1]), ba = _mm512_packs_epi32(u[2], u[3]);
            const __m512i to_pixels =
                _mm512_broadcast_i32x4(_mm_setr_epi8(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15));
            const __m512i bytes = _mm512_shuffle_epi8(_mm512_packus_epi16(rg, ba), to_pixels);
            _mm512_mask_storeu_epi32(color8 + i * 4, pass, bytes);
        } else {
            // Per 128-bit lane j: pixel 4j + k in p[k]; then a 4x4 transpose of the lanes to pixels 4m..4m+3 per store.
            const __m512 rg_lo = _mm512_unpacklo_ps(v[0], v[1]), rg_hi = _mm512_unpackhi_ps(v[0], v[1]);
            const __m512 ba_lo = _mm512_unpacklo_ps(v[2], v[3]), ba_hi = _mm512_unpackhi_ps(v[2], v[3]);
            const __m512 p0 = _mm512_shuffle_ps(rg_lo, ba_lo, 0x44), p1 = _mm512_shuffle_ps(rg_lo, ba_lo, 0xee);
            const __m512 p2 = _mm512_shuffle_ps(rg_hi, ba_hi, 0x44), p3 = _mm512_shuffle_ps(rg_hi, ba_hi, 0xee);
            const __m512 t0 = _mm512_shuffle_f32x4(p0, p1, 0x44), t1 = _mm512_shuffle_f32x4(p2, p3, 0x44);
            const __m512 t2 = _mm512_shuffle_f32x4(p0, p1, 0xee), t3 = _mm512_shuffle_f32x4(p2, p3, 0xee);
            const __m512 pixels[4] = {_mm512_shuffle_f32x4(t0, t1, 0x88), _mm512_shuffle_f32x4(t0, t1, 0xdd),
                                      _mm512_shuffle_f32x4(t2, t3, 0x88), _mm512_shuffle_f32x4(t2, t3, 0xdd)};
            for (int m = 0; m < 4; ++m) {
                // The four pixels' bits, each to its four floats.
                const unsigned bits = (pass >> (4 * m)) & 15u;
                const auto k = static_cast<__mmask16>(_pdep_u32(bits, 0x1111u) * 15u);
                _mm512_mask_storeu_ps(color32f + (i + 4 * m) * 4, k, pixels[m]);
            }
        }
    };
    walk_blocks<Lanes16>(f, t, shade_block);
}
#pragma GCC diagnostic pop

template <bool Rgba8, GLenum Func, bool ReplaceStencil> struct Loop16 {
    static void run(const FragmentOps& f, const FastTriangle& t) { fast_loop16<Rgba8, Func, ReplaceStencil>(f, t); }
};

} // namespace

FastLoop fast_loop_avx512(const FragmentOps& ops) { return fast_loop_of<Loop16>(ops); }

} // namespace ffshim::raster
