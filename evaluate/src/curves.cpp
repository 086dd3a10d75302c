#include "ffconform/curves.h"

#include "ffconform/evaluate.h"
#include "ffconform/worker.h"

#include "ffconform/backend.h"
#include "ffconform/case.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <thread>

namespace ffc {

namespace {

constexpr int kChannel = kCurveChannel;
constexpr double kMaxSpread = 1.0 / 16384.0; // the plane's corners must be lit alike within this (1/64 LSB)

// --- the model: GL 2.1 §2.14.1 in double precision ------------------------------------------------

struct Vec3 {
    double x = 0, y = 0, z = 0;
};
Vec3 operator+(Vec3 a, Vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
Vec3 operator-(Vec3 a, Vec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
Vec3 operator*(Vec3 a, double s) {
    return {a.x * s, a.y * s, a.z * s};
}
double dot(Vec3 a, Vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 normalized(Vec3 v) {
    double length = std::sqrt(dot(v, v));
    return length > 0 ? v * (1.0 / length) : Vec3{};
}
using Rgba = std::array<double, 4>;

struct ModelError {
    std::string what;
};

struct Light {
    Rgba ambient, diffuse, specular, position;
    Vec3 spot_direction;
    double exponent = 0, cutoff = 180, k0 = 1, k1 = 0, k2 = 0;
};
struct Material {
    Rgba ambient{0.2, 0.2, 0.2, 1}, diffuse{0.8, 0.8, 0.8, 1}, specular{0, 0, 0, 1}, emission{0, 0, 0, 1};
    double shininess = 0;
};

struct VertexColour {
    Rgba rgba{};
    bool outside_cone = false;
};

// The lit colour of one vertex (eye space: the modelview is the identity), clamped as GL clamps it.
VertexColour light_vertex(Vec3 v, Vec3 n, const Light& light, const Material& m, const Rgba& scene_ambient,
                          bool local_viewer, bool separate_specular) {
    const ffshim::LightClass kind = ffshim::classify_light(light.position[3], light.cutoff, light.k0, light.k1,
                                                           light.k2, ffshim::LightRules::spec);
    const bool positional = kind.positional;
    Vec3 p{light.position[0], light.position[1], light.position[2]};
    Vec3 vp = positional ? p * (1.0 / light.position[3]) - v : p;
    const double d = std::sqrt(dot(vp, vp));
    const Vec3 l = normalized(vp);
    double att = 1.0;
    if (kind.attenuated) {
        const double denominator = light.k0 + light.k1 * d + light.k2 * d * d;
        if (!(denominator > 0)) throw ModelError{"the attenuation denominator k0 + k1 d + k2 d^2 is 0"};
        att = 1.0 / denominator;
    }
    VertexColour out;
    double spot = 1.0;
    if (kind.spot) {
        const double s = dot(l * -1.0, normalized(light.spot_direction));
        out.outside_cone = !(s >= std::cos(light.cutoff * std::numbers::pi / 180.0));
        spot = out.outside_cone ? 0.0 : std::pow(std::max(s, 0.0), light.exponent);
    }
    const double n_dot_l = std::max(dot(n, l), 0.0);
    const Vec3 eye = local_viewer ? normalized(v * -1.0) : Vec3{0, 0, 1};
    const double n_dot_h = std::max(dot(n, normalized(l + eye)), 0.0);
    const double f = n_dot_l > 0 ? 1.0 : 0.0;
    const double specular = f * std::pow(n_dot_h, m.shininess);
    Rgba primary{}, secondary{};
    for (int c = 0; c < 3; ++c) {
        primary[c] =
            m.emission[c] + m.ambient[c] * scene_ambient[c] +
            att * spot * (m.ambient[c] * light.ambient[c] + n_dot_l * m.diffuse[c] * light.diffuse[c]);
        const double spec = att * spot * specular * m.specular[c] * light.specular[c];
        (separate_specular ? secondary[c] : primary[c]) += spec;
    }
    primary[3] = m.diffuse[3];
    for (int c = 0; c < 4; ++c) {
        double value = std::clamp(primary[c], 0.0, 1.0);
        if (c < 3) value = std::min(value + std::clamp(secondary[c], 0.0, 1.0), 1.0); // the colour sum
        out.rgba[c] = value;
    }
    return out;
}

Rgba rgba(const scene::Vec4& v) { return {v[0], v[1], v[2], v[3]}; }

// The model of one step, from the case's typed scene; a scene beyond one light on one plane in eye space
// is refused, naming what is not modelled.
CurveModel model_of(const scene::Scene& s) {
    using scene::Scene;
    if (!s.lighting) throw ModelError{"\"lighting\" is not true"};
    if (!s.modelview.empty()) throw ModelError{"\"modelview\" is not empty (the model works in eye space)"};
    if (s.shade_model == Scene::Shade::Phong) throw ModelError{"\"shade_model\" \"phong\" is not modelled"};
    if (s.specular_model != Scene::Specular::Blinn) throw ModelError{"\"specular_model\" is not modelled"};
    if (s.color_material) throw ModelError{"\"color_material\" is not modelled"};
    if (s.lights.size() != 1) throw ModelError{"\"lights\" does not hold exactly one light"};
    const scene::Light& l = s.lights[0];
    if (l.space == scene::LightSpace::Ops) throw ModelError{"lights[0].space is an op list (not modelled)"};
    // The model is the spec's equation; where Mesa classifies a light otherwise (light_class.h records no such
    // departure today), no one model fits both.
    if (!(scene::light_class(l, ffshim::LightRules::spec) == scene::light_class(l, ffshim::LightRules::mesa)))
        throw ModelError{"lights[0]: Mesa and the spec give this light different terms (not modelled)"};
    Light light;
    light.ambient = rgba(l.ambient);
    light.diffuse = rgba(l.diffuse);
    light.specular = rgba(l.specular);
    light.position = rgba(l.position);
    light.spot_direction = {l.spot_direction[0], l.spot_direction[1], l.spot_direction[2]};
    light.exponent = l.spot_exponent;
    light.cutoff = l.spot_cutoff;
    light.k0 = l.constant_attenuation;
    light.k1 = l.linear_attenuation;
    light.k2 = l.quadratic_attenuation;
    const scene::Material front = s.front_material();
    Material material{rgba(front.ambient), rgba(front.diffuse), rgba(front.specular), rgba(front.emission),
                      front.shininess};

    if (s.objects.size() != 1) throw ModelError{"\"objects\" does not hold exactly one object"};
    const scene::Object& plane = s.objects[0];
    if (plane.type != scene::ObjectType::Plane) throw ModelError{"objects[0] is not a plane"};
    if (!plane.transform.empty()) throw ModelError{"objects[0].transform is not empty"};
    if (plane.plane_divisions != std::array<int, 2>{1, 1})
        throw ModelError{"objects[0].divisions is not [1, 1] (the model lights the four corners)"};
    const double w = plane.plane_size[0], h = plane.plane_size[1];
    const Rgba scene_ambient = rgba(s.light_model_ambient);
    const bool local_viewer = s.local_viewer, separate = s.separate_specular;

    CurveModel model;
    Rgba low{1, 1, 1, 1}, high{0, 0, 0, 0};
    bool inside_somewhere = false;
    for (double sx : {-0.5, 0.5})
        for (double sy : {-0.5, 0.5}) {
            VertexColour vc = light_vertex({sx * w, sy * h, 0}, {0, 0, 1}, light, material, scene_ambient,
                                           local_viewer, separate);
            model.outside_cone = model.outside_cone || vc.outside_cone;
            inside_somewhere = inside_somewhere || !vc.outside_cone;
            for (int c = 0; c < 4; ++c)
                low[c] = std::min(low[c], vc.rgba[c]), high[c] = std::max(high[c], vc.rgba[c]);
        }
    if (model.outside_cone && inside_somewhere)
        throw ModelError{"the plane straddles the spot cone's edge (its corners must be lit alike)"};
    for (int c = 0; c < 4; ++c) {
        model.rgba[c] = 0.5 * (low[c] + high[c]);
        model.spread = std::max(model.spread, high[c] - low[c]);
    }
    if (model.spread > kMaxSpread) {
        char text[160];
        std::snprintf(
            text, sizeof text,
            "the plane's corners are lit %.3g apart (at most 2^-14 allowed); make the plane smaller",
            model.spread);
        throw ModelError{text};
    }
    return model;
}

// --- ramps ---------------------------------------------------------------------------------------

Status check_known_breaks(const Ramp& ramp);

} // namespace

Result<std::vector<Ramp>> build_ramps(std::vector<Case> cases) {
    std::vector<Ramp> ramps;
    std::map<std::string, std::size_t> by_source;
    for (Case& c : cases) {
        const auto slash = c.id.find('/');
        const auto equals = c.id.find('=', slash == std::string::npos ? 0 : slash);
        const std::string what = c.source + ": error: curves: case \"" + c.id + "\": ";
        if (slash == std::string::npos || equals == std::string::npos ||
            c.id.find(',', slash) != std::string::npos)
            return Error{what + "a ramp is a scene with exactly one sweep axis, its steps in order"};
        auto [it, fresh] = by_source.emplace(c.source, ramps.size());
        if (fresh) {
            Ramp ramp;
            ramp.name = c.id.substr(0, slash);
            ramp.source = c.source;
            ramp.axis = c.id.substr(slash + 1, equals - slash - 1);
            ramps.push_back(std::move(ramp));
        }
        Ramp& ramp = ramps[it->second];
        Step step;
        step.param = c.id.substr(equals + 1);
        try {
            step.model = model_of(*c.scene);
        } catch (const ModelError& e) {
            return Error{what + e.what};
        } catch (const std::exception& e) {
            return Error{what + "the model cannot read the scene: " + e.what()};
        }
        step.c = std::move(c);
        ramp.steps.push_back(std::move(step));
    }
    for (Ramp& ramp : ramps) {
        const std::string what = ramp.source + ": error: curves: ramp \"" + ramp.name + "\": ";
        if (ramp.steps.size() < 2) return Error{what + "a ramp needs at least 2 steps"};
        const double first = ramp.steps.front().model.rgba[kChannel],
                     last = ramp.steps.back().model.rgba[kChannel];
        ramp.direction = last < first ? -1 : last > first ? 1 : 0;
        for (std::size_t i = 1; i < ramp.steps.size(); ++i) {
            const double delta = ramp.steps[i].model.rgba[kChannel] - ramp.steps[i - 1].model.rgba[kChannel];
            if (delta * ramp.direction < 0 || (ramp.direction == 0 && delta != 0))
                return Error{what + "the model is not monotonic at step " + std::to_string(i) + " (" +
                             ramp.axis + "=" + ramp.steps[i].param + "); a ramp must be"};
        }
        for (const Step& s : ramp.steps)
            ramp.crosses_cone = ramp.crosses_cone || s.model.outside_cone;
        if (auto checked = check_known_breaks(ramp); !checked) return checked.error();
    }
    return ramps;
}

// --- measuring -----------------------------------------------------------------------------------

Sample sample_of(const Image& image) {
    Sample s;
    const std::size_t centre =
        std::size_t(image.height / 2) * std::size_t(image.width) + std::size_t(image.width / 2);
    s.value8 = image.rgba8[centre * 4 + kChannel];
    if (image.rgba_float.size() != image.pixel_count() * 4) return s;
    s.value_float = image.rgba_float[centre * 4 + kChannel];
    double badness = -INFINITY; // how far outside [0, 1]; NaN counts as infinitely far
    for (std::size_t i = 0; i < image.rgba_float.size(); ++i) {
        const double v = image.rgba_float[i];
        const double outside = std::isnan(v) ? INFINITY : std::max(v - 1.0, -v);
        if (outside > badness) {
            badness = outside;
            s.worst = v;
            s.worst_x = int((i / 4) % std::size_t(image.width));
            s.worst_y = int((i / 4) / std::size_t(image.width));
            s.worst_channel = int(i % 4);
        }
    }
    s.outside_unit = badness > 0;
    return s;
}

void measure_ramps(BackendRun& run, const std::vector<Ramp>& ramps, const std::string& executable,
                   double timeout_s) {
    Worker worker;
    run.ramps.resize(ramps.size());
    for (std::size_t r = 0; r < ramps.size(); ++r) {
        Measurement& m = run.ramps[r];
        for (const Step& step : ramps[r].steps) {
            if (!worker.running()) {
                WorkerStart start = worker.start(executable, run.name, timeout_s);
                if (!start.ok) {
                    if (run.identity.name.empty())
                        run.start_error = start.message, run.bad_input = start.bad_input;
                    m.error = start.message;
                    break;
                }
                if (run.identity.name.empty()) run.identity = start.identity;
            }
            RenderOutcome outcome =
                worker.render(step.c.canonical, step.c.width, step.c.height, timeout_s);
            if (outcome.kind != RenderOutcome::Kind::ok) {
                m.error = step.c.id + ": " + outcome.message;
                worker.stop();
                break;
            }
            m.samples.push_back(sample_of(outcome.image));
        }
        if (!m.error.empty()) m.samples.clear();
        if (!run.start_error.empty()) {
            for (std::size_t rest = r + 1; rest < ramps.size(); ++rest)
                run.ramps[rest].error = run.start_error;
            break;
        }
    }
    worker.stop();
}

// --- judging -------------------------------------------------------------------------------------

namespace {

std::string format_value(double v, bool eight_bit) {
    char text[48];
    if (eight_bit)
        std::snprintf(text, sizeof text, "%d", int(v));
    else
        std::snprintf(text, sizeof text, "%.7g", v);
    return text;
}

// Records a broken step (the first one is the one reported).
void breaks(Verdict& v, const Ramp& ramp, std::size_t i, std::optional<double> from, double to,
            const std::string& detail) {
    ++v.broken_steps;
    if (v.status == Verdict::Status::broken) return;
    v.status = Verdict::Status::broken;
    v.step = int(i);
    v.param = ramp.steps[i].param;
    v.has_from = from.has_value();
    v.from = from.value_or(0);
    v.to = to;
    v.detail = detail;
}

void finish(Verdict& v, const Ramp& ramp, bool eight_bit) {
    if (v.status == Verdict::Status::ok) v.message = "ok";
    if (v.status != Verdict::Status::broken) return;
    v.message = "broken at step " + std::to_string(v.step) + " (" + ramp.axis + "=" + v.param +
                "): " + (v.has_from ? format_value(v.from, eight_bit) + " -> " : std::string()) +
                format_value(v.to, eight_bit) + " (" + v.detail + ")";
    if (v.broken_steps > 1)
        v.message +=
            "; " + std::to_string(v.broken_steps) + " of " + std::to_string(ramp.steps.size()) + " steps";
}

} // namespace

std::vector<std::string> properties_of(const Ramp& ramp) {
    std::vector<std::string> names = {"monotonic", "steps", "steps8", "clamp"};
    if (ramp.crosses_cone) names.push_back("cutoff");
    return names;
}

namespace {

// --- expectations: the ramp's "expect.broken" (case.h, KnownBreak; README.md, "Curve checks") --------

// Every entry names a property this ramp is judged on and backends the backend-name parser accepts.
Status check_known_breaks(const Ramp& ramp) {
    const std::vector<std::string> properties = properties_of(ramp);
    for (const KnownBreak& b : ramp.steps.front().c.expect.broken) {
        if (std::find(properties.begin(), properties.end(), b.property) == properties.end()) {
            std::string list;
            for (const std::string& p : properties) list += (list.empty() ? "" : ", ") + p;
            return Error{b.property_where + ": \"" + b.property + "\" is not a property ramp \"" + ramp.name +
                         "\" is judged on; expected one of " + list};
        }
        for (const BackendPattern& p : b.backends)
            if (auto checked = check_backend_pattern(p); !checked) return checked.error();
    }
    return Ok{};
}

// Where an entry names this backend and property, the verdict is inverted, like run's strict xfail: broken
// is "xfail" (expected, the run passes), holding is "xpass" (the expectation is stale: the run fails).
// Errors and n/a stay as they are. The first entry that names the backend and property decides.
void apply_known_breaks(const Ramp& ramp, const BackendRun& run, std::vector<Verdict>& verdicts) {
    auto spec = parse_backend_name(run.name);
    if (!spec) return;
    for (Verdict& v : verdicts)
        for (const KnownBreak& b : ramp.steps.front().c.expect.broken) {
            if (b.property != v.property) continue;
            if (std::none_of(b.backends.begin(), b.backends.end(),
                             [&](const BackendPattern& p) { return pattern_matches(p, *spec); }))
                continue;
            if (v.status == Verdict::Status::broken) {
                v.status = Verdict::Status::xfail;
                v.message = "xfail: " + v.message + "; known (" + b.key + "): " + b.why;
            } else if (v.status == Verdict::Status::ok) {
                v.status = Verdict::Status::xpass;
                v.message = "xpass: holds, but " + b.key + " says " + run.name + " breaks it (\"" + b.why +
                            "\"); update the ramp's expect";
            } else {
                break;
            }
            v.expect_key = b.key;
            v.why = b.why;
            break;
        }
}

} // namespace

std::vector<Verdict> judge_ramp(const Ramp& ramp, const BackendRun& run, const Measurement& m) {
    std::vector<Verdict> out;
    for (const std::string& property : properties_of(ramp)) {
        Verdict v;
        v.ramp = ramp.name;
        v.backend = run.name;
        v.property = property;
        if (!m.error.empty()) {
            v.status = Verdict::Status::error;
            v.message = "error: " + m.error;
            out.push_back(v);
            continue;
        }
        const auto& s = m.samples;
        auto model = [&](std::size_t i) { return ramp.steps[i].model.rgba[kChannel]; };
        const bool uses_float = property == "steps" || property == "clamp";
        if (uses_float && !s.front().value_float) {
            v.status = Verdict::Status::not_applicable;
            v.message = "n/a (the backend gave no float image)";
            out.push_back(v);
            continue;
        }
        char detail[200];
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (property == "monotonic" && i > 0) {
                const int delta = s[i].value8 - s[i - 1].value8;
                if (ramp.direction < 0 ? delta > 0 : ramp.direction > 0 ? delta < 0 : delta != 0) {
                    std::snprintf(detail, sizeof detail, "%s, the model %s", delta > 0 ? "rises" : "falls",
                                  ramp.direction < 0   ? "does not rise"
                                  : ramp.direction > 0 ? "does not fall"
                                                       : "is constant");
                    breaks(v, ramp, i, s[i - 1].value8, s[i].value8, detail);
                }
            } else if ((property == "steps" || property == "steps8") && i > 0) {
                const bool eight = property == "steps8";
                const double a = eight ? s[i - 1].value8 / 255.0 : *s[i - 1].value_float;
                const double b = eight ? s[i].value8 / 255.0 : *s[i].value_float;
                const double excess = std::fabs((b - a) - (model(i) - model(i - 1)));
                if (!(excess <= kCurveEpsilon)) {
                    std::snprintf(detail, sizeof detail,
                                  "model %.7g -> %.7g: the step is off by %.5f > eps %.5f", model(i - 1),
                                  model(i), excess, kCurveEpsilon);
                    breaks(v, ramp, i, eight ? s[i - 1].value8 : a, eight ? s[i].value8 : b, detail);
                }
            } else if (property == "clamp") {
                if (s[i].outside_unit) {
                    std::snprintf(detail, sizeof detail, "%.9g %s at pixel %d,%d channel %c", s[i].worst,
                                  s[i].worst >= 0          ? "> 1"
                                  : std::isnan(s[i].worst) ? "is NaN"
                                                           : "< 0",
                                  s[i].worst_x, s[i].worst_y, "RGBA"[s[i].worst_channel]);
                    breaks(v, ramp, i, i > 0 ? std::optional<double>(*s[i - 1].value_float) : std::nullopt,
                           *s[i].value_float, detail);
                }
            } else if (property == "cutoff" && ramp.steps[i].model.outside_cone) {
                const double expected = model(i) * 255.0;
                if (!(std::fabs(s[i].value8 - expected) <= 0.5)) {
                    std::snprintf(detail, sizeof detail,
                                  "outside the cone: ambient only is %.7g (8-bit %.5g)", model(i), expected);
                    breaks(v, ramp, i, i > 0 ? std::optional<double>(s[i - 1].value8) : std::nullopt,
                           s[i].value8, detail);
                }
            }
        }
        finish(v, ramp, property != "steps" && property != "clamp");
        out.push_back(v);
    }
    apply_known_breaks(ramp, run, out);
    return out;
}

Result<CurveModel> curve_model(const scene::Scene& scene) {
    try {
        return model_of(scene);
    } catch (const ModelError& e) {
        return Error{e.what};
    } catch (const std::exception& e) {
        return Error{std::string("the model cannot read the scene: ") + e.what()};
    }
}

} // namespace ffc
