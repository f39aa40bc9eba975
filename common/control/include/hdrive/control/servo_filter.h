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

  /// Live retune at a cycle boundary (no allocation, no throw): the new design and limit from the
  /// next step() on, with the states transferred bumplessly. The next output is affine in the
  /// next error e_k, u_k = A + D e_k, with direct feed-through D = direct_gain(); the sections keep
  /// their states and the integral absorbs the change of A + D e_{k-1}, so at e_k = e_{k-1} the
  /// new filter gives exactly what the old one would have. Hence, before clipping and with the
  /// same feed-forward, u_new,k - u_old,k = (D_new - D_old)(e_k - e_{k-1}): the swap adds no jump
  /// beyond what the new gain makes of the error's change over that sample. `design` must come
  /// from design_servo() and `current_limit` be finite and > 0 (validated by the caller).
  void retune(const ServoDesign& design, double current_limit) noexcept;
  /// d u_k / d e_k of the next step: K (1 + g) b0_lp b0_lead [A/m].
  [[nodiscard]] double direct_gain() const noexcept;
  /// The error of the last step [m] (0 after reset).
  [[nodiscard]] double last_error() const noexcept { return lead_in_; }

  [[nodiscard]] double integral() const { return integral_; }  ///< integral part [A]
  [[nodiscard]] double current_limit() const { return limit_; }
  [[nodiscard]] const ServoDesign& design() const { return design_; }

 private:
  ServoDesign design_;
  double limit_;
  AntiWindup anti_windup_;
  /// u_k - ff for error e, before the anti-windup and the clip (the current states).
  [[nodiscard]] double unclipped_next(double error) const noexcept;

  double lead_in_ = 0.0, lead_out_ = 0.0;  // lead section u_{k-1}, y_{k-1}
  double lp_out_ = 0.0;                    // low-pass y_{k-1} (its u_{k-1} is lead_out_)
  double integral_ = 0.0;                  // I_{k-1} [A]
};

}  // namespace hdrive
