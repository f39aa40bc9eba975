// Link coordinates (r_x, r_y, theta) [m, m, rad] and their rates, the convention of (3.2)-(3.4)
// (see machine_coordinates.h). Used by both plants for logging and initial conditions.
#pragma once

#include "hdrive/model/types.h"

namespace hdrive {

struct LinkState {
  Vec3 q = Vec3::Zero();      ///< (r_x, r_y, theta) [m, m, rad]
  Vec3 q_dot = Vec3::Zero();  ///< (r_x', r_y', theta') [m/s, m/s, rad/s]
};

/// The rigid3 state (3.4) of a link state and back.
[[nodiscard]] inline Vec6 rigid3_state(const LinkState& s) {
  Vec6 x;
  x << s.q, s.q_dot;
  return x;
}
[[nodiscard]] inline LinkState link_state_of(const Vec6& x) { return LinkState{x.head<3>(), x.tail<3>()}; }

}  // namespace hdrive
