/* The headless GLUT's behaviour, one scenario per run (argv[1]), each a small GLUT program as users write
 * them. glutMainLoop ends the process by exit(0), so each scenario checks what it saw in an atexit handler,
 * which turns the exit status into 1 and names every failed check. Rendering checks read the frame that Mesa
 * drew (the test links libOSMesa, so the gl* calls reach Mesa). CTest runs each scenario with its environment
 * (tests/CMakeLists.txt). */
#include <GL/freeglut.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int failures;
static const char* scenario = "";

static void check(int ok, const char* fmt, ...) {
    if (ok) return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "glut_behaviour %s: FAILED: ", scenario);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    ++failures;
}

/* Set by each scenario: what must hold once the loop has ended the process. */
static void (*final_checks)(void);
static int reached_exit;

static void at_exit(void) {
    reached_exit = 1;
    if (final_checks) final_checks();
    if (failures) {
        fprintf(stderr, "glut_behaviour %s: %d check(s) failed\n", scenario, failures);
        fflush(stderr);
        _exit(1);
    }
    printf("glut_behaviour %s: all checks passed\n", scenario);
    fflush(stdout);
}

static int displays;

static void swap_display(void) {
    ++displays;
    glClear(GL_COLOR_BUFFER_BIT);
    glutSwapBuffers();
}

static void post_redisplay(void) {
    glutPostRedisplay();
}

/* ---- frames: FFCONFORM_GLUT_FRAMES=3 ends the loop by exit(0) after the third swap ---- */
static void frames_final(void) {
    check(displays == 3, "displays: %d, expected 3 (FFCONFORM_GLUT_FRAMES=3)", displays);
}

/* ---- idle-less: one display, then nothing could draw again: exit(0) before FFCONFORM_GLUT_FRAMES=5 ---- */
static void idle_less_final(void) {
    check(displays == 1, "displays: %d, expected 1 (no idle, no timer)", displays);
}

/* ---- clock: FFCONFORM_GLUT_FRAME_MS=10: frame k (from 0) is drawn at 10 k ms ---- */
static int clock_at[8];
static void clock_display(void) {
    if (displays < 8) clock_at[displays] = glutGet(GLUT_ELAPSED_TIME);
    ++displays;
    glutSwapBuffers();
}
static void clock_final(void) {
    check(displays == 4, "displays: %d, expected 4", displays);
    for (int i = 0; i < 4 && i < displays; ++i)
        check(clock_at[i] == 10 * i, "frame %d drawn at %d ms, expected %d", i + 1, clock_at[i], 10 * i);
}

/* ---- timers: due times by the virtual clock (16 ms a pass), ties in registration order ---- */
static int timer_value[8], timer_time[8], timers_fired;
static void timer(int value) {
    if (timers_fired < 8) {
        timer_value[timers_fired] = value;
        timer_time[timers_fired] = glutGet(GLUT_ELAPSED_TIME);
    }
    ++timers_fired;
    if (value == 8) glutTimerFunc(100, timer, 9); /* re-armed from a callback: due at 32 + 100 ms */
    glutPostRedisplay();
}
static void timers_final(void) {
    static const int values[] = {1, 7, 8, 9};
    static const int times[] = {0, 32, 32,
                                144}; /* the first pass at or after the due time: 0, 25 -> 32, 132 -> 144 */
    check(timers_fired == 4, "timers fired: %d, expected 4", timers_fired);
    for (int i = 0; i < 4 && i < timers_fired; ++i) {
        check(timer_value[i] == values[i], "timer %d: value %d, expected %d", i + 1, timer_value[i],
              values[i]);
        check(timer_time[i] == times[i], "timer %d fired at %d ms, expected %d", i + 1, timer_time[i],
              times[i]);
    }
    /* the first display, then one per pass in which timers posted one: 0, 32, 144 ms */
    check(displays == 3, "displays: %d, expected 3", displays);
}

