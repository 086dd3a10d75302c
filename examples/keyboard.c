/* Keyboard input between frames: 's' toggles flat and smooth shading, 'l' toggles the second light, the arrow
 * keys turn the scene, '+' and '-' change the shininess, Escape quits. Redraws only on input, as interactive
 * demos do; under the headless GLUT, keyboard.events (FFCONFORM_GLUT_EVENTS) presses the keys. */
#include <GL/glut.h>
#include <stdlib.h>

static int smooth = 1, second_light = 0;
static float yaw = 20.0f, pitch = 15.0f, shininess = 20.0f;

static void keyboard(unsigned char key, int x, int y) {
    (void)x;
    (void)y;
    switch (key) {
    case 's':
        smooth = !smooth;
        break;
    case 'l':
        second_light = !second_light;
        break;
    case '+':
        shininess = shininess * 2.0f > 128.0f ? 128.0f : shininess * 2.0f;
        break;
    case '-':
        shininess *= 0.5f;
        break;
    case 27:
        exit(0);
    default:
        return;
    }
    glutPostRedisplay();
}

static void special(int key, int x, int y) {
    (void)x;
    (void)y;
    if (key == GLUT_KEY_LEFT)
        yaw -= 15.0f;
    else if (key == GLUT_KEY_RIGHT)
        yaw += 15.0f;
    else if (key == GLUT_KEY_UP)
        pitch -= 10.0f;
    else if (key == GLUT_KEY_DOWN)
        pitch += 10.0f;
    else
        return;
    glutPostRedisplay();
}

static void display(void) {
    static const GLfloat violet[] = {0.6f, 0.3f, 0.8f, 1.0f}, white[] = {1.0f, 1.0f, 1.0f, 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glShadeModel(smooth ? GL_SMOOTH : GL_FLAT);
    if (second_light)
        glEnable(GL_LIGHT1);
    else
        glDisable(GL_LIGHT1);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, violet);
    glMaterialfv(GL_FRONT, GL_SPECULAR, white);
    glMaterialf(GL_FRONT, GL_SHININESS, shininess);
    glPushMatrix();
    glRotatef(pitch, 1.0f, 0.0f, 0.0f);
    glRotatef(yaw, 0.0f, 1.0f, 0.0f);
    glutSolidSphere(1.0, 12, 8);
    glTranslatef(0.0f, 0.0f, 1.6f);
    glutSolidTorus(0.2, 0.6, 10, 20);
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
    glTranslatef(0.0f, 0.0f, -6.0f);
}

int main(int argc, char** argv) {
    static const GLfloat p0[] = {1.0f, 1.0f, 2.0f, 0.0f}, p1[] = {-2.0f, 0.5f, 1.0f, 1.0f};
    static const GLfloat green[] = {0.1f, 0.8f, 0.2f, 1.0f};
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(200, 160);
    glutCreateWindow("keyboard");
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glLightfv(GL_LIGHT0, GL_POSITION, p0);
    glLightfv(GL_LIGHT1, GL_POSITION, p1);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, green);
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutKeyboardFunc(keyboard);
    glutSpecialFunc(special);
    glutMainLoop();
    return 0;
}
