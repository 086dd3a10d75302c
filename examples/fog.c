/* Fog over a row of objects receding from the viewer: frame 1 GL_LINEAR, frame 2 GL_EXP, frame 3 GL_EXP2 (the
 * idle callback moves to the next mode), with a grey fog colour that is also the clear colour. */
#include <GL/glut.h>

static const GLint modes[3] = {GL_LINEAR, GL_EXP, GL_EXP2};
static int mode;
static int drawn;

static void idle(void) {
    if (drawn) {
        mode = (mode + 1) % 3;
        drawn = 0;
        glutPostRedisplay();
    }
}

static void display(void) {
    static const GLfloat fog_colour[] = {0.5f, 0.5f, 0.55f, 1.0f};
    static const GLfloat orange[] = {0.9f, 0.5f, 0.1f, 1.0f};
    glFogi(GL_FOG_MODE, modes[mode]);
    glFogfv(GL_FOG_COLOR, fog_colour);
    glFogf(GL_FOG_DENSITY, 0.12f);
    glFogf(GL_FOG_START, 3.0f);
    glFogf(GL_FOG_END, 16.0f);
    glHint(GL_FOG_HINT, GL_DONT_CARE);
    glEnable(GL_FOG);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, orange);
    for (int i = 0; i < 5; ++i) {
        glPushMatrix();
        glTranslatef(-2.0f + 1.2f * i, -0.5f, -4.0f - 2.5f * i);
        glutSolidSphere(0.6, 20, 14);
        glTranslatef(0.0f, 1.4f, 0.0f);
        glutSolidCube(0.8);
        glPopMatrix();
    }
    drawn = 1;
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(45.0, (double)w / (double)h, 1.0, 30.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

int main(int argc, char** argv) {
    static const GLfloat position[] = {-1.0f, 1.0f, 1.0f, 0.0f};
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(240, 160);
    glutCreateWindow("fog");
    glClearColor(0.5f, 0.5f, 0.55f, 1.0f);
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