/* ---- events: tests/glut/events.txt's events reach the callbacks before the frames they name ---- */
static char log_text[4096];
static void logf_(const char* fmt, ...) {
    char line[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    strncat(log_text, line, sizeof log_text - strlen(log_text) - 1);
}
static void ev_key(unsigned char k, int x, int y) {
    logf_("f%d key %d %d,%d m%d\n", displays + 1, k, x, y, glutGetModifiers());
}
static void ev_key_up(unsigned char k, int x, int y) {
    logf_("f%d keyup %d %d,%d\n", displays + 1, k, x, y);
}
static void ev_special(int k, int x, int y) {
    logf_("f%d special %d %d,%d m%d\n", displays + 1, k, x, y, glutGetModifiers());
}
static void ev_special_up(int k, int x, int y) {
    logf_("f%d specialup %d %d,%d\n", displays + 1, k, x, y);
}
static void ev_mouse(int b, int s, int x, int y) {
    logf_("f%d mouse %d %d %d,%d m%d\n", displays + 1, b, s, x, y, glutGetModifiers());
}
static void ev_motion(int x, int y) {
    logf_("f%d motion %d,%d\n", displays + 1, x, y);
}
static void ev_passive(int x, int y) {
    logf_("f%d passive %d,%d\n", displays + 1, x, y);
}
static void ev_entry(int s) {
    logf_("f%d entry %d\n", displays + 1, s);
}
static void ev_reshape(int w, int h) {
    logf_("f%d reshape %dx%d\n", displays + 1, w, h);
    glViewport(0, 0, w, h);
}
static void ev_visibility(int v) {
    logf_("f%d visibility %d\n", displays + 1, v);
}
static void ev_display(void) {
    logf_("f%d display %dx%d\n", displays + 1, glutGet(GLUT_WINDOW_WIDTH), glutGet(GLUT_WINDOW_HEIGHT));
    ++displays;
    glutSwapBuffers();
}
static void events_final(void) {
    static const char* expected = "f1 reshape 300x300\n"
                                  "f1 visibility 1\n"
                                  "f1 key 97 0,0 m0\n"
                                  "f1 display 300x300\n"
                                  "f2 key 27 12,34 m2\n"
                                  "f2 mouse 0 0 10,20 m5\n"
                                  "f2 motion 11,21\n"
                                  "f2 mouse 0 1 11,21 m0\n"
                                  "f2 display 300x300\n"
                                  "f3 special 101 11,21 m1\n"
                                  "f3 specialup 101 11,21\n"
                                  "f3 keyup 32 11,21\n"
                                  "f3 passive 40,50\n"
                                  "f3 entry 0\n"
                                  "f3 reshape 200x100\n"
                                  "f3 display 200x100\n"
                                  "f4 display 200x100\n";
    check(strcmp(log_text, expected) == 0, "the callbacks saw\n%s\nexpected\n%s", log_text, expected);
}

/* ---- menus: a scripted `menu` event picks an entry of a button's menu, submenus by a path ---- */
static int main_menu, sub_menu, left_menu;
static void menu_log(const char* which, int value) {
    logf_("f%d %s %d in menu %d\n", displays + 1, which, value, glutGetMenu());
}
static void main_menu_cb(int value) {
    menu_log("main", value);
}
static void sub_menu_cb(int value) {
    menu_log("sub", value);
    /* a program that relabels an entry of another menu from a callback, as demos do for toggles */
    glutSetMenu(main_menu);
    glutChangeToMenuEntry(3, "three, changed", 33);
}
static void left_menu_cb(int value) {
    menu_log("left", value);
}
static void menus_final(void) {
    static const char* expected = "f1 main 11 in menu 2\n"
                                  "f1 display 300x300\n"
                                  "f2 sub 22 in menu 1\n"
                                  "f2 left 41 in menu 3\n"
                                  "f2 display 300x300\n"
                                  "f3 main 33 in menu 2\n"
                                  "f3 display 300x300\n";
    check(strcmp(log_text, expected) == 0, "the callbacks saw\n%s\nexpected\n%s", log_text, expected);
    check(glutGetMenu() == left_menu,
          "after the callbacks the current menu is %d, expected %d (the last created)", glutGetMenu(),
          left_menu);
}

/* ---- get: glutInit's options and glutGet's answers ---- */
static void get_display(void) {
    check(glutGet(GLUT_WINDOW_WIDTH) == 80 && glutGet(GLUT_WINDOW_HEIGHT) == 60,
          "window %dx%d, expected 80x60 (-geometry)", glutGet(GLUT_WINDOW_WIDTH),
          glutGet(GLUT_WINDOW_HEIGHT));
    check(glutGet(GLUT_WINDOW_X) == 5 && glutGet(GLUT_WINDOW_Y) == 7,
          "window at %d,%d, expected 5,7 (-geometry)", glutGet(GLUT_WINDOW_X), glutGet(GLUT_WINDOW_Y));
    check(glutGet(GLUT_WINDOW_DEPTH_SIZE) == 24, "depth size %d, expected 24",
          glutGet(GLUT_WINDOW_DEPTH_SIZE));
    check(glutGet(GLUT_WINDOW_STENCIL_SIZE) == 8, "stencil size %d, expected 8",
          glutGet(GLUT_WINDOW_STENCIL_SIZE));
    check(glutGet(GLUT_WINDOW_DOUBLEBUFFER) == 1, "double buffer %d, expected 1",
          glutGet(GLUT_WINDOW_DOUBLEBUFFER));
    check(glutGet(GLUT_WINDOW_RED_SIZE) == 8, "red size %d, expected 8", glutGet(GLUT_WINDOW_RED_SIZE));
    check(glutGet(GLUT_WINDOW_ALPHA_SIZE) == 0, "alpha size %d, expected 0 (no GLUT_ALPHA)",
          glutGet(GLUT_WINDOW_ALPHA_SIZE));
    check(glutGet(GLUT_WINDOW_ACCUM_RED_SIZE) == 0, "accum size %d, expected 0",
          glutGet(GLUT_WINDOW_ACCUM_RED_SIZE));
    check(glutGet(GLUT_SCREEN_WIDTH) == 1920 && glutGet(GLUT_SCREEN_HEIGHT) == 1080,
          "screen %dx%d, expected 1920x1080", glutGet(GLUT_SCREEN_WIDTH), glutGet(GLUT_SCREEN_HEIGHT));
    check(glutGet(GLUT_INIT_DISPLAY_MODE) == (GLUT_RGB | GLUT_DOUBLE | GLUT_DEPTH | GLUT_STENCIL),
          "init display mode 0x%x", glutGet(GLUT_INIT_DISPLAY_MODE));
    check(glutGetWindow() == 1, "current window %d, expected 1", glutGetWindow());
    check(glutGet(GLUT_ELAPSED_TIME) == 0, "first frame at %d ms, expected 0", glutGet(GLUT_ELAPSED_TIME));
    GLint viewport[4];
    glGetIntegerv(GL_VIEWPORT, viewport);
    check(viewport[2] == 80 && viewport[3] == 60, "the default reshape set viewport %dx%d, expected 80x60",
          viewport[2], viewport[3]);
    glutFullScreen();
    check(glutGet(GLUT_WINDOW_WIDTH) == 80, "glutFullScreen changed the width to %d",
          glutGet(GLUT_WINDOW_WIDTH));
    ++displays;
    glutSwapBuffers();
}
static void get_final(void) {
    check(displays == 1, "displays: %d, expected 1", displays);
}

/* ---- shapes: each shape drawn lit from the viewer, in a 64x64 window, checked where it should be ---- */
typedef struct {
    const char* name;
    void (*draw)(void);
    int solid; /* solid shapes cover the centre; wire ones only leave pixels inside their bounds */
} Shape;
static void d_sphere(void) {
    glutSolidSphere(1.0, 16, 12);
}
static void d_wsphere(void) {
    glutWireSphere(1.0, 16, 12);
}
static void d_cube(void) {
    glutSolidCube(1.5);
}
static void d_wcube(void) {
    glutWireCube(1.5);
}
static void d_cone(void) {
    glutSolidCone(1.0, 1.5, 16, 4);
}
static void d_wcone(void) {
    glutWireCone(1.0, 1.5, 16, 4);
}
static void d_torus(void) {
    glutSolidTorus(0.3, 1.0, 12, 24);
}
static void d_wtorus(void) {
    glutWireTorus(0.3, 1.0, 12, 24);
}
static void d_teapot(void) {
    glutSolidTeapot(0.8);
} /* its spout reaches x = 1.76 size */
static void d_wteapot(void) {
    glutWireTeapot(0.8);
}
static void d_tetra(void) {
    glutSolidTetrahedron();
}
static void d_octa(void) {
    glutSolidOctahedron();
}
static void d_dodeca(void) {
    glScalef(0.55f, 0.55f, 0.55f);
    glutSolidDodecahedron();
}
static void d_icosa(void) {
    glutSolidIcosahedron();
}
static void d_wicosa(void) {
    glutWireIcosahedron();
}
static void d_rhombic(void) {
    glutSolidRhombicDodecahedron();
}
static void d_cylinder(void) {
    glutSolidCylinder(0.8, 1.0, 16, 2);
}
static const Shape shapes[] = {
    {"glutSolidSphere", d_sphere, 1},       {"glutWireSphere", d_wsphere, 0},
    {"glutSolidCube", d_cube, 1},           {"glutWireCube", d_wcube, 0},
    {"glutSolidCone", d_cone, 1},           {"glutWireCone", d_wcone, 0},
    {"glutSolidTorus", d_torus, 0},         {"glutWireTorus", d_wtorus, 0},
    {"glutSolidTeapot", d_teapot, 1},       {"glutWireTeapot", d_wteapot, 0},
    {"glutSolidTetrahedron", d_tetra, 1},   {"glutSolidOctahedron", d_octa, 1},
    {"glutSolidDodecahedron", d_dodeca, 1}, {"glutSolidIcosahedron", d_icosa, 1},
    {"glutWireIcosahedron", d_wicosa, 0},   {"glutSolidRhombicDodecahedron", d_rhombic, 1},
    {"glutSolidCylinder", d_cylinder, 1},
};
enum { shape_count = sizeof shapes / sizeof shapes[0], side = 64 };
static int shape_index;
static void shapes_display(void) {
    const Shape* s = &shapes[shape_index];
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-2, 2, -2, 2, -10, 10); /* the shapes fit in [-1.6, 1.6]; the outer band stays clear */
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    static const GLfloat dir[4] = {0, 0, 1, 0}, none[4] = {0, 0, 0, 1}, red[4] = {1, 0, 0, 1};
    glLightfv(GL_LIGHT0, GL_POSITION, dir);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, none);
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, none);
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, red);
    /* Wire shapes unlit, white: a lit edge shared by a face turned away from the light is black, and the
       depth test keeps the first of two coincident edges. */
    if (!s->solid) {
        glDisable(GL_LIGHTING);
        glColor3f(1, 1, 1);
    }
    s->draw();
    glFinish();
    static unsigned char px[side * side * 4];
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, side, side, GL_RGBA, GL_UNSIGNED_BYTE, px);
    int inside = 0, outside = 0, centre = px[((side / 2) * side + side / 2) * 4];
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            int lit = px[(y * side + x) * 4] > 0;
            int in = x >= 6 && x < side - 6 && y >= 6 && y < side - 6; /* [-1.625, 1.625] */
            inside += lit && in;
            outside += lit && !in;
        }
    check(inside > 0, "%s drew nothing", s->name);
    check(outside == 0, "%s drew %d px outside its bounds", s->name, outside);
    if (s->solid) /* faces the light, normals out: the centre is lit well above black */
        check(centre > 100, "%s: the centre's red is %d, expected > 100 (normals facing the viewer)", s->name,
              centre);
    if (s->draw ==
        d_sphere) { /* smooth normals: 14 px from the centre of a 16 px radius, N.L is about 0.48 */
        int rim = px[((side / 2) * side + side / 2 + 14) * 4];
        check(rim > 60 && rim < centre - 60,
              "glutSolidSphere: red %d near the rim, %d at the centre; expected a "
              "smooth fall (normals per vertex)",
              rim, centre);
    }
    ++displays;
    glutSwapBuffers();
    if (++shape_index < shape_count) glutPostRedisplay();
}
static void shapes_final(void) {
    check(shape_index == shape_count, "shapes drawn: %d of %d", shape_index, shape_count);
}

