// Blame (blame.h): a failing case's error attributed to the lights and terms of the lighting equation.
//
// GL's lit colour (OpenGL 2.1 §2.14.1) is a sum: emission + scene ambient * material ambient + for each light
// att * spot * (ambient + diffuse + specular), clamped to [0, 1] per vertex (or per fragment, phong). Each
// term is rendered alone by scene edits that switch the others off on the light side (a light's colours, the
// light model's ambient), never on the material side, so colour material (the vertex colour feeding a material
// colour), two-side lighting (the back material) and separate specular need no case of their own. The
// attenuation and spot factors are not colours: they are measured as ratios of renders of a probe -- the light's
// ambient alone on a white ambient material, which reads no normal, with and without the light's cone -- so that
// a difference in a colour term (a normal, a shininess) never reads as one in a factor.
//
// Per pixel and channel of the float buffer, with F the light alone, B the light without its cone and attenuation
// and spot, att the probe's factors, F = spot * att * B, and the frames' difference splits as a telescoping sum:
//   F_ref - F_test = (spot_ref - spot_test) att_ref B_ref + spot_test (att_ref - att_test) B_ref
//                    + spot_test att_test (B_ref - B_test),   B = ambient + diffuse + specular of the bare light
// so each term's part is the magnitude of its piece; the frame's difference at the pixel is shared among the
// pieces in proportion. Where the renders do not add up -- the terms' sum exceeds the frame on a side, or a probe
// is saturated -- a clamp hides the terms and the pixel's share goes to `clamped`. Where coverage differs, or the
// pieces explain less than half the difference (every lighting render agrees), the rest is `raster`.
#include "ffconform/blame.h"

#include "ffconform/calls.h"
#include "ffconform/scene.h"

#include "trace_edits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <tuple>

