// rigid3: the 3-DOF rigid-body model of the H-drive with a free link, equation (3.2).
//
//   m_x r_x'' - (m3 l/2) sin(th) th'' - (m3 l/2) cos(th) th'^2 = k_m i_Y
//   m_y r_y'' + m3 l cos(th) th''     - m3 l sin(th) th'^2     = -k_m i_X
//   I th''    - m3 l sin(th) r_x''    + m3 l cos(th) r_y''     = -tau_f(th')
//
// Link coordinates q = (r_x, r_y, theta) [m, m, rad]; inputs u = (i_Y, i_X) [A] with
// i_Y = (i_Y1 + i_Y2)/2. r_x moves with the Y motors (m_x is half the Y-moving mass because i_Y
// is the mean of two currents), r_y against the X motor. The link's far end sits at
// (r_x + l cos th, r_y + l sin th). See machine_coordinates.h for the one mapping to (Y1, Y2, X).
// Defaults are Table 4.1 (masses and friction there are quoted as multiples of k_m and I).
#pragma once

#include "hdrive/model/bearing_friction.h"
#include "hdrive/model/types.h"

namespace hdrive {

struct Rigid3Params {
  double k_m = 74.4;               ///< motor constant [N/A]
  // Written as the decimal products (0.21914 k_m, 0.14066 k_m, 0.3320 I, 0.0217 I), exactly as in
  // sim/params/rigid3-table-4-1.yaml, so the built-in set and the file are bit-identical.
  double m_x = 16.304016;          ///< mass along r_x per unit i_Y, (3.3): 0.21914 k_m [kg]
  double m_y = 10.465104;          ///< mass along r_y, m_X + m_3 (3.3): 0.14066 k_m [kg]
  double m_3 = 0.04;               ///< link mass [kg]
  double I = 8e-4;                 ///< link inertia in (3.2) as Table 4.1 gives it [kg m^2]
  double l = 0.15;                 ///< pivot to link centre of mass [m]
  BearingFriction friction{2.656e-4, 1.736e-5, 100.0};
};

/// Link-coordinate state (q, q_dot), ordered (r_x, r_y, theta, r_x', r_y', theta') as in (3.4).
using Rigid3State = Vec6;

/// Mass matrix M(theta) of (3.2) written as M q'' = rhs. Not symmetric: row 1 is halved.
[[nodiscard]] Mat3 rigid3_mass_matrix(const Rigid3Params& p, double theta);

/// Right-hand side of (3.2) with the velocity terms moved over: rhs = B u + h(theta, theta').
[[nodiscard]] Vec3 rigid3_rhs(const Rigid3Params& p, double theta, double theta_dot, const Vec2& u);

/// Accelerations q'' for inputs u = (i_Y, i_X).
[[nodiscard]] Vec3 rigid3_accel(const Rigid3Params& p, const Rigid3State& x, const Vec2& u);

/// State derivative x' = (q', q'').
[[nodiscard]] Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u);
/// As above with an extra torque tau on the link added to the third row of (3.2) [N m] (the
/// twin's effects, LinkTorques in types.h). A separate overload, so the nominal path is untouched.
[[nodiscard]] Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double tau);

}  // namespace hdrive
