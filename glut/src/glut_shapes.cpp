// The shapes, solid and wire, with classic GLUT's primitive structure (docs/glut.md, "Shapes"): sphere, cone
// and cylinder by GLU quadrics with smooth normals; the cube as six quads with face normals; the torus as
// quad strips (the wire torus is the same strips in GL_LINE polygon mode, as classic GLUT drew it); the
// Platonic solids as flat- normal triangles and pentagons (wire: one line loop a face); the teapot by
// two-dimensional evaluators.
#include "glut_internal.h"
#include "glut_teapot_data.h"

#include <GL/glu.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace ffglut {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 normalized(const Vec3& a) {
    double l = std::sqrt(dot(a, a));
    return {a[0] / l, a[1] / l, a[2] / l};
}

GLUquadric* quadric(GLenum style) {
    static GLUquadric* q = gluNewQuadric();
    gluQuadricDrawStyle(q, style);
    gluQuadricNormals(q, GLU_SMOOTH);
    return q;
}

// A solid: faces of vertex indices, counter-clockwise seen from outside; each face gets its flat normal.
struct Solid {
    std::vector<Vec3> vertices;
    std::vector<std::vector<int>> faces;
};

// The face's outward normal from its first three vertices (the faces are planar and convex).
Vec3 face_normal(const Solid& s, const std::vector<int>& f) {
    return normalized(
        cross(sub(s.vertices[f[1]], s.vertices[f[0]]), sub(s.vertices[f[2]], s.vertices[f[0]])));
}

void draw_solid(const Solid& s, bool wire, const Vec3& offset = {0, 0, 0}, double scale = 1.0) {
    for (const auto& f : s.faces) {
        Vec3 n = face_normal(s, f);
        // Triangles as GL_TRIANGLES, larger faces (pentagons, rhombi) as triangle fans; wire: one line loop a
        // face.
        glBegin(wire ? GL_LINE_LOOP : (f.size() == 3 ? GL_TRIANGLES : GL_TRIANGLE_FAN));
        glNormal3d(n[0], n[1], n[2]);
        for (int i : f) {
            const Vec3& v = s.vertices[i];
            glVertex3d(offset[0] + scale * v[0], offset[1] + scale * v[1], offset[2] + scale * v[2]);
        }
        glEnd();
    }
}

// The faces of a convex solid whose vertices all lie on a sphere: for each face direction, the vertices
// farthest along it, ordered counter-clockwise about it.
std::vector<int> face_towards(const std::vector<Vec3>& vertices, const Vec3& direction) {
    double best = -1e30;
    for (const Vec3& v : vertices)
        best = std::max(best, dot(v, direction));
    std::vector<int> face;
    Vec3 centre{0, 0, 0};
    for (size_t i = 0; i < vertices.size(); ++i)
        if (dot(vertices[i], direction) > best - 1e-9) {
            face.push_back(static_cast<int>(i));
            for (int k = 0; k < 3; ++k)
                centre[k] += vertices[i][k];
        }
    for (double& c : centre)
        c /= static_cast<double>(face.size());
    // An orthonormal frame (u, w) in the face's plane; angles about `direction` sort the vertices.
    Vec3 u = normalized(sub(vertices[face[0]], centre));
    Vec3 w = cross(normalized(direction), u);
    std::sort(face.begin(), face.end(), [&](int a, int b) {
        Vec3 da = sub(vertices[a], centre), db = sub(vertices[b], centre);
        return std::atan2(dot(da, w), dot(da, u)) < std::atan2(dot(db, w), dot(db, u));
    });
    return face;
}

Solid make_solid(std::vector<Vec3> vertices, const std::vector<Vec3>& face_directions) {
    Solid s;
    s.vertices = std::move(vertices);
    for (const Vec3& d : face_directions)
        s.faces.push_back(face_towards(s.vertices, d));
    return s;
}

const double phi = (1.0 + std::sqrt(5.0)) / 2.0;

// The 12 points (0, ±a, ±b), (±a, ±b, 0), (±b, 0, ±a).
std::vector<Vec3> cyclic(double a, double b) {
    std::vector<Vec3> p;
    for (double sa : {-a, a})
        for (double sb : {-b, b}) {
            p.push_back({0, sa, sb});
            p.push_back({sa, sb, 0});
            p.push_back({sb, 0, sa});
        }
    return p;
}

std::vector<Vec3> cube_corners() {
    std::vector<Vec3> p;
    for (double x : {-1.0, 1.0})
        for (double y : {-1.0, 1.0})
            for (double z : {-1.0, 1.0})
                p.push_back({x, y, z});
    return p;
}

