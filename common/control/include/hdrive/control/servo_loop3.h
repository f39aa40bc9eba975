// The three low-level servos (X, Y1, Y2) of Figure 3.2 together. Each motor runs its own
// ServoFilter on its own position error; the high-level IO-law currents are added as
// feed-forward. Servo errors are set-point - measured, in machine coordinates [m].
#pragma once

#include "hdrive/control/control_status.h"
#include "hdrive/control/servo_design.h"
#include "hdrive/control/servo_filter.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

struct ServoLoop3Config {
  ServoSpec x{};                ///< X motor (moves m_y)
  ServoSpec y{};                ///< each Y motor (moves m_x)
  double current_limit = 5.0;   ///< per amplifier [A] (assumed rig limit)
  AntiWindup anti_windup = AntiWindup::conditional_integration;
};

/// Default configuration for a parameter set: 30 Hz crossover, 40 deg margin, masses from p
/// (X: m_y, Y1/Y2: m_x), sample period T [s].
[[nodiscard]] ServoLoop3Config default_servo_loop3_config(const Rigid3Params& p, double sample_period);

/// Servo position errors (set-point - measured) [m].
struct ServoErrors {
  double x = 0.0;
  double y1 = 0.0;
  double y2 = 0.0;
};

struct ServoLoop3Output {
  MachineCurrents currents{};  ///< amplifier commands [A]
  ServoErrors errors{};        ///< [m]
  ControlStatus status = ControlStatus::ok;  ///< worst of the three motors
};

class ServoLoop3 {
 public:
  /// Designs the three filters; throws std::invalid_argument on an invalid configuration.
  explicit ServoLoop3(const ServoLoop3Config& config);

  /// One sample. Any non-finite input: all currents zero, status invalid_input, states unchanged.
  [[nodiscard]] ServoLoop3Output step(const MachinePosition& setpoint, const MachinePosition& measured,
                                      const MachineCurrents& feed_forward);

  void reset();
  /// Live retune of all three filters at a cycle boundary (ServoFilter::retune): X gets `x`, Y1
  /// and Y2 get `y`, every motor `current_limit`. No allocation, no throw.
  void retune(const ServoDesign& x, const ServoDesign& y, double current_limit) noexcept;
  /// Bumpless enable: seed every filter so that this sample's output equals `current`.
  void seed(const MachinePosition& setpoint, const MachinePosition& measured,
            const MachineCurrents& feed_forward, const MachineCurrents& current);

  [[nodiscard]] const ServoFilter& x() const { return x_; }
  [[nodiscard]] const ServoFilter& y1() const { return y1_; }
  [[nodiscard]] const ServoFilter& y2() const { return y2_; }

 private:
  ServoFilter x_;
  ServoFilter y1_;
  ServoFilter y2_;
};

}  // namespace hdrive
