/* Materials: the classic grid of twelve spheres, three rows by four columns, under one light. Row 1 has no
 * ambient reflection, row 2 grey ambient, row 3 coloured ambient; column 1 diffuse only, column 2 diffuse
 * with a low- shininess specular, column 3 the same with a high shininess, column 4 diffuse with emission. */
#include <GL/glut.h>

static void init(void) {
    static const GLfloat ambient[] = {0.0f, 0.0f, 0.0f, 1.0f};
    static const GLfloat diffuse[] = {1.0f, 1.0f, 1.0f, 1.0f};
    static const GLfloat position[] = {0.0f, 3.0f, 2.0f, 0.0f};
    static const GLfloat model_ambient[] = {0.4f, 0.4f, 0.4f, 1.0f};
    glClearColor(0.0f, 0.1f, 0.1f, 0.0f);
    glEnable(GL_DEPTH_TEST);
    glShadeModel(GL_SMOOTH);
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightfv(GL_LIGHT0, GL_POSITION, position);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
}

static void sphere_at(float x, float y, const GLfloat* amb, const GLfloat* spec, float shine,
                      const GLfloat* emission) {
    static const GLfloat diffuse[] = {0.1f, 0.5f, 0.8f, 1.0f};
    glPushMatrix();
    glTranslatef(x, y, 0.0f);
    glMaterialfv(GL_FRONT, GL_AMBIENT, amb);
    glMaterialfv(GL_FRONT, GL_DIFFUSE, diffuse);
    glMaterialfv(GL_FRONT, GL_SPECULAR, spec);
    glMaterialf(GL_FRONT, GL_SHININESS, shine);
    glMaterialfv(GL_FRONT, GL_EMISSION, emission);
    glutSolidSphere(1.0, 16, 16);
    glPopMatrix();
}

static void display(void) {
    static const GLfloat none[] = {0.0f, 0.0f, 0.0f, 1.0f};
    static const GLfloat grey[] = {0.7f, 0.7f, 0.7f, 1.0f};
    static const GLfloat coloured[] = {0.8f, 0.8f, 0.2f, 1.0f};
    static const GLfloat white[] = {1.0f, 1.0f, 1.0f, 1.0f};
    static const GLfloat emission[] = {0.3f, 0.2f, 0.2f, 0.0f};
    const GLfloat* ambients[3] = {none, grey, coloured};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (int row = 0; row < 3; ++row) {
        float y = 3.0f - 3.0f * row;
        const GLfloat* amb = ambients[row];
        sphere_at(-3.75f, y, amb, none, 0.0f, none);
        sphere_at(-1.25f, y, amb, white, 5.0f, none);
        sphere_at(1.25f, y, amb, white, 100.0f, none);
        sphere_at(3.75f, y, amb, none, 0.0f, emission);
    }
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    if (w <= h * 5 / 4)
        glOrtho(-5.0, 5.0, -4.5 * h * 5 / (4.0 * w), 4.5 * h * 5 / (4.0 * w), -10.0, 10.0);
    else
        glOrtho(-5.0 * 4 * w / (5.0 * h), 5.0 * 4 * w / (5.0 * h), -4.5, 4.5, -10.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(250, 200);
    glutCreateWindow("material grid");
    init();
    glutReshapeFunc(reshape);
    glutDisplayFunc(display);
    glutIdleFunc(glutPostRedisplay);
    glutMainLoop();
    return 0;
}
