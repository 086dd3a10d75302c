// test_shim_rasterpos against Mesa's softpipe: GALLIUM_DRIVER is fixed per process, so the same cases run in this
// second executable with the shim's softpipe profile.
#define FFSHIM_RASTERPOS_DRIVER "softpipe"
#define FFSHIM_RASTERPOS_SEEDS 40
#include "test_shim_rasterpos.cpp"
