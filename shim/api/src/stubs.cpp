// What the drop-in's stubs do (stubs.h), and OSMesaGetProcAddress's answer for the names the shim does not
// implement. In the drop-in only: the generated stubs.cpp of the build folder defines the stubs themselves.
#include "stubs.h"

#include "context.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>

namespace ffshim::stubs {

ZeroReturn unimplemented(const char* name, std::atomic_flag& reported) noexcept {
    if (osmesa_context* c = api::current()) api::set_error(c, GL_INVALID_OPERATION);
    // One line, once per function and process; fprintf writes it whole (stderr is locked per call).
    if (!reported.test_and_set(std::memory_order_relaxed))
        std::fprintf(stderr, "ffshim: %s is not implemented; the frame may differ from Mesa's\n", name);
    return {};
}

namespace {

// Names outside Mesa's exports that start with "gl": Mesa's glapi gives each one a dispatch entry of its own
// (the same pointer for the same name), which sets GL_INVALID_OPERATION when called with a context current
// and does nothing without one, until its table of such entries is full; then OSMesaGetProcAddress returns
// NULL (measured on 22.3.6: 255 names in a fresh process; docs/mesa-facts.md, "OSMesaGetProcAddress"). Those
// calls do on Mesa what they do here, so they print nothing.
constexpr std::size_t kDynamicStubs = 255;

ZeroReturn dynamic_stub_body() noexcept {
    if (osmesa_context* c = api::current()) api::set_error(c, GL_INVALID_OPERATION);
    return {};
}

// One function per entry: a program compares the pointers it got, so each name needs an address of its own.
template <std::size_t I> ZeroReturn dynamic_stub() noexcept {
    return dynamic_stub_body();
}

template <std::size_t... I>
constexpr std::array<StubFunction, sizeof...(I)> dynamic_stub_table(std::index_sequence<I...>) {
    return {&dynamic_stub<I>...};
}
// Function pointers, not void*: constant-initialized (no code at load time).
constexpr std::array<StubFunction, kDynamicStubs> kDynamicStubTable =
    dynamic_stub_table(std::make_index_sequence<kDynamicStubs>{});

struct DynamicNames {
    std::mutex mutex;
    std::array<std::string, kDynamicStubs> names;
    std::size_t used = 0;
};
DynamicNames& dynamic_names() {
    static DynamicNames d;
    return d;
}

void* dynamic_entry(const char* name) {
    DynamicNames& d = dynamic_names();
    const std::lock_guard lock(d.mutex);
    for (std::size_t i = 0; i < d.used; ++i)
        if (d.names[i] == name) return reinterpret_cast<void*>(kDynamicStubTable[i]);
    if (d.used == kDynamicStubs) return nullptr;
    d.names[d.used] = name;
    return reinterpret_cast<void*>(kDynamicStubTable[d.used++]);
}

} // namespace
} // namespace ffshim::stubs

extern "C" void* ffshim_unimplemented_entry_point(const char* name) noexcept {
    using namespace ffshim::stubs;
    if (!name) return nullptr;
    // kStubs is sorted by strcmp (mesa_exports.txt is sorted in the C locale).
    std::size_t lo = 0, hi = kStubCount;
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        const int order = std::strcmp(kStubs[mid].name, name);
        if (order == 0) return reinterpret_cast<void*>(kStubs[mid].function);
        if (order < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (name[0] != 'g' || name[1] != 'l') return nullptr;
    try {
        return dynamic_entry(name);
    } catch (...) { // std::bad_alloc of the name's copy: no entry, as when the table is full
        return nullptr;
    }
}
