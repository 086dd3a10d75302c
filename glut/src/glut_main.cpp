// The headless GLUT's windows, callbacks, queries and main loop (docs/glut.md). A window is an OSMesa context
// and an RGBA8 buffer of the window's size; nothing opens a display, sleeps or reads the wall clock, so two
// runs of one program (on Mesa and on the drop-in) make the same calls in the same order.
#include "glut_events.h"
#include "glut_internal.h"

#include <GL/glu.h>
#include <dlfcn.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace ffglut {
namespace {

struct Callbacks {
    void (*display)() = nullptr;
    void (*reshape)(int, int) = nullptr;
    void (*keyboard)(unsigned char, int, int) = nullptr;
    void (*keyboard_up)(unsigned char, int, int) = nullptr;
    void (*special)(int, int, int) = nullptr;
    void (*special_up)(int, int, int) = nullptr;
    void (*mouse)(int, int, int, int) = nullptr;
    void (*mouse_wheel)(int, int, int, int) = nullptr;
    void (*motion)(int, int) = nullptr;
    void (*passive)(int, int) = nullptr;
    void (*entry)(int) = nullptr;
    void (*visibility)(int) = nullptr;
    void (*window_status)(int) = nullptr;
    void (*position)(int, int) = nullptr;
    void (*close)() = nullptr;
    void (*overlay_display)() = nullptr;
};

struct Window {
    int id = 0;
    bool alive = false;
    std::string title;
    int x = 0, y = 0, width = 300, height = 300;
    unsigned mode = 0;
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer; // RGBA8, the bottom row first (OSMesa's default)
    Callbacks cb;
    bool mapped = false;   // the first pass has called reshape and the visibility callbacks
    bool redisplay = true; // GLUT posts the first display of a new window
    bool reshape_pending = false;
    int requested_width = 0, requested_height = 0;
    int cursor = GLUT_CURSOR_INHERIT;
    bool full_screen = false;
    void* user_data = nullptr;
    int menu_of_button[3] = {0, 0, 0}; // glutAttachMenu: the menu each of left, middle, right opens
};

struct Timer {
    long long due_ms;
    unsigned long long order; // registration order breaks ties, so timers due together fire as registered
    void (*func)(int);
    int value;
};

struct MenuItem {
    std::string label;
    int value = 0;        // what the callback gets, or the submenu's id
    bool submenu = false; // glutAddSubMenu, glutChangeToSubMenu
};

struct Menu {
    int id = 0;
    void (*func)(int) = nullptr;
    std::vector<MenuItem> items;
    void* user_data = nullptr;
    bool alive = true;
};

struct State {
    bool initialized = false;
    int init_x = -1, init_y = -1, init_width = 300, init_height = 300;
    unsigned init_mode = GLUT_RGBA | GLUT_SINGLE;
    std::vector<Window> windows;   // index id - 1; destroyed windows stay, not alive
    int current = 0;               // current window id, 0 for none
    OSMesaContext bound = nullptr; // what this library last made current
    void (*idle)() = nullptr;
    std::vector<Timer> timers;
    unsigned long long timer_order = 0;
    std::vector<Menu> menus;
    int current_menu = 0;
    int modifiers = 0; // valid while an input callback runs
    int pointer_x = 0, pointer_y = 0;
    long long pass = 0; // main-loop passes so far; the virtual clock is pass * frame_ms
    long long passes_since_frame = 0;
    int frames = 0; // frames ended (glutSwapBuffers, or a single-buffered display's return)
    int frame_limit = 1;
    int frame_ms = 16;
    std::string dump_dir;
    std::string events_path;
    std::vector<Event> events;
    size_t next_event = 0;
    bool leave = false;
    int action_on_close = GLUT_ACTION_EXIT;
    bool ignore_key_repeat = false;
    bool in_loop = false;
};

State& st() {
    static State s;
    return s;
}

// glutInit's parsing of an environment variable that must be a whole number in [min, max].
int env_int(const char* name, int fallback, int min, int max) {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') return fallback;
    char* end = nullptr;
    errno = 0;
    long n = std::strtol(v, &end, 10);
    if (*end != '\0' || errno != 0 || n < min || n > max)
        fatal(2, std::string(name) + ": error: \"" + v + "\" is not a whole number from " +
                     std::to_string(min) + " to " + std::to_string(max));
    return static_cast<int>(n);
}

void read_environment() {
    State& s = st();
    s.frame_limit = env_int("FFCONFORM_GLUT_FRAMES", 1, 1, 1000000);
    s.frame_ms = env_int("FFCONFORM_GLUT_FRAME_MS", 16, 1, 1000000);
    if (const char* d = std::getenv("FFCONFORM_GLUT_DUMP_DIR"); d != nullptr && *d != '\0') s.dump_dir = d;
    if (const char* path = std::getenv("FFCONFORM_GLUT_EVENTS"); path != nullptr && *path != '\0') {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            fatal(2, std::string(path) +
                         ": error: cannot read the event file named by FFCONFORM_GLUT_EVENTS (" +
                         std::strerror(errno) + "); give an existing file, or leave the variable unset");
        std::ostringstream text;
        text << in.rdbuf();
        std::string error;
        if (!parse_events(path, text.str(), s.events, error)) fatal(2, error);
        s.events_path = path;
    }
}

Window* window(int id) {
    State& s = st();
    if (id < 1 || id > static_cast<int>(s.windows.size()) || !s.windows[id - 1].alive) return nullptr;
    return &s.windows[id - 1];
}

Window& current(const char* function) {
    Window* w = window(st().current);
    if (w == nullptr)
        fatal(1,
              std::string(function) + ": error: called with no current window; call glutCreateWindow first");
    return *w;
}

void bind(Window& w) {
    State& s = st();
    s.current = w.id;
    if (s.bound == w.context) return;
    if (!OSMesaMakeCurrent(w.context, w.buffer.data(), GL_UNSIGNED_BYTE, w.width, w.height))
        fatal(1, "OSMesaMakeCurrent: error: failed for window " + std::to_string(w.id) + " (" +
                     std::to_string(w.width) + "x" + std::to_string(w.height) + ")");
    s.bound = w.context;
}

// A new size: a new buffer, bound again, so the context's drawable follows. The old buffer lives until the
// new one is bound: a capture layer ends the frame at that OSMesaMakeCurrent by reading the buffer bound
// before.
void resize(Window& w, int width, int height) {
    std::vector<unsigned char> old(static_cast<size_t>(width) * height * 4, 0);
    w.buffer.swap(old);
    w.width = width;
    w.height = height;
    State& s = st();
    if (s.bound == w.context) s.bound = nullptr; // the buffer moved: bind again
    int keep = s.current;
    bind(w);
    s.current = keep;
}

void call_reshape(Window& w) {
    bind(w);
    if (w.cb.reshape != nullptr)
        w.cb.reshape(w.width, w.height);
    else
        glViewport(0, 0, w.width, w.height); // GLUT's default reshape
}

void write_dump(const Window& w) {
    State& s = st();
    char name[32];
    std::snprintf(name, sizeof name, "frame-%04d.ppm", s.frames);
    std::string path = s.dump_dir + "/" + name;
    std::string tmp = path + ".tmp";
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr)
        fatal(2, s.dump_dir + ": error: cannot write " + name + " (" + std::strerror(errno) +
                     "); FFCONFORM_GLUT_DUMP_DIR must name an existing, writable folder");
    std::fprintf(f, "P6\n%d %d\n255\n", w.width, w.height);
    std::vector<unsigned char> row(static_cast<size_t>(w.width) * 3);
    for (int y = w.height - 1; y >= 0; --y) { // PPM is top row first, the buffer bottom row first
        const unsigned char* src = w.buffer.data() + static_cast<size_t>(y) * w.width * 4;
        for (int x = 0; x < w.width; ++x)
            std::memcpy(&row[static_cast<size_t>(x) * 3], src + x * 4, 3);
        std::fwrite(row.data(), 1, row.size(), f);
    }
    bool ok = std::fflush(f) == 0;
    ok = std::fclose(f) == 0 && ok;
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0)
        fatal(2, path + ": error: cannot write the frame (" + std::strerror(errno) + ")");
}

