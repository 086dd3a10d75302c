// The Mesa version check: the shim's driver profiles model one Mesa release (docs/mesa-facts.md); a run whose
// Mesa side loaded another compares against a Mesa the shim was not made to match, and says so.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/report.h"

#include <optional>
#include <string>

namespace ffc {

// The Mesa release the shim's profiles model.
inline constexpr const char* kModelledMesaVersion = "22.3.6";

// The Mesa version in a GL_VERSION string ("4.5 (Compatibility Profile) Mesa 22.3.6" -> "22.3.6",
// "... Mesa 23.1.0-devel (git-abc)" -> "23.1.0-devel"); "" when it names none.
std::string mesa_version_in(const std::string& gl_version);

// The check for a run of two sides: set when a side is a Mesa or OSMesa backend whose GL_VERSION names a Mesa
// version (the first side whose version differs from the modelled one, else the first Mesa side).
std::optional<MesaVersionCheck> check_mesa_version(const BackendSpec& ref, const BackendIdentity& ref_identity,
                                                   const BackendSpec& test, const BackendIdentity& test_identity);

// The one warning line for a mismatch (without the "ffconform: " prefix).
std::string mesa_version_warning(const MesaVersionCheck& check, const std::string& side_name);

} // namespace ffc
