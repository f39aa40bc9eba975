// High-level controller of Figure 3.2: reference sample + outer loop (3.11) + IO-linearizing law
// (derived from (3.2), see io_linearizing_law.h) + virtual internal model (virtual_model.h).
//
// Per control period k (period T):
//   1. e = y_fb - y_ref with (y_fb, y_fb') from the virtual model or the measurement
//      (FeedbackSource), nu_k = y_ref'' - k0 e' - k1 e                                  (3.11)
//   2. (i_Y, i_X) = IO law at the MEASURED (theta, theta') and nu_k; the unactuated link can only
//      be measured. These currents are the servo's current feed-forward (both Y motors get i_Y).
//   3. Servo set-points = the virtual model's state at t_k mapped to machine coordinates with
//      Y1 = Y2 (machine_coordinates.h), so the beam is not asked to tilt; then the virtual model
//      advances to t_{k+1} holding nu_k.
//
// FeedbackSource, default virtual_model. Kosuge's scheme closes the nonlinear law around the
// virtual model: the outer loop is then an exactly known linear discrete loop (double pole near
// -50 for Table 4.1 gains) whatever the servo does, the servo gets smooth, mutually consistent
// (r, r', r'') references, and no differentiated encoder noise reaches nu and the feed-forward.
// Disturbances on the real axes (friction, cogging, model mismatch) are left to the servo's
// integral action. `measured` closes (3.11) around the measured (r, r') instead; it reacts to
// servo errors, at the price of a loop that interacts with the servo's dynamics.
//
// Timing (docs/control.md, "Two hops per cycle"): with virtual_model feedback nothing of the
// set-point for sample k+1 but the link state needs sample k+1, so the supervisor computes it
// from sample k (setpoint_lead() = 1) and the servo answers sample k without waiting for another
// process. Then step() gets the reference at t_{k+1} and next_sample_link_state() of the
// measured sample k, and start_ahead() brings the model to t_{k+1} at the start. measured
// feedback needs r, r' of the same sample: lead 0, set-point k from sample k.
#pragma once

#include <cstdint>

#include "hdrive/control/control_status.h"
#include "hdrive/control/controller_interface.h"  // ServoSetpoints
#include "hdrive/control/outer_loop.h"
#include "hdrive/control/trajectory.h"
#include "hdrive/control/virtual_model.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Which (r, r') the outer loop (3.11) closes on; theta, theta' always come from measurement.
enum class FeedbackSource { virtual_model, measured };

struct HighLevelConfig {
  Rigid3Params model{};             ///< controller's model of (3.2) (Table 4.1 by default)
  OuterLoopGains gains{};           ///< (3.11), Table 4.1
  MachineGeometry geometry{};       ///< link <-> machine coordinates
  FeedbackSource feedback = FeedbackSource::virtual_model;
  double sample_period = 5e-4;      ///< control period T [s] (2 kHz)
};

/// How many samples after the measured sample it is computed from a set-point is for: 1 for
/// virtual_model feedback (two hops per cycle), 0 for measured feedback (same sample).
[[nodiscard]] constexpr std::uint64_t setpoint_lead(FeedbackSource f) {
  return f == FeedbackSource::virtual_model ? 1 : 0;
}

/// The link state the IO law is evaluated at for the sample after the measured one `x` (dt
/// later) under the two-hop timing: positions advanced at constant rates, q + dt q', rates held
/// (docs/control.md, "Two hops per cycle", says why and what it costs).
[[nodiscard]] Rigid3State next_sample_link_state(const Rigid3State& x, double dt);

struct HighLevelOutput {
  Vec2 nu = Vec2::Zero();           ///< outer-loop accelerations (r_x'', r_y'') [m/s^2]
  Vec2 currents = Vec2::Zero();     ///< IO-law currents (i_Y, i_X) [A]
  MachineCurrents feed_forward{};   ///< the same as amplifier currents (i_X, i_Y1 = i_Y2 = i_Y)
  ServoSetpoints setpoints{};       ///< virtual model at t_k in machine coordinates
  Vec2 tracking_error = Vec2::Zero();  ///< e = y_fb - y_ref [m] used in (3.11)
  ControlStatus status = ControlStatus::ok;
};

class HighLevelController {
 public:
  /// Throws std::invalid_argument for a non-positive or non-finite sample period.
  explicit HighLevelController(const HighLevelConfig& config);

  /// Seed the virtual model from the measured link state (no jump at enable).
  void reset(const Rigid3State& measured);
  /// Two-hop start at sample k: reset(measured), then advance the model to t_{k+1} holding nu_k
  /// of (3.11) with `ref` (the reference at t_k); returns nu_k [m/s^2]. Sample k itself keeps the
  /// set-point already sent for it (hold); the next step() is for sample k+1. Non-finite input:
  /// nothing changes, returns zero.
  Vec2 start_ahead(const Rigid3State& measured, const TrajectorySample& ref);

  /// One control period. Non-finite measured state or reference: zero outputs, status
  /// invalid_input, virtual model not advanced.
  [[nodiscard]] HighLevelOutput step(const Rigid3State& measured, const TrajectorySample& ref);

  /// New outer-loop gains from the next step() on (a live retune at a cycle boundary: the
  /// virtual model keeps its state, so nu changes only by what the new gains make of the error).
  void set_gains(const OuterLoopGains& gains) noexcept { config_.gains = gains; }
  [[nodiscard]] const VirtualModel& virtual_model() const { return model_; }
  [[nodiscard]] const HighLevelConfig& config() const { return config_; }

 private:
  HighLevelConfig config_;
  VirtualModel model_;
};

}  // namespace hdrive
