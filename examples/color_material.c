/* Colour material: glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE) with a different glColor for each of a
 * ring of cones and octahedra; the colours rotate one place each frame (the idle callback), the specular
 * stays white. */
#include <GL/glut.h>

static int shift;

static void idle(void) {
    ++shift;
    glutPostRedisplay();
}

static void display(void) {
    static const GLfloat colours[6][3] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}, {1, 0, 1}};
    static const GLfloat white[] = {1.0f, 1.0f, 1.0f, 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -7.0f);
    glRotatef(-30.0f, 1.0f, 0.0f, 0.0f);
    glMaterialfv(GL_FRONT, GL_SPECULAR, white);
    glMaterialf(GL_FRONT, GL_SHININESS, 20.0f);
    glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    for (int i = 0; i < 6; ++i) {
        glColor3fv(colours[(i + shift) % 6]);
        glPushMatrix();
        glRotatef(60.0f * i, 0.0f, 1.0f, 0.0f);
        glTranslatef(2.0f, 0.0f, 0.0f);
        if (i % 2 == 0) {
            glRotatef(-90.0f, 1.0f, 0.0f, 0.0f);
            glutSolidCone(0.5, 1.0, 16, 4);
        } else {
            glScalef(0.6f, 0.6f, 0.6f);
            glutSolidOctahedron();
        }
        glPopMatrix();
    }
    glDisable(GL_COLOR_MATERIAL);
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-1.0 * w / h, 1.0 * w / h, -1.0, 1.0, 2.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
}

int main(int argc, char** argv) {
    static const GLfloat position[] = {1.0f, 2.0f, 3.0f, 0.0f};
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(240, 180);
    glutCreateWindow("colour material");
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glLightfv(GL_LIGHT0, GL_POSITION, position);
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutIdleFunc(idle);
    glutMainLoop();
    return 0;
}
