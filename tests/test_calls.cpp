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
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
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

// ---- issue 19: the texture calls ----------------------------------------------------------------------------

namespace {

// A textured quad over a 16x16 frame: a 2x2 RGB texture at GL_UNPACK_ALIGNMENT 1 (rows of 6 bytes, unpadded) on an
// object the stream names 5 (which no GL gives first), nearest filtering, repeated twice across the quad, one texel
// replaced by glTexSubImage2D, modulated by a colour; then a triangle with texture coordinates generated from
// object-linear planes over a replacing environment; then the object deleted.
std::string textured_stream() {
    const std::string header =
        "{\"format\":\"ffconform-calls\",\"version\":1,\"width\":16,\"height\":16,\"context\":{\"gl\":\"1.2\","
        "\"color\":\"GL_RGBA\",\"type\":\"GL_UNSIGNED_BYTE\",\"depth_bits\":24,\"stencil_bits\":8},"
        "\"case\":null,\"scene\":null,\"tool\":null}\n";
    return header +
           "{\"call\":\"glViewport\",\"args\":[0,0,16,16]}\n"
           "{\"call\":\"glClearColor\",\"args\":[0.2,0.2,0.2,1]}\n"
           "{\"call\":\"glClear\",\"args\":[\"GL_COLOR_BUFFER_BIT|GL_DEPTH_BUFFER_BIT|GL_STENCIL_BUFFER_BIT\"]}\n"
           "{\"call\":\"glPixelStorei\",\"args\":[\"GL_UNPACK_ALIGNMENT\",1]}\n"
           "{\"call\":\"glGenTextures\",\"args\":[1,[5]]}\n"
           "{\"call\":\"glBindTexture\",\"args\":[\"GL_TEXTURE_2D\",5]}\n"
           "{\"call\":\"glTexParameteri\",\"args\":[\"GL_TEXTURE_2D\",\"GL_TEXTURE_MIN_FILTER\",\"GL_NEAREST\"]}\n"
           "{\"call\":\"glTexParameteri\",\"args\":[\"GL_TEXTURE_2D\",\"GL_TEXTURE_MAG_FILTER\",\"GL_NEAREST\"]}\n"
           "{\"call\":\"glTexParameterf\",\"args\":[\"GL_TEXTURE_2D\",\"GL_TEXTURE_WRAP_S\",10497]}\n"
           "{\"call\":\"glTexParameterfv\",\"args\":[\"GL_TEXTURE_2D\",\"GL_TEXTURE_BORDER_COLOR\",[0,0,1,1]]}\n"
           "{\"call\":\"glTexImage2D\",\"args\":[\"GL_TEXTURE_2D\",0,\"GL_RGB\",2,2,0,\"GL_RGB\",\"GL_UNSIGNED_BYTE\","
           "[255,0,0,0,255,0,0,0,255,255,255,255]]}\n"
           "{\"call\":\"glTexSubImage2D\",\"args\":[\"GL_TEXTURE_2D\",0,1,1,1,1,\"GL_RGB\",\"GL_UNSIGNED_BYTE\",[255,200,0]]}\n"
           "{\"call\":\"glTexEnvi\",\"args\":[\"GL_TEXTURE_ENV\",\"GL_TEXTURE_ENV_MODE\",\"GL_MODULATE\"]}\n"
           "{\"call\":\"glEnable\",\"args\":[\"GL_TEXTURE_2D\"]}\n"
           "{\"call\":\"glBegin\",\"args\":[\"GL_QUADS\"]}\n"
           "{\"call\":\"glColor4f\",\"args\":[1,0.75,1,1]}\n"
           "{\"call\":\"glTexCoord2f\",\"args\":[0,0]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[-1,-1,0]}\n"
           "{\"call\":\"glTexCoord2f\",\"args\":[2,0]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[1,-1,0]}\n"
           "{\"call\":\"glTexCoord4f\",\"args\":[2,2,0,1]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[1,1,0]}\n"
           "{\"call\":\"glTexCoord2f\",\"args\":[0,2]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[-1,1,0]}\n"
           "{\"call\":\"glEnd\",\"args\":[]}\n"
           "{\"call\":\"glTexEnvf\",\"args\":[\"GL_TEXTURE_ENV\",\"GL_TEXTURE_ENV_MODE\",7681]}\n"
           "{\"call\":\"glTexEnvfv\",\"args\":[\"GL_TEXTURE_ENV\",\"GL_TEXTURE_ENV_COLOR\",[0.5,0.5,0.5,1]]}\n"
           "{\"call\":\"glTexGeni\",\"args\":[\"GL_S\",\"GL_TEXTURE_GEN_MODE\",\"GL_OBJECT_LINEAR\"]}\n"
           "{\"call\":\"glTexGenfv\",\"args\":[\"GL_S\",\"GL_OBJECT_PLANE\",[0.5,0,0,0.5]]}\n"
           "{\"call\":\"glTexGeni\",\"args\":[\"GL_T\",\"GL_TEXTURE_GEN_MODE\",\"GL_OBJECT_LINEAR\"]}\n"
           "{\"call\":\"glTexGenfv\",\"args\":[\"GL_T\",\"GL_OBJECT_PLANE\",[0,0.5,0,0.5]]}\n"
           "{\"call\":\"glEnable\",\"args\":[\"GL_TEXTURE_GEN_S\"]}\n"
           "{\"call\":\"glEnable\",\"args\":[\"GL_TEXTURE_GEN_T\"]}\n"
           "{\"call\":\"glBegin\",\"args\":[\"GL_TRIANGLES\"]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[-0.5,-0.5,0]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[0.5,-0.5,0]}\n"
           "{\"call\":\"glVertex3f\",\"args\":[0,0.5,0]}\n"
           "{\"call\":\"glEnd\",\"args\":[]}\n"
           "{\"call\":\"glDeleteTextures\",\"args\":[1,[5]]}\n"
           "{\"call\":\"glFinish\",\"args\":[]}\n"
           "{\"end\":\"frame\"}\n";
}

std::size_t distinct_colours(const Image& image) {
    std::vector<std::uint32_t> colours;
    for (std::size_t p = 0; p < image.pixel_count(); ++p) {
        std::uint32_t c = 0;
        std::memcpy(&c, &image.rgba8[4 * p], 4);
        colours.push_back(c);
    }
    std::sort(colours.begin(), colours.end());
    return static_cast<std::size_t>(std::unique(colours.begin(), colours.end()) - colours.begin());
}

} // namespace

