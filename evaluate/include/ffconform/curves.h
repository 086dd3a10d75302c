// Curve checks: the SGI OpenGL conformance suite's method, which needs no reference image. Each ramp is a
// scene file whose one sweep axis walks a lighting parameter (distance under attenuation, spot exponent,
// angle across the cone, shininess) in order. Every step's centre pixel (red, RGBA8 and float) is judged
// against the GL 2.1 §2.14.1 equation evaluated here in double precision (the model):
//   monotonic  the 8-bit values never step against the model's direction
//   steps      |Δfloat − Δmodel| ≤ eps between consecutive steps (eps = 1/(2^8−1) + 2^−13)
//   steps8     the same on the 8-bit values (q/255)
//   clamp      every float of the image lies in [0, 1] (GL clamps the vertex colour)
//   cutoff     where the model puts the vertices outside the spot cone, the 8-bit value is the model's
//              ambient-only value (only ramps that cross a cone edge)
// A ramp's "expect.broken" (case.h, KnownBreak) inverts a verdict as run's strict xfail does. The model, the
// ramps, the measuring through workers and the judge live here; `ffconform curves` (app/curves.cpp) prints
// and writes the results. README.md ("Curve checks") documents the command; the ramps are scenes/suites/curves/.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/case.h"
#include "ffconform/error.h"
#include "ffconform/image.h"
#include "ffconform/scene.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ffc {

// The SGI step criterion: one 8-bit LSB plus 2^-13 (the slack the conformance suite allowed).
inline constexpr double kCurveEpsilon = 1.0 / 255.0 + 1.0 / 8192.0;
// The channel measured: red.
inline constexpr int kCurveChannel = 0;

// The double-precision model of one step: the lit colour (clamped to [0, 1]) of the ramp's plane, and
// whether its vertices lie outside the light's spot cone. Errors name what the model does not cover (one
// light on one plane in eye space; a light whose terms Mesa and the spec classify alike).
struct CurveModel {
    std::array<double, 4> rgba{};
    double spread = 0.0; // largest difference of a channel between the plane's corners
    bool outside_cone = false;
};
Result<CurveModel> curve_model(const scene::Scene& scene);

struct Step {
    Case c;
    std::string param; // the swept value as the case id writes it
    CurveModel model;
};
struct Ramp {
    std::string name, source, axis;
    std::vector<Step> steps;
    int direction = 0; // the model's: -1 non-increasing, +1 non-decreasing, 0 constant
    bool crosses_cone = false;
};

// The ramps of `cases` (in order; one ramp per source file), each step modelled, each ramp's model
// monotonic and its expect.broken checked. Errors are bad input.
Result<std::vector<Ramp>> build_ramps(std::vector<Case> cases);
// The properties a ramp is judged on ("cutoff" only where it crosses a cone edge).
std::vector<std::string> properties_of(const Ramp& ramp);

struct Sample {
    int value8 = 0;
    std::optional<double> value_float;
    // The float image's worst value: the one farthest outside [0, 1] (NaN counts as the farthest).
    double worst = 0;
    int worst_x = 0, worst_y = 0, worst_channel = 0;
    bool outside_unit = false;
};
struct Measurement {
    std::vector<Sample> samples; // one per step, when every step rendered
    std::string error;           // a step that could not render
};
struct BackendRun {
    std::string name;
    BackendIdentity identity;
    std::string start_error;
    bool bad_input = false;
    std::vector<Measurement> ramps; // parallel to the ramps
};

// The centre pixel of a step's frame, and its float image's worst value.
Sample sample_of(const Image& image);
// Every step of every ramp on backend `run.name`, through one worker (started with `executable`).
void measure_ramps(BackendRun& run, const std::vector<Ramp>& ramps, const std::string& executable,
                   double timeout_s);

struct Verdict {
    std::string ramp, backend, property;
    // xfail: broken where the ramp's expect.broken says so; xpass: holds where it says it breaks.
    enum class Status { ok, broken, not_applicable, error, xfail, xpass } status = Status::ok;
    int step = -1; // the first step that breaks it
    std::string param;
    double from = 0, to = 0;
    bool has_from = false;
    int broken_steps = 0;
    std::string detail; // why, for the first broken step
    std::string message;
    std::string expect_key, why; // the expect.broken entry that applied (xfail, xpass), else ""

    const char* status_name() const {
        switch (status) {
        case Status::ok:
            return "ok";
        case Status::broken:
            return "broken";
        case Status::not_applicable:
            return "n/a";
        case Status::xfail:
            return "xfail";
        case Status::xpass:
            return "xpass";
        default:
            return "error";
        }
    }
};

// The verdicts on one ramp and backend, one per property, with the ramp's known breaks applied.
std::vector<Verdict> judge_ramp(const Ramp& ramp, const BackendRun& run, const Measurement& m);

} // namespace ffc
