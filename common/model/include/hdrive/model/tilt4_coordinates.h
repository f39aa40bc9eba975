// The one mapping from a tilt4 state (Appendix B) to link coordinates (3.2) and machine positions.
//
// Origin: tilt4's y = 0 is the beam centre at machine Y = y_centre; x = D is the beam centre,
// which is machine X = x_centre (with the defaults, x_centre = D = 0.3, so X = x). e1 = +Y,
// e2 = +X. With s = sin phi, c = cos phi:
//   machine:  Y1 = y_centre + y + D s,  Y2 = y_centre + y - D s     (e1 components of r_Y1, r_Y2)
//             X  = x_centre + (x - D)                               (encoder along the beam)
//             encoder angle = phi - theta                           (relative to the carriage, rigid3 sign)
//   link (true pivot position and absolute link angle, rigid3 convention):
//             r_x = y - (x - D) s,  r_y = -(x - D) c,  theta_r = -theta
// Untilted (phi = 0) both agree with machine_coordinates.h: r_x = (Y1+Y2)/2 - y_centre,
// r_y = x_centre - X, theta_r = encoder angle.
#pragma once

#include "hdrive/model/link_state.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/tilt4.h"

namespace hdrive {

/// Link coordinates and rates of the real pivot and link (differs from link_from_machine by O(phi)).
[[nodiscard]] LinkState tilt4_link_state(const Tilt4Params& p, const Tilt4State& x);
/// Machine positions (Y1, Y2, X, link encoder) [m, m, m, rad].
[[nodiscard]] MachinePosition tilt4_machine_position(const Tilt4Params& p, const MachineGeometry& g,
                                                     const Tilt4State& x);
/// Machine velocities [m/s, m/s, m/s, rad/s].
[[nodiscard]] MachinePosition tilt4_machine_velocity(const Tilt4Params& p, const Tilt4State& x);
/// tilt4 state with an untilted, non-rotating beam (phi = phi' = 0) for a link state.
[[nodiscard]] Tilt4State tilt4_state_from_link(const Tilt4Params& p, const LinkState& s);

}  // namespace hdrive