namespace ffc {

namespace {

// The renders of the terms add up to the whole frame within float rounding (measured on Mesa: the frame is never
// over the sum by more than 6e-6; a clamp makes the sum larger than the frame, by up to 0.84 --
// docs/mesa-facts.md, "Blame: the terms add up to the frame"): 1/4096 of full scale, a sixteenth of an 8-bit step,
// separates that rounding from a clamp.
constexpr double kAddTolerance = 1.0 / 4096.0;
// A denominator render this dark gives no ratio (the factor is read as 0: nothing of the light reaches there).
constexpr double kDark = 1e-6;
// A render value this close to 1 may be a clamped one: a ratio with it as the denominator is not the factor.
constexpr double kSaturated = 1.0 - 1e-6;
// The factor probe: the light's ambient at this grey on a white ambient material, nothing else lit, so that the
// probe reads kProbe * att * spot per pixel with no normal in it (the ambient term reads none) and room for an
// attenuation up to 16 before it clamps.
constexpr double kProbe = 1.0 / 16.0;
// Where the pieces of the lighting renders explain less than this share of a pixel's difference, the rest of it
// is the raster's (the lit colours agree there; the pixels do not).
constexpr double kExplained = 0.5;
// Entries under this share are left out (float noise); the others are scaled to sum to 1.
constexpr double kMinShare = 1e-4;
// A pixel whose coverage differs counts at least one 8-bit step (its colours may happen to agree).
constexpr double kCoverageWeight = 1.0 / 255.0;

using scene::Scene;

json::Value number_array(std::initializer_list<double> values) {
    std::vector<json::Value> items;
    for (double v : values) items.push_back(json::Value::make_number(v));
    return json::Value::make_array(std::move(items));
}
const json::Value& black() {
    static const json::Value value = number_array({0, 0, 0, 1});
    return value;
}

bool rgb_zero(const scene::Vec4& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

std::string light_path(std::size_t position, const char* key) {
    return "lights[" + std::to_string(position) + "]." + key;
}

// Whether colour material feeds `mode` (GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_EMISSION) on some face.
bool colour_feeds(const Scene& s, GLenum mode) {
    if (!s.color_material) return false;
    if (s.color_material_mode == mode) return true;
    return s.color_material_mode == GL_AMBIENT_AND_DIFFUSE && (mode == GL_AMBIENT || mode == GL_DIFFUSE);
}

// Whether the material side of a term is black on both faces, so that the term is zero whatever the light
// (a render of it would be black on both sides and is skipped).
bool material_black(const Scene& s, GLenum mode) {
    if (colour_feeds(s, mode)) return false;
    const scene::Material f = s.front_material(), b = s.back_material();
    switch (mode) {
    case GL_AMBIENT: return rgb_zero(f.ambient) && rgb_zero(b.ambient);
    case GL_DIFFUSE: return rgb_zero(f.diffuse) && rgb_zero(b.diffuse);
    case GL_SPECULAR: return rgb_zero(f.specular) && rgb_zero(b.specular);
    default: return rgb_zero(f.emission) && rgb_zero(b.emission);
    }
}

// Chains edits, keeping the first error.
struct Edit {
    Result<Scene> scene;
    Edit& set(const std::string& path, const json::Value& value) {
        if (scene) scene = with_value(*scene, path, value);
        return *this;
    }
    Edit& reset(const std::string& path) {
        if (scene) scene = with_default(*scene, path);
        return *this;
    }
};

// The scene with every light's colours black except those of the light at `keep` (none: every light).
Edit lights_dark(const Scene& s, std::optional<std::size_t> keep) {
    Edit e{s};
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        if (keep && *keep == i) continue;
        for (const char* key : {"ambient", "diffuse", "specular"}) e.set(light_path(i, key), black());
    }
    return e;
}

// No emission: black on both faces, and colour material off where it feeds the emission (the vertex colour
// would be the emission otherwise; in that mode it feeds nothing else).
Edit& without_emission(Edit& e, const Scene& s) {
    if (s.color_material && s.color_material_mode == GL_EMISSION) e.reset("color_material");
    return e.set("material.front.emission", black()).set("material.back.emission", black());
}

// One render of a scene on both sides: the float buffer (or the 8-bit one as fractions) and coverage.
struct Frames {
    Image side[2];
};

double at(const Image& image, std::size_t i) {
    return image.rgba_float.empty() ? image.rgba8[i] / 255.0 : double(image.rgba_float[i]);
}
bool covered(const Image& image, std::size_t pixel) { return image.coverage.empty() || image.coverage[pixel]; }

// A light's renders (indices into the list of frames; -1 when not rendered).
struct LightRenders {
    std::size_t position = 0; // in scene.lights
    int gl_index = 0;         // GL_LIGHT0 + gl_index
    bool spot = false, attenuated = false;
    int full = -1;           // F: the light alone, as the scene has it
    int bare = -1;           // B: the light alone without its cone and its attenuation (F when it has neither)
    int term[3] = {-1, -1, -1}; // ambient, diffuse, specular of the bare light
    int probe = -1;          // P: the factor probe with the light's cone and attenuation (kProbe * att * spot)
    int probe_no_cone = -1;  // the probe without the cone (kProbe * att), for a light with both factors
};

constexpr const char* kTermNames[] = {"ambient", "diffuse", "specular"};

// Entry keys in the report's order of ties: terms of no light first, then by light, then by term.
int term_rank(const std::string& term) {
    static const char* order[] = {"emission", "scene_ambient", "ambient", "diffuse", "specular",
                                  "attenuation", "spot", "clamped", "raster"};
    for (int i = 0; i < 9; ++i)
        if (term == order[i]) return i;
    return 9;
}

struct Tally {
    double error = 0.0;   // the frame difference attributed, summed over pixels and channels
    double max_abs = 0.0; // the largest piece (or, for raster and clamped, frame difference) of one pixel
};
using Key = std::pair<int, std::string>; // (GL light index or -1, term)

class Blamer {
  public:
    Blamer(const Case& c, Side (&sides)[2], std::size_t job, const EvaluateOptions& evaluate)
        : c_(c), sides_(sides), job_(job), evaluate_(evaluate) {}

