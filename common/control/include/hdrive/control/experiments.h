// The two chapter-4 experiments as named definitions.
//
// "periodic" (section 4.2): circle (4.1), R = 0.2 m, f = 0.25 Hz, from x0 = (0.16, 0.24, pi/2, 0, 0, 0),
//   20 s (five periods; the link rate settles towards 2 pi 0.25 rad/s).
// "constant" (section 4.1): the same third-order profile on both outputs from
//   x0 = (0.2, 0.2, 0, 0, 0, 0). The report gives neither target nor bounds; chosen here: both
//   outputs move 0.2 m -> 0 m with v = 0.5 m/s, a = 5 m/s^2, j = 100 m/s^3, starting at t = 0
//   (t1 = 0.05 s, t2 = 0.05 s, t3 = 0.25 s, 0.55 s in all), 30 s experiment so the zero dynamics
//   (3.16) show after the move: the link, set spinning at ~6 rad/s (Table 4.1 plant), comes to rest
//   under bearing friction after ~22 s. Peak feed-forward currents m a / k_m: 1.1 A on i_Y (m_x = 16.3 kg),
//   0.7 A on i_X (m_y = 10.5 kg) for Table 4.1, well inside the amplifiers' few amperes.
// Note on "periodic": x0 starts 0.16 m (r_x) and 0.04 m (r_y) away from the circle's start (0, 0.2),
//   on purpose (the report wants a transient). With k1 = 2500 the outer loop (3.11) then asks
//   nu ~ (-369, -100) m/s^2 at t = 0, i.e. about -81 A on i_Y and +14 A on i_X of IO-law current
//   for Table 4.1: far beyond the amplifiers, so the servos saturate for the first ~0.1 s (their
//   anti-windup is meant for exactly this). The report does not discuss this transient.
// "stabilise" and "stabilise-mirrored" (Appendix A, Figure A.2 (a) and (b)): the link at rest at
//   kStabiliseInitialPosition, or mirrored in the machine's Y axis (the r_x axis: r_y and theta
//   change sign), to be brought to the origin at rest with theta_d (the controller's target; the
//   reference is the origin at rest). Figure A.2 gives no numbers: the initial position is ours,
//   inside the chained form's domain and the travel. 40 s (the report: convergence within 25 s).
// Rig travel assumed |r_x|, |r_y| <= 0.3 m (kTravelLimit); both references stay inside it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hdrive/control/third_order_profile.h"
#include "hdrive/control/trajectory.h"
#include "hdrive/model/rigid3.h"

namespace hdrive {

/// Assumed travel of the link pivot about the centre, |r_x|, |r_y| <= kTravelLimit [m].
inline constexpr double kTravelLimit = 0.3;

struct Experiment {
  std::string name;
  Rigid3State x0 = Rigid3State::Zero();        ///< initial rigid3 state (3.4)
  std::shared_ptr<const Trajectory> reference;  ///< never null
  double duration = 0.0;                        ///< experiment length [s]
};

/// Bounds of the constant experiment's profile.
inline constexpr MotionBounds kConstantExperimentBounds{0.5, 5.0, 100.0};

/// The experiments' tunables (issue 13, the supervisor's idle-only parameters): the circle (4.1)
/// and the constant experiment's profile. The defaults are the experiments above.
struct ExperimentParams {
  double circle_radius = 0.2;       ///< [m]
  double circle_frequency = 0.25;   ///< [Hz]
  Vec2 circle_centre = Vec2::Zero();   ///< [m]
  Vec2 profile_target = Vec2::Zero();  ///< [m]
  MotionBounds profile_bounds = kConstantExperimentBounds;
};
/// Section 4.2; see the header comment.
[[nodiscard]] Experiment periodic_experiment(const ExperimentParams& params = {});
/// Section 4.1; sample_period > 0 plans the discrete-time profile for that period [s].
[[nodiscard]] Experiment constant_experiment(double sample_period = 0.0, const ExperimentParams& params = {});
/// Figure A.2 (a): (r_x, r_y, theta) at rest [m, m, rad] (ours; see the header comment).
inline const Vec3 kStabiliseInitialPosition{0.1, 0.1, 0.5235987755982988};  // theta_0 = 30 deg
inline constexpr double kStabiliseDuration = 40.0;
/// Figure A.2's mirror in the machine's Y axis: (r_x, -r_y, -theta).
[[nodiscard]] inline Vec3 mirrored_position(const Vec3& q) { return Vec3{q(0), -q(1), -q(2)}; }
/// Appendix A; see the header comment.
[[nodiscard]] Experiment stabilise_experiment(bool mirrored);
/// Every name experiment_by_name knows, for messages.
inline constexpr const char* kExperimentNames = "periodic, constant, stabilise, stabilise-mirrored";
/// "periodic", "constant", "stabilise" or "stabilise-mirrored"; std::nullopt for any other name.
[[nodiscard]] std::optional<Experiment> experiment_by_name(std::string_view name, double sample_period = 0.0,
                                                           const ExperimentParams& params = {});

}  // namespace hdrive
