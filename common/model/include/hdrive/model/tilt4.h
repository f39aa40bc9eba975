// tilt4: the 4-DOF H-drive model with horizontal tilt of the X beam, Appendix B.
//
//   M(q) q'' + H(q, q') = tau(q) u + Q_f(q')                                     (B.4)
//
// q = (y, phi, x, theta): beam centre along e1 (machine Y) [m], beam tilt [rad], X carriage position
// along the beam measured from the Y1 end (x = D is the beam centre) [m], absolute link angle from
// e1 [rad]. u = (i_Y1, i_Y2, i_X) [A]. Position vectors of B.1, with n = (-sin phi, cos phi):
//   r_b = (y, 0), r_Y1 = r_b - D n, r_Y2 = r_b + D n, r_X = r_b + (x - D) n,
//   r_p = r_X + L (cos theta, sin theta).
// M and H are derived here from the kinetic energy (B.2), T = 1/2 q'^T M(q) q', with
//   H_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q'_j q'_k.
// M agrees with (B.5) term by term (I_b = m_b D^2/3 in M22, "m_x" there is m_X, 1/1250 = I_p)
// except the printed M42, whose second term has the wrong sign (it would make M unsymmetric).
// H differs from (B.6) as printed: every printed term has the opposite sign (B.6 is -H for the
// convention (B.4)), and its H_1 prints phi'^2 as phi''^2. tau is (B.7) with "372/5 k_m" read as
// k_m = 74.4 N/A; the X force acts along the beam, k_m i_X n (the printed F_X along e1 in B.1 is
// inconsistent with (B.7)); the Y forces act along e1.
// Link bearing friction (an addition; zero by default = exactly Appendix B): the bearing sits on
// the X carriage, which turns with the beam, so it acts on the relative rate w = theta' - phi':
//   Q_f = (0, +tau_f(w), 0, -tau_f(w))   (torque -tau_f on the link, reaction +tau_f on the beam).
//
// Elastic beam joints (an addition, issue 17; zero by default = exactly Appendix B): the joints
// between the beam and the Y carriages resist the beam's tilt against the carriages, whose linear
// guides keep them from turning: a torque on phi
//   Q_j = (0, -k_phi phi - d_phi phi', 0, 0).
// Unequal Y1/Y2 forces (D cos(phi) k_m (i_Y1 - i_Y2) on phi, tau(q)'s second row) then tilt the
// beam by the static deflection their torque over k_phi gives, and a released tilt rings at
// sqrt(k_phi / M22) with damping ratio d_phi / (2 sqrt(k_phi M22)) (M22 at the symmetric point).
//
// Sign convention versus rigid3 (3.2): e1 = machine +Y, e2 = machine +X, while rigid3 has
// r_y = x_centre - X; hence rigid3's theta = -tilt4's theta. tilt4_coordinates.h has the mapping.
#pragma once

#include "hdrive/model/bearing_friction.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Table B.2 values (SI units).
struct Tilt4Params {
  double D = 0.3;                     ///< half the distance between the Y motors [m]
  double L = 0.15;                    ///< pivot to link centre of mass [m]
  double m_Y1 = 9.12;                 ///< Y1 motor mass [kg]
  double m_Y2 = 9.12;                 ///< Y2 motor mass [kg]
  double m_X = 9.12;                  ///< X motor mass [kg]
  double m_p = 0.04;                  ///< link mass [kg]
  double m_b = 32.08;                 ///< X beam mass [kg]
  double I_p = 8e-4;                  ///< link inertia about its centre of mass, 1/1250 in (B.5) [kg m^2]
  double I_b = 0.9624;                ///< beam inertia about its centre, m_b D^2/3 in (B.5) [kg m^2] (decimal as in the YAML)
  double k_m = 74.4;                  ///< motor constant [N/A]
  BearingFriction friction{};         ///< link bearing friction on theta' - phi' (zero = Appendix B)
  double joint_stiffness = 0.0;       ///< k_phi of the beam joints [N m/rad] (zero = Appendix B's free tilt)
  double joint_damping = 0.0;         ///< d_phi of the beam joints [N m s/rad]
};

/// State (q, q') = (y, phi, x, theta, y', phi', x', theta'), ordered as (B.8).
using Tilt4State = Vec8;
using Mat43 = Eigen::Matrix<double, 4, 3>;

/// Mass matrix M(q) of (B.4)/(B.5), symmetric positive definite.
[[nodiscard]] Mat4 tilt4_mass_matrix(const Tilt4Params& p, const Vec4& q);
/// dM/dq_k for k = 1 (phi), 2 (x), 3 (theta); M does not depend on y (k = 0 gives zero).
[[nodiscard]] Mat4 tilt4_mass_matrix_partial(const Tilt4Params& p, const Vec4& q, int k);
/// Centripetal and Coriolis column H(q, q') of (B.4) (see the header comment about (B.6)).
[[nodiscard]] Vec4 tilt4_bias(const Tilt4Params& p, const Vec4& q, const Vec4& q_dot);
/// Input matrix tau(q) of (B.7) [N/A, N m/A].
[[nodiscard]] Mat43 tilt4_input_matrix(const Tilt4Params& p, const Vec4& q);
/// Generalized bearing-friction force Q_f(q') (zero with the default friction).
[[nodiscard]] Vec4 tilt4_friction_force(const Tilt4Params& p, const Vec4& q_dot);
/// Generalized force Q_j(q, q') of the elastic beam joints (zero with the default parameters).
[[nodiscard]] inline Vec4 tilt4_joint_force(const Tilt4Params& p, const Vec4& q, const Vec4& q_dot) {
  return Vec4{0.0, -p.joint_stiffness * q(1) - p.joint_damping * q_dot(1), 0.0, 0.0};
}
/// Kinetic energy (B.2) [J].
[[nodiscard]] double tilt4_kinetic_energy(const Tilt4Params& p, const Vec4& q, const Vec4& q_dot);
/// q'' for inputs u = (i_Y1, i_Y2, i_X), (B.9).
[[nodiscard]] Vec4 tilt4_accel(const Tilt4Params& p, const Tilt4State& x, const Vec3& u);
/// State derivative x' = (q', q''), (B.10).
[[nodiscard]] Tilt4State tilt4_derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u);
/// As above with extra generalized forces Q_e added to the right-hand side of (B.4) (the twin's
/// link torques, tilt4_link_torques()). A separate overload, so the nominal path is untouched.
[[nodiscard]] Tilt4State tilt4_derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u, const Vec4& q_e);
/// Generalized forces of LinkTorques (types.h, rigid3 sign: theta_r = -theta): a torque T on the
/// link is -T on tilt4's theta; a relative one's reaction, +T_rel, turns the beam (phi), as Q_f does.
[[nodiscard]] inline Vec4 tilt4_link_torques(const LinkTorques& t) {
  return Vec4{0.0, t.relative, 0.0, -(t.relative + t.absolute)};
}

/// tilt4 inputs (i_Y1, i_Y2, i_X) from the amplifier currents.
[[nodiscard]] inline Vec3 tilt4_input(const MachineCurrents& i) { return Vec3{i.i_y1, i.i_y2, i.i_x}; }

/// rigid3 parameters that reproduce tilt4 with the beam held untilted at x = D:
/// m_x = M11/2 (i_Y is the mean of two currents), m_y = m_X + m_p, m_3 = m_p, l = L,
/// I = m_p L^2 + I_p (inertia about the pivot, (3.3)), same k_m and friction.
[[nodiscard]] Rigid3Params rigid3_equivalent(const Tilt4Params& p);

}  // namespace hdrive
