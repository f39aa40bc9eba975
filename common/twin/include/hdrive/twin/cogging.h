// Cogging of an iron-core linear motor: a force periodic in the motor's position p with the
// magnet pitch tau (the reluctance force between the magnets and the armature's teeth; e.g.
// Zhu, Jang, Wu, "Detent force minimisation in permanent magnet linear synchronous motors",
// IEE Proc. 2002), written as its first two harmonics:
//   F_cog(p) = A1 sin(2 pi p / tau) + A2 sin(4 pi p / tau + phi2)                 [N]
// It acts along the motor's axis on X, Y1 and Y2 alike (same motor type), each at its own
// position. Amplitudes zero: no cogging. The report names cogging among the reasons its measured
// currents exceed the simulated ones (4.2, 4.4) but gives no figures; sim/params/rig.yaml says
// where its values come from.
#pragma once

#include <cmath>
#include <numbers>

namespace hdrive::twin {

struct Cogging {
  double pitch = 0.0;        ///< tau, magnet pitch (period of the fundamental) [m]
  double amplitude = 0.0;    ///< A1 [N]
  double amplitude_2 = 0.0;  ///< A2 [N]
  double phase_2 = 0.0;      ///< phi2 [rad]

  [[nodiscard]] bool active() const { return amplitude > 0.0 || amplitude_2 > 0.0; }
  /// Force on the motor along +p [N].
  [[nodiscard]] double force(double p) const {
    const double w = 2.0 * std::numbers::pi * p / pitch;
    return amplitude * std::sin(w) + amplitude_2 * std::sin(2.0 * w + phase_2);
  }
};

}  // namespace hdrive::twin
