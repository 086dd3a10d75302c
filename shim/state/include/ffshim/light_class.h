// What a light's parameters make of it: the one place that decides whether a light is positional, a
// spotlight or attenuated. The vertex stage, per-pixel lighting and shim:fast choose their light programs
// from it; ffconform's replay, knife edges, coverage table and curve model ask it too, so they cannot
// disagree about which terms of the lighting equation a light has.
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
    // The spot factor applies: GL_SPOT_CUTOFF != 180 (degrees). Both Mesa and the spec apply it to a
    // directional light too, against VP = the light's direction (measured: docs/mesa-facts.md,
    // "Directional spotlights").
    bool spot = false;
    // The attenuation factor can differ from 1: a positional light whose (k0, k1, k2) is not (1, 0, 0).
    // A directional light is never attenuated (its distance is undefined).
    bool attenuated = false;
    constexpr bool operator==(const LightClass&) const = default;
};

// `position_w` is GL_POSITION's w; `spot_cutoff` GL_SPOT_CUTOFF in degrees (0..90 or 180); `k0`, `k1`, `k2`
// the constant, linear and quadratic attenuation factors.
constexpr LightClass classify_light(double position_w, double spot_cutoff, double k0, double k1, double k2,
                                    LightRules rules = LightRules::mesa) noexcept {
    (void)rules; // Mesa and the spec agree on all three today; each departure goes here, by `rules`
    LightClass c;
    c.positional = position_w != 0.0;
    c.spot = spot_cutoff != 180.0;
    c.attenuated = c.positional && !(k0 == 1.0 && k1 == 0.0 && k2 == 0.0);
    return c;
}

} // namespace ffshim