    Result<std::vector<BlameEntry>> run() {
        const Scene& s = *c_.scene;
        auto whole = render(Edit{s}, "the case");
        if (!whole) return whole.error();
        if (!s.lighting) return attribute({-1, -1}, {}); // unlit: only the raster can differ
        int emission = -1, scene_ambient = -1;
        // Emission alone: every light dark, no scene ambient.
        if (!material_black(s, GL_EMISSION)) {
            auto r = render(lights_dark(s, std::nullopt).set("light_model.ambient", black()), "emission alone");
            if (!r) return r.error();
            emission = *r;
        }
        // Scene ambient alone (light_model.ambient * the material's ambient).
        if (!rgb_zero(s.light_model_ambient) && !material_black(s, GL_AMBIENT)) {
            Edit e = lights_dark(s, std::nullopt);
            auto r = render(without_emission(e, s), "the scene ambient alone");
            if (!r) return r.error();
            scene_ambient = *r;
        }
        std::vector<LightRenders> lights;
        for (std::size_t i = 0; i < s.lights.size(); ++i) {
            auto l = light_renders(s, i);
            if (!l) return l.error();
            if (l->full >= 0) lights.push_back(*l);
        }
        return attribute({emission, scene_ambient}, lights);
    }

    // A trace (blame.h): the same renders made by editing the stream's own calls (trace_edits.h). A stream's
    // all-dark render E (every light's colours and the scene ambient black) keeps the emission of lit draws and
    // the colour of unlit ones; it takes the emission's place, and every other render is taken less E.
    Result<std::vector<BlameEntry>> run_trace() {
        auto stream = calls::parse_stream(c_.canonical, c_.source);
        if (!stream) return Error{"blame: " + stream.error().message};
        auto whole = render_stream(*stream, "the trace");
        if (!whole) return whole.error();
        const trace_edit::LightUse use = trace_edit::light_use(*stream);
        if (!use.lighting) return attribute({-1, -1}, {});
        auto edited = [&](auto&& edit) {
            calls::Stream copy = *stream;
            edit(copy);
            return copy;
        };
        auto dark = render_stream(edited([](calls::Stream& s) {
                                      trace_edit::darken_lights(s, std::nullopt);
                                      trace_edit::darken_scene_ambient(s);
                                  }),
                                  "every light and the scene ambient dark");
        if (!dark) return dark.error();
        const int E = *dark;
        auto less_dark = [&](Result<int> r) -> Result<int> {
            if (!r) return r;
            subtract(*r, E);
            return r;
        };
        auto ambient = less_dark(render_stream(
            edited([](calls::Stream& s) { trace_edit::darken_lights(s, std::nullopt); }), "the scene ambient alone"));
        if (!ambient) return ambient.error();
        std::vector<LightRenders> lights;
        for (int i = 0; i < trace_edit::kLights; ++i) {
            const auto& colour = use.colour[std::size_t(i)];
            if (!use.enabled[std::size_t(i)] || !(colour[0] || colour[1] || colour[2])) continue;
            const std::string name = "GL_LIGHT" + std::to_string(i);
            LightRenders l;
            l.position = std::size_t(i);
            l.gl_index = i;
            l.spot = use.spot[std::size_t(i)];
            l.attenuated = use.attenuated[std::size_t(i)];
            auto alone = [&](calls::Stream& s) {
                trace_edit::darken_lights(s, i);
                trace_edit::darken_scene_ambient(s);
            };
            auto full = less_dark(render_stream(edited(alone), name + " alone"));
            if (!full) return full.error();
            l.full = l.bare = *full;
            if (l.spot || l.attenuated) {
                auto probe = less_dark(render_stream(
                    edited([&](calls::Stream& s) { trace_edit::factor_probe(s, i, float(kProbe)); }),
                    name + "'s factor probe"));
                if (!probe) return probe.error();
                l.probe = *probe;
                if (l.spot && l.attenuated) {
                    auto q = less_dark(render_stream(edited([&](calls::Stream& s) {
                                                         trace_edit::factor_probe(s, i, float(kProbe));
                                                         trace_edit::strip_factors(s, i, true, false);
                                                     }),
                                                     name + "'s factor probe without its cone"));
                    if (!q) return q.error();
                    l.probe_no_cone = *q;
                }
                auto bare = less_dark(render_stream(edited([&](calls::Stream& s) {
                                                        alone(s);
                                                        trace_edit::strip_factors(s, i, true, true);
                                                    }),
                                                    name + " without its cone and attenuation"));
                if (!bare) return bare.error();
                l.bare = *bare;
            }
            for (int t = 0; t < 3; ++t) {
                if (!colour[std::size_t(t)]) continue;
                auto term = less_dark(render_stream(edited([&](calls::Stream& s) {
                                                        alone(s);
                                                        trace_edit::strip_factors(s, i, l.spot, l.attenuated);
                                                        trace_edit::keep_term(s, i, t);
                                                    }),
                                                    name + " " + kTermNames[t] + " alone"));
                if (!term) return term.error();
                l.term[t] = *term;
            }
            lights.push_back(l);
        }
        return attribute({E, *ambient}, lights);
    }

