// Outer (high-level) tracking loop (3.11), per output y_i in (r_x, r_y):
//   nu_i = y_ref_i'' - k0 e_i' - k1 e_i,   e_i = y_i - y_ref_i.
// With r'' = nu (the IO law) the error obeys e'' + k0 e' + k1 e = 0, poles s^2 + k0 s + k1 = 0.
// Table 4.1: k0 = 100 1/s, k1 = 2500 1/s^2, a double pole at -50 1/s.
#pragma once

#include <array>
#include <complex>

#include "hdrive/control/trajectory.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Gains of (3.11), validated at construction: both finite and positive (Hurwitz).
class OuterLoopGains {
 public:
  /// Throws std::invalid_argument when k0 or k1 is not finite or not positive.
  explicit OuterLoopGains(double k0 = 100.0, double k1 = 2500.0);

  [[nodiscard]] double k0() const { return k0_; }  ///< [1/s]
  [[nodiscard]] double k1() const { return k1_; }  ///< [1/s^2]

  /// Roots of s^2 + k0 s + k1 [1/s]; (-50, -50) for the defaults.
  [[nodiscard]] std::array<std::complex<double>, 2> closed_loop_poles() const;

 private:
  double k0_;
  double k1_;
};

/// nu = y_ref'' - k0 (y' - y_ref') - k1 (y - y_ref) for both outputs [m/s^2].
[[nodiscard]] Vec2 outer_loop_acceleration(const OuterLoopGains& g, const Vec2& y, const Vec2& y_dot,
                                           const TrajectorySample& ref);

}  // namespace hdrive
