// The OSMesa context API, the current-context pointer, profile selection and name lookup.
#include "gl_common.h"
#include "osmesa_api.h"

#include "ffshim/api.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

// Defined in the drop-in only (stubs.cpp): OSMesaGetProcAddress's stubs.
extern "C" [[gnu::weak]] void* ffshim_unimplemented_entry_point(const char* name) noexcept;

namespace ffshim::api {

constinit thread_local osmesa_context* t_current = nullptr;

void set_current(osmesa_context* ctx) noexcept { t_current = ctx; }

void apply_profile(osmesa_context* c, Profile p) {
    c->arithmetic.profile = p;
    // From the caps decided when the context was made (CreateContextExt), as Mesa decides util_cpu_caps once.
    c->arithmetic.fma = (p == Profile::llvmpipe || p == Profile::fast) && c->cpu.llvmpipe_fma();
    c->arithmetic.vector8 = c->cpu.mesa.avx; // issue 19: llvmpipe's 8-wide fragment vectors (texture sampling)
    c->arithmetic.avx512 = p == Profile::fast && c->cpu.fast_avx512();
    c->arithmetic.cpu = c->cpu.detected;
    switch (p) {
    case Profile::llvmpipe: c->renderer = "ffshim llvmpipe profile"; break;
    case Profile::softpipe: c->renderer = "ffshim softpipe profile"; break;
    case Profile::spec: c->renderer = "ffshim spec profile"; break;
    case Profile::fast: c->renderer = "ffshim fast profile"; break;
    }
    c->vertex_dirty = true;
}

bool profile_from_name(const char* name, Profile& p) {
    if (!name) return false;
    const std::string_view n(name);
    if (n == "llvmpipe") p = Profile::llvmpipe;
    else if (n == "softpipe") p = Profile::softpipe;
    else if (n == "spec") p = Profile::spec;
    else if (n == "fast") p = Profile::fast;
    else return false;
    return true;
}

} // namespace ffshim::api

