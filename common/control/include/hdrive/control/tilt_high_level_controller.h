// High-level controller with the tilt-aware IO law (tilt_io_law.h): Figure 3.2's structure with
// tilt4 (Appendix B) as the model, so the beam tilt phi is an output regulated to 0 by the law
// itself instead of being left to the Y1/Y2 servo loops.
//
// Outputs o = (y, phi, x); the experiment's reference (r_x, r_y) (3.6) maps to
//   o_ref = (r_x_ref, 0, D - r_y_ref)   (tilt4_coordinates.h at phi = 0: r_x = y, r_y = D - x).
// Per period, with the same pole placement as the rigid law (3.11) on each output,
//   nu = o_ref'' - k0 (o' - o_ref') - k1 (o - o_ref),    e'' + k0 e' + k1 e = 0 under the law,
// the currents (i_Y1, i_Y2, i_X) from tilt_io_currents() at the measured (or one-period
// propagated, see high_level_controller.h) state, and a virtual model of o (virtual_model.h)
// whose machine image Y1,2 = y_centre + y +- D sin phi, X = x_centre + x - D is the servo
// set-point. FeedbackSource as for the rigid law: virtual_model closes (3.11) on the virtual
// model (servo loops follow it, two hops per cycle), measured on the measured outputs (the
// direct-drive mode, no servo loops, docs/control.md "Direct drive").
#pragma once

#include "hdrive/control/control_status.h"
#include "hdrive/control/high_level_controller.h"
#include "hdrive/control/outer_loop.h"
#include "hdrive/control/tilt_io_law.h"
#include "hdrive/control/trajectory.h"
#include "hdrive/control/virtual_model.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/tilt4.h"

namespace hdrive {

struct TiltHighLevelConfig {
  Tilt4Params model{};          ///< the law's model of (B.4) (Table B.2 by default)
  OuterLoopGains gains{};       ///< (3.11) on each of y, phi, x (Table 4.1: double pole at -50)
  MachineGeometry geometry{};
  FeedbackSource feedback = FeedbackSource::virtual_model;
  TiltIoDomain domain{};
  double sample_period = 5e-4;  ///< [s]
};

struct TiltHighLevelOutput {
  Vec3 nu = Vec3::Zero();              ///< (y'', phi'', x'') [m/s^2, rad/s^2, m/s^2]
  Vec3 currents = Vec3::Zero();        ///< (i_Y1, i_Y2, i_X) [A]
  MachineCurrents feed_forward{};      ///< the same as amplifier currents
  ServoSetpoints setpoints{};          ///< virtual model at t_k in machine coordinates
  Vec3 output_error = Vec3::Zero();    ///< o_fb - o_ref used in (3.11)
  Vec2 virtual_link = Vec2::Zero();    ///< the virtual model's (r_x, r_y) = (y, D - x) [m]
  ControlStatus status = ControlStatus::ok;
};

/// (r_x, r_y) reference -> (y, phi, x) reference, position, velocity and acceleration.
struct TiltReference {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
};
[[nodiscard]] TiltReference tilt_reference(const Tilt4Params& p, const TrajectorySample& ref);

/// The tilt4 state one period dt on at constant rates (next_sample_link_state's analogue).
[[nodiscard]] Tilt4State next_sample_tilt4_state(const Tilt4State& x, double dt);

class TiltHighLevelController {
 public:
  /// Throws std::invalid_argument for a non-positive or non-finite sample period.
  explicit TiltHighLevelController(const TiltHighLevelConfig& config);

  /// Seed the virtual model from the measured (y, phi, x) and rates.
  void reset(const Tilt4State& measured);
  /// Two-hop start (HighLevelController::start_ahead): reset, then advance the model one period
  /// holding nu_k; returns nu_k. Non-finite input: nothing changes, returns zero.
  Vec3 start_ahead(const Tilt4State& measured, const TrajectorySample& ref);
  /// One period. A refused state (invalid_input, near_singular): zero outputs, model not advanced.
  [[nodiscard]] TiltHighLevelOutput step(const Tilt4State& measured, const TrajectorySample& ref);

  void set_gains(const OuterLoopGains& gains) noexcept { config_.gains = gains; }
  [[nodiscard]] const BasicVirtualModel<3>& virtual_model() const { return model_; }
  [[nodiscard]] const TiltHighLevelConfig& config() const { return config_; }

 private:
  [[nodiscard]] Vec3 outer_loop(const Vec3& o, const Vec3& o_dot, const TiltReference& r) const;

  TiltHighLevelConfig config_;
  BasicVirtualModel<3> model_;
};

}  // namespace hdrive
