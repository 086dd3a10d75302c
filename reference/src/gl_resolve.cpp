// resolve_gl_table (gl_resolve.h).
#include "ffconform/gl_resolve.h"

#include <string>

namespace ffc {

Status resolve_gl_table(const GlLookup& lookup, GlTable& table) {
    void** slots = gl_table_slots(table);
    for (int i = 0; i < kGlTableSize; ++i) {
        slots[i] = lookup(kGlTableNames[i]);
        if (!slots[i]) return Error{std::string("provides no ") + kGlTableNames[i]};
    }
    return Ok{};
}

} // namespace ffc
