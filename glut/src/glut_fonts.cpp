// The fonts: one design of our own for every GLUT font name, not a readable typeface but a fixed, documented
// pattern (docs/glut.md, "Fonts"), so text draws the same calls on every backend. A glyph of character c (33
// to 255) is a vertical spine at its left edge and one horizontal bar for each set bit of c's low 7 bits, bit
// 0 lowest; the space (32) draws nothing and advances; other codes draw nothing and advance nothing.
#include "glut_internal.h"

#include <cstring>

// The font "constants" of freeglut_std.h are the addresses of these (Linux's ABI): their values are never
// read.
extern "C" {
void* glutStrokeRoman = nullptr;
void* glutStrokeMonoRoman = nullptr;
void* glutBitmap9By15 = nullptr;
void* glutBitmap8By13 = nullptr;
void* glutBitmapTimesRoman10 = nullptr;
void* glutBitmapTimesRoman24 = nullptr;
void* glutBitmapHelvetica10 = nullptr;
void* glutBitmapHelvetica12 = nullptr;
void* glutBitmapHelvetica18 = nullptr;
}

namespace ffglut {
namespace {

struct BitmapFont {
    void** symbol;
    const char* name;
    int advance; // pixels from one glyph's origin to the next
    int height;  // the line height glutBitmapHeight gives
    int descent; // rows below the baseline
};

// Cell sizes close to X11 GLUT's fonts of the same names, so layouts computed from them stay plausible.
const BitmapFont bitmap_fonts[] = {{&glutBitmap9By15, "9x15", 9, 15, 3},
                                   {&glutBitmap8By13, "8x13", 8, 13, 2},
                                   {&glutBitmapTimesRoman10, "Times 10", 6, 13, 3},
                                   {&glutBitmapTimesRoman24, "Times 24", 13, 26, 6},
                                   {&glutBitmapHelvetica10, "Helvetica 10", 6, 13, 3},
                                   {&glutBitmapHelvetica12, "Helvetica 12", 7, 15, 3},
                                   {&glutBitmapHelvetica18, "Helvetica 18", 10, 22, 5}};

constexpr float stroke_advance = 104.76f; // GLUT's mono Roman advance, in the font's units
constexpr float stroke_font_height = 152.38f;

const BitmapFont* bitmap_font(void* font) {
    for (const BitmapFont& f : bitmap_fonts)
        if (font == static_cast<void*>(f.symbol)) return &f;
    warn_once("a bitmap font call was given an unknown font; use GLUT_BITMAP_9_BY_15 or another "
              "GLUT_BITMAP_* name");
    return nullptr;
}

bool stroke_font(void* font) {
    if (font == static_cast<void*>(&glutStrokeRoman) || font == static_cast<void*>(&glutStrokeMonoRoman))
        return true;
    warn_once(
        "a stroke font call was given an unknown font; use GLUT_STROKE_ROMAN or GLUT_STROKE_MONO_ROMAN");
    return false;
}

bool has_glyph(int c) {
    return c >= 33 && c <= 255;
}
bool advances(int c) {
    return c >= 32 && c <= 255;
}

// Row (from the glyph's bottom) of bar `bit` (0-6) in a glyph of `rows` rows; the bars spread over the rows
// above the bottom one.
int bar_row(int bit, int rows) {
    return 1 + bit * (rows - 2) / 7;
}

// The widest line of `string` ('\n' separates lines), in the unit `width` gives a character.
template <typename Width>
auto longest_line(const unsigned char* string, Width width) {
    decltype(width(0)) longest{}, line{};
    for (const unsigned char* p = string; p != nullptr && *p != '\0'; ++p) {
        if (*p == '\n') {
            line = {};
            continue;
        }
        line += width(*p);
        if (line > longest) longest = line;
    }
    return longest;
}

} // namespace

void bitmap_character(void* font, int c) {
    const BitmapFont* f = bitmap_font(font);
    if (f == nullptr || !advances(c)) return;
    const int width = f->advance - 1; // one column of space between glyphs
    const int rows = f->height - 1;
    const int stride = (width + 7) / 8;
    unsigned char bits[32 * 4] = {};
    if (has_glyph(c)) {
        for (int r = 0; r < rows; ++r)
            bits[r * stride] |=
                0x80; // the spine, column 0 (GL_UNPACK_LSB_FIRST false: the high bit is leftmost)
        for (int bit = 0; bit < 7; ++bit) {
            if (!((c >> bit) & 1)) continue;
            int r = bar_row(bit, rows);
            for (int x = 1; x < width; ++x)
                bits[r * stride + x / 8] |= static_cast<unsigned char>(0x80 >> (x % 8));
        }
    }
    // The unpack state a program set stays as it was (GLUT does the same with the client attribute stack).
    glPushClientAttrib(GL_CLIENT_PIXEL_STORE_BIT);
    glPixelStorei(GL_UNPACK_SWAP_BYTES, GL_FALSE);
    glPixelStorei(GL_UNPACK_LSB_FIRST, GL_FALSE);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glBitmap(width, rows, 0.0f, static_cast<GLfloat>(f->descent), static_cast<GLfloat>(f->advance), 0.0f,
             bits);
    glPopClientAttrib();
}

int bitmap_width(void* font, int c) {
    const BitmapFont* f = bitmap_font(font);
    return f != nullptr && advances(c) ? f->advance : 0;
}

int bitmap_height(void* font) {
    const BitmapFont* f = bitmap_font(font);
    return f != nullptr ? f->height : 0;
}

void stroke_character(void* font, int c) {
    if (!stroke_font(font) || !advances(c)) return;
    if (has_glyph(c)) {
        glBegin(GL_LINE_STRIP); // the spine
        glVertex2f(10.0f, 0.0f);
        glVertex2f(10.0f, 100.0f);
        glEnd();
        for (int bit = 0; bit < 7; ++bit) {
            if (!((c >> bit) & 1)) continue;
            const float y = 10.0f + 13.0f * static_cast<float>(bit);
            glBegin(GL_LINE_STRIP);
            glVertex2f(10.0f, y);
            glVertex2f(90.0f, y);
            glEnd();
        }
    }
    glTranslatef(stroke_advance, 0.0f, 0.0f);
}

float stroke_width(void* font, int c) {
    return stroke_font(font) && advances(c) ? stroke_advance : 0.0f;
}
float stroke_height(void* font) {
    return stroke_font(font) ? stroke_font_height : 0.0f;
}

} // namespace ffglut

