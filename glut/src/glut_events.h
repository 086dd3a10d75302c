// The scripted input of FFCONFORM_GLUT_EVENTS (format: docs/glut.md, "The event file"). Parsing only: the
// main loop (glut_main.cpp) delivers the events.
#pragma once

#include <string>
#include <vector>

namespace ffglut {

enum class EventKind {
    key,
    key_up,
    special,
    special_up,
    mouse,
    motion,
    passive,
    reshape,
    entry,
    close,
    menu
};

struct Event {
    int frame = 1; // delivered before this frame (1-based) is drawn
    EventKind kind = EventKind::key;
    int code = 0;        // key: the character (0-255); special: a GLUT_KEY_* value; mouse: the button
    int state = 0;       // mouse: GLUT_DOWN or GLUT_UP; entry: GLUT_LEFT or GLUT_ENTERED
    bool has_xy = false; // key events without x y take the pointer's last position
    int x = 0, y = 0;  // window coordinates, the top-left origin as GLUT reports them; reshape: width, height
    int modifiers = 0; // GLUT_ACTIVE_SHIFT | GLUT_ACTIVE_CTRL | GLUT_ACTIVE_ALT, while the callback runs
    std::vector<int> path; // menu: the entry's 1-based position in the attached menu, then in each submenu
    int line = 0;          // where it was written, for messages
};

// Parses the file's text. On a mistake returns false and sets `error` to
// "<path>:<line>:<column>: error: <what was wrong, the bad value quoted, and what would be right>".
bool parse_events(const std::string& path, const std::string& text, std::vector<Event>& events,
                  std::string& error);

} // namespace ffglut
