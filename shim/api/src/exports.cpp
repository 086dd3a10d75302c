// The shared library's exported GL and OSMesa names: thin extern "C" wrappers over the static
// library's functions. Everything else in libOSMesa.so.8 is hidden (-fvisibility=hidden). The shim's own
// extensions (ffshim_select_profile, ffshim_set_per_pixel_lighting, ffshim_set_specular_model) are extern "C"
// already, declared with default visibility in ffshim/api.h; libOSMesa.map lists them.
#include "entry_points.h"
#include "osmesa_api.h"

#include "ffshim/api.h"

#define FFSHIM_EXPORT __attribute__((visibility("default")))

extern "C" {
#define FFSHIM_EXPORT_GL(ret, name, params, args) \
    FFSHIM_EXPORT ret gl##name params { return ffshim::gl::name args; }
#define FFSHIM_EXPORT_OSMESA(ret, name, params, args) \
    FFSHIM_EXPORT ret OSMesa##name params { return ffshim::osmesa::name args; }
FFSHIM_GL_ENTRY_POINTS(FFSHIM_EXPORT_GL)
FFSHIM_OSMESA_ENTRY_POINTS(FFSHIM_EXPORT_OSMESA)
}
