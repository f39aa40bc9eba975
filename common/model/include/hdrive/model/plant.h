// Plants: a model plus its state, advanced by RK4 with zero-order-hold currents (rk4.h).
// One small interface so a simulator can hold either model:
//   Rigid3Plant: (3.2) with the machine_coordinates.h mapping (Y1 = Y2, the beam never tilts).
//   Tilt4Plant:  Appendix B with the tilt4_coordinates.h mapping.
// step() never allocates or throws; it returns a status and leaves the state unchanged on failure.
// Construction validates the sub-step count and the travel (throws std::invalid_argument).
//
// End stops: the rig's mechanical stops (MachineTravel, machine_coordinates.h) are part of the
// plant, so no command can drive the simulated machine outside its travel. After every RK4
// sub-step a machine coordinate (X, Y1, Y2) beyond a stop is put on the stop, exactly as
// machine_position() rounds it, and its velocity into the stop is removed: a perfectly inelastic
// impact, taken kinematically (only that axis's rate changes; the impulse the stop passes to the
// light link through its bearing, m_p = 0.04 kg against the carriages' tens of kg, is neglected).
// While a force presses an axis on its stop the next sub-step carries it beyond and it is put back
// with zero rate into the stop; when the force reverses it leaves. rigid3 has Y1 = Y2, so both Y
// stops act together on r_x. tilt4 clamps Y1 and Y2 separately and solves the beam centre y and tilt
// phi (and y', phi') back from them, on the branch of phi it was on; a single sled on its stop makes
// the beam turn about it. reset() does not clamp: a start outside the travel is the caller's error,
// and the first step puts it on the stop. Inside the travel nothing changes: a run that touches no
// stop is bit-identical to one with MachineTravel::unbounded().
#pragma once

#include <cstdint>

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

/// The stops a plant touched in its last step (bits of Plant::end_stops()).
namespace end_stop {
inline constexpr std::uint32_t x_min = 1u << 0;
inline constexpr std::uint32_t x_max = 1u << 1;
inline constexpr std::uint32_t y1_min = 1u << 2;
inline constexpr std::uint32_t y1_max = 1u << 3;
inline constexpr std::uint32_t y2_min = 1u << 4;
inline constexpr std::uint32_t y2_max = 1u << 5;
}  // namespace end_stop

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
  /// The end stops (end_stop bits) an axis was pushed beyond in any sub-step of the last
  /// successful step, i.e. that carried a contact force; 0 after reset().
  [[nodiscard]] virtual std::uint32_t end_stops() const = 0;
  /// Beam tilt phi [rad] and its rate [rad/s] (Appendix B); 0 for a plant whose beam cannot tilt.
  [[nodiscard]] virtual double beam_tilt() const { return 0.0; }
  [[nodiscard]] virtual double beam_tilt_rate() const { return 0.0; }
};

/// The model functions a ModelPlant uses (specialised for each model in plant.cpp).
template <typename Params>
struct PlantModel;

/// One model plus its state; Rigid3Plant and Tilt4Plant below are the two instances.
template <typename Params, typename State>
class ModelPlant final : public Plant {
 public:
  explicit ModelPlant(const Params& p, const MachineGeometry& g = {}, int substeps = 1,
                      const MachineTravel& travel = {});
  PlantStatus step(const MachineCurrents& u, double dt) override;
  /// As step() with extra torques on the link held over the period (the twin, common/twin).
  PlantStatus step(const MachineCurrents& u, double dt, const LinkTorques& extra);
  [[nodiscard]] MachinePosition machine_position() const override;
  [[nodiscard]] MachinePosition machine_velocity() const override;
  [[nodiscard]] LinkState link_state() const override;
  void reset(const LinkState& s) override;
  [[nodiscard]] int substeps() const override { return substeps_; }
  [[nodiscard]] std::uint32_t end_stops() const override { return end_stops_; }
  [[nodiscard]] double beam_tilt() const override;
  [[nodiscard]] double beam_tilt_rate() const override;

  /// Set the model's own state ((3.4) for rigid3, (B.8) for tilt4).
  void reset_state(const State& x) {
    x_ = x;
    end_stops_ = 0;
  }
  [[nodiscard]] const State& state() const { return x_; }
  [[nodiscard]] const Params& params() const { return p_; }
  [[nodiscard]] const MachineTravel& travel() const { return travel_; }

 private:
  template <typename F>
  PlantStatus advance(const F& f, const MachineCurrents& u, double dt);

  Params p_;
  MachineGeometry g_;
  int substeps_;
  MachineTravel travel_;
  State x_ = State::Zero();
  std::uint32_t end_stops_ = 0;
};

/// (3.2), machine_coordinates.h mapping (Y1 = Y2 always).
using Rigid3Plant = ModelPlant<Rigid3Params, Rigid3State>;
/// Appendix B, tilt4_coordinates.h mapping.
using Tilt4Plant = ModelPlant<Tilt4Params, Tilt4State>;

extern template class ModelPlant<Rigid3Params, Rigid3State>;
extern template class ModelPlant<Tilt4Params, Tilt4State>;

}  // namespace hdrive
