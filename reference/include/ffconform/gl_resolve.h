// Filling a GlTable (scenes/include/ffconform/gl_table.h) from an implementation's entry points, found by name.
// One resolver for everything that drives GL through the table: the OSMesa backends and the tests that run the
// system libOSMesa and the shim side by side.
#pragma once

#include "ffconform/error.h"
#include "ffconform/gl_table.h"

#include <functional>

namespace ffc {

// Where an implementation keeps the function of a GL name ("glEnable"): a library's dlsym, OSMesaGetProcAddress,
// ffshim::lookup. nullptr when it has none.
using GlLookup = std::function<void*(const char* name)>;

// Fills every entry of `table`, in kGlTableNames' order. On failure names the first missing entry point
// ("provides no glFoo"); the table is then partly filled and must not be used.
Status resolve_gl_table(const GlLookup& lookup, GlTable& table);

} // namespace ffc
