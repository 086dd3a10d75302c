// Mesa (or any OSMesa-ABI library) as a backend: dlopen, resolve the OSMesa context API and every
// GlTable entry, render each case into a caller-owned buffer (RGBA8, then float), read coverage from
// the stencil buffer.
#include "ffconform/backend.h"
#include "ffconform/gl_resolve.h"
#include "ffconform/glsl_lighting.h"
#include "ffconform/replay.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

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
using PixelStoreiFn = void (*)(GLenum pname, GLint param);
using VoidFn = void (*)();
using SetPerPixelLightingFn = void (*)(GLboolean enable); // the shim's ffshim_set_per_pixel_lighting
using SetSpecularModelFn = void (*)(GLint model);          // the shim's ffshim_set_specular_model
constexpr GLint kShimSpecularBlinn = 0, kShimSpecularPhong = 1; // FFSHIM_SPECULAR_BLINN, _PHONG (ffshim/api.h)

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

        auto lookup = [&](const char* symbol) -> void* {
            void* address = dlsym(handle_, symbol);
            return address || !get_proc ? address : get_proc(symbol);
        };
        auto not_osmesa = [&](const std::string& what) {
            error = {true, spec.name + ": not an OSMesa library: \"" + identity_.library + "\" " + what +
                               "; expected every GL 1.x entry point"};
        };
        if (auto status = resolve_gl_table(lookup, gl_); !status) {
            not_osmesa(status.error().message);
            return false;
        }
        // Optional: the stand-in libraries of the tests have none (and pad no rows).
        pixel_store_ = reinterpret_cast<PixelStoreiFn>(lookup("glPixelStorei"));
        push_attrib_ = reinterpret_cast<PushAttribFn>(lookup("glPushAttrib"));
        pop_attrib_ = reinterpret_cast<VoidFn>(lookup("glPopAttrib"));
        if (!push_attrib_ || !pop_attrib_) {
            not_osmesa(std::string("provides no ") + (push_attrib_ ? "glPopAttrib" : "glPushAttrib"));
            return false;
        }
        // The shim's drop-in library renders "phong" natively (it has no GLSL): its extension switches
        // per-pixel lighting on and off around the geometry. Real Mesa runs the GLSL program instead.
        auto set_per_pixel = reinterpret_cast<SetPerPixelLightingFn>(lookup("ffshim_set_per_pixel_lighting"));
        auto set_specular = reinterpret_cast<SetSpecularModelFn>(lookup("ffshim_set_specular_model"));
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
        } else if (!set_specular && (glsl_ = GlslLighting::open(lookup, gl_, spec.name))) {
            // Mesa (no shim extension at all): the GLSL programs, per fragment with the specular model, per
            // vertex for the specular model alone.
            extensions_ = glsl_->extensions();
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
        // One byte per pixel, rows packed: GL pads each row to GL_PACK_ALIGNMENT (4 by default), which for a width
        // that is no multiple of 4 wrote past image.coverage (heap corruption in the worker, SIGABRT or SIGSEGV in a
        // later case; found by `ffconform fuzz`, kept as scenes/suites/fuzz-regressions/sizes.json).
        if (pixel_store_) pixel_store_(GL_PACK_ALIGNMENT, 1);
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
        if (!status && glsl_) glsl_->end();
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
    PixelStoreiFn pixel_store_ = nullptr;
    VoidFn pop_attrib_ = nullptr;
    GlTable gl_;
    std::unique_ptr<GlslLighting> glsl_; // Mesa's phong programs; null for the shim and GL 1.x libraries
    GlExtensions extensions_;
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
