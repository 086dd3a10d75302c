/* A wireframe overlay: a lit, filled icosahedron and dodecahedron pushed back by glPolygonOffset, then the
 * same shapes in unlit black wire on top, so every edge shows; the shapes turn 15 degrees a frame. */
#include <GL/glut.h>

static float turn;

static void idle(void) {
    turn += 15.0f;
    glutPostRedisplay();
}

static void shapes(int wire) {
    glPushMatrix();
    glTranslatef(-1.3f, 0.0f, 0.0f);
    glRotatef(turn, 0.3f, 1.0f, 0.0f);
    if (wire)
        glutWireIcosahedron();
    else
        glutSolidIcosahedron();
    glPopMatrix();
    glPushMatrix();
    glTranslatef(1.3f, 0.0f, 0.0f);
    glRotatef(-turn, 1.0f, 0.2f, 0.0f);
    glScalef(0.55f, 0.55f, 0.55f);
    if (wire)
        glutWireDodecahedron();
    else
        glutSolidDodecahedron();
    glPopMatrix();
}

static void display(void) {
    static const GLfloat teal[] = {0.2f, 0.7f, 0.6f, 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_LIGHTING);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, teal);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    shapes(0);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_LIGHTING);
    glColor3f(0.0f, 0.0f, 0.0f);
    shapes(1);
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, (double)w / (double)h, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0.0, 0.0, 6.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(240, 160);
    glutCreateWindow("wireframe overlay");
    glClearColor(0.9f, 0.9f, 0.85f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHT0);
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutIdleFunc(idle);
    glutMainLoop();
    return 0;
}
