// The call stream (ffconform/calls.h, docs/calls.md): recorded from every default-suite case as the reference
// issues it, written, parsed and written again; executed on the shim and on Mesa through the backends that ship,
// against the frames replay_case renders; its parse errors, word for word; and a stream of illegal calls on
// worker processes of both sides, with the GL error after each call.
#include "run.h"

#include "ffconform/calls.h"
#include "ffconform/case_stream.h"
#include "ffconform/evaluate.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace {

using namespace ffc;

std::vector<Case> default_suite() {
    auto selection = select_cases({"default"}, {}, std::nullopt);
    REQUIRE(selection);
    return selection->cases;
}

bool is_phong(const scene::Scene& s) {
    return s.shade_model == scene::Scene::Shade::Phong || s.specular_model == scene::Scene::Specular::Phong;
}

bool same_frame(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba8 == b.rgba8 && a.coverage == b.coverage &&
           a.rgba_float.size() == b.rgba_float.size() &&
           std::memcmp(a.rgba_float.data(), b.rgba_float.data(), a.rgba_float.size() * sizeof(float)) == 0;
}

std::unique_ptr<Backend> open_backend(const std::string& name) {
    auto spec = parse_backend_name(name);
    REQUIRE(spec);
    OpenError error;
    auto backend = open_osmesa_backend(*spec, error);
    if (!backend) FAIL(name + ": " + error.message);
    return backend;
}

// Record -> text -> parse -> execute on `backend`, against the backend's own render of the scene.
void check_executes_as_replayed(const std::string& backend_name, bool phong_too) {
    auto backend = open_backend(backend_name);
    std::size_t checked = 0;
    for (const Case& c : default_suite()) {
        if (is_phong(*c.scene) && !phong_too) continue;
        CAPTURE(c.id);
        auto recorded = record_case_stream(*c.scene);
        REQUIRE(recorded);
        auto parsed = calls::parse_stream(calls::write_stream(*recorded), c.id);
        REQUIRE(parsed);
        auto replayed = backend->render(*c.scene);
        REQUIRE(replayed);
        Image executed = blank_image(c.width, c.height);
        std::vector<GLenum> errors;
        auto status = backend->execute_into(*parsed, false, executed, errors);
        if (!status) FAIL(status.error().message);
        CHECK(same_frame(executed, *replayed));
        ++checked;
    }
    CHECK(checked >= 100);
}

const char* kHeader = "{\"format\":\"ffconform-calls\",\"version\":1,\"width\":8,\"height\":8,\"context\":{\"gl\":\"1.2\","
                      "\"color\":\"GL_RGBA\",\"type\":\"GL_UNSIGNED_BYTE\",\"depth_bits\":24,\"stencil_bits\":8},"
                      "\"case\":null,\"scene\":null,\"tool\":null}\n";

std::string stream_of(const std::string& body) { return std::string(kHeader) + body + "{\"end\":\"frame\"}\n"; }

// A side of one worker (not started yet) for a backend name.
Side side_of(const char* name) {
    Side side;
    auto spec = parse_backend_name(name);
    REQUIRE(spec);
    side.spec = *spec;
    side.workers.push_back(std::make_unique<Worker>());
    return side;
}

std::string parse_error(const std::string& text) {
    auto parsed = calls::parse_stream(text, "bad.calls");
    return parsed ? std::string("(no error)") : parsed.error().message;
}

} // namespace

TEST_CASE("Every default-suite case's call stream reads back as itself: text, parse and text again are the same",
          "[calls][roundtrip]") {
    const auto cases = default_suite();
    REQUIRE(cases.size() >= 100);
    std::size_t with_glsl = 0;
    for (const Case& c : cases) {
        CAPTURE(c.id);
        auto recorded = record_case_stream(*c.scene);
        REQUIRE(recorded);
        const std::string text = calls::write_stream(*recorded);
        auto parsed = calls::parse_stream(text, c.id);
        if (!parsed) FAIL(parsed.error().message);
        CHECK(calls::write_stream(*parsed) == text);
        REQUIRE(parsed->calls.size() == recorded->calls.size());
        // The frame ends with glFinish (then, for a GLSL case, the program is switched off again).
        CHECK(text.rfind("{\"end\":\"frame\"}\n") == text.size() - 16);
        with_glsl += parsed->header.gl_version == "2.0";
        CHECK((parsed->header.gl_version == "2.0") == is_phong(*c.scene));
    }
    CHECK(with_glsl > 0);
}

