// The drop-in libOSMesa.so.8 against Mesa 22.3's (issue 17, item 2): the stubs of what the shim does not implement,
// OSMesaGetProcAddress, OSMesaCreateContextAttribs and OSMesaPostprocess. The drop-in is dlopen()ed on its own
// (RTLD_LOCAL: its names do not meet Mesa's, which this program links); Mesa is called directly.
#include "ffshim/api.h"

#include <catch2/catch.hpp>

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kDropIn = std::string(FFSHIM_OSMESA_DIR) + "/libOSMesa.so.8";

// The drop-in, loaded once per process.
void* drop_in() {
    static void* handle = [] {
        void* h = dlopen(kDropIn.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!h) FAIL("dlopen " << kDropIn << ": " << dlerror());
        return h;
    }();
    return handle;
}
template <class Fn> Fn dropin_symbol(const char* name) {
    void* p = dlsym(drop_in(), name);
    if (!p) FAIL("the drop-in exports no " << name);
    return reinterpret_cast<Fn>(p);
}

// What a piece of code writes to stderr (fd 2).
template <class F> std::string stderr_of(F&& f) {
    std::fflush(stderr);
    char path[] = "/tmp/ffshim_exports_stderr_XXXXXX";
    const int fd = mkstemp(path);
    REQUIRE(fd >= 0);
    const int saved = dup(2);
    dup2(fd, 2);
    f();
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    close(fd);
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    std::remove(path);
    return s.str();
}

// The names Mesa's libOSMesa.so.8 exports, as shim/api/mesa_exports.txt lists them (CTest checks the list against
// the installed library).
std::vector<std::string> mesa_names() {
    std::ifstream in(std::string(FFCONFORM_SOURCE_DIR) + "/shim/api/mesa_exports.txt");
    std::vector<std::string> names;
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') names.push_back(line);
    REQUIRE(names.size() > 1000);
    return names;
}

// nm -D's type letter of each defined dynamic symbol of a library.
std::map<std::string, char> dynamic_symbols(const std::string& library) {
    const std::string cmd = "nm -D --defined-only '" + library + "'";
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    std::map<std::string, char> types;
    char address[64], type[8], name[256];
    while (std::fscanf(p, "%63s %7s %255s", address, type, name) == 3) types[name] = type[0];
    REQUIRE(pclose(p) == 0);
    return types;
}

struct DropInContext {
    OSMesaContext ctx = nullptr;
    std::vector<unsigned char> buf = std::vector<unsigned char>(16 * 16 * 4);
    DropInContext() {
        ctx = dropin_symbol<decltype(&OSMesaCreateContext)>("OSMesaCreateContext")(OSMESA_RGBA, nullptr);
        REQUIRE(ctx);
        REQUIRE(dropin_symbol<decltype(&OSMesaMakeCurrent)>("OSMesaMakeCurrent")(ctx, buf.data(), GL_UNSIGNED_BYTE,
                                                                                 16, 16));
    }
    ~DropInContext() { dropin_symbol<decltype(&OSMesaDestroyContext)>("OSMesaDestroyContext")(ctx); }
};

} // namespace

TEST_CASE("an unimplemented GL function sets GL_INVALID_OPERATION and says so once on stderr", "[shim][exports]") {
    const auto get_error = dropin_symbol<decltype(&glGetError)>("glGetError");
    const auto proc = dropin_symbol<decltype(&OSMesaGetProcAddress)>("OSMesaGetProcAddress");
    const auto accum = dropin_symbol<decltype(&glAccum)>("glAccum");
    CHECK(reinterpret_cast<void*>(proc("glAccum")) == reinterpret_cast<void*>(accum));
    std::string err;
    {
        DropInContext c;
        err = stderr_of([&] {
            CHECK(get_error() == GL_NO_ERROR);
            accum(GL_ACCUM, 0.5f);
            CHECK(get_error() == GL_INVALID_OPERATION);
            accum(GL_LOAD, 1.0f); // a second call: the error again, no second line
            CHECK(get_error() == GL_INVALID_OPERATION);
            CHECK(get_error() == GL_NO_ERROR);
        });
    }
    CHECK(err == "ffshim: glAccum is not implemented; the frame may differ from Mesa's\n");
    // Without a current context: no error to set, and the line was said already.
    dropin_symbol<decltype(&OSMesaMakeCurrent)>("OSMesaMakeCurrent")(nullptr, nullptr, 0, 0, 0);
    CHECK(stderr_of([&] { accum(GL_ACCUM, 0.5f); }).empty());
    // Another function has its own line; one that returns a value returns 0 (glIsBuffer: GL_FALSE).
    const auto is_buffer = dropin_symbol<GLboolean (*)(GLuint)>("glIsBuffer");
    DropInContext c;
    GLboolean answer = GL_TRUE;
    CHECK(stderr_of([&] { answer = is_buffer(1); }) ==
          "ffshim: glIsBuffer is not implemented; the frame may differ from Mesa's\n");
    CHECK(answer == GL_FALSE);
    CHECK(get_error() == GL_INVALID_OPERATION);
}

