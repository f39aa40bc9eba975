// Plants: a model plus its state, advanced by RK4 with zero-order-hold currents (rk4.h).
// One small interface so a simulator can hold either model:
//   Rigid3Plant: (3.2) with the machine_coordinates.h mapping (Y1 = Y2, the beam never tilts).
//   Tilt4Plant:  Appendix B with the tilt4_coordinates.h mapping.
// step() never allocates or throws; it returns a status and leaves the state unchanged on failure.
// Construction validates the sub-step count (throws std::invalid_argument).
#pragma once

#include "hdrive/model/link_state.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/tilt4.h"
#include "hdrive/model/types.h"

namespace hdrive {

enum class PlantStatus {
  ok,
  bad_input,  ///< non-finite current or dt not finite and > 0: state unchanged
  diverged,   ///< the step produced a non-finite state: state unchanged
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Advance one control period dt [s] with currents u held constant (ZOH).
  virtual PlantStatus step(const MachineCurrents& u, double dt) = 0;
  /// Machine positions (Y1, Y2, X, link encoder) [m, rad].
  [[nodiscard]] virtual MachinePosition machine_position() const = 0;
  /// Machine velocities [m/s, rad/s].
  [[nodiscard]] virtual MachinePosition machine_velocity() const = 0;
  /// Link coordinates (r_x, r_y, theta) and rates, for logging.
  [[nodiscard]] virtual LinkState link_state() const = 0;
  /// Start from a link state with an untilted, non-rotating beam.
  virtual void reset(const LinkState& s) = 0;
  /// RK4 sub-steps per control period.
  [[nodiscard]] virtual int substeps() const = 0;
};

class Rigid3Plant final : public Plant {
 public:
  explicit Rigid3Plant(const Rigid3Params& p, const MachineGeometry& g = {}, int substeps = 1);
  PlantStatus step(const MachineCurrents& u, double dt) override;
  [[nodiscard]] MachinePosition machine_position() const override;
  [[nodiscard]] MachinePosition machine_velocity() const override;
  [[nodiscard]] LinkState link_state() const override;
  void reset(const LinkState& s) override;
  [[nodiscard]] int substeps() const override { return substeps_; }

  void reset_state(const Rigid3State& x) { x_ = x; }
  [[nodiscard]] const Rigid3State& state() const { return x_; }
  [[nodiscard]] const Rigid3Params& params() const { return p_; }

 private:
  Rigid3Params p_;
  MachineGeometry g_;
  int substeps_;
  Rigid3State x_ = Rigid3State::Zero();
};

class Tilt4Plant final : public Plant {
 public:
  explicit Tilt4Plant(const Tilt4Params& p, const MachineGeometry& g = {}, int substeps = 1);
  PlantStatus step(const MachineCurrents& u, double dt) override;
  [[nodiscard]] MachinePosition machine_position() const override;
  [[nodiscard]] MachinePosition machine_velocity() const override;
  [[nodiscard]] LinkState link_state() const override;
  void reset(const LinkState& s) override;
  [[nodiscard]] int substeps() const override { return substeps_; }

  void reset_state(const Tilt4State& x) { x_ = x; }
  [[nodiscard]] const Tilt4State& state() const { return x_; }
  [[nodiscard]] const Tilt4Params& params() const { return p_; }

 private:
  Tilt4Params p_;
  MachineGeometry g_;
  int substeps_;
  Tilt4State x_ = Tilt4State::Zero();
};

}  // namespace hdrive
