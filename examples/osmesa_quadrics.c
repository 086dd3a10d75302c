/* An OSMesa program in the style of Mesa's osdemo: an off-screen RGBA context, GLU quadrics (a sphere, a
 * cylinder, a disk and a partial disk) under two lights, three frames turning the scene, each ended by
 * glFinish. Given a file name, it writes the last frame there as a binary PPM, as osdemo writes its image;
 * otherwise it writes nothing. */
#include <GL/glu.h>
#include <GL/osmesa.h>

#include <stdio.h>
#include <stdlib.h>

enum { width = 240, height = 180, frames = 3 };

static void scene(float turn) {
    static const GLfloat red[] = {0.8f, 0.1f, 0.1f, 1.0f}, green[] = {0.1f, 0.7f, 0.2f, 1.0f};
    static const GLfloat blue[] = {0.2f, 0.3f, 0.9f, 1.0f}, white[] = {1.0f, 1.0f, 1.0f, 1.0f};
    GLUquadric* q = gluNewQuadric();
    gluQuadricNormals(q, GLU_SMOOTH);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glPushMatrix();
    glRotatef(20.0f, 1.0f, 0.0f, 0.0f);
    glRotatef(turn, 0.0f, 1.0f, 0.0f);
    glMaterialfv(GL_FRONT, GL_SPECULAR, white);
    glMaterialf(GL_FRONT, GL_SHININESS, 50.0f);

    glPushMatrix();
    glTranslatef(-1.4f, 0.4f, 0.0f);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, red);
    gluSphere(q, 0.8, 24, 16);
    glPopMatrix();

    glPushMatrix();
    glTranslatef(1.2f, -0.6f, 0.0f);
    glRotatef(-90.0f, 1.0f, 0.0f, 0.0f);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, green);
    gluCylinder(q, 0.5, 0.3, 1.5, 20, 6);
    glTranslatef(0.0f, 0.0f, 1.5f);
    gluDisk(q, 0.0, 0.3, 20, 2);
    glPopMatrix();

    glPushMatrix();
    glTranslatef(0.0f, -1.1f, 0.0f);
    glRotatef(-90.0f, 1.0f, 0.0f, 0.0f);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, blue);
    gluPartialDisk(q, 0.6, 2.4, 32, 3, 0.0, 270.0);
    glPopMatrix();

    glPopMatrix();
    gluDeleteQuadric(q);
}

static int write_ppm(const char* path, const unsigned char* rgba) {
    FILE* f = fopen(path, "wb");
    if (!f) return 0;
    fprintf(f, "P6\n%d %d\n255\n", width, height);
    for (int y = height - 1; y >= 0; --y)
        for (int x = 0; x < width; ++x)
            fwrite(rgba + (y * width + x) * 4, 1, 3, f);
    return fclose(f) == 0;
}

int main(int argc, char** argv) {
    static const GLfloat key[] = {1.0f, 2.0f, 3.0f, 0.0f}, fill[] = {-3.0f, 1.0f, 1.0f, 1.0f};
    static const GLfloat dim[] = {0.3f, 0.3f, 0.4f, 1.0f};
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    unsigned char* buffer = malloc(width * height * 4);
    if (!ctx || !buffer || !OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, width, height)) {
        fprintf(stderr, "osmesa_quadrics: cannot make an OSMesa context current\n");
        return 1;
    }
    glViewport(0, 0, width, height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, (double)width / height, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0.0, 1.0, 7.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glLightfv(GL_LIGHT0, GL_POSITION, key);
    glLightfv(GL_LIGHT1, GL_POSITION, fill);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, dim);
    glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.1f);
    for (int i = 0; i < frames; ++i) {
        scene(25.0f * i);
        glFinish();
    }
    if (argc > 1 && !write_ppm(argv[1], buffer)) {
        fprintf(stderr, "osmesa_quadrics: cannot write %s\n", argv[1]);
        return 1;
    }
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}
