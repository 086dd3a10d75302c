// Mesa (or any OSMesa-ABI library) as a backend: dlopen, resolve the OSMesa context API and every
// GlTable entry, render each case into a caller-owned buffer (RGBA8, then float), read coverage from
// the stencil buffer.
#include "ffconform/backend.h"
#include "ffconform/gl_resolve.h"
#include "ffconform/glsl_lighting.h"
#include "ffconform/replay.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <set>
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
// OSMESAproc OSMesaGetProcAddress(const char*), OSMESAproc being void (*)(void): called through its own type (clang's
// UBSan checks the type of every indirect call).
using ProcFn = void (*)();
using GetProcAddressFn = ProcFn (*)(const char* name);
using PushAttribFn = void (*)(GLbitfield mask);
using GetIntegervFn = void (*)(GLenum pname, GLint* params);
using VoidFn = void (*)();
using DeleteListsFn = void (*)(GLuint list, GLsizei range);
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
            return address || !get_proc ? address : reinterpret_cast<void*>(get_proc(symbol));
        };
        auto not_osmesa = [&](const std::string& what) {
            error = {true, spec.name + ": not an OSMesa library: \"" + identity_.library + "\" " + what +
                               "; expected every GL 1.x entry point"};
        };
        if (auto status = resolve_gl_table(lookup, gl_); !status) {
            not_osmesa(status.error().message);
            return false;
        }
        push_attrib_ = reinterpret_cast<PushAttribFn>(lookup("glPushAttrib"));
        pop_attrib_ = reinterpret_cast<VoidFn>(lookup("glPopAttrib"));
        get_integerv_ = reinterpret_cast<GetIntegervFn>(lookup("glGetIntegerv"));
        delete_lists_ = reinterpret_cast<DeleteListsFn>(lookup("glDeleteLists"));
        // The GL 2.0 calls a call stream may make (absent ones stay null: a stream that needs one is refused).
        for (int i = 0; i < calls::kGlslTableSize; ++i)
            calls::glsl_table_slots(glsl_calls_)[i] = lookup(calls::kGlslTableNames[i]);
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
        read_coverage(width, height, image.coverage);

        if (!make_current_(context_, image.rgba_float.data(), GL_FLOAT, width, height))
            return Error{identity_.name + ": OSMesaMakeCurrent failed for a float RGBA buffer"};
        if (auto status = replay_from_initial_state(*prepared); !status) return status.error();
        return Ok{};
    }

    Status render_points_into(const scene::Scene& scene, std::span<const LitPoint> points, Image& image) override {
        if (!prepared_ || !(prepared_->scene() == scene)) {
            auto fresh = prepare_case(scene);
            if (!fresh) return Error{identity_.name + ": " + fresh.error().message};
            prepared_ = std::make_unique<PreparedCase>(std::move(*fresh));
        }
        if (!make_current_(context_, image.rgba_float.data(), GL_FLOAT, image.width, image.height))
            return Error{identity_.name + ": OSMesaMakeCurrent failed for a float RGBA buffer"};
        const PreparedCase& prepared = *prepared_;
        if (auto status = replay_from_initial_state([&] { return replay_points(prepared, gl_, &extensions_, points); });
            !status)
            return status.error();
        gl_.ReadPixels(0, 0, image.width, image.height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, image.coverage.data());
        return Ok{};
    }

    Status execute_into(const calls::Stream& stream, bool errors_after_each_call, Image& image,
                        std::vector<GLenum>& errors) override {
        const calls::Header& h = stream.header;
        if (h.depth_bits != 24 || h.stencil_bits != 8)
            return Error{identity_.name + ": the stream needs " + std::to_string(h.depth_bits) + " depth and " +
                         std::to_string(h.stencil_bits) + " stencil bits; this backend's context has 24 and 8"};
        if (image.width != h.width || image.height != h.height)
            return Error{identity_.name + ": the stream's frame is " + std::to_string(h.width) + "x" +
                         std::to_string(h.height) + ", the image " + std::to_string(image.width) + "x" +
                         std::to_string(image.height)};
        if (!make_current_(context_, image.rgba8.data(), GL_UNSIGNED_BYTE, h.width, h.height))
            return Error{identity_.name + ": OSMesaMakeCurrent failed for a " + std::to_string(h.width) + "x" +
                         std::to_string(h.height) + " RGBA8 buffer"};
        if (auto status = execute_from_initial_state(stream, errors_after_each_call ? &errors : nullptr); !status)
            return status;
        read_coverage(h.width, h.height, image.coverage);
        if (!make_current_(context_, image.rgba_float.data(), GL_FLOAT, h.width, h.height))
            return Error{identity_.name + ": OSMesaMakeCurrent failed for a float RGBA buffer"};
        return execute_from_initial_state(stream, nullptr);
    }

  private:
    // The stencil buffer (coverage) into `coverage`, one byte per pixel, rows packed. glReadPixels starts each row
    // on a multiple of GL_PACK_ALIGNMENT bytes (OpenGL 2.1, section 4.3.2), 4 in GL's initial state, which replay
    // never changes: rows of a width that is not a multiple of 4 are read padded, then copied together. Read
    // straight into `coverage`, such a frame's rows would land askew and its last rows past the end (a 6x12 frame
    // needs 94 bytes, the buffer holds 72: the worker aborted on the corrupted heap, on Mesa and on the shim alike).
    void read_coverage(int width, int height, std::vector<std::uint8_t>& coverage) {
        const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
        const std::size_t stride = (w + 3) / 4 * 4;
        if (stride == w) {
            gl_.ReadPixels(0, 0, width, height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, coverage.data());
            return;
        }
        std::vector<std::uint8_t> padded(stride * h);
        gl_.ReadPixels(0, 0, width, height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, padded.data());
        for (std::size_t y = 0; y < h; ++y)
            std::copy_n(padded.begin() + static_cast<std::ptrdiff_t>(y * stride), w,
                        coverage.begin() + static_cast<std::ptrdiff_t>(y * w));
    }

    // A stream's frame between the same saves and restores as a case's (replay_from_initial_state), and what
    // glPushAttrib does not hold undone by hand: an open glBegin, matrices pushed or popped, the stream's
    // programs.
    Status execute_from_initial_state(const calls::Stream& stream, std::vector<GLenum>* errors) {
        while (gl_.GetError() != GL_NO_ERROR) {
        }
        push_attrib_(GL_ALL_ATTRIB_BITS);
        calls::ExecuteOptions options;
        options.errors_after_each_call = errors != nullptr;
        auto result = calls::execute_stream(stream, gl_, &glsl_calls_, options);
        if (result) {
            if (result->inside_begin) gl_.End();
            if (glsl_calls_.UseProgram && (!result->programs.empty() || !result->shaders.empty()))
                glsl_calls_.UseProgram(0);
            for (GLuint p : result->programs) glsl_calls_.DeleteProgram(p);
            for (GLuint s : result->shaders) glsl_calls_.DeleteShader(s);
            if (errors) *errors = std::move(result->errors);
        }
        pop_attrib_();
        // Issue 19: the stream's texture objects deleted (glPopAttrib has bound the default texture again).
        if (result && !result->textures.empty())
            gl_.DeleteTextures(static_cast<GLsizei>(result->textures.size()), result->textures.data());
        // Every case begins with each matrix stack one identity deep: pop what the stream pushed, and load the
        // identity where it changed or popped (at depth 1 a pop only raises GL_STACK_UNDERFLOW).
        const GLenum modes[3] = {GL_PROJECTION, GL_TEXTURE, GL_MODELVIEW};
        const GLenum depths[3] = {GL_PROJECTION_STACK_DEPTH, GL_TEXTURE_STACK_DEPTH, GL_MODELVIEW_STACK_DEPTH};
        for (int m = 0; m < 3; ++m) {
            gl_.MatrixMode(modes[m]);
            for (GLint d = 0, guard = 0; get_integerv_ && guard < 64; ++guard) {
                get_integerv_(depths[m], &d);
                if (d <= 1) break;
                gl_.PopMatrix();
            }
            gl_.LoadIdentity();
        }
        gl_.MatrixMode(GL_MODELVIEW);
        undo_unpushed_state(stream);
        while (gl_.GetError() != GL_NO_ERROR) {
        }
        if (!result) return Error{identity_.name + ": " + result.error().message};
        return Ok{};
    }

    // What a stream may set that glPushAttrib(GL_ALL_ATTRIB_BITS) does not save, put back to GL's initial state so
    // that the next stream does not see it (a trace's reduction executes streams without a list's glNewList or a
    // map's glMap2f): its display lists deleted, the evaluator maps it defined back to GL's initial map (order 1
    // over [0, 1], the attribute's initial value: OpenGL 2.1, table 6.32), the unpack alignment back to 4. Issue 19:
    // the default texture's images the stream specified emptied (a texture of no image is GL's initial one), the
    // unpack row length and skips back to 0.
    void undo_unpushed_state(const calls::Stream& stream) {
        std::set<GLuint> lists;
        std::set<GLenum> maps;
        std::set<GLint> levels;
        bool unpack = false;
        for (const calls::Call& c : stream.calls) {
            const auto* first = c.args.empty() ? nullptr : std::get_if<std::int64_t>(&c.args[0]);
            if (!first) continue;
            if (c.id == calls::CallId::NewList && *first > 0) lists.insert(GLuint(*first));
            if (c.id == calls::CallId::Map2f) maps.insert(GLenum(*first));
            if (c.id == calls::CallId::PixelStorei) unpack = true;
            if (c.id == calls::CallId::TexImage2D && *first == GL_TEXTURE_2D) {
                const auto level = std::get<std::int64_t>(c.args[1]);
                if (level >= 0 && level < 16) levels.insert(GLint(level));
            }
        }
        for (GLint level : levels) gl_.TexImage2D(GL_TEXTURE_2D, level, GL_RGBA, 0, 0, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        if (delete_lists_)
            for (GLuint list : lists) delete_lists_(list, 1);
        struct InitialMap {
            GLenum target;
            GLint size;
            GLfloat value[4];
        };
        static const InitialMap kInitial[] = {
            {GL_MAP2_VERTEX_3, 3, {0, 0, 0, 1}},        {GL_MAP2_VERTEX_4, 4, {0, 0, 0, 1}},
            {GL_MAP2_NORMAL, 3, {0, 0, 1, 0}},          {GL_MAP2_COLOR_4, 4, {1, 1, 1, 1}},
            {GL_MAP2_INDEX, 1, {1, 0, 0, 0}},           {GL_MAP2_TEXTURE_COORD_1, 1, {0, 0, 0, 1}},
            {GL_MAP2_TEXTURE_COORD_2, 2, {0, 0, 0, 1}}, {GL_MAP2_TEXTURE_COORD_3, 3, {0, 0, 0, 1}},
            {GL_MAP2_TEXTURE_COORD_4, 4, {0, 0, 0, 1}},
        };
        for (const InitialMap& m : kInitial) // an illegal target defined nothing
            if (maps.count(m.target)) gl_.Map2f(m.target, 0, 1, m.size, 1, 0, 1, m.size, 1, m.value);
        // The pack state too: a captured program's glPixelStorei(GL_PACK_ALIGNMENT, 1) before its own glReadPixels
        // would misplace the coverage rows read back after the stream (read_coverage assumes 4).
        if (unpack)
            for (GLenum pname : {GL_UNPACK_ROW_LENGTH, GL_UNPACK_SKIP_ROWS, GL_UNPACK_SKIP_PIXELS, GL_PACK_ROW_LENGTH,
                                 GL_PACK_SKIP_ROWS, GL_PACK_SKIP_PIXELS})
                gl_.PixelStorei(pname, 0);
        if (unpack) gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4), gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
    }

    // One context serves every case of this process (creating one costs 20 ms on llvmpipe and about
    // half a second on softpipe). Each case must still begin in GL's initial state: every piece of state
    // a replay may touch is saved by glPushAttrib(GL_ALL_ATTRIB_BITS) and the two matrix stacks' tops,
    // and restored afterwards. tests/test_reference.cpp checks that a case renders the same after any other.
    Status replay_from_initial_state(const PreparedCase& prepared) {
        const bool textured = prepared.scene().texture.has_value();
        const Status status =
            replay_from_initial_state([&] { return replay_case(prepared, gl_, &extensions_); }, textured);
        if (prepared.scene().texture) clear_texture_images();
        return status;
    }
    // Issue 19: the default texture's images a scene's texture gave, undefined again (glPushAttrib saves a texture's
    // parameters, not its images): a later case without mipmaps must not find this one's levels.
    void clear_texture_images() {
        for (GLint level = 0; level < 15; ++level)
            gl_.TexImage2D(GL_TEXTURE_2D, level, GL_RGBA, 0, 0, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        while (gl_.GetError() != GL_NO_ERROR) {
        }
    }
    // texture_matrix: the replay may set the texture matrix (issue 19: a scene's texture), saved and restored too; only
    // then, so that an untextured case's calls stay what they were (Mesa's undefined reads in the mesa-deviations
    // cases change with the calls before them: docs/determinism.md).
    template <class Replay> Status replay_from_initial_state(Replay replay, bool texture_matrix = false) {
        while (gl_.GetError() != GL_NO_ERROR) {
        }
        if (texture_matrix) { // issue 19: a scene's texture matrix
            gl_.MatrixMode(GL_TEXTURE);
            gl_.PushMatrix();
        }
        gl_.MatrixMode(GL_PROJECTION);
        gl_.PushMatrix();
        gl_.MatrixMode(GL_MODELVIEW);
        gl_.PushMatrix();
        push_attrib_(GL_ALL_ATTRIB_BITS);
        Status status = replay();
        if (!status && glsl_) glsl_->end();
        if (!status && set_per_pixel_lighting_) set_per_pixel_lighting_(GL_FALSE); // not in glPushAttrib's state
        if (!status && set_specular_model_) set_specular_model_(kShimSpecularBlinn);
        pop_attrib_();
        if (texture_matrix) {
            gl_.MatrixMode(GL_TEXTURE);
            gl_.PopMatrix();
        }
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
    VoidFn pop_attrib_ = nullptr;
    GetIntegervFn get_integerv_ = nullptr;
    DeleteListsFn delete_lists_ = nullptr;
    GlTable gl_;
    calls::GlslTable glsl_calls_; // a call stream's GL 2.0 calls; null entries where the library has none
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

Status Backend::render_points_into(const scene::Scene&, std::span<const LitPoint>, Image&) {
    return Error{identity().name + ": this backend cannot draw a case's vertices as points"};
}

Status Backend::execute_into(const calls::Stream&, bool, Image&, std::vector<GLenum>&) {
    return Error{identity().name + ": this backend does not execute call streams"};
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
