#include "hdrive/control/axis_compensation.h"

namespace hdrive {

const char* compensation_name(CompensationMode m) {
  switch (m) {
    case CompensationMode::friction: return "friction";
    case CompensationMode::friction_and_cogging: return "friction+cogging";
    case CompensationMode::off: break;
  }
  return "off";
}

bool AxisCompensation::any(CompensationMode m) const {
  if (m == CompensationMode::off) return false;
  const bool friction_on = friction[0].active() || friction[1].active() || friction[2].active();
  return friction_on || (m == CompensationMode::friction_and_cogging && cogging.active());
}

MachineCurrents compensation_currents(const AxisCompensation& c, CompensationMode m, const MachinePosition& position,
                                      const MachinePosition& velocity) {
  if (m == CompensationMode::off) return {};
  const std::array<double, 3> p{position.x, position.y1, position.y2};
  const std::array<double, 3> v{velocity.x, velocity.y1, velocity.y2};
  std::array<double, 3> force{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (c.friction[a].active()) force[a] += c.friction[a].force(v[a], c.smoothing);
    if (m == CompensationMode::friction_and_cogging && c.cogging.active()) force[a] -= c.cogging.force(p[a]);
  }
  return MachineCurrents{force[0] / c.k_m, force[1] / c.k_m, force[2] / c.k_m};
}

}  // namespace hdrive