TEST_CASE("Floats are written as the shortest text that reads back as the same float, extremes included", "[calls][floats]") {
    const float values[] = {0.1f, 1.0f / 3.0f, -0.0f, 1e-45f, 3.4028235e38f, 16777217.0f, 0.05f};
    for (float v : values) {
        CAPTURE(v);
        calls::Stream s;
        s.header.width = s.header.height = 8;
        calls::Call call;
        call.id = calls::CallId::ClearColor;
        call.args = {v, v, v, v};
        s.calls.push_back(call);
        auto parsed = calls::parse_stream(calls::write_stream(s), "floats");
        REQUIRE(parsed);
        const float back = std::get<float>(parsed->calls[0].args[0]);
        CHECK(std::memcmp(&back, &v, sizeof v) == 0);
    }
    CHECK(calls::float_text(0.1f) == "0.1");
    CHECK(calls::float_text(-0.0f) == "-0");
    CHECK(calls::double_text(0.1) == "0.1");
}

TEST_CASE("A call stream executed on Mesa llvmpipe renders the same frame as the reference, GLSL cases included",
          "[calls][mesa]") {
    // First in the file: a process that loaded the shim's libOSMesa.so.8 gets it again for Mesa's soname.
    check_executes_as_replayed("mesa:llvmpipe", true);
}

TEST_CASE("A call stream executed on the shim renders the same frame as replay_case, bit for bit", "[calls][shim]") {
    // The shim has no GLSL: its phong cases replay through its own extension, their streams (the reference's
    // GLSL calls) are Mesa's alone, and the Mesa test below executes them.
    check_executes_as_replayed("shim:llvmpipe", false);
}

TEST_CASE("A stream with an unknown call or a bad argument is refused with its line and column", "[calls][errors]") {
    CHECK(parse_error(stream_of("{\"call\":\"glEnable\",\"args\":[\"GL_LIGHTING\"]}\n{\"call\":\"glFrobnicate\",\"args\":[]}\n")) ==
          "bad.calls:3:9: error: unknown call \"glFrobnicate\"; expected a GL call of ffconform-calls/1 (docs/calls.md, "
          "\"Calls\"): a reader issues no call it does not know");
    CHECK(parse_error(stream_of("{\"call\":\"glEnable\",\"args\":[\"GL_LIGHTNING\"]}\n")) ==
          "bad.calls:2:28: error: unknown GL enum \"GL_LIGHTNING\"; expected a GL enum name the stream format knows "
          "(docs/calls.md, \"Enums\"), e.g. \"GL_LIGHT0\", or the value as an integer");
    CHECK(parse_error(stream_of("{\"call\":\"glLightfv\",\"args\":[\"GL_LIGHT0\",\"GL_POSITION\",[0,0,1]]}\n")) ==
          "bad.calls:2:55: error: glLightfv GL_POSITION takes 4 floats, not 3; expected an array of 4");
    CHECK(parse_error(stream_of("{\"call\":\"glTranslatef\",\"args\":[0,\"x\",0]}\n")) ==
          "bad.calls:2:34: error: argument \"x\" is not a number; expected a GLfloat (a JSON number, or \"inf\", "
          "\"-inf\", \"nan\")");
    CHECK(parse_error(stream_of("{\"call\":\"glTranslatef\",\"args\":[0,0]}\n")) ==
          "bad.calls:2:31: error: glTranslatef takes 3 arguments, not 2; expected 3");
    CHECK(parse_error(stream_of("{\"call\":\"glScalef\",\"args\":[1e39,1,1]}\n")) ==
          "bad.calls:2:28: error: GLfloat 1e39 is out of range; expected a finite GLfloat or \"inf\", \"-inf\"");
    CHECK(parse_error(stream_of("{\"call\":\"glEnable\",\"arg\":[\"GL_LIGHTING\"]}\n")) ==
          "bad.calls:2:20: error: unknown key \"arg\" in a call; expected call, args, ret");
    CHECK(parse_error(stream_of("{\"call\":\"glEnable\",\"args\":[\"GL_LIGHTING\"]\n")) ==
          "bad.calls:2:42: error: unexpected end of input; expected ',' or '}' after object member");
    CHECK(parse_error(std::string(kHeader) + "{\"call\":\"glFinish\",\"args\":[]}\n") ==
          "bad.calls:2:1: error: the stream ends without {\"end\":\"frame\"}; expected the frame to end with that line");
    CHECK(parse_error("{\"format\":\"ffconform-calls\",\"version\":2}\n{\"end\":\"frame\"}\n") ==
          "bad.calls:1:39: error: version 2 is newer than this reader's 1; expected version 1 (a newer ffconform reads it)");
}

