// Appendix A's chained-form stabilisation of (r_x, r_y, theta): a time-varying, practically
// stabilising law on the chained form (chained_form.h), the switch-off (A.1) and a hand-over.
//
// From the report: the gains of Table A.1 (k1 = 4, k2 = 2 sqrt 2, k3 = k4 = 15, k5 = 9, k6 = 6,
// eps = 0.25), the time-varying term of frequency 2 pi / eps (read as rad/s: 4 Hz), the switch-off
//   |x(t) - x_d| <= alpha                                                                  (A.1)
// with the amplifiers switched off after it, and (A.5) that without it a sustained periodic motion
// remains. The law itself is not printed; [1] (Aneke et al. 2003) closes a linear subsystem by
// linear feedback and a time-varying one by backstepping under persistent excitation.
//
// Reconstruction (ours, from ../shared/notes/control-notes.md "Chained form"). Error coordinates
// about the target (r_x,d, r_y,d, th_d) at rest, whose chained state is (x1d, x2d, x3d):
//   z1 = x1 - x1d,  z2 = x2 - x2d,  z3 = x3 - x3d - x2d z1,
// again a chained form: z1'' = u1, z2'' = u2, z3'' = z2 u1 + delta (C.3). With the excitation
// x1r(t) = rho(t) sin(omega t), omega = 2 pi / eps,
//   u1 = x1r'' - k1 (z1 - x1r) - k2 (z1' - x1r')               (s^2 + 2 sqrt2 s + 4 on z1 - x1r)
//   u2 = -k5 z2 - k6 z2' + x1r'' (k3 z3 + k4 z3')               ((s + 3)^2 on z2, plus coupling)
// Why it stabilises (z3, z3') on average: u1 ~ x1r'' = -W sin(omega t), W = rho omega^2. The z2
// loop G(s) = 1/(s^2 + k6 s + k5) answers the coupling at omega, far above its bandwidth, with
// Re G(j omega) = (k5 - omega^2)/|.|^2 < 0 when omega^2 > k5 (631.7 > 9), and averaging
// z3'' = z2 u1 over a period gives z3'' = (W^2/2) Re G(j omega) (k3 z3 + k4 z3'): a stable
// second-order system whose gain grows with W^2 (1.8 1/s^2 at rho = 2 cm).
// Excitation amplitude (ours): rho follows rho_t = clamp(rho_max |zeta| / zeta_full, rho_min,
// rho_max), |zeta| = sqrt(z3^2 + (T_e z3')^2 + (K z2)^2), through a critically damped second-order
// filter (bandwidth lambda, exact under zero-order hold), so x1r' and x1r'' are exact. A large
// error excites at rho_max (fast convergence, within the 5 A amplifiers); near the target rho
// shrinks so r_x can come within alpha; rho_min > 0 keeps the excitation persistent: without the
// switch-off the motion ends on the orbit x1 = x1d + rho_min sin(omega t) and does not decay.
//
// (A.1) as printed, over the state: max(|r_x - r_x,d|, |r_y - r_y,d|, |th - th_d| (modulo 2 pi),
// |r_x'|, |r_y'|, |th'|) <= alpha in SI units (m, rad, m/s, rad/s). Near the excitation's turning
// points (sin = +-1) x1' and the forced z2' pass through zero, so the test is met there once
// rho and the errors are below alpha. After it (latched until reset) the hand-over is
// `amplifiers_off` (the report) or `hold`: (3.11) with Table 4.1's gains regulates (r_x, r_y) at
// the position of the switch-off through the IO law, theta left to its zero dynamics (3.16).
//
// Per step: no allocation, no exceptions; a non-finite state gives invalid_input and a state
// outside the chained form's domain (while stabilising) outside_domain, with zero output and
// the amplifiers off. The controller keeps its own time t_k = k T from reset().
#pragma once

#include <cstdint>
#include <numbers>

#include "hdrive/control/chained_form.h"
#include "hdrive/control/control_status.h"
#include "hdrive/control/outer_loop.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Table A.1.
struct ChainedGains {
  double k1 = 4.0;
  double k2 = 2.0 * std::numbers::sqrt2;
  double k3 = 15.0;
  double k4 = 15.0;
  double k5 = 9.0;
  double k6 = 6.0;
  double eps = 0.25;  ///< period of the time-varying term [s]: omega = 2 pi / eps
};