/* ---- text: a bitmap glyph draws inside its cell, advances by its width; a stroke glyph advances ---- */
static void text_display(void) {
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, side, 0, side, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glColor3f(1, 1, 1);
    glRasterPos2i(10, 20);
    glutBitmapCharacter(GLUT_BITMAP_8_BY_13, 'A');
    GLfloat pos[4];
    glGetFloatv(GL_CURRENT_RASTER_POSITION, pos);
    check(pos[0] == 18.0f, "raster x after one 8x13 glyph: %g, expected 18", pos[0]);
    check(glutBitmapWidth(GLUT_BITMAP_8_BY_13, 'A') == 8, "8x13 width %d",
          glutBitmapWidth(GLUT_BITMAP_8_BY_13, 'A'));
    check(glutBitmapHeight(GLUT_BITMAP_HELVETICA_18) == 22, "Helvetica 18 height %d",
          glutBitmapHeight(GLUT_BITMAP_HELVETICA_18));
    check(glutBitmapLength(GLUT_BITMAP_9_BY_15, (const unsigned char*)"abc\nde") == 27,
          "9x15 length of abc\\nde");
    check(glutStrokeWidth(GLUT_STROKE_ROMAN, 'A') == 105, "Roman stroke width %d",
          glutStrokeWidth(GLUT_STROKE_ROMAN, 'A'));
    check(glutBitmapWidth(GLUT_BITMAP_8_BY_13, 7) == 0, "a control character advances");
    glFinish();
    static unsigned char px[side * side * 4];
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, side, side, GL_RGBA, GL_UNSIGNED_BYTE, px);
    int inside = 0, outside = 0;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            int lit = px[(y * side + x) * 4] != 0;
            int in =
                x >= 10 && x < 17 && y >= 18 && y < 30; /* 7 columns, 12 rows from 2 below the baseline */
            inside += lit && in;
            outside += lit && !in;
        }
    /* 'A' is 0x41: bits 0 and 6 set, two bars of 6 px and a spine of 12 px */
    check(inside == 12 + 6 + 6, "the glyph 'A' lit %d px in its cell, expected 24", inside);
    check(outside == 0, "the glyph 'A' lit %d px outside its cell", outside);
    ++displays;
    glutSwapBuffers();
}

