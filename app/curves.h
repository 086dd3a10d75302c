// `ffconform curves`: the SGI OpenGL conformance suite's curve checks, which need no reference image.
// Each ramp is a scene file whose one sweep axis walks a lighting parameter (distance under attenuation,
// spot exponent, angle across the cone, shininess) in order. Every step is rendered on every backend (one
// worker per backend, reused across steps) and the centre pixel's red channel, as RGBA8 and as float, is
// checked against the GL 2.1 §2.14.1 equation evaluated here in double precision:
//   monotonic  the 8-bit values never step against the model's direction
//   steps      |Δfloat − Δmodel| ≤ eps between consecutive steps (eps = 1/(2^8−1) + 2^−13)
//   steps8     the same on the 8-bit values (q/255)
//   clamp      every float of the image lies in [0, 1] (GL clamps the vertex colour)
//   cutoff     where the model puts the vertices outside the spot cone, the 8-bit value is the model's
//              ambient-only value (only ramps that cross a cone edge)
// A ramp's "expect.broken" (case.h, KnownBreak) names properties some backends are known to break: those rows
// are "xfail" while broken and "xpass" (a failure) once they hold.
// README.md ("Curve checks") documents the command; the ramps are scenes/suites/curves/.
#pragma once

#include "ffconform/error.h"
#include "ffconform/scene.h"

#include <array>
#include <string>
#include <vector>

namespace ffc {

// The SGI step criterion: one 8-bit LSB plus 2^-13 (the slack the conformance suite allowed).
inline constexpr double kCurveEpsilon = 1.0 / 255.0 + 1.0 / 8192.0;

struct CurvesOptions {
    std::vector<std::string> inputs;   // ramps: scene files, folders, built-in suites; empty: "curves"
    std::vector<std::string> backends; // empty: the five (mesa, shim) x (llvmpipe, softpipe), shim:spec
    std::string json;                  // --json FILE; "" writes none
    double timeout_s = 120.0;          // per step and backend
    std::string executable;            // this program, for worker processes
};

// The double-precision model of one step: the lit colour (clamped to [0, 1]) of the ramp's plane, and
// whether its vertices lie outside the light's spot cone. Errors name what the model does not cover.
struct CurveModel {
    std::array<double, 4> rgba{};
    double spread = 0.0; // largest difference of a channel between the plane's corners
    bool outside_cone = false;
};
Result<CurveModel> curve_model(const scene::Scene& scene);

// Prints the table, writes --json, returns the exit code: 0 every property holds on every backend,
// 1 some property is broken unexpectedly or an expected break is gone, 2 bad input, 3 a backend could not
// start or render.
int curves_command(const CurvesOptions& options);

} // namespace ffc
