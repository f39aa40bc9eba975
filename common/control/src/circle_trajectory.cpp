#include "hdrive/control/circle_trajectory.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hdrive {

CircleTrajectory::CircleTrajectory(double radius, double frequency_hz, double duration)
    : radius_(radius), omega_(2.0 * std::numbers::pi * frequency_hz), duration_(duration) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(radius) || !positive(frequency_hz) || !positive(duration)) {
    throw std::invalid_argument("CircleTrajectory: radius, frequency and duration must be finite and > 0");
  }
}

TrajectorySample CircleTrajectory::sample(double t) const {
  const double s = std::sin(omega_ * t);
  const double c = std::cos(omega_ * t);
  const double rw = radius_ * omega_;
  return TrajectorySample{Vec2{radius_ * s, radius_ * c}, Vec2{rw * c, -rw * s},
                          Vec2{-rw * omega_ * s, -rw * omega_ * c}};
}

}  // namespace hdrive
