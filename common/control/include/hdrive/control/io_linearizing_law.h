// IO-linearizing law for rigid3 (3.2), outputs y = (r_x, r_y) (3.6), relative degree {2, 2}.
//
// Derived here from (3.2) directly; the report's printed (3.8) and (3.10) contain sign and
// bracket errors and are not used. Prescribe r_x'' = nu_x, r_y'' = nu_y. The third row of (3.2),
//   I th'' - m3 l sin(th) r_x'' + m3 l cos(th) r_y'' = -tau_f(th'),
// gives the link acceleration these output accelerations cause:
//   th'' = (m3 l sin(th) nu_x - m3 l cos(th) nu_y - tau_f(th')) / I.
// Rows one and two then give the currents [A]:
//   k_m i_Y =  m_x nu_x - (m3 l/2) sin(th) th'' - (m3 l/2) cos(th) th'^2
//   k_m i_X = -m_y nu_y - m3 l cos(th) th''     + m3 l sin(th) th'^2
// i.e. rigid-body feed-forward (m_x nu_x, -m_y nu_y), the link's normal (centrifugal) force
// (the th'^2 terms) and its tangential force (the th'' terms, which contain nu and the bearing
// friction). The law divides only by I and k_m, so it exists at every state: the decoupling
// matrix is regular everywhere, as the report states.
//
// Only th and th' of the state enter the law; r and r' enter through nu (3.11).
#pragma once

#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// The three parts of k_m (i_Y, i_X) [N] named after (3.10); their sum is k_m times the currents.
struct IoLawForces {
  Vec2 feed_forward;  ///< (m_x nu_x, -m_y nu_y)
  Vec2 normal;        ///< (-(m3 l/2) cos th th'^2, m3 l sin th th'^2)
  Vec2 tangential;    ///< (-(m3 l/2) sin th th'', -m3 l cos th th'') with th'' from the third row
};

/// Link acceleration th'' [rad/s^2] that results when r'' = nu (third row of (3.2)).
[[nodiscard]] double io_link_acceleration(const Rigid3Params& p, const Rigid3State& x, const Vec2& nu);

/// Force decomposition of the law [N]; see the header comment.
[[nodiscard]] IoLawForces io_linearizing_forces(const Rigid3Params& p, const Rigid3State& x,
                                                const Vec2& nu);

/// Currents (i_Y, i_X) [A] that make rigid3 follow r'' = nu [m/s^2] exactly.
[[nodiscard]] Vec2 io_linearizing_currents(const Rigid3Params& p, const Rigid3State& x, const Vec2& nu);

}  // namespace hdrive
