// Rigid3Plant and Tilt4Plant: RK4 with ZOH currents around the model functions (plant.h).
#include "hdrive/model/plant.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hdrive/model/rk4.h"
#include "hdrive/model/tilt4_coordinates.h"

namespace hdrive {

template <>
struct PlantModel<Rigid3Params> {
  static Rigid3State derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
    return rigid3_derivative(p, x, u);
  }
  static Vec2 input(const MachineCurrents& u) { return rigid3_input(u); }
  static MachinePosition position(const Rigid3Params&, const MachineGeometry& g, const Rigid3State& x) {
    return machine_from_link(g, x.head<3>());
  }
  /// Rates of machine_from_link: Y1' = Y2' = r_x', X' = -r_y', encoder' = theta'.
  static MachinePosition velocity(const Rigid3Params&, const Rigid3State& x) {
    return MachinePosition{-x(4), x(3), x(3), x(5)};
  }
  static LinkState link(const Rigid3Params&, const Rigid3State& x) { return link_state_of(x); }
  static Rigid3State from_link(const Rigid3Params&, const LinkState& s) { return rigid3_state(s); }
};

template <>
struct PlantModel<Tilt4Params> {
  static Tilt4State derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u) {
    return tilt4_derivative(p, x, u);
  }
  static Vec3 input(const MachineCurrents& u) { return tilt4_input(u); }
  static MachinePosition position(const Tilt4Params& p, const MachineGeometry& g, const Tilt4State& x) {
    return tilt4_machine_position(p, g, x);
  }
  static MachinePosition velocity(const Tilt4Params& p, const Tilt4State& x) { return tilt4_machine_velocity(p, x); }
  static LinkState link(const Tilt4Params& p, const Tilt4State& x) { return tilt4_link_state(p, x); }
  static Tilt4State from_link(const Tilt4Params& p, const LinkState& s) { return tilt4_state_from_link(p, s); }
};

namespace {

int checked_substeps(int n) {
  if (n < 1) {
    throw std::invalid_argument("plant: substeps must be >= 1, got " + std::to_string(n));
  }
  return n;
}

bool valid_step_input(const MachineCurrents& u, double dt) {
  return std::isfinite(u.i_x) && std::isfinite(u.i_y1) && std::isfinite(u.i_y2) && std::isfinite(dt) && dt > 0.0;
}

}  // namespace

template <typename Params, typename State>
ModelPlant<Params, State>::ModelPlant(const Params& p, const MachineGeometry& g, int substeps)
    : p_(p), g_(g), substeps_(checked_substeps(substeps)) {}

template <typename Params, typename State>
PlantStatus ModelPlant<Params, State>::step(const MachineCurrents& u, double dt) {
  using Model = PlantModel<Params>;
  if (!valid_step_input(u, dt)) {
    return PlantStatus::bad_input;
  }
  const auto f = [this](const State& x, const auto& v) { return Model::derivative(p_, x, v); };
  const State next = rk4_steps(f, x_, Model::input(u), dt, substeps_);
  if (!next.allFinite()) {
    return PlantStatus::diverged;
  }
  x_ = next;
  return PlantStatus::ok;
}

template <typename Params, typename State>
MachinePosition ModelPlant<Params, State>::machine_position() const {
  return PlantModel<Params>::position(p_, g_, x_);
}

template <typename Params, typename State>
MachinePosition ModelPlant<Params, State>::machine_velocity() const {
  return PlantModel<Params>::velocity(p_, x_);
}

template <typename Params, typename State>
LinkState ModelPlant<Params, State>::link_state() const {
  return PlantModel<Params>::link(p_, x_);
}

template <typename Params, typename State>
void ModelPlant<Params, State>::reset(const LinkState& s) {
  x_ = PlantModel<Params>::from_link(p_, s);
}

template class ModelPlant<Rigid3Params, Rigid3State>;
template class ModelPlant<Tilt4Params, Tilt4State>;

}  // namespace hdrive
