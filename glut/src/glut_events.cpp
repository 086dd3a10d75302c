// The event file's parser (docs/glut.md, "The event file"): one event a line, `<frame> <kind>
// <arguments...>`,
// '#' to the end of the line is a comment. Events are kept in file order; a stable sort by frame follows, so
// events of one frame are delivered in the order they were written.
#include "glut_events.h"

#include <GL/freeglut.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

namespace ffglut {
namespace {

struct Token {
    std::string text;
    int column = 0; // 1-based
};

std::vector<Token> split(const std::string& line) {
    std::vector<Token> tokens;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
            ++i;
        if (i >= line.size() || line[i] == '#') break;
        size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' && line[i] != '#')
            ++i;
        tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
    }
    return tokens;
}

bool parse_int(const std::string& s, long min, long max, int& out) {
    if (s.empty()) return false;
    char* end = nullptr;
    long v = std::strtol(s.c_str(), &end, 0);
    if (*end != '\0' || v < min || v > max) return false;
    out = static_cast<int>(v);
    return true;
}

struct Named {
    const char* name;
    int value;
};

constexpr Named key_names[] = {{"space", ' '}, {"esc", 27}, {"escape", 27},   {"enter", 13},
                               {"return", 13}, {"tab", 9},  {"backspace", 8}, {"delete", 127}};

constexpr Named special_names[] = {
    {"f1", GLUT_KEY_F1},        {"f2", GLUT_KEY_F2},           {"f3", GLUT_KEY_F3},
    {"f4", GLUT_KEY_F4},        {"f5", GLUT_KEY_F5},           {"f6", GLUT_KEY_F6},
    {"f7", GLUT_KEY_F7},        {"f8", GLUT_KEY_F8},           {"f9", GLUT_KEY_F9},
    {"f10", GLUT_KEY_F10},      {"f11", GLUT_KEY_F11},         {"f12", GLUT_KEY_F12},
    {"left", GLUT_KEY_LEFT},    {"up", GLUT_KEY_UP},           {"right", GLUT_KEY_RIGHT},
    {"down", GLUT_KEY_DOWN},    {"page_up", GLUT_KEY_PAGE_UP}, {"page_down", GLUT_KEY_PAGE_DOWN},
    {"home", GLUT_KEY_HOME},    {"end", GLUT_KEY_END},         {"insert", GLUT_KEY_INSERT},
    {"delete", GLUT_KEY_DELETE}};

constexpr Named kind_names[] = {
    {"key", int(EventKind::key)},         {"keyup", int(EventKind::key_up)},
    {"special", int(EventKind::special)}, {"specialup", int(EventKind::special_up)},
    {"mouse", int(EventKind::mouse)},     {"motion", int(EventKind::motion)},
    {"passive", int(EventKind::passive)}, {"reshape", int(EventKind::reshape)},
    {"entry", int(EventKind::entry)},     {"close", int(EventKind::close)},
    {"menu", int(EventKind::menu)}};

template <size_t N> bool lookup(const Named (&table)[N], const std::string& name, int& out) {
    for (const Named& n : table)
        if (name == n.name) {
            out = n.value;
            return true;
        }
    return false;
}

} // namespace

