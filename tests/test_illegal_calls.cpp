// fuzz --illegal's streams (scenes/include/ffconform/illegal_calls.h): deterministic by seed, the case's own calls
// all kept in order, something illegal always added.
#include "ffconform/illegal_calls.h"

#include <catch2/catch.hpp>

#include <string>

using namespace ffc;
using calls::Call;
using calls::CallId;

namespace {

calls::Stream small_stream() {
    calls::Stream s;
    s.header.width = s.header.height = 4;
    auto add = [&](CallId id, std::vector<calls::Arg> args) {
        Call c;
        c.id = id;
        c.args = std::move(args);
        s.calls.push_back(std::move(c));
    };
    add(CallId::MatrixMode, {std::int64_t(GL_MODELVIEW)});
    add(CallId::LoadIdentity, {});
    add(CallId::Enable, {std::int64_t(GL_LIGHTING)});
    add(CallId::Begin, {std::int64_t(GL_TRIANGLES)});
    add(CallId::Vertex3f, {-1.0f, -1.0f, 0.0f});
    add(CallId::Vertex3f, {1.0f, -1.0f, 0.0f});
    add(CallId::Vertex3f, {0.0f, 1.0f, 0.0f});
    add(CallId::End, {});
    return s;
}

} // namespace

TEST_CASE("The same seed and case give the same illegal stream, another case another one", "[fuzz][illegal]") {
    const calls::Stream s = small_stream();
    const std::string a = calls::write_stream(mix_illegal_calls(s, 1, 5));
    CHECK(a == calls::write_stream(mix_illegal_calls(s, 1, 5)));
    int differ = 0;
    for (std::uint64_t i = 6; i < 16; ++i) differ += a != calls::write_stream(mix_illegal_calls(s, 1, i));
    CHECK(differ >= 8);
}

TEST_CASE("An illegal stream keeps every call of the case in order and adds at least one", "[fuzz][illegal]") {
    const calls::Stream s = small_stream();
    for (std::uint64_t i = 0; i < 200; ++i) {
        const calls::Stream m = mix_illegal_calls(s, 3, i);
        REQUIRE(m.calls.size() > s.calls.size());
        std::size_t k = 0;
        for (const Call& c : m.calls)
            if (k < s.calls.size() && calls::write_call(c) == calls::write_call(s.calls[k])) ++k;
        INFO("case " << i);
        CHECK(k == s.calls.size());
        // Nothing inserted between glBegin and glEnd is a vertex attribute (those are legal there).
        bool inside = false;
        std::size_t orig = 0;
        for (const Call& c : m.calls) {
            const bool own = orig < s.calls.size() && calls::write_call(c) == calls::write_call(s.calls[orig]);
            if (own) {
                if (c.id == CallId::Begin) inside = true;
                if (c.id == CallId::End) inside = false;
                ++orig;
            } else if (inside) {
                CHECK(c.id != CallId::Vertex3f);
                CHECK(c.id != CallId::Normal3f);
                CHECK(c.id != CallId::Color4f);
            }
        }
    }
}

TEST_CASE("About one case in two is chosen for illegal calls, by seed and index alone", "[fuzz][illegal]") {
    int chosen = 0;
    for (std::uint64_t i = 0; i < 2000; ++i) chosen += illegal_case_chosen(1, i);
    CHECK(chosen > 800);
    CHECK(chosen < 1200);
    CHECK(illegal_case_chosen(1, 17) == illegal_case_chosen(1, 17));
}
