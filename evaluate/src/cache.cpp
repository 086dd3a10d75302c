#include "ffconform/cache.h"

#include "ffconform/version.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ffc {

namespace {

constexpr char kMagic[8] = {'F', 'F', 'C', 'A', 'C', 'H', 'E', '1'};

// 64-bit FNV-1a, twice with different offsets, as the file name; the full key is stored in the file
// and compared on load, so a collision can only cost a miss.
std::string hash_hex(const std::string& text) {
    auto fnv = [&](std::uint64_t h) {
        for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
        return h;
    };
    char out[33];
    std::snprintf(out, sizeof out, "%016llx%016llx", (unsigned long long)fnv(14695981039346656037ull),
                  (unsigned long long)fnv(0x9e3779b97f4a7c15ull));
    return out;
}

// The environment that changes what Mesa renders or which library a bare soname finds.
std::string steering_environment() {
    std::string text;
    for (const char* name : {"LD_LIBRARY_PATH", "GALLIUM_DRIVER", "GALLIUM_OVERRIDE_CPU_CAPS", "LP_NATIVE_VECTOR_WIDTH",
                             "LP_DEBUG", "LP_PERF", "MESA_DEBUG", "MESA_EXTENSION_OVERRIDE", "MESA_GL_VERSION_OVERRIDE",
                             "SOFTPIPE_DEBUG", "SOFTPIPE_USE_LLVM"}) {
        const char* value = std::getenv(name);
        text += std::string(name) + "=" + (value ? value : "") + "\n";
    }
    return text;
}

bool write_atomically(const std::filesystem::path& path, const std::string& bytes) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    std::string temp = path.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                       std::to_string(reinterpret_cast<std::uintptr_t>(&bytes));
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (!out) {
            std::remove(temp.c_str());
            return false;
        }
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        std::remove(temp.c_str());
        return false;
    }
    return true;
}

std::optional<std::string> read_all(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

std::string file_stamp(const std::string& path) {
    struct stat st {};
    if (path.empty() || ::stat(path.c_str(), &st) != 0) return "";
    return std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}

std::string RenderCache::default_dir() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg == '/') return std::string(xdg) + "/ffconform";
    if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/ffconform";
    return "/tmp/ffconform-cache-" + std::to_string(::getuid());
}

RenderCache::RenderCache(std::string dir, bool enabled)
    : dir_(dir.empty() ? default_dir() : std::move(dir)), enabled_(enabled) {}

std::string RenderCache::key_text(const BackendIdentity& backend, const std::string& canonical, int width,
                                  int height) const {
    // The tool's version is part of the key: how a frame is read back (the coverage rows' alignment, fixed in 0.2.0)
    // and the reference's own GLSL programs change with it, and a frame of another version must not be served.
    // /2: frames cached by 0.2.0 builds before those fixes carry /1 and are never read again.
    return "ffconform-cache/2 " FFCONFORM_VERSION "\n" + backend.fingerprint() + "\n" + file_stamp(backend.library) + "\n" +
           std::to_string(width) + "x" + std::to_string(height) + "\n" + canonical;
}

std::optional<Image> RenderCache::load(const BackendIdentity& backend, const std::string& canonical, int width,
                                       int height) const {
    if (!enabled_) return std::nullopt;
    const std::string key = key_text(backend, canonical, width, height);
    auto bytes = read_all(std::filesystem::path(dir_) / "frames" / (hash_hex(key) + ".bin"));
    if (!bytes) return std::nullopt;
    const std::string& b = *bytes;
    std::size_t at = 0;
    auto take = [&](void* out, std::size_t n) {
        if (at + n > b.size()) return false;
        std::memcpy(out, b.data() + at, n);
        at += n;
        return true;
    };
    char magic[8];
    std::uint64_t key_size = 0;
    if (!take(magic, 8) || std::memcmp(magic, kMagic, 8) != 0 || !take(&key_size, 8) || key_size != key.size() ||
        b.compare(at, key.size(), key) != 0)
        return std::nullopt;
    at += key.size();
    Image image;
    image.width = width;
    image.height = height;
    std::uint32_t flags = 0;
    if (!take(&flags, 4)) return std::nullopt;
    const std::size_t pixels = image.pixel_count();
    image.rgba8.resize(pixels * 4);
    if (!take(image.rgba8.data(), image.rgba8.size())) return std::nullopt;
    if (flags & 1) {
        image.rgba_float.resize(pixels * 4);
        if (!take(image.rgba_float.data(), image.rgba_float.size() * sizeof(float))) return std::nullopt;
    }
    if (flags & 2) {
        image.coverage.resize(pixels);
        if (!take(image.coverage.data(), pixels)) return std::nullopt;
    }
    if (at != b.size()) return std::nullopt;
    return image;
}