// The end of a frame: counted, and dumped where FFCONFORM_GLUT_DUMP_DIR says.
void end_frame(Window& w) {
    State& s = st();
    ++s.frames;
    s.passes_since_frame = 0;
    if (!s.dump_dir.empty()) write_dump(w);
}

void exit_if_done() {
    State& s = st();
    if (s.frames >= s.frame_limit) std::exit(0);
}

void with_modifiers(int modifiers, int x, int y, bool has_xy) {
    State& s = st();
    s.modifiers = modifiers;
    if (has_xy) {
        s.pointer_x = x;
        s.pointer_y = y;
    }
}

void select_menu_entry(const Event& ev, const Window& w);

void deliver(const Event& ev) {
    State& s = st();
    Window* wp = window(s.current);
    if (wp == nullptr) { // the events go to the current window, or the first one alive
        for (Window& w : s.windows)
            if (w.alive) {
                wp = &w;
                break;
            }
    }
    if (wp == nullptr) return;
    Window& w = *wp;
    bind(w);
    with_modifiers(ev.modifiers, ev.x, ev.y, ev.has_xy);
    const int px = s.pointer_x, py = s.pointer_y;
    switch (ev.kind) {
    case EventKind::key:
        if (w.cb.keyboard) w.cb.keyboard(static_cast<unsigned char>(ev.code), px, py);
        break;
    case EventKind::key_up:
        if (w.cb.keyboard_up) w.cb.keyboard_up(static_cast<unsigned char>(ev.code), px, py);
        break;
    case EventKind::special:
        if (w.cb.special) w.cb.special(ev.code, px, py);
        break;
    case EventKind::special_up:
        if (w.cb.special_up) w.cb.special_up(ev.code, px, py);
        break;
    case EventKind::mouse:
        // freeglut reports the wheel as buttons 3 and 4 to the mouse callback unless a wheel callback is set.
        if (w.cb.mouse_wheel && (ev.code == 3 || ev.code == 4)) {
            if (ev.state == GLUT_DOWN) w.cb.mouse_wheel(0, ev.code == 3 ? 1 : -1, px, py);
        } else if (w.cb.mouse) {
            w.cb.mouse(ev.code, ev.state, px, py);
        }
        break;
    case EventKind::motion:
        if (w.cb.motion) w.cb.motion(px, py);
        break;
    case EventKind::passive:
        if (w.cb.passive) w.cb.passive(px, py);
        break;
    case EventKind::reshape:
        w.reshape_pending = true;
        w.requested_width = ev.x;
        w.requested_height = ev.y;
        break;
    case EventKind::entry:
        if (w.cb.entry) w.cb.entry(ev.state);
        break;
    case EventKind::close: // the window manager's close: the close callback, then exit or the window destroyed
        if (s.action_on_close == GLUT_ACTION_EXIT) {
            if (w.cb.close) w.cb.close();
            std::exit(0);
        }
        glutDestroyWindow(w.id); // calls the close callback
        if (s.action_on_close == GLUT_ACTION_GLUTMAINLOOP_RETURNS) s.leave = true;
        break;
    case EventKind::menu:
        select_menu_entry(ev, w);
        break;
    }
    s.modifiers = 0;
}

