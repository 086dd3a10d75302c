// Random legal scenes for `ffconform fuzz` (fuzz.h). Each parameter is drawn from its legal range
// (scenes/README.md) with its boundary values (the coverage table's classes: 0, 90, 128, 180, attenuation 0, colours
// of 0 and >= 1) and a few extremes (a light at a vertex or 1e30 away, tiny and huge attenuation, unnormalised and
// zero normals) given probabilities of their own, so a few hundred cases reach every class.
#include "ffconform/fuzz.h"

#include "ffconform/json.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <utility>

namespace ffc {

std::uint64_t FuzzRandom::next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

double FuzzRandom::unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

int FuzzRandom::integer(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
    return lo + static_cast<int>(next() % span); // the bias (span / 2^64) is far below anything a test sees
}

namespace {

using scene::Light;
using scene::LightSpace;
using scene::MaterialBlock;
using scene::MatrixOp;
using scene::Object;
using scene::ObjectType;
using scene::Scene;
using scene::Vec3;
using scene::Vec4;

// A number rounded to a few decimals (step 10^-k, the quotient rounded: the shortest text of the result is short), so
// that scene files read well; the generator's values are no less random for it.
double tidy(double x, double step = 1e-3) { return std::round(x / step) / std::round(1 / step); }

// Picks one of `n` outcomes with the given weights (need not sum to 1).
template <std::size_t N> std::size_t pick(FuzzRandom& rng, const std::array<double, N>& weights) {
    double total = 0;
    for (double w : weights) total += w;
    double r = rng.unit() * total;
    for (std::size_t i = 0; i < N; ++i) {
        if (r < weights[i]) return i;
        r -= weights[i];
    }
    return N - 1;
}

// A colour of one of the coverage table's classes (largest RGB component 0, in (0,1), >= 1), now and then with a
// negative component (legal: GL clamps only the lit result).
Vec4 colour(FuzzRandom& rng) {
    Vec4 c{0, 0, 0, 1};
    switch (pick<3>(rng, {0.15, 0.7, 0.15})) {
    case 0: break;
    case 1:
        for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = tidy(rng.uniform(0.0, 0.999));
        if (c[0] == 0 && c[1] == 0 && c[2] == 0) c[0] = 0.5;
        break;
    default:
        for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = tidy(rng.uniform(0.0, 1.0));
        c[static_cast<std::size_t>(rng.integer(0, 2))] = rng.chance(0.5) ? 1.0 : tidy(rng.uniform(1.0, 4.0));
        break;
    }
    if (rng.chance(0.05)) c[static_cast<std::size_t>(rng.integer(0, 2))] = -tidy(rng.uniform(0.0, 1.0));
    c[3] = rng.chance(0.8) ? 1.0 : tidy(rng.unit());
    return c;
}

// 0, 128, or between, as shininess and the spot exponent allow (the table's classes "0", "(0,128)", "128").
double exponent(FuzzRandom& rng) {
    switch (pick<4>(rng, {0.2, 0.12, 0.5, 0.18})) {
    case 0: return 0;
    case 1: return 128;
    case 2: return tidy(rng.uniform(0.0, 128.0), 0.01);
    default: return tidy(rng.uniform(0.0, 2.0), 0.01); // the steep start of x^s
    }
}

Vec3 direction(FuzzRandom& rng) {
    Vec3 d;
    do {
        for (double& x : d) x = tidy(rng.uniform(-1, 1));
    } while (d[0] == 0 && d[1] == 0 && d[2] == 0);
    return d;
}

MatrixOp op(MatrixOp::Kind kind, std::vector<double> args) { return MatrixOp{kind, std::move(args)}; }

MatrixOp random_rotate(FuzzRandom& rng) {
    Vec3 axis = direction(rng);
    return op(MatrixOp::Kind::Rotate, {tidy(rng.uniform(-180, 180), 0.25), axis[0], axis[1], axis[2]});
}

// An object's transform: rotations, a small translation, and a scale that is sometimes non-uniform (normals no
// longer unit: what GL_NORMALIZE is for), sometimes uniform (GL_RESCALE_NORMAL's case), now and then extreme.
std::vector<MatrixOp> object_transform(FuzzRandom& rng) {
    std::vector<MatrixOp> ops;
    if (rng.chance(0.5))
        ops.push_back(op(MatrixOp::Kind::Translate,
                         {tidy(rng.uniform(-0.6, 0.6)), tidy(rng.uniform(-0.6, 0.6)), tidy(rng.uniform(-0.6, 0.6))}));
    for (int n = rng.integer(0, 2); n > 0; --n) ops.push_back(random_rotate(rng));
    switch (pick<4>(rng, {0.5, 0.2, 0.25, 0.05})) {
    case 0: break;
    case 1: {
        const double s = tidy(rng.uniform(0.4, 1.6));
        ops.push_back(op(MatrixOp::Kind::Scale, {s, s, s}));
        break;
    }
    case 2:
        ops.push_back(op(MatrixOp::Kind::Scale,
                         {tidy(rng.uniform(0.3, 1.7)), tidy(rng.uniform(0.3, 1.7)), tidy(rng.uniform(0.3, 1.7))}));
        break;
    default: {
        // Extreme scales: the normal matrix scales normals by 1/s (huge or tiny before normalisation).
        const double s = rng.chance(0.5) ? 1e-3 : 1e3;
        ops.push_back(op(MatrixOp::Kind::Scale, {s, s, s}));
        ops.push_back(op(MatrixOp::Kind::Scale, {1 / s, 1 / s, 1 / s}));
        if (rng.chance(0.5)) ops.push_back(op(MatrixOp::Kind::Matrix, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                                                                       0, 0, 0, 1}));
        break;
    }
    }
    return ops;
}

// The camera: where the objects (about the origin, within ~1.5) are seen from; returns the modelview and the
// distance from the eye to the origin.
void camera(FuzzRandom& rng, Scene& s) {
    const double aspect = double(s.width) / double(s.height);
    const double d = tidy(rng.uniform(3.5, 6.0));
    switch (pick<5>(rng, {0.45, 0.15, 0.2, 0.1, 0.1})) {
    case 0:
        s.projection = {op(MatrixOp::Kind::Perspective, {tidy(rng.uniform(25, 70), 0.5), aspect, 1, 20})};
        s.modelview = {op(MatrixOp::Kind::Translate, {0, 0, -d})};
        if (rng.chance(0.5)) s.modelview.push_back(random_rotate(rng));
        break;
    case 1: {
        const double a = tidy(rng.uniform(0.25, 0.6));
        s.projection = {op(MatrixOp::Kind::Frustum, {-a * aspect, a * aspect, -a, a, 1, 20})};
        s.modelview = {op(MatrixOp::Kind::Translate, {0, 0, -d})};
        break;
    }
    case 2: {
        const double a = tidy(rng.uniform(1.5, 2.5));
        s.projection = {op(MatrixOp::Kind::Ortho, {-a * aspect, a * aspect, -a, a, -10, 10})};
        if (rng.chance(0.5)) s.modelview = {random_rotate(rng)};
        break;
    }
    case 3: // no projection: clip space is the modelview's output
        s.modelview = {op(MatrixOp::Kind::Scale, {0.45, 0.45, 0.45})};
        if (rng.chance(0.5)) s.modelview.push_back(random_rotate(rng));
        break;
    default: {
        s.projection = {op(MatrixOp::Kind::Perspective, {45, aspect, 0.5, 30})};
        Vec3 dir = direction(rng);
        const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        std::vector<double> args{tidy(dir[0] / len * d), tidy(dir[1] / len * d), tidy(dir[2] / len * d), 0, 0, 0};
        // up across the view: whichever axis is least along it
        const std::size_t least = std::abs(dir[0]) <= std::abs(dir[1]) && std::abs(dir[0]) <= std::abs(dir[2]) ? 0
                                  : std::abs(dir[1]) <= std::abs(dir[2])                                       ? 1
                                                                                                               : 2;
        Vec3 up{0, 0, 0};
        up[least] = 1;
        args.insert(args.end(), up.begin(), up.end());
        s.modelview = {op(MatrixOp::Kind::LookAt, args)};
        break;
    }
    }
}

double attenuation_value(FuzzRandom& rng) {
    switch (pick<5>(rng, {0.55, 0.25, 0.1, 0.05, 0.05})) {
    case 0: return 0;
    case 1: return tidy(rng.uniform(0.0, 0.5), 1e-4);
    case 2: return tidy(rng.uniform(0.5, 3.0));
    case 3: return 1e-6;
    default: return 1e4;
    }
}

Light light(FuzzRandom& rng, int index) {
    Light l = scene::default_light(index);
    if (rng.chance(0.6)) l.ambient = colour(rng);
    if (index != 0 || rng.chance(0.6)) l.diffuse = colour(rng);
    if (index != 0 || rng.chance(0.6)) l.specular = colour(rng);
    // Where it is: directional, positional near the objects, or an extreme (at the origin, where a plane's vertex
    // sits: VP = 0; 1e30 away: d^2 overflows float; w other than 1).
    l.position_stated = true;
    switch (pick<5>(rng, {0.35, 0.5, 0.05, 0.03, 0.07})) {
    case 0: {
        Vec3 d = direction(rng);
        l.position = {d[0], d[1], d[2], 0};
        break;
    }
    case 1:
        l.position = {tidy(rng.uniform(-3, 3)), tidy(rng.uniform(-3, 3)), tidy(rng.uniform(-1, 4)), 1};
        break;
    case 2: l.position = {0, 0, 0, 1}; break;
    case 3: l.position = {0, 0, 1e30, 1}; break;
    default:
        l.position = {tidy(rng.uniform(-3, 3)), tidy(rng.uniform(-3, 3)), tidy(rng.uniform(0, 4)),
                      rng.chance(0.5) ? tidy(rng.uniform(0.25, 4.0)) : -tidy(rng.uniform(0.25, 2.0))};
        break;
    }
    // The cone: none (180), 0, 90 or between.
    switch (pick<5>(rng, {0.45, 0.05, 0.1, 0.3, 0.1})) {
    case 0: break;
    case 1: l.spot_cutoff = 0; break;
    case 2: l.spot_cutoff = 90; break;
    case 3: l.spot_cutoff = tidy(rng.uniform(0.0, 90.0), 0.01); break;
    default: l.spot_cutoff = rng.integer(1, 89); break;
    }
    if (l.spot_cutoff == 0 && rng.chance(0.5)) l.spot_cutoff = 180; // keep cutoff 0 (a dark light) rarer
    if (rng.chance(0.7)) l.spot_exponent = exponent(rng);
    if (rng.chance(0.7)) {
        l.spot_direction_stated = true;
        switch (pick<4>(rng, {0.25, 0.6, 0.12, 0.03})) {
        case 0: l.spot_direction = {0, 0, -1}; break;
        case 1: {
            // Towards the objects (roughly), so the cone edge crosses them.
            Vec3 d = direction(rng);
            l.spot_direction = {tidy(d[0] * 0.5 - l.position[0] * 0.3), tidy(d[1] * 0.5 - l.position[1] * 0.3),
                                tidy(d[2] * 0.5 - 1.0)};
            if (l.spot_direction == Vec3{0, 0, 0}) l.spot_direction = {0, 0, -1};
            break;
        }
        case 2: { // not unit length: GL normalises it
            Vec3 d = direction(rng);
            l.spot_direction = {d[0] * 8, d[1] * 8, d[2] * 8};
            break;
        }
        default: l.spot_direction = {0, 0, 0}; break; // degenerate: normalising gives 0/0
        }
    }
    // Attenuation: GL's default (1, 0, 0), or any of its classes, zeros and extremes included.
    if (rng.chance(0.6)) {
        switch (pick<5>(rng, {0.12, 0.3, 0.3, 0.2, 0.08})) {
        case 0: l.constant_attenuation = 0; break;
        case 1: l.constant_attenuation = tidy(rng.uniform(0.0, 1.0), 1e-4); break;
        case 2: l.constant_attenuation = 1; break;
        case 3: l.constant_attenuation = tidy(rng.uniform(1.0, 4.0)); break;
        default: l.constant_attenuation = rng.chance(0.5) ? 1e-6 : 1e4; break;
        }
        l.linear_attenuation = attenuation_value(rng);
        l.quadratic_attenuation = attenuation_value(rng);
    }
    // The modelview in force at glLight(POSITION / SPOT_DIRECTION).
    switch (pick<3>(rng, {0.35, 0.45, 0.2})) {
    case 0: l.space = LightSpace::Eye; break;
    case 1: l.space = LightSpace::Camera; break;
    default:
        l.space = LightSpace::Ops;
        l.space_ops = {op(MatrixOp::Kind::Translate, {0, 0, -tidy(rng.uniform(2, 6))})};
        if (rng.chance(0.6)) l.space_ops.push_back(random_rotate(rng));
        if (rng.chance(0.2)) l.space_ops.push_back(op(MatrixOp::Kind::Scale, {2, 0.5, 1}));
        break;
    }
    if (l.space == LightSpace::Eye && l.position[3] != 0 && rng.chance(0.7))
        l.position[2] -= 4; // eye coordinates: near the objects, which sit about 4 in front of the eye
    return l;
}

MaterialBlock material_block(FuzzRandom& rng) {
    MaterialBlock m;
    if (rng.chance(0.5)) m.ambient = colour(rng);
    if (rng.chance(0.6)) m.diffuse = colour(rng);
    if (rng.chance(0.6)) m.specular = colour(rng);
    if (rng.chance(0.3)) m.emission = colour(rng);
    if (rng.chance(0.7)) m.shininess = exponent(rng);
    return m;
}

Vec3 point(FuzzRandom& rng, double r) { return {tidy(rng.uniform(-r, r)), tidy(rng.uniform(-r, r)), tidy(rng.uniform(-r, r))}; }

Object object(FuzzRandom& rng) {
    Object o;
    o.type = static_cast<ObjectType>(pick<7>(rng, {0.2, 0.2, 0.12, 0.12, 0.1, 0.12, 0.14}));
    o.transform = object_transform(rng);
    o.normals = static_cast<scene::NormalKind>(pick<3>(rng, {0.2, 0.2, 0.6}));
    if (rng.chance(0.25)) o.color = colour(rng);
    if (rng.chance(0.3)) o.vertex_colors = static_cast<scene::VertexColors>(rng.integer(1, 3));
    switch (o.type) {
    case ObjectType::Plane:
        o.plane_size = {tidy(rng.uniform(1, 3)), tidy(rng.uniform(1, 3))};
        o.plane_divisions = {rng.integer(1, 12), rng.integer(1, 12)};
        break;
    case ObjectType::Sphere:
        o.radius = tidy(rng.uniform(0.5, 1.3));
        o.slices = rng.integer(3, 20);
        o.stacks = rng.integer(2, 12);
        break;
    case ObjectType::Cylinder:
    case ObjectType::Cone:
        o.radius = tidy(rng.uniform(0.3, 1.0));
        o.top_radius = o.type == ObjectType::Cone ? (rng.chance(0.7) ? 0.0 : tidy(rng.uniform(0, 0.5))) :
                       rng.chance(0.6) ? o.radius : tidy(rng.uniform(0, 1.0));
        if (rng.chance(0.1)) o.radius = 0; // legal while top_radius > 0: an upside-down cone
        if (o.radius == 0 && o.top_radius == 0) o.top_radius = 0.5;
        o.height = tidy(rng.uniform(0.5, 2.0));
        o.slices = rng.integer(3, 20);
        o.stacks = rng.integer(1, 6);
        o.caps = rng.chance(0.6);
        break;
    case ObjectType::Torus:
        o.major_radius = tidy(rng.uniform(0.5, 1.0));
        o.minor_radius = tidy(rng.uniform(0.1, 0.45));
        o.rings = rng.integer(3, 16);
        o.sides = rng.integer(3, 10);
        break;
    case ObjectType::Cube:
        o.cube_size = tidy(rng.uniform(0.6, 1.8));
        o.cube_divisions = rng.integer(1, 4);
        break;
    case ObjectType::BezierPatch: break; // evaluators: not generated by the fuzzer (pick<7> above)
    case ObjectType::Triangles: {
        const int triangles = rng.integer(1, 6);
        for (int t = 0; t < 3 * triangles; ++t) o.positions.push_back(point(rng, 1.2));
        // Normals given (unnormalised, now and then zero), or the face's, or the vertex average.
        const std::size_t kind = pick<3>(rng, {0.5, 0.3, 0.2});
        if (kind == 0) {
            for (std::size_t v = 0; v < o.positions.size(); ++v) {
                Vec3 n = direction(rng);
                if (rng.chance(0.2)) n = {n[0] * 3, n[1] * 3, n[2] * 3};
                if (rng.chance(0.03)) n = {0, 0, 0};
                o.given_normals.push_back(n);
            }
            o.normals = scene::NormalKind::Analytic;
        } else {
            o.normals = kind == 1 ? scene::NormalKind::Face : scene::NormalKind::VertexAverage;
        }
        if (rng.chance(0.4)) {
            o.vertex_colors = scene::VertexColors::None;
            for (std::size_t v = 0; v < o.positions.size(); ++v) o.colors.push_back(colour(rng));
        }
        break;
    }
    }
    return o;
}

// The whole scene: the frame, the camera, lighting, the light model, materials, colour material, normal
// handling, shading, then the objects.
Scene random_scene(FuzzRandom& rng) {
    Scene s;
    switch (pick<3>(rng, {0.85, 0.1, 0.05})) {
    case 0: s.width = rng.integer(16, 40); s.height = rng.integer(16, 40); break;
    case 1: s.width = rng.integer(1, 8); s.height = rng.integer(1, 8); break;
    default: s.width = s.height = 64; break;
    }
    if (rng.chance(0.2)) s.clear_color = colour(rng);
    s.depth_test = rng.chance(0.6);
    if (rng.chance(0.15)) {
        static constexpr GLenum kFuncs[] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
        s.depth_func = kFuncs[rng.integer(0, 7)];
    }
    if (rng.chance(0.2)) {
        static constexpr GLenum kModes[] = {GL_FRONT, GL_BACK, GL_FRONT_AND_BACK};
        s.cull_face = true;
        s.cull_mode = kModes[pick<3>(rng, {0.3, 0.6, 0.1})];
    }
    if (rng.chance(0.2)) s.front_face = GL_CW;
    camera(rng, s);

    s.lighting = rng.chance(0.92);
    if (s.lighting) {
        // How many lights: mostly a few, sometimes none or all eight; at any of the eight indices.
        const int count = static_cast<int>(pick<9>(rng, {0.04, 0.3, 0.2, 0.12, 0.08, 0.06, 0.05, 0.05, 0.1}));
        std::array<int, 8> indices{0, 1, 2, 3, 4, 5, 6, 7};
        for (int i = 7; i > 0; --i) std::swap(indices[static_cast<std::size_t>(i)], indices[static_cast<std::size_t>(rng.integer(0, i))]);
        for (int i = 0; i < count; ++i) s.lights.push_back(light(rng, indices[static_cast<std::size_t>(i)]));
        if (rng.chance(0.5)) s.light_model_ambient = colour(rng);
        s.local_viewer = rng.chance(0.35);
        s.two_side = rng.chance(0.35);
        s.separate_specular = rng.chance(0.3);
        if (rng.chance(0.3)) s.material_front_and_back = material_block(rng);
        if (rng.chance(0.6)) s.material_front = material_block(rng);
        if (rng.chance(s.two_side ? 0.7 : 0.2)) s.material_back = material_block(rng);
        if (rng.chance(0.35)) {
            static constexpr GLenum kFaces[] = {GL_FRONT_AND_BACK, GL_FRONT, GL_BACK};
            static constexpr GLenum kModes[] = {GL_AMBIENT_AND_DIFFUSE, GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_EMISSION};
            s.color_material = true;
            s.color_material_face = kFaces[rng.integer(0, 2)];
            s.color_material_mode = kModes[rng.integer(0, 4)];
        }
        s.normalize = rng.chance(0.35);
        s.rescale_normal = rng.chance(0.3);
        if (rng.chance(0.2)) s.specular_model = Scene::Specular::Phong;
    }
    s.shade_model = static_cast<Scene::Shade>(pick<3>(rng, {0.5, 0.3, 0.2}));
    if (rng.chance(0.5)) s.color = colour(rng);
    for (int n = static_cast<int>(pick<3>(rng, {0.6, 0.3, 0.1})) + 1; n > 0; --n) s.objects.push_back(object(rng));
    // Lines and points (issue 17), from a stream of their own so that every earlier key keeps its value.
    FuzzRandom lp(rng.next());
    for (Object& o : s.objects)
        if (lp.chance(0.2)) o.primitive = static_cast<scene::Primitive>(lp.integer(1, 4));
    static constexpr double kWidths[] = {1, 1.5, 2, 2.5, 3, 5};
    if (lp.chance(0.4)) s.line_width = kWidths[lp.integer(0, 5)];
    if (lp.chance(0.4)) s.point_size = kWidths[lp.integer(0, 5)];
    if (lp.chance(0.2)) {
        s.stipple_factor = lp.integer(1, 4);
        s.stipple_pattern = lp.integer(1, 65535);
    }
    // Issue 17: user clip planes, drawn last so that the scenes before them are those of earlier versions.
    if (rng.chance(0.15)) {
        const int count = rng.chance(0.7) ? 1 : 2;
        const int first = rng.integer(0, 6);
        for (int i = 0; i < count; ++i) {
            scene::ClipPlane c;
            c.index = first + i;
            for (auto& e : c.equation) e = tidy(rng.uniform(-1.0, 1.0));
            s.clip_planes.push_back(c);
        }
    }
    if (rng.chance(0.1)) {
        const int x = rng.integer(-4, s.width), y = rng.integer(-4, s.height);
        s.scissor = std::array<int, 4>{x, y, rng.integer(0, s.width + 4), rng.integer(0, s.height + 4)};
    }
    // Issue 17: fog (not with per-pixel lighting, whose Mesa reference is a GLSL program without fog).
    if (s.shade_model != scene::Scene::Shade::Phong && rng.chance(0.1)) {
        scene::Fog f;
        f.mode = static_cast<scene::Fog::Mode>(rng.integer(0, 2));
        f.density = tidy(rng.uniform(0.0, 1.0));
        f.start = tidy(rng.uniform(-2.0, 6.0));
        f.end = tidy(rng.uniform(-2.0, 12.0));
        for (int i = 0; i < 4; ++i) f.color[static_cast<std::size_t>(i)] = tidy(rng.uniform(0.0, 1.0));
        s.fog = f;
    }
    // Issue 17: the alpha test and polygon stipple, from a stream of their own. No all-zero pattern (softpipe's frame
    // of one is not defined), and a stippled scene's height a multiple of 32 (Mesa flips the pattern's rows for the
    // height only when the pattern changes: docs/mesa-facts.md, "Alpha test and polygon stipple").
    FuzzRandom ft(rng.next());
    if (ft.chance(0.3)) {
        static constexpr GLenum kFuncs[] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
        static constexpr double kRefs[] = {-0.5, 0, 0.25, 0.5, 0.75, 1, 1.5};
        s.alpha_test = scene::AlphaTestSpec{kFuncs[ft.integer(0, 7)], kRefs[ft.integer(0, 6)]};
    }
    if (ft.chance(0.15)) {
        static constexpr const char* kPatterns[] = {"one", "halftone", "checker", "diagonal"};
        s.polygon_stipple = scene::named_stipple(kPatterns[ft.integer(0, 3)]);
        s.height = std::max(32, (s.height + 31) / 32 * 32);
    }
    // Issue 17: blending, from a stream of its own: any factor pair and equation, the constant colour where a factor
    // reads it.
    FuzzRandom fb(rng.next());
    if (fb.chance(0.2)) {
        constexpr int kFactors = static_cast<int>(std::size(scene::kBlendFactors));
        constexpr int kEquations = static_cast<int>(std::size(scene::kBlendEquations));
        scene::Blend b;
        b.src = b.src_alpha = scene::kBlendFactors[fb.integer(0, kFactors - 1)].value;
        b.dst = b.dst_alpha = scene::kBlendFactors[fb.integer(0, kFactors - 1)].value;
        if (fb.chance(0.3)) b.dst_alpha = scene::kBlendFactors[fb.integer(0, kFactors - 1)].value;
        b.equation = b.equation_alpha = scene::kBlendEquations[fb.integer(0, kEquations - 1)].value;
        auto constant = [](GLenum f) { return f >= 0x8001 && f <= 0x8004; };
        if (constant(b.src) || constant(b.dst) || constant(b.dst_alpha))
            b.color = scene::Vec4{tidy(fb.uniform(0.0, 1.0)), tidy(fb.uniform(0.0, 1.0)), tidy(fb.uniform(0.0, 1.0)),
                                  tidy(fb.uniform(0.0, 1.0))};
        s.blend = b;
    }
    // Issue 17: polygon mode per face, and an offset of the unfilled faces.
    if (rng.chance(0.15)) {
        constexpr GLenum kModes[] = {GL_FILL, GL_LINE, GL_POINT};
        s.polygon_front = kModes[rng.integer(0, 2)];
        s.polygon_back = kModes[rng.integer(0, 2)];
        if (rng.chance(0.5)) {
            ffc::scene::PolygonOffset p;
            p.units = rng.integer(-1000, 0);
            p.line = p.point = true;
            p.fill = p.units <= -500; // the filled faces too, half the time (no further draw of the generator)
            s.polygon_offset = p;
        }
    }
    return s;
}

// The per-case seed: the run's seed and the case's index mixed, so case K does not depend on the cases before it.
std::uint64_t case_seed(std::uint64_t seed, std::uint64_t index) {
    FuzzRandom mix(seed ^ (index * 0xd1b54a32d192ed03ull));
    mix.next();
    return mix.next() ^ index;
}

} // namespace

