// libFuzzer target: the scene parser. Any bytes go through load_scene_text (the JSON reader, parse_scene,
// sweep expansion, expect), as `ffconform run` reads a scene file. An error must be one line in the house
// form; a scene that loads must keep the promises scene.h makes of every case:
//   canonical_text(s) is the case's canonical text, parse_canonical(canonical_text(s)) == s, and
//   parse_scene(to_dom(s)) == s.
#include "fuzz_check.h"

#include "ffconform/case.h"
#include "ffconform/scene.h"

#include <string>
#include <string_view>

namespace {

// Checking every case of a 100000-case sweep (the expander's limit) would spend the run on one input;
// the expansion itself still runs in full, and the cases are alike past the first few.
constexpr std::size_t kCasesChecked = 64;

void check_error(const ffc::Error& error) {
    const std::string& m = error.message;
    FUZZ_CHECK(!m.empty(), "an error with no message");
    FUZZ_CHECK(m.find('\n') == std::string::npos, "a message of more than one line: %s", m.c_str());
    FUZZ_CHECK(m.find("error: ") != std::string::npos, "a message not in the house form: %s", m.c_str());
}

void check_case(const ffc::Case& c) {
    FUZZ_CHECK(c.scene != nullptr, "case %s has no scene", c.id.c_str());
    const ffc::Scene& s = *c.scene;
    const std::string canonical = ffc::scene::canonical_text(s);
    FUZZ_CHECK(canonical == c.canonical, "case %s: canonical_text differs from Case::canonical", c.id.c_str());
    auto back = ffc::scene::parse_canonical(canonical);
    FUZZ_CHECK(back.ok(), "case %s: its canonical text does not parse: %s", c.id.c_str(),
               back.ok() ? "" : back.error().message.c_str());
    FUZZ_CHECK(*back == s, "case %s: parse_canonical(canonical_text(s)) != s; canonical text %s", c.id.c_str(),
               canonical.c_str());
    FUZZ_CHECK(ffc::scene::canonical_text(*back) == canonical, "case %s: the canonical text is not a fixed point",
               c.id.c_str());
    auto dom = ffc::scene::parse_scene(ffc::scene::to_dom(s), "<to_dom>", s.name);
    FUZZ_CHECK(dom.ok(), "case %s: to_dom(s) does not parse: %s", c.id.c_str(),
               dom.ok() ? "" : dom.error().message.c_str());
    FUZZ_CHECK(*dom == s, "case %s: parse_scene(to_dom(s)) != s; canonical text %s", c.id.c_str(), canonical.c_str());
    FUZZ_CHECK(c.width == s.width && c.height == s.height, "case %s: the case's size is not the scene's", c.id.c_str());
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto cases = ffc::load_scene_text(text, "fuzz.json");
    if (!cases) {
        check_error(cases.error());
        return 0;
    }
    for (std::size_t i = 0; i < cases->size() && i < kCasesChecked; ++i) check_case((*cases)[i]);
    return 0;
}
