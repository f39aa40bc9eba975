// Linearisations of rigid3 and tilt4 (linearisation.h).
#include "hdrive/model/analysis/linearisation.h"

namespace hdrive {

Linearisation<6, 2> rigid3_linearisation(const Rigid3Params& p, const Rigid3State& x0, const Vec2& u0) {
  return linearise([&p](const Rigid3State& x, const Vec2& u) { return rigid3_derivative(p, x, u); }, x0, u0);
}

Linearisation<8, 3> tilt4_linearisation(const Tilt4Params& p, const Tilt4State& x0, const Vec3& u0) {
  return linearise([&p](const Tilt4State& x, const Vec3& u) { return tilt4_derivative(p, x, u); }, x0, u0);
}

}  // namespace hdrive