using namespace ffglut;

extern "C" {

void glutBitmapCharacter(void* font, int character) {
    bitmap_character(font, character);
}
int glutBitmapWidth(void* font, int character) {
    return bitmap_width(font, character);
}
int glutBitmapHeight(void* font) {
    return bitmap_height(font);
}

int glutBitmapLength(void* font, const unsigned char* string) {
    return longest_line(string, [font](int c) { return bitmap_width(font, c); });
}

// GLUT's glutBitmapString: '\n' goes back to the line's first raster x and one line height down.
void glutBitmapString(void* font, const unsigned char* string) {
    if (string == nullptr) return;
    GLfloat start[4];
    glGetFloatv(GL_CURRENT_RASTER_POSITION, start);
    float x = start[0];
    for (const unsigned char* p = string; *p != '\0'; ++p) {
        if (*p == '\n') {
            GLfloat pos[4];
            glGetFloatv(GL_CURRENT_RASTER_POSITION, pos);
            glBitmap(0, 0, 0.0f, 0.0f, x - pos[0], static_cast<GLfloat>(-bitmap_height(font)), nullptr);
            continue;
        }
        bitmap_character(font, *p);
    }
}

void glutStrokeCharacter(void* font, int character) {
    stroke_character(font, character);
}
int glutStrokeWidth(void* font, int character) {
    return static_cast<int>(stroke_width(font, character) + 0.5f);
}
GLfloat glutStrokeWidthf(void* font, int character) {
    return stroke_width(font, character);
}
GLfloat glutStrokeHeight(void* font) {
    return stroke_height(font);
}

GLfloat glutStrokeLengthf(void* font, const unsigned char* string) {
    return longest_line(string, [font](int c) { return stroke_width(font, c); });
}

int glutStrokeLength(void* font, const unsigned char* string) {
    return static_cast<int>(glutStrokeLengthf(font, string) + 0.5f);
}

// GLUT's glutStrokeString: '\n' moves back to the string's start and one font height down.
void glutStrokeString(void* font, const unsigned char* string) {
    if (string == nullptr) return;
    float line = 0.0f;
    for (const unsigned char* p = string; *p != '\0'; ++p) {
        if (*p == '\n') {
            glTranslatef(-line, -stroke_height(font), 0.0f);
            line = 0.0f;
            continue;
        }
        stroke_character(font, *p);
        line += stroke_width(font, *p);
    }
}

} // extern "C"
