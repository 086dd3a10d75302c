// Feedback and selection against Mesa's softpipe: GALLIUM_DRIVER is fixed per process, so the same cases run in
// this second executable with the shim's softpipe profile (and DRAW_USE_LLVM=0, without which softpipe's lit
// feedback crashes inside LLVM).
#define FFSHIM_FEEDBACK_DRIVER "softpipe"
#include "test_shim_feedback.cpp"