bool parse_events(const std::string& path, const std::string& text, std::vector<Event>& events,
                  std::string& error) {
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        std::vector<Token> tokens = split(line);
        if (tokens.empty()) continue;
        auto fail = [&](const Token& at, const std::string& what) {
            error =
                path + ":" + std::to_string(line_no) + ":" + std::to_string(at.column) + ": error: " + what;
            return false;
        };
        Event ev;
        ev.line = line_no;
        if (!parse_int(tokens[0].text, 1, 1000000000, ev.frame))
            return fail(tokens[0], "frame number \"" + tokens[0].text +
                                       "\" is not a whole number from 1 up; "
                                       "a line is `<frame> <event> <arguments>`, e.g. `2 key a`");
        if (tokens.size() < 2)
            return fail(tokens[0],
                        "the line has a frame number but no event; expected one of key, keyup, special, "
                        "specialup, mouse, motion, passive, reshape, entry, close, menu");
        int kind = 0;
        if (!lookup(kind_names, tokens[1].text, kind))
            return fail(tokens[1], "unknown event \"" + tokens[1].text +
                                       "\"; expected one of key, keyup, special, "
                                       "specialup, mouse, motion, passive, reshape, entry, close, menu");
        ev.kind = static_cast<EventKind>(kind);
        // Modifier words (+shift, +ctrl, +alt) may follow anywhere after the event's name.
        std::vector<Token> args;
        for (size_t i = 2; i < tokens.size(); ++i) {
            const std::string& t = tokens[i].text;
            if (t == "+shift")
                ev.modifiers |= GLUT_ACTIVE_SHIFT;
            else if (t == "+ctrl")
                ev.modifiers |= GLUT_ACTIVE_CTRL;
            else if (t == "+alt")
                ev.modifiers |= GLUT_ACTIVE_ALT;
            else if (t.size() > 1 && t[0] == '+')
                return fail(tokens[i], "unknown modifier \"" + t + "\"; expected +shift, +ctrl or +alt");
            else
                args.push_back(tokens[i]);
        }
        const Token& last = tokens.back();
        auto need = [&](size_t n, const char* usage) {
            if (args.size() == n) return true;
            error = path + ":" + std::to_string(line_no) + ":" +
                    std::to_string(args.size() > n ? args[n].column : last.column) + ": error: \"" +
                    tokens[1].text + "\" takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") +
                    " but has " + std::to_string(args.size()) + "; expected `<frame> " + usage + "`";
            return false;
        };
        auto coord = [&](const Token& t, int& out) {
            if (parse_int(t.text, -100000, 100000, out)) return true;
            return fail(t, "coordinate \"" + t.text +
                               "\" is not a whole number (pixels from the window's top left)");
        };
        auto size = [&](const Token& t, int& out) {
            if (parse_int(t.text, 1, 16384, out)) return true;
            return fail(t, "window size \"" + t.text + "\" is not a whole number from 1 to 16384");
        };
        auto button = [&](const Token& t) {
            const std::string& b = t.text;
            if (b == "left")
                ev.code = GLUT_LEFT_BUTTON;
            else if (b == "middle")
                ev.code = GLUT_MIDDLE_BUTTON;
            else if (b == "right")
                ev.code = GLUT_RIGHT_BUTTON;
            else if (!parse_int(b, 0, 31, ev.code))
                return fail(t,
                            "mouse button \"" + b + "\" is not left, middle, right or a number from 0 to 31");
            return true;
        };
        switch (ev.kind) {
        case EventKind::key:
        case EventKind::key_up:
        case EventKind::special:
        case EventKind::special_up: {
            bool special = ev.kind == EventKind::special || ev.kind == EventKind::special_up;
            const char* usage =
                special ? "special <name or code> [x y]" : "key <character, name or code> [x y]";
            if (args.size() != 1 && args.size() != 3) return need(args.size() < 1 ? 1 : 3, usage);
            const std::string& k = args[0].text;
            if (special) {
                std::string lower = k;
                std::transform(lower.begin(), lower.end(), lower.begin(),
                               [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
                if (!lookup(special_names, lower, ev.code) && !parse_int(k, 1, 0xFFFF, ev.code))
                    return fail(args[0],
                                "unknown special key \"" + k +
                                    "\"; expected f1-f12, left, up, right, down, "
                                    "page_up, page_down, home, end, insert, delete or a GLUT_KEY_* code");
            } else if (k.size() == 1) {
                ev.code = static_cast<unsigned char>(k[0]);
            } else if (!lookup(key_names, k, ev.code) && !parse_int(k, 0, 255, ev.code)) {
                return fail(args[0], "key \"" + k +
                                         "\" is neither one character, a name (space, esc, enter, tab, "
                                         "backspace, delete) nor a code from 0 to 255 (e.g. 0x1b)");
            }
            if (args.size() == 3) {
                if (!coord(args[1], ev.x) || !coord(args[2], ev.y)) return false;
                ev.has_xy = true;
            }
            break;
        }
        case EventKind::mouse: {
            if (!need(4, "mouse <left|middle|right|N> <down|up> <x> <y>") || !button(args[0])) return false;
            const std::string& s = args[1].text;
            if (s == "down")
                ev.state = GLUT_DOWN;
            else if (s == "up")
                ev.state = GLUT_UP;
            else
                return fail(args[1], "mouse button state \"" + s + "\" is neither down nor up");
            if (!coord(args[2], ev.x) || !coord(args[3], ev.y)) return false;
            ev.has_xy = true;
            break;
        }
        case EventKind::motion:
        case EventKind::passive:
            if (!need(2, ev.kind == EventKind::motion ? "motion <x> <y>" : "passive <x> <y>") ||
                !coord(args[0], ev.x) || !coord(args[1], ev.y))
                return false;
            ev.has_xy = true;
            break;
        case EventKind::reshape:
            if (!need(2, "reshape <width> <height>") || !size(args[0], ev.x) || !size(args[1], ev.y))
                return false;
            break;
        case EventKind::entry:
            if (!need(1, "entry <entered|left>")) return false;
            if (args[0].text == "entered")
                ev.state = GLUT_ENTERED;
            else if (args[0].text == "left")
                ev.state = GLUT_LEFT;
            else
                return fail(args[0], "entry state \"" + args[0].text + "\" is neither entered nor left");
            break;
        case EventKind::close:
            if (!need(0, "close")) return false;
            break;
        case EventKind::menu: {
            // `menu <button> <entry>[.<entry>...]`: positions from 1, a dot descending into a submenu
            if (!need(2, "menu <left|middle|right|N> <entry>[.<entry>...]") || !button(args[0])) return false;
            std::string rest = args[1].text;
            size_t at = 0;
            while (true) {
                size_t dot = rest.find('.', at);
                std::string part = rest.substr(at, dot == std::string::npos ? std::string::npos : dot - at);
                int n = 0;
                if (!parse_int(part, 1, 1000000, n) ||
                    part.find_first_not_of("0123456789") != std::string::npos)
                    return fail(args[1], "menu entry \"" + rest +
                                             "\" is not a position from 1 (a dot between the positions in "
                                             "submenus, e.g. `2` or `3.1`)");
                ev.path.push_back(n);
                if (dot == std::string::npos) break;
                at = dot + 1;
            }
            break;
        }
        }
        events.push_back(ev);
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const Event& a, const Event& b) { return a.frame < b.frame; });
    return true;
}

} // namespace ffglut
