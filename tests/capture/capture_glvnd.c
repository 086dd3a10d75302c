/* A program of tests/capture linked as GLUT programs are (-lGL first): its gl* calls bind to glvnd's libGL
   unless LD_PRELOAD puts an OSMesa library (and the capture layer) ahead of it. Dumps its own glReadPixels as
   readpixels-1.rgba, then glFinish. */
#include <GL/osmesa.h>

#include <stdio.h>

int main(void) {
    static unsigned char buffer[24 * 24 * 4], pixels[24 * 24 * 4];
    FILE* f;
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (ctx == NULL || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, 24, 24)) {
        fprintf(stderr, "capture_glvnd: no OSMesa context\n");
        return 2;
    }
    glClearColor(0.0f, 0.0f, 0.25f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glBegin(GL_TRIANGLES);
    glColor3f(1.0f, 0.5f, 0.0f);
    glVertex2f(-0.8f, -0.8f);
    glVertex2f(0.8f, -0.8f);
    glVertex2f(0.0f, 0.8f);
    glEnd();
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, 24, 24, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    f = fopen("readpixels-1.rgba", "wb");
    if (f == NULL || fwrite(pixels, 1, sizeof pixels, f) != sizeof pixels) return 2;
    fclose(f);
    glFinish();
    OSMesaDestroyContext(ctx);
    return 0;
}