/* ---- windows: two windows, each its own context and size; a scripted close destroys the current one ---- */
static int w_displays[3], w_closes, w_wrong;
static void w_display(void) {
    int id = glutGetWindow();
    GLint viewport[4];
    glGetIntegerv(GL_VIEWPORT, viewport);
    int want_w = id == 1 ? 40 : 32, want_h = id == 1 ? 30 : 24;
    if (id < 1 || id > 2 || viewport[2] != want_w || viewport[3] != want_h ||
        glutGet(GLUT_WINDOW_WIDTH) != want_w)
        ++w_wrong;
    else
        ++w_displays[id];
    glutSwapBuffers();
    glutPostRedisplay();
}
static void w_close(void) {
    ++w_closes;
}
static void windows_final(void) {
    check(w_wrong == 0, "%d displays saw another window's id, viewport or size", w_wrong);
    check(w_displays[1] == 2 && w_displays[2] == 1, "displays: window 1 %d, window 2 %d; expected 2 and 1",
          w_displays[1], w_displays[2]);
    check(w_closes == 1, "close callbacks: %d, expected 1", w_closes);
}

static void window_for(unsigned mode, int w, int h, void (*display)(void)) {
    glutInitDisplayMode(mode);
    glutInitWindowSize(w, h);
    glutCreateWindow(scenario);
    glutDisplayFunc(display);
}

