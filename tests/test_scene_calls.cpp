// The scene key "calls" (call-order probes): the model, the canonical text, the load-time checks and the places
// replay issues the calls at.
#include "ffconform/calls.h"
#include "ffconform/case.h"
#include "ffconform/replay.h"
#include "ffconform/scene.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace {

std::string error_of(const std::string& text) {
    auto r = ffc::load_scene_text(text, "x.json");
    return r ? std::string("ok") : r.error().message;
}

// The calls replay issues for the scene's only case, by name, from the first glPushMatrix of an object on.
std::vector<std::string> replayed(const std::string& text) {
    auto cases = ffc::load_scene_text(text, "x.json");
    REQUIRE(cases);
    ffc::calls::Header header;
    header.width = header.height = 4;
    ffc::calls::Recorder recorder(header);
    {
        ffc::calls::Recorder::Current current(recorder);
        REQUIRE(ffc::replay_case(*(*cases)[0].scene, recorder.gl()));
    }
    // Display lists and the attribute stack are GL 1.x: the stream needs no GL 2.0 context.
    CHECK(recorder.stream().header.gl_version == "1.2");
    std::vector<std::string> names;
    for (const auto& c : recorder.stream().calls) names.push_back(ffc::calls::call_info(c.id).name);
    return names;
}

constexpr const char* kTwoObjects =
    R"("objects": [{"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "normals": [[0,0,1],[0,0,1],[0,0,1]]},
                   {"type": "triangles", "positions": [[0,0,0],[1,0,0],[0,1,0]], "normals": [[0,0,1],[0,0,1],[0,0,1]]}])";

} // namespace

TEST_CASE("Stated calls reach the scene model as written and only a scene with calls has them in its canonical text",
          "[scene][calls]") {
    const std::string text = std::string("{") + kTwoObjects + R"(, "calls": [
        {"call": "glMaterialfv", "args": ["GL_FRONT", "GL_DIFFUSE", [0.5, 0.25, 1, 1]]},
        {"call": "glPushAttrib", "args": ["GL_LIGHTING_BIT|GL_CURRENT_BIT"], "before_object": 1},
        {"call": "glColor4f", "args": [1, 0, 0, 1], "object": 0, "vertex": 2},
        {"call": "glPopAttrib", "before_object": 2}]})";
    auto cases = ffc::load_scene_text(text, "x.json");
    REQUIRE(cases);
    const auto& s = *(*cases)[0].scene;
    REQUIRE(s.calls.size() == 4);
    CHECK(s.calls[0].call == "glMaterialfv");
    REQUIRE(s.calls[0].args.size() == 3);
    CHECK(s.calls[0].args[1].name == "GL_DIFFUSE");
    CHECK(s.calls[0].args[2].numbers == std::vector<double>{0.5, 0.25, 1, 1});
    CHECK(s.calls[1].before_object == 1);
    CHECK(s.calls[2].object == 0);
    CHECK(s.calls[2].vertex == 2);
    auto back = ffc::scene::parse_canonical((*cases)[0].canonical);
    REQUIRE(back);
    CHECK(*back == s);
    auto plain = ffc::load_scene_text(std::string("{") + kTwoObjects + "}", "x.json");
    REQUIRE(plain);
    CHECK((*plain)[0].canonical.find("calls") == std::string::npos);
    CHECK((*cases)[0].canonical.find(R"("calls":[{"args":["GL_FRONT","GL_DIFFUSE",[0.5,0.25,1,1]],"call":"glMaterialfv"})") !=
          std::string::npos);
}

TEST_CASE("Replay issues each stated call at its place: before an object or inside its glBegin/glEnd before a vertex",
          "[scene][calls]") {
    const std::string text = std::string("{") + kTwoObjects + R"(, "calls": [
        {"call": "glEnable", "args": ["GL_NORMALIZE"], "before_object": 1},
        {"call": "glMaterialf", "args": ["GL_FRONT", "GL_SHININESS", 8], "object": 0, "vertex": 1},
        {"call": "glShadeModel", "args": ["GL_FLAT"]},
        {"call": "glMaterialf", "args": ["GL_FRONT", "GL_SHININESS", 9], "object": 1, "vertex": 3},
        {"call": "glNewList", "args": [3, "GL_COMPILE"], "before_object": 2},
        {"call": "glEndList", "before_object": 2},
        {"call": "glDisable", "args": ["GL_NORMALIZE"], "before_object": 2}]})";
    const std::vector<std::string> calls = replayed(text);
    std::vector<std::string> tail;
    bool from_shade = false;
    for (const auto& c : calls) {
        from_shade = from_shade || c == "glShadeModel";
        if (from_shade) tail.push_back(c);
    }
    const std::vector<std::string> expected = {
        "glShadeModel", "glPushMatrix", "glBegin",     "glNormal3f",   "glVertex3f",  "glMaterialf", "glNormal3f",
        "glVertex3f",   "glNormal3f",   "glVertex3f",  "glEnd",        "glPopMatrix", "glEnable",    "glPushMatrix",
        "glBegin",      "glNormal3f",   "glVertex3f",  "glNormal3f",   "glVertex3f",  "glNormal3f",  "glVertex3f",
        "glMaterialf",  "glEnd",        "glPopMatrix", "glNewList",    "glEndList",   "glDisable",   "glFinish"};
    CHECK(tail == expected);
}