namespace ffshim::osmesa {
using namespace ffshim::api;

namespace {

// Mesa 22.3's post-processing filters (gallium/auxiliary/postprocess), by the names OSMesaPostprocess takes.
constexpr std::array<const char*, 6> kPostprocessFilters = {"pp_noblue", "pp_nogreen", "pp_nored", "pp_celshade",
                                                            "pp_jimenezmlaa", "pp_jimenezmlaa_color"};

// A line on stderr once per process and `flag`: what a program asked of OSMesa that the shim does not model.
void report_once(std::atomic_flag& flag, const char* line) {
    if (!flag.test_and_set(std::memory_order_relaxed)) std::fprintf(stderr, "ffshim: %s\n", line);
}

// The highest GL version Mesa's driver offers (GL_VERSION of its context, measured on 22.3.6: llvmpipe 4.5,
// softpipe 3.3, in either profile) as major * 10 + minor: a larger request gets no context.
int mesa_max_version(Profile p) { return p == Profile::softpipe ? 33 : 45; }

Profile profile_from_environment() {
    Profile p = Profile::llvmpipe;
    if (!profile_from_name(std::getenv("FFSHIM_PROFILE"), p)) p = Profile::llvmpipe;
    return p;
}

} // namespace

// Mesa's OSMesaCreateContextAttribs, whose rules CreateContextExt shares (Mesa's forwards to it): every key and
// value checked, a bad one gives NULL; the depth and stencil buffers Mesa makes from the bits asked for
// (docs/mesa-facts.md, "OSMesaCreateContextAttribs").
OSMesaContext CreateContextAttribs(const int* attribList, OSMesaContext sharelist) {
    (void)sharelist;
    if (!attribList) return nullptr;
    GLenum format = OSMESA_RGBA;
    int depth = 0, stencil = 0, accum = 0, profile = OSMESA_COMPAT_PROFILE, major = 1, minor = 0;
    for (int i = 0; attribList[i]; i += 2) {
        const int value = attribList[i + 1];
        switch (attribList[i]) {
        case OSMESA_FORMAT:
            format = static_cast<GLenum>(value);
            switch (format) {
            case OSMESA_COLOR_INDEX: case OSMESA_RGBA: case OSMESA_BGRA: case OSMESA_ARGB: case OSMESA_RGB:
            case OSMESA_BGR: case OSMESA_RGB_565: break;
            default: return nullptr;
            }
            break;
        case OSMESA_DEPTH_BITS: if ((depth = value) < 0) return nullptr; break;
        case OSMESA_STENCIL_BITS: if ((stencil = value) < 0) return nullptr; break;
        case OSMESA_ACCUM_BITS: if ((accum = value) < 0) return nullptr; break;
        case OSMESA_PROFILE:
            if ((profile = value) != OSMESA_CORE_PROFILE && profile != OSMESA_COMPAT_PROFILE) return nullptr;
            break;
        case OSMESA_CONTEXT_MAJOR_VERSION: if ((major = value) < 1) return nullptr; break;
        case OSMESA_CONTEXT_MINOR_VERSION: if ((minor = value) < 0) return nullptr; break;
        default:
            std::fprintf(stderr, "ffshim: OSMesaCreateContextAttribs: 0x%x is not an attribute OSMesa knows; no context\n",
                         static_cast<unsigned>(attribList[i]));
            return nullptr;
        }
    }
    const Profile p = profile_from_environment();
    if (static_cast<long long>(major) * 10 + minor > mesa_max_version(p)) return nullptr;
    if (format != OSMESA_RGBA) {
        static std::atomic_flag reported;
        report_once(reported, "OSMesa formats other than OSMESA_RGBA are not implemented; no context");
        return nullptr;
    }
    if (profile == OSMESA_CORE_PROFILE) {
        static std::atomic_flag reported;
        report_once(reported, "OSMESA_CORE_PROFILE is not implemented (the shim is a GL 1.5 compatibility context); "
                              "no context");
        return nullptr;
    }
    // Mesa's buffers: depth and stencil together are Z24S8; stencil alone S8; else Z24X8 from 24 depth bits up, Z16
    // from 16; fewer bits, no depth buffer.
    int depth_bits = 0, stencil_bits = 0;
    if (depth > 0 && stencil > 0) depth_bits = 24, stencil_bits = 8;
    else if (stencil > 0) stencil_bits = 8;
    else if (depth >= 24) depth_bits = 24;
    else if (depth >= 16) depth_bits = 16;
    if (depth_bits == 16) {
        static std::atomic_flag reported;
        report_once(reported, "a 16-bit depth buffer is not implemented (the shim's has 24 bits); the frame may differ "
                              "from Mesa's");
    }
    if (accum > 0) {
        static std::atomic_flag reported;
        report_once(reported, "the accumulation buffer is not implemented; the frame may differ from Mesa's");
    }
    auto* c = new osmesa_context;
    c->format = format;
    c->depth_bits = depth_bits;
    c->stencil_bits = stencil_bits;
    c->accum_bits = accum > 0 ? 16 : 0;
    c->cpu = detect_cpu_caps();
    apply_profile(c, p);
    if (const char* lighting = std::getenv("FFSHIM_LIGHTING"); lighting && std::strcmp(lighting, "generic") == 0)
        c->specialisation = Specialisation::generic;
    // Light 0's initial colours (OpenGL 2.1 table 6.11).
    c->st.lighting.lights[0].diffuse = {1, 1, 1, 1};
    c->st.lighting.lights[0].specular = {1, 1, 1, 1};
    return c;
}

OSMesaContext CreateContextExt(GLenum format, GLint depthBits, GLint stencilBits, GLint accumBits,
                               OSMesaContext sharelist) {
    const int attribs[] = {OSMESA_FORMAT,       static_cast<int>(format), OSMESA_DEPTH_BITS, depthBits,
                           OSMESA_STENCIL_BITS, stencilBits,              OSMESA_ACCUM_BITS, accumBits, 0};
    return CreateContextAttribs(attribs, sharelist);
}

OSMesaContext CreateContext(GLenum format, OSMesaContext sharelist) {
    // The gallium frontend: 24 depth bits, 8 stencil bits.
    return CreateContextExt(format, 24, 8, 0, sharelist);
}

// Mesa enables a filter by name until the context is first bound and ignores the call after that, or for a name it
// does not know (a warning in debug builds only). The filters are not modelled: the first binding reports each one
// left enabled.
void Postprocess(OSMesaContext ctx, const char* filter, unsigned enable_value) {
    if (!ctx || !filter || ctx->ever_current) return;
    for (std::size_t i = 0; i < kPostprocessFilters.size(); ++i)
        if (std::strcmp(kPostprocessFilters[i], filter) == 0) ctx->postprocess_enabled[i] = enable_value;
}

void DestroyContext(OSMesaContext ctx) {
    if (!ctx) return;
    if (current() == ctx) set_current(nullptr);
    delete ctx;
}

GLboolean MakeCurrent(OSMesaContext ctx, void* buffer, GLenum type, GLsizei width, GLsizei height) {
    if (!ctx && !buffer) {
        set_current(nullptr);
        return GL_TRUE;
    }
    if (!ctx || !buffer || width < 1 || height < 1 || width > kMaxViewport || height > kMaxViewport)
        return GL_FALSE;
    if (type != GL_UNSIGNED_BYTE && type != GL_FLOAT) return GL_FALSE;
    const ColorFormat f = type == GL_FLOAT ? ColorFormat::rgba32f : ColorFormat::rgba8;
    if (ctx->fb.width() != width || ctx->fb.height() != height || ctx->fb.format() != f)
        ctx->fb.allocate(width, height, f);
    ctx->user_buffer = buffer;
    ctx->user_type = type;
    ctx->width = width;
    ctx->height = height;
    if (!ctx->ever_current) {
        // _mesa_check_init_viewport: the first binding sizes the viewport to the buffer.
        ctx->st.raster.viewport.x = 0;
        ctx->st.raster.viewport.y = 0;
        ctx->st.raster.viewport.width = width;
        ctx->st.raster.viewport.height = height;
        // Issue 17: and the scissor box (_mesa_set_scissor there too).
        ctx->st.raster.scissor.x = ctx->st.raster.scissor.y = 0;
        ctx->st.raster.scissor.width = width;
        ctx->st.raster.scissor.height = height;
        ctx->ever_current = true;
        static std::array<std::atomic_flag, kPostprocessFilters.size()> reported;
        for (std::size_t i = 0; i < kPostprocessFilters.size(); ++i)
            if (ctx->postprocess_enabled[i] && !reported[i].test_and_set(std::memory_order_relaxed))
                std::fprintf(stderr, "ffshim: OSMesaPostprocess filter %s is not implemented; the frame may differ "
                                     "from Mesa's\n", kPostprocessFilters[i]);
    }
    set_current(ctx);
    return GL_TRUE;
}

OSMesaContext GetCurrentContext() { return current(); }

void PixelStore(GLint pname, GLint value) {
    osmesa_context* c = current();
    if (!c) return;
    if (pname == OSMESA_ROW_LENGTH && value >= 0) c->row_length = value;
    else if (pname == OSMESA_Y_UP) c->y_up = value != 0;
}

void GetIntegerv(GLint pname, GLint* value) {
    osmesa_context* c = current();
    if (!value) return;
    switch (pname) {
    case OSMESA_WIDTH: *value = c ? c->width : 0; break;
    case OSMESA_HEIGHT: *value = c ? c->height : 0; break;
    case OSMESA_FORMAT: *value = c ? static_cast<GLint>(c->format) : 0; break;
    case OSMESA_TYPE: *value = c ? static_cast<GLint>(c->user_type) : 0; break;
    case OSMESA_ROW_LENGTH: *value = c ? c->row_length : 0; break;
    case OSMESA_Y_UP: *value = c ? (c->y_up ? 1 : 0) : 1; break;
    case OSMESA_MAX_WIDTH: *value = kMaxViewport; break;
    case OSMESA_MAX_HEIGHT: *value = kMaxViewport; break;
    default: break;
    }
}

GLboolean GetColorBuffer(OSMesaContext c, GLint* width, GLint* height, GLint* format, void** buffer) {
    if (!c || !c->user_buffer) return GL_FALSE;
    *width = c->width;
    *height = c->height;
    *format = static_cast<GLint>(c->format);
    *buffer = c->user_buffer;
    return GL_TRUE;
}

GLboolean GetDepthBuffer(OSMesaContext c, GLint* width, GLint* height, GLint* bytesPerValue, void** buffer) {
    if (!c || c->depth_bits <= 0 || c->fb.width() <= 0) return GL_FALSE;
    *width = c->fb.width();
    *height = c->fb.height();
    *bytesPerValue = 4;
    *buffer = c->fb.depth().data();
    return GL_TRUE;
}

OSMESAproc GetProcAddress(const char* name) {
    if (void* f = ffshim::lookup(name)) return reinterpret_cast<OSMESAproc>(f);
    // The drop-in's stubs (stubs.h); the in-process library has none (the weak reference is null there).
    if (&ffshim_unimplemented_entry_point) return reinterpret_cast<OSMESAproc>(ffshim_unimplemented_entry_point(name));
    return nullptr;
}

void ColorClamp(GLboolean) {}

} // namespace ffshim::osmesa

