/* A moving light: a positional light circles a lit torus and cube; the idle callback advances its angle from
 * glutGet(GLUT_ELAPSED_TIME), a turn a second, and a small unlit cube marks where it is. */
#include <GL/glut.h>
#include <math.h>

static float angle_deg;

static void idle(void) {
    angle_deg = 360.0f * (float)glutGet(GLUT_ELAPSED_TIME) / 1000.0f;
    glutPostRedisplay();
}

static void display(void) {
    static const GLfloat shiny[] = {1.0f, 1.0f, 1.0f, 1.0f};
    static const GLfloat gold[] = {0.8f, 0.6f, 0.2f, 1.0f};
    const float a = angle_deg * 3.14159265f / 180.0f;
    const GLfloat position[] = {3.0f * cosf(a), 2.5f, 3.0f * sinf(a), 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glPushMatrix();
    gluLookAt(0.0, 2.0, 6.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    glLightfv(GL_LIGHT0, GL_POSITION, position);
    glPushMatrix(); /* the light's marker */
    glTranslatef(position[0], position[1], position[2]);
    glDisable(GL_LIGHTING);
    glColor3f(1.0f, 1.0f, 0.6f);
    glutWireCube(0.2);
    glEnable(GL_LIGHTING);
    glPopMatrix();
    glMaterialfv(GL_FRONT, GL_DIFFUSE, gold);
    glMaterialfv(GL_FRONT, GL_SPECULAR, shiny);
    glMaterialf(GL_FRONT, GL_SHININESS, 40.0f);
    glPushMatrix();
    glRotatef(60.0f, 1.0f, 0.0f, 0.0f);
    glutSolidTorus(0.35, 1.2, 16, 32);
    glPopMatrix();
    glutSolidCube(0.9);
    glPopMatrix();
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, (double)w / (double)h, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(240, 180);
    glutCreateWindow("moving light");
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutIdleFunc(idle);
    glutMainLoop();
    return 0;
}
