// Mesa (or any OSMesa-ABI library) as a backend: dlopen, resolve the OSMesa context API and every
// GlTable entry, render each case into a caller-owned buffer (RGBA8, then float), read coverage from
// the stencil buffer.
#include "ffconform/backend.h"
#include "ffconform/gl_table.h"
#include "ffconform/replay.h"
#include "phong_program.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>

namespace ffc {

namespace {

// The OSMesa ABI (GL/osmesa.h), declared here because the library is loaded at run time.
using OSMesaContextHandle = void*;
constexpr GLenum kOsmesaRgba = GL_RGBA; // OSMESA_RGBA == GL_RGBA
using CreateContextExtFn = OSMesaContextHandle (*)(GLenum format, GLint depth_bits, GLint stencil_bits,
                                                   GLint accum_bits, OSMesaContextHandle share);
using MakeCurrentFn = GLboolean (*)(OSMesaContextHandle, void* buffer, GLenum type, GLsizei width, GLsizei height);
using DestroyContextFn = void (*)(OSMesaContextHandle);
using GetProcAddressFn = void* (*)(const char* name);
using PushAttribFn = void (*)(GLbitfield mask);
using VoidFn = void (*)();
using SetPerPixelLightingFn = void (*)(GLboolean enable); // the shim's ffshim_set_per_pixel_lighting
using SetSpecularModelFn = void (*)(GLint model);          // the shim's ffshim_set_specular_model
constexpr GLint kShimSpecularBlinn = 0, kShimSpecularPhong = 1; // FFSHIM_SPECULAR_BLINN, _PHONG (ffshim/api.h)
constexpr GLenum kVertexProgramTwoSide = 0x8643;            // GL_VERTEX_PROGRAM_TWO_SIDE (GL 2.0)

// The GL 2.0 calls the "phong" program needs; optional (a GL 1.x library renders no phong case).
struct GlslEntryPoints {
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
constexpr const char* kGlslNames[] = {"glCreateShader",  "glShaderSource",     "glCompileShader", "glGetShaderiv",
                                      "glGetShaderInfoLog", "glCreateProgram", "glAttachShader",  "glLinkProgram",
                                      "glGetProgramiv",  "glGetProgramInfoLog", "glUseProgram",   "glDeleteShader",
                                      "glDeleteProgram"};
static_assert(sizeof(GlslEntryPoints) == sizeof(kGlslNames) / sizeof(kGlslNames[0]) * sizeof(void*));

class OsmesaBackend final : public Backend {
  public:
    ~OsmesaBackend() override {
        if (context_) destroy_context_(context_);
        // The library stays loaded: Mesa registers atexit handlers and TLS destructors.
    }