TEST_CASE("A stream of illegal calls runs on workers of both sides, with the same GL error after each call",
          "[calls][worker]") {
    const std::string stream = stream_of(
        "{\"call\":\"glViewport\",\"args\":[0,0,8,8]}\n"
        "{\"call\":\"glClear\",\"args\":[\"GL_COLOR_BUFFER_BIT|GL_DEPTH_BUFFER_BIT|GL_STENCIL_BUFFER_BIT\"]}\n"
        "{\"call\":\"glEnable\",\"args\":[\"GL_STENCIL_TEST\"]}\n"
        "{\"call\":\"glStencilFunc\",\"args\":[\"GL_ALWAYS\",1,255]}\n"
        "{\"call\":\"glStencilOp\",\"args\":[\"GL_KEEP\",\"GL_KEEP\",\"GL_REPLACE\"]}\n"
        "{\"call\":\"glEnable\",\"args\":[4660]}\n"                                   // no such capability
        "{\"call\":\"glLightf\",\"args\":[\"GL_LIGHT0\",\"GL_SPOT_CUTOFF\",100]}\n"    // not in [0, 90] nor 180
        "{\"call\":\"glPopMatrix\",\"args\":[]}\n"                                    // the stack holds one matrix
        "{\"call\":\"glBegin\",\"args\":[\"GL_TRIANGLES\"]}\n"
        "{\"call\":\"glVertex3f\",\"args\":[-1,-1,0]}\n"
        "{\"call\":\"glVertex3f\",\"args\":[1,-1,0]}\n"
        "{\"call\":\"glVertex3f\",\"args\":[0,1,0]}\n"
        "{\"call\":\"glEnd\",\"args\":[]}\n"
        "{\"call\":\"glEnd\",\"args\":[]}\n"                                          // no glBegin open
        "{\"call\":\"glFinish\",\"args\":[]}\n");
    const std::vector<std::uint32_t> expected = {
        GL_NO_ERROR,       GL_NO_ERROR,       GL_NO_ERROR,       GL_NO_ERROR,           GL_NO_ERROR,
        GL_INVALID_ENUM,   GL_INVALID_VALUE,  GL_STACK_UNDERFLOW,    calls::kErrorNotChecked,
        calls::kErrorNotChecked, calls::kErrorNotChecked, calls::kErrorNotChecked, GL_NO_ERROR, GL_INVALID_OPERATION,
        GL_NO_ERROR};
    EvaluateOptions options;
    options.executable = FFCONFORM_WORKER;
    options.timeout_s = 60;
    std::vector<Image> frames;
    for (const char* name : {"mesa:llvmpipe", "shim:llvmpipe"}) {
        CAPTURE(name);
        Side side = side_of(name);
        CallStreamOutcome outcome = render_call_stream_on_worker(side, 0, stream, options);
        REQUIRE(outcome.frame.kind == RenderOutcome::Kind::ok);
        CHECK(outcome.errors == expected);
        // The triangle was drawn: the illegal calls changed nothing else.
        const Image& image = outcome.frame.image;
        CHECK(std::count(image.coverage.begin(), image.coverage.end(), 0) < 64);
        frames.push_back(image);
        // A stream that does not parse is an error naming its line, and the worker goes on.
        CallStreamOutcome bad = render_call_stream_on_worker(side, 0, stream_of("{\"call\":\"glNope\",\"args\":[]}\n"), options);
        CHECK(bad.frame.kind == RenderOutcome::Kind::error);
        CHECK(bad.frame.message.rfind("call stream:2:9: error: unknown call \"glNope\"", 0) == 0);
        CallStreamOutcome again = render_call_stream_on_worker(side, 0, stream, options);
        REQUIRE(again.frame.kind == RenderOutcome::Kind::ok);
        CHECK(same_frame(again.frame.image, image));
        // A stream that leaves matrices pushed, lighting on and a glBegin open leaves nothing behind: a case
        // renders after it as on a fresh worker.
        const std::string leaky = stream_of(
            "{\"call\":\"glMatrixMode\",\"args\":[\"GL_PROJECTION\"]}\n{\"call\":\"glPushMatrix\",\"args\":[]}\n"
            "{\"call\":\"glScalef\",\"args\":[0.5,0.5,0.5]}\n{\"call\":\"glMatrixMode\",\"args\":[\"GL_MODELVIEW\"]}\n"
            "{\"call\":\"glPushMatrix\",\"args\":[]}\n{\"call\":\"glPushMatrix\",\"args\":[]}\n"
            "{\"call\":\"glRotatef\",\"args\":[30,0,0,1]}\n{\"call\":\"glEnable\",\"args\":[\"GL_LIGHTING\"]}\n"
            "{\"call\":\"glBegin\",\"args\":[\"GL_TRIANGLES\"]}\n{\"call\":\"glVertex3f\",\"args\":[0,0,0]}\n");
        REQUIRE(render_call_stream_on_worker(side, 0, leaky, options).frame.kind == RenderOutcome::Kind::ok);
        const auto suite = default_suite();
        const Case& spot = suite.front();
        RenderOutcome after = render_on_worker(side, 0, spot.canonical, spot.width, spot.height, options);
        Side fresh = side_for_one_case(side);
        RenderOutcome alone = render_on_worker(fresh, 0, spot.canonical, spot.width, spot.height, options);
        INFO(after.message);
        REQUIRE(after.kind == RenderOutcome::Kind::ok);
        REQUIRE(alone.kind == RenderOutcome::Kind::ok);
        CHECK(same_frame(after.image, alone.image));
    }
    CHECK(frames[0].rgba8 == frames[1].rgba8);
    CHECK(frames[0].coverage == frames[1].coverage);
}