std::vector<Vec3> concat(std::vector<Vec3> a, const std::vector<Vec3>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

std::vector<Vec3> scaled_to_unit(std::vector<Vec3> p) {
    for (Vec3& v : p)
        v = normalized(v);
    return p;
}

const Solid& tetrahedron() { // radius 1
    static const Solid s = [] {
        const double r = 1.0 / std::sqrt(3.0);
        std::vector<Vec3> v = {{r, r, r}, {r, -r, -r}, {-r, r, -r}, {-r, -r, r}};
        std::vector<Vec3> d;
        for (const Vec3& p : v)
            d.push_back({-p[0], -p[1], -p[2]}); // each face is opposite a vertex
        return make_solid(v, d);
    }();
    return s;
}

const Solid& octahedron() { // radius 1
    static const Solid s = [] {
        std::vector<Vec3> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        std::vector<Vec3> d;
        for (double x : {-1.0, 1.0})
            for (double y : {-1.0, 1.0})
                for (double z : {-1.0, 1.0})
                    d.push_back({x, y, z});
        return make_solid(v, d);
    }();
    return s;
}

const Solid& icosahedron() { // radius 1
    // Vertices (0, ±1, ±phi) and permutations; each face faces a vertex of the dual dodecahedron.
    static const Solid s =
        make_solid(scaled_to_unit(cyclic(1.0, phi)), concat(cube_corners(), cyclic(phi, 1.0 / phi)));
    return s;
}

const Solid& dodecahedron() { // radius sqrt 3
    // Vertices (±1, ±1, ±1) and (0, ±1/phi, ±phi) and permutations, as GLUT's; faces towards (0, ±phi, ±1)
    // etc.
    static const Solid s = make_solid(concat(cube_corners(), cyclic(1.0 / phi, phi)), cyclic(phi, 1.0));
    return s;
}

const Solid& rhombic_dodecahedron() { // the cube's corners (±1/2)^3 and the axis points ±1: 12 rhombi
    static const Solid s = [] {
        std::vector<Vec3> v;
        for (double x : {-0.5, 0.5})
            for (double y : {-0.5, 0.5})
                for (double z : {-0.5, 0.5})
                    v.push_back({x, y, z});
        for (int axis = 0; axis < 3; ++axis)
            for (double sign : {-1.0, 1.0}) {
                Vec3 p{0, 0, 0};
                p[axis] = sign;
                v.push_back(p);
            }
        std::vector<Vec3>
            d; // one face per edge of the octahedron of axis points: directions (±1, ±1, 0) etc.
        for (int zero = 0; zero < 3; ++zero)
            for (double a : {-1.0, 1.0})
                for (double b : {-1.0, 1.0}) {
                    Vec3 p;
                    p[zero] = 0;
                    p[(zero + 1) % 3] = a;
                    p[(zero + 2) % 3] = b;
                    d.push_back(p);
                }
        return make_solid(v, d);
    }();
    return s;
}

void sponge(int levels, const Vec3& offset, double scale, bool wire) {
    if (levels <= 0) {
        draw_solid(tetrahedron(), wire, offset, scale);
        return;
    }
    // Four half-size tetrahedra, one at each corner.
    for (const Vec3& v : tetrahedron().vertices) {
        Vec3 o{offset[0] + 0.5 * scale * v[0], offset[1] + 0.5 * scale * v[1],
               offset[2] + 0.5 * scale * v[2]};
        sponge(levels - 1, o, 0.5 * scale, wire);
    }
}

// The cube: six quads, counter-clockwise from outside, with face normals.
void cube(double size, bool wire) {
    static const GLfloat normals[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                          {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    // Corner i is (i&1 ? +1 : -1, i&2 ? +1 : -1, i&4 ? +1 : -1).
    static const int faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                    {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
    const double h = size / 2.0;
    for (int f = 0; f < 6; ++f) {
        glBegin(wire ? GL_LINE_LOOP : GL_QUADS);
        glNormal3fv(normals[f]);
        for (int c : faces[f])
            glVertex3d(c & 1 ? h : -h, c & 2 ? h : -h, c & 4 ? h : -h);
        glEnd();
    }
}

// The torus about the z axis: `rings` quad strips around the tube, `sides` vertices each way round it.
void torus(double inner, double outer, int sides, int rings) {
    if (sides < 1 || rings < 1) return;
    const double ring_step = 2.0 * M_PI / rings, side_step = 2.0 * M_PI / sides;
    for (int i = 0; i < rings; ++i) {
        const double theta0 = i * ring_step, theta1 = (i + 1) * ring_step;
        glBegin(GL_QUAD_STRIP);
        for (int j = sides; j >= 0; --j) {
            const double p = j * side_step;
            const double cp = std::cos(p), sp = std::sin(p), dist = outer + inner * cp;
            for (double theta : {theta1, theta0}) {
                const double ct = std::cos(theta), st = std::sin(theta);
                glNormal3d(ct * cp, -st * cp, sp);
                glVertex3d(ct * dist, -st * dist, inner * sp);
            }
        }
        glEnd();
    }
}

// The teapot: each Bézier patch mapped by glMap2f and evaluated on a grid x grid mesh, normals from
// GL_AUTO_NORMAL. Rotated so the lid points up the y axis, centred, half its height `size`, as GLUT places
// it.
void teapot(int grid, double size, GLenum type) {
    glPushAttrib(GL_ENABLE_BIT | GL_EVAL_BIT | GL_POLYGON_BIT);
    glEnable(GL_AUTO_NORMAL);
    glEnable(GL_NORMALIZE);
    glEnable(GL_MAP2_VERTEX_3);
    glFrontFace(GL_CW);
    glPushMatrix();
    glRotatef(270.0f, 1.0f, 0.0f, 0.0f);
    glScaled(0.5 * size, 0.5 * size, 0.5 * size);
    glTranslatef(0.0f, 0.0f, -1.5f);
    GLfloat control[4][4][3];
    for (const auto& patch : teapot_patches) {
        for (int i = 0; i < 16; ++i)
            for (int k = 0; k < 3; ++k)
                control[i / 4][i % 4][k] = teapot_points[patch[i]][k];
        // u along a row of the patch (stride 3), v across rows (stride 12): the published winding then faces
        // out with glFrontFace(GL_CW), as GLUT's teapot is drawn.
        glMap2f(GL_MAP2_VERTEX_3, 0.0f, 1.0f, 3, 4, 0.0f, 1.0f, 12, 4, &control[0][0][0]);
        glMapGrid2f(grid, 0.0f, 1.0f, grid, 0.0f, 1.0f);
        glEvalMesh2(type, 0, grid, 0, grid);
    }
    glPopMatrix();
    glPopAttrib();
}

void not_drawn(const char* name) {
    warn_once(std::string(name) + " has no model in the headless GLUT; it draws nothing");
}

} // namespace
} // namespace ffglut

using namespace ffglut;

extern "C" {

void glutWireSphere(double radius, GLint slices, GLint stacks) {
    gluSphere(quadric(GLU_LINE), radius, slices, stacks);
}
void glutSolidSphere(double radius, GLint slices, GLint stacks) {
    gluSphere(quadric(GLU_FILL), radius, slices, stacks);
}

void glutWireCone(double base, double height, GLint slices, GLint stacks) {
    gluCylinder(quadric(GLU_LINE), base, 0.0, height, slices, stacks);
}
void glutSolidCone(double base, double height, GLint slices, GLint stacks) {
    gluCylinder(quadric(GLU_FILL), base, 0.0, height, slices, stacks);
}

void glutWireCylinder(double radius, double height, GLint slices, GLint stacks) {
    gluCylinder(quadric(GLU_LINE), radius, radius, height, slices, stacks);
}

// The tube and both ends: the bottom disk turned to face -z, the top one at z = height.
void glutSolidCylinder(double radius, double height, GLint slices, GLint stacks) {
    GLUquadric* q = quadric(GLU_FILL);
    gluCylinder(q, radius, radius, height, slices, stacks);
    glPushMatrix();
    glRotatef(180.0f, 1.0f, 0.0f, 0.0f);
    gluDisk(q, 0.0, radius, slices, 1);
    glPopMatrix();
    glPushMatrix();
    glTranslated(0.0, 0.0, height);
    gluDisk(q, 0.0, radius, slices, 1);
    glPopMatrix();
}

void glutWireCube(double size) {
    cube(size, true);
}
void glutSolidCube(double size) {
    cube(size, false);
}

void glutWireTorus(double inner, double outer, GLint sides, GLint rings) {
    glPushAttrib(GL_POLYGON_BIT);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    torus(inner, outer, sides, rings);
    glPopAttrib();
}
void glutSolidTorus(double inner, double outer, GLint sides, GLint rings) {
    torus(inner, outer, sides, rings);
}

void glutWireDodecahedron() {
    draw_solid(dodecahedron(), true);
}
void glutSolidDodecahedron() {
    draw_solid(dodecahedron(), false);
}
void glutWireOctahedron() {
    draw_solid(octahedron(), true);
}
void glutSolidOctahedron() {
    draw_solid(octahedron(), false);
}
void glutWireTetrahedron() {
    draw_solid(tetrahedron(), true);
}
void glutSolidTetrahedron() {
    draw_solid(tetrahedron(), false);
}
void glutWireIcosahedron() {
    draw_solid(icosahedron(), true);
}
void glutSolidIcosahedron() {
    draw_solid(icosahedron(), false);
}
void glutWireRhombicDodecahedron() {
    draw_solid(rhombic_dodecahedron(), true);
}
void glutSolidRhombicDodecahedron() {
    draw_solid(rhombic_dodecahedron(), false);
}

void glutWireSierpinskiSponge(int levels, double offset[3], double scale) {
    sponge(levels, {offset[0], offset[1], offset[2]}, scale, true);
}
void glutSolidSierpinskiSponge(int levels, double offset[3], double scale) {
    sponge(levels, {offset[0], offset[1], offset[2]}, scale, false);
}

void glutWireTeapot(double size) {
    teapot(10, size, GL_LINE);
}
void glutSolidTeapot(double size) {
    teapot(7, size, GL_FILL);
}

void glutWireTeacup(double) {
    not_drawn("glutWireTeacup");
}
void glutSolidTeacup(double) {
    not_drawn("glutSolidTeacup");
}
void glutWireTeaspoon(double) {
    not_drawn("glutWireTeaspoon");
}
void glutSolidTeaspoon(double) {
    not_drawn("glutSolidTeaspoon");
}

} // extern "C"
