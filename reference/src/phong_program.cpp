#include "phong_program.h"

namespace ffc {

namespace {

bool tracks(const PerPixelLighting& p, GLenum face, GLenum term) {
    if (!p.color_material) return false;
    const bool face_ok = p.color_material_face == GL_FRONT_AND_BACK || p.color_material_face == face;
    const bool term_ok = p.color_material_mode == term ||
                         (p.color_material_mode == GL_AMBIENT_AND_DIFFUSE && (term == GL_AMBIENT || term == GL_DIFFUSE));
    return face_ok && term_ok;
}

// The material terms of one face: the interpolated colour where colour material tracks them.
std::string material_terms(const PerPixelLighting& p, GLenum face, const char* material) {
    auto term = [&](GLenum which, const char* name) {
        return tracks(p, face, which) ? std::string("ffc_color") : std::string(material) + "." + name;
    };
    return "        ma = " + term(GL_AMBIENT, "ambient") + ";\n        md = " + term(GL_DIFFUSE, "diffuse") +
           ";\n        ms = " + term(GL_SPECULAR, "specular") + ";\n        me = " + term(GL_EMISSION, "emission") +
           ";\n        shininess = " + material + ".shininess;\n";
}

} // namespace

std::string phong_vertex_shader(const PerPixelLighting&) {
    // ftransform(): the position exactly as fixed function computes it, so coverage matches flat/smooth.
    return R"(#version 120
varying vec3 ffc_eye_position;
varying vec3 ffc_eye_normal;
varying vec4 ffc_color;
void main() {
    vec4 eye = gl_ModelViewMatrix * gl_Vertex;
    ffc_eye_position = eye.xyz;
    ffc_eye_normal = gl_NormalMatrix * gl_Normal;
    ffc_color = gl_Color;
    gl_Position = ftransform();
}
)";
}

std::string phong_fragment_shader(const PerPixelLighting& p) {
    if (!p.lighting)
        return "#version 120\nvarying vec4 ffc_color;\nvoid main() { gl_FragColor = clamp(ffc_color, 0.0, 1.0); }\n";
    std::string s = R"(#version 120
varying vec3 ffc_eye_position;
varying vec3 ffc_eye_normal;
varying vec4 ffc_color;
void main() {
    // Phong shading: the interpolated normal is normalised per fragment.
    vec3 n = normalize(ffc_eye_normal);
    vec4 ma, md, ms, me;
    float shininess;
)";
    if (p.two_side) {
        s += "    if (gl_FrontFacing) {\n" + material_terms(p, GL_FRONT, "gl_FrontMaterial") + "    } else {\n" +
             material_terms(p, GL_BACK, "gl_BackMaterial") + "        n = -n;\n    }\n";
    } else {
        s += "    {\n" + material_terms(p, GL_FRONT, "gl_FrontMaterial") + "    }\n";
    }
    s += R"(    vec3 v = ffc_eye_position;
    vec3 toward_eye = )";
    s += p.local_viewer ? "normalize(-v);\n" : "vec3(0.0, 0.0, 1.0);\n";
    s += R"(    vec4 primary = me + gl_LightModel.ambient * ma;
    vec3 specular = vec3(0.0);
)";
    for (int i = 0; i < 8; ++i) {
        if (!(p.light_mask & (1u << i))) continue;
        const std::string L = "gl_LightSource[" + std::to_string(i) + "]";
        s += "    {\n";
        if (p.positional[size_t(i)]) {
            s += "        vec3 vp = " + L + ".position.xyz - v;\n        float d = length(vp);\n        vp /= d;\n";
            s += p.attenuated[size_t(i)] ? "        float att = 1.0 / (" + L + ".constantAttenuation + " + L +
                                               ".linearAttenuation * d + " + L + ".quadraticAttenuation * d * d);\n"
                                         : "        float att = 1.0;\n";
        } else {
            s += "        vec3 vp = normalize(" + L + ".position.xyz);\n        float att = 1.0;\n";
        }
        if (p.spot[size_t(i)]) {
            // The spec's cone test (>=); inside, (spot cosine)^exponent with 0^0 = 1.
            s += "        float spot_cos = dot(-vp, normalize(" + L + ".spotDirection));\n";
            s += "        if (spot_cos >= " + L + ".spotCosCutoff)\n            att *= " + L +
                 ".spotExponent == 0.0 ? 1.0 : pow(max(spot_cos, 0.0), " + L + ".spotExponent);\n";
            s += "        else\n            att = 0.0;\n";
        }
        s += "        float n_dot_vp = max(dot(n, vp), 0.0);\n";
        if (p.specular_model == SpecularModel::phong) {
            // The Phong reflection model: r = 2(n.l)n - l (n_dot_vp is clamped, which changes r only where
            // the specular term is 0 anyway), (r.v)^s; r.v is r.z for the infinite viewer's (0, 0, 1).
            s += "        vec3 r = (2.0 * n_dot_vp) * n - vp;\n";
            s += p.local_viewer ? "        float r_dot_v = max(dot(r, toward_eye), 0.0);\n"
                                : "        float r_dot_v = max(r.z, 0.0);\n";
            s += "        float spec_factor = n_dot_vp > 0.0 ? (shininess == 0.0 ? 1.0 : pow(r_dot_v, shininess)) : 0.0;\n";
        } else {
            s += "        vec3 h = normalize(vp + toward_eye);\n";
            s += "        float n_dot_h = max(dot(n, h), 0.0);\n";
            s += "        float spec_factor = n_dot_vp > 0.0 ? (shininess == 0.0 ? 1.0 : pow(n_dot_h, shininess)) : 0.0;\n";
        }
        s += "        primary += att * (" + L + ".ambient * ma + n_dot_vp * " + L + ".diffuse * md);\n";
        s += "        specular += att * spec_factor * (" + L + ".specular * ms).rgb;\n";
        s += "    }\n";
    }
    s += "    primary.a = md.a;\n";
    // Fixed function clamps each colour, then sums primary and secondary; the sum is clamped on
    // conversion to the framebuffer's format.
    s += p.separate_specular
             ? "    gl_FragColor = clamp(primary, 0.0, 1.0) + vec4(clamp(specular, 0.0, 1.0), 0.0);\n"
             : "    gl_FragColor = clamp(primary + vec4(specular, 0.0), 0.0, 1.0);\n";
    s += "}\n";
    return s;
}

