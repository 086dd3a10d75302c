// One OSMesa context of either implementation, the system libOSMesa (Mesa) or the shim in process, each
// rendering into its own buffer, for tests that replay the same GL calls on both and compare.
// `Gl` is the test's table of GL entry points; the test defines `void resolve(Gl&, bool shim)`, which
// fills it from the shim (ffshim::lookup) or from Mesa's exported functions.
#pragma once

#include "ffshim/api.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <vector>

// Defines `void resolve(Gl& gl, bool shim)` from a test's X-macro list of GL entry points.
#define FFSHIM_GL_FROM_SHIM(n) gl.n = reinterpret_cast<decltype(gl.n)>(ffshim::lookup("gl" #n));
#define FFSHIM_GL_FROM_MESA(n) gl.n = &gl##n;
#define FFSHIM_DEFINE_RESOLVE(GL_FUNCS)                                                                      \
    void resolve(Gl& gl, bool shim) {                                                                        \
        if (shim) {                                                                                          \
            GL_FUNCS(FFSHIM_GL_FROM_SHIM)                                                                    \
        } else {                                                                                             \
            GL_FUNCS(FFSHIM_GL_FROM_MESA)                                                                    \
        }                                                                                                    \
    }

template <class Gl> struct OsmesaTarget {
    bool shim;
    GLenum type;
    int w, h;
    Gl gl;
    OSMesaContext ctx = nullptr;
    std::vector<std::uint8_t> rgba8;
    std::vector<float> rgba32f;
    decltype(&OSMesaMakeCurrent) make_current = nullptr;
    decltype(&OSMesaDestroyContext) destroy = nullptr;

    // profile: the shim's ("llvmpipe", "softpipe", "spec"); ignored for Mesa.
    OsmesaTarget(bool is_shim, GLenum t, int width, int height, const char* profile)
        : shim(is_shim), type(t), w(width), h(height) {
        decltype(&OSMesaCreateContextExt) create;
        if (shim) {
            create = reinterpret_cast<decltype(create)>(ffshim::lookup("OSMesaCreateContextExt"));
            make_current = reinterpret_cast<decltype(make_current)>(ffshim::lookup("OSMesaMakeCurrent"));
            destroy = reinterpret_cast<decltype(destroy)>(ffshim::lookup("OSMesaDestroyContext"));
        } else {
            create = &OSMesaCreateContextExt;
            make_current = &OSMesaMakeCurrent;
            destroy = &OSMesaDestroyContext;
        }
        resolve(gl, shim);
        ctx = create(OSMESA_RGBA, 24, 8, 0, nullptr);
        if (shim) ffshim_select_profile(ctx, profile);
        if (type == GL_FLOAT) rgba32f.assign(std::size_t(w) * std::size_t(h) * 4, 0.0f);
        else rgba8.assign(std::size_t(w) * std::size_t(h) * 4, 0);
        bind();
    }
    ~OsmesaTarget() { destroy(ctx); }
    OsmesaTarget(const OsmesaTarget&) = delete;
    OsmesaTarget& operator=(const OsmesaTarget&) = delete;

    void bind() {
        void* b = type == GL_FLOAT ? static_cast<void*>(rgba32f.data()) : static_cast<void*>(rgba8.data());
        make_current(ctx, b, type, w, h);
    }
    std::vector<std::uint8_t> stencil() {
        std::vector<std::uint8_t> s(std::size_t(w) * std::size_t(h));
        gl.ReadPixels(0, 0, w, h, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, s.data());
        return s;
    }
};
