// The drop-in's stubs: an exported function for every gl* name Mesa's libOSMesa.so.8 exports and the shim
// does not implement (cmake/make_stubs.cmake writes them from mesa_exports.txt; stubs.cpp is what they run).
// Only the shared library has them: the in-process static library exports no GL name, and ffshim::lookup
// knows only what the shim implements. This header includes no GL header, so that the generated file can
// declare every GL name with the stubs' own type.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace ffshim::stubs {

// What every stub returns. x86-64 System V returns a 16-byte aggregate of an integer and a double in rax and
// xmm0: a caller that expects an integer, a pointer or a GLboolean reads 0 from rax, one that expects a float
// or a double reads 0 from xmm0 (no GL function Mesa exports returns either; this holds if one did). The
// stubs take no parameters: a caller's arguments are in registers or in the stack space the caller pops, so
// ignoring them is safe for any signature.
struct ZeroReturn {
    std::uint64_t integer;
    double floating;
};

// A stub's body: GL_INVALID_OPERATION on the current context (none current: nothing) and, the first time in
// the process (`reported`, thread-safe), `ffshim: <name> is not implemented; the frame may differ from
// Mesa's` on stderr.
ZeroReturn unimplemented(const char* name, std::atomic_flag& reported) noexcept;

// A stub's own type: a function pointer (not void*), so that kStubs is constant-initialized, relocated by the loader
// with no code run at load time.
using StubFunction = ZeroReturn (*)() noexcept;
struct Stub {
    const char* name;
    StubFunction function;
};
// Every gl* name of mesa_exports.txt, sorted (strcmp), with its stub (also where the shim implements the
// name: its export then overrides the weak one, and OSMesaGetProcAddress asks ffshim::lookup first).
extern const Stub kStubs[];
extern const std::size_t kStubCount;

} // namespace ffshim::stubs

// ffshim_stub_<name>: the stub (hidden); <name>: the exported weak alias of it.
#define FFSHIM_STUB(index, name)                                                                             \
    extern "C" __attribute__((visibility("hidden")))                                                         \
    ffshim::stubs::ZeroReturn ffshim_stub_##name() noexcept {                                                \
        return ffshim::stubs::unimplemented(#name, g_reported[index]);                                       \
    }                                                                                                        \
    extern "C" __attribute__((weak, visibility("default"), alias("ffshim_stub_" #name)))                     \
    ffshim::stubs::ZeroReturn                                                                                \
    name() noexcept;
#define FFSHIM_STUB_ADDRESS(name) &ffshim_stub_##name

// OSMesaGetProcAddress's answer for a name ffshim::lookup does not know: the stub of a name Mesa exports; for
// another name that starts with "gl" a stub of its own (the same one each time; at most kDynamicStubs such
// names), as Mesa's glapi hands out a dispatch entry for any gl* name; else null. Defined in the drop-in only
// (stubs.cpp); a weak reference in osmesa.cpp, so the in-process library (no stubs) answers null.
extern "C" void* ffshim_unimplemented_entry_point(const char* name) noexcept;
