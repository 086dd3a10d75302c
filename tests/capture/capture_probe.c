/* A program of tests/capture: draws with OSMesa as a real program would, and dumps what its own
   glReadPixels(GL_RGBA, GL_UNSIGNED_BYTE) reads before each frame ends (readpixels-TAG.rgba in the current
   folder), so the test can hold the capture layer's frames against it. Usage: capture_probe MODE (see main).
 */
#include <GL/osmesa.h>

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void die(const char* what) {
    fprintf(stderr, "capture_probe: %s\n", what);
    exit(2);
}

/* The frame as the program sees it: RGBA8, bottom row first. */
static void dump(const char* tag, int width, int height) {
    char path[64];
    unsigned char* pixels = malloc((size_t)width * height * 4);
    FILE* f;
    snprintf(path, sizeof path, "readpixels-%s.rgba", tag);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    f = fopen(path, "wb");
    if (f == NULL || fwrite(pixels, 4, (size_t)width * height, f) != (size_t)width * height)
        die("cannot write a dump");
    fclose(f);
    free(pixels);
}

static OSMesaContext context(GLenum format) {
    OSMesaContext ctx = OSMesaCreateContextExt(format, 24, 8, 0, NULL);
    if (ctx == NULL) die("OSMesaCreateContextExt failed");
    return ctx;
}

static void bind(OSMesaContext ctx, void* buffer, GLenum type, int width, int height) {
    if (!OSMesaMakeCurrent(ctx, buffer, type, width, height)) die("OSMesaMakeCurrent failed");
}

/* A lit triangle over a cleared background, with names the call stream holds (glVertex3f, glNormal3f) and two
   it does not (glColor3f, glVertex2i). */
static void draw_lit(float r, float g, float b) {
    static const GLfloat light[] = {0.2f, 0.3f, 1.0f, 0.0f};
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glLightfv(GL_LIGHT0, GL_POSITION, light);
    glEnable(GL_COLOR_MATERIAL);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, 10, 0, 10, -1, 1);
    glBegin(GL_TRIANGLES);
    glColor3f(0.9f, 0.6f, 0.3f);
    glNormal3f(0.0f, 0.0f, 1.0f);
    glVertex2i(1, 1);
    glNormal3f(0.6f, 0.0f, 0.8f);
    glVertex2i(9, 2);
    glNormal3f(0.0f, 0.6f, 0.8f);
    glVertex3f(4.0f, 9.0f, 0.0f);
    glEnd();
    glDisable(GL_LIGHTING);
}

/* A smooth triangle of every colour and alpha in between, for the buffer-format conversions. */
static void draw_gradient(void) {
    glClearColor(0.1f, 0.2f, 0.3f, 0.4f);
    glClear(GL_COLOR_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, 1, 0, 1, -1, 1);
    glShadeModel(GL_SMOOTH);
    glBegin(GL_TRIANGLES);
    glColor4f(1.0f, 0.0f, 0.0f, 0.0f);
    glVertex3f(-0.1f, -0.1f, 0.0f);
    glColor4f(0.0f, 1.0f, 0.0f, 1.0f);
    glVertex3f(1.2f, 0.0f, 0.0f);
    glColor4f(0.0f, 0.0f, 1.0f, 0.5f);
    glVertex3f(0.3f, 1.1f, 0.0f);
    glEnd();
}

struct thread_job {
    OSMesaContext ctx;
    int size;
    float grey;
    const char* tag;
};

static void* thread_main(void* arg) {
    struct thread_job* job = arg;
    void* buffer = calloc((size_t)job->size * job->size, 4);
    bind(job->ctx, buffer, GL_UNSIGNED_BYTE, job->size, job->size);
    draw_lit(job->grey, job->grey, job->grey);
    dump(job->tag, job->size, job->size);
    glFinish();
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    return buffer; /* freed by main, after its context is destroyed */
}