bool any_window_alive() {
    for (const Window& w : st().windows)
        if (w.alive) return true;
    return false;
}

// Whether anything could still draw: a pending redisplay or reshape, a window not yet mapped, an idle
// callback, a timer, or a scripted event not yet delivered.
bool work_left() {
    State& s = st();
    if (s.idle != nullptr || !s.timers.empty() || s.next_event < s.events.size()) return true;
    for (const Window& w : s.windows)
        if (w.alive && (w.redisplay || w.reshape_pending || !w.mapped)) return true;
    return false;
}

// One pass of the loop, at virtual time pass * frame_ms: map new windows, the scripted events due, the due
// timers, idle, then the display of each window with a redisplay pending (in window order).
void one_pass() {
    State& s = st();
    if (!s.initialized)
        fatal(1, "glutMainLoop: error: entered before glutInit; call glutInit(&argc, argv) first");
    for (size_t i = 0; i < s.windows.size(); ++i) {
        Window& w = s.windows[i];
        if (!w.alive || w.mapped) continue;
        if (w.cb.display == nullptr)
            fatal(1, "glutMainLoop: error: no display callback was registered for window " +
                         std::to_string(w.id) + "; call glutDisplayFunc after glutCreateWindow");
        w.mapped = true;
        call_reshape(w);
        if (s.windows[i].cb.window_status) s.windows[i].cb.window_status(GLUT_FULLY_RETAINED);
        if (s.windows[i].alive && s.windows[i].cb.visibility) s.windows[i].cb.visibility(GLUT_VISIBLE);
    }
    // Events written for the next frame (or earlier); when nothing else could draw, the next ones anyway.
    bool other_work = s.idle != nullptr || !s.timers.empty();
    for (const Window& w : s.windows)
        other_work = other_work || (w.alive && (w.redisplay || w.reshape_pending));
    while (s.next_event < s.events.size() && (s.events[s.next_event].frame <= s.frames + 1 || !other_work)) {
        int frame = s.events[s.next_event].frame;
        while (s.next_event < s.events.size() && s.events[s.next_event].frame == frame)
            deliver(s.events[s.next_event++]);
        if (s.leave) return;
        other_work = true; // the rest waits for its frame
    }
    for (Window& w : s.windows)
        if (w.alive && w.reshape_pending) {
            w.reshape_pending = false;
            resize(w, w.requested_width, w.requested_height);
            call_reshape(w);
            w.redisplay = true;
        }
    const long long now = s.pass * s.frame_ms;
    std::vector<Timer> due;
    while (!s.timers.empty() && s.timers.front().due_ms <= now) {
        due.push_back(s.timers.front());
        s.timers.erase(s.timers.begin());
    }
    for (const Timer& t : due) {
        if (Window* w = window(s.current)) bind(*w);
        t.func(t.value);
    }
    if (s.idle != nullptr) {
        if (Window* w = window(s.current)) bind(*w);
        s.idle();
    }
    for (size_t i = 0; i < s.windows.size(); ++i) {
        if (!s.windows[i].alive || !s.windows[i].redisplay || !s.windows[i].mapped) continue;
        s.windows[i].redisplay = false;
        bind(s.windows[i]);
        s.windows[i].cb.display();
        if (s.windows[i].alive && !(s.windows[i].mode & GLUT_DOUBLE)) {
            if (!s.dump_dir.empty())
                glFinish(); // the buffer is complete only after a finish; a dump adds this one
            end_frame(s.windows[i]);
        }
        exit_if_done();
    }
    ++s.pass;
    if (++s.passes_since_frame > 1000000)
        fatal(
            1,
            "glutMainLoop: error: no frame was drawn in 1000000 passes of the loop (the idle callback never "
            "posts a redisplay, or the display callback of a GLUT_DOUBLE window never calls "
            "glutSwapBuffers)");
}

void add_timer(unsigned msecs, void (*func)(int), int value) {
    State& s = st();
    Timer t{s.pass * s.frame_ms + static_cast<long long>(msecs), s.timer_order++, func, value};
    auto at = std::upper_bound(s.timers.begin(), s.timers.end(), t, [](const Timer& a, const Timer& b) {
        return a.due_ms != b.due_ms ? a.due_ms < b.due_ms : a.order < b.order;
    });
    s.timers.insert(at, t);
}

