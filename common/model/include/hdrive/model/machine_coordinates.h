// The one mapping between machine coordinates (Y1, Y2, X, link encoder) and link coordinates
// (r_x, r_y, theta). (3.1) and (3.2) disagree on which machine axis is r_x; (3.2)-(3.3) are
// authoritative: r_x is driven by i_Y, r_y by -i_X. Hence
//   r_x = (Y1 + Y2)/2 - y_centre,   r_y = x_centre - X,   theta = link encoder angle,
//   i_Y = (i_Y1 + i_Y2)/2.
// The centres put the link-coordinate origin in the middle of the travel (Figure A.1).
#pragma once

#include <limits>

#include "hdrive/model/types.h"

namespace hdrive {

struct MachineGeometry {
  double y_centre = 0.5;  ///< Y-motor position at r_x = 0 [m]
  double x_centre = 0.3;  ///< X-motor position at r_y = 0 [m]
};

/// The rig's mechanical travel in machine coordinates [m]: where the end stops sit. A fact of the
/// machine, used by the plant models to simulate the stops (plant.h), not a control feature. The
/// report states no travel; these are the full ranges the bridge assumes by default
/// (bridge_config.h position_min/max 0..0.6, 0..1.0), which put the link origin (x_centre,
/// y_centre) in their middle as Figure A.1 draws it, and lie just outside the bridge's soft limits
/// (deploy/bridge-*.yaml: X 0.02..0.58, Y1/Y2 0.05..0.95). Infinite bounds mean no stop.
struct MachineTravel {
  double x_min = 0.0;  ///< X carriage [m]
  double x_max = 0.6;
  double y_min = 0.0;  ///< each of Y1 and Y2 [m]
  double y_max = 1.0;

  /// No stops at all (every bound infinite).
  [[nodiscard]] static constexpr MachineTravel unbounded() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    return MachineTravel{-inf, inf, -inf, inf};
  }
};

/// Machine positions [m, m, m] and link angle [rad].
struct MachinePosition {
  double x = 0.0;
  double y1 = 0.0;
  double y2 = 0.0;
  double theta = 0.0;
};

[[nodiscard]] inline Vec3 link_from_machine(const MachineGeometry& g, const MachinePosition& m) {
  return Vec3{0.5 * (m.y1 + m.y2) - g.y_centre, g.x_centre - m.x, m.theta};
}

/// Inverse for an untilted beam (Y1 = Y2).
[[nodiscard]] inline MachinePosition machine_from_link(const MachineGeometry& g, const Vec3& q) {
  const double y = q(0) + g.y_centre;
  return MachinePosition{g.x_centre - q(1), y, y, q(2)};
}

/// Velocities map with the same signs and no offsets.
[[nodiscard]] inline Vec3 link_rate_from_machine(const MachinePosition& v) {
  return Vec3{0.5 * (v.y1 + v.y2), -v.x, v.theta};
}

/// Machine velocities for link rates (r_x', r_y', theta') with Y1' = Y2' (the inverse of
/// link_rate_from_machine for an untilted beam).
[[nodiscard]] inline MachinePosition machine_rate_from_link(const Vec3& q_dot) {
  return MachinePosition{-q_dot(1), q_dot(0), q_dot(0), q_dot(2)};
}

/// rigid3 inputs (i_Y, i_X) from the three amplifier currents.
[[nodiscard]] inline Vec2 rigid3_input(const MachineCurrents& i) {
  return Vec2{0.5 * (i.i_y1 + i.i_y2), i.i_x};
}

/// Amplifier currents for rigid3 inputs (i_Y, i_X): both Y motors get i_Y, so the beam does not tilt.
[[nodiscard]] inline MachineCurrents machine_currents(const Vec2& u) {
  return MachineCurrents{u(1), u(0), u(0)};
}

}  // namespace hdrive