  private:
    // A frame less another, channel by channel (as fractions; the 8-bit frame is left as it was).
    void subtract(int from, int what) {
        for (int s = 0; s < 2; ++s) {
            Image& a = frames_[std::size_t(from)].side[s];
            const Image& b = frames_[std::size_t(what)].side[s];
            if (a.rgba_float.empty()) {
                a.rgba_float.resize(a.rgba8.size());
                for (std::size_t i = 0; i < a.rgba8.size(); ++i) a.rgba_float[i] = a.rgba8[i] / 255.0f;
            }
            for (std::size_t i = 0; i < a.rgba_float.size(); ++i) a.rgba_float[i] -= float(at(b, i));
        }
    }

    // Renders a stream on both sides; returns the frames' index.
    Result<int> render_stream(const calls::Stream& stream, const std::string& what) {
        return keep_frames(calls::write_stream(stream), what, true);
    }

    // Renders on both sides; returns the frames' index.
    Result<int> render(const Edit& edit, const std::string& what) {
        if (!edit.scene) return Error{"blame: " + what + ": " + edit.scene.error().message};
        return keep_frames(scene::canonical_text(edit.scene.value()), what, false);
    }

    Result<int> keep_frames(const std::string& text, const std::string& what, bool stream) {
        Frames f;
        for (int s = 0; s < 2; ++s) {
            RenderOutcome out = stream ? without_coverage(render_call_stream_on_worker(sides_[s], job_, text, evaluate_, false).frame)
                                       : render_on_worker(sides_[s], job_, text, c_.width, c_.height, evaluate_);
            if (out.kind != RenderOutcome::Kind::ok)
                return Error{"blame: " + sides_[s].label + " " + sides_[s].spec.name + ": rendering " + what +
                             ": " + out.message};
            f.side[s] = std::move(out.image);
            if (f.side[s].width != c_.width || f.side[s].height != c_.height || f.side[s].rgba8.empty())
                return Error{"blame: " + sides_[s].label + ": rendering " + what + ": the frame has the wrong size"};
        }
        frames_.push_back(std::move(f));
        return int(frames_.size() - 1);
    }

