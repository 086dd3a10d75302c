// The capture layer (docs/capture.md): preloaded ahead of an OSMesa-ABI library, it forwards every OSMesa* and gl*
// call to the next definition and saves the frames a program draws. The names it does not look at are the
// generated trampolines (trampolines.S); the ones it must see are wrapped here with their real signatures.
#include "pixels.h"
#include "trampolines.h"

#include "ffconform/calls.h"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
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

// Per name: a call that changes no pixel (a query), so it leaves the buffer clean; and a gl* name the call-stream
// format (docs/calls.md) does not hold, listed in a frame's "untraced".
struct NameClass {
    bool query = false;
    bool untraced = false;
};
NameClass g_class[nm::kCount];

bool is_query(std::string_view name) {
    // glGet*, glIs*, glAre*Resident and readback change nothing drawn; glRenderMode's return is a query and its
    // mode draws nothing into the buffer by itself. glFinish and glFlush end frames (wrapped, never marked).
    return name.starts_with("glGet") || name.starts_with("glIs") || name.starts_with("glAre") ||
           name == "glReadPixels" || name == "glReadnPixels" || name == "glReadnPixelsARB" ||
           name == "glRenderMode" || name == "glFinish" || name == "glFlush";
}

template <class F> F real(int index) { return reinterpret_cast<F>(ffcap_next[index]); }

// Resolved once, when the layer is loaded, before the program's own code runs: every name's next definition.
__attribute__((constructor(101))) void resolve_next() {
    for (int i = 0; i < nm::kCount; ++i) {
        void* next = dlsym(RTLD_NEXT, ffcap_names[i]);
        ffcap_next[i] = next != nullptr ? next : reinterpret_cast<void*>(&ffcap_missing);
        const std::string_view name = ffcap_names[i];
        g_class[i].query = is_query(name);
        g_class[i].untraced = name.starts_with("gl") && !g_class[i].query && ffc::calls::find_call(name) == nullptr;
    }
}

struct Context {
    int number = 0;            // 1-based, in creation order
    GLenum format = OSMESA_RGBA;
    ffcap::Binding binding;    // the buffer of its last OSMesaMakeCurrent, and its OSMesaPixelStore settings
    bool dirty = false;        // drawn or cleared into since its last frame
    std::set<int> untraced;    // name indices called since its last frame
    std::set<std::string> errors_said; // errors already in summary.json for this context
};

struct State {
    std::mutex mutex;
    bool enabled = false;      // FFCONFORM_CAPTURE_DIR names a folder this process may write
    bool owner = false;        // this process records into the folder (the first that made a context)
    bool claimed = false;      // the claim was tried
    std::string dir;
    long frame_limit = kDefaultFrameLimit;
    int frames_saved = 0, frames_seen = 0, contexts = 0;
    std::vector<std::string> errors;
    std::map<OSMesaContext, Context> by_handle;
    int jsonl = -1;            // frames.jsonl, O_APPEND
    bool finished = false;
    bool exit_handler = false;
};

State& state() {
    static State* s = new State; // never destroyed: calls may come during and after exit
    return *s;
}

thread_local OSMesaContext t_current = nullptr;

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

std::string path_in(const State& s, const std::string& name) { return s.dir + "/" + name; }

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
        const char* why = stat(dir, &st) != 0 ? std::strerror(errno) : !S_ISDIR(st.st_mode) ? "not a folder"
                                                                                           : std::strerror(EACCES);
        say(std::string("FFCONFORM_CAPTURE_DIR: error: \"") + dir + "\" is not a folder this process can write (" +
            why + "); give an existing, writable folder. Recording nothing");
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

bool alive(pid_t pid) { return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM); }

// The first process that makes a context records into the folder; one whose parent (or an earlier process still
// running) owns it only forwards, so a shell that runs the program does not overwrite its frames.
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
    }
}

Context* find(State& s, OSMesaContext handle) {
    const auto it = s.by_handle.find(handle);
    return it == s.by_handle.end() ? nullptr : &it->second;
}

