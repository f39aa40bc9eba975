#include "hdrive/control/circle_trajectory.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hdrive {

CircleTrajectory::CircleTrajectory(double radius, double frequency_hz, double duration, const Vec2& centre)
    : radius_(radius), omega_(2.0 * std::numbers::pi * frequency_hz), duration_(duration), centre_(centre) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(radius) || !positive(frequency_hz) || !positive(duration)) {
    throw std::invalid_argument("CircleTrajectory: radius, frequency and duration must be finite and > 0");
  }
  if (!centre.allFinite()) throw std::invalid_argument("CircleTrajectory: centre must be finite");
}

TrajectorySample CircleTrajectory::sample(double t) const {
  const double s = std::sin(omega_ * t);
  const double c = std::cos(omega_ * t);
  const double rw = radius_ * omega_;
  return TrajectorySample{Vec2{radius_ * s, radius_ * c} + centre_, Vec2{rw * c, -rw * s},
                          Vec2{-rw * omega_ * s, -rw * omega_ * c}};
}

}  // namespace hdrive
