// `ffconform fuzz --illegal`: a case's call stream (docs/calls.md) with illegal GL calls mixed in, deterministic by
// seed. Every inserted call is one GL 1.x must reject with an error and no effect (a bad enum, a value out of
// range, a matrix stack under- or overflow, a call that is illegal between glBegin and glEnd, a bad or misplaced
// glBegin/glEnd), so the stream renders the frame the case renders, and the GL error after each call is the thing
// compared between the reference and the test backend.
#pragma once

#include "ffconform/calls.h"

#include <cstdint>
#include <string>

namespace ffc {

// Whether case `index` of seed `seed` gets illegal calls under --illegal (about one case in kIllegalShare),
// decided by the seed alone so that a case is in or out whatever --count.
inline constexpr int kIllegalShare = 2;
bool illegal_case_chosen(std::uint64_t seed, std::uint64_t index);

// `stream` with 1 to 8 illegal calls (or blocks of them: a stack overflow is 33 pushes and 33 pops) inserted, the
// choice of calls and places a function of (seed, index) alone. Tracks glBegin/glEnd and the matrix mode and
// stack depths of the stream so that every inserted call is illegal where it lands and the legal calls keep their
// effect (a push past the stack's depth is paired with pops that leave the stack as it was).
calls::Stream mix_illegal_calls(const calls::Stream& stream, std::uint64_t seed, std::uint64_t index);

} // namespace ffc
