// Virtual internal model of virtual internal model following control (Kosuge, Furuta, Yokoyama,
// ICRA 1987; the report's Figure 3.2): the high-level output nu = y'' is integrated twice into
// the position/velocity references the low-level servos follow.
//
// The model is N double integrators: (r_x, r_y) for the rigid law [m], (y, phi, x) for the
// tilt-aware law (tilt_high_level_controller.h) [m, rad, m]. nu is held constant over a control
// period (zero-order hold), so advancing by dt is exact:
//   r <- r + v dt + a dt^2/2,   v <- v + a dt.
// Seed it from the measured position (and velocity) when the controller is enabled so the
// servo references do not jump.
#pragma once

#include "hdrive/model/types.h"

namespace hdrive {

template <int N>
class BasicVirtualModel {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  /// Set position and velocity; the held acceleration becomes zero.
  void seed(const Vec& position, const Vec& velocity = Vec::Zero()) {
    position_ = position;
    velocity_ = velocity;
    acceleration_.setZero();
  }
  /// Hold acceleration a over dt [s] and advance exactly.
  void advance(const Vec& acceleration, double dt) {
    position_ += velocity_ * dt + 0.5 * acceleration * dt * dt;
    velocity_ += acceleration * dt;
    acceleration_ = acceleration;
  }

  [[nodiscard]] const Vec& position() const { return position_; }
  [[nodiscard]] const Vec& velocity() const { return velocity_; }
  [[nodiscard]] const Vec& acceleration() const { return acceleration_; }  ///< last held

 private:
  Vec position_ = Vec::Zero();
  Vec velocity_ = Vec::Zero();
  Vec acceleration_ = Vec::Zero();
};

/// The rigid law's model of (r_x, r_y) [m, m/s, m/s^2].
using VirtualModel = BasicVirtualModel<2>;

}  // namespace hdrive
