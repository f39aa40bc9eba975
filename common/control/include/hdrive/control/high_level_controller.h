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
#pragma once

#include "hdrive/control/control_status.h"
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

/// Servo set-points in machine coordinates (Y1 = Y2).
struct ServoSetpoints {
  MachinePosition position{};  ///< [m]; theta is the measured link angle (not servoed)
  MachinePosition velocity{};  ///< [m/s]; theta holds the measured link rate
};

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

  /// One control period. Non-finite measured state or reference: zero outputs, status
  /// invalid_input, virtual model not advanced.
  [[nodiscard]] HighLevelOutput step(const Rigid3State& measured, const TrajectorySample& ref);

  [[nodiscard]] const VirtualModel& virtual_model() const { return model_; }
  [[nodiscard]] const HighLevelConfig& config() const { return config_; }

 private:
  HighLevelConfig config_;
  VirtualModel model_;
};

}  // namespace hdrive