// Ends the context's frame if anything was drawn since its last one. `finish`: the frame may not be in the buffer
// yet (Mesa copies it there at glFlush/glFinish; docs/mesa-facts.md, "OSMesa"), so glFinish it first; the context
// is still current on this thread.
void end_frame(State& s, Context& ctx, const char* event, bool finish) {
    if (!ctx.dirty) return;
    if (finish) real<void (*)()>(nm::k_glFinish)();
    ctx.dirty = false;
    std::set<int> untraced;
    untraced.swap(ctx.untraced);
    if (!s.enabled) return;
    ++s.frames_seen;
    if (s.frames_saved >= s.frame_limit) return;
    auto pixels = ffcap::read_rgba8(ctx.binding);
    if (!pixels) {
        const std::string what = "context " + std::to_string(ctx.number) + ": " + pixels.error().message;
        if (ctx.errors_said.insert(what).second) s.errors.push_back(what); // summary.json only: not a layer fault
        return;
    }
    const int n = s.frames_saved + 1;
    char file[32];
    std::snprintf(file, sizeof file, "frame-%04d.rgba", n);
    std::string error;
    if (!write_file(path_in(s, file), pixels->data(), pixels->size(), error)) {
        problem(s, error + ": error: cannot write the frame; recording nothing more");
        s.enabled = false;
        return;
    }
    s.frames_saved = n;
    Json line;
    line["frame"] = n;
    line["event"] = event;
    line["context"] = ctx.number;
    line["width"] = ctx.binding.width;
    line["height"] = ctx.binding.height;
    line["file"] = file;
    line["calls"] = nullptr;
    Json names = Json::array();
    for (int i : untraced) names.push_back(ffcap_names[i]); // sorted: the names' order is LC_ALL=C's
    line["untraced"] = std::move(names);
    const std::string text = line.dump() + "\n";
    // One write to an O_APPEND file: the line is whole in frames.jsonl before the program goes on.
    if (write(s.jsonl, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
        problem(s, path_in(s, "frames.jsonl") + ": error: " + std::strerror(errno) + "; recording nothing more");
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

// At exit: the frame of the context current on the exiting thread, then summary.json. Runs once, from the atexit
// handler registered at the first OSMesaMakeCurrent (so before Mesa's own exit handlers, registered earlier, tear
// its threads down) or else from the layer's destructor.
void finish_process() {
    State& s = state();
    std::lock_guard lock(s.mutex);
    if (s.finished) return;
    s.finished = true;
    Context* ctx = find(s, t_current);
    harvest(ctx);
    if (ctx != nullptr) end_frame(s, *ctx, "exit", true);
    write_summary(s);
    if (s.jsonl >= 0) close(s.jsonl);
    s.jsonl = -1;
}

__attribute__((destructor)) void at_unload() { finish_process(); }

OSMesaContext created(OSMesaContext handle, GLenum format) {
    if (handle == nullptr) return handle;
    State& s = state();
    std::lock_guard lock(s.mutex);
    claim(s);
    Context& ctx = s.by_handle[handle]; // a handle Mesa hands out again after a destroy is a new context
    ctx = Context{};
    ctx.number = ++s.contexts;
    ctx.format = format;
    ctx.binding.format = format;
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
    if (Nested::inside()) return real<OSMesaContext (*)(GLenum, OSMesaContext)>(nm::k_OSMesaCreateContext)(format, sharelist);
    const Nested nested;
    return created(real<OSMesaContext (*)(GLenum, OSMesaContext)>(nm::k_OSMesaCreateContext)(format, sharelist),
                   format);
}

FFCAP_EXPORT OSMesaContext OSMesaCreateContextExt(GLenum format, GLint depth_bits, GLint stencil_bits,
                                                  GLint accum_bits, OSMesaContext sharelist) {
    using Fn = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
    if (Nested::inside()) return real<Fn>(nm::k_OSMesaCreateContextExt)(format, depth_bits, stencil_bits, accum_bits, sharelist);
    const Nested nested;
    return created(real<Fn>(nm::k_OSMesaCreateContextExt)(format, depth_bits, stencil_bits, accum_bits, sharelist),
                   format);
}

FFCAP_EXPORT OSMesaContext OSMesaCreateContextAttribs(const int* attribs, OSMesaContext sharelist) {
    using Fn = OSMesaContext (*)(const int*, OSMesaContext);
    if (Nested::inside()) return real<Fn>(nm::k_OSMesaCreateContextAttribs)(attribs, sharelist);
    const Nested nested;
    return created(real<Fn>(nm::k_OSMesaCreateContextAttribs)(attribs, sharelist), attribs_format(attribs));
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
        const bool switches = handle != t_current || buffer != b.buffer || type != b.type || width != b.width ||
                              height != b.height;
        if (switches) end_frame(s, *old, "OSMesaMakeCurrent", true);
    } else {
        harvest(nullptr);
    }
    const GLboolean ok = real<Fn>(nm::k_OSMesaMakeCurrent)(handle, buffer, type, width, height);
    harvest(nullptr); // what the library called of its own exports while binding is not the program's
    if (ok) {
        t_current = handle;
        if (Context* ctx = find(s, handle)) {
            ctx->binding.buffer = buffer;
            ctx->binding.type = type;
            ctx->binding.width = width;
            ctx->binding.height = height;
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
        }
        s.by_handle.erase(handle);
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
    if (pname == OSMESA_ROW_LENGTH && value >= 0) ctx->binding.row_length = value;
    else if (pname == OSMESA_Y_UP) ctx->binding.y_up = value != 0;
}

FFCAP_EXPORT OSMESAproc OSMesaGetProcAddress(const char* name) {
    if (name != nullptr) {
        // The layer's own function for every name it exports, so calls through the pointer are seen too.
        const char* const* end = ffcap_names + nm::kCount;
        const char* const* it =
            std::lower_bound(ffcap_names, end, name, [](const char* a, const char* b) { return std::strcmp(a, b) < 0; });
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
    harvest(ctx);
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
    if (ctx != nullptr) end_frame(s, *ctx, "glFlush", false);
}

namespace {
OSMESAproc wrapped(std::string_view name) {
    if (name == "OSMesaCreateContext") return reinterpret_cast<OSMESAproc>(&OSMesaCreateContext);
    if (name == "OSMesaCreateContextExt") return reinterpret_cast<OSMESAproc>(&OSMesaCreateContextExt);
    if (name == "OSMesaCreateContextAttribs") return reinterpret_cast<OSMESAproc>(&OSMesaCreateContextAttribs);
    if (name == "OSMesaMakeCurrent") return reinterpret_cast<OSMESAproc>(&OSMesaMakeCurrent);
    if (name == "OSMesaDestroyContext") return reinterpret_cast<OSMESAproc>(&OSMesaDestroyContext);
    if (name == "OSMesaPixelStore") return reinterpret_cast<OSMESAproc>(&OSMesaPixelStore);
    if (name == "OSMesaGetProcAddress") return reinterpret_cast<OSMESAproc>(&OSMesaGetProcAddress);
    if (name == "glFinish") return reinterpret_cast<OSMESAproc>(&glFinish);
    if (name == "glFlush") return reinterpret_cast<OSMESAproc>(&glFlush);
    return nullptr;
}
} // namespace
