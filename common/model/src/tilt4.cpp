// tilt4 (Appendix B): M, dM/dq and H derived from the kinetic energy (B.2); see tilt4.h.
#include "hdrive/model/tilt4.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace hdrive {

namespace {

/// Masses moving with the X carriage (motor and link), the combination (B.5) keeps repeating.
double carriage_mass(const Tilt4Params& p) { return p.m_X + p.m_p; }

Mat4 symmetric_from_upper(Mat4 m) {
  m.triangularView<Eigen::StrictlyLower>() = m.transpose().triangularView<Eigen::StrictlyLower>();
  return m;
}

}  // namespace

Mat4 tilt4_mass_matrix(const Tilt4Params& p, const Vec4& q) {
  const double s = std::sin(q(1));
  const double c = std::cos(q(1));
  const double e = q(2) - p.D;  // carriage offset from the beam centre
  const double rel = q(3) - q(1);
  const double mc = carriage_mass(p);
  const double mL = p.m_p * p.L;
  Mat4 m = Mat4::Zero();
  m(0, 0) = p.m_Y1 + p.m_Y2 + p.m_X + p.m_b + p.m_p;
  m(0, 1) = (p.m_Y1 - p.m_Y2) * p.D * c - mc * e * c;
  m(0, 2) = -mc * s;
  m(0, 3) = -mL * std::sin(q(3));
  m(1, 1) = (p.m_Y1 + p.m_Y2) * p.D * p.D + mc * e * e + p.I_b;
  m(1, 3) = mL * e * std::sin(rel);
  m(2, 2) = mc;
  m(2, 3) = mL * std::cos(rel);
  m(3, 3) = p.m_p * p.L * p.L + p.I_p;
  return symmetric_from_upper(m);
}

Mat4 tilt4_mass_matrix_partial(const Tilt4Params& p, const Vec4& q, int k) {
  const double s = std::sin(q(1));
  const double c = std::cos(q(1));
  const double e = q(2) - p.D;
  const double rel = q(3) - q(1);
  const double mc = carriage_mass(p);
  const double mL = p.m_p * p.L;
  Mat4 d = Mat4::Zero();
  switch (k) {
    case 1:  // phi
      d(0, 1) = -(p.m_Y1 - p.m_Y2) * p.D * s + mc * e * s;
      d(0, 2) = -mc * c;
      d(1, 3) = -mL * e * std::cos(rel);
      d(2, 3) = mL * std::sin(rel);
      break;
    case 2:  // x
      d(0, 1) = -mc * c;
      d(1, 1) = 2.0 * mc * e;
      d(1, 3) = mL * std::sin(rel);
      break;
    case 3:  // theta
      d(0, 3) = -mL * std::cos(q(3));
      d(1, 3) = mL * e * std::cos(rel);
      d(2, 3) = -mL * std::sin(rel);
      break;
    default:  // y: M does not depend on it
      break;
  }
  return symmetric_from_upper(d);
}

Vec4 tilt4_bias(const Tilt4Params& p, const Vec4& q, const Vec4& q_dot) {
  // H_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q'_j q'_k = (dM/dt q')_i - 1/2 q'^T dM/dq_i q'.
  Mat4 m_dot = Mat4::Zero();
  Vec4 half_grad = Vec4::Zero();
  for (int k = 1; k < 4; ++k) {
    const Mat4 dk = tilt4_mass_matrix_partial(p, q, k);
    m_dot += dk * q_dot(k);
    half_grad(k) = 0.5 * q_dot.dot(dk * q_dot);
  }
  return m_dot * q_dot - half_grad;
}

Mat43 tilt4_input_matrix(const Tilt4Params& p, const Vec4& q) {
  const double s = std::sin(q(1));
  const double c = std::cos(q(1));
  Mat43 t;
  t << 1.0, 1.0, -s,               //
      p.D * c, -p.D * c, 0.0,      //
      0.0, 0.0, 1.0,               //
      0.0, 0.0, 0.0;
  return p.k_m * t;
}

namespace {

// Without joints the right-hand side is Appendix B's, not that plus zeros (bit for bit, -0 too).
bool has_joints(const Tilt4Params& p) { return p.joint_stiffness != 0.0 || p.joint_damping != 0.0; }

}  // namespace

Vec4 tilt4_friction_force(const Tilt4Params& p, const Vec4& q_dot) {
  const double tau = p.friction.torque(q_dot(3) - q_dot(1));
  return Vec4{0.0, tau, 0.0, -tau};
}

double tilt4_kinetic_energy(const Tilt4Params& p, const Vec4& q, const Vec4& q_dot) {
  return 0.5 * q_dot.dot(tilt4_mass_matrix(p, q) * q_dot);
}

Vec4 tilt4_accel(const Tilt4Params& p, const Tilt4State& x, const Vec3& u) {
  const Vec4 q = x.head<4>();
  const Vec4 qd = x.tail<4>();
  Vec4 rhs = tilt4_input_matrix(p, q) * u + tilt4_friction_force(p, qd) - tilt4_bias(p, q, qd);
  if (has_joints(p)) rhs += tilt4_joint_force(p, q, qd);
  return tilt4_mass_matrix(p, q).llt().solve(rhs);
}

Tilt4State tilt4_derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u) {
  Tilt4State dx;
  dx.head<4>() = x.tail<4>();
  dx.tail<4>() = tilt4_accel(p, x, u);
  return dx;
}

Tilt4State tilt4_derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u, const Vec4& q_e) {
  const Vec4 q = x.head<4>();
  const Vec4 qd = x.tail<4>();
  Vec4 rhs = tilt4_input_matrix(p, q) * u + tilt4_friction_force(p, qd) - tilt4_bias(p, q, qd) + q_e;
  if (has_joints(p)) rhs += tilt4_joint_force(p, q, qd);
  Tilt4State dx;
  dx.head<4>() = qd;
  dx.tail<4>() = tilt4_mass_matrix(p, q).llt().solve(rhs);
  return dx;
}

Rigid3Params rigid3_equivalent(const Tilt4Params& p) {
  Rigid3Params r;
  r.k_m = p.k_m;
  r.m_x = 0.5 * (p.m_Y1 + p.m_Y2 + p.m_X + p.m_b + p.m_p);
  r.m_y = p.m_X + p.m_p;
  r.m_3 = p.m_p;
  r.I = p.m_p * p.L * p.L + p.I_p;
  r.l = p.L;
  r.friction = p.friction;
  return r;
}

}  // namespace hdrive