// -geometry WxH+X+Y (any part may be left out), as X11's XParseGeometry reads it.
void parse_geometry(const char* g) {
    State& s = st();
    int w = 0, h = 0, x = 0, y = 0;
    char sx = 0, sy = 0;
    if (std::sscanf(g, "%dx%d%c%d%c%d", &w, &h, &sx, &x, &sy, &y) >= 2) {
        s.init_width = w;
        s.init_height = h;
        if ((sx == '+' || sx == '-') && (sy == '+' || sy == '-')) {
            s.init_x = sx == '-' ? -x : x;
            s.init_y = sy == '-' ? -y : y;
        }
    } else if (std::sscanf(g, "%c%d%c%d", &sx, &x, &sy, &y) == 4) {
        s.init_x = sx == '-' ? -x : x;
        s.init_y = sy == '-' ? -y : y;
    }
}

} // namespace

[[noreturn]] void fatal(int status, const std::string& message) {
    std::fprintf(stderr, "ffconform: %s\n", message.c_str());
    std::fflush(stderr);
    std::exit(status);
}

void warn_once(const std::string& message) {
    static std::set<std::string> said;
    if (said.insert(message).second) std::fprintf(stderr, "ffconform: glut: warning: %s\n", message.c_str());
}

} // namespace ffglut

using namespace ffglut;