    Result<LightRenders> light_renders(const Scene& s, std::size_t i) {
        const scene::Light& light = s.lights[i];
        LightRenders l;
        l.position = i;
        l.gl_index = light.index;
        const ffshim::LightClass kind = scene::light_class(light);
        l.spot = kind.spot;
        l.attenuated = kind.attenuated;
        const bool has[3] = {!rgb_zero(light.ambient) && !material_black(s, GL_AMBIENT),
                             !rgb_zero(light.diffuse) && !material_black(s, GL_DIFFUSE),
                             !rgb_zero(light.specular) && !material_black(s, GL_SPECULAR)};
        if (!has[0] && !has[1] && !has[2]) return l; // the light adds nothing on either side
        const std::string name = "GL_LIGHT" + std::to_string(light.index);
        Edit alone = lights_dark(s, i);
        alone.set("light_model.ambient", black());
        without_emission(alone, s);
        auto full = render(alone, name + " alone");
        if (!full) return full.error();
        l.full = l.bare = *full;
        Edit bare = alone;
        if (l.spot || l.attenuated) {
            // The factors are measured on a probe whose lit colour reads no normal (the ambient term), so that a
            // difference in the colour terms -- a normal, a shininess -- does not read as one in a factor: the
            // light's ambient grey on a white ambient material (colour material off: it would feed the ambient).
            Edit probe = lights_dark(s, std::nullopt);
            probe.set("light_model.ambient", black());
            without_emission(probe, s);
            if (s.color_material) probe.reset("color_material");
            const json::Value grey = number_array({kProbe, kProbe, kProbe, 1});
            probe.set(light_path(i, "ambient"), grey)
                .set("material.front.ambient", number_array({1, 1, 1, 1}))
                .set("material.back.ambient", number_array({1, 1, 1, 1}));
            auto p = render(probe, name + "'s factor probe");
            if (!p) return p.error();
            l.probe = *p;
            if (l.spot && l.attenuated) {
                probe.reset(light_path(i, "spot_cutoff"));
                auto q = render(probe, name + "'s factor probe without its cone");
                if (!q) return q.error();
                l.probe_no_cone = *q;
            }
            bare.reset(light_path(i, "spot_cutoff"));
            for (const char* k : {"constant_attenuation", "linear_attenuation", "quadratic_attenuation"})
                bare.reset(light_path(i, k));
            auto b = render(bare, name + " without its cone and attenuation");
            if (!b) return b.error();
            l.bare = *b;
        }
        for (int t = 0; t < 3; ++t) {
            if (!has[t]) continue;
            Edit term = bare;
            for (int u = 0; u < 3; ++u)
                if (u != t) term.set(light_path(i, kTermNames[u]), black());
            auto r = render(term, name + " " + kTermNames[t] + " alone");
            if (!r) return r.error();
            l.term[t] = *r;
        }
        return l;
    }

    double value(int frames, int side, std::size_t i) const {
        return frames < 0 ? 0.0 : at(frames_[std::size_t(frames)].side[side], i);
    }

    void add(std::map<Key, Tally>& tally, int light, const char* term, double error, double piece) {
        Tally& t = tally[{light, term}];
        t.error += error;
        t.max_abs = std::max(t.max_abs, piece);
    }

