// Seeded Gaussian noise that gives the same sequence on every platform and standard library
// (std::normal_distribution's algorithm is unspecified): splitmix64 (Steele, Lea, Flood, "Fast
// splittable pseudorandom number generators", OOPSLA 2014) for uniform 64-bit words, and the
// Box-Muller transform (Box, Muller, Ann. Math. Statist. 29, 1958) for a standard normal from two
// uniforms u1 in (0, 1], u2 in [0, 1): n = sqrt(-2 ln u1) cos(2 pi u2). One normal per two words.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace hdrive::twin {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 0) : state_(seed) {}
  void reseed(std::uint64_t seed) { state_ = seed; }

  /// A uniform 64-bit word.
  std::uint64_t next_word() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// A standard normal sample.
  double next() {
    constexpr double kUnit = 1.0 / 9007199254740992.0;  // 2^-53
    const double u1 = static_cast<double>((next_word() >> 11) + 1) * kUnit;
    const double u2 = static_cast<double>(next_word() >> 11) * kUnit;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace hdrive::twin