extern "C" {

// ---- initialisation
// ------------------------------------------------------------------------------------------------

void glutInit(int* pargc, char** argv) {
    State& s = st();
    if (s.initialized)
        fatal(1, "glutInit: error: called twice; call it once, before any other GLUT function");
    s.initialized = true;
    read_environment();
    if (pargc == nullptr || argv == nullptr) return;
    // X11 GLUT's options: taken out of argv (the rest keeps its order), as GLUT does; -geometry sets the
    // initial size and position, the others change nothing here.
    int out = 1;
    for (int i = 1; i < *pargc; ++i) {
        const char* a = argv[i];
        bool with_value = std::strcmp(a, "-display") == 0 || std::strcmp(a, "-geometry") == 0;
        bool flag = std::strcmp(a, "-iconic") == 0 || std::strcmp(a, "-direct") == 0 ||
                    std::strcmp(a, "-indirect") == 0 || std::strcmp(a, "-gldebug") == 0 ||
                    std::strcmp(a, "-sync") == 0;
        if (with_value && i + 1 < *pargc) {
            if (std::strcmp(a, "-geometry") == 0) parse_geometry(argv[i + 1]);
            ++i;
        } else if (!flag) {
            argv[out++] = argv[i];
        }
    }
    for (int i = out; i < *pargc; ++i)
        argv[i] = nullptr;
    *pargc = out;
}

void glutInitWindowPosition(int x, int y) {
    st().init_x = x;
    st().init_y = y;
}

void glutInitWindowSize(int width, int height) {
    if (width > 0 && height > 0) {
        st().init_width = width;
        st().init_height = height;
    }
}

void glutInitDisplayMode(unsigned int mode) {
    st().init_mode = mode;
}

// The words of GLUT's display string that change what glutInitDisplayMode would: the rest is accepted,
// unused.
void glutInitDisplayString(const char* display_mode) {
    unsigned mode = 0;
    std::istringstream in(display_mode != nullptr ? display_mode : "");
    std::string word;
    while (in >> word) {
        std::string name = word.substr(0, word.find_first_of("=<>~!"));
        if (name == "double")
            mode |= GLUT_DOUBLE;
        else if (name == "depth")
            mode |= GLUT_DEPTH;
        else if (name == "stencil")
            mode |= GLUT_STENCIL;
        else if (name == "acc" || name == "acca")
            mode |= GLUT_ACCUM;
        else if (name == "alpha" || name == "rgba")
            mode |= GLUT_ALPHA;
    }
    st().init_mode = mode;
}

void glutInitContextVersion(int, int) {}
void glutInitContextFlags(int) {}
void glutInitContextProfile(int) {}
void glutInitErrorFunc(void (*)(const char*, va_list)) {}
void glutInitWarningFunc(void (*)(const char*, va_list)) {}

// ---- windows
// -------------------------------------------------------------------------------------------------------

int glutCreateWindow(const char* title) {
    State& s = st();
    if (!s.initialized)
        fatal(1, "glutCreateWindow: error: called before glutInit; call glutInit(&argc, argv) first");
    Window w;
    w.id = static_cast<int>(s.windows.size()) + 1;
    w.alive = true;
    w.title = title != nullptr ? title : "";
    w.x = s.init_x < 0 ? 0 : s.init_x;
    w.y = s.init_y < 0 ? 0 : s.init_y;
    w.mode = s.init_mode;
    GLint depth = (w.mode & GLUT_DEPTH) ? 24 : 0;
    GLint stencil = (w.mode & GLUT_STENCIL) ? 8 : 0;
    GLint accum = (w.mode & GLUT_ACCUM) ? 16 : 0;
    w.context = OSMesaCreateContextExt(OSMESA_RGBA, depth, stencil, accum, nullptr);
    if (w.context == nullptr)
        fatal(1, "OSMesaCreateContextExt: error: OSMESA_RGBA with depth " + std::to_string(depth) +
                     ", stencil " + std::to_string(stencil) + ", accum " + std::to_string(accum) +
                     " bits failed: the OSMesa library made no context for the window");
    s.windows.push_back(std::move(w));
    Window& made = s.windows.back();
    resize(made, s.init_width, s.init_height);
    bind(made);
    // A program linked with libGL.so.1 (glvnd) calls glvnd's gl* names unless an OSMesa library is preloaded:
    // its frames would stay empty. Said once, here, where it can first be seen.
    if (glGetString(GL_VERSION) == nullptr)
        warn_once(
            "glGetString(GL_VERSION) gave nothing in the window's OSMesa context: the program's gl* calls do "
            "not reach the OSMesa library (a program linked with libGL.so.1 needs "
            "LD_PRELOAD=<a libOSMesa.so.8>)");
    return made.id;
}

int glutCreateSubWindow(int, int, int, int, int) {
    warn_once("glutCreateSubWindow is not supported by the headless GLUT; no window was made");
    return 0;
}

void glutDestroyWindow(int id) {
    State& s = st();
    Window* w = window(id);
    if (w == nullptr) return;
    if (w->cb.close != nullptr && s.in_loop) {
        int keep = s.current;
        bind(*w);
        w->cb.close();
        s.current = keep;
    }
    if (s.bound == w->context) {
        OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
        s.bound = nullptr;
    }
    OSMesaDestroyContext(w->context);
    w->context = nullptr;
    w->alive = false;
    w->buffer.clear();
    w->buffer.shrink_to_fit();
    if (s.current == id) s.current = 0;
}

void glutSetWindow(int id) {
    if (Window* w = window(id)) bind(*w);
}

int glutGetWindow() {
    return window(st().current) != nullptr ? st().current : 0;
}

void glutSetWindowTitle(const char* title) {
    current("glutSetWindowTitle").title = title != nullptr ? title : "";
}
void glutSetIconTitle(const char*) {}

void glutReshapeWindow(int width, int height) {
    Window& w = current("glutReshapeWindow");
    if (width <= 0 || height <= 0) return;
    w.reshape_pending = true;
    w.requested_width = width;
    w.requested_height = height;
}

void glutPositionWindow(int x, int y) {
    Window& w = current("glutPositionWindow");
    w.x = x;
    w.y = y;
    if (w.cb.position) w.cb.position(x, y);
}

void glutShowWindow() {}
void glutHideWindow() {}
void glutIconifyWindow() {}
void glutPushWindow() {}
void glutPopWindow() {}
void glutFullScreen() {
    current("glutFullScreen").full_screen = true;
} // the window keeps its size
void glutLeaveFullScreen() {
    current("glutLeaveFullScreen").full_screen = false;
}
void glutFullScreenToggle() {
    Window& w = current("glutFullScreenToggle");
    w.full_screen = !w.full_screen;
}

void glutPostRedisplay() {
    current("glutPostRedisplay").redisplay = true;
}

void glutPostWindowRedisplay(int id) {
    if (Window* w = window(id)) w->redisplay = true;
}

void glutSwapBuffers() {
    Window& w = current("glutSwapBuffers");
    if (!(w.mode & GLUT_DOUBLE)) {
        glFlush(); // freeglut flushes a single-buffered window and swaps nothing
        return;
    }
    // The end of a double-buffered frame: finished, so the buffer holds it and a capture layer sees it.
    glFinish();
    end_frame(w);
}

void glutWarpPointer(int x, int y) {
    st().pointer_x = x;
    st().pointer_y = y;
}

void glutSetCursor(int cursor) {
    current("glutSetCursor").cursor = cursor;
}

void* glutGetWindowData() {
    return current("glutGetWindowData").user_data;
}
void glutSetWindowData(void* data) {
    current("glutSetWindowData").user_data = data;
}

// Overlays: none (glutLayerGet(GLUT_OVERLAY_POSSIBLE) is 0).
void glutEstablishOverlay() {}
void glutRemoveOverlay() {}
void glutUseLayer(GLenum) {}
void glutPostOverlayRedisplay() {}
void glutPostWindowOverlayRedisplay(int) {}
void glutShowOverlay() {}
void glutHideOverlay() {}

// ---- menus: never shown; a scripted `menu` event selects an entry
// ------------------------------------------------------

int glutCreateMenu(void (*callback)(int)) {
    State& s = st();
    Menu m;
    m.id = static_cast<int>(s.menus.size()) + 1;
    m.func = callback;
    s.menus.push_back(m);
    s.current_menu = s.menus.back().id;
    return s.current_menu;
}

void glutDestroyMenu(int menu) {
    State& s = st();
    if (menu >= 1 && menu <= static_cast<int>(s.menus.size())) s.menus[menu - 1].alive = false;
    if (s.current_menu == menu) s.current_menu = 0;
}

int glutGetMenu() {
    return st().current_menu;
}
void glutSetMenu(int menu) {
    if (menu >= 1 && menu <= static_cast<int>(st().menus.size())) st().current_menu = menu;
}

static Menu* current_menu() {
    State& s = st();
    return s.current_menu >= 1 ? &s.menus[s.current_menu - 1] : nullptr;
}

static void set_item(int item, const char* label, int value, bool submenu, bool append) {
    Menu* m = current_menu();
    if (m == nullptr) return;
    MenuItem it{label != nullptr ? label : "", value, submenu};
    if (append)
        m->items.push_back(it);
    else if (item >= 1 && item <= static_cast<int>(m->items.size()))
        m->items[item - 1] = it;
}

void glutAddMenuEntry(const char* label, int value) {
    set_item(0, label, value, false, true);
}
void glutAddSubMenu(const char* label, int submenu) {
    set_item(0, label, submenu, true, true);
}
void glutChangeToMenuEntry(int item, const char* label, int value) {
    set_item(item, label, value, false, false);
}
void glutChangeToSubMenu(int item, const char* label, int submenu) {
    set_item(item, label, submenu, true, false);
}
void glutRemoveMenuItem(int item) {
    if (Menu* m = current_menu(); m != nullptr && item >= 1 && item <= static_cast<int>(m->items.size()))
        m->items.erase(m->items.begin() + (item - 1));
}
void glutAttachMenu(int button) {
    State& s = st();
    if (button >= 0 && button < 3 && current_menu() != nullptr)
        current("glutAttachMenu").menu_of_button[button] = s.current_menu;
}
void glutDetachMenu(int button) {
    if (button >= 0 && button < 3) current("glutDetachMenu").menu_of_button[button] = 0;
}

} // extern "C"

