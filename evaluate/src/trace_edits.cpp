// Edits of a trace for blame and explain (trace_edits.h).
#include "trace_edits.h"

#include <GL/gl.h>

#include <cstdint>
#include <vector>

namespace ffc::trace_edit {

namespace {

using calls::Arg;
using calls::Call;
using calls::CallId;
using calls::Stream;

constexpr GLenum kColourNames[3] = {GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR};

std::vector<float>* floats_arg(Call& c, std::size_t k) {
    return k < c.args.size() ? std::get_if<std::vector<float>>(&c.args[k]) : nullptr;
}
const std::vector<float>* floats_arg(const Call& c, std::size_t k) {
    return k < c.args.size() ? std::get_if<std::vector<float>>(&c.args[k]) : nullptr;
}
// The light a glLight* call names (0..7), or -1.
int light_of(const Call& c) {
    if (c.id != CallId::Lightf && c.id != CallId::Lightfv) return -1;
    const std::int64_t l = int_arg(c, 0) - GL_LIGHT0;
    return l >= 0 && l < kLights ? int(l) : -1;
}
// 0, 1, 2 for a colour parameter name (GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR), else -1.
int colour_term(std::int64_t pname) {
    for (int t = 0; t < 3; ++t)
        if (pname == kColourNames[t]) return t;
    return -1;
}
bool rgb_black(const std::vector<float>& v) {
    for (std::size_t k = 0; k < 3 && k < v.size(); ++k)
        if (v[k] != 0) return false;
    return true;
}

Call light_colour(int light, int term, std::vector<float> rgba) {
    return make_call(CallId::Lightfv,
                     {std::int64_t(GL_LIGHT0 + light), std::int64_t(kColourNames[term]), std::move(rgba)});
}
// Sets `rgb` (alpha kept) on a colour-valued call's float array.
void set_rgb(Call& c, std::size_t k, float r, float g, float b) {
    if (auto* v = floats_arg(c, k); v && v->size() >= 3) {
        (*v)[0] = r;
        (*v)[1] = g;
        (*v)[2] = b;
    }
}
// Calls put before the stream's first, in order.
void prepend(Stream& stream, std::vector<Call> first) {
    stream.calls.insert(stream.calls.begin(), first.begin(), first.end());
}

} // namespace

std::int64_t int_arg(const Call& c, std::size_t k) {
    if (k >= c.args.size()) return -1;
    const auto* v = std::get_if<std::int64_t>(&c.args[k]);
    return v ? *v : -1;
}
float float_arg(const Call& c, std::size_t k) {
    if (k >= c.args.size()) return 0;
    if (const auto* v = std::get_if<float>(&c.args[k])) return *v;
    if (const auto* v = floats_arg(c, k); v && !v->empty()) return (*v)[0];
    return 0;
}

Call make_call(CallId id, std::vector<Arg> args) {
    Call c;
    c.id = id;
    c.args = std::move(args);
    return c;
}
LightUse light_use(const Stream& stream) {
    LightUse use;
    use.colour[0][1] = use.colour[0][2] = true; // GL_LIGHT0's diffuse and specular are white
    for (const Call& c : stream.calls) {
        if (c.id == CallId::Enable) {
            const std::int64_t cap = int_arg(c, 0);
            if (cap == GL_LIGHTING) use.lighting = true;
            if (cap >= GL_LIGHT0 && cap < GL_LIGHT0 + kLights)
                use.enabled[std::size_t(cap - GL_LIGHT0)] = true;
        }
        const int light = light_of(c);
        if (light < 0) continue;
        const std::int64_t pname = int_arg(c, 1);
        if (const int t = colour_term(pname); t >= 0) {
            if (const auto* v = floats_arg(c, 2); v && !rgb_black(*v))
                use.colour[std::size_t(light)][std::size_t(t)] = true;
        } else if (pname == GL_SPOT_CUTOFF) {
            if (float_arg(c, 2) != 180.0f) use.spot[std::size_t(light)] = true;
        } else if (pname == GL_CONSTANT_ATTENUATION) {
            if (float_arg(c, 2) != 1.0f) use.attenuated[std::size_t(light)] = true;
        } else if (pname == GL_LINEAR_ATTENUATION || pname == GL_QUADRATIC_ATTENUATION) {
            if (float_arg(c, 2) != 0.0f) use.attenuated[std::size_t(light)] = true;
        }
    }
    return use;
}

void darken_lights(Stream& stream, std::optional<int> keep) {
    for (Call& c : stream.calls) {
        const int light = light_of(c);
        if (light < 0 || (keep && *keep == light)) continue;
        if (colour_term(int_arg(c, 1)) >= 0) set_rgb(c, 2, 0, 0, 0);
    }
    std::vector<Call> first;
    for (int l = 0; l < kLights; ++l)
        if (!keep || *keep != l)
            for (int t = 0; t < 3; ++t)
                first.push_back(light_colour(l, t, {0, 0, 0, 1}));
    prepend(stream, std::move(first));
}

void darken_scene_ambient(Stream& stream) {
    for (Call& c : stream.calls)
        if (c.id == CallId::LightModelfv && int_arg(c, 0) == GL_LIGHT_MODEL_AMBIENT) set_rgb(c, 1, 0, 0, 0);
    prepend(stream, {make_call(CallId::LightModelfv,
                               {std::int64_t(GL_LIGHT_MODEL_AMBIENT), std::vector<float>{0, 0, 0, 1}})});
}

void keep_term(Stream& stream, int light, int term) {
    for (Call& c : stream.calls) {
        const int t = light_of(c) == light ? colour_term(int_arg(c, 1)) : -1;
        if (t >= 0 && t != term) set_rgb(c, 2, 0, 0, 0);
    }
    std::vector<Call> first;
    for (int t = 0; t < 3; ++t)
        if (t != term) first.push_back(light_colour(light, t, {0, 0, 0, 1}));
    prepend(stream, std::move(first));
}

void strip_factors(Stream& stream, int light, bool cone, bool attenuation) {
    for (Call& c : stream.calls) {
        if (light_of(c) != light) continue;
        const std::int64_t pname = int_arg(c, 1);
        float value = 0;
        if (cone && pname == GL_SPOT_CUTOFF)
            value = 180;
        else if (attenuation && pname == GL_CONSTANT_ATTENUATION)
            value = 1;
        else if (!(attenuation && (pname == GL_LINEAR_ATTENUATION || pname == GL_QUADRATIC_ATTENUATION)))
            continue;
        if (c.id == CallId::Lightf)
            c.args[2] = value;
        else if (auto* v = floats_arg(c, 2); v && !v->empty())
            (*v)[0] = value;
    }
}

void factor_probe(Stream& stream, int light, float grey) {
    darken_lights(stream, light);
    darken_scene_ambient(stream);
    keep_term(stream, light, 0);
    std::vector<Call> rewritten;
    rewritten.reserve(stream.calls.size() + 16);
    for (Call& c : stream.calls) {
        if (light_of(c) == light && int_arg(c, 1) == GL_AMBIENT) set_rgb(c, 2, grey, grey, grey);
        if (c.id == CallId::Enable && int_arg(c, 0) == GL_COLOR_MATERIAL) c.id = CallId::Disable;
        if (c.id == CallId::Materialfv &&
            (int_arg(c, 1) == GL_AMBIENT || int_arg(c, 1) == GL_AMBIENT_AND_DIFFUSE)) {
            const bool both = int_arg(c, 1) == GL_AMBIENT_AND_DIFFUSE;
            if (both) {
                // The diffuse as the program set it, then the ambient white.
                Call diffuse = c;
                diffuse.args[1] = std::int64_t(GL_DIFFUSE);
                rewritten.push_back(std::move(diffuse));
                c.args[1] = std::int64_t(GL_AMBIENT);
            }
            set_rgb(c, 2, 1, 1, 1);
        }
        rewritten.push_back(std::move(c));
    }
    stream.calls = std::move(rewritten);
    prepend(stream, {light_colour(light, 0, {grey, grey, grey, 1}),
                     make_call(CallId::Materialfv, {std::int64_t(GL_FRONT_AND_BACK), std::int64_t(GL_AMBIENT),
                                                    std::vector<float>{1, 1, 1, 1}})});
}

std::array<float, 4> line_colour(std::size_t line) {
    // k / 255 in float, times 255 and rounded, is k again: the unorm8 conversion of every driver gives the
    // byte back.
    return {float(line & 255) / 255.0f, float((line >> 8) & 255) / 255.0f, float((line >> 16) & 255) / 255.0f,
            1.0f};
}

std::size_t line_of_pixel(const std::uint8_t* rgba) {
    return std::size_t(rgba[0]) | std::size_t(rgba[1]) << 8 | std::size_t(rgba[2]) << 16;
}

Stream line_index_stream(const Stream& stream) {
    // Capabilities that change a fragment's colour but not whether it is drawn; GL_DITHER is on initially.
    auto colour_only = [](std::int64_t cap) {
        return cap == GL_LIGHTING || cap == GL_BLEND || cap == GL_FOG || cap == GL_ALPHA_TEST ||
               cap == GL_DITHER || cap == GL_COLOR_MATERIAL || cap == GL_TEXTURE_2D || cap == GL_MAP2_COLOR_4;
    };
    Stream out;
    out.header = stream.header;
    out.calls.reserve(stream.calls.size() * 2 + 8);
    for (GLenum cap : {GL_DITHER, GL_LIGHTING, GL_BLEND, GL_FOG, GL_ALPHA_TEST})
        out.calls.push_back(make_call(CallId::Disable, {std::int64_t(cap)}));
    out.calls.push_back(make_call(CallId::ShadeModel, {std::int64_t(GL_FLAT)}));
    out.calls.push_back(make_call(CallId::ClearColor, {0.0f, 0.0f, 0.0f, 0.0f}));
    for (std::size_t i = 0; i < stream.calls.size(); ++i) {
        Call c = stream.calls[i];
        const std::size_t line = i + 2;
        switch (c.id) {
        case CallId::Enable:
            if (colour_only(int_arg(c, 0))) c.id = CallId::Disable;
            break;
        case CallId::ShadeModel:
            c.args[0] = std::int64_t(GL_FLAT);
            break;
        case CallId::ClearColor:
            c.args = {0.0f, 0.0f, 0.0f, 0.0f};
            break;
        case CallId::Vertex3f:
        case CallId::Vertex4f:
        case CallId::EvalMesh2:
        case CallId::RasterPos4f: {
            const std::array<float, 4> code = line_colour(line);
            out.calls.push_back(make_call(CallId::Color4f, {code[0], code[1], code[2], code[3]}));
            break;
        }
        default:
            break;
        }
        out.calls.push_back(std::move(c));
    }
    return out;
}

} // namespace ffc::trace_edit
