// Illegal GL calls mixed into a call stream (illegal_calls.h). The errors named here are GL 1.x's (the 2.1
// specification's "Errors" of each command); what matters to ffconform is that Mesa 22.3 raises them, which the
// fuzz run checks against Mesa itself.
#include "ffconform/illegal_calls.h"

#include "ffconform/fuzz.h"

#include <array>
#include <functional>

namespace ffc {

namespace {

using calls::Call;
using calls::CallId;

Call make(CallId id, std::vector<calls::Arg> args = {}) {
    Call c;
    c.id = id;
    c.args = std::move(args);
    return c;
}
std::int64_t e(GLenum v) { return std::int64_t(v); }

// A value no enum parameter of these calls accepts (0x000A is GL_LINES_ADJACENCY, no capability, mode or face;
// GL_LIGHT0 + 8 is past Mesa's 8 lights).
constexpr std::array<std::int64_t, 4> kBadEnums = {0x0BAD, 0x000A, 0x4008 + 8 /* GL_LIGHT0 + 8 */, 0xFFFF};

// Matrix stack depths of Mesa 22.3 (src/mesa/main/config.h: MAX_MODELVIEW_STACK_DEPTH and
// MAX_PROJECTION_STACK_DEPTH, both 32). Overflow blocks push one more than this, so they overflow wherever the
// stack stands, and pop as many, so they leave it as it was whatever its depth.
constexpr int kStackDepth = 32;

struct Tracker {
    bool inside = false;   // between glBegin and glEnd
    GLenum mode = GL_MODELVIEW;
    int depth[2] = {1, 1}; // modelview, projection: matrices on the stack (1 = empty)
    int& current() { return depth[mode == GL_PROJECTION ? 1 : 0]; }
    void apply(const Call& c) {
        switch (c.id) {
        case CallId::Begin: inside = true; break;
        case CallId::End: inside = false; break;
        case CallId::MatrixMode: {
            const auto m = std::get<std::int64_t>(c.args[0]);
            if (m == GL_MODELVIEW || m == GL_PROJECTION) mode = GLenum(m);
            break;
        }
        case CallId::PushMatrix: if (current() < kStackDepth) ++current(); break;
        case CallId::PopMatrix: if (current() > 1) --current(); break;
        default: break;
        }
    }
};

// One illegal call (or a block) for a place outside glBegin/glEnd.
std::vector<Call> outside_block(FuzzRandom& r, Tracker& t) {
    const std::int64_t bad = kBadEnums[std::size_t(r.integer(0, int(kBadEnums.size()) - 1))];
    const std::int64_t light = e(GL_LIGHT0) + r.integer(0, 7);
    switch (r.integer(0, 28)) {
    case 0: return {make(CallId::Lightf, {light, bad, 1.0f})};
    case 1: return {make(CallId::Lightf, {bad, e(GL_SPOT_EXPONENT), 1.0f})};
    case 2: return {make(CallId::Lightf, {light, e(GL_SPOT_EXPONENT), r.chance(0.5) ? -1.0f : 128.5f})};
    case 3: return {make(CallId::Lightf, {light, e(GL_SPOT_CUTOFF), r.chance(0.5) ? 91.0f : -1.0f})};
    case 4: {
        const GLenum which[] = {GL_CONSTANT_ATTENUATION, GL_LINEAR_ATTENUATION, GL_QUADRATIC_ATTENUATION};
        return {make(CallId::Lightf, {light, e(which[r.integer(0, 2)]), -0.5f})};
    }
    case 5: return {make(CallId::Materialf, {e(GL_FRONT_AND_BACK), e(GL_SHININESS), r.chance(0.5) ? -1.0f : 129.0f})};
    case 6: return {make(CallId::Materialf, {bad, e(GL_SHININESS), 10.0f})};
    case 7: return {make(CallId::Materialf, {e(GL_FRONT), bad, 10.0f})};
    case 8: return {make(CallId::Enable, {bad})};
    case 9: return {make(CallId::Disable, {bad})};
    case 10: return {make(CallId::ShadeModel, {bad})};
    case 11: return {make(CallId::MatrixMode, {bad})};
    case 12: return {make(CallId::FrontFace, {bad})};
    case 13: return {make(CallId::CullFace, {bad})};
    case 14: return {make(CallId::DepthFunc, {bad})};
    case 15: return {make(CallId::ColorMaterial, {bad, e(GL_DIFFUSE)})};
    case 16: return {make(CallId::LightModeli, {e(GL_LIGHT_MODEL_COLOR_CONTROL), bad})};
    case 17: return {make(CallId::Viewport, {std::int64_t(0), std::int64_t(0), std::int64_t(r.chance(0.5) ? -1 : 4),
                                             std::int64_t(r.chance(0.5) ? -5 : -1)})};
    // Not 0x000A..0x000E: GL_LINES_ADJACENCY..GL_PATCHES are primitives of Mesa 22.3's compatibility context,
    // and glBegin takes the adjacency ones (docs/mesa-facts.md, "glBegin modes"). 32 and up are no primitive.
    case 18: return {make(CallId::Begin, {std::int64_t(r.chance(0.5) ? 0x0020 : 0x0BAD)})};
    case 19: return {make(CallId::End)};
    case 20:
        if (t.current() == 1) return {make(CallId::PopMatrix)}; // underflow: nothing pushed in this mode
        return {make(CallId::Frustum, {-1.0, 1.0, -1.0, 1.0, r.chance(0.5) ? 0.0 : -1.0, 10.0})};
    case 21: { // overflow: one push more than the stack holds, then as many pops (the last one underflows)
        std::vector<Call> block;
        for (int i = 0; i < kStackDepth + 1; ++i) block.push_back(make(CallId::PushMatrix));
        for (int i = 0; i < kStackDepth + 1; ++i) block.push_back(make(CallId::PopMatrix));
        return block;
    }
    case 22: return {make(CallId::Frustum, {1.0, 1.0, -1.0, 1.0, 1.0, 10.0})};
    case 23: return {make(CallId::Ortho, {-1.0, 1.0, 2.0, 2.0, -1.0, 1.0})};
    case 24: return {make(CallId::Clear, {std::int64_t(0x1)})};
    case 25: return {make(CallId::StencilFunc, {bad, std::int64_t(0), std::int64_t(0xFF)})};
    case 26: return {make(CallId::StencilOp, {e(GL_KEEP), bad, e(GL_KEEP)})};
    case 27: { // a primitive of a mode past GL_POLYGON: Mesa's compatibility context takes the adjacency modes (and
               // draws nothing), rejects GL_PATCHES by driver (docs/mesa-facts.md, "glBegin modes past GL_POLYGON")
        std::vector<Call> block = {make(CallId::Begin, {std::int64_t(r.integer(0x000A, 0x000E))})};
        for (int i = r.integer(1, 6); i > 0; --i)
            block.push_back(make(CallId::Vertex3f, {float(r.uniform(-1, 1)), float(r.uniform(-1, 1)), 0.0f}));
        block.push_back(make(CallId::End));
        return block;
    }
    default: return {make(CallId::LightModelf, {bad, 1.0f})};
    }
}

// One call that is illegal between glBegin and glEnd (GL 2.1 section 2.6.3: only vertex attribute calls, glMaterial
// and a few others may be issued there; anything else is GL_INVALID_OPERATION).
std::vector<Call> inside_block(FuzzRandom& r) {
    switch (r.integer(0, 11)) {
    case 0: return {make(CallId::Enable, {e(GL_LIGHTING)})};
    case 1: return {make(CallId::Disable, {e(GL_LIGHTING)})};
    case 2: return {make(CallId::ShadeModel, {e(GL_FLAT)})};
    case 3: return {make(CallId::MatrixMode, {e(GL_PROJECTION)})};
    case 4: return {make(CallId::LoadIdentity)};
    case 5: return {make(CallId::Lightf, {e(GL_LIGHT0), e(GL_SPOT_CUTOFF), 10.0f})};
    case 6: return {make(CallId::Lightfv, {e(GL_LIGHT0), e(GL_DIFFUSE), std::vector<float>{1, 0, 0, 1}})};
    case 7: return {make(CallId::Begin, {e(GL_TRIANGLES)})}; // nested
    case 8: return {make(CallId::PushMatrix)};
    case 9: return {make(CallId::Viewport, {std::int64_t(0), std::int64_t(0), std::int64_t(1), std::int64_t(1)})};
    case 10: return {make(CallId::LightModeli, {e(GL_LIGHT_MODEL_TWO_SIDE), std::int64_t(1)})};
    default: return {make(CallId::Clear, {std::int64_t(GL_COLOR_BUFFER_BIT)})};
    }
}

// Our own mix of (seed, index, salt) into one generator seed (SplitMix64's finaliser constants).
std::uint64_t mix(std::uint64_t seed, std::uint64_t index, std::uint64_t salt) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull ^ (index + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull ^ salt;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

} // namespace

bool illegal_case_chosen(std::uint64_t seed, std::uint64_t index) {
    FuzzRandom r(mix(seed, index, 0x11E6A1));
    return r.integer(0, kIllegalShare - 1) == 0;
}

calls::Stream mix_illegal_calls(const calls::Stream& stream, std::uint64_t seed, std::uint64_t index) {
    FuzzRandom r(mix(seed, index, 0xCA115));
    const std::size_t n = stream.calls.size();
    const int inserts = r.integer(1, 8);
    // Places: insertion before call k (0..n); k == n is after the last call.
    std::vector<int> at(n + 1, 0);
    for (int i = 0; i < inserts; ++i) ++at[std::size_t(r.integer(0, int(n)))];
    calls::Stream out;
    out.header = stream.header;
    Tracker t;
    for (std::size_t k = 0; k <= n; ++k) {
        for (int i = 0; i < at[k]; ++i) {
            std::vector<Call> block = t.inside ? inside_block(r) : outside_block(r, t);
            // A glBegin of a bad mode begins nothing, so the tracker never sees it as a glBegin.
            for (Call& c : block) out.calls.push_back(std::move(c));
        }
        if (k < n) {
            t.apply(stream.calls[k]);
            out.calls.push_back(stream.calls[k]);
        }
    }
    return out;
}

} // namespace ffc
