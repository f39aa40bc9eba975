// The tilt4 -> link / machine coordinate mapping documented in tilt4_coordinates.h.
#include "hdrive/model/tilt4_coordinates.h"

#include <cmath>

namespace hdrive {

LinkState tilt4_link_state(const Tilt4Params& p, const Tilt4State& x) {
  const double s = std::sin(x(1));
  const double c = std::cos(x(1));
  const double e = x(2) - p.D;
  const double phi_dot = x(5);
  const double x_dot = x(6);
  LinkState out;
  out.q = Vec3{x(0) - e * s, -e * c, -x(3)};
  out.q_dot = Vec3{x(4) - x_dot * s - e * c * phi_dot, -x_dot * c + e * s * phi_dot, -x(7)};
  return out;
}

MachinePosition tilt4_machine_position(const Tilt4Params& p, const MachineGeometry& g, const Tilt4State& x) {
  const double ds = p.D * std::sin(x(1));
  return MachinePosition{g.x_centre + (x(2) - p.D), g.y_centre + x(0) + ds, g.y_centre + x(0) - ds, x(1) - x(3)};
}

MachinePosition tilt4_machine_velocity(const Tilt4Params& p, const Tilt4State& x) {
  const double dc = p.D * std::cos(x(1)) * x(5);
  return MachinePosition{x(6), x(4) + dc, x(4) - dc, x(5) - x(7)};
}

Tilt4State tilt4_state_from_link(const Tilt4Params& p, const LinkState& s) {
  Tilt4State x;
  x << s.q(0), 0.0, p.D - s.q(1), -s.q(2), s.q_dot(0), 0.0, -s.q_dot(1), -s.q_dot(2);
  return x;
}

}  // namespace hdrive