namespace ffshim {

void* lookup(const char* name) noexcept {
    if (!name) return nullptr;
    struct Entry {
        const char* name;
        void* fn;
    };
#define FFSHIM_GL_ENTRY(ret, name, params, args) {"gl" #name, reinterpret_cast<void*>(&ffshim::gl::name)},
#define FFSHIM_OSMESA_ENTRY(ret, name, params, args) {"OSMesa" #name, reinterpret_cast<void*>(&ffshim::osmesa::name)},
    static const Entry table[] = {
        FFSHIM_GL_ENTRY_POINTS(FFSHIM_GL_ENTRY) FFSHIM_OSMESA_ENTRY_POINTS(FFSHIM_OSMESA_ENTRY)
        {"ffshim_select_profile", reinterpret_cast<void*>(&ffshim_select_profile)},
        {"ffshim_set_per_pixel_lighting", reinterpret_cast<void*>(&ffshim_set_per_pixel_lighting)},
        {"ffshim_set_specular_model", reinterpret_cast<void*>(&ffshim_set_specular_model)},
    };
#undef FFSHIM_GL_ENTRY
#undef FFSHIM_OSMESA_ENTRY
    for (const Entry& e : table)
        if (std::strcmp(e.name, name) == 0) return e.fn;
    return nullptr;
}

void observe_draws(DrawObserver observer, void* user) noexcept {
    osmesa_context* c = api::current();
    if (!c) return;
    c->draw_observer = observer;
    c->draw_observer_user = user;
}

} // namespace ffshim

extern "C" int ffshim_select_profile(OSMesaContext ctx, const char* name) {
    ffshim::Profile p;
    if (!ctx || !ffshim::api::profile_from_name(name, p)) return 0;
    ffshim::api::apply_profile(ctx, p);
    return 1;
}
