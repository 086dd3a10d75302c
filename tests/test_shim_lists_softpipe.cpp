// test_shim_lists against Mesa's softpipe: GALLIUM_DRIVER is fixed per process, so the same cases run in this second
// executable with the shim's softpipe profile.
#define FFSHIM_LISTS_DRIVER "softpipe"
#include "test_shim_lists.cpp"