namespace ffglut {
namespace {

// A scripted `menu <button> <entry>[.<entry>...]`: as if the user opened the menu attached to that button of
// the window and picked the entry; the callback of the menu holding the entry runs with the entry's value,
// and glutGetMenu gives that menu while it runs, as in freeglut. A path the menus do not have is a mistake in
// the event file.
void select_menu_entry(const Event& ev, const Window& w) {
    State& s = st();
    auto fail = [&](const std::string& what) {
        fatal(2, s.events_path + ":" + std::to_string(ev.line) + ": error: " + what);
    };
    static const char* const button_names[] = {"left", "middle", "right"};
    if (ev.code < 0 || ev.code > 2 || w.menu_of_button[ev.code] == 0)
        fail("no menu is attached to " +
             (ev.code >= 0 && ev.code <= 2 ? "the " + std::string(button_names[ev.code]) + " button"
                                           : "button " + std::to_string(ev.code)) +
             " of window " + std::to_string(w.id) + "; the program's glutAttachMenu calls say which");
    int menu = w.menu_of_button[ev.code];
    std::string walked;
    for (size_t i = 0; i < ev.path.size(); ++i) {
        const Menu& m = s.menus[menu - 1];
        walked += (i ? "." : "") + std::to_string(ev.path[i]);
        if (!m.alive) fail("menu " + std::to_string(menu) + " was destroyed before entry " + walked);
        if (ev.path[i] > static_cast<int>(m.items.size()))
            fail("menu entry \"" + walked + "\" does not exist: menu " + std::to_string(menu) + " has " +
                 std::to_string(m.items.size()) + " entries");
        const MenuItem& item = m.items[ev.path[i] - 1];
        bool last = i + 1 == ev.path.size();
        if (item.submenu) {
            if (last)
                fail("menu entry \"" + walked + "\" (\"" + item.label +
                     "\") opens a submenu; name one of its entries, e.g. `" + walked + ".1`");
            if (item.value < 1 || item.value > static_cast<int>(s.menus.size()))
                fail("menu entry \"" + walked + "\" names submenu " + std::to_string(item.value) +
                     ", which was never created");
            menu = item.value;
            continue;
        }
        if (!last)
            fail("menu entry \"" + walked + "\" (\"" + item.label + "\") is no submenu; the path ends there");
        int previous = s.current_menu;
        s.current_menu = menu;
        if (m.func) m.func(item.value);
        s.current_menu = previous;
    }
}

} // namespace
} // namespace ffglut

