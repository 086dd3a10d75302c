// Shared prologue macros of the GL entry points.
#pragma once

#include "context.h"
#include "entry_points.h"

#include <array>
#include <cstring>

// The current context, or return (GL calls without a current context do nothing).
#define FF_CTX(...)                                                                                \
    osmesa_context* c = ::ffshim::api::current();                                                  \
    if (!c) return __VA_ARGS__

// Display-list compile: store the call (arguments captured by value) and, in GL_COMPILE mode,
// return without executing it. Outside a glNewList the command is not even built (it would cost
// more than a glVertex), and its building is out of line (record_call): an entry point such as
// glVertex3f keeps the prologue of the call it executes, not that of a std::function's.
#define FF_SAVE(call) FF_SAVE_AS(::ffshim::api::ListCall::state, call)
// FF_SAVE of a call that is not a plain state call to Mesa's list compiler (ListCall).
#define FF_SAVE_AS(kind, call)                                                                     \
    if (c->lists.compiling && ::ffshim::api::record_call(c, [=]() { call; }, kind)) [[unlikely]] return

// Calls that are illegal between glBegin and glEnd: GL_INVALID_OPERATION and no effect.
// They also end Mesa's immediate-mode vertex format, as its FLUSH_VERTICES does (vbo_reset).
#define FF_OUTSIDE_BEGIN_END(...)                                                                  \
    if (c->in_begin_end) {                                                                         \
        ::ffshim::api::set_error(c, GL_INVALID_OPERATION);                                         \
        return __VA_ARGS__;                                                                        \
    } else                                                                                         \
        ::ffshim::api::vbo_reset(c)

#define FF_ERROR(e, ...)                                                                           \
    do {                                                                                           \
        ::ffshim::api::set_error(c, e);                                                            \
        return __VA_ARGS__;                                                                        \
    } while (0)

namespace ffshim::api {

// FF_SAVE's recording: the call as a list command, built only inside glNewList.
template <typename Call>
[[gnu::noinline, gnu::cold]] bool record_call(osmesa_context* c, const Call& call, ListCall kind) {
    return record(c, ListCommand(call), kind);
}

} // namespace ffshim::api
