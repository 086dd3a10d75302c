// The headless GLUT's internals shared by its source files (docs/glut.md). The public API is freeglut 3.4's,
// declared by Debian's freeglut headers; libglut.map exports exactly the glut* names and the font data
// symbols.
#pragma once

#include <GL/freeglut.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ffglut {

// One line on stderr, "ffconform: <message>", where the message is "<input>: error: <what was wrong, the bad
// value quoted, and what would be right>"; the process ends with `status` (atexit handlers run): 2 for a bad
// environment variable or event file, 1 for a program's misuse of GLUT or a failed OSMesa call.
[[noreturn]] void fatal(int status, const std::string& message);
// Once per distinct message: "ffconform: glut: warning: <message>" on stderr.
void warn_once(const std::string& message);

// Fonts (glut_fonts.cpp).
void bitmap_character(void* font, int character);
int bitmap_width(void* font, int character);
int bitmap_height(void* font);
void stroke_character(void* font, int character);
float stroke_width(void* font, int character);
float stroke_height(void* font);

} // namespace ffglut
