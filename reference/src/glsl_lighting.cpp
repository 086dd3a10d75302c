// GlslLighting (glsl_lighting.h): the phong programs on a GL 2.0 library.
#include "ffconform/glsl_lighting.h"

#include "phong_program.h"

#include <GL/glext.h>

#include <cstdio>

namespace ffc {

// The GL 2.0 calls the programs need.
struct GlslLighting::EntryPoints {
    GLuint (*CreateShader)(GLenum) = nullptr;
    void (*ShaderSource)(GLuint, GLsizei, const char* const*, const GLint*) = nullptr;
    void (*CompileShader)(GLuint) = nullptr;
    void (*GetShaderiv)(GLuint, GLenum, GLint*) = nullptr;
    void (*GetShaderInfoLog)(GLuint, GLsizei, GLsizei*, char*) = nullptr;
    GLuint (*CreateProgram)() = nullptr;
    void (*AttachShader)(GLuint, GLuint) = nullptr;
    void (*LinkProgram)(GLuint) = nullptr;
    void (*GetProgramiv)(GLuint, GLenum, GLint*) = nullptr;
    void (*GetProgramInfoLog)(GLuint, GLsizei, GLsizei*, char*) = nullptr;
    void (*UseProgram)(GLuint) = nullptr;
    void (*DeleteShader)(GLuint) = nullptr;
    void (*DeleteProgram)(GLuint) = nullptr;
};

namespace {

constexpr const char* kGlslNames[] = {"glCreateShader",  "glShaderSource",     "glCompileShader", "glGetShaderiv",
                                      "glGetShaderInfoLog", "glCreateProgram", "glAttachShader",  "glLinkProgram",
                                      "glGetProgramiv",  "glGetProgramInfoLog", "glUseProgram",   "glDeleteShader",
                                      "glDeleteProgram"};
constexpr std::size_t kGlslSize = sizeof(kGlslNames) / sizeof(kGlslNames[0]);

} // namespace

std::unique_ptr<GlslLighting> GlslLighting::open(const GlLookup& lookup, const GlTable& gl, std::string name) {
    static_assert(sizeof(EntryPoints) == kGlslSize * sizeof(void*), "kGlslNames must list every entry");
    std::unique_ptr<GlslLighting> lighting(new GlslLighting());
    lighting->glsl_ = std::make_unique<EntryPoints>();
    void** slots = reinterpret_cast<void**>(lighting->glsl_.get());
    for (std::size_t i = 0; i < kGlslSize; ++i)
        if (!(slots[i] = lookup(kGlslNames[i]))) return nullptr;
    lighting->gl_ = &gl;
    lighting->name_ = std::move(name);
    return lighting;
}

// Kept programs are not deleted: the context may already be gone, and its destruction frees them.
GlslLighting::~GlslLighting() = default;

bool GlslLighting::begin_per_pixel(const PerPixelLighting& lighting) {
    return use_program(phong_vertex_shader(lighting), phong_fragment_shader(lighting));
}

bool GlslLighting::begin_per_vertex(const PerPixelLighting& lighting) {
    if (!lighting.per_vertex || !lighting.lighting) return true;
    if (!use_program(specular_vertex_shader(lighting), std::string())) return false;
    if (lighting.two_side) {
        gl_->Enable(GL_VERTEX_PROGRAM_TWO_SIDE); // a vertex program's back colours are used only when enabled
        two_side_ = true;
    }
    return true;
}

void GlslLighting::end() {
    if (!program_) return;
    glsl_->UseProgram(0); // not part of glPushAttrib's state: restored here
    program_ = 0;
    if (two_side_) gl_->Disable(GL_VERTEX_PROGRAM_TWO_SIDE);
    two_side_ = false;
}

GlExtensions GlslLighting::extensions() {
    GlExtensions e;
    e.backend = this;
    e.begin_per_pixel_lighting = [](void* self, const PerPixelLighting& lighting) {
        return static_cast<GlslLighting*>(self)->begin_per_pixel(lighting);
    };
    e.end_per_pixel_lighting = [](void* self) { static_cast<GlslLighting*>(self)->end(); };
    // Per fragment the phong program has the specular model; per vertex the vertex program does.
    e.begin_specular_model = [](void* self, const PerPixelLighting& lighting) {
        return static_cast<GlslLighting*>(self)->begin_per_vertex(lighting);
    };
    e.end_specular_model = [](void* self) { static_cast<GlslLighting*>(self)->end(); };
    return e;
}

// Uses the program of these sources (no fragment shader when `fragment` is empty), linked once.
bool GlslLighting::use_program(std::string vertex, std::string fragment) {
    std::string key = vertex + '\0' + fragment;
    auto kept = programs_.find(key);
    if (kept == programs_.end()) {
        const GLuint program = link(vertex, fragment);
        if (!program) return false;
        kept = programs_.emplace(std::move(key), program).first;
    }
    program_ = kept->second;
    glsl_->UseProgram(program_);
    return true;
}

GLuint GlslLighting::link(const std::string& vertex, const std::string& fragment) {
    const bool has_fragment = !fragment.empty();
    GLuint shaders[2] = {compile(GL_VERTEX_SHADER, vertex), has_fragment ? compile(GL_FRAGMENT_SHADER, fragment) : 0};
    if (!shaders[0] || (has_fragment && !shaders[1])) {
        for (GLuint shader : shaders)
            if (shader) glsl_->DeleteShader(shader);
        return 0;
    }
    const GLuint program = glsl_->CreateProgram();
    for (GLuint shader : shaders)
        if (shader) glsl_->AttachShader(program, shader);
    glsl_->LinkProgram(program);
    for (GLuint shader : shaders)
        if (shader) glsl_->DeleteShader(shader);
    GLint linked = GL_FALSE;
    glsl_->GetProgramiv(program, GL_LINK_STATUS, &linked);
    if (linked) return program;
    char log[2048] = {};
    glsl_->GetProgramInfoLog(program, sizeof log, nullptr, log);
    std::fprintf(stderr, "ffconform: %s: the phong program did not link: %s\n", name_.c_str(), log);
    glsl_->DeleteProgram(program);
    return 0;
}

GLuint GlslLighting::compile(GLenum kind, const std::string& source) {
    GLuint shader = glsl_->CreateShader(kind);
    const char* text = source.c_str();
    glsl_->ShaderSource(shader, 1, &text, nullptr);
    glsl_->CompileShader(shader);
    GLint compiled = GL_FALSE;
    glsl_->GetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
    if (compiled) return shader;
    char log[2048] = {};
    glsl_->GetShaderInfoLog(shader, sizeof log, nullptr, log);
    std::fprintf(stderr, "ffconform: %s: the phong shader did not compile: %s\n", name_.c_str(), log);
    glsl_->DeleteShader(shader);
    return 0;
}

} // namespace ffc