    // The frames' difference (frames_[0]) split per pixel and channel among the pieces of the renders.
    std::vector<BlameEntry> attribute(std::array<int, 2> plain, const std::vector<LightRenders>& lights) {
        const Image(&whole)[2] = frames_[0].side;
        const std::size_t pixels = whole[0].pixel_count();
        std::map<Key, Tally> tally;
        struct Piece {
            int light;
            const char* term;
            double value;
            bool clamped;
        };
        std::vector<Piece> pieces;
        for (std::size_t p = 0; p < pixels; ++p) {
            const bool cov[2] = {covered(whole[0], p), covered(whole[1], p)};
            if (!cov[0] && !cov[1]) continue;
            if (cov[0] != cov[1]) {
                double e = 0;
                for (int ch = 0; ch < 4; ++ch) e += std::fabs(at(whole[0], p * 4 + ch) - at(whole[1], p * 4 + ch));
                add(tally, -1, "raster", std::max(e, kCoverageWeight), e);
                continue;
            }
            // Alpha carries no term (it is the material's diffuse alpha): the lit colour's channels only.
            for (int ch = 0; ch < 3; ++ch) {
                const std::size_t i = p * 4 + std::size_t(ch);
                const double e = std::fabs(at(whole[0], i) - at(whole[1], i));
                if (e == 0) continue;
                pieces.clear();
                bool top_clamped = false;
                double sum[2] = {value(plain[0], 0, i) + value(plain[1], 0, i),
                                 value(plain[0], 1, i) + value(plain[1], 1, i)};
                pieces.push_back({-1, "emission", std::fabs(value(plain[0], 0, i) - value(plain[0], 1, i)), false});
                pieces.push_back(
                    {-1, "scene_ambient", std::fabs(value(plain[1], 0, i) - value(plain[1], 1, i)), false});
                for (const LightRenders& l : lights) {
                    double B[2], T[2][3], spot[2] = {1, 1}, att[2] = {1, 1};
                    bool clamped = false;
                    for (int s = 0; s < 2; ++s) {
                        sum[s] += value(l.full, s, i);
                        B[s] = value(l.bare, s, i);
                        double terms = 0;
                        for (int t = 0; t < 3; ++t) terms += T[s][t] = value(l.term[t], s, i);
                        // The factors from the probe: P = kProbe * att * spot, and without the cone kProbe * att.
                        const double p = value(l.probe, s, i);
                        if (l.spot && l.attenuated) {
                            const double q = value(l.probe_no_cone, s, i);
                            spot[s] = q > kDark * kProbe ? p / q : 0.0;
                            att[s] = q / kProbe;
                            clamped = clamped || q >= kSaturated;
                        } else if (l.spot) {
                            spot[s] = p / kProbe;
                        } else if (l.attenuated) {
                            att[s] = p / kProbe;
                        }
                        // The bare light's terms add up to it unless it is clamped; a saturated probe is not the
                        // factor.
                        clamped = clamped || terms > B[s] + kAddTolerance || (l.probe >= 0 && p >= kSaturated);
                    }
                    // F = spot * att * B, so F_ref - F_test = (spot_ref - spot_test) att_ref B_ref
                    //   + spot_test (att_ref - att_test) B_ref + spot_test att_test (B_ref - B_test).
                    if (l.spot)
                        pieces.push_back({l.gl_index, "spot", std::fabs(spot[0] - spot[1]) * att[0] * B[0], clamped});
                    if (l.attenuated)
                        pieces.push_back(
                            {l.gl_index, "attenuation", spot[1] * std::fabs(att[0] - att[1]) * B[0], clamped});
                    for (int t = 0; t < 3; ++t)
                        pieces.push_back({l.gl_index, kTermNames[t],
                                          spot[1] * att[1] * std::fabs(T[0][t] - T[1][t]), clamped});
                }
                // The terms add up to the frame unless the frame's colour is clamped on that side.
                for (int s = 0; s < 2; ++s)
                    top_clamped = top_clamped || sum[s] > at(whole[s], i) + kAddTolerance;
                if (top_clamped) {
                    add(tally, -1, "clamped", e, e);
                    continue;
                }
                double total = 0;
                for (const Piece& piece : pieces) total += piece.value;
                if (total <= 0) { // every lighting render agrees here: interpolation
                    add(tally, -1, "raster", e, e);
                    continue;
                }
                // The pieces model each light as a product of per-pixel factors, which interpolation makes only
                // nearly true: where they explain most of the difference they share all of it.
                const double explained = total >= kExplained * e ? e : total;
                for (const Piece& piece : pieces) {
                    if (piece.value <= 0) continue;
                    add(tally, piece.light, piece.clamped ? "clamped" : piece.term, explained * piece.value / total,
                        piece.value);
                }
                if (e > explained) add(tally, -1, "raster", e - explained, e - explained);
            }
        }
        return entries(tally);
    }

