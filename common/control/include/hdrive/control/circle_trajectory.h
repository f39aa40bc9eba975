// Periodic reference (4.1): a uniform circle in the horizontal plane,
//   r_x_ref = c_x + R sin(2 pi f t),   r_y_ref = c_y + R cos(2 pi f t),
// R = 0.2 m, f = 0.25 Hz, centre c = 0 in the report (the centre is a tunable, issue 13). Defined for every t (it never ends); duration() is the
// length of the experiment that uses it.
#pragma once

#include "hdrive/control/trajectory.h"

namespace hdrive {

class CircleTrajectory final : public Trajectory {
 public:
  /// Throws std::invalid_argument for non-finite or non-positive radius, frequency or duration.
  explicit CircleTrajectory(double radius = 0.2, double frequency_hz = 0.25, double duration = 20.0,
                            const Vec2& centre = Vec2::Zero());

  [[nodiscard]] TrajectorySample sample(double t) const override;
  [[nodiscard]] double duration() const override { return duration_; }

  [[nodiscard]] double radius() const { return radius_; }               ///< [m]
  [[nodiscard]] double angular_rate() const { return omega_; }         ///< 2 pi f [rad/s]

 private:
  double radius_;
  double omega_;
  double duration_;
  Vec2 centre_;
};

}  // namespace hdrive
