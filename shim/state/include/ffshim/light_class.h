// What a light's parameters make of it: the one place that decides whether a light is positional, a
// spotlight or attenuated. The vertex stage (both the specialised programs and their choice of eye or
// object space), per-pixel lighting, shim:fast and shim:spec choose their light programs from it;
// ffconform's replay, knife edges, coverage table and curve model can ask it too, so nothing disagrees
// about which terms of the lighting equation a light has.
//
// Header-only and free of GL state, so the drop-in library and the ffconform tool share it.
#pragma once

namespace ffshim {

// Whose behaviour is asked for: Mesa 22.3's fixed-function vertex program (llvmpipe and softpipe alike),
// or the GL text (OpenGL 2.1 §2.14.1).
enum class LightRules { mesa, spec };

struct LightClass {
    // GL_POSITION's w != 0: VP runs from the vertex to the light; w == 0: VP is the light's direction.
    bool positional = false;
    // The spot factor applies: GL_SPOT_CUTOFF != 180 (degrees), whatever w is. The spec's spot_i has no
    // condition on w; Mesa's state key (ffvertex_prog.c make_state_key: light_spotcutoff_is_180) has none
    // either, and its spot factor then reads VP = the light's normalised direction. Measured on Mesa 22.3.6,
    // llvmpipe (with and without FMA) and softpipe alike: a plane (normal +z) under a directional light
    // from +z with diffuse 0.8 reads 0.8 with the spot direction along the light (0, 0, -1) for every
    // cutoff; 0 (dark: only the scene colour remains) with the spot direction reversed, for cutoffs 10..90;
    // 20° off the light, 0 at cutoff 10, 0.8 at 30..90 with exponent 0 and 0.8 cos(20°)^8 = 0.48638 with
    // exponent 8 (docs/mesa-facts.md, "Directional spotlights"; tests/test_shim_light_mesa.cpp keeps it).
    bool spot = false;
    // The attenuation factor can differ from 1: a positional light whose (k0, k1, k2) is not (1, 0, 0).
    // A directional light is never attenuated (the spec: att_i = 1 for w = 0; Mesa: no distance to
    // attenuate by). Measured: k = (2, 0, 0), (0, 1, 0) and (0, 0, 3) on a directional light, with and
    // without a spot, read the same 0.8 as (1, 0, 0) on both drivers.
    bool attenuated = false;
    constexpr bool operator==(const LightClass&) const = default;
};

// `position_w` is GL_POSITION's w; `spot_cutoff` GL_SPOT_CUTOFF in degrees (0..90 or 180); `k0`, `k1`, `k2`
// the constant, linear and quadratic attenuation factors. Floats convert to double exactly, so a float
// state asks the same question.
constexpr LightClass classify_light(double position_w, double spot_cutoff, double k0, double k1, double k2,
                                    LightRules rules = LightRules::mesa) noexcept {
    // Mesa and the spec agree on all three (measured above); a departure found later goes here, by `rules`.
    // (Where they do differ -- the strict cone test, pow(0, 0) -- is arithmetic inside the terms, not which
    // terms a light has.)
    (void)rules;
    LightClass c;
    c.positional = position_w != 0.0; // (a NaN w counts as positional)
    c.spot = spot_cutoff != 180.0;
    c.attenuated = c.positional && !(k0 == 1.0 && k1 == 0.0 && k2 == 0.0);
    return c;
}

// The same for a GL light of the shim's state (ffshim/state.h's Light or anything with its fields).
template <typename GlLight>
constexpr LightClass classify_light(const GlLight& light, LightRules rules = LightRules::mesa) noexcept {
    return classify_light(light.position_eye.w, light.spot_cutoff, light.constant_attenuation,
                          light.linear_attenuation, light.quadratic_attenuation, rules);
}

} // namespace ffshim
