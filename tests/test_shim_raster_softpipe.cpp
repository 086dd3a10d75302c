// The raster comparison against Mesa's softpipe: GALLIUM_DRIVER is fixed per process, so the same
// cases run in this second executable with the shim's softpipe profile.
#define FFSHIM_RASTER_DRIVER "softpipe"
#define FFSHIM_RASTER_SOFTPIPE // shim:fast is checked against llvmpipe only
#include "test_shim_raster.cpp"
