// IO-linearizing law for the tilt model tilt4 (Appendix B, (B.4)-(B.7); model/tilt4.h): three
// inputs u = (i_Y1, i_Y2, i_X), three outputs o = (y, phi, x), relative degree {2, 2, 2}.
// docs/control.md ("The tilt-aware IO law") has the derivation and why these outputs.
//
// (B.4) with the additions of tilt4.h (bearing friction Q_f, beam joints Q_j):
//   M(q) q'' = tau(q) u + F(q, q'),   F = Q_f(q') + Q_j(q, q') - H(q, q'),   q = (o, theta).
// Split q into the actuated a = (y, phi, x) and the link l = theta; (B.7)'s tau has a zero last
// row (no motor acts on the link), tau = [T_a; 0]:
//   M_aa a'' + M_al theta'' = T_a u + F_a                                   (rows 1-3 of (B.4))
//   M_la a'' + M_ll theta'' = F_l                                           (row 4)
// Prescribe a'' = nu. Row 4 gives the link acceleration this causes,
//   theta'' = (F_l - M_la nu) / M_ll                          (M_ll = m_p L^2 + I_p > 0 always),
// and rows 1-3 the currents,
//   T_a u = S nu - (F_a - M_al F_l / M_ll),   S = M_aa - M_al M_la / M_ll   (Schur complement).
// So a'' = A u + b with the decoupling matrix A = S^-1 T_a and drift b = S^-1 (F_a - M_al F_l / M_ll).
// S is positive definite (M is), so A is singular exactly where T_a is:
//   T_a = k_m [1 1 -sin phi; D cos phi  -D cos phi  0; 0 0 1],  det T_a = -2 D k_m^3 cos phi,
// at cos phi = 0 (the beam along the Y guides). T_a u = f is solved in closed form:
//   i_X = f_3 / k_m,   i_Y1,2 = (f_1 + sin(phi) f_3 +- f_2 / (D cos phi)) / (2 k_m)
// (the Y pair's sum pushes along e1 and cancels the X force's e1 part, their difference turns
// the beam). The law refuses (ControlStatus::near_singular, no output) a state with
// cos phi < cos(phi_max), which keeps the phi row's gain 1/(2 D k_m cos phi) within
// 1/cos(phi_max) of its value at phi = 0; non-finite input: invalid_input. Fixed-size Eigen, no
// allocation, no throw.
#pragma once

#include "hdrive/control/control_status.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/tilt4.h"
#include "hdrive/model/types.h"

namespace hdrive {

struct TiltIoDomain {
  /// Largest beam tilt |phi| the law accepts [rad]. The law is exact wherever cos phi > 0; 0.5 rad
  /// (28.6 degrees) keeps the phi row's gain 1/(2 D k_m cos phi) within 1.14 times its value at
  /// phi = 0 and still admits the free beam's swings while the amplifiers saturate (the periodic
  /// experiment's start tilts the twin's beam, which rig.yaml leaves without joints, by 0.15 rad).
  double phi_max = 0.5;
};

/// The law's result at one state.
struct TiltIoResult {
  Vec3 currents = Vec3::Zero();    ///< (i_Y1, i_Y2, i_X) [A]
  double link_acceleration = 0.0;  ///< theta'' the law induces (row 4) [rad/s^2]
  ControlStatus status = ControlStatus::ok;
};

/// The state where the law is defined: finite, cos phi >= cos(phi_max). ok, invalid_input or near_singular.
[[nodiscard]] ControlStatus tilt_io_check(const TiltIoDomain& d, const Tilt4State& x);

/// Decoupling matrix A(q) = S^-1 T_a: (y, phi, x)'' per (i_Y1, i_Y2, i_X) [m/s^2/A, rad/s^2/A].
[[nodiscard]] Mat3 tilt_io_decoupling_matrix(const Tilt4Params& p, const Vec4& q);

/// Currents that make tilt4 follow (y, phi, x)'' = nu exactly; zero currents and the status when
/// the state is refused (tilt_io_check).
[[nodiscard]] TiltIoResult tilt_io_currents(const Tilt4Params& p, const TiltIoDomain& d, const Tilt4State& x,
                                            const Vec3& nu);

/// The tilt4 state (B.8) the encoders measure: inverse of tilt4_machine_position/velocity
/// (tilt4_coordinates.h): sin phi = (Y1 - Y2)/(2 D), y = (Y1 + Y2)/2 - y_centre,
/// x = X - x_centre + D, theta = phi - encoder angle; rates likewise with
/// phi' = (Y1' - Y2')/(2 D cos phi). Returns false (x untouched) when |Y1 - Y2| >= 2 D or an input
/// is not finite.
[[nodiscard]] bool tilt4_state_from_machine(const Tilt4Params& p, const MachineGeometry& g, const MachinePosition& pos,
                                            const MachinePosition& vel, Tilt4State& x);

}  // namespace hdrive