int main(int argc, char** argv) {
    const char* mode = argc > 1 ? argv[1] : "";
    if (strcmp(mode, "basic") == 0) {
        /* One frame at glFinish; the second glFinish and the queries after it draw nothing: no second frame.
         */
        static unsigned char buffer[40 * 30 * 4];
        OSMesaContext ctx = context(OSMESA_RGBA);
        GLint viewport[4];
        bind(ctx, buffer, GL_UNSIGNED_BYTE, 40, 30);
        draw_lit(0.2f, 0.1f, 0.4f);
        dump("1", 40, 30);
        glFinish();
        glFinish();
        glGetIntegerv(GL_VIEWPORT, viewport);
        (void)glGetError();
        glFinish();
        return 0; /* not destroyed: the exit finds nothing new to save */
    }
    if (strcmp(mode, "exit") == 0) {
        /* Drawn but never finished: the frame is saved at exit. */
        static unsigned char buffer[20 * 20 * 4];
        bind(context(OSMESA_RGBA), buffer, GL_UNSIGNED_BYTE, 20, 20);
        draw_lit(0.5f, 0.5f, 0.0f);
        dump("1", 20, 20);
        return 0;
    }
    if (strcmp(mode, "switch") == 0) {
        static unsigned char a1[32 * 32 * 4], b[16 * 16 * 4], a2[24 * 20 * 4], c[8 * 8 * 4];
        OSMesaContext ca = context(OSMESA_RGBA), cb = context(OSMESA_RGBA), cc;
        bind(ca, a1, GL_UNSIGNED_BYTE, 32, 32);
        draw_lit(1.0f, 0.0f, 0.0f);
        dump("A1", 32, 32);
        bind(cb, b, GL_UNSIGNED_BYTE, 16, 16); /* frame 1: switching away from A */
        draw_lit(0.0f, 1.0f, 0.0f);
        dump("B", 16, 16);
        glFlush();                              /* frame 2 */
        bind(ca, a1, GL_UNSIGNED_BYTE, 32, 32); /* B is clean: no frame */
        bind(ca, a2, GL_UNSIGNED_BYTE, 24, 20); /* A is clean: no frame */
        glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        bind(ca, a2, GL_UNSIGNED_BYTE, 24, 20); /* the same context and buffer: no frame */
        draw_lit(0.0f, 0.0f, 1.0f);
        dump("A2", 24, 20);
        OSMesaDestroyContext(ca); /* frame 3: destroying the current context */
        cc = context(OSMESA_RGBA);
        bind(cc, c, GL_UNSIGNED_BYTE, 8, 8);
        draw_lit(0.3f, 0.3f, 0.3f);
        dump("C", 8, 8);
        OSMesaDestroyContext(cb);
        return 0; /* frame 4: C at exit */
    }
    if (strcmp(mode, "limit") == 0) {
        /* Five frames; FFCONFORM_CAPTURE_FRAMES decides how many are saved. */
        static unsigned char buffer[8 * 8 * 4];
        int i;
        bind(context(OSMESA_RGBA), buffer, GL_UNSIGNED_BYTE, 8, 8);
        for (i = 0; i < 5; ++i) {
            char tag[8];
            if (i == 2)
                glHint(GL_FOG_HINT, GL_NICEST); /* not recorded: this frame and later ones have no stream */
            glClearColor(0.2f * (float)i, 0.5f, 0.0f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
            snprintf(tag, sizeof tag, "%d", i + 1);
            dump(tag, 8, 8);
            glFinish();
        }
        return 0;
    }
    if (strcmp(mode, "vectors") == 0) {
        /* The array variants the layer records as glColor4f, glNormal3f and glVertex3f. */
        static unsigned char buffer[24 * 24 * 4];
        static const GLfloat light[] = {-0.3f, 0.4f, 1.0f, 0.0f}, c3[] = {0.2f, 0.7f, 0.9f},
                             c4[] = {0.8f, 0.3f, 0.1f, 0.6f}, n[] = {0.0f, 0.6f, 0.8f}, v2[] = {-0.9f, -0.7f},
                             v3[] = {0.8f, -0.6f, 0.25f}, v3b[] = {0.1f, 0.9f, -0.5f};
        bind(context(OSMESA_RGBA), buffer, GL_UNSIGNED_BYTE, 24, 24);
        glClear(GL_COLOR_BUFFER_BIT);
        glEnable(GL_LIGHTING);
        glEnable(GL_LIGHT0);
        glLightfv(GL_LIGHT0, GL_POSITION, light);
        glEnable(GL_COLOR_MATERIAL);
        glBegin(GL_TRIANGLES);
        glColor3fv(c3);
        glNormal3fv(n);
        glVertex2fv(v2);
        glColor4fv(c4);
        glVertex3fv(v3);
        glVertex3fv(v3b);
        glEnd();
        dump("1", 24, 24);
        glFinish();
        return 0;
    }
    if (strcmp(mode, "textured") == 0) {
        /* Issue 19: a textured quad, as a program draws one. A texture object of glGenTextures' name, a 3x2 RGB
           image at GL_UNPACK_ALIGNMENT 1 (rows of 9 bytes, unpadded) and a texel replaced, nearest filtering,
           modulated by the colour; texture coordinates through the variants the layer records as glTexCoord2f and
           glTexCoord4f; a second texture bound over a triangle with generated coordinates; both deleted. */
        static unsigned char buffer[24 * 24 * 4];
        static const GLubyte image[18] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 0, 0, 255, 255, 255, 0, 255};
        static const GLubyte texel[3] = {40, 40, 40};
        static const GLubyte stripes[2 * 2 * 4] = {255, 128, 0, 255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 128, 0, 255};
        static const GLfloat t0[2] = {0.0f, 0.0f}, t3[4] = {0.0f, 1.0f, 0.0f, 1.0f};
        static const GLfloat plane_s[4] = {0.5f, 0.0f, 0.0f, 0.5f}, plane_t[4] = {0.0f, 0.5f, 0.0f, 0.5f};
        static const GLfloat env[4] = {0.2f, 0.4f, 0.6f, 1.0f};
        GLuint textures[2];
        bind(context(OSMESA_RGBA), buffer, GL_UNSIGNED_BYTE, 24, 24);
        glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glGenTextures(2, textures);
        glBindTexture(GL_TEXTURE_2D, textures[0]);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 3, 2, 0, GL_RGB, GL_UNSIGNED_BYTE, image);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 1, 0, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, texel);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
        glEnable(GL_TEXTURE_2D);
        glColor4f(1.0f, 0.8f, 0.6f, 1.0f);
        glBegin(GL_QUADS);
        glTexCoord2fv(t0);
        glVertex3f(-0.9f, -0.9f, 0.0f);
        glTexCoord2d(1.0, 0.0);
        glVertex3f(0.9f, -0.9f, 0.0f);
        glTexCoord2i(1, 1);
        glVertex3f(0.9f, 0.9f, 0.0f);
        glTexCoord3f(0.0f, 1.0f, 0.0f);
        glVertex3f(-0.9f, 0.9f, 0.0f);
        glEnd();
        glBindTexture(GL_TEXTURE_2D, textures[1]);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 2, 2, 0, GL_RGBA, GL_UNSIGNED_BYTE, stripes);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, env);
        glTexEnvf(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_BLEND);
        glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
        glTexGenfv(GL_S, GL_OBJECT_PLANE, plane_s);
        glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
        glTexGenfv(GL_T, GL_OBJECT_PLANE, plane_t);
        glEnable(GL_TEXTURE_GEN_S);
        glEnable(GL_TEXTURE_GEN_T);
        glBegin(GL_TRIANGLES);
        glTexCoord4fv(t3);
        glVertex3f(-0.5f, -0.5f, 0.0f);
        glVertex3f(0.5f, -0.5f, 0.0f);
        glVertex3f(0.0f, 0.6f, 0.0f);
        glEnd();
        glDeleteTextures(2, textures);
        dump("1", 24, 24);
        glFinish();
        return 0;
    }
    if (strcmp(mode, "shorthands") == 0) {
        /* The shorthands the layer records as calls of the format: glRect as glBegin(GL_QUADS) and its corners,
           glRasterPos2i/2f/3f as glRasterPos4f, glVertex3i, glColor3ubv/4ubv/3d/3dv as glColor4f, glMapGrid2d as
           glMapGrid2f; glGenLists and glClearIndex change no pixel and are left out. */
        static unsigned char buffer[32 * 32 * 4];
        /* An 8x8 glyph: rows of one byte, each padded to the initial GL_UNPACK_ALIGNMENT of 4. */
        static const GLubyte c3[] = {250, 120, 10}, c4[] = {20, 200, 90, 255},
                             glyph[32] = {0xff, 0, 0, 0, 0x81, 0, 0, 0, 0x81, 0, 0, 0, 0x81, 0, 0, 0,
                                          0x81, 0, 0, 0, 0x81, 0, 0, 0, 0x81, 0, 0, 0, 0xff, 0, 0, 0};
        static const GLdouble cd[] = {0.3, 0.45, 0.95};
        static const GLfloat patch[12] = {-0.9f, -0.9f, 0.0f, -0.2f, -0.9f, 0.0f, -0.9f, -0.2f, 0.0f,
                                          -0.2f, -0.2f, 0.0f};
        GLuint list;
        bind(context(OSMESA_RGBA), buffer, GL_UNSIGNED_BYTE, 32, 32);
        glClearIndex(3.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glColor3ubv(c3);
        glRectf(0.1f, 0.1f, 0.8f, 0.5f);
        glColor4ubv(c4);
        glRecti(-1, 0, 0, 1);
        glColor3d(0.9, 0.2, 0.6);
        glBegin(GL_TRIANGLES);
        glVertex3i(1, 1, 0);
        glVertex3i(0, 1, 0);
        glVertex3i(1, 0, 0);
        glEnd();
        glColor3dv(cd);
        glMap2f(GL_MAP2_VERTEX_3, 0, 1, 3, 2, 0, 1, 6, 2, patch);
        glEnable(GL_MAP2_VERTEX_3);
        glMapGrid2d(4, 0.0, 1.0, 4, 0.0, 1.0);
        list = glGenLists(1);
        glNewList(list, GL_COMPILE);
        glEvalMesh2(GL_FILL, 0, 4, 0, 4);
        glEndList();
        glCallList(list);
        glColor3f(1.0f, 1.0f, 1.0f);
        glRasterPos2i(0, 0);
        glBitmap(8, 8, 0, 0, 0, 0, glyph);
        glRasterPos2f(-0.5f, 0.6f);
        glBitmap(8, 8, 0, 0, 0, 0, glyph);
        glRasterPos3f(0.5f, -0.6f, 0.0f);
        glBitmap(8, 8, 0, 0, 0, 0, glyph);
        dump("1", 32, 32);
        glFinish();
        return 0;
    }
    if (strcmp(mode, "doubles") == 0) {
        /* The double and unsigned-byte variants the layer records as floats, on a context with depth and no
           stencil buffer (its stream's frame is the 24/8 header's while the stencil test stays off); then a
           context without a depth buffer that enables the depth test, which no stream reproduces. */
        static unsigned char a[20 * 20 * 4], b[8 * 8 * 4];
        static const GLdouble scale[16] = {0.9, 0, 0, 0, 0, 0.8, 0, 0, 0, 0, 1, 0, 0.05, -0.1, 0, 1};
        static const GLdouble ortho[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
        static const GLdouble v[] = {0.7, -0.6, 0.3}, n[] = {0.1, 0.2, 0.97};
        OSMesaContext ca = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
        OSMesaContext cb = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, NULL);
        if (ca == NULL || cb == NULL) die("OSMesaCreateContextExt failed");
        bind(ca, a, GL_UNSIGNED_BYTE, 20, 20);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_LIGHTING);
        glEnable(GL_LIGHT0);
        glEnable(GL_COLOR_MATERIAL);
        glMatrixMode(GL_PROJECTION);
        glLoadMatrixd(ortho);
        glMatrixMode(GL_MODELVIEW);
        glTranslated(0.1, 0.05, 0.0);
        glRotated(12.5, 0.0, 0.0, 1.0);
        glScaled(0.95, 1.05, 1.0);
        glMultMatrixd(scale);
        glBegin(GL_TRIANGLES);
        glColor3ub(200, 90, 17);
        glNormal3d(0.0, 0.0, 1.0);
        glVertex3d(-0.9, -0.9, 0.5);
        glVertex3d(0.9, -0.7, -0.5);
        glVertex2d(0.0, 0.9);
        glColor4ub(30, 160, 250, 128);
        glNormal3dv(n);
        glVertex3d(-0.8, 0.6, -0.2);
        glVertex3dv(v);
        glVertex3d(0.8, 0.8, 0.2);
        glEnd();
        dump("D1", 20, 20);
        glFinish();
        bind(cb, b, GL_UNSIGNED_BYTE, 8, 8);
        glEnable(GL_DEPTH_TEST);
        glClear(GL_COLOR_BUFFER_BIT);
        glBegin(GL_TRIANGLES);
        glVertex3d(-1.0, -1.0, 0.0);
        glVertex3d(1.0, -1.0, 0.0);
        glVertex3d(0.0, 1.0, 0.0);
        glEnd();
        dump("D2", 8, 8);
        glFinish();
        return 0;
    }
    if (strcmp(mode, "none") == 0) return 0;
    if (strcmp(mode, "threads") == 0) {
        /* Two threads, each with its own context current; the contexts are made here, so their numbers are
         * known. */
        struct thread_job jobs[2];
        pthread_t threads[2];
        void* buffers[2];
        int i;
        jobs[0].ctx = context(OSMESA_RGBA);
        jobs[0].size = 10;
        jobs[0].grey = 0.25f;
        jobs[0].tag = "T1";
        jobs[1].ctx = context(OSMESA_RGBA);
        jobs[1].size = 12;
        jobs[1].grey = 0.75f;
        jobs[1].tag = "T2";
        for (i = 0; i < 2; ++i)
            if (pthread_create(&threads[i], NULL, thread_main, &jobs[i]) != 0) die("pthread_create failed");
        for (i = 0; i < 2; ++i)
            pthread_join(threads[i], &buffers[i]);
        for (i = 0; i < 2; ++i) {
            OSMesaDestroyContext(jobs[i].ctx);
            free(buffers[i]);
        }
        return 0;
    }
    if (strcmp(mode, "procaddress") == 0) {
        /* Every call through OSMesaGetProcAddress's pointers: the frame is seen only if they go through the
         * layer. */
        typedef void (*ClearColorFn)(GLfloat, GLfloat, GLfloat, GLfloat);
        typedef void (*ClearFn)(GLbitfield);
        typedef void (*BeginFn)(GLenum);
        typedef void (*Vertex2iFn)(GLint, GLint);
        typedef void (*VoidFn)(void);
        typedef void (*OrthoFn)(GLdouble, GLdouble, GLdouble, GLdouble, GLdouble, GLdouble);
        typedef void (*HintFn)(GLenum, GLenum);
        static unsigned char buffer[16 * 16 * 4];
        ClearColorFn clear_color = (ClearColorFn)OSMesaGetProcAddress("glClearColor");
        ClearFn clear = (ClearFn)OSMesaGetProcAddress("glClear");
        BeginFn begin = (BeginFn)OSMesaGetProcAddress("glBegin");
        Vertex2iFn vertex2i = (Vertex2iFn)OSMesaGetProcAddress("glVertex2i");
        VoidFn end = (VoidFn)OSMesaGetProcAddress("glEnd");
        VoidFn finish = (VoidFn)OSMesaGetProcAddress("glFinish");
        OrthoFn ortho = (OrthoFn)OSMesaGetProcAddress("glOrtho");
        HintFn hint = (HintFn)OSMesaGetProcAddress("glHint"); /* a trampoline, not a wrapper */
        if (!clear_color || !clear || !begin || !vertex2i || !end || !finish || !ortho || !hint)
            die("OSMesaGetProcAddress gave null");
        bind(context(OSMESA_RGBA), buffer, GL_UNSIGNED_BYTE, 16, 16);
        clear_color(0.0f, 0.5f, 0.5f, 1.0f);
        clear(GL_COLOR_BUFFER_BIT);
        ortho(0, 4, 0, 4, -1, 1);
        hint(GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST);
        begin(GL_TRIANGLES);
        vertex2i(0, 0);
        vertex2i(4, 0);
        vertex2i(0, 4);
        end();
        dump("1", 16, 16);
        finish();
        return 0;
    }
    if (strcmp(mode, "formats") == 0) {
        /* Every buffer format and type; prints "INDEX FORMAT TYPE saved|refused" per case, dumps the saved
         * ones. */
        static const struct {
            GLenum format, type;
            int pixel_bytes, row_length, y_up;
            const char* name;
        } cases[] = {
            {OSMESA_RGBA, GL_UNSIGNED_BYTE, 4, 0, 1, "OSMESA_RGBA GL_UNSIGNED_BYTE"},
            {OSMESA_BGRA, GL_UNSIGNED_BYTE, 4, 0, 1, "OSMESA_BGRA GL_UNSIGNED_BYTE"},
            {OSMESA_ARGB, GL_UNSIGNED_BYTE, 4, 0, 1, "OSMESA_ARGB GL_UNSIGNED_BYTE"},
            {OSMESA_RGB, GL_UNSIGNED_BYTE, 3, 0, 1, "OSMESA_RGB GL_UNSIGNED_BYTE"},
            {OSMESA_BGR, GL_UNSIGNED_BYTE, 3, 0, 1, "OSMESA_BGR GL_UNSIGNED_BYTE"},
            {OSMESA_RGB_565, GL_UNSIGNED_SHORT_5_6_5, 2, 0, 1, "OSMESA_RGB_565 GL_UNSIGNED_SHORT_5_6_5"},
            {OSMESA_RGBA, GL_UNSIGNED_SHORT, 8, 0, 1, "OSMESA_RGBA GL_UNSIGNED_SHORT"},
            {OSMESA_RGBA, GL_FLOAT, 16, 0, 1, "OSMESA_RGBA GL_FLOAT"},
            {OSMESA_RGBA, GL_UNSIGNED_BYTE, 4, 0, 0, "OSMESA_RGBA GL_UNSIGNED_BYTE OSMESA_Y_UP=0"},
            {OSMESA_RGBA, GL_UNSIGNED_BYTE, 4, 13, 1, "OSMESA_RGBA GL_UNSIGNED_BYTE OSMESA_ROW_LENGTH=13"},
            {OSMESA_BGRA, GL_UNSIGNED_BYTE, 4, 13, 0,
             "OSMESA_BGRA GL_UNSIGNED_BYTE OSMESA_ROW_LENGTH=13 OSMESA_Y_UP=0"},
            {OSMESA_RGBA, GL_FLOAT, 16, 0, 0, "OSMESA_RGBA GL_FLOAT OSMESA_Y_UP=0"},
        };
        const int width = 11, height = 7;
        size_t i;
        for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
            OSMesaContext ctx = OSMesaCreateContextExt(cases[i].format, 0, 0, 0, NULL);
            int row = cases[i].row_length ? cases[i].row_length : width;
            void* buffer = calloc((size_t)row * height, (size_t)cases[i].pixel_bytes);
            char tag[16];
            if (ctx == NULL || !OSMesaMakeCurrent(ctx, buffer, cases[i].type, width, height)) {
                printf("%zu %s refused\n", i, cases[i].name);
                if (ctx) OSMesaDestroyContext(ctx);
                free(buffer);
                continue;
            }
            if (cases[i].row_length) OSMesaPixelStore(OSMESA_ROW_LENGTH, cases[i].row_length);
            OSMesaPixelStore(OSMESA_Y_UP, cases[i].y_up);
            draw_gradient();
            snprintf(tag, sizeof tag, "F%zu", i);
            dump(tag, width, height);
            glFinish();
            printf("%zu %s saved\n", i, cases[i].name);
            OSMesaDestroyContext(ctx);
            free(buffer);
        }
        return 0;
    }
    fprintf(stderr,
            "capture_probe: unknown mode \"%s\"; give basic, exit, switch, limit, vectors, doubles, none, "
            "threads, procaddress or formats\n",
            mode);
    return 2;
}
