#include "prehend/geometry/random.h"

#include <cmath>
#include <numbers>

namespace prehend::geometry {

// Lemire, "Fast Random Integer Generation in an Interval", ACM TOMACS 29(1), 2019: multiply a
// 64-bit draw by n and keep the high word; reject the few low words that would bias the result.
std::uint64_t Random::index(std::uint64_t n) {
  __extension__ using u128 = unsigned __int128;
  u128 m = static_cast<u128>(bits()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    while (low < threshold) {
      m = static_cast<u128>(bits()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

// Box-Muller: sqrt(-2 ln u1) cos(2 pi u2) with u1 in (0, 1] so the logarithm is finite. The
// second value of the pair is dropped so that the generator keeps no hidden state.
double Random::normal() {
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace prehend::geometry
