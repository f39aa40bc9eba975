// The digital twin's effects (issue 17), each off by default and switched on one by one in the
// plant's parameter file (sim/params/*.yaml, common/params): with all of them off the plant is
// the nominal model (make_plant builds the plain Rigid3Plant/Tilt4Plant, bit-identical).
// Where each enters (twin_plant.h):
//   axis friction, cogging      forces along X, Y1, Y2, added to the motor forces
//   link bearing (LuGre)        a torque between link and carriage (LinkTorques::relative)
//   link gravity                a torque on the link alone (LinkTorques::absolute)
//   flexible modes              on the measured X, Y1, Y2 positions, driven by the motor forces
//   encoder, noise              on the measured positions; velocities from them (the bridge's estimator)
//   amplifier, delay            between the command and the motor current
#pragma once

#include <array>
#include <string>

#include "hdrive/twin/amplifier.h"
#include "hdrive/twin/axis_friction.h"
#include "hdrive/twin/cogging.h"
#include "hdrive/twin/encoder_sensor.h"
#include "hdrive/twin/flexible_modes.h"
#include "hdrive/twin/link_gravity.h"
#include "hdrive/twin/lugre_friction.h"

namespace hdrive::twin {

struct TwinEffects {
  std::array<AxisFriction, 3> friction{};  ///< X, Y1, Y2
  double friction_smoothing = 1e-4;        ///< v_eps of axis_friction.h [m/s]
  LuGreParams bearing{};                   ///< link bearing, on the encoder rate (relative to the carriage)
  Cogging cogging{};
  LinkGravity gravity{};
  std::array<FlexibleMode, 2> modes{};
  SensorParams sensors{};
  AmplifierParams amplifier{};
  int substeps = 1;  ///< sub-steps per period for the effects' updates (the plant's own count if larger)

  [[nodiscard]] bool any_axis_friction() const {
    return friction[0].active() || friction[1].active() || friction[2].active();
  }
  [[nodiscard]] bool any_mode() const { return modes[0].active() || modes[1].active(); }
  /// Any effect switched on (false: the nominal plant).
  [[nodiscard]] bool any() const {
    return any_axis_friction() || bearing.active() || cogging.active() || gravity.active() || any_mode() ||
           sensors.active() || amplifier.active();
  }
};

/// What is inconsistent in a set of effects (every value finite and >= 0 is checked by the
/// caller); empty when it is usable. E.g. stiction below the Coulomb level, a Stribeck curve
/// without a Stribeck velocity, cogging without a pitch, a mode with damping outside (0, 1).
[[nodiscard]] std::string effects_error(const TwinEffects& e);

}  // namespace hdrive::twin
