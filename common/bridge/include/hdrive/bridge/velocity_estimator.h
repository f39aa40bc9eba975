// Velocity from successive encoder positions (the rig's encoders give positions only).
//
// Filter: backward difference followed by a first-order low-pass, per channel,
//   d_k = (p_k - p_{k-1}) / T,        v_k = a v_{k-1} + (1 - a) d_k,        a = exp(-2 pi f_c T),
// i.e. the step-invariant discretisation of 1/(s/(2 pi f_c) + 1) applied to the difference
// quotient. DC gain 1 (a constant velocity is estimated exactly once the transient has died
// out), lag about 1/(2 pi f_c) + T/2. The first sample after reset() only seeds p_{k-1}
// (velocity 0). One count of quantisation gives a noise step of (1 - a)/(counts_per_unit T).
#pragma once

#include <array>

#include "hdrive/bridge/device.h"

namespace hdrive::bridge {

class VelocityEstimator {
 public:
  using Values = std::array<double, kEncoders>;

  /// period T [s] > 0, cutoff f_c [Hz] > 0 (checked by bridge_config.h's validate()).
  VelocityEstimator(double period, double cutoff);

  /// Forget the history: the next update() seeds the previous position.
  void reset();
  /// Feed one sample of positions [m, rad]; returns the velocity estimates [m/s, rad/s].
  const Values& update(const Values& position);

  [[nodiscard]] const Values& velocity() const { return v_; }
  /// The filter pole a.
  [[nodiscard]] double pole() const { return a_; }

 private:
  double period_;
  double a_;
  bool seeded_ = false;
  Values previous_{};
  Values v_{};
};

}  // namespace hdrive::bridge
