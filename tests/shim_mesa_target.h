// One OSMesa context of either implementation, the system libOSMesa (Mesa) or the shim in process, each
// rendering into its own buffer, for tests that issue the same GL calls on both and compare. The GL calls go
// through the shipped ffc::GlTable, filled by the shipped resolver (ffconform/gl_resolve.h) from the one
// lookup below.
#pragma once

#include "ffconform/gl_resolve.h"
#include "ffshim/api.h"

#include <catch2/catch.hpp>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <cstring>
#include <vector>

// Where one implementation keeps the function of a GL or OSMesa name: the shim in process (ffshim::lookup, the
// pointers its drop-in libOSMesa.so.8 exports) or the system libOSMesa (OSMesaGetProcAddress, which knows the
// OSMesa calls and every GL entry point). nullptr when it has none.
inline void* gl_entry_point(bool shim, const char* name) {
    return shim ? ffshim::lookup(name) : reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}
template <class Fn> Fn gl_entry_point(bool shim, const char* name) {
    return reinterpret_cast<Fn>(gl_entry_point(shim, name));
}
inline ffc::GlLookup gl_lookup(bool shim) {
    return [shim](const char* name) { return gl_entry_point(shim, name); };
}

// The current context is the implementation `shim` names (the shim's GL_RENDERER is "ffshim <profile> profile"):
// a lookup that gave both sides the same one would compare it with itself and pass.
inline void require_implementation(bool shim, const GLubyte* (*get_string)(GLenum)) {
    const GLubyte* renderer = get_string(GL_RENDERER);
    REQUIRE(renderer);
    CAPTURE(reinterpret_cast<const char*>(renderer));
    REQUIRE((std::strncmp(reinterpret_cast<const char*>(renderer), "ffshim ", 7) == 0) == shim);
}

struct OsmesaTarget {
    bool shim;
    GLenum type;
    int w, h;
    ffc::GlTable gl;
    OSMesaContext ctx = nullptr;
    std::vector<std::uint8_t> rgba8;
    std::vector<float> rgba32f;
    decltype(&OSMesaMakeCurrent) make_current = gl_entry_point<decltype(&OSMesaMakeCurrent)>(shim, "OSMesaMakeCurrent");
    decltype(&OSMesaDestroyContext) destroy =
        gl_entry_point<decltype(&OSMesaDestroyContext)>(shim, "OSMesaDestroyContext");

    // profile: the shim's ("llvmpipe", "softpipe", "spec"); ignored for Mesa.
    OsmesaTarget(bool is_shim, GLenum t, int width, int height, const char* profile)
        : shim(is_shim), type(t), w(width), h(height) {
        const auto resolved = ffc::resolve_gl_table(gl_lookup(shim), gl);
        if (!resolved) FAIL((shim ? "the shim " : "Mesa ") << resolved.error().message);
        REQUIRE(make_current);
        REQUIRE(destroy);
        ctx = gl_entry_point<decltype(&OSMesaCreateContextExt)>(shim, "OSMesaCreateContextExt")(OSMESA_RGBA, 24, 8, 0,
                                                                                                nullptr);
        REQUIRE(ctx);
        if (shim) ffshim_select_profile(ctx, profile);
        if (type == GL_FLOAT) rgba32f.assign(std::size_t(w) * std::size_t(h) * 4, 0.0f);
        else rgba8.assign(std::size_t(w) * std::size_t(h) * 4, 0);
        bind();
        require_implementation(shim, gl.GetString);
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
