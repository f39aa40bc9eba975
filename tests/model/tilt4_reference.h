// Independent reference for the tilt4 tests: the position vectors of Appendix B.1 and the
// kinetic energy (B.2) built from them by numerical differentiation, with no use of the model code.
#pragma once

#include <array>
#include <cmath>

#include "hdrive/model/tilt4.h"

namespace hdrive::test {

/// Absolute positions in (e1, e2) of Y1, Y2, X motor, beam centre and link centre of mass (B.1).
struct Tilt4Points {
  Vec2 y1, y2, x, b, p;
};

inline Tilt4Points tilt4_points(const Tilt4Params& pr, const Vec4& q) {
  const Vec2 n{-std::sin(q(1)), std::cos(q(1))};
  Tilt4Points pts;
  pts.b = Vec2{q(0), 0.0};
  pts.y1 = pts.b - pr.D * n;
  pts.y2 = pts.b + pr.D * n;
  pts.x = pts.b + (q(2) - pr.D) * n;
  pts.p = pts.x + pr.L * Vec2{std::cos(q(3)), std::sin(q(3))};
  return pts;
}

/// Velocities of the points: d/dt r(q + t q') at t = 0 by a central difference (step 1e-6 s).
inline Tilt4Points tilt4_point_rates(const Tilt4Params& pr, const Vec4& q, const Vec4& qd) {
  const double h = 1e-6;
  const Tilt4Points a = tilt4_points(pr, q + h * qd);
  const Tilt4Points b = tilt4_points(pr, q - h * qd);
  const double k = 1.0 / (2.0 * h);
  return Tilt4Points{k * (a.y1 - b.y1), k * (a.y2 - b.y2), k * (a.x - b.x), k * (a.b - b.b), k * (a.p - b.p)};
}

/// (B.2) from the point velocities.
inline double reference_kinetic_energy(const Tilt4Params& pr, const Vec4& q, const Vec4& qd) {
  const Tilt4Points v = tilt4_point_rates(pr, q, qd);
  return 0.5 * (pr.m_Y1 * v.y1.squaredNorm() + pr.m_Y2 * v.y2.squaredNorm() + pr.m_X * v.x.squaredNorm() +
                pr.m_b * v.b.squaredNorm() + pr.m_p * v.p.squaredNorm() + pr.I_b * qd(1) * qd(1) +
                pr.I_p * qd(3) * qd(3));
}

/// M from the polarisation of the quadratic form T(q, .): M_ij = T(e_i + e_j) - T(e_i) - T(e_j).
inline Mat4 reference_mass_matrix(const Tilt4Params& pr, const Vec4& q) {
  Mat4 m;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Vec4 ei = Vec4::Unit(i);
      const Vec4 ej = Vec4::Unit(j);
      m(i, j) = reference_kinetic_energy(pr, q, ei + ej) - reference_kinetic_energy(pr, q, ei) -
                reference_kinetic_energy(pr, q, ej);
    }
  }
  return m;
}

}  // namespace hdrive::test
