#include "ffconform/backend.h"

#include <filesystem>

namespace ffc {

namespace {
constexpr const char* kKnownNames =
    "mesa, mesa:llvmpipe, mesa:softpipe, osmesa:PATH, shim, shim:llvmpipe, shim:softpipe, shim:spec, shim:fast";
} // namespace

std::string BackendIdentity::fingerprint() const {
    std::string caps;
    for (const auto& cap : cpu_caps) caps += (caps.empty() ? "" : ",") + cap;
    return name + "|" + library + "|" + renderer + "|" + version + "|" + driver + "|" + caps;
}

Result<BackendSpec> parse_backend_name(std::string_view name) {
    BackendSpec spec;
    if (name == "mesa" || name == "mesa:llvmpipe" || name == "mesa:softpipe") {
        spec.kind = BackendKind::mesa;
        spec.driver = name == "mesa:softpipe" ? "softpipe" : "llvmpipe";
        spec.name = "mesa:" + spec.driver;
        spec.library = "libOSMesa.so.8";
        return spec;
    }
    if (name.starts_with("osmesa:")) {
        std::string path(name.substr(7));
        if (path.empty())
            return Error{"backend \"osmesa:\": no library path; expected osmesa:PATH, e.g. "
                         "osmesa:/usr/lib/x86_64-linux-gnu/libOSMesa.so.8"};
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))
            return Error{"backend \"" + std::string(name) + "\": no such library file \"" + path +
                         "\"; expected the path of an OSMesa-ABI shared library"};
        spec.kind = BackendKind::osmesa;
        spec.library = std::filesystem::absolute(path).lexically_normal().string();
        spec.name = "osmesa:" + spec.library;
        return spec;
    }
    if (name == "shim" || name.starts_with("shim:")) {
        std::string profile = name == "shim" ? "llvmpipe" : std::string(name.substr(5));
        if (profile != "llvmpipe" && profile != "softpipe" && profile != "spec" && profile != "fast")
            return Error{"backend \"" + std::string(name) + "\": unknown shim profile \"" + profile +
                         "\"; expected llvmpipe, softpipe, spec or fast"};
        spec.kind = BackendKind::shim;
        spec.driver = profile;
        spec.name = "shim:" + profile;
        spec.library = shim_library_path();
        if (spec.library.empty())
            return Error{
                "backend \"" + std::string(name) + "\": no shim library at \"" + private_lib_dir() +
                "/libOSMesa.so.8\"; build the ffshim_osmesa target, or set FFCONFORM_SHIM_LIBRARY to "
                "the path of the shim's libOSMesa.so.8"};
        return spec;
    }
    if (name.starts_with("mesa:"))
        return Error{"backend \"" + std::string(name) + "\": unknown Mesa driver \"" +
                     std::string(name.substr(5)) + "\"; expected llvmpipe or softpipe"};
    return Error{"unknown backend \"" + std::string(name) + "\"; expected one of " + kKnownNames};
}

} // namespace ffc
