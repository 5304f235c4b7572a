#pragma once
// The project's one seeded generator, splitmix64: fast, and the same numbers on every platform and
// standard library (std's distributions are not), so a seed names one answer everywhere.
#include <cstddef>
#include <cstdint>

namespace ara::core {

/// splitmix64's step and finaliser: a well-mixed 64-bit hash of `x`.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A uniform double in [0, 1) from the top 53 bits of `h`.
constexpr double unit_interval(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

/// The splitmix64 sequence from `state`.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    const std::uint64_t z = mix64(state);
    state += 0x9E3779B97F4A7C15ull;
    return z;
  }
  double uniform() { return unit_interval(next()); }                                        // [0, 1)
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }  // [0, n), n > 0
};

}  // namespace ara::core
