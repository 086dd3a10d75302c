#include "ffconform/install_layout.h"

#include <cstdlib>
#include <filesystem>

#if !defined(FFCONFORM_BINDIR_TO_PREFIX) || !defined(FFCONFORM_PRIVATE_LIBDIR) ||                            \
    !defined(FFCONFORM_SUITESDIR)
#error "FFCONFORM_BINDIR_TO_PREFIX, FFCONFORM_PRIVATE_LIBDIR, FFCONFORM_SUITESDIR: set by core/CMakeLists.txt"
#endif

namespace ffc {

namespace fs = std::filesystem;

namespace {
// An environment variable's value, nullptr when unset or empty.
const char* non_empty(const char* value) {
    return value && *value ? value : nullptr;
}

// `dir` less the trailing components `tail` ("lib/ffconform"); empty when `dir` does not end with them.
fs::path strip_tail(const fs::path& dir, const fs::path& tail) {
    fs::path d = dir, t = tail;
    while (!t.empty() && t.has_filename()) {
        if (d.filename() != t.filename()) return {};
        d = d.parent_path();
        t = t.parent_path();
    }
    return d;
}

std::string under_prefix(const char* relative) {
    const std::string prefix = prefix_dir();
    return prefix.empty() ? std::string() : (fs::path(prefix) / relative).lexically_normal().string();
}
} // namespace

std::string executable_dir() {
    std::error_code ec;
    fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : self.parent_path().string();
}

std::string prefix_dir() {
    const fs::path dir = executable_dir();
    if (dir.empty()) return "";
    if (fs::path prefix = strip_tail(dir, FFCONFORM_PRIVATE_LIBDIR); !prefix.empty()) return prefix.string();
    return (dir / FFCONFORM_BINDIR_TO_PREFIX).lexically_normal().string();
}

std::string private_lib_dir() {
    return under_prefix(FFCONFORM_PRIVATE_LIBDIR);
}

std::string suites_dir() {
    if (const char* dir = non_empty(std::getenv("FFCONFORM_SUITES"))) return dir;
    // Symlinks resolved: in the build tree the suites are a link to scenes/suites, and reports name the scene
    // files where they can be edited.
    const std::string dir = under_prefix(FFCONFORM_SUITESDIR);
    std::error_code ec;
    const fs::path real = dir.empty() ? fs::path() : fs::weakly_canonical(dir, ec);
    return ec || real.empty() ? dir : real.string();
}

std::string shim_library_path() {
    if (const char* path = non_empty(std::getenv("FFCONFORM_SHIM_LIBRARY"))) return path;
    const std::string dir = private_lib_dir();
    if (dir.empty()) return "";
    const fs::path library = fs::path(dir) / "libOSMesa.so.8";
    std::error_code ec;
    return fs::is_regular_file(library, ec) ? library.string() : std::string();
}

std::string image_codec_path() {
    if (const char* path = non_empty(std::getenv("FFCONFORM_IMAGE_CODEC"))) return path;
    const std::string dir = private_lib_dir();
    return dir.empty() ? std::string() : (fs::path(dir) / "libffconform_images.so").string();
}

} // namespace ffc