TEST_CASE("A stream renders after any other as on a fresh worker: display lists and evaluator maps do not leak",
          "[calls][worker]") {
    // Stream A compiles and executes list 1 (a triangle over the frame), defines a bilinear patch over the frame and evaluates it;
    // B calls list 1 and evaluates GL_MAP2_VERTEX_3 without defining either. Fresh, B draws nothing (list 1 is
    // empty, the map is GL's initial one-point map at the origin); after A it must draw nothing either. Without the
    // worker's clean-up (osmesa_backend.cpp, undo_unpushed_state) B drew A's triangle and patch.
    const std::string viewport = "{\"call\":\"glViewport\",\"args\":[0,0,8,8]}\n";
    const std::string a = stream_of(viewport +
        "{\"call\":\"glNewList\",\"args\":[1,\"GL_COMPILE_AND_EXECUTE\"]}\n{\"call\":\"glBegin\",\"args\":[\"GL_TRIANGLES\"]}\n"
        "{\"call\":\"glVertex3f\",\"args\":[-1,-1,0]}\n{\"call\":\"glVertex3f\",\"args\":[3,-1,0]}\n"
        "{\"call\":\"glVertex3f\",\"args\":[-1,3,0]}\n{\"call\":\"glEnd\",\"args\":[]}\n"
        "{\"call\":\"glEndList\",\"args\":[]}\n"
        "{\"call\":\"glMap2f\",\"args\":[\"GL_MAP2_VERTEX_3\",0,1,3,2,0,1,6,2,[-1,-1,0,1,-1,0,-1,1,0,1,1,0]]}\n"
        "{\"call\":\"glEnable\",\"args\":[\"GL_MAP2_VERTEX_3\"]}\n{\"call\":\"glMapGrid2f\",\"args\":[2,0,1,2,0,1]}\n"
        "{\"call\":\"glEvalMesh2\",\"args\":[\"GL_FILL\",0,2,0,2]}\n{\"call\":\"glFinish\",\"args\":[]}\n");
    const std::string b = stream_of(viewport +
        "{\"call\":\"glCallList\",\"args\":[1]}\n{\"call\":\"glEnable\",\"args\":[\"GL_MAP2_VERTEX_3\"]}\n"
        "{\"call\":\"glMapGrid2f\",\"args\":[2,0,1,2,0,1]}\n{\"call\":\"glEvalMesh2\",\"args\":[\"GL_FILL\",0,2,0,2]}\n"
        "{\"call\":\"glFinish\",\"args\":[]}\n");
    EvaluateOptions options;
    options.executable = FFCONFORM_WORKER;
    options.timeout_s = 60;
    auto drawn_pixels = [](const Image& image) { // white where drawn; the frame starts transparent black
        std::size_t n = 0;
        for (std::size_t p = 0; p < image.pixel_count(); ++p) n += image.rgba8[4 * p + 3] == 255;
        return n;
    };
    for (const char* name : {"mesa:llvmpipe", "shim:llvmpipe"}) {
        CAPTURE(name);
        Side side = side_of(name);
        CallStreamOutcome drawn = render_call_stream_on_worker(side, 0, a, options);
        REQUIRE(drawn.frame.kind == RenderOutcome::Kind::ok);
        REQUIRE(drawn_pixels(drawn.frame.image) == 64);
        CallStreamOutcome after = render_call_stream_on_worker(side, 0, b, options);
        Side fresh = side_for_one_case(side);
        CallStreamOutcome alone = render_call_stream_on_worker(fresh, 0, b, options);
        REQUIRE(after.frame.kind == RenderOutcome::Kind::ok);
        REQUIRE(alone.frame.kind == RenderOutcome::Kind::ok);
        CHECK(drawn_pixels(alone.frame.image) == 0);
        CHECK(same_frame(after.frame.image, alone.frame.image));
    }
}

