// The reference cache: frames rendered by Mesa (or any OSMesa library), on disk under
// $XDG_CACHE_HOME/ffconform (default ~/.cache/ffconform), keyed by the canonical case, the image size,
// the backend's identity and the library file's size and modification time. A second run of an
// unchanged suite renders nothing on Mesa.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/image.h"

#include <optional>
#include <string>

namespace ffc {

class RenderCache {
  public:
    // dir empty: the default location. enabled false: every lookup misses and nothing is stored.
    RenderCache(std::string dir, bool enabled);
    const std::string& dir() const { return dir_; }
    bool enabled() const { return enabled_; }

    std::optional<Image> load(const BackendIdentity& backend, const std::string& canonical, int width, int height) const;
    void store(const BackendIdentity& backend, const std::string& canonical, int width, int height, const Image& image) const;
    // Removes the frame, if the cache holds one (a frame shown to depend on what rendered before it).
    void erase(const BackendIdentity& backend, const std::string& canonical, int width, int height) const;

    // Identity of a backend without loading it: valid for the same name and library (the path the name resolves to:
    // another shim build is another library) while the environment that steers Mesa and the library file are
    // unchanged.
    std::optional<BackendIdentity> load_identity(const BackendSpec& backend) const;
    void store_identity(const BackendSpec& backend, const BackendIdentity& identity) const;

    static std::string default_dir();

  private:
    std::string key_text(const BackendIdentity& backend, const std::string& canonical, int width, int height) const;
    std::string dir_;
    bool enabled_;
};

// "size:mtime_ns" of a file, or "" when it cannot be read.
std::string file_stamp(const std::string& path);

} // namespace ffc
