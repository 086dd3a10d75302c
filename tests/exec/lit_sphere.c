/* ffconform exec's test program (issue 18): an OSMesa program of the classic kind, two frames of a lit GLU sphere.
 * Frame 1: a diffuse material, then glColorMaterial and glEnable(GL_COLOR_MATERIAL) with no glColor after them
 * (Mesa 22.3 keeps the material's diffuse; the GL text, and shim:spec, take the current colour: a recorded
 * deviation). Frame 2: the sphere again under a second, coloured spotlight. Each frame ends at glFinish.
 * Arguments: none. With "unimplemented" as argv[1] it also draws through glLogicOp (a stub of the shim); with
 * "crash-on-shim" it kills itself with SIGSEGV when the renderer is the shim's. */
#include <GL/osmesa.h>
#include <GL/glu.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { kSize = 64 };

static void sphere(void) {
    GLUquadric* q = gluNewQuadric();
    gluQuadricNormals(q, GLU_SMOOTH);
    gluSphere(q, 0.8, 24, 16);
    gluDeleteQuadric(q);
}

int main(int argc, char** argv) {
    const char* mode = argc > 1 ? argv[1] : "";
    static GLubyte buffer[kSize * kSize * 4];
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, kSize, kSize)) {
        fprintf(stderr, "lit_sphere: no OSMesa context\n");
        return 1;
    }
    if (strcmp(mode, "crash-on-shim") == 0) {
        const char* renderer = (const char*)glGetString(GL_RENDERER);
        if (renderer && strstr(renderer, "ffshim")) raise(SIGSEGV);
    }
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -3.0f);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    const GLfloat diffuse[] = {0.2f, 0.6f, 0.9f, 1.0f};
    glMaterialfv(GL_FRONT, GL_DIFFUSE, diffuse);
    glColorMaterial(GL_FRONT, GL_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    sphere();
    glFinish();

    const GLfloat position[] = {1.0f, 1.0f, 1.0f, 1.0f}, direction[] = {-1.0f, -1.0f, -2.0f};
    const GLfloat red[] = {1.0f, 0.3f, 0.2f, 1.0f};
    glLightfv(GL_LIGHT1, GL_POSITION, position);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, red);
    glLightfv(GL_LIGHT1, GL_SPOT_DIRECTION, direction);
    glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 25.0f);
    glLightf(GL_LIGHT1, GL_SPOT_EXPONENT, 4.0f);
    glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.1f);
    glEnable(GL_LIGHT1);
    if (strcmp(mode, "unimplemented") == 0) {
        glEnable(GL_COLOR_LOGIC_OP);
        glLogicOp(GL_XOR);
    }
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    sphere();
    glFinish();
    OSMesaDestroyContext(ctx);
    return 0;
}