/// Excitation amplitude schedule (ours; see the header comment).
struct ChainedExcitation {
  double rho_max = 0.02;     ///< [m]: W = rho omega^2 = 12.6 m/s^2, about 2.8 A on i_Y
  double rho_min = 0.002;    ///< [m]: the persistent floor; must be < alpha
  double zeta_full = 0.02;   ///< |zeta| at and above which rho_t = rho_max [m]
  double T_e = 1.0;          ///< weight of z3' in |zeta| [s]
  double lambda = 2.0;       ///< bandwidth of the amplitude filter [rad/s]
};

enum class ChainedHandover { amplifiers_off, hold };
enum class ChainedPhase { stabilising, switched_off, holding };

struct ChainedFormConfig {
  Rigid3Params model{};            ///< the controller's model (Table 4.1)
  ChainedFormDomain domain{};
  ChainedGains gains{};
  ChainedExcitation excitation{};
  Vec3 target = Vec3::Zero();      ///< (r_x,d [m], r_y,d [m], th_d [rad]) at rest
  double alpha = 0.005;            ///< (A.1) threshold (ours; the report gives none)
  bool switch_off = true;          ///< false: never switch off (the report's A.5)
  ChainedHandover handover = ChainedHandover::amplifiers_off;
  OuterLoopGains hold_gains{};     ///< (3.11) for the hold hand-over
  double sample_period = 5e-4;     ///< T [s]
};

struct ChainedFormOutput {
  ChainedPhase phase = ChainedPhase::stabilising;
  bool enable = false;              ///< amplifiers on
  Vec2 u = Vec2::Zero();            ///< chained inputs (u1, u2) [m/s^2, 1/s^2]
  Vec2 nu = Vec2::Zero();           ///< (r_x'', r_y'') [m/s^2]
  Vec2 currents = Vec2::Zero();     ///< IO-law currents (i_Y, i_X) [A]
  ChainedState z = ChainedState::Zero();  ///< error coordinates (z1, z2, z3 and rates)
  double rho = 0.0;                 ///< excitation amplitude used at this sample [m]
  double x1r = 0.0;                 ///< excitation x1r(t_k) [m]
  double error = 0.0;               ///< left side of (A.1) at this sample
  bool switched_now = false;        ///< (A.1) met at this sample
  ControlStatus status = ControlStatus::ok;
};

class ChainedFormController {
 public:
  /// Throws std::invalid_argument for a configuration the law cannot use: non-positive or
  /// non-finite gains, omega^2 <= k5, a target outside the domain, alpha <= 0,
  /// 0 < rho_min <= rho_max violated, rho_min >= alpha, or a non-positive period.
  explicit ChainedFormController(const ChainedFormConfig& config);

  /// Back to t = 0 and the stabilising phase; the amplitude filter is seeded at the next step.
  void reset();
  /// One sample at the measured state x (link coordinates, (3.4)).
  [[nodiscard]] ChainedFormOutput step(const Rigid3State& x);

  [[nodiscard]] ChainedPhase phase() const { return phase_; }
  [[nodiscard]] double omega() const { return omega_; }
  [[nodiscard]] const ChainedForm& form() const { return form_; }
  [[nodiscard]] const ChainedFormConfig& config() const { return config_; }
  /// The time of the switch-off [s] since reset (negative before it).
  [[nodiscard]] double switch_off_time() const { return t_off_; }

 private:
  [[nodiscard]] double switch_off_error(const Rigid3State& x) const;
  [[nodiscard]] double rho_target(const ChainedState& z) const;

  ChainedFormConfig config_;
  ChainedForm form_;
  ChainedState target_chained_ = ChainedState::Zero();
  double omega_;
  std::uint64_t k_ = 0;
  bool seeded_ = false;
  double rho_ = 0.0;
  double rho_dot_ = 0.0;
  ChainedPhase phase_ = ChainedPhase::stabilising;
  Vec2 hold_position_ = Vec2::Zero();
  double t_off_ = -1.0;
};

}  // namespace hdrive
