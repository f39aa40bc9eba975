// TwinPlant: a nominal plant (Rigid3Plant or Tilt4Plant, plant.h) with the twin's effects around
// it (twin_effects.h), itself a Plant, so the simulator node, `hdrive simulate` and hdrive-sim use
// it unchanged. Per control period dt, with the effects' sub-step h = dt / n
// (n = max(the plant's sub-steps, effects.substeps)):
//   1. the command goes through the computation delay (amplifier.h), once per period;
//   2. per sub-step: amplifier limit and lag give the motor currents i; at the state at the
//      sub-step's start, axis friction and cogging give forces F_a on X, Y1, Y2 (held over the
//      sub-step, entered as the equivalent currents F_a / k_m: they act along the motor axes
//      exactly as the motor forces do), LuGre gives the bearing torque (its bristle state
//      updated implicitly, lugre_friction.h) and gravity the link torque; the nominal plant
//      advances h with them (ModelPlant::step with LinkTorques); the flexible modes advance h
//      exactly under the motor forces k_m i;
//   3. the sensors sample the true machine positions plus the modes' displacements.
// machine_position()/machine_velocity() are what the rig's encoders and velocity estimator would
// give (the measured state); link_state() stays the true state (plant_truth).
// Held forces are explicit in the velocity: the constructor checks that the sub-step keeps them
// stable, h max_i sum_j |G_ij| s_j < 2 for the axes (G the machine accelerations per unit motor
// force at rest, s_j the friction slopes' bound) and h G_link (sigma1 + sigma2 + sigma0 h / 2) < 2
// for the bearing (docs/twin.md derives both), and throws std::invalid_argument naming the n
// needed. step() never allocates or throws; on failure it leaves the state as it was.
#pragma once

#include <array>
#include <cstdint>

#include "hdrive/model/plant.h"
#include "hdrive/twin/twin_effects.h"

namespace hdrive::twin {

template <typename Params, typename State>
class TwinPlant final : public Plant {
 public:
  using Base = ModelPlant<Params, State>;

  /// period: the control period the stability checks are made for [s]; substeps: the plant's own.
  TwinPlant(const Params& p, const TwinEffects& effects, double period, const MachineGeometry& g = {},
            int substeps = 1, const MachineTravel& travel = {});

  PlantStatus step(const MachineCurrents& u, double dt) override;
  [[nodiscard]] MachinePosition machine_position() const override { return sensor_.position(); }
  [[nodiscard]] MachinePosition machine_velocity() const override { return sensor_.velocity(); }
  [[nodiscard]] LinkState link_state() const override { return base_.link_state(); }
  void reset(const LinkState& s) override;
  [[nodiscard]] int substeps() const override { return n_; }
  [[nodiscard]] std::uint32_t end_stops() const override { return end_stops_; }
  [[nodiscard]] double beam_tilt() const override { return base_.beam_tilt(); }
  [[nodiscard]] double beam_tilt_rate() const override { return base_.beam_tilt_rate(); }

  /// The nominal plant inside (true machine positions, model state).
  [[nodiscard]] const Base& base() const { return base_; }
  /// The motor currents at the end of the last step [A].
  [[nodiscard]] const MachineCurrents& motor_currents() const { return amp_.current(); }
  /// The bearing's bristle deflection z [rad].
  [[nodiscard]] double bearing_deflection() const { return bearing_.deflection(); }
  /// The modes' summed displacement on (X, Y1, Y2) [m].
  [[nodiscard]] MachinePosition modal_displacement() const;
  [[nodiscard]] const TwinEffects& effects() const { return e_; }

 private:
  void configure(double dt);
  void check_stability(double period) const;
  [[nodiscard]] MachinePosition modal_rate() const;

  TwinEffects e_;
  Base base_;
  int n_;
  double dt_ = 0.0;
  double h_ = 0.0;
  double k_m_;
  LuGreFriction bearing_;
  Amplifier amp_;
  CommandDelay delay_;
  std::array<ModeFilter, 2> filters_{};
  std::array<std::array<Vec2, 3>, 2> modes_;  ///< (q, q') per mode and axis (X, Y1, Y2); zeroed by reset()
  EncoderSensor sensor_;
  std::uint32_t end_stops_ = 0;
};

using Rigid3Twin = TwinPlant<Rigid3Params, Rigid3State>;
using Tilt4Twin = TwinPlant<Tilt4Params, Tilt4State>;

extern template class TwinPlant<Rigid3Params, Rigid3State>;
extern template class TwinPlant<Tilt4Params, Tilt4State>;

}  // namespace hdrive::twin
