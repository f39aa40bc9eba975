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

/// The model functions a ModelPlant uses (specialised for each model in plant.cpp).
template <typename Params>
struct PlantModel;

/// One model plus its state; Rigid3Plant and Tilt4Plant below are the two instances.
template <typename Params, typename State>
class ModelPlant final : public Plant {
 public:
  explicit ModelPlant(const Params& p, const MachineGeometry& g = {}, int substeps = 1);
  PlantStatus step(const MachineCurrents& u, double dt) override;
  [[nodiscard]] MachinePosition machine_position() const override;
  [[nodiscard]] MachinePosition machine_velocity() const override;
  [[nodiscard]] LinkState link_state() const override;
  void reset(const LinkState& s) override;
  [[nodiscard]] int substeps() const override { return substeps_; }

  /// Set the model's own state ((3.4) for rigid3, (B.8) for tilt4).
  void reset_state(const State& x) { x_ = x; }
  [[nodiscard]] const State& state() const { return x_; }
  [[nodiscard]] const Params& params() const { return p_; }

 private:
  Params p_;
  MachineGeometry g_;
  int substeps_;
  State x_ = State::Zero();
};

/// (3.2), machine_coordinates.h mapping (Y1 = Y2 always).
using Rigid3Plant = ModelPlant<Rigid3Params, Rigid3State>;
/// Appendix B, tilt4_coordinates.h mapping.
using Tilt4Plant = ModelPlant<Tilt4Params, Tilt4State>;

extern template class ModelPlant<Rigid3Params, Rigid3State>;
extern template class ModelPlant<Tilt4Params, Tilt4State>;

}  // namespace hdrive
