// The controller interface: what the supervisor needs of a high-level control law that follows an
// experiment's reference (docs/controllers.md). The built-in laws (io_linearizing_controller.h:
// vimfc and ideal) and every controller plugin (controller_plugin.h) implement it.
//
// Per running sample k the supervisor hands the controller the link state of measured sample k,
// its time and index, and the experiment's reference at the sample the set-point is for
// (k + setpoint_lead()); the controller answers with servo set-points in machine coordinates and
// the servo's current feed-forward. The controller owns its timing: with lead 1 it evaluates
// its law at the state it expects at sample k+1 (next_sample_link_state(), docs/control.md "Two
// hops per cycle"); with lead 0 at the measured state.
//
// Real time: start() and step() are called in the loop. They must not allocate, lock, block,
// log or throw; use fixed-size Eigen types. A failure is a ControlStatus (the supervisor faults on
// invalid_input and on any status worse than saturated). Construction, configuration and
// destruction happen off the loop.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "hdrive/control/control_status.h"
#include "hdrive/control/trajectory.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Servo set-points in machine coordinates (Y1 = Y2 for the rigid laws).
struct ServoSetpoints {
  MachinePosition position{};  ///< [m]; theta is the measured link angle (not servoed)
  MachinePosition velocity{};  ///< [m/s]; theta holds the measured link rate
};

/// What a controller is built for: the loop's period and the rig as hdrive configures it.
/// A plugin gets the same from its factory (controller_plugin.h).
struct ControllerContext {
  double sample_period = 5e-4;  ///< control period T [s]
  Rigid3Params model{};         ///< the configured model of (3.2) (Table 4.1 by default)
  MachineGeometry geometry{};   ///< link <-> machine coordinates
};

/// One sample's input.
struct ControllerInput {
  Rigid3State measured = Rigid3State::Zero();  ///< link state (r_x, r_y, theta, rates) of measured sample k
  double t = 0.0;            ///< time of sample k since the experiment started [s]
  std::uint64_t sample = 0;  ///< index (seq) of sample k
  /// The experiment's reference at the sample the set-point is for: at t for lead 0, t + T for lead 1.
  TrajectorySample reference{};
};

/// One sample's output.
struct ControllerOutput {
  ServoSetpoints setpoints{};      ///< for sample k + setpoint_lead()
  MachineCurrents feed_forward{};  ///< the servo's current feed-forward (i_X, i_Y1, i_Y2) [A]
  /// Commanded link accelerations (r_x'', r_y'') [m/s^2]: the servo's acceleration feed-forward
  /// (X follows -r_y'', Y1, Y2 follow r_x'') and the telemetry's nu.
  Vec2 acceleration = Vec2::Zero();
  /// The link position (r_x, r_y) the law's internal model holds at the set-point's sample before
  /// this step (telemetry r_*_virtual); a law without a model reports its set-point's position.
  Vec2 model_position = Vec2::Zero();
  ControlStatus status = ControlStatus::ok;
};

/// A tunable a controller declares (the same terms as docs/parameters.md's tables).
struct ControllerTunable {
  const char* name;      ///< e.g. "k0"
  const char* unit;      ///< e.g. "1/s"
  double min;            ///< smallest accepted value
  double max;            ///< largest accepted value
  double default_value;  ///< the value when nothing configured it
};

/// The controller interface.
class Controller {
 public:
  virtual ~Controller() = default;

  /// A short name for messages and the log ("vimfc", "ideal", a plugin's name).
  [[nodiscard]] virtual const char* name() const noexcept = 0;
  /// How many samples after the measured sample its set-point is for: 0 or 1 (docs/control.md
  /// "Two hops per cycle"). Constant for the controller's life.
  [[nodiscard]] virtual std::uint64_t setpoint_lead() const noexcept = 0;

  /// The experiment starts at `in` (its reference is the one at experiment time 0 whatever the
  /// lead): seed the internal state from in.measured, so nothing jumps. Under lead 1 sample k keeps
  /// the hold set-point already sent for it and the controller moves on to sample k+1 (the next
  /// step() is for it). Returns the acceleration the law starts with (telemetry of the start row;
  /// zero under lead 0 or for a non-finite input, which changes nothing).
  virtual Vec2 start(const ControllerInput& in) noexcept = 0;
  /// One control period. A non-finite input: zero output, status invalid_input, state untouched.
  [[nodiscard]] virtual ControllerOutput step(const ControllerInput& in) noexcept = 0;

  /// Its own tunables (none by default). The table lives as long as the controller.
  [[nodiscard]] virtual std::span<const ControllerTunable> tunables() const noexcept { return {}; }
  /// Sets the tunable `name` to `value` at a cycle boundary (between two step()s); false, and
  /// nothing changes, for an unknown name or a value outside [min, max]. No allocation or throw.
  /// The supervisor calls it (live tuning: supervisor.controller.NAME, docs/parameters.md) only
  /// with values within [min, max], between two step()s; what the change does to the next output
  /// (bumpless or not) is the controller's to say.
  virtual bool set(std::string_view name, double value) noexcept {
    (void)name;
    (void)value;
    return false;
  }
  /// The value in force of the tunable `name` (after the configuration and any set()); NaN for an
  /// unknown name. A controller that declares tunables implements it: the supervisor reads the
  /// values it starts with from it (and refuses a plugin whose get() gives one outside [min, max]).
  [[nodiscard]] virtual double get(std::string_view name) const noexcept {
    (void)name;
    return std::numeric_limits<double>::quiet_NaN();
  }

 protected:
  Controller() = default;
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;
  Controller(Controller&&) = default;
  Controller& operator=(Controller&&) = default;
};

/// The tunable `name` of `table`, nullptr when it declares none of that name.
[[nodiscard]] constexpr const ControllerTunable* find_tunable(std::span<const ControllerTunable> table,
                                                             std::string_view name) noexcept {
  for (const ControllerTunable& t : table) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

}  // namespace hdrive
