// A scene's stated calls (scene key "calls"): checked against the call stream's table and ordered by place.
#include "ffconform/calls.h"
#include "ffconform/json.h"
#include "ffconform/scene.h"

#include <algorithm>
#include <array>
#include <set>

namespace ffc::calls {

namespace {

// The calls a scene may state: state that lighting, material, colour material, normals and shading read, and the
// display-list and attribute-stack calls that order them.
bool stateable(CallId id) {
    switch (id) {
    case CallId::Enable: case CallId::Disable: case CallId::ShadeModel: case CallId::Lightf: case CallId::Lightfv:
    case CallId::LightModelf: case CallId::LightModelfv: case CallId::LightModeli: case CallId::Materialf:
    case CallId::Materialfv: case CallId::ColorMaterial: case CallId::Color4f: case CallId::Normal3f:
    case CallId::NewList: case CallId::EndList: case CallId::CallList: case CallId::PushAttrib: case CallId::PopAttrib:
    // Issue 17: raster position and bitmaps (text labels).
    case CallId::RasterPos4f: case CallId::Bitmap:
    // Issue 17: polygon mode (the hidden-line demo draws the filled object, then its edges).
    case CallId::PolygonMode:
        return true;
    default: return false;
    }
}

bool legal_inside_begin(CallId id) {
    return id == CallId::Materialf || id == CallId::Materialfv || id == CallId::Color4f || id == CallId::Normal3f ||
           id == CallId::CallList;
}

const char* const kStateable =
    "glEnable, glDisable, glShadeModel, glLightf, glLightfv, glLightModelf, glLightModelfv, glLightModeli, glMaterialf, "
    "glMaterialfv, glColorMaterial, glColor4f, glNormal3f, glNewList, glEndList, glCallList, glPushAttrib, glPopAttrib, "
    "glRasterPos4f, glBitmap, glPolygonMode";

// The call's line of a stream, from the typed scene call.
json::Value call_value(const scene::StateCall& c) {
    json::Value o = json::Value::make_object(c.loc);
    o.add("call", json::Value::make_string(c.call, c.loc));
    std::vector<json::Value> args;
    for (const scene::CallArg& a : c.args) {
        switch (a.kind) {
        case scene::CallArg::Kind::Number: args.push_back(json::Value::make_number(a.number, c.loc)); break;
        case scene::CallArg::Kind::Name: args.push_back(json::Value::make_string(a.name, c.loc)); break;
        case scene::CallArg::Kind::Numbers: {
            std::vector<json::Value> xs;
            for (double x : a.numbers) xs.push_back(json::Value::make_number(x, c.loc));
            args.push_back(json::Value::make_array(std::move(xs), c.loc));
            break;
        }
        }
    }
    o.add("args", json::Value::make_array(std::move(args), c.loc));
    return o;
}

} // namespace

Result<std::vector<PlacedCall>> scene_calls(const scene::Scene& s, const std::string& origin,
                                            const std::vector<std::size_t>& vertex_counts) {
    std::vector<PlacedCall> out;
    std::vector<std::size_t> written; // the index in s.calls of each entry of `out`
    for (std::size_t i = 0; i < s.calls.size(); ++i) {
        const scene::StateCall& c = s.calls[i];
        const std::string path = "calls[" + std::to_string(i) + "]";
        auto fail = [&](const std::string& what) { return Error{scene::error_text(origin, c.loc, path, what)}; };
        const CallInfo* info = find_call(c.call);
        if (!info || !stateable(info->id))
            return fail("\"" + c.call + "\" is not a call a scene may state; expected one of " + kStateable);
        // The stream's own reader checks the arguments: a stream of this one call.
        Stream frame;
        frame.header.width = frame.header.height = 1;
        std::string text = write_stream(frame); // the header line and {"end":"frame"}
        text.insert(text.find('\n') + 1, json::canonical(call_value(c)) + "\n");
        auto stream = parse_stream(text, "<call>");
        if (!stream) {
            // "<call>:2:COL: error: WHAT" -> WHAT, at the scene call's place.
            const std::string& m = stream.error().message;
            const std::size_t at = m.find(": error: ");
            return fail(at == std::string::npos ? m : m.substr(at + 9));
        }
        PlacedCall p;
        p.call = std::move(stream->calls.at(0));
        p.call.line = c.loc.line;
        p.before_object = c.before_object;
        p.object = c.object;
        p.vertex = c.vertex;
        if (p.vertex >= 0 && !legal_inside_begin(info->id))
            return fail(c.call + " inside glBegin/glEnd (\"object\", \"vertex\") is illegal in GL; expected one of "
                                 "glMaterialf, glMaterialfv, glColor4f, glNormal3f, glCallList there, or "
                                 "\"before_object\" for a call between objects");
        if (p.vertex >= 0 && static_cast<std::size_t>(p.object) < vertex_counts.size() &&
            static_cast<std::size_t>(p.vertex) > vertex_counts[static_cast<std::size_t>(p.object)])
            return fail("vertex " + std::to_string(p.vertex) + " is out of range; expected 0.." +
                        std::to_string(vertex_counts[static_cast<std::size_t>(p.object)]) + " (object " +
                        std::to_string(p.object) + " has " +
                        std::to_string(vertex_counts[static_cast<std::size_t>(p.object)]) +
                        " vertices; the last index is before its glEnd)");
        out.push_back(std::move(p));
        written.push_back(i);
    }
    // Replay's order: by place, then as written.
    std::vector<std::size_t> order(out.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    auto key = [&](std::size_t k) {
        const PlacedCall& p = out[k];
        return p.vertex < 0 ? std::array<long, 3>{2L * p.before_object, 0, 0}
                            : std::array<long, 3>{2L * p.object + 1, p.vertex, 0};
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });

    // What makes a case independent of the cases before it in a context, in replay's order.
    std::vector<PlacedCall> sorted;
    std::set<std::int64_t> lists;
    bool compiling = false;
    int attrib_depth = 0;
    for (std::size_t k : order) {
        const PlacedCall& p = out[k];
        const scene::StateCall& c = s.calls[written[k]];
        const std::string path = "calls[" + std::to_string(written[k]) + "]";
        auto fail = [&](const std::string& what) { return Error{scene::error_text(origin, c.loc, path, what)}; };
        switch (p.call.id) {
        case CallId::NewList: {
            if (compiling) return fail("glNewList while a list is being made; expected glEndList first (lists do not nest)");
            const auto name = std::get<std::int64_t>(p.call.args[0]);
            const auto mode = std::get<std::int64_t>(p.call.args[1]);
            if (name == 0) return fail("list name 0; expected a name > 0");
            if (mode != GL_COMPILE && mode != GL_COMPILE_AND_EXECUTE)
                return fail("list mode is not GL_COMPILE or GL_COMPILE_AND_EXECUTE; expected one of them");
            compiling = true;
            lists.insert(name);
            break;
        }
        case CallId::EndList:
            if (!compiling) return fail("glEndList without glNewList; expected a glNewList before it");
            compiling = false;
            break;
        case CallId::CallList: {
            const auto name = std::get<std::int64_t>(p.call.args[0]);
            if (compiling || !lists.count(name))
                return fail("glCallList(" + std::to_string(name) +
                            ") of a list this case has not made (or is making); expected a glNewList(" +
                            std::to_string(name) + ", ...)/glEndList pair before it, so that no case reads a list "
                            "another case left in the context");
            break;
        }
        case CallId::PushAttrib:
        case CallId::PopAttrib:
            if (compiling)
                return fail(c.call + " inside a display list is not supported in scenes; expected it outside "
                                     "glNewList/glEndList");
            if (p.call.id == CallId::PushAttrib) ++attrib_depth;
            else if (attrib_depth-- == 0)
                return fail("glPopAttrib without a glPushAttrib of this case before it; expected them in pairs");
            break;
        default: break;
        }
        if (compiling && p.vertex >= 0 && p.call.id != CallId::NewList)
            return fail("a list made inside glBegin/glEnd; expected glNewList and glEndList outside objects");
        sorted.push_back(out[k]);
    }
    const std::string where = s.calls.empty() ? std::string() : "calls";
    if (compiling)
        return Error{scene::error_text(origin, s.calls.back().loc, where,
                                       "a glNewList without glEndList; expected the list to end within the calls")};
    if (attrib_depth != 0)
        return Error{scene::error_text(origin, s.calls.back().loc, where,
                                       std::to_string(attrib_depth) +
                                           " glPushAttrib without glPopAttrib; expected them in pairs, so that the "
                                           "next case starts from the state this one started from")};
    return sorted;
}

} // namespace ffc::calls