namespace {

// One face's light product of light `i` for `term` (ambient, diffuse, specular): the uniform Mesa computes in
// C (gl_FrontLightProduct = STATE_LIGHTPROD, as ffvertex_prog.c reads it), or the light's colour times the
// vertex colour where colour material tracks the term.
std::string product(const PerPixelLighting& p, GLenum face, int i, GLenum term, const char* name) {
    const std::string L = "gl_LightSource[" + std::to_string(i) + "]";
    if (tracks(p, face, term)) return "(" + L + "." + name + ".rgb * gl_Color.rgb)";
    return std::string(face == GL_FRONT ? "gl_FrontLightProduct[" : "gl_BackLightProduct[") + std::to_string(i) +
           "]." + name + ".rgb";
}

// The scene colour of one face: STATE_LIGHTMODEL_SCENECOLOR, or its MAD per vertex where colour material tracks
// the ambient, diffuse or emission term (ffvertex_prog.c's get_scenecolor).
std::string scene_color(const PerPixelLighting& p, GLenum face) {
    const char* material = face == GL_FRONT ? "gl_FrontMaterial" : "gl_BackMaterial";
    if (!tracks(p, face, GL_AMBIENT) && !tracks(p, face, GL_DIFFUSE) && !tracks(p, face, GL_EMISSION))
        return std::string(face == GL_FRONT ? "gl_FrontLightModelProduct" : "gl_BackLightModelProduct") +
               ".sceneColor";
    auto term = [&](GLenum which, const char* name) {
        return tracks(p, face, which) ? std::string("gl_Color") : std::string(material) + "." + name;
    };
    return "vec4(gl_LightModel.ambient.rgb * " + term(GL_AMBIENT, "ambient") + ".rgb + " +
           term(GL_EMISSION, "emission") + ".rgb, " + term(GL_DIFFUSE, "diffuse") + ".a)";
}

// Mesa's NORMALIZE_3FV, which computes the uniforms ffvertex_prog.c reads (the directional light vector, the
// spot direction) in C: the squares summed x, y, z, then times 1 / sqrt; a vector of length 0 is left as it is (the
// macro tests the length), so a zero spot direction gives a spot cosine of 0, not 0 * inf = NaN (found by
// `ffconform fuzz` on softpipe, whose vertex colour clamp turns that NaN into black: 29 LSB;
// scenes/suites/fuzz-regressions/spot-direction-zero.json).
std::string c_normalize(const std::string& v) {
    const std::string squares = v + ".x * " + v + ".x + " + v + ".y * " + v + ".y + " + v + ".z * " + v + ".z";
    return "        if (" + squares + " != 0.0) " + v + " = " + v + " * (1.0 / sqrt(" + squares + "));\n";
}

} // namespace

