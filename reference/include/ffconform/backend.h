// Backends: what renders a case. A backend name is `kind[:variant]` (docs/architecture.md, "Backends").
#pragma once

#include "ffconform/calls.h"
#include "ffconform/error.h"
#include "ffconform/image.h"
#include "ffconform/install_layout.h" // shim_library_path()
#include "ffconform/scene.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ffc {

// Everything about a backend that can change its pixels; recorded in every report and part of the
// reference cache key.
struct BackendIdentity {
    std::string name;     // as given on the command line, normalised: "mesa:llvmpipe", "osmesa:/abs/path.so"
    std::string library;  // absolute path of the library that rendered
    std::string renderer; // GL_RENDERER
    std::string version;  // GL_VERSION
    std::string driver;   // gallium driver asked for ("llvmpipe", "softpipe"), or "" when the library chose
    std::vector<std::string> cpu_caps; // CPU features that change llvmpipe's arithmetic, e.g. "avx2", "fma",
                                       // and "override=<GALLIUM_OVERRIDE_CPU_CAPS>" when that is set

    // One line that changes whenever any field above does (cache keys, report comparisons).
    std::string fingerprint() const;
};

enum class BackendKind {
    mesa,   // the system libOSMesa with a gallium driver
    osmesa, // any OSMesa-ABI library the user names
    shim,   // ffconform's own engine, loaded as the OSMesa-ABI drop-in it builds (libOSMesa.so.8 in shim/api)
};

// A parsed backend name.
struct BackendSpec {
    std::string name;    // normalised name
    BackendKind kind = BackendKind::mesa;
    std::string driver;  // mesa: "llvmpipe" or "softpipe"; shim: the profile, "llvmpipe", "softpipe" or "spec"
    std::string library; // osmesa: the path given; mesa: "libOSMesa.so.8" (found the way dlopen finds it);
                         // shim: shim_library_path() (ffconform/install_layout.h)
};

// Parses "mesa", "mesa:llvmpipe", "mesa:softpipe", "osmesa:PATH", "shim", "shim:llvmpipe", "shim:softpipe",
// "shim:spec". Errors name the bad value and list
// the names that work.
Result<BackendSpec> parse_backend_name(std::string_view name);

// A backend opened in this process. Mesa fixes its gallium driver once per process, so open one per
// process (the CLI does it in a worker process).
class Backend {
  public:
    virtual ~Backend() = default;
    virtual const BackendIdentity& identity() const = 0;
    // Renders one case's scene at its size: RGBA8, float RGBA and coverage, rows bottom-up. Each case
    // starts from GL's initial state.
    Result<Image> render(const scene::Scene& scene);
    // The same into `image`, as blank_image(scene.width, scene.height) made it: the frame alone, which the
    // worker times (the result's buffers are the caller's, as an OSMesa program's are).
    virtual Status render_into(const scene::Scene& scene, Image& image) = 0;
    // A call stream (ffconform/calls.h) from GL's initial state into `image` (blank_image of the stream's size),
    // as render_into renders a case: the stream's frame into the RGBA8 buffer (coverage from the stencil), then
    // again into the float buffer. With errors_after_each_call, `errors` gets glGetError after each call of the
    // RGBA8 pass (calls::execute_stream). State an illegal stream leaves behind (an open glBegin, pushed
    // matrices, its programs) is undone, so the next case or stream starts from the initial state again.
    // Errors: the stream needs an entry point or a context this backend lacks.
    virtual Status execute_into(const calls::Stream& stream, bool errors_after_each_call, Image& image,
                                std::vector<GLenum>& errors);
};

// An image of width x height with its three buffers allocated and zeroed, for Backend::render_into.
Image blank_image(int width, int height);

// Loads the library, checks that it has the OSMesa ABI, creates a context and reads its identity.
// For kind mesa it sets GALLIUM_DRIVER first, so call it before anything else in the process loads Mesa.
// Errors: "not an OSMesa library" (bad input) vs. a context that could not be created.
struct OpenError {
    bool bad_input = false; // true: the user named something that cannot work (exit 2), else exit 3
    std::string message;
};
std::unique_ptr<Backend> open_osmesa_backend(const BackendSpec& spec, OpenError& error);

// CPU features llvmpipe's code generation depends on, as this machine reports them.
std::vector<std::string> arithmetic_cpu_caps();

} // namespace ffc
