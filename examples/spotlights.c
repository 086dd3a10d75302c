/* Spotlights with attenuation: three coloured spots over a finely divided floor, each with its own cutoff,
 * exponent and constant/linear/quadratic attenuation; a timer every 50 ms widens the cutoffs and sharpens the
 * exponents. */
#include <GL/glut.h>

static float cutoff = 20.0f, exponent = 2.0f;

static void timer(int value) {
    cutoff += 4.0f;
    exponent += 6.0f;
    glutPostRedisplay();
    glutTimerFunc(50, timer, value + 1);
}

static void spot(GLenum light, float x, const GLfloat* colour, float cut, float exp_, float kc, float kl,
                 float kq) {
    const GLfloat position[] = {x, 2.5f, 0.0f, 1.0f};
    const GLfloat direction[] = {0.0f, -1.0f, 0.0f};
    glLightfv(light, GL_DIFFUSE, colour);
    glLightfv(light, GL_SPECULAR, colour);
    glLightfv(light, GL_POSITION, position);
    glLightfv(light, GL_SPOT_DIRECTION, direction);
    glLightf(light, GL_SPOT_CUTOFF, cut);
    glLightf(light, GL_SPOT_EXPONENT, exp_);
    glLightf(light, GL_CONSTANT_ATTENUATION, kc);
    glLightf(light, GL_LINEAR_ATTENUATION, kl);
    glLightf(light, GL_QUADRATIC_ATTENUATION, kq);
    glEnable(light);
}

static void floor_quads(void) {
    const int n = 24;
    glNormal3f(0.0f, 1.0f, 0.0f);
    for (int i = 0; i < n; ++i) {
        glBegin(GL_QUAD_STRIP);
        for (int j = 0; j <= n; ++j) {
            float x = -4.0f + 8.0f * j / n;
            glVertex3f(x, 0.0f, -3.0f + 6.0f * i / n);
            glVertex3f(x, 0.0f, -3.0f + 6.0f * (i + 1) / n);
        }
        glEnd();
    }
}

static void display(void) {
    static const GLfloat red[] = {1.0f, 0.2f, 0.2f, 1.0f}, green[] = {0.2f, 1.0f, 0.2f, 1.0f};
    static const GLfloat blue[] = {0.3f, 0.3f, 1.0f, 1.0f}, white[] = {0.9f, 0.9f, 0.9f, 1.0f};
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glLoadIdentity();
    gluLookAt(0.0, 5.0, 6.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    spot(GL_LIGHT0, -2.5f, red, cutoff, exponent, 1.0f, 0.0f, 0.0f);
    spot(GL_LIGHT1, 0.0f, green, cutoff + 10.0f, exponent * 0.5f, 0.5f, 0.2f, 0.0f);
    spot(GL_LIGHT2, 2.5f, blue, cutoff + 5.0f, 1.0f, 0.2f, 0.1f, 0.08f);
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, white);
    glMaterialfv(GL_FRONT, GL_SPECULAR, white);
    glMaterialf(GL_FRONT, GL_SHININESS, 30.0f);
    floor_quads();
    glPushMatrix();
    glTranslatef(0.0f, 0.6f, 0.0f);
    glutSolidSphere(0.6, 20, 16);
    glPopMatrix();
    glutSwapBuffers();
}

static void reshape(int w, int h) {
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(45.0, (double)w / (double)h, 1.0, 30.0);
    glMatrixMode(GL_MODELVIEW);
}

int main(int argc, char** argv) {
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(240, 180);
    glutCreateWindow("spotlights");
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutTimerFunc(50, timer, 0);
    glutMainLoop();
    return 0;
}