    std::vector<BlameEntry> entries(const std::map<Key, Tally>& tally) const {
        double total = 0;
        for (const auto& [key, t] : tally) total += t.error;
        std::vector<BlameEntry> out;
        if (total <= 0) {
            // The float frames agree (and coverage does): the 8-bit frames differ in how they were written.
            double max_abs = 0;
            const Image(&whole)[2] = frames_[0].side;
            for (std::size_t i = 0; i < whole[0].rgba8.size() && i < whole[1].rgba8.size(); ++i)
                max_abs = std::max(max_abs, std::fabs(double(whole[0].rgba8[i]) - double(whole[1].rgba8[i])) / 255.0);
            out.push_back({std::nullopt, "raster", 1.0, max_abs});
            return out;
        }
        double kept = 0;
        for (const auto& [key, t] : tally)
            if (t.error / total >= kMinShare) kept += t.error;
        for (const auto& [key, t] : tally) {
            if (t.error / total < kMinShare) continue;
            BlameEntry e;
            if (key.first >= 0) e.light = key.first;
            e.term = key.second;
            e.share = t.error / kept;
            e.max_abs = t.max_abs;
            out.push_back(e);
        }
        std::sort(out.begin(), out.end(), [](const BlameEntry& a, const BlameEntry& b) {
            if (a.share != b.share) return a.share > b.share;
            const int la = a.light.value_or(-1), lb = b.light.value_or(-1);
            if (la != lb) return la < lb;
            return term_rank(a.term) < term_rank(b.term);
        });
        return out;
    }

    const Case& c_;
    Side (&sides_)[2];
    std::size_t job_;
    const EvaluateOptions& evaluate_;
    std::vector<Frames> frames_; // [0]: the case itself
};

} // namespace

std::vector<std::size_t> cases_to_blame(const std::vector<CaseResult>& results, std::size_t limit) {
    std::vector<std::size_t> failing;
    for (std::size_t i = 0; i < results.size(); ++i)
        if (results[i].status == CaseStatus::fail && results[i].compared) failing.push_back(i);
    auto worse = [&](std::size_t a, std::size_t b) {
        const Comparison &x = results[a].metrics, &y = results[b].metrics;
        return std::tuple(x.max_abs_lsb, x.pixels_differing, x.coverage_mismatch) >
               std::tuple(y.max_abs_lsb, y.pixels_differing, y.coverage_mismatch);
    };
    std::stable_sort(failing.begin(), failing.end(), worse);
    if (failing.size() > limit) failing.resize(limit);
    return failing;
}

Result<std::vector<BlameEntry>> blame_case(const Case& c, Side (&sides)[2], std::size_t job, const BlameOptions& options,
                                           const EvaluateOptions& evaluate) {
    if (!c.scene) return Error{"blame: " + c.id + ": the case has no scene"};
    for (const Side& side : sides)
        if (job >= side.workers.size())
            return Error{"blame: " + c.id + ": the " + side.label + " side has no worker " + std::to_string(job) +
                         " (it has " + std::to_string(side.workers.size()) + ")"};
    EvaluateOptions renders = evaluate;
    renders.timeout_s = options.timeout_s;
    if (isolated(c) && !(sides[0].own_workers && sides[1].own_workers)) {
        // An isolated case renders in workers of its own (docs/determinism.md); its edits render there after it.
        Side own[2] = {side_for_one_case(sides[0]), side_for_one_case(sides[1])};
        Blamer blamer(c, own, 0, renders);
        return is_trace(c) ? blamer.run_trace() : blamer.run();
    }
    Blamer blamer(c, sides, job, renders);
    return is_trace(c) ? blamer.run_trace() : blamer.run();
}

} // namespace ffc