extern "C" {
void glutSetMenuFont(int, void*) {}
void* glutGetMenuData() {
    return current_menu() != nullptr ? current_menu()->user_data : nullptr;
}
void glutSetMenuData(void* data) {
    if (Menu* m = current_menu()) m->user_data = data;
}

// ---- callbacks
// -----------------------------------------------------------------------------------------------------

void glutTimerFunc(unsigned int time, void (*callback)(int), int value) {
    if (callback != nullptr) add_timer(time, callback, value);
}

void glutIdleFunc(void (*callback)()) {
    st().idle = callback;
}

#define FFGLUT_WINDOW_CALLBACK(api, member)                                                                  \
    void api(decltype(Callbacks::member) callback) {                                                         \
        current(#api).cb.member = callback;                                                                  \
    }

FFGLUT_WINDOW_CALLBACK(glutDisplayFunc, display)
FFGLUT_WINDOW_CALLBACK(glutReshapeFunc, reshape)
FFGLUT_WINDOW_CALLBACK(glutKeyboardFunc, keyboard)
FFGLUT_WINDOW_CALLBACK(glutKeyboardUpFunc, keyboard_up)
FFGLUT_WINDOW_CALLBACK(glutSpecialFunc, special)
FFGLUT_WINDOW_CALLBACK(glutSpecialUpFunc, special_up)
FFGLUT_WINDOW_CALLBACK(glutMouseFunc, mouse)
FFGLUT_WINDOW_CALLBACK(glutMouseWheelFunc, mouse_wheel)
FFGLUT_WINDOW_CALLBACK(glutMotionFunc, motion)
FFGLUT_WINDOW_CALLBACK(glutPassiveMotionFunc, passive)
FFGLUT_WINDOW_CALLBACK(glutEntryFunc, entry)
FFGLUT_WINDOW_CALLBACK(glutVisibilityFunc, visibility)
FFGLUT_WINDOW_CALLBACK(glutWindowStatusFunc, window_status)
FFGLUT_WINDOW_CALLBACK(glutPositionFunc, position)
FFGLUT_WINDOW_CALLBACK(glutCloseFunc, close)
FFGLUT_WINDOW_CALLBACK(glutWMCloseFunc, close)
FFGLUT_WINDOW_CALLBACK(glutOverlayDisplayFunc, overlay_display)
#undef FFGLUT_WINDOW_CALLBACK

// Devices this GLUT never has: accepted, never called.
void glutJoystickFunc(void (*)(unsigned int, int, int, int), int) {}
void glutMenuStateFunc(void (*)(int)) {}
void glutMenuStatusFunc(void (*)(int, int, int)) {}
void glutMenuDestroyFunc(void (*)()) {}
void glutSpaceballMotionFunc(void (*)(int, int, int)) {}
void glutSpaceballRotateFunc(void (*)(int, int, int)) {}
void glutSpaceballButtonFunc(void (*)(int, int)) {}
void glutButtonBoxFunc(void (*)(int, int)) {}
void glutDialsFunc(void (*)(int, int)) {}
void glutTabletMotionFunc(void (*)(int, int)) {}
void glutTabletButtonFunc(void (*)(int, int, int, int)) {}
void glutMultiEntryFunc(void (*)(int, int)) {}
void glutMultiButtonFunc(void (*)(int, int, int, int, int)) {}
void glutMultiMotionFunc(void (*)(int, int, int)) {}
void glutMultiPassiveFunc(void (*)(int, int, int)) {}
void glutInitContextFunc(void (*)()) {}
void glutAppStatusFunc(void (*)(int)) {}
void glutForceJoystickFunc() {}

// ---- queries
// -------------------------------------------------------------------------------------------------------

int glutGet(GLenum query) {
    State& s = st();
    Window* w = window(s.current);
    unsigned mode = w != nullptr ? w->mode : s.init_mode;
    switch (query) {
    case GLUT_ELAPSED_TIME:
        return static_cast<int>(s.pass * s.frame_ms);
    case GLUT_SCREEN_WIDTH:
        return 1920;
    case GLUT_SCREEN_HEIGHT:
        return 1080;
    case GLUT_SCREEN_WIDTH_MM:
        return 508; // 96 dots per inch
    case GLUT_SCREEN_HEIGHT_MM:
        return 286;
    case GLUT_INIT_WINDOW_X:
        return s.init_x;
    case GLUT_INIT_WINDOW_Y:
        return s.init_y;
    case GLUT_INIT_WINDOW_WIDTH:
        return s.init_width;
    case GLUT_INIT_WINDOW_HEIGHT:
        return s.init_height;
    case GLUT_INIT_DISPLAY_MODE:
        return static_cast<int>(s.init_mode);
    case GLUT_INIT_STATE:
        return s.initialized ? 1 : 0;
    case GLUT_VERSION:
        return 30400; // freeglut 3.4.0's ABI
    case GLUT_ACTION_ON_WINDOW_CLOSE:
        return s.action_on_close;
    case GLUT_DISPLAY_MODE_POSSIBLE:
        return 1;
    case GLUT_MENU_NUM_ITEMS:
        return current_menu() != nullptr ? static_cast<int>(current_menu()->items.size()) : 0;
    case GLUT_RENDERING_CONTEXT:
        return GLUT_CREATE_NEW_CONTEXT;
    case GLUT_DIRECT_RENDERING:
        return GLUT_FORCE_DIRECT_CONTEXT;
    case GLUT_WINDOW_BORDER_WIDTH:
    case GLUT_WINDOW_HEADER_HEIGHT:
        return 0;
    default:
        break;
    }
    if (w == nullptr) return 0;
    switch (query) {
    case GLUT_WINDOW_X:
        return w->x;
    case GLUT_WINDOW_Y:
        return w->y;
    case GLUT_WINDOW_WIDTH:
        return w->width;
    case GLUT_WINDOW_HEIGHT:
        return w->height;
    case GLUT_WINDOW_BUFFER_SIZE:
        return (mode & GLUT_ALPHA) ? 32 : 24;
    case GLUT_WINDOW_RED_SIZE:
    case GLUT_WINDOW_GREEN_SIZE:
    case GLUT_WINDOW_BLUE_SIZE:
        return 8;
    case GLUT_WINDOW_ALPHA_SIZE:
        return (mode & GLUT_ALPHA) ? 8 : 0;
    case GLUT_WINDOW_DEPTH_SIZE:
        return (mode & GLUT_DEPTH) ? 24 : 0;
    case GLUT_WINDOW_STENCIL_SIZE:
        return (mode & GLUT_STENCIL) ? 8 : 0;
    case GLUT_WINDOW_ACCUM_RED_SIZE:
    case GLUT_WINDOW_ACCUM_GREEN_SIZE:
    case GLUT_WINDOW_ACCUM_BLUE_SIZE:
    case GLUT_WINDOW_ACCUM_ALPHA_SIZE:
        return (mode & GLUT_ACCUM) ? 16 : 0;
    case GLUT_WINDOW_DOUBLEBUFFER:
        return (mode & GLUT_DOUBLE) ? 1 : 0;
    case GLUT_WINDOW_RGBA:
        return 1;
    case GLUT_WINDOW_CURSOR:
        return w->cursor;
    case GLUT_FULL_SCREEN:
        return w->full_screen ? 1 : 0;
    default:
        return 0; // parent, children, colormap, samples, stereo, format id, sRGB: none
    }
}

int glutDeviceGet(GLenum query) {
    switch (query) {
    case GLUT_HAS_KEYBOARD:
    case GLUT_HAS_MOUSE:
        return 1;
    case GLUT_NUM_MOUSE_BUTTONS:
        return 3;
    case GLUT_DEVICE_IGNORE_KEY_REPEAT:
        return st().ignore_key_repeat ? 1 : 0;
    case GLUT_DEVICE_KEY_REPEAT:
        return GLUT_KEY_REPEAT_DEFAULT;
    default:
        return 0;
    }
}

int glutGetModifiers() {
    return st().modifiers;
}
// No overlay is possible, none in use, nothing damaged.
int glutLayerGet(GLenum) {
    return 0;
}

int glutExtensionSupported(const char* extension) {
    if (extension == nullptr || *extension == '\0' || std::strchr(extension, ' ') != nullptr) return 0;
    const char* all = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
    if (all == nullptr) return 0;
    const size_t n = std::strlen(extension);
    for (const char* p = all; (p = std::strstr(p, extension)) != nullptr; p += n)
        if ((p == all || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return 1;
    return 0;
}

void glutReportErrors() {
    for (GLenum e; (e = glGetError()) != GL_NO_ERROR;)
        std::fprintf(stderr, "ffconform: glut: GL error: %s\n",
                     reinterpret_cast<const char*>(gluErrorString(e)));
}

GLUTproc glutGetProcAddress(const char* name) {
    if (name == nullptr) return nullptr;
    if (std::strncmp(name, "glut", 4) == 0) return reinterpret_cast<GLUTproc>(dlsym(RTLD_DEFAULT, name));
    return reinterpret_cast<GLUTproc>(OSMesaGetProcAddress(name));
}

void glutSetOption(GLenum option, int value) {
    if (option == GLUT_ACTION_ON_WINDOW_CLOSE)
        st().action_on_close = value;
    else if (option == GLUT_INIT_WINDOW_WIDTH && value > 0)
        st().init_width = value;
    else if (option == GLUT_INIT_WINDOW_HEIGHT && value > 0)
        st().init_height = value;
    else if (option == GLUT_INIT_DISPLAY_MODE)
        st().init_mode = static_cast<unsigned>(value);
}

int* glutGetModeValues(GLenum, int* size) {
    if (size != nullptr) *size = 0;
    return nullptr;
}

void glutIgnoreKeyRepeat(int ignore) {
    st().ignore_key_repeat = ignore != 0;
}
void glutSetKeyRepeat(int) {}

// ---- colour maps, game mode, video resizing: an RGBA window only, no display
// ----------------------------------------

void glutSetColor(int, GLfloat, GLfloat, GLfloat) {}
GLfloat glutGetColor(int, int) {
    return -1.0f;
}
void glutCopyColormap(int) {}
void glutGameModeString(const char*) {}
int glutEnterGameMode() {
    return 0;
}
void glutLeaveGameMode() {}
int glutGameModeGet(GLenum) {
    return 0;
}
int glutVideoResizeGet(GLenum) {
    return 0;
}
void glutSetupVideoResizing() {}
void glutStopVideoResizing() {}
void glutVideoResize(int, int, int, int) {}
void glutVideoPan(int, int, int, int) {}

// ---- the main loop
// -------------------------------------------------------------------------------------------------

void glutMainLoopEvent() {
    State& s = st();
    s.in_loop = true;
    one_pass();
    exit_if_done();
}

void glutMainLoop() {
    State& s = st();
    s.in_loop = true;
    s.leave = false;
    while (!s.leave) {
        one_pass();
        exit_if_done();
        if (s.leave) break;
        if (!any_window_alive() || !work_left()) std::exit(0); // nothing could ever draw again
        // Nothing to do before the next timer: jump the virtual clock there, as a real loop would sleep.
        bool busy = s.idle != nullptr || s.next_event < s.events.size();
        for (const Window& w : s.windows)
            busy = busy || (w.alive && (w.redisplay || w.reshape_pending || !w.mapped));
        if (!busy && !s.timers.empty()) {
            long long due_pass = (s.timers.front().due_ms + s.frame_ms - 1) / s.frame_ms;
            s.pass = std::max(s.pass, due_pass);
        }
    }
    s.in_loop = false;
    if (s.action_on_close == GLUT_ACTION_EXIT) std::exit(0);
}

void glutLeaveMainLoop() {
    st().leave = true;
}

void glutExit() {
    st().leave = true;
}

} // extern "C"

// freeglut 3.4 also exports these, declared in no installed header: no joystick, nothing set.
extern "C" {
void glutSetVertexAttribCoord3(GLint) {}
void glutSetVertexAttribNormal(GLint) {}
void glutSetVertexAttribTexCoord2(GLint) {}
int glutJoystickGetNumAxes(int) {
    return 0;
}
int glutJoystickGetNumButtons(int) {
    return 0;
}
int glutJoystickNotWorking(int) {
    return 1;
}
float glutJoystickGetDeadBand(int, int) {
    return 0.0f;
}
void glutJoystickSetDeadBand(int, int, float) {}
float glutJoystickGetSaturation(int, int) {
    return 0.0f;
}
void glutJoystickSetSaturation(int, int, float) {}
void glutJoystickSetMinRange(int, float*) {}
void glutJoystickSetMaxRange(int, float*) {}
void glutJoystickSetCenter(int, float*) {}
void glutJoystickGetMinRange(int, float*) {}
void glutJoystickGetMaxRange(int, float*) {}
void glutJoystickGetCenter(int, float*) {}
}
