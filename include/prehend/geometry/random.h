// Seeded random numbers that give the same sequence on every platform (std distributions do
// not). Every function that draws takes a Random& from its caller.
#pragma once

#include <cstdint>
#include <random>

namespace prehend::geometry {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (Lemire's method, unbiased).
  std::uint64_t index(std::uint64_t n);
  /// Standard normal (Box-Muller from uniform()).
  double normal();
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace prehend::geometry