TEST_CASE("A few cases' streams round-trip and execute on the shim as replayed (the sanitizer build's sample)",
          "[calls][sample]") {
    const auto cases = default_suite();
    auto shim = open_backend("shim:llvmpipe");
    std::size_t checked = 0;
    for (const char* prefix : {"spot/", "attenuation/", "two_side", "phong/"})
        for (const Case& c : cases) {
            if (c.id.rfind(prefix, 0) != 0) continue;
            CAPTURE(c.id);
            auto recorded = record_case_stream(*c.scene);
            REQUIRE(recorded);
            const std::string text = calls::write_stream(*recorded);
            auto parsed = calls::parse_stream(text, c.id);
            REQUIRE(parsed);
            CHECK(calls::write_stream(*parsed) == text);
            if (!is_phong(*c.scene)) { // the shim has no GLSL (see above)
                auto replayed = shim->render(*c.scene);
                REQUIRE(replayed);
                Image executed = blank_image(c.width, c.height);
                std::vector<GLenum> errors;
                REQUIRE(shim->execute_into(*parsed, true, executed, errors));
                CHECK(same_frame(executed, *replayed));
                CHECK(std::count_if(errors.begin(), errors.end(), [](GLenum e) {
                          return e != GL_NO_ERROR && e != calls::kErrorNotChecked;
                      }) == 0);
            }
            ++checked;
            break;
        }
    CHECK(checked == 4);
}