std::string fuzz_case_id(std::uint64_t seed, std::uint64_t index) {
    return "fuzz/seed=" + std::to_string(seed) + "/i=" + std::to_string(index);
}

Result<scene::Scene> fuzz_scene(std::uint64_t seed, std::uint64_t index) {
    FuzzRandom rng(case_seed(seed, index));
    Scene s = random_scene(rng);
    s.name = "fuzz_s" + std::to_string(seed) + "_i" + std::to_string(index);
    const std::string origin = fuzz_case_id(seed, index);
    if (const std::string deviation = known_mesa_deviation(s); !deviation.empty())
        s.isolate = "Mesa 22.3 reads a value GL leaves undefined here (scenes/suites/mesa-deviations/" + deviation +
                    "): the frame depends on the case the worker rendered before";
    // The scene as its file would give it: to_dom, then the one parser (a generator bug is an Error here, not a
    // case that no file could hold).
    auto parsed = scene::parse_scene(scene::to_dom(s), origin, s.name);
    if (!parsed) return Error{"fuzz: generated an illegal scene (a bug in scenes/src/fuzz.cpp): " + parsed.error().message};
    return parsed;
}

Result<Case> fuzz_case(std::uint64_t seed, std::uint64_t index) {
    auto s = fuzz_scene(seed, index);
    if (!s) return s.error();
    if (s->shade_model == Scene::Shade::Phong) s->tolerance.max_lsb = 1;
    return make_case(std::make_shared<const Scene>(std::move(*s)), fuzz_case_id(seed, index), "fuzz");
}

Result<std::vector<Case>> fuzz_cases(std::uint64_t seed, std::uint64_t count) {
    std::vector<Case> cases;
    cases.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t i = 0; i < count; ++i) {
        auto c = fuzz_case(seed, i);
        if (!c) return c.error();
        cases.push_back(std::move(*c));
    }
    return cases;
}

std::string known_mesa_deviation(const scene::Scene& s) {
    // glColorMaterial(GL_BACK, ...) under two-sided lighting: Mesa 22.3 reads green and blue of the back colour from
    // a value GL leaves undefined (shim/README.md, "Where Mesa 22.3 departs from the spec").
    if (s.lighting && s.two_side && s.color_material && s.color_material_face == GL_BACK) return "color-material-back";
    return "";
}

} // namespace ffc