TEST_CASE("The texture calls read back as themselves, and the recorder writes the texels GL reads at its alignment",
          "[calls][texture]") {
    const std::string text = textured_stream();
    auto parsed = calls::parse_stream(text, "textured.calls");
    if (!parsed) FAIL(parsed.error().message);
    CHECK(calls::write_stream(*parsed) == text);
    REQUIRE(parsed->calls.size() == 40);
    CHECK(std::get<std::vector<std::uint8_t>>(parsed->calls[10].args[8]).size() == 12);

    // Recorded: a 3x2 RGB image reads rows of 9 bytes, the first padded to 12 at the initial alignment of 4 (21
    // bytes: GL reads no padding after the last row), unpadded at 1;
    // glGenTextures gives the recorder's names and records them; null pixels and another type are null.
    std::vector<GLubyte> texels(24);
    for (std::size_t k = 0; k < texels.size(); ++k) texels[k] = static_cast<GLubyte>(10 * k);
    calls::Header header;
    header.width = header.height = 4;
    calls::Recorder recorder(header);
    {
        const calls::Recorder::Current current(recorder);
        const GlTable& gl = recorder.gl();
        GLuint names[2] = {0, 0};
        gl.GenTextures(2, names);
        CHECK(names[0] != names[1]);
        gl.BindTexture(GL_TEXTURE_2D, names[1]);
        gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 3, 2, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
        gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl.TexImage2D(GL_TEXTURE_2D, 1, GL_RGB, 3, 2, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
        gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 1, 1, GL_LUMINANCE, GL_UNSIGNED_BYTE, texels.data());
        gl.TexImage2D(GL_TEXTURE_2D, 2, GL_RGBA, 1, 1, 0, GL_RGBA, GL_FLOAT, texels.data());
        gl.TexImage2D(GL_TEXTURE_2D, 3, 4, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        gl.DeleteTextures(2, names);
    }
    const calls::Stream recorded = recorder.take();
    REQUIRE(recorded.calls.size() == 9);
    const auto bytes = [&](std::size_t k) { return std::get<std::vector<std::uint8_t>>(recorded.calls[k].args[8]); };
    CHECK(bytes(2).size() == 21);
    CHECK(bytes(4).size() == 18);
    CHECK(bytes(4)[17] == 170);
    CHECK(bytes(5) == std::vector<std::uint8_t>{0});
    CHECK(std::holds_alternative<std::monostate>(recorded.calls[6].args[8]));
    CHECK(std::holds_alternative<std::monostate>(recorded.calls[7].args[8]));
    const std::string recorded_text = calls::write_stream(recorded);
    CHECK(recorded_text.find("{\"call\":\"glGenTextures\",\"args\":[2,[1,2]]}\n{\"call\":\"glBindTexture\",\"args\":"
                             "[\"GL_TEXTURE_2D\",2]}\n{\"call\":\"glTexImage2D\",\"args\":[\"GL_TEXTURE_2D\",0,\"GL_RGB8\",3,2,"
                             "0,\"GL_RGB\",\"GL_UNSIGNED_BYTE\",[0,10,20,") != std::string::npos);
    CHECK(recorded_text.find("{\"call\":\"glTexImage2D\",\"args\":[\"GL_TEXTURE_2D\",3,4,1,1,0,\"GL_RGBA\","
                             "\"GL_UNSIGNED_BYTE\",null]}") != std::string::npos);
    CHECK(recorded_text.find("{\"call\":\"glDeleteTextures\",\"args\":[2,[1,2]]}") != std::string::npos);
    auto reparsed = calls::parse_stream(recorded_text, "recorded.calls");
    if (!reparsed) FAIL(reparsed.error().message);
    CHECK(calls::write_stream(*reparsed) == recorded_text);
}

TEST_CASE("A texture call with the wrong number of texels or names is refused with its line and the count GL reads",
          "[calls][texture]") {
    // 2x2 GL_RGB rows of 6 bytes: the first is padded to 8 at the initial GL_UNPACK_ALIGNMENT of 4, so 14 bytes.
    const std::string image = "{\"call\":\"glTexImage2D\",\"args\":[\"GL_TEXTURE_2D\",0,3,2,2,0,\"GL_RGB\","
                              "\"GL_UNSIGNED_BYTE\",[1,2,3,4,5,6,7,8,9,10,11,12]]}\n";
    CHECK(parse_error(stream_of("{\"call\":\"glEnable\",\"args\":[\"GL_TEXTURE_2D\"]}\n" + image)) ==
          "bad.calls:3:86: error: glTexImage2D pixels hold 12 bytes, not the 14 GL reads for 2x2 GL_RGB "
          "GL_UNSIGNED_BYTE at GL_UNPACK_ALIGNMENT 4; expected an array of 14 integers 0..255, or null");
    // At alignment 1 the same 12 bytes are the image; a texel past 255 is named.
    CHECK(parse_error(stream_of("{\"call\":\"glPixelStorei\",\"args\":[\"GL_UNPACK_ALIGNMENT\",1]}\n" + image)) ==
          "(no error)");
    CHECK(parse_error(stream_of("{\"call\":\"glTexSubImage2D\",\"args\":[\"GL_TEXTURE_2D\",0,0,0,1,1,\"GL_LUMINANCE\","
                                "\"GL_UNSIGNED_BYTE\",[256]]}\n")) ==
          "bad.calls:2:96: error: GLubyte 256 is not an integer from 0 to 255; expected one");
    CHECK(parse_error(stream_of("{\"call\":\"glTexImage2D\",\"args\":[\"GL_TEXTURE_2D\",0,4,1,1,0,\"GL_RGBA\","
                                "\"GL_FLOAT\",[0,0,0,0]]}\n")) ==
          "bad.calls:2:79: error: glTexImage2D pixels of type GL_FLOAT are not held by a stream; expected null (a "
          "stream holds GL_UNSIGNED_BYTE texels only)");
    CHECK(parse_error(stream_of("{\"call\":\"glGenTextures\",\"args\":[2,[1]]}\n")) ==
          "bad.calls:2:35: error: glGenTextures takes 2 texture names for n 2, not 1; expected an array of 2");
}

TEST_CASE("A texturing stream renders the same frame on Mesa llvmpipe and on the shim, and leaves no texture behind",
          "[calls][texture]") {
    auto parsed = calls::parse_stream(textured_stream(), "textured.calls");
    REQUIRE(parsed);
    // The same quad and triangle without a texture of their own: from GL's initial state texturing has no complete
    // texture, so it draws the quad in its colour (untextured).
    calls::Stream untextured = *parsed;
    std::erase_if(untextured.calls, [](const calls::Call& c) {
        return c.id == calls::CallId::TexImage2D || c.id == calls::CallId::TexSubImage2D ||
               c.id == calls::CallId::GenTextures || c.id == calls::CallId::BindTexture ||
               c.id == calls::CallId::DeleteTextures;
    });
    const std::string text = textured_stream(), plain = calls::write_stream(untextured);
    EvaluateOptions options;
    options.executable = FFCONFORM_WORKER;
    options.timeout_s = 60;
    std::vector<Image> frames;
    // On workers: one process per side, as a run executes a trace (Mesa's driver is chosen once a process).
    for (const char* name : {"mesa:llvmpipe", "shim:llvmpipe", "mesa:softpipe", "shim:softpipe"}) {
        CAPTURE(name);
        Side side = side_of(name);
        CallStreamOutcome outcome = render_call_stream_on_worker(side, 0, text, options);
        INFO(outcome.frame.message);
        REQUIRE(outcome.frame.kind == RenderOutcome::Kind::ok);
        CHECK(std::count_if(outcome.errors.begin(), outcome.errors.end(), [](GLenum e) {
                  return e != GL_NO_ERROR && e != calls::kErrorNotChecked;
              }) == 0);
        // The texels show: the clear colour, four modulated texels and the triangle's replaced ones.
        CHECK(distinct_colours(outcome.frame.image) >= 6);
        frames.push_back(outcome.frame.image);
        // After it, on the same worker, the untextured stream renders as on a fresh one: the stream's texture
        // object is gone and the default texture has no image.
        CallStreamOutcome after = render_call_stream_on_worker(side, 0, plain, options);
        Side fresh = side_for_one_case(side);
        CallStreamOutcome alone = render_call_stream_on_worker(fresh, 0, plain, options);
        REQUIRE(after.frame.kind == RenderOutcome::Kind::ok);
        REQUIRE(alone.frame.kind == RenderOutcome::Kind::ok);
        CHECK(same_frame(after.frame.image, alone.frame.image));
        CHECK(distinct_colours(alone.frame.image) <= 3);
    }
    CHECK(frames[0].rgba8 == frames[1].rgba8);
    CHECK(frames[2].rgba8 == frames[3].rgba8);

    // As a C program (texels as an array, the texture name through the variable glGenTextures filled), built as a
    // user builds it and run on Mesa llvmpipe: the same frame.
    std::string folder = (std::filesystem::temp_directory_path() / "ffconform-texture-XXXXXX").string();
    REQUIRE(::mkdtemp(folder.data()));
    const std::filesystem::path dir = folder;
    const std::string program = calls::write_c_program(*parsed, "textured.ppm");
    CHECK(program.find("static GLuint texture_5;") != std::string::npos);
    CHECK(program.find("glBindTexture(GL_TEXTURE_2D, texture_5);") != std::string::npos);
    std::ofstream(dir / "textured.c") << program;
    const int status = std::system(("cd '" + folder + "' && cc -std=c99 -pedantic -Wall -Wextra -Werror -o textured "
                                    "textured.c -lOSMesa >build.txt 2>&1 && GALLIUM_DRIVER=llvmpipe ./textured "
                                    "textured.ppm >run.txt 2>&1").c_str());
    const auto read = [](const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    INFO(read(dir / "build.txt") + read(dir / "run.txt"));
    CHECK(status == 0);
    CHECK(read(dir / "run.txt").empty()); // no GL error after the frame
    const std::string ppm = read(dir / "textured.ppm");
    std::filesystem::remove_all(dir);
    std::string want = "P6\n16 16\n255\n";
    for (int y = 15; y >= 0; --y)
        for (int x = 0; x < 16; ++x) want.append(reinterpret_cast<const char*>(&frames[0].rgba8[4 * (16 * y + x)]), 3);
    CHECK(ppm == want);
}