std::string specular_vertex_shader(const PerPixelLighting& p) {
    std::string s = "#version 120\nvoid main() {\n    gl_Position = ftransform();\n";
    // No clamp() of the colours written: Mesa clamps vertex colours itself (GL_CLAMP_VERTEX_COLOR), as after its
    // fixed-function program, and only that clamp resolves NaN as fixed function does (llvmpipe to 1; GLSL's clamp
    // gives 0). Found by `ffconform fuzz`: attenuation (0, 0, 0) under specular_model phong was white in the shim and
    // black in the reference (scenes/suites/fuzz-regressions/specular-model-nan.json).
    if (!p.lighting) return s + "    gl_FrontColor = gl_Color;\n}\n";
    // The eye-space normal as ffvertex_prog.c transforms it: DP3 with the rows of the inverse transpose, i.e.
    // the columns of the modelview inverse; then GL_NORMALIZE or GL_RESCALE_NORMAL (lighting in eye space).
    s += R"(    vec4 V = gl_ModelViewMatrix * gl_Vertex;
    vec3 n = vec3(dot(gl_Normal, gl_ModelViewMatrixInverse[0].xyz), dot(gl_Normal, gl_ModelViewMatrixInverse[1].xyz),
                  dot(gl_Normal, gl_ModelViewMatrixInverse[2].xyz));
)";
    if (p.normalize) s += "    n = n * inversesqrt(dot(n, n));\n";
    else if (p.rescale_normal) s += "    n = n * gl_NormalScale;\n";
    if (p.local_viewer) s += "    vec3 eye_hat = V.xyz * inversesqrt(dot(V.xyz, V.xyz));\n";
    // Mesa's state key material_shininess_is_zero: without a specular power LIT degenerates (below).
    s += p.two_side ? "    bool shiny = gl_FrontMaterial.shininess != 0.0 || gl_BackMaterial.shininess != 0.0;\n"
                    : "    bool shiny = gl_FrontMaterial.shininess != 0.0;\n";
    const int faces = p.two_side ? 2 : 1;
    const GLenum face_enum[2] = {GL_FRONT, GL_BACK};
    const char* const material[2] = {"gl_FrontMaterial", "gl_BackMaterial"};
    for (int f = 0; f < faces; ++f) {
        const std::string F = std::to_string(f);
        s += "    vec4 scene" + F + " = " + scene_color(p, face_enum[f]) + ";\n";
        s += "    vec3 col0_" + F + " = scene" + F + ".rgb;\n";
        if (p.separate_specular) s += "    vec3 col1_" + F + " = vec3(0.0);\n";
    }
    const bool phong = p.specular_model == SpecularModel::phong;
    for (int i = 0; i < 8; ++i) {
        if (!(p.light_mask & (1u << i))) continue;
        const std::string L = "gl_LightSource[" + std::to_string(i) + "]";
        const bool positional = p.positional[size_t(i)], spot = p.spot[size_t(i)];
        const bool attenuated = positional && p.attenuated[size_t(i)];
        const bool has_att = spot || attenuated;
        s += "    {\n";
        if (positional) {
            s += "        vec3 VP = " + L + ".position.xyz * (1.0 / " + L + ".position.w) - V.xyz;\n";
            s += "        float d2 = dot(VP, VP);\n        float r = inversesqrt(d2);\n        VP = VP * r;\n";
        } else {
            s += "        vec3 VP = " + L + ".position.xyz;\n" + c_normalize("VP");
        }
        s += "        float att = 1.0;\n";
        if (spot) {
            // Mesa's cone test is strict, and the exponent applies to |cos|. The direction normalised twice, as
            // Mesa does in C (at glLight time and in compute_light_positions).
            s += "        vec3 spot_dir = " + L + ".spotDirection;\n" + c_normalize("spot_dir") + c_normalize("spot_dir");
            s += "        float sd = dot(-VP, spot_dir);\n";
            s += "        att = (" + L + ".spotCosCutoff < sd ? 1.0 : 0.0) * pow(abs(sd), " + L + ".spotExponent);\n";
        }
        if (attenuated) {
            // 1 / dot(k, (1, d, d^2)) with 1 = rsq(d2) * sqrt(d2), as Mesa's compiler leaves it.
            s += "        float d = sqrt(d2);\n";
            s += "        float ad = 1.0 / dot(vec3(" + L + ".constantAttenuation, " + L + ".linearAttenuation, " + L +
                 ".quadraticAttenuation), vec3(r * d, d, d * d));\n";
            s += spot ? "        att = ad * att;\n" : "        att = ad;\n";
        }
        s += "        float nl = dot(n, VP);\n";
        // y: the base of the specular power; without a specular power n.VP, as the fixed-function program.
        s += "        float y = nl;\n        if (shiny) {\n";
        if (phong) {
            s += "            vec3 R = (2.0 * nl) * n - VP;\n";
            s += p.local_viewer ? "            y = dot(R, -eye_hat);\n" : "            y = R.z;\n";
        } else {
            if (p.local_viewer) s += "            vec3 H = VP - eye_hat;\n            H = H * inversesqrt(dot(H, H));\n";
            else if (positional)
                s += "            vec3 H = VP + vec3(0.0, 0.0, 1.0);\n            H = H * inversesqrt(dot(H, H));\n";
            else s += "            vec3 H = " + L + ".halfVector.xyz;\n";
            s += "            y = dot(n, H);\n";
        }
        s += "        }\n";
        for (int f = 0; f < faces; ++f) {
            const std::string F = std::to_string(f);
            const GLenum face = face_enum[f];
            // The back face negates the dot products; the reflection vector is the same for -n.
            const std::string x = f ? "-nl" : "nl";
            const std::string yf = !f ? "y" : phong ? "(shiny ? y : -y)" : "-y";
            const std::string shininess = std::string(material[f]) + ".shininess";
            const std::string spec_acc = p.separate_specular ? "col1_" + F : "col0_" + F;
            s += "        {\n            float x = " + x + ";\n            float ly, lz;\n";
            if (has_att) {
                // LIT; with shininess 0 Mesa's exponent is the dot product itself (ffvertex_prog.c fills dots.w).
                s += "            ly = max(x, 0.0) * att;\n";
                s += "            lz = (0.0 >= x ? 0.0 : pow(max(" + yf + ", 0.0), shiny ? " + shininess +
                     " : x)) * att;\n";
                s += "            col0_" + F + " = att * " + product(p, face, i, GL_AMBIENT, "ambient") + " + col0_" +
                     F + ";\n";
            } else {
                s += "            if (shiny) {\n                ly = max(x, 0.0);\n                lz = 0.0 >= x ? 0.0 : pow(max(" +
                     yf + ", 0.0), " + shininess + ");\n            } else {\n";
                s += "                ly = max(0.0, x);\n                lz = 0.0 < x ? 1.0 : 0.0;\n            }\n";
                s += "            col0_" + F + " = " + product(p, face, i, GL_AMBIENT, "ambient") + " + col0_" + F +
                     ";\n";
            }
            s += "            col0_" + F + " = ly * " + product(p, face, i, GL_DIFFUSE, "diffuse") + " + col0_" + F +
                 ";\n";
            s += "            " + spec_acc + " = lz * " + product(p, face, i, GL_SPECULAR, "specular") + " + " +
                 spec_acc + ";\n";
            s += "        }\n";
        }
        s += "    }\n";
    }
    const char* const color[2] = {"gl_FrontColor", "gl_BackColor"};
    const char* const secondary[2] = {"gl_FrontSecondaryColor", "gl_BackSecondaryColor"};
    for (int f = 0; f < faces; ++f) {
        const std::string F = std::to_string(f);
        s += std::string("    ") + color[f] + " = vec4(col0_" + F + ", scene" + F + ".a);\n";
        if (p.separate_specular)
            s += std::string("    ") + secondary[f] + " = vec4(col1_" + F + ", 1.0);\n";
    }
    return s + "}\n";
}

} // namespace ffc
