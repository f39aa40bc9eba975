// Gravity on the link when its plane of rotation is not horizontal (Appendix A.1-A.3: a platform
// or bearing axis misaligned by a small angle alpha gives the link a preferred angle). With the
// downhill direction of the tilted plane at angle psi (rigid3's theta convention, (3.2)), gravity's
// in-plane component m3 g sin(alpha) at the centre of mass l from the pivot gives the torque
//   tau_g(theta) = T_g sin(psi - theta),   T_g = m3 l g sin(alpha)                 [N m]
// pulling the link towards theta = psi. The equal and opposite force on the pivot (and gravity's
// in-plane pull on the carriages, m g sin(alpha), constant) are left out: they are forces on the
// servo-controlled axes of a few newtons at most that the servo's integral action takes up.
// T_g = 0: a horizontal plane, the report's model.
#pragma once

#include <cmath>

namespace hdrive::twin {

struct LinkGravity {
  double torque = 0.0;  ///< T_g [N m]
  double angle = 0.0;   ///< psi, the preferred (downhill) link angle [rad]

  [[nodiscard]] bool active() const { return torque > 0.0; }
  /// Torque on the link along +theta [N m].
  [[nodiscard]] double on_link(double theta) const { return torque * std::sin(angle - theta); }
};

}  // namespace hdrive::twin