void RenderCache::store(const BackendIdentity& backend, const std::string& canonical, int width, int height,
                        const Image& image) const {
    if (!enabled_) return;
    const std::string key = key_text(backend, canonical, width, height);
    std::string b(kMagic, 8);
    std::uint64_t key_size = key.size();
    b.append(reinterpret_cast<const char*>(&key_size), 8);
    b += key;
    std::uint32_t flags = (image.rgba_float.empty() ? 0u : 1u) | (image.coverage.empty() ? 0u : 2u);
    b.append(reinterpret_cast<const char*>(&flags), 4);
    b.append(reinterpret_cast<const char*>(image.rgba8.data()), image.rgba8.size());
    b.append(reinterpret_cast<const char*>(image.rgba_float.data()), image.rgba_float.size() * sizeof(float));
    b.append(reinterpret_cast<const char*>(image.coverage.data()), image.coverage.size());
    // A cache that cannot be written only costs speed; the run goes on.
    write_atomically(std::filesystem::path(dir_) / "frames" / (hash_hex(key) + ".bin"), b);
}

void RenderCache::erase(const BackendIdentity& backend, const std::string& canonical, int width, int height) const {
    if (!enabled_) return;
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(dir_) / "frames" / (hash_hex(key_text(backend, canonical, width, height)) + ".bin"),
                            ec);
}

namespace {
std::string identity_key(const BackendSpec& backend) {
    return backend.name + "\n" + backend.library + "\n" + steering_environment();
}
} // namespace

std::optional<BackendIdentity> RenderCache::load_identity(const BackendSpec& backend) const {
    if (!enabled_) return std::nullopt;
    const std::string key = identity_key(backend);
    auto text = read_all(std::filesystem::path(dir_) / "identity" / (hash_hex(key) + ".txt"));
    if (!text) return std::nullopt;
    std::istringstream in(*text);
    std::string line, stored_key, stamp;
    BackendIdentity id;
    std::size_t key_lines = 0;
    for (char c : key) key_lines += c == '\n';
    for (std::size_t i = 0; i < key_lines && std::getline(in, line); ++i) stored_key += line + "\n";
    if (stored_key != key) return std::nullopt;
    std::string caps;
    if (!std::getline(in, id.name) || !std::getline(in, id.library) || !std::getline(in, id.renderer) ||
        !std::getline(in, id.version) || !std::getline(in, id.driver) || !std::getline(in, caps) ||
        !std::getline(in, stamp))
        return std::nullopt;
    if (stamp.empty() || stamp != file_stamp(id.library)) return std::nullopt;
    std::istringstream cap_stream(caps);
    for (std::string cap; std::getline(cap_stream, cap, ',');)
        if (!cap.empty()) id.cpu_caps.push_back(cap);
    // CPU features are read again: the cache may be shared between machines.
    if (id.cpu_caps != arithmetic_cpu_caps()) return std::nullopt;
    return id;
}

void RenderCache::store_identity(const BackendSpec& backend, const BackendIdentity& id) const {
    if (!enabled_) return;
    for (const auto* field : {&id.name, &id.library, &id.renderer, &id.version, &id.driver})
        if (field->find('\n') != std::string::npos) return;
    const std::string key = identity_key(backend);
    std::string caps;
    for (const auto& cap : id.cpu_caps) caps += (caps.empty() ? "" : ",") + cap;
    std::string text = key + id.name + "\n" + id.library + "\n" + id.renderer + "\n" + id.version + "\n" + id.driver +
                       "\n" + caps + "\n" + file_stamp(id.library) + "\n";
    write_atomically(std::filesystem::path(dir_) / "identity" / (hash_hex(key) + ".txt"), text);
}

} // namespace ffc
