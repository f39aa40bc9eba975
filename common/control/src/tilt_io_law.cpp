// The tilt-aware IO law; derivation in tilt_io_law.h and docs/control.md.
#include "hdrive/control/tilt_io_law.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace hdrive {

namespace {

/// Generalized forces other than the motors', F = Q_f + Q_j - H, as tilt4_accel builds them.
Vec4 other_forces(const Tilt4Params& p, const Vec4& q, const Vec4& qd) {
  return tilt4_friction_force(p, qd) + tilt4_joint_force(p, q, qd) - tilt4_bias(p, q, qd);
}

/// Solves T_a u = f for (B.7)'s actuated rows (closed form, see the header). cos phi != 0.
Vec3 solve_input(const Tilt4Params& p, double phi, const Vec3& f) {
  const double along = f(0) + std::sin(phi) * f(2);
  const double turn = f(1) / (p.D * std::cos(phi));
  return Vec3{0.5 * (along + turn), 0.5 * (along - turn), f(2)} / p.k_m;
}

struct Split {
  Mat3 schur;     // S = M_aa - M_al M_la / M_ll
  Vec3 m_al;      // M_al
  double m_ll;    // M_ll
};

Split split(const Tilt4Params& p, const Vec4& q) {
  const Mat4 m = tilt4_mass_matrix(p, q);
  Split s;
  s.m_al = m.block<3, 1>(0, 3);
  s.m_ll = m(3, 3);
  s.schur = m.topLeftCorner<3, 3>() - s.m_al * s.m_al.transpose() / s.m_ll;  // M symmetric: M_la = M_al^T
  return s;
}

}  // namespace

ControlStatus tilt_io_check(const TiltIoDomain& d, const Tilt4State& x) {
  if (!x.allFinite()) return ControlStatus::invalid_input;
  return std::cos(x(1)) >= std::cos(d.phi_max) ? ControlStatus::ok : ControlStatus::near_singular;
}

Mat3 tilt_io_decoupling_matrix(const Tilt4Params& p, const Vec4& q) {
  const Mat43 tau = tilt4_input_matrix(p, q);
  return split(p, q).schur.llt().solve(tau.topRows<3>());
}

TiltIoResult tilt_io_currents(const Tilt4Params& p, const TiltIoDomain& d, const Tilt4State& x, const Vec3& nu) {
  TiltIoResult r;
  r.status = tilt_io_check(d, x);
  if (r.status == ControlStatus::ok && !nu.allFinite()) r.status = ControlStatus::invalid_input;
  if (r.status != ControlStatus::ok) return r;
  const Vec4 q = x.head<4>();
  const Split s = split(p, q);
  const Vec4 f = other_forces(p, q, x.tail<4>());
  r.link_acceleration = (f(3) - s.m_al.dot(nu)) / s.m_ll;
  // T_a u = M_aa nu + M_al theta'' - F_a, i.e. S nu - (F_a - M_al F_l / M_ll).
  const Vec3 rhs = s.schur * nu - (f.head<3>() - s.m_al * (f(3) / s.m_ll));
  r.currents = solve_input(p, x(1), rhs);
  return r;
}

bool tilt4_state_from_machine(const Tilt4Params& p, const MachineGeometry& g, const MachinePosition& pos,
                              const MachinePosition& vel, Tilt4State& x) {
  const double sin_phi = (pos.y1 - pos.y2) / (2.0 * p.D);
  const bool finite = std::isfinite(pos.x) && std::isfinite(pos.y1) && std::isfinite(pos.y2) &&
                      std::isfinite(pos.theta) && std::isfinite(vel.x) && std::isfinite(vel.y1) &&
                      std::isfinite(vel.y2) && std::isfinite(vel.theta);
  if (!finite || !(std::abs(sin_phi) < 1.0)) return false;
  const double phi = std::asin(sin_phi);
  const double phi_dot = (vel.y1 - vel.y2) / (2.0 * p.D * std::cos(phi));
  x << 0.5 * (pos.y1 + pos.y2) - g.y_centre, phi, pos.x - g.x_centre + p.D, phi - pos.theta,
      0.5 * (vel.y1 + vel.y2), phi_dot, vel.x, phi_dot - vel.theta;
  return true;
}

}  // namespace hdrive