TEST_CASE("the names the shim implements are the drop-in's strong exports and every other name of Mesa's a weak stub",
          "[shim][exports]") {
    const auto types = dynamic_symbols(kDropIn);
    const auto proc = dropin_symbol<decltype(&OSMesaGetProcAddress)>("OSMesaGetProcAddress");
    std::size_t implemented = 0, stubs = 0;
    for (const std::string& name : mesa_names()) {
        CAPTURE(name);
        const auto it = types.find(name);
        REQUIRE(it != types.end()); // the export test names every missing one
        // ffshim::lookup knows what FFSHIM_GL_ENTRY_POINTS and FFSHIM_OSMESA_ENTRY_POINTS list.
        const bool real = ffshim::lookup(name.c_str()) != nullptr;
        CHECK(it->second == (real ? 'T' : 'W'));
        void* const exported = dlsym(drop_in(), name.c_str());
        void* const answered = reinterpret_cast<void*>(proc(name.c_str()));
        CHECK(answered);
        // A stub is its export; an implemented name answers the shim's function behind its export.
        if (!real) CHECK(answered == exported);
        (real ? implemented : stubs) += 1;
    }
    CHECK(implemented > 200);
    CHECK(stubs > 900);
}

TEST_CASE("OSMesaGetProcAddress answers unknown names as Mesa's does", "[shim][exports]") {
    const auto proc = dropin_symbol<decltype(&OSMesaGetProcAddress)>("OSMesaGetProcAddress");
    const auto get_error = dropin_symbol<decltype(&glGetError)>("glGetError");
    for (const char* name : {"glNotAFunctionOfAnyGL", "gl", "glXGetProcAddress", "OSMesaNotAFunction", "notGL", ""}) {
        CAPTURE(name);
        CHECK((proc(name) != nullptr) == (OSMesaGetProcAddress(name) != nullptr));
    }
    // Mesa hands out one entry per unknown gl* name, the same each time; called, it sets GL_INVALID_OPERATION.
    const auto unknown = reinterpret_cast<void (*)()>(proc("glNotAFunctionOfAnyGL"));
    CHECK(reinterpret_cast<void*>(unknown) == reinterpret_cast<void*>(proc("glNotAFunctionOfAnyGL")));
    CHECK(reinterpret_cast<void*>(unknown) != reinterpret_cast<void*>(proc("glAnotherUnknownName")));
    DropInContext c;
    std::string err = stderr_of([&] { unknown(); });
    CHECK(get_error() == GL_INVALID_OPERATION);
    CHECK(err.empty()); // what Mesa does too: nothing to report
    // OSMesa's own names answer their exports.
    for (const char* name : {"OSMesaCreateContextAttribs", "OSMesaPostprocess", "OSMesaGetProcAddress"})
        CHECK(proc(name) != nullptr);
}

