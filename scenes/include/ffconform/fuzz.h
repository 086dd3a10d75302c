// The fuzzer's scenes: random legal scenes over every parameter the scene format has (scenes/README.md),
// deterministic by seed. `ffconform fuzz` renders them on two backends (ffconform/fuzz_run.h); `list --coverage`
// over them has no zero row (tests/test_fuzz.cpp).
#pragma once

#include "ffconform/case.h"
#include "ffconform/error.h"
#include "ffconform/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ffc {

// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014): our own generator
// and our own integer-to-double mapping, so a seed gives the same scenes with every standard library (the
// std:: distributions are implementation-defined).
class FuzzRandom {
  public:
    explicit FuzzRandom(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next();
    // Uniform in [0, 1): the top 53 bits of next() times 2^-53.
    double unit();
    // Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
    // Uniform integer in [lo, hi] (hi - lo < 2^32).
    int integer(int lo, int hi);
    // True with probability p.
    bool chance(double p) { return unit() < p; }

  private:
    std::uint64_t state_;
};

// Case `index` of seed `seed`: a random legal scene, its own of (seed, index) whatever the count (case K of
// --count 10 is case K of --count 2000). Validated by the scene parser (parse_scene(to_dom(s)), so it is exactly
// what a scene file of it gives). Its name is "fuzz_s<seed>_i<index>" (a scene file's name), its case id
// "fuzz/seed=<seed>/i=<index>".
Result<scene::Scene> fuzz_scene(std::uint64_t seed, std::uint64_t index);
std::string fuzz_case_id(std::uint64_t seed, std::uint64_t index);
// The case of fuzz_scene(seed, index), source "fuzz". Shade model phong gets the default suite's tolerance for
// it (1 LSB: phong against a GLSL reference); every other case is judged exactly.
Result<Case> fuzz_case(std::uint64_t seed, std::uint64_t index);
// Cases 0..count-1.
Result<std::vector<Case>> fuzz_cases(std::uint64_t seed, std::uint64_t count);

// Where Mesa 22.3 is known to depart from GL on a generated scene, so that a mismatch there is a known Mesa
// deviation (scenes/suites/mesa-deviations holds the case and its reason), not a shim bug: the name of that
// suite's scene, or "" when none applies.
std::string known_mesa_deviation(const scene::Scene& scene);

} // namespace ffc
