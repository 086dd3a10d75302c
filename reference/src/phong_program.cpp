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
        s += "        vec3 h = normalize(vp + toward_eye);\n";
        s += "        float n_dot_h = max(dot(n, h), 0.0);\n";
        s += "        float spec_factor = n_dot_vp > 0.0 ? (shininess == 0.0 ? 1.0 : pow(n_dot_h, shininess)) : 0.0;\n";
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

} // namespace ffc
