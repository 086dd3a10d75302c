/* The lit teapot: glutSolidTeapot under two lights (a white directional key light and a dim blue fill point
 * light), a shiny copper material, turning 10 degrees a frame. */
#include <GL/glut.h>

static float turn;

static void idle(void) {
    turn += 10.0f;
    glutPostRedisplay();
}

static void display(void) {
    static const GLfloat amb[] = {0.19f, 0.07f, 0.02f, 1.0f}, diff[] = {0.7f, 0.27f, 0.08f, 1.0f};
    static const GLfloat spec[] = {0.26f, 0.14f, 0.09f, 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glPushMatrix();
    glRotatef(20.0f, 1.0f, 0.0f, 0.0f);
    glRotatef(turn, 0.0f, 1.0f, 0.0f);
    glMaterialfv(GL_FRONT, GL_AMBIENT, amb);
    glMaterialfv(GL_FRONT, GL_DIFFUSE, diff);
    glMaterialfv(GL_FRONT, GL_SPECULAR, spec);
    glMaterialf(GL_FRONT, GL_SHININESS, 12.8f);
    glutSolidTeapot(1.0);
    glPopMatrix();
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(35.0, (double)w / (double)h, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -6.0f);
}

int main(int argc, char** argv) {
    static const GLfloat key[] = {-1.0f, 1.0f, 1.0f, 0.0f}, white[] = {1.0f, 1.0f, 1.0f, 1.0f};
    static const GLfloat fill[] = {3.0f, -1.0f, 2.0f, 1.0f}, blue[] = {0.2f, 0.2f, 0.5f, 1.0f};
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(240, 180);
    glutCreateWindow("teapot");
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glLightfv(GL_LIGHT0, GL_POSITION, key);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
    glLightfv(GL_LIGHT0, GL_SPECULAR, white);
    glLightfv(GL_LIGHT1, GL_POSITION, fill);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, blue);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutIdleFunc(idle);
    glutMainLoop();
    return 0;
}
