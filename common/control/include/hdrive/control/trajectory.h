// Reference trajectories for the outputs y = (r_x, r_y) (3.6). New trajectories implement this
// interface; the controllers only see TrajectorySample.
#pragma once

#include "hdrive/model/types.h"

namespace hdrive {

/// Reference at one instant: position [m], velocity [m/s], acceleration [m/s^2] of (r_x, r_y).
struct TrajectorySample {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  Vec2 acceleration = Vec2::Zero();
};

/// Every value of the sample is finite (the controllers refuse anything else as invalid input).
[[nodiscard]] inline bool all_finite(const TrajectorySample& r) {
  return r.position.allFinite() && r.velocity.allFinite() && r.acceleration.allFinite();
}

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Reference at time t [s]. Defined for every t: before 0 and after duration() the
  /// implementation says what it holds. Must not allocate or throw (called per sample).
  [[nodiscard]] virtual TrajectorySample sample(double t) const = 0;
  /// Length of the trajectory [s].
  [[nodiscard]] virtual double duration() const = 0;

 protected:
  Trajectory() = default;
  Trajectory(const Trajectory&) = default;
  Trajectory& operator=(const Trajectory&) = default;
  Trajectory(Trajectory&&) = default;
  Trajectory& operator=(Trajectory&&) = default;
};

}  // namespace hdrive