namespace {

// One attribute list on one implementation: whether a context came, and its buffers' depths as glGetIntegerv tells.
struct AttribsOutcome {
    bool context = false;
    GLint depth = -1, stencil = -1, accum = -1;
    bool operator==(const AttribsOutcome&) const = default;
};
AttribsOutcome attribs_outcome(bool shim, const std::vector<int>& list) {
    using Create = decltype(&OSMesaCreateContextAttribs);
    using Make = decltype(&OSMesaMakeCurrent);
    using Destroy = decltype(&OSMesaDestroyContext);
    using GetInt = decltype(&glGetIntegerv);
    const auto create = shim ? reinterpret_cast<Create>(ffshim::lookup("OSMesaCreateContextAttribs")) : &OSMesaCreateContextAttribs;
    const auto make = shim ? reinterpret_cast<Make>(ffshim::lookup("OSMesaMakeCurrent")) : &OSMesaMakeCurrent;
    const auto destroy = shim ? reinterpret_cast<Destroy>(ffshim::lookup("OSMesaDestroyContext")) : &OSMesaDestroyContext;
    const auto get = shim ? reinterpret_cast<GetInt>(ffshim::lookup("glGetIntegerv")) : &glGetIntegerv;
    AttribsOutcome o;
    OSMesaContext ctx = create(list.data(), nullptr);
    if (!ctx) return o;
    o.context = true;
    std::vector<unsigned char> buf(8 * 8 * 4);
    REQUIRE(make(ctx, buf.data(), GL_UNSIGNED_BYTE, 8, 8));
    get(GL_DEPTH_BITS, &o.depth);
    get(GL_STENCIL_BITS, &o.stencil);
    get(GL_ACCUM_RED_BITS, &o.accum);
    make(nullptr, nullptr, 0, 0, 0);
    destroy(ctx);
    return o;
}

} // namespace

TEST_CASE("OSMesaCreateContextAttribs takes and refuses the attribute lists Mesa's takes and refuses", "[shim][exports]") {
    const std::vector<std::vector<int>> lists = {
        {0},
        {OSMESA_FORMAT, OSMESA_RGBA, 0},
        {OSMESA_FORMAT, 0x1234, 0},
        {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8, 0},
        {OSMESA_DEPTH_BITS, 32, 0},
        {OSMESA_DEPTH_BITS, 15, 0},
        {OSMESA_DEPTH_BITS, 1, OSMESA_STENCIL_BITS, 1, 0},
        {OSMESA_STENCIL_BITS, 4, 0},
        {OSMESA_DEPTH_BITS, -1, 0},
        {OSMESA_STENCIL_BITS, -1, 0},
        {OSMESA_ACCUM_BITS, 16, 0},
        {OSMESA_ACCUM_BITS, -1, 0},
        {OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0},
        {OSMESA_PROFILE, 0x1234, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 0, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 6, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 1, OSMESA_CONTEXT_MINOR_VERSION, 100, 0},
        {OSMESA_CONTEXT_MAJOR_VERSION, 1, OSMESA_CONTEXT_MINOR_VERSION, -1, 0},
        {OSMESA_WIDTH, 8, 0},
        {0x9999, 1, 0},
    };
    int refused = 0;
    for (const auto& list : lists) {
        std::string shown;
        for (int v : list) shown += std::to_string(v) + " ";
        CAPTURE(shown);
        const AttribsOutcome mesa = attribs_outcome(false, list);
        // The shim's line for a bad attribute is its own (Mesa prints one too).
        AttribsOutcome shim;
        (void)stderr_of([&] { shim = attribs_outcome(true, list); });
        CHECK(shim == mesa);
        refused += !mesa.context;
    }
    CHECK(refused >= 10);
    // What the shim does not model gives no context and says so: other formats and the core profile.
    for (const std::vector<int>& list : {std::vector<int>{OSMESA_FORMAT, OSMESA_BGRA, 0},
                                         std::vector<int>{OSMESA_PROFILE, OSMESA_CORE_PROFILE, 0}}) {
        CHECK(attribs_outcome(false, list).context);
        std::string err = stderr_of([&] { CHECK_FALSE(attribs_outcome(true, list).context); });
        CHECK(err.find("ffshim: ") == 0);
        CHECK(err.find("not implemented") != std::string::npos);
    }
}