    bool open(const BackendSpec& spec, OpenError& error) {
        if (spec.kind == BackendKind::mesa) setenv("GALLIUM_DRIVER", spec.driver.c_str(), 1);
        if (spec.kind == BackendKind::shim) setenv("FFSHIM_PROFILE", spec.driver.c_str(), 1);
        handle_ = dlopen(spec.library.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle_) {
            error = {spec.kind != BackendKind::mesa, spec.name + ": cannot load the library: " + dlerror()};
            return false;
        }
        identity_.name = spec.name;
        identity_.driver = spec.kind == BackendKind::osmesa ? "" : spec.driver;
        identity_.library = loaded_path(spec.library);
        identity_.cpu_caps = arithmetic_cpu_caps();

        auto need = [&](const char* symbol) -> void* {
            void* address = dlsym(handle_, symbol);
            if (!address && error.message.empty())
                error = {true, spec.name + ": not an OSMesa library: \"" + identity_.library +
                                   "\" does not export " + symbol + "; expected a libOSMesa.so.8-compatible library"};
            return address;
        };
        auto create = reinterpret_cast<CreateContextExtFn>(need("OSMesaCreateContextExt"));
        make_current_ = reinterpret_cast<MakeCurrentFn>(need("OSMesaMakeCurrent"));
        destroy_context_ = reinterpret_cast<DestroyContextFn>(need("OSMesaDestroyContext"));
        auto get_proc = reinterpret_cast<GetProcAddressFn>(dlsym(handle_, "OSMesaGetProcAddress"));
        if (!error.message.empty()) return false;

        auto resolve = [&](const char* symbol) -> void* {
            void* address = dlsym(handle_, symbol);
            if (!address && get_proc) address = get_proc(symbol);
            if (!address && error.message.empty())
                error = {true, spec.name + ": not an OSMesa library: \"" + identity_.library +
                                   "\" provides no " + symbol + "; expected every GL 1.x entry point"};
            return address;
        };
        void** slots = gl_table_slots(gl_);
        for (int i = 0; i < kGlTableSize; ++i) slots[i] = resolve(kGlTableNames[i]);
        push_attrib_ = reinterpret_cast<PushAttribFn>(resolve("glPushAttrib"));
        pop_attrib_ = reinterpret_cast<VoidFn>(resolve("glPopAttrib"));
        if (!error.message.empty()) return false;
        bool has_glsl = true;
        void** glsl_slots = reinterpret_cast<void**>(&glsl_);
        for (std::size_t i = 0; i < sizeof(kGlslNames) / sizeof(kGlslNames[0]); ++i) {
            glsl_slots[i] = dlsym(handle_, kGlslNames[i]);
            if (!glsl_slots[i] && get_proc) glsl_slots[i] = get_proc(kGlslNames[i]);
            has_glsl = has_glsl && glsl_slots[i];
        }
        // The shim's drop-in library renders "phong" natively (it has no GLSL): its extension switches
        // per-pixel lighting on and off around the geometry. Real Mesa runs the GLSL program instead.
        auto set_per_pixel = reinterpret_cast<SetPerPixelLightingFn>(dlsym(handle_, "ffshim_set_per_pixel_lighting"));
        if (!set_per_pixel && get_proc)
            set_per_pixel = reinterpret_cast<SetPerPixelLightingFn>(get_proc("ffshim_set_per_pixel_lighting"));
        auto set_specular = reinterpret_cast<SetSpecularModelFn>(dlsym(handle_, "ffshim_set_specular_model"));
        if (!set_specular && get_proc)
            set_specular = reinterpret_cast<SetSpecularModelFn>(get_proc("ffshim_set_specular_model"));
        if (set_specular) {
            // The shim evaluates the Phong reflection model natively, per vertex and per fragment.
            set_specular_model_ = set_specular;
            extensions_.backend = this;
            extensions_.begin_specular_model = [](void* self, const PerPixelLighting& lighting) {
                static_cast<OsmesaBackend*>(self)->set_specular_model_(
                    lighting.specular_model == SpecularModel::phong ? kShimSpecularPhong : kShimSpecularBlinn);
                return true;
            };
            extensions_.end_specular_model = [](void* self) {
                static_cast<OsmesaBackend*>(self)->set_specular_model_(kShimSpecularBlinn);
            };
        }
        if (set_per_pixel) {
            set_per_pixel_lighting_ = set_per_pixel;
            extensions_.backend = this;
            extensions_.begin_per_pixel_lighting = [](void* self, const PerPixelLighting&) {
                static_cast<OsmesaBackend*>(self)->set_per_pixel_lighting_(GL_TRUE);
                return true;
            };
            extensions_.end_per_pixel_lighting = [](void* self) {
                static_cast<OsmesaBackend*>(self)->set_per_pixel_lighting_(GL_FALSE);
            };
        } else if (has_glsl) {
            extensions_.backend = this;
            extensions_.begin_per_pixel_lighting = [](void* self, const PerPixelLighting& lighting) {
                return static_cast<OsmesaBackend*>(self)->begin_phong(lighting);
            };
            extensions_.end_per_pixel_lighting = [](void* self) { static_cast<OsmesaBackend*>(self)->end_phong(); };
            if (!set_specular) {
                // Mesa: per fragment the phong program has the specular model; per vertex a vertex program does.
                extensions_.begin_specular_model = [](void* self, const PerPixelLighting& lighting) {
                    return static_cast<OsmesaBackend*>(self)->begin_specular_model(lighting);
                };
                extensions_.end_specular_model = [](void* self) { static_cast<OsmesaBackend*>(self)->end_phong(); };
            }
        }

        // 24 depth bits and 8 stencil bits: replay_case's precondition (coverage lives in the stencil).
        context_ = create(kOsmesaRgba, 24, 8, 0, nullptr);
        if (!context_) {
            error = {false, spec.name + ": OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0) failed"};
            return false;
        }
        rgba8_.assign(4 * 4 * 4, 0);
        if (!make_current_(context_, rgba8_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
            error = {false, spec.name + ": OSMesaMakeCurrent failed on a 4x4 RGBA8 buffer"};
            return false;
        }
        auto text = [&](GLenum name) {
            const GLubyte* s = gl_.GetString(name);
            return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
        };
        identity_.renderer = text(GL_RENDERER);
        identity_.version = text(GL_VERSION);
        return true;
    }

    const BackendIdentity& identity() const override { return identity_; }

    Status render_into(const scene::Scene& scene, Image& image) override {
        const int width = image.width, height = image.height;
        // The case of the last render is kept prepared: a benchmark's repeated frames of one case then time the
        // rendering, not the parsing and geometry generation that every backend would pay alike.
        if (!prepared_ || !(prepared_->scene() == scene)) {
            auto fresh = prepare_case(scene);
            if (!fresh) return Error{identity_.name + ": " + fresh.error().message};
            prepared_ = std::make_unique<PreparedCase>(std::move(*fresh));
        }
        const PreparedCase* prepared = prepared_.get();

        if (!make_current_(context_, image.rgba8.data(), GL_UNSIGNED_BYTE, width, height))
            return Error{identity_.name + ": OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                         std::to_string(height) + " RGBA8 buffer"};
        if (auto status = replay_from_initial_state(*prepared); !status) return status.error();
        gl_.ReadPixels(0, 0, width, height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, image.coverage.data());

        if (!make_current_(context_, image.rgba_float.data(), GL_FLOAT, width, height))
            return Error{identity_.name + ": OSMesaMakeCurrent failed for a float RGBA buffer"};
        if (auto status = replay_from_initial_state(*prepared); !status) return status.error();
        return Ok{};
    }

  private:
    // One context serves every case of this process (creating one costs 20 ms on llvmpipe and about
    // half a second on softpipe). Each case must still begin in GL's initial state: every piece of state
    // a replay may touch is saved by glPushAttrib(GL_ALL_ATTRIB_BITS) and the two matrix stacks' tops,
    // and restored afterwards. tests/test_reference.cpp checks that a case renders the same after any other.
    Status replay_from_initial_state(const PreparedCase& prepared) {
        while (gl_.GetError() != GL_NO_ERROR) {
        }
        gl_.MatrixMode(GL_PROJECTION);
        gl_.PushMatrix();
        gl_.MatrixMode(GL_MODELVIEW);
        gl_.PushMatrix();
        push_attrib_(GL_ALL_ATTRIB_BITS);
        Status status = replay_case(prepared, gl_, &extensions_);
        if (!status && program_) end_phong();
        if (!status && set_per_pixel_lighting_) set_per_pixel_lighting_(GL_FALSE); // not in glPushAttrib's state
        if (!status && set_specular_model_) set_specular_model_(kShimSpecularBlinn);
        pop_attrib_();
        gl_.MatrixMode(GL_PROJECTION);
        gl_.PopMatrix();
        gl_.MatrixMode(GL_MODELVIEW);
        gl_.PopMatrix();
        if (!status) return Error{identity_.name + ": " + status.error().message};
        return Ok{};
    }

    // shade_model "phong": the program for this lighting configuration, in use until end_phong. Programs
    // are kept per configuration (their source text) for the worker's life: compiling and linking one costs
    // llvmpipe ~100 ms, and a suite's phong cases share a few configurations. Values (colours, positions)
    // are GL state the program reads, so a kept program serves every case of its configuration.
    bool begin_phong(const PerPixelLighting& lighting) {
        return use_program(phong_vertex_shader(lighting), phong_fragment_shader(lighting));
    }
    // specular_model "phong" (the only model replay asks for). Per vertex: the fixed-function vertex program in
    // GLSL with the Phong reflection model (specular_vertex_shader), fragments fixed function, until end_phong.
    // Per fragment: nothing here, begin_phong's program follows with lighting.specular_model. Unlit: nothing
    // to change.
    bool begin_specular_model(const PerPixelLighting& lighting) {
        if (!lighting.per_vertex || !lighting.lighting) return true;
        if (!use_program(specular_vertex_shader(lighting), std::string())) return false;
        if (lighting.two_side) {
            gl_.Enable(kVertexProgramTwoSide); // a vertex program's back colours are used only when enabled
            two_side_ = true;
        }
        return true;
    }
    // Uses the program of these sources (no fragment shader when `fragment` is empty), linked once.
    bool use_program(std::string vertex, std::string fragment) {
        std::string key = vertex + '\0' + fragment;
        auto kept = programs_.find(key);
        if (kept == programs_.end()) {
            const GLuint program = link(vertex, fragment);
            if (!program) return false;
            kept = programs_.emplace(std::move(key), program).first;
        }
        program_ = kept->second;
        glsl_.UseProgram(program_);
        return true;
    }
    void end_phong() {
        if (!program_) return;
        glsl_.UseProgram(0); // not part of glPushAttrib's state: restored here
        program_ = 0;
        if (two_side_) gl_.Disable(kVertexProgramTwoSide);
        two_side_ = false;
    }
    GLuint link(const std::string& vertex, const std::string& fragment) {
        const bool has_fragment = !fragment.empty();
        GLuint shaders[2] = {compile(GL_VERTEX_SHADER, vertex), has_fragment ? compile(GL_FRAGMENT_SHADER, fragment) : 0};
        if (!shaders[0] || (has_fragment && !shaders[1])) {
            for (GLuint shader : shaders)
                if (shader) glsl_.DeleteShader(shader);
            return 0;
        }
        const GLuint program = glsl_.CreateProgram();
        for (GLuint shader : shaders)
            if (shader) glsl_.AttachShader(program, shader);
        glsl_.LinkProgram(program);
        for (GLuint shader : shaders)
            if (shader) glsl_.DeleteShader(shader);
        GLint linked = GL_FALSE;
        glsl_.GetProgramiv(program, GL_LINK_STATUS, &linked);
        if (linked) return program;
        char log[2048] = {};
        glsl_.GetProgramInfoLog(program, sizeof log, nullptr, log);
        std::fprintf(stderr, "ffconform: %s: the phong program did not link: %s\n", identity_.name.c_str(), log);
        glsl_.DeleteProgram(program);
        return 0;
    }
    GLuint compile(GLenum kind, const std::string& source) {
        GLuint shader = glsl_.CreateShader(kind);
        const char* text = source.c_str();
        glsl_.ShaderSource(shader, 1, &text, nullptr);
        glsl_.CompileShader(shader);
        GLint compiled = GL_FALSE;
        glsl_.GetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
        if (compiled) return shader;
        char log[2048] = {};
        glsl_.GetShaderInfoLog(shader, sizeof log, nullptr, log);
        std::fprintf(stderr, "ffconform: %s: the phong shader did not compile: %s\n", identity_.name.c_str(), log);
        glsl_.DeleteShader(shader);
        return 0;
    }

    // The file dlopen actually loaded (it searched the library path for a bare soname).
    std::string loaded_path(const std::string& fallback) const {
        link_map* map = nullptr;
        if (dlinfo(handle_, RTLD_DI_LINKMAP, &map) == 0 && map && map->l_name && *map->l_name) {
            char resolved[4096];
            if (realpath(map->l_name, resolved)) return resolved;
            return map->l_name;
        }
        return fallback;
    }

    void* handle_ = nullptr;
    OSMesaContextHandle context_ = nullptr;
    MakeCurrentFn make_current_ = nullptr;
    DestroyContextFn destroy_context_ = nullptr;
    PushAttribFn push_attrib_ = nullptr;
    VoidFn pop_attrib_ = nullptr;
    GlTable gl_;
    GlslEntryPoints glsl_;
    GlExtensions extensions_;
    GLuint program_ = 0;                               // in use between begin_phong and end_phong
    bool two_side_ = false;                            // GL_VERTEX_PROGRAM_TWO_SIDE enabled with program_
    std::unordered_map<std::string, GLuint> programs_; // kept phong programs by their source text
    std::unique_ptr<PreparedCase> prepared_;
    SetPerPixelLightingFn set_per_pixel_lighting_ = nullptr;
    SetSpecularModelFn set_specular_model_ = nullptr;
    BackendIdentity identity_;
    std::vector<std::uint8_t> rgba8_;
};

} // namespace

Image blank_image(int width, int height) {
    Image image;
    image.width = width;
    image.height = height;
    const std::size_t pixels = image.pixel_count();
    image.rgba8.assign(pixels * 4, 0);
    image.coverage.assign(pixels, 0);
    image.rgba_float.assign(pixels * 4, 0.0f);
    return image;
}

Result<Image> Backend::render(const scene::Scene& scene) {
    Image image = blank_image(scene.width, scene.height);
    if (auto status = render_into(scene, image); !status) return status.error();
    return image;
}

std::unique_ptr<Backend> open_osmesa_backend(const BackendSpec& spec, OpenError& error) {
    auto backend = std::make_unique<OsmesaBackend>();
    if (!backend->open(spec, error)) return nullptr;
    return backend;
}

} // namespace ffc
