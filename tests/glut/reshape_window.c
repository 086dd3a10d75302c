/* A GLUT program that clears its window at start-up and then asks for another size before the main loop, as
 * classic demos do (glutReshapeWindow after glutCreateWindow): the headless GLUT gives the window a new
 * buffer in its first pass, while a capture layer (ffconform exec) still has the first buffer as the frame to
 * save there. Lit, so the frames are worth comparing; 320x240 at first, then 512x400. */
#include <GL/glut.h>

static int frame;

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, (double)w / h, 1.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
}

static void display(void) {
    static const GLfloat diffuse[4] = {0.9f, 0.5f, 0.2f, 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -4.0f);
    glMaterialfv(GL_FRONT, GL_DIFFUSE, diffuse);
    glutSolidSphere(1.0 + 0.1 * frame++, 24, 16);
    glutSwapBuffers();
    glutPostRedisplay();
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(320, 240);
    glutCreateWindow("reshape_window");
    glClearColor(0.1f, 0.2f, 0.3f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glutReshapeWindow(512, 400);
    glutReshapeFunc(reshape);
    glutDisplayFunc(display);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_DEPTH_TEST);
    glutMainLoop();
    return 0;
}
