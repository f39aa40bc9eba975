#include "hdrive/control/outer_loop.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hdrive {

OuterLoopGains::OuterLoopGains(double k0, double k1) : k0_(k0), k1_(k1) {
  if (!std::isfinite(k0) || !std::isfinite(k1) || k0 <= 0.0 || k1 <= 0.0) {
    throw std::invalid_argument(
        "OuterLoopGains: (3.11) needs finite k0 > 0 and k1 > 0 for s^2 + k0 s + k1 to be Hurwitz; got k0 = " +
        std::to_string(k0) + ", k1 = " + std::to_string(k1));
  }
}

std::array<std::complex<double>, 2> OuterLoopGains::closed_loop_poles() const {
  // s = (-k0 +- sqrt(k0^2 - 4 k1)) / 2
  const std::complex<double> root = std::sqrt(std::complex<double>(k0_ * k0_ - 4.0 * k1_, 0.0));
  return {(-k0_ - root) / 2.0, (-k0_ + root) / 2.0};
}

Vec2 outer_loop_acceleration(const OuterLoopGains& g, const Vec2& y, const Vec2& y_dot,
                             const TrajectorySample& ref) {
  return ref.acceleration - g.k0() * (y_dot - ref.velocity) - g.k1() * (y - ref.position);
}

}  // namespace hdrive
