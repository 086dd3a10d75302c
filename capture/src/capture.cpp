// The capture layer (docs/capture.md): preloaded ahead of an OSMesa-ABI library, it forwards every OSMesa*
// and gl* call to the next definition and saves the frames a program draws. The names it does not look at are
// the generated trampolines (trampolines.S); the ones it must see are wrapped here with their real
// signatures.
#include "pixels.h"
#include "traced_calls.h"
#include "trampolines.h"

#include "ffconform/calls.h"
#include "ffconform/version.h"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#define FFCAP_EXPORT extern "C" __attribute__((visibility("default")))

namespace {

namespace nm = ffcap::names;
using Json = nlohmann::ordered_json;

constexpr const char* kOwnerFile = ".ffconform-capture-owner";
constexpr long kDefaultFrameLimit = 100;

// Per name: a call that changes no pixel (a query), so it leaves the buffer clean; and a gl* name the
// call-stream format (docs/calls.md) does not hold, listed in a frame's "untraced". And a call the layer
// records into call streams (traced_calls.h, glFinish, glFlush): any other non-query call ends a context's
// stream.
struct NameClass {
    bool query = false;
    bool untraced = false;
    bool recorded = false;
};
NameClass g_class[nm::kCount];

bool is_query(std::string_view name) {
    // glGet*, glIs*, glAre*Resident and readback change nothing drawn; glRenderMode's return is a query and
    // its mode draws nothing into the buffer by itself. glFinish and glFlush end frames (wrapped, never
    // marked). Of the OSMesa* names only the colour clamp and the post-processing filters change a frame
    // (Mesa calls OSMesaGetCurrentContext itself, inside its own calls).
    // glGenLists only reserves names: a stream records the names its glNewList and glCallList use as written,
    // which work the same unreserved. The colour-index state (glClearIndex, glIndex*, glIndexMask) changes
    // nothing in the RGBA buffers that have streams.
    if (name.starts_with("OSMesa")) return name != "OSMesaColorClamp" && name != "OSMesaPostprocess";
    return name.starts_with("glGet") || name.starts_with("glIs") || name.starts_with("glAre") ||
           name == "glReadPixels" || name == "glReadnPixels" || name == "glReadnPixelsARB" ||
           name == "glRenderMode" || name == "glFinish" || name == "glFlush" || name == "glGenLists" ||
           name == "glClearIndex" || name.starts_with("glIndex");
}

template <class F> F real(int index) {
    return reinterpret_cast<F>(ffcap_next[index]);
}

// Resolved once, when the layer is loaded, before the program's own code runs: every name's next definition.
__attribute__((constructor(101))) void resolve_next() {
    for (int i = 0; i < nm::kCount; ++i) {
        void* next = dlsym(RTLD_NEXT, ffcap_names[i]);
        ffcap_next[i] = next != nullptr ? next : reinterpret_cast<void*>(&ffcap_missing);
        const std::string_view name = ffcap_names[i];
        g_class[i].query = is_query(name);
        g_class[i].untraced =
            name.starts_with("gl") && !g_class[i].query && ffc::calls::find_call(name) == nullptr;
    }
#define FFCAP_MARK_RECORDED(name, params, args, record) g_class[nm::k_##name].recorded = true;
    FFCAP_TRACED_CALLS(FFCAP_MARK_RECORDED)
#undef FFCAP_MARK_RECORDED
    g_class[nm::k_glFinish].recorded = g_class[nm::k_glFlush].recorded = true;
    g_class[nm::k_glGenTextures].recorded = true; // issue 19: wrapped below, recorded after the call
}

// A stream longer than this is given up (its frames get "calls": null), and no more stream files are written
// once they would pass kCallsBudget bytes in all: each frame's file holds every call since its context's
// creation, so a long program's files grow with the square of its frames.
constexpr std::size_t kMaxStreamCalls = 1'000'000;
constexpr std::size_t kCallsBudget = std::size_t{256} << 20;

struct Context {
    int number = 0; // 1-based, in creation order
    GLenum format = OSMESA_RGBA;
    ffcap::Binding binding; // the buffer of its last OSMesaMakeCurrent, and its OSMesaPixelStore settings
    bool dirty = false;     // drawn or cleared into since its last frame
    std::set<int> untraced; // name indices called since its last frame
    std::set<std::string> errors_said; // errors already in summary.json for this context
    // Its call stream: every call since creation, while each was one the call-stream format holds and the
    // context and its bindings are the stream header's (docs/capture.md, "Call streams"). recorder is null
    // once not.
    std::unique_ptr<ffc::calls::Recorder> recorder; // the calls since the last frame's file
    std::string stream_body;      // the lines of every call before those, as the stream's file holds them
    std::size_t stream_calls = 0; // how many lines stream_body holds
    bool enables_depth = false, enables_stencil = false; // the stream enables GL_DEPTH_TEST, GL_STENCIL_TEST
    int stream_width = 0, stream_height = 0;
    // The buffers the context lacks beside the stream header's 24 depth and 8 stencil bits: its frame is the
    // header's only while the stream never enables the test that would read the missing buffer.
    bool no_depth = false, no_stencil = false;
};

// The context's frames have no stream from now on.
void drop_stream(Context& ctx) {
    ctx.recorder.reset();
    std::string().swap(ctx.stream_body);
}

struct State {
    std::mutex mutex;
    bool enabled = false; // FFCONFORM_CAPTURE_DIR names a folder this process may write
    bool owner = false;   // this process records into the folder (the first that made a context)
    bool claimed = false; // the claim was tried
    std::string dir;
    long frame_limit = kDefaultFrameLimit;
    int frames_saved = 0, frames_seen = 0, contexts = 0;
    std::size_t calls_bytes = 0; // written to frame-NNNN.calls files so far
    std::vector<std::string> errors;
    std::map<OSMesaContext, std::unique_ptr<Context>> by_handle;
    // Destroyed contexts are kept, not freed: a thread that still has one as t_context must not dangle.
    std::vector<std::unique_ptr<Context>> retired;
    int jsonl = -1; // frames.jsonl, O_APPEND
    bool finished = false;
    bool exit_handler = false;
};

State& state() {
    static State* s = new State; // never destroyed: calls may come during and after exit
    return *s;
}

thread_local OSMesaContext t_current = nullptr;
thread_local Context* t_context = nullptr; // t_current's Context, for the recorded calls' wrappers (no lock)

// Inside a wrapper on this thread. The next library may call its own exported names (Mesa's
// OSMesaCreateContextExt calls OSMesaCreateContextAttribs), and those calls reach the layer again: they are
// forwarded untouched, so one program call is one event.
thread_local int t_depth = 0;
struct Nested {
    Nested() { ++t_depth; }
    ~Nested() { --t_depth; }
    Nested(const Nested&) = delete;
    Nested& operator=(const Nested&) = delete;
    static bool inside() { return t_depth > 0; }
};

void say(const std::string& what) {
    const std::string line = "ffconform-capture: " + what + "\n";
    [[maybe_unused]] ssize_t n = write(STDERR_FILENO, line.data(), line.size());
}

// A real problem: one line on stderr and an entry in summary.json's "errors".
void problem(State& s, const std::string& what) {
    say(what);
    s.errors.push_back(what);
}

std::string path_in(const State& s, const std::string& name) {
    return s.dir + "/" + name;
}

// Written to NAME.tmp and renamed over NAME, so a reader never sees half a file.
bool write_file(const std::string& path, const void* data, std::size_t size, std::string& error) {
    const std::string tmp = path + ".tmp";
    const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        error = tmp + ": " + std::strerror(errno);
        return false;
    }
    const auto* p = static_cast<const char*>(data);
    std::size_t left = size;
    while (left > 0) {
        const ssize_t n = write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            error = tmp + ": " + std::strerror(errno);
            close(fd);
            unlink(tmp.c_str());
            return false;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    if (close(fd) != 0 || rename(tmp.c_str(), path.c_str()) != 0) {
        error = path + ": " + std::strerror(errno);
        unlink(tmp.c_str());
        return false;
    }
    return true;
}

// Reads the environment once, when the layer is loaded.
__attribute__((constructor(102))) void read_environment() {
    State& s = state();
    const char* dir = std::getenv("FFCONFORM_CAPTURE_DIR");
    if (dir == nullptr || *dir == '\0') return; // forwarding only
    s.dir = dir;
    struct stat st {};
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode) || access(dir, W_OK | X_OK) != 0) {
        const char* why = stat(dir, &st) != 0    ? std::strerror(errno)
                          : !S_ISDIR(st.st_mode) ? "not a folder"
                                                 : std::strerror(EACCES);
        say(std::string("FFCONFORM_CAPTURE_DIR: error: \"") + dir +
            "\" is not a folder this process can write (" + why +
            "); give an existing, writable folder. Recording nothing");
        return;
    }
    s.enabled = true;
    if (const char* limit = std::getenv("FFCONFORM_CAPTURE_FRAMES"); limit != nullptr && *limit != '\0') {
        char* end = nullptr;
        errno = 0;
        const long n = std::strtol(limit, &end, 10);
        if (errno != 0 || *end != '\0' || n < 0 || end == limit)
            problem(s, std::string("FFCONFORM_CAPTURE_FRAMES: error: \"") + limit +
                           "\" is not a whole number of frames (0 or more); saving at most " +
                           std::to_string(kDefaultFrameLimit));
        else
            s.frame_limit = n;
    }
}

