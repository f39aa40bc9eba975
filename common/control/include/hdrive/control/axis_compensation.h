// Friction and cogging compensation for the linear axes (the report's chapter 5: "a suitable
// friction model for friction on the X and Y axes"): a feed-forward current per motor from the
// models the digital twin itself uses (twin/axis_friction.h, twin/cogging.h) with the parameter
// set the twin reads (sim/params/rig.yaml; TwinEffects):
//   i_a = (F_a(v_a,ref) - F_cog(p_a,ref)) / k_m       for a = X, Y1, Y2,
// F_a the axis's Stribeck/Coulomb/viscous map with its tanh smoothing, F_cog the cogging force.
// The twin subtracts F_a(v_a) and adds F_cog(p_a) as equivalent currents F / k_m (twin_plant.h),
// so on an axis moving at its reference velocity and position the compensation cancels both.
//
// Why the reference, not the measurement (docs/control.md "Friction compensation"): the
// reference is known a sample ahead, smooth and noise-free; the measured rate carries encoder
// quantisation and noise (a 1 um count at 2 kHz is 2 mm/s, twenty times the map's smoothing
// width v_eps = 0.1 mm/s), which through the steep map at v = 0 would chatter the current by
// +-F_s / k_m while an axis holds still, and it lags the motion by the velocity filter. With
// the reference, an axis asked to stand still gets no friction current; the residual, what the
// axis's deviation from its reference makes of the map, is left to the servo (or, direct, to
// the outer loop).
//
// Residual of the map alone at the reference velocity (tests/control AxisCompensation): with the
// twin's own smoothing it is rounding; with a compensation smoothing eps_c other than the twin's
// eps_t it is level(v) |tanh(v/eps_t) - tanh(v/eps_c)| <= 2 max(F_s, F_c) exp(-2 |v| / max(eps_t, eps_c))
// (docs/control.md derives it).
#pragma once

#include <array>

#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/types.h"
#include "hdrive/twin/axis_friction.h"
#include "hdrive/twin/cogging.h"

namespace hdrive {

/// What is compensated: nothing, the axis friction, or the axis friction and the cogging.
enum class CompensationMode { off = 0, friction = 1, friction_and_cogging = 2 };

/// "off", "friction", "friction+cogging": the names the command line and the log use.
[[nodiscard]] const char* compensation_name(CompensationMode m);

struct AxisCompensation {
  std::array<twin::AxisFriction, 3> friction{};  ///< X, Y1, Y2 (TwinEffects::friction)
  double smoothing = 1e-4;                        ///< v_eps [m/s] (TwinEffects::friction_smoothing)
  twin::Cogging cogging{};                        ///< TwinEffects::cogging
  double k_m = 74.4;                              ///< motor constant the twin divides by [N/A]

  /// True when the model has anything to compensate in mode m.
  [[nodiscard]] bool any(CompensationMode m) const;
};

/// Compensation currents [A] for the reference machine positions and velocities (X, Y1, Y2; the
/// link angle is not used). Zero in mode off. No allocation, no throw.
[[nodiscard]] MachineCurrents compensation_currents(const AxisCompensation& c, CompensationMode m,
                                                    const MachinePosition& position, const MachinePosition& velocity);

}  // namespace hdrive
