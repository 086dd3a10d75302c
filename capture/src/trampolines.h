// The generated side of the layer (capture/cmake/make_trampolines.cmake writes trampolines.S and
// capture_names.h): one entry per OSMesa* and gl* name of shim/api/mesa_exports.txt, in its order.
#pragma once

#include "capture_names.h"

#define FFCAP_HIDDEN __attribute__((visibility("hidden")))

extern "C" {
// The next definition of each name (dlsym(RTLD_NEXT, name)), or ffcap_missing; filled once at load.
FFCAP_HIDDEN extern void* ffcap_next[ffcap::names::kCount];
// A byte per name, per thread: the trampoline of name i sets byte i when it is called on this thread.
FFCAP_HIDDEN extern __thread unsigned char ffcap_called[ffcap::names::kCount]
    __attribute__((tls_model("initial-exec")));
// The names, sorted as mesa_exports.txt is (LC_ALL=C).
FFCAP_HIDDEN extern const char* const ffcap_names[ffcap::names::kCount];
// Each trampoline's address; null for a name the layer wraps in C++ (capture.cpp).
FFCAP_HIDDEN extern void* const ffcap_self[ffcap::names::kCount];
// Returns 0: where a name the next library lacks goes, so that calling it does not crash.
FFCAP_HIDDEN void ffcap_missing();
}