TEST_CASE("Stated calls are checked when the scene is loaded and each error names the call and what would be right",
          "[scene][calls]") {
    CHECK(error_of(R"({"calls": [{"call": "glBegin", "args": ["GL_TRIANGLES"]}]})") ==
          "x.json:1:12: error: calls[0]: \"glBegin\" is not a call a scene may state; expected one of glEnable, "
          "glDisable, glShadeModel, glLightf, glLightfv, glLightModelf, glLightModelfv, glLightModeli, glMaterialf, "
          "glMaterialfv, glColorMaterial, glColor4f, glNormal3f, glNewList, glEndList, glCallList, glPushAttrib, "
          "glPopAttrib, glRasterPos4f, glBitmap, glPolygonMode");
    CHECK(error_of(R"({"calls": [{"call": "glEnable", "args": ["GL_LIGHTNING"]}]})") ==
          "x.json:1:12: error: calls[0]: unknown GL enum \"GL_LIGHTNING\"; expected a GL enum name the stream format "
          "knows (docs/calls.md, \"Enums\"), e.g. \"GL_LIGHT0\", or the value as an integer");
    CHECK(error_of(R"({"calls": [{"call": "glMaterialfv", "args": ["GL_FRONT", "GL_DIFFUSE"]}]})") ==
          "x.json:1:12: error: calls[0]: glMaterialfv takes 3 arguments, not 2; expected 3");
    CHECK(error_of(R"({"objects": [{"type": "plane"}], "calls": [{"call": "glEnable", "args": ["GL_LIGHTING"], "object": 0, "vertex": 0}]})") ==
          "x.json:1:44: error: calls[0]: glEnable inside glBegin/glEnd (\"object\", \"vertex\") is illegal in GL; "
          "expected one of glMaterialf, glMaterialfv, glColor4f, glNormal3f, glCallList there, or \"before_object\" "
          "for a call between objects");
    CHECK(error_of(R"({"objects": [{"type": "plane"}], "calls": [{"call": "glColor4f", "args": [1, 0, 0, 1], "object": 0, "vertex": 7}]})") ==
          "x.json:1:44: error: calls[0]: vertex 7 is out of range; expected 0..6 (object 0 has 6 vertices; the last "
          "index is before its glEnd)");
    CHECK(error_of(R"({"calls": [{"call": "glCallList", "args": [1]}]})") ==
          "x.json:1:12: error: calls[0]: glCallList(1) of a list this case has not made (or is making); expected a "
          "glNewList(1, ...)/glEndList pair before it, so that no case reads a list another case left in the context");
    CHECK(error_of(R"({"calls": [{"call": "glPushAttrib", "args": ["GL_LIGHTING_BIT"]}]})") ==
          "x.json:1:12: error: calls: 1 glPushAttrib without glPopAttrib; expected them in pairs, so that the next "
          "case starts from the state this one started from");
    CHECK(error_of(R"({"calls": [{"call": "glEnable", "args": ["GL_LIGHTING"], "before_object": 2}]})") ==
          "x.json:1:75: error: calls[0].before_object: 2 is out of range; expected 0..0 (the scene has 0 objects; 0 "
          "is after the last)");
    CHECK(error_of(R"({"shade_model": "phong", "calls": [{"call": "glEnable", "args": ["GL_LIGHTING"]}]})") ==
          "x.json:1:35: error: calls: stated calls with per-pixel lighting or specular_model \"phong\" are not "
          "supported (their programs are made from the scene's state, not from the calls); expected shade_model "
          "smooth or flat and specular_model blinn");
    CHECK(error_of(R"({"calls": [{"call": "glEnable", "args": [true]}]})") ==
          "x.json:1:42: error: calls[0].args[0]: expected a number, a GL enum's name or an array of numbers, got true");
}
