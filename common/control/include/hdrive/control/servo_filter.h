// Per-sample PI lead/lag servo filter (servo_design.h), one per motor:
//   current = C(z) error + feed_forward, clipped to [-limit, limit]   [A]
// with error = set-point - measured position [m].
//
// Structure: w = low_pass(lead(error)); proportional part K w; integral part
// I_k = I_{k-1} + K g (w_k + w_{k-1}) with g = design.integrator_gain (Tustin of wi/s).
// Anti-windup (AntiWindup::conditional_integration, the default): the integral update is
// skipped on a sample where the unclipped output would exceed the limit and the update pushes
// further out; it resumes as soon as the error drives the output back. AntiWindup::none keeps
// integrating (for comparison only).
// Non-finite inputs: zero current, status invalid_input, states unchanged. Never returns NaN.
#pragma once

#include "hdrive/control/control_status.h"
#include "hdrive/control/servo_design.h"

namespace hdrive {

enum class AntiWindup { conditional_integration, none };

struct ServoOutput {
  double current = 0.0;  ///< [A], |current| <= limit
  ControlStatus status = ControlStatus::ok;
};

class ServoFilter {
 public:
  /// Throws std::invalid_argument for a non-positive or non-finite current limit.
  ServoFilter(const ServoDesign& design, double current_limit,
              AntiWindup anti_windup = AntiWindup::conditional_integration);

  /// One sample: error [m], feed-forward current [A].
  [[nodiscard]] ServoOutput step(double error, double feed_forward = 0.0);

  /// All states zero.
  void reset();
  /// Bumpless enable: states as if error had been constant for ever, with the integral part
  /// chosen so that step(error, feed_forward) returns `current` (clipped to the limit).
  void seed(double error, double feed_forward, double current);

  [[nodiscard]] double integral() const { return integral_; }  ///< integral part [A]
  [[nodiscard]] double current_limit() const { return limit_; }
  [[nodiscard]] const ServoDesign& design() const { return design_; }

 private:
  ServoDesign design_;
  double limit_;
  AntiWindup anti_windup_;
  double lead_in_ = 0.0, lead_out_ = 0.0;  // lead section u_{k-1}, y_{k-1}
  double lp_out_ = 0.0;                    // low-pass y_{k-1} (its u_{k-1} is lead_out_)
  double integral_ = 0.0;                  // I_{k-1} [A]
};

}  // namespace hdrive