int main(int argc, char** argv) {
    if (argc < 2) {
        fprintf(
            stderr,
            "usage: glut_behaviour "
            "frames|idle-less|clock|timers|events|menus|get|shapes|text|windows|events-error|menus-error\n");
        return 2;
    }
    scenario = argv[1];
    atexit(at_exit);
    if (strcmp(scenario, "get") == 0) {
        char* args[] = {argv[0], "get", "-display", ":0", "-geometry", "80x60+5+7", "-iconic", "rest", NULL};
        int n = 8;
        glutInit(&n, args);
        check(n == 3 && strcmp(args[1], "get") == 0 && strcmp(args[2], "rest") == 0 && args[3] == NULL,
              "glutInit left %d arguments, expected 3 (program, get, rest)", n);
        check(glutGet(GLUT_INIT_WINDOW_WIDTH) == 80, "-geometry: init width %d",
              glutGet(GLUT_INIT_WINDOW_WIDTH));
        glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE | GLUT_DEPTH | GLUT_STENCIL);
        glutCreateWindow("get");
        glutDisplayFunc(get_display);
        final_checks = get_final;
    } else {
        glutInit(&argc, argv);
        check(glutGet(GLUT_INIT_WINDOW_WIDTH) == 300 && glutGet(GLUT_INIT_WINDOW_HEIGHT) == 300,
              "the default window size is %dx%d, expected 300x300", glutGet(GLUT_INIT_WINDOW_WIDTH),
              glutGet(GLUT_INIT_WINDOW_HEIGHT));
        if (strcmp(scenario, "frames") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, 16, 16, swap_display);
            glutIdleFunc(post_redisplay);
            final_checks = frames_final;
        } else if (strcmp(scenario, "idle-less") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, 16, 16, swap_display);
            final_checks = idle_less_final;
        } else if (strcmp(scenario, "clock") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, 16, 16, clock_display);
            glutIdleFunc(post_redisplay);
            check(glutGet(GLUT_ELAPSED_TIME) == 0, "the clock reads %d ms before the loop",
                  glutGet(GLUT_ELAPSED_TIME));
            final_checks = clock_final;
        } else if (strcmp(scenario, "timers") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, 16, 16, swap_display);
            glutTimerFunc(25, timer, 7);
            glutTimerFunc(0, timer, 1);
            glutTimerFunc(25, timer, 8);
            final_checks = timers_final;
        } else if (strcmp(scenario, "events") == 0 || strcmp(scenario, "events-error") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, 300, 300, ev_display);
            glutKeyboardFunc(ev_key);
            glutKeyboardUpFunc(ev_key_up);
            glutSpecialFunc(ev_special);
            glutSpecialUpFunc(ev_special_up);
            glutMouseFunc(ev_mouse);
            glutMotionFunc(ev_motion);
            glutPassiveMotionFunc(ev_passive);
            glutEntryFunc(ev_entry);
            glutReshapeFunc(ev_reshape);
            glutVisibilityFunc(ev_visibility);
            glutIdleFunc(post_redisplay);
            final_checks = events_final;
        } else if (strcmp(scenario, "menus") == 0 || strcmp(scenario, "menus-error") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, 300, 300, ev_display);
            glutIdleFunc(post_redisplay);
            sub_menu = glutCreateMenu(sub_menu_cb);
            glutAddMenuEntry("a", 21);
            glutAddMenuEntry("b", 22);
            main_menu = glutCreateMenu(main_menu_cb);
            glutAddMenuEntry("one", 11);
            glutAddSubMenu("two", sub_menu);
            glutAddMenuEntry("three", 13);
            glutAttachMenu(GLUT_RIGHT_BUTTON);
            left_menu = glutCreateMenu(left_menu_cb);
            glutAddMenuEntry("gone", 40);
            glutAddMenuEntry("left", 41);
            glutRemoveMenuItem(1);
            glutAttachMenu(GLUT_LEFT_BUTTON);
            check(glutGet(GLUT_MENU_NUM_ITEMS) == 1, "the left menu has %d items, expected 1",
                  glutGet(GLUT_MENU_NUM_ITEMS));
            if (strcmp(scenario, "menus") == 0) final_checks = menus_final;
        } else if (strcmp(scenario, "shapes") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE | GLUT_DEPTH, side, side, shapes_display);
            final_checks = shapes_final;
        } else if (strcmp(scenario, "windows") == 0) {
            glutSetOption(GLUT_ACTION_ON_WINDOW_CLOSE, GLUT_ACTION_CONTINUE_EXECUTION);
            window_for(GLUT_RGB | GLUT_DOUBLE, 40, 30, w_display);
            window_for(GLUT_RGB | GLUT_DOUBLE, 32, 24, w_display);
            glutCloseFunc(w_close);
            check(glutGetWindow() == 2, "the current window is %d after the second glutCreateWindow",
                  glutGetWindow());
            final_checks = windows_final;
        } else if (strcmp(scenario, "text") == 0) {
            window_for(GLUT_RGB | GLUT_DOUBLE, side, side, text_display);
        } else {
            fprintf(stderr, "glut_behaviour: unknown scenario \"%s\"\n", scenario);
            return 2;
        }
    }
    glutMainLoop();
    check(0, "glutMainLoop returned; it ends the process by exit(0)");
    return 1;
}