TEST_CASE("OSMesaPostprocess ignores unknown filters as Mesa does and reports an enabled one at the first binding",
          "[shim][exports]") {
    const auto create = dropin_symbol<decltype(&OSMesaCreateContext)>("OSMesaCreateContext");
    const auto post = dropin_symbol<decltype(&OSMesaPostprocess)>("OSMesaPostprocess");
    const auto make = dropin_symbol<decltype(&OSMesaMakeCurrent)>("OSMesaMakeCurrent");
    const auto destroy = dropin_symbol<decltype(&OSMesaDestroyContext)>("OSMesaDestroyContext");
    std::vector<unsigned char> buf(8 * 8 * 4);
    OSMesaContext ctx = create(OSMESA_RGBA, nullptr);
    REQUIRE(ctx);
    std::string err = stderr_of([&] {
        post(ctx, "no_such_filter", 1);
        post(ctx, "pp_celshade", 1);
        post(ctx, "pp_celshade", 0); // disabled again: nothing to report
        post(ctx, "pp_noblue", 1);
    });
    CHECK(err.empty());
    err = stderr_of([&] { REQUIRE(make(ctx, buf.data(), GL_UNSIGNED_BYTE, 8, 8)); });
    CHECK(err == "ffshim: OSMesaPostprocess filter pp_noblue is not implemented; the frame may differ from Mesa's\n");
    // After the first binding Mesa ignores the call.
    CHECK(stderr_of([&] { post(ctx, "pp_nored", 1); make(ctx, buf.data(), GL_UNSIGNED_BYTE, 8, 8); }).empty());
    make(nullptr, nullptr, 0, 0, 0);
    destroy(ctx);
}

namespace {

const char* kAttribsProgram = R"(
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <stdio.h>
int main(int argc, char** argv) {
    static unsigned char buf[48 * 40 * 4];
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 2,
                           OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
    OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, 48, 40)) return 2;
    GLint depth = 0;
    glGetIntegerv(GL_DEPTH_BITS, &depth);
    if (depth != 24) return 3;
    glClearColor(0.2f, 0.1f, 0.3f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    const GLfloat pos[] = {0.3f, 0.5f, 1.0f, 0.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, pos);
    glBegin(GL_TRIANGLES);
    glNormal3f(0, 0, 1); glVertex3f(-0.9f, -0.8f, 0.2f);
    glNormal3f(0.3f, 0, 1); glVertex3f(0.9f, -0.6f, -0.3f);
    glNormal3f(0, 0.4f, 1); glVertex3f(0.1f, 0.9f, 0.5f);
    glEnd();
    glFinish();
    FILE* f = fopen(argv[1], "wb");
    fwrite(buf, 1, sizeof buf, f);
    fclose(f);
    OSMesaDestroyContext(ctx);
    return 0;
}
)";

std::vector<unsigned char> run_attribs_program(const std::string& stem, const std::string& link, const std::string& env) {
    const std::string src = stem + ".c", exe = stem, out = stem + ".rgba";
    std::ofstream(src) << kAttribsProgram;
    REQUIRE(std::system(("cc -o " + exe + " " + src + " " + link).c_str()) == 0);
    REQUIRE(std::system((env + " " + exe + " " + out).c_str()) == 0);
    std::vector<unsigned char> frame(48 * 40 * 4);
    std::ifstream(out, std::ios::binary).read(reinterpret_cast<char*>(frame.data()), std::streamsize(frame.size()));
    for (const std::string& file : {src, exe, out}) std::remove(file.c_str());
    return frame;
}

} // namespace

TEST_CASE("a program that creates its context with OSMesaCreateContextAttribs loads and renders on the drop-in as on Mesa",
          "[shim][exports]") {
    const std::string stem = "/tmp/ffshim_attribs_test_" + std::to_string(::getpid());
    const std::string dir = FFSHIM_OSMESA_DIR;
    // Under the sanitizer build the drop-in carries ASan, which the plain C program does not load first.
    const auto dropin = run_attribs_program(stem + "_dropin", dir + "/libOSMesa.so.8",
                                            "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0 LD_LIBRARY_PATH=" + dir);
    const auto mesa = run_attribs_program(stem + "_mesa", "-lOSMesa", "");
    std::size_t differing = 0, lit = 0;
    for (std::size_t i = 0; i < mesa.size(); i += 4) {
        differing += std::memcmp(&mesa[i], &dropin[i], 4) != 0;
        lit += mesa[i] != 51; // not the clear colour
    }
    CHECK(lit > 200); // the triangle was drawn
    CHECK(differing == 0); // tolerance: none
}