bool alive(pid_t pid) {
    return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM);
}

// The first process that makes a context records into the folder; one whose parent (or an earlier process
// still running) owns it only forwards, so a shell that runs the program does not overwrite its frames.
void claim(State& s) {
    if (!s.enabled || s.claimed) return;
    s.claimed = true;
    const std::string owner = path_in(s, kOwnerFile);
    const std::string me = std::to_string(getpid()) + "\n";
    if (FILE* f = std::fopen(owner.c_str(), "r")) {
        long pid = 0;
        const bool read = std::fscanf(f, "%ld", &pid) == 1;
        std::fclose(f);
        if (read && pid != getpid() && alive(static_cast<pid_t>(pid))) {
            problem(s, s.dir + ": error: process " + std::to_string(pid) +
                           " records into this folder already; this process (" + std::to_string(getpid()) +
                           ") only forwards. Give each program its own FFCONFORM_CAPTURE_DIR");
            s.enabled = false;
            return;
        }
    }
    std::string error;
    if (!write_file(owner, me.data(), me.size(), error)) {
        problem(s, error + ": error: cannot write in FFCONFORM_CAPTURE_DIR; recording nothing");
        s.enabled = false;
        return;
    }
    s.owner = true;
    const std::string jsonl = path_in(s, "frames.jsonl");
    s.jsonl = open(jsonl.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
    if (s.jsonl < 0) {
        problem(s, jsonl + ": error: " + std::strerror(errno) + "; recording nothing");
        s.enabled = false;
    }
}

// The calls this thread made since the last look go to the context current on it (or nowhere).
void harvest(Context* ctx) {
    for (int i = 0; i < nm::kCount; ++i) {
        if (ffcap_called[i] == 0) continue;
        ffcap_called[i] = 0;
        if (ctx == nullptr) continue;
        if (!g_class[i].query) ctx->dirty = true;
        if (g_class[i].untraced) ctx->untraced.insert(i);
        if (!g_class[i].query && !g_class[i].recorded && ctx->recorder != nullptr) drop_stream(*ctx);
    }
}

Context* find(State& s, OSMesaContext handle) {
    const auto it = s.by_handle.find(handle);
    return it == s.by_handle.end() ? nullptr : it->second.get();
}

// The frame's stream, as text, when every call of the context so far was recorded; "" otherwise. The calls
// recorded since the last frame are written out to the context's text and dropped, so each call is turned
// into text once and kept only as text.
std::string stream_text(Context& ctx) {
    if (ctx.recorder == nullptr) return "";
    const ffc::calls::Stream recent = ctx.recorder->take();
    for (const ffc::calls::Call& call : recent.calls) {
        if (call.id == ffc::calls::CallId::Enable && !call.args.empty()) {
            const auto* cap = std::get_if<std::int64_t>(&call.args[0]);
            ctx.enables_depth = ctx.enables_depth || (cap != nullptr && *cap == GL_DEPTH_TEST);
            ctx.enables_stencil = ctx.enables_stencil || (cap != nullptr && *cap == GL_STENCIL_TEST);
        }
        ctx.stream_body += ffc::calls::write_call(call);
        ctx.stream_body += '\n';
    }
    ctx.stream_calls += recent.calls.size();
    if (ctx.stream_calls > kMaxStreamCalls || (ctx.no_depth && ctx.enables_depth) ||
        (ctx.no_stencil && ctx.enables_stencil)) {
        drop_stream(ctx);
        return "";
    }
    ffc::calls::Stream head;
    head.header.width = ctx.binding.width;
    head.header.height = ctx.binding.height;
    head.header.tool_version = "ffconform " FFCONFORM_VERSION;
    std::string text = ffc::calls::write_stream(head); // the header line, then the end of the frame
    const std::string_view end = "{\"end\":\"frame\"}\n";
    if (!std::string_view(text).ends_with(end)) return "";
    text.insert(text.size() - end.size(), ctx.stream_body);
    return text;
}

// glFinish and glFlush are recorded as glFinish: neither changes a pixel, and the format holds only glFinish.
// So is the layer's own glFinish before a frame it ends: a stream's frame is read back after its last call.
void record_finish(Context* ctx) {
    if (ctx == nullptr || ctx->recorder == nullptr) return;
    const ffc::calls::Recorder::Current current(*ctx->recorder);
    ctx->recorder->gl().Finish();
}

// Ends the context's frame if anything was drawn since its last one. `finish`: the frame may not be in the
// buffer yet (Mesa copies it there at glFlush/glFinish; docs/mesa-facts.md, "OSMesa"), so glFinish it first;
// the context is still current on this thread.
void end_frame(State& s, Context& ctx, const char* event, bool finish) {
    if (!ctx.dirty) return;
    if (finish) {
        real<void (*)()>(nm::k_glFinish)();
        record_finish(&ctx);
    }
    ctx.dirty = false;
    std::set<int> untraced;
    untraced.swap(ctx.untraced);
    if (!s.enabled || s.finished) return; // after summary.json nothing more is written
    ++s.frames_seen;
    if (s.frames_saved >= s.frame_limit) return;
    auto pixels = ffcap::read_rgba8(ctx.binding);
    if (!pixels) {
        const std::string what = "context " + std::to_string(ctx.number) + ": " + pixels.error().message;
        if (ctx.errors_said.insert(what).second)
            s.errors.push_back(what); // summary.json only: not a layer fault
        return;
    }
    const int n = s.frames_saved + 1;
    char file[32], calls_file[32];
    std::snprintf(file, sizeof file, "frame-%04d.rgba", n);
    std::snprintf(calls_file, sizeof calls_file, "frame-%04d.calls", n);
    std::string calls = stream_text(ctx);
    if (!calls.empty() && s.calls_bytes + calls.size() > kCallsBudget) {
        drop_stream(ctx); // its later frames' files would be larger still
        calls.clear();
    }
    s.calls_bytes += calls.size();
    std::string error;
    if ((!calls.empty() && !write_file(path_in(s, calls_file), calls.data(), calls.size(), error)) ||
        !write_file(path_in(s, file), pixels->data(), pixels->size(), error)) {
        problem(s, error + ": error: cannot write the frame; recording nothing more");
        s.enabled = false;
        return;
    }
    s.frames_saved = n;
    if (s.frames_saved >= s.frame_limit) drop_stream(ctx); // no later frame of it is saved
    Json line;
    line["frame"] = n;
    line["event"] = event;
    line["context"] = ctx.number;
    line["width"] = ctx.binding.width;
    line["height"] = ctx.binding.height;
    line["file"] = file;
    if (calls.empty())
        line["calls"] = nullptr;
    else
        line["calls"] = calls_file;
    Json names = Json::array();
    for (int i : untraced)
        names.push_back(ffcap_names[i]); // sorted: the names' order is LC_ALL=C's
    line["untraced"] = std::move(names);
    const std::string text = line.dump() + "\n";
    // One write to an O_APPEND file: the line is whole in frames.jsonl before the program goes on.
    if (write(s.jsonl, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
        problem(s,
                path_in(s, "frames.jsonl") + ": error: " + std::strerror(errno) + "; recording nothing more");
        s.enabled = false;
    }
}

void write_summary(State& s) {
    if (s.dir.empty() || (!s.enabled && !s.owner)) return;
    const std::string owner = path_in(s, kOwnerFile);
    if (!s.owner && access(owner.c_str(), F_OK) == 0) return; // another process recorded here
    if (!s.owner) {
        // No process made a context: the folder still gets an empty frames.jsonl and a summary.
        const std::string jsonl = path_in(s, "frames.jsonl");
        if (access(jsonl.c_str(), F_OK) != 0) {
            std::string error;
            if (!write_file(jsonl, "", 0, error)) problem(s, error + ": error: cannot write frames.jsonl");
        }
    }
    Json summary;
    summary["frames_saved"] = s.frames_saved;
    summary["frames_seen"] = s.frames_seen;
    summary["contexts"] = s.contexts;
    summary["errors"] = s.errors;
    const std::string text = summary.dump() + "\n";
    std::string error;
    if (!write_file(path_in(s, "summary.json"), text.data(), text.size(), error))
        say(error + ": error: cannot write summary.json");
}

// At exit: the frame of the context current on the exiting thread, then summary.json. Runs once, from the
// atexit handler registered at the first OSMesaMakeCurrent (so before Mesa's own exit handlers, registered
// earlier, tear its threads down) or else from the layer's destructor.
void finish_process() {
    State& s = state();
    std::lock_guard lock(s.mutex);
    if (s.finished) return;
    Context* ctx = find(s, t_current);
    harvest(ctx);
    if (ctx != nullptr) end_frame(s, *ctx, "exit", true);
    s.finished = true;
    write_summary(s);
    if (s.jsonl >= 0) close(s.jsonl);
    s.jsonl = -1;
}

__attribute__((destructor)) void at_unload() {
    finish_process();
}

// What a context has of the call stream header's buffers (docs/calls.md: 24 depth and 8 stencil bits).
struct Buffers {
    bool streamable = false; // OSMESA_RGBA, known buffers, no objects shared with another context
    bool no_depth = false, no_stencil = false;
};

// OSMesaCreateContextExt's buffers as Mesa 22.3 makes them (docs/mesa-facts.md,
// "OSMesaCreateContextAttribs"): depth and stencil asked for give Z24S8 whatever the numbers; depth alone 24
// bits from 24 up, 16 bits from 16 to 23 (which no stream's frame has), none below 16; stencil alone 8 bits.
// The accumulation buffer only matters to glAccum, which is never recorded.
Buffers ext_buffers(GLenum format, GLint depth, GLint stencil, OSMesaContext sharelist) {
    Buffers b;
    const bool depth16 = stencil <= 0 && depth >= 16 && depth < 24;
    b.streamable = format == OSMESA_RGBA && sharelist == nullptr && !depth16;
    b.no_depth = depth <= 0 || (stencil <= 0 && depth < 16);
    b.no_stencil = stencil <= 0;
    return b;
}

OSMesaContext created(OSMesaContext handle, GLenum format, Buffers buffers) {
    if (handle == nullptr) return handle;
    State& s = state();
    std::lock_guard lock(s.mutex);
    claim(s);
    auto& slot = s.by_handle[handle]; // a handle Mesa hands out again after a destroy is a new context
    slot = std::make_unique<Context>();
    Context& ctx = *slot;
    ctx.number = ++s.contexts;
    ctx.format = format;
    ctx.binding.format = format;
    if (s.enabled && buffers.streamable)
        ctx.recorder = std::make_unique<ffc::calls::Recorder>(ffc::calls::Header{});
    ctx.no_depth = buffers.no_depth;
    ctx.no_stencil = buffers.no_stencil;
    return handle;
}

GLenum attribs_format(const int* attribs) {
    GLenum format = OSMESA_RGBA; // OSMesaCreateContextAttribs' default (docs/mesa-facts.md)
    for (const int* a = attribs; a != nullptr && a[0] != 0; a += 2)
        if (a[0] == OSMESA_FORMAT) format = static_cast<GLenum>(a[1]);
    return format;
}

// The functions the layer wraps, by name, for OSMesaGetProcAddress.
OSMESAproc wrapped(std::string_view name);

} // namespace

FFCAP_EXPORT OSMesaContext OSMesaCreateContext(GLenum format, OSMesaContext sharelist) {
    if (Nested::inside())
        return real<OSMesaContext (*)(GLenum, OSMesaContext)>(nm::k_OSMesaCreateContext)(format, sharelist);
    const Nested nested;
    // Its buffers are Mesa's choice (not the stream header's stated 24/8): no stream.
    return created(
        real<OSMesaContext (*)(GLenum, OSMesaContext)>(nm::k_OSMesaCreateContext)(format, sharelist), format,
        Buffers{});
}

FFCAP_EXPORT OSMesaContext OSMesaCreateContextExt(GLenum format, GLint depth_bits, GLint stencil_bits,
                                                  GLint accum_bits, OSMesaContext sharelist) {
    using Fn = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
    if (Nested::inside())
        return real<Fn>(nm::k_OSMesaCreateContextExt)(format, depth_bits, stencil_bits, accum_bits,
                                                      sharelist);
    const Nested nested;
    return created(
        real<Fn>(nm::k_OSMesaCreateContextExt)(format, depth_bits, stencil_bits, accum_bits, sharelist),
        format, ext_buffers(format, depth_bits, stencil_bits, sharelist));
}

FFCAP_EXPORT OSMesaContext OSMesaCreateContextAttribs(const int* attribs, OSMesaContext sharelist) {
    using Fn = OSMesaContext (*)(const int*, OSMesaContext);
    if (Nested::inside()) return real<Fn>(nm::k_OSMesaCreateContextAttribs)(attribs, sharelist);
    const Nested nested;
    return created(real<Fn>(nm::k_OSMesaCreateContextAttribs)(attribs, sharelist), attribs_format(attribs),
                   Buffers{});
}

FFCAP_EXPORT GLboolean OSMesaMakeCurrent(OSMesaContext handle, void* buffer, GLenum type, GLsizei width,
                                         GLsizei height) {
    using Fn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
    if (Nested::inside()) return real<Fn>(nm::k_OSMesaMakeCurrent)(handle, buffer, type, width, height);
    const Nested nested;
    State& s = state();
    std::unique_lock lock(s.mutex);
    if (Context* old = find(s, t_current)) {
        harvest(old);
        const ffcap::Binding& b = old->binding;
        const bool switches = handle != t_current || buffer != b.buffer || type != b.type ||
                              width != b.width || height != b.height;
        if (switches) end_frame(s, *old, "OSMesaMakeCurrent", true);
    } else {
        harvest(nullptr);
    }
    const GLboolean ok = real<Fn>(nm::k_OSMesaMakeCurrent)(handle, buffer, type, width, height);
    harvest(nullptr); // what the library called of its own exports while binding is not the program's
    if (ok) {
        t_current = handle;
        t_context = find(s, handle);
        if (Context* ctx = t_context) {
            ctx->binding.buffer = buffer;
            ctx->binding.type = type;
            ctx->binding.width = width;
            ctx->binding.height = height;
            // A stream's frame is one buffer of GL_UNSIGNED_BYTE from GL's initial state: the first binding
            // sets the viewport, so every binding must have its size.
            if (ctx->stream_width == 0) {
                ctx->stream_width = width;
                ctx->stream_height = height;
                // The first binding sets the viewport and the scissor box to the buffer (Mesa's first
                // _mesa_make_current; GL 1.x, "Controlling the Viewport"): the stream states them, since
                // whoever executes it may have bound its context before.
                if (ctx->recorder != nullptr) {
                    const ffc::calls::Recorder::Current current(*ctx->recorder);
                    ctx->recorder->gl().Viewport(0, 0, width, height);
                    ctx->recorder->gl().Scissor(0, 0, width, height);
                }
            }
            if (type != GL_UNSIGNED_BYTE || width != ctx->stream_width || height != ctx->stream_height ||
                width > 4096 || height > 4096)
                drop_stream(*ctx);
        }
        if (handle != nullptr && s.enabled && !s.exit_handler) {
            s.exit_handler = true;
            std::atexit(finish_process);
        }
    }
    return ok;
}

FFCAP_EXPORT void OSMesaDestroyContext(OSMesaContext handle) {
    if (Nested::inside()) return real<void (*)(OSMesaContext)>(nm::k_OSMesaDestroyContext)(handle);
    const Nested nested;
    State& s = state();
    {
        std::lock_guard lock(s.mutex);
        if (handle != nullptr && handle == t_current) {
            if (Context* ctx = find(s, handle)) {
                harvest(ctx);
                end_frame(s, *ctx, "OSMesaDestroyContext", true);
            }
            t_current = nullptr; // Mesa unbinds a current context it destroys
            t_context = nullptr;
        }
        if (auto it = s.by_handle.find(handle); it != s.by_handle.end()) {
            drop_stream(*it->second);
            s.retired.push_back(std::move(it->second));
            s.by_handle.erase(it);
        }
    }
    real<void (*)(OSMesaContext)>(nm::k_OSMesaDestroyContext)(handle);
}

FFCAP_EXPORT void OSMesaPixelStore(GLint pname, GLint value) {
    real<void (*)(GLint, GLint)>(nm::k_OSMesaPixelStore)(pname, value);
    if (Nested::inside()) return;
    State& s = state();
    std::lock_guard lock(s.mutex);
    Context* ctx = find(s, t_current);
    if (ctx == nullptr) return;
    // As Mesa takes them: a negative row length is refused, any Y_UP value other than 0 means bottom-up.
    if (pname == OSMESA_ROW_LENGTH && value >= 0)
        ctx->binding.row_length = value;
    else if (pname == OSMESA_Y_UP)
        ctx->binding.y_up = value != 0;
}

FFCAP_EXPORT OSMESAproc OSMesaGetProcAddress(const char* name) {
    if (name != nullptr) {
        // The layer's own function for every name it exports, so calls through the pointer are seen too.
        const char* const* end = ffcap_names + nm::kCount;
        const char* const* it = std::lower_bound(
            ffcap_names, end, name, [](const char* a, const char* b) { return std::strcmp(a, b) < 0; });
        if (it != end && std::strcmp(*it, name) == 0) {
            const auto i = it - ffcap_names;
            // Only where the next library has it: GetProcAddress' null for a name it lacks stays null.
            if (ffcap_next[i] == reinterpret_cast<void*>(&ffcap_missing)) return nullptr;
            if (ffcap_self[i] != nullptr) return reinterpret_cast<OSMESAproc>(ffcap_self[i]);
            return wrapped(name);
        }
    }
    return real<OSMESAproc (*)(const char*)>(nm::k_OSMesaGetProcAddress)(name);
}

FFCAP_EXPORT void glFinish() {
    real<void (*)()>(nm::k_glFinish)();
    if (Nested::inside()) return;
    const Nested nested;
    State& s = state();
    std::lock_guard lock(s.mutex);
    Context* ctx = find(s, t_current);
    harvest(ctx); // before the stream takes the glFinish: a call not recorded ends the stream first
    record_finish(ctx);
    if (ctx != nullptr) end_frame(s, *ctx, "glFinish", false);
}

FFCAP_EXPORT void glFlush() {
    real<void (*)()>(nm::k_glFlush)();
    if (Nested::inside()) return;
    const Nested nested;
    State& s = state();
    std::lock_guard lock(s.mutex);
    Context* ctx = find(s, t_current);
    harvest(ctx);
    record_finish(ctx);
    if (ctx != nullptr) end_frame(s, *ctx, "glFlush", false);
}

namespace {
// glVertex2i's integers become floats exactly only up to 2^24.
bool exact_int(GLint v) {
    return v >= -(1 << 24) && v <= (1 << 24);
}
// A double rounded to float, as Mesa's double entry points round it.
GLfloat f(GLdouble v) {
    return static_cast<GLfloat>(v);
}
std::array<GLfloat, 16> floats16(const GLdouble* m) {
    std::array<GLfloat, 16> out{};
    for (int i = 0; i < 16; ++i)
        out[static_cast<std::size_t>(i)] = static_cast<GLfloat>(m[i]);
    return out;
}
// A call that cannot be recorded without changing a value ends the stream of the context current on this
// thread.
void not_recorded() {
    if (t_context != nullptr) drop_stream(*t_context);
}
// glRect as Mesa 22.3 draws it (shim/api/src/gl_variants.cpp models the same): glBegin(GL_QUADS), the corners
// (x1,y1) (x2,y1) (x2,y2) (x1,y2) by glVertex2f, glEnd. Between glBegin and glEnd Mesa raises GL_INVALID_OPERATION
// and draws nothing, which those calls would not do: not recorded there.
void record_rect(const ffc::GlTable& t, GLfloat x1, GLfloat y1, GLfloat x2, GLfloat y2) {
    if (t_context != nullptr && t_context->recorder != nullptr) {
        const auto& calls = t_context->recorder->stream().calls;
        for (auto it = calls.rbegin(); it != calls.rend(); ++it) {
            if (it->id == ffc::calls::CallId::End) break;
            if (it->id == ffc::calls::CallId::Begin) return not_recorded();
        }
    }
    t.Begin(GL_QUADS);
    t.Vertex3f(x1, y1, 0.0f);
    t.Vertex3f(x2, y1, 0.0f);
    t.Vertex3f(x2, y2, 0.0f);
    t.Vertex3f(x1, y2, 0.0f);
    t.End();
}
// Issue 19: the stream's texel counts assume the initial unpack row length and skips (docs/calls.md): a
// glPixelStorei that sets any unpack state but the alignment to other than 0 ends the stream. The pack state
// changes no pixel drawn (the executor puts it back).
void record_pixel_store(const ffc::GlTable& t, GLenum pname, GLint value) {
    const bool pack = pname >= GL_PACK_SWAP_BYTES && pname <= GL_PACK_ALIGNMENT;
    if (pname == GL_UNPACK_ALIGNMENT || pack || value == 0) return t.PixelStorei(pname, value);
    not_recorded();
}
// Issue 19: texels the stream holds: none, or GL_UNSIGNED_BYTE ones of at most kMaxTexelBytes.
bool record_texels(GLsizei w, GLsizei h, GLenum format, GLenum type, const GLvoid* pixels) {
    return pixels == nullptr ||
           (type == GL_UNSIGNED_BYTE && ffc::calls::texel_bytes(w, h, format, 8) <= ffc::calls::kMaxTexelBytes);
}
} // namespace

// Issue 19: glGenTextures is recorded after the library's call, with the names it gave the program (which the
// program's glBindTexture then uses; the executor maps them to the names its GL gives).
FFCAP_EXPORT void glGenTextures(GLsizei n, GLuint* textures) {
    ffcap_called[nm::k_glGenTextures] = 1;
    real<void (*)(GLsizei, GLuint*)>(nm::k_glGenTextures)(n, textures);
    Context* ctx = t_context;
    if (ctx == nullptr || ctx->recorder == nullptr || Nested::inside()) return;
    if (n > ffc::calls::kMaxTextureNames) return drop_stream(*ctx);
    ffc::calls::Call call;
    call.id = ffc::calls::CallId::GenTextures;
    std::vector<std::int64_t> names;
    for (GLsizei k = 0; k < n && textures != nullptr; ++k) names.push_back(textures[k]);
    call.args = {std::int64_t{n}, std::move(names)};
    ctx->recorder->append(std::move(call));
}

// The recorded calls (traced_calls.h): marked as a trampoline marks its name, appended to the current
// context's stream while it has one, then forwarded. No lock: a context is current on one thread at a time.
#define FFCAP_DEFINE_TRACED(name, params, args, record)                                                      \
    FFCAP_EXPORT void name params {                                                                          \
        using Fn = void(*) params;                                                                           \
        ffcap_called[nm::k_##name] = 1;                                                                      \
        if (Context* ctx = t_context; ctx != nullptr && ctx->recorder != nullptr && !Nested::inside()) {     \
            {                                                                                                \
                const ffc::calls::Recorder::Current current(*ctx->recorder);                                 \
                [[maybe_unused]] const ffc::GlTable& t = ctx->recorder->gl();                                \
                record;                                                                                      \
            }                                                                                                \
            if (ctx->recorder != nullptr && ctx->recorder->stream().calls.size() > kMaxStreamCalls)          \
                drop_stream(*ctx);                                                                           \
        }                                                                                                    \
        real<Fn>(nm::k_##name) args;                                                                         \
    }
FFCAP_TRACED_CALLS(FFCAP_DEFINE_TRACED)
#undef FFCAP_DEFINE_TRACED

namespace {
OSMESAproc wrapped(std::string_view name) {
    if (name == "OSMesaCreateContext") return reinterpret_cast<OSMESAproc>(&OSMesaCreateContext);
    if (name == "OSMesaCreateContextExt") return reinterpret_cast<OSMESAproc>(&OSMesaCreateContextExt);
    if (name == "OSMesaCreateContextAttribs")
        return reinterpret_cast<OSMESAproc>(&OSMesaCreateContextAttribs);
    if (name == "OSMesaMakeCurrent") return reinterpret_cast<OSMESAproc>(&OSMesaMakeCurrent);
    if (name == "OSMesaDestroyContext") return reinterpret_cast<OSMESAproc>(&OSMesaDestroyContext);
    if (name == "OSMesaPixelStore") return reinterpret_cast<OSMESAproc>(&OSMesaPixelStore);
    if (name == "OSMesaGetProcAddress") return reinterpret_cast<OSMESAproc>(&OSMesaGetProcAddress);
    if (name == "glFinish") return reinterpret_cast<OSMESAproc>(&glFinish);
    if (name == "glFlush") return reinterpret_cast<OSMESAproc>(&glFlush);
    if (name == "glGenTextures") return reinterpret_cast<OSMESAproc>(&glGenTextures);
#define FFCAP_PROC(fn, params, args, record)                                                                 \
    if (name == #fn) return reinterpret_cast<OSMESAproc>(&fn);
    FFCAP_TRACED_CALLS(FFCAP_PROC)
#undef FFCAP_PROC
    return nullptr;
}
} // namespace
