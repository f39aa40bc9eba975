// Rigid3Plant and Tilt4Plant: RK4 with ZOH currents around the model functions (plant.h).
#include "hdrive/model/plant.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hdrive/model/rk4.h"
#include "hdrive/model/tilt4_coordinates.h"

namespace hdrive {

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

/// Advance x in place over dt with f and input v; keeps x when the result is not finite.
template <int N, int M, typename F>
PlantStatus advance(Eigen::Matrix<double, N, 1>& x, const F& f, const Eigen::Matrix<double, M, 1>& v, double dt,
                    int substeps) {
  const Eigen::Matrix<double, N, 1> next = rk4_steps(f, x, v, dt, substeps);
  if (!next.allFinite()) {
    return PlantStatus::diverged;
  }
  x = next;
  return PlantStatus::ok;
}

}  // namespace

Rigid3Plant::Rigid3Plant(const Rigid3Params& p, const MachineGeometry& g, int substeps)
    : p_(p), g_(g), substeps_(checked_substeps(substeps)) {}

PlantStatus Rigid3Plant::step(const MachineCurrents& u, double dt) {
  if (!valid_step_input(u, dt)) {
    return PlantStatus::bad_input;
  }
  const auto f = [this](const Rigid3State& x, const Vec2& v) { return rigid3_derivative(p_, x, v); };
  return advance(x_, f, rigid3_input(u), dt, substeps_);
}

MachinePosition Rigid3Plant::machine_position() const { return machine_from_link(g_, x_.head<3>()); }

MachinePosition Rigid3Plant::machine_velocity() const {
  return MachinePosition{-x_(4), x_(3), x_(3), x_(5)};
}

LinkState Rigid3Plant::link_state() const { return link_state_of(x_); }

void Rigid3Plant::reset(const LinkState& s) { x_ = rigid3_state(s); }

Tilt4Plant::Tilt4Plant(const Tilt4Params& p, const MachineGeometry& g, int substeps)
    : p_(p), g_(g), substeps_(checked_substeps(substeps)) {}

PlantStatus Tilt4Plant::step(const MachineCurrents& u, double dt) {
  if (!valid_step_input(u, dt)) {
    return PlantStatus::bad_input;
  }
  const auto f = [this](const Tilt4State& x, const Vec3& v) { return tilt4_derivative(p_, x, v); };
  return advance(x_, f, tilt4_input(u), dt, substeps_);
}

MachinePosition Tilt4Plant::machine_position() const { return tilt4_machine_position(p_, g_, x_); }

MachinePosition Tilt4Plant::machine_velocity() const { return tilt4_machine_velocity(p_, x_); }

LinkState Tilt4Plant::link_state() const { return tilt4_link_state(p_, x_); }

void Tilt4Plant::reset(const LinkState& s) { x_ = tilt4_state_from_link(p_, s); }

}  // namespace hdrive
