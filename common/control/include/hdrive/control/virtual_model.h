// Virtual internal model of virtual internal model following control (Kosuge, Furuta, Yokoyama,
// ICRA 1987; the report's Figure 3.2): the high-level output nu = r'' [m/s^2] is integrated twice
// into the position/velocity references the low-level servos follow.
//
// The model is a pair of double integrators (r_x, r_y). nu is held constant over a control
// period (zero-order hold), so advancing by dt is exact:
//   r <- r + v dt + a dt^2/2,   v <- v + a dt.
// Seed it from the measured position (and velocity) when the controller is enabled so the
// servo references do not jump.
#pragma once

#include "hdrive/model/types.h"

namespace hdrive {

class VirtualModel {
 public:
  /// Set position [m] and velocity [m/s]; the held acceleration becomes zero.
  void seed(const Vec2& position, const Vec2& velocity = Vec2::Zero());
  /// Hold acceleration a [m/s^2] over dt [s] and advance exactly.
  void advance(const Vec2& acceleration, double dt);

  [[nodiscard]] const Vec2& position() const { return position_; }          ///< [m]
  [[nodiscard]] const Vec2& velocity() const { return velocity_; }          ///< [m/s]
  [[nodiscard]] const Vec2& acceleration() const { return acceleration_; }  ///< last held [m/s^2]

 private:
  Vec2 position_ = Vec2::Zero();
  Vec2 velocity_ = Vec2::Zero();
  Vec2 acceleration_ = Vec2::Zero();
};

}  // namespace hdrive
