// vimfc on the digital twin (sim/params/rig.yaml, tilt4): both chapter-4 experiments still track,
// with bounds derived here from the twin's effects (issue 17: "the existing controllers still track
// on the twin, and the tests state the bounds they meet there").
//
// The bound, per servo axis (X; Y1 and Y2 alike), after the transient (t >= 2 s):
//   E = ||h_d||_1 D + ||s||_1 N                                                              (*)
// where, for the axis's discrete servo loop (ServoFilter designed for the controller's model mass,
// on the true moved mass with ZOH, the twin's delay samples and amplifier lag):
//   h_d  the response of the position to a unit force held for one sample [m/N],
//   s    the response of the servo error to a unit measurement error at one sample [-],
// so (*) is the worst case of a linear loop for any disturbance force |d| <= D and any measurement
// error |n| <= N (the l1 norm bounds the l_inf gain). D and N come from rig.yaml:
//   D = F_s + F_v |v| (axis friction: the static map never exceeds F_s + F_v |v|)
//       + A_1 + A_2 (cogging)
//       + |m_true - m_model| a_ref (the feed-forward's mass error on the reference acceleration)
//       + (bearing stiction + gravity torque) / L (the link's torques reach the carriage through the
//         pivot: 10 mN, negligible, kept for completeness),
//   |v| <= v_ref + wc E: the loop's error has no content far above its crossover wc, so the
//       viscous term depends on E and (*) is solved as the fixed point
//       E = (||h_d||_1 D0 + ||s||_1 N) / (1 - ||h_d||_1 F_v wc)  (the small gain is about 0.05);
//   N = q/2 (encoder) + 6 sigma (noise: P(|n| > 6 sigma) = 2e-9 per sample)
//       + sum_i g_i ||h_i||_1 k_m I_max (the flexible modes, driven by at most the 5 A servo
//         limit's force; h_i the mode's impulse response e^{-zeta w t} sin(w_d t) / w_d).
// What (*) leaves out: the axes are coupled through the beam and the link (the loop is taken
// axis by axis), and the amplifier lag is applied per sample. Hence it is a derived estimate, not a
// proof. The runs sit 3.3-5.4x (circle) and 35-52x (at rest: the l1 bound takes stiction as an
// arbitrary disturbance, the loop holds it nearly still) below it.
// The tracking error e_r = measured outputs - reference is the servo error plus the virtual model's
// lag behind the reference, which the nominal tilt4 case bounds by 10 um
// (test_closed_loop.cpp): |e_r| <= hypot(E_x, E_y) + 10 um.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "hdrive/control/servo_filter.h"
#include "hdrive/control/servo_loop3.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/twin/welch.h"
#include "twin_bounds.h"

namespace hdrive::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAfter = 2.0;  // [s] the transient left out, as in test_closed_loop.cpp
constexpr double kNominalVirtualBound = 10e-6;

struct LoopNorms {
  double force = 0.0;   ///< ||h_d||_1 [m/N]
  double sensor = 0.0;  ///< ||s||_1 [-]
};

/// l1 norms of one servo axis: ServoFilter for `spec` on the mass m_true, the twin's amplifier.
LoopNorms loop_norms(const ServoSpec& spec, double m_true, const twin::AmplifierParams& amp) {
  const ServoDesign design = design_servo(spec);
  const double T = spec.sample_period;
  const double lag = amp.bandwidth > 0.0 ? 1.0 - std::exp(-2.0 * kPi * amp.bandwidth * T) : 1.0;
  LoopNorms out;
  for (const bool sensor : {false, true}) {
    ServoFilter filter(design, 1e12);  // linear: the limit is not reached by a unit pulse
    double x = 0.0, v = 0.0, current = 0.0, sum = 0.0;
    double delayed[8] = {};
    const int d = amp.delay_samples;
    // 40 s: the integrator's slowest closed-loop pole (about wi = wc/10) has decayed by e^-750.
    for (int k = 0; k < static_cast<int>(40.0 / T); ++k) {
      const double n = sensor && k == 0 ? 1.0 : 0.0;
      const double e = -(x + n);
      sum += std::abs(sensor ? e : x);
      for (int j = d; j > 0; --j) delayed[j] = delayed[j - 1];
      delayed[0] = filter.step(e).current;
      current += lag * (delayed[d] - current);
      const double a = (spec.k_m * current + (!sensor && k == 0 ? 1.0 : 0.0)) / m_true;
      x += v * T + 0.5 * a * T * T;
      v += a * T;
    }
    (sensor ? out.sensor : out.force) = sum;
  }
  return out;
}

struct Reference {
  double v = 0.0;  ///< largest reference speed per axis after kAfter [m/s]
  double a = 0.0;  ///< largest reference acceleration per axis [m/s^2]
};

struct AxisBound {
  double E = 0.0;
  double D0 = 0.0, N = 0.0;
  LoopNorms norms;
};

/// (*) for axis i (0 X, 1 Y1, 2 Y2).
AxisBound axis_bound(const PlantParams& rig, const ServoSpec& spec, double m_true, int i, const Reference& ref,
                     double current_limit) {
  const twin::TwinEffects& e = rig.effects;
  AxisBound b;
  b.norms = loop_norms(spec, m_true, e.amplifier);
  const twin::AxisFriction& f = e.friction[static_cast<std::size_t>(i)];
  const double link = (e.bearing.stiction + e.gravity.torque) / rig.tilt4.L;
  b.D0 = f.stiction + f.viscous * ref.v + e.cogging.amplitude + e.cogging.amplitude_2 +
         std::abs(m_true - spec.mass) * ref.a + link;
  const int s = std::min(i, 2);
  double modal = 0.0;
  for (const auto& m : e.modes) {
    if (m.active()) modal += (i == 0 ? m.gain_x : m.gain_y) * mode_l1(m) * spec.k_m * current_limit;
  }
  b.N = e.sensors.resolution[static_cast<std::size_t>(s)] / 2.0 + 6.0 * e.sensors.noise[static_cast<std::size_t>(s)] + modal;
  const double wc = 2.0 * kPi * spec.crossover_hz;
  const double small_gain = b.norms.force * f.viscous * wc;
  EXPECT_LT(small_gain, 0.5) << "the fixed point needs a small viscous loop gain";
  b.E = (b.norms.force * b.D0 + b.norms.sensor * b.N) / (1.0 - small_gain);
  return b;
}

struct TwinRun {
  double steady_servo[3] = {0.0, 0.0, 0.0};  // max |e| over t >= kAfter, per axis
  double steady_tracking = 0.0;
  double peak_servo = 0.0, peak_current = 0.0;
  bool always_running = true;
};

TwinRun run_twin(const PlantParams& rig, const char* experiment, double duration) {
  nodes::SimulationConfig c;
  c.experiment = experiment;
  c.controller = nodes::ControllerKind::vimfc;
  c.plant = nodes::PlantKind::tilt4;
  c.duration = duration;
  c.tilt4 = rig.tilt4;
  c.twin = rig.effects;
  ClosedLoop loop(c);
  TwinRun out;
  SampleRecord r;
  while (loop.step(r)) {
    const double e[3] = {std::abs(r.servo.e_x), std::abs(r.servo.e_y1), std::abs(r.servo.e_y2)};
    out.peak_servo = std::max({out.peak_servo, e[0], e[1], e[2]});
    out.peak_current = std::max({out.peak_current, std::abs(r.truth.i_x), std::abs(r.truth.i_y1), std::abs(r.truth.i_y2)});
    if (r.supervisor.state != signals::SupervisorState::running) out.always_running = false;
    if (r.truth.t >= kAfter) {
      for (int i = 0; i < 3; ++i) out.steady_servo[i] = std::max(out.steady_servo[i], e[i]);
      out.steady_tracking = std::max(out.steady_tracking, std::hypot(r.supervisor.e_r_x, r.supervisor.e_r_y));
    }
  }
  return out;
}

TEST(TwinClosedLoop, VimfcTracksBothExperimentsOnTheTwinWithinTheBoundItsEffectsGive) {
  const PlantParams rig = load_plant_params(std::string(HDRIVE_SOURCE_DIR) + "/sim/params/rig.yaml");
  ASSERT_TRUE(rig.effects.any());
  const nodes::SimulationConfig defaults;
  const double T = 1.0 / defaults.rate;
  const ServoLoop3Config servo = default_servo_loop3_config(defaults.controller_model, T);
  const double limit = servo.current_limit;
  const Tilt4Params& p = rig.tilt4;
  // Moved masses (test_closed_loop.cpp): the X motor carries X and the link; each Y motor half of
  // everything on the beam.
  const double m_x_axis = p.m_X + p.m_p;
  const double m_y_axis = (p.m_Y1 + p.m_Y2 + p.m_X + p.m_p + p.m_b) / 2.0;
  struct Case {
    const char* experiment;
    double duration;
    Reference ref;
  };
  // Circle (4.1): R = 0.2 m, w = 2 pi 0.25: per axis |v| <= R w, |a| <= R w^2. Constant: the move
  // ends at 0.55 s, the reference rests from then on.
  const double R = 0.2, w = 2.0 * kPi * 0.25;
  const Case cases[] = {{"periodic", 6.0, {R * w, R * w * w}}, {"constant", 3.0, {0.0, 0.0}}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.experiment);
    const AxisBound bx = axis_bound(rig, servo.x, m_x_axis, 0, k.ref, limit);
    const AxisBound by1 = axis_bound(rig, servo.y, m_y_axis, 1, k.ref, limit);
    const AxisBound by2 = axis_bound(rig, servo.y, m_y_axis, 2, k.ref, limit);
    const TwinRun r = run_twin(rig, k.experiment, k.duration);
    const AxisBound* b[3] = {&bx, &by1, &by2};
    for (int i = 0; i < 3; ++i) {
      SCOPED_TRACE("axis " + std::to_string(i) + ": ||h_d|| " + std::to_string(b[i]->norms.force) + " m/N, ||s|| " +
                   std::to_string(b[i]->norms.sensor) + ", D0 " + std::to_string(b[i]->D0) + " N, N " +
                   std::to_string(b[i]->N) + " m");
      std::printf("%s axis %d: servo error after %.0f s %.3g m, bound %.3g m (||h_d|| %.3g m/N, D0 %.3g N, ||s|| %.3g, N %.3g m)\n",
                  k.experiment, i, kAfter, r.steady_servo[i], b[i]->E, b[i]->norms.force, b[i]->D0, b[i]->norms.sensor,
                  b[i]->N);
      EXPECT_LT(r.steady_servo[i], b[i]->E);
      // The twin does disturb the loop: more than the nominal tilt4's 10 um bound on the circle,
      // more than its 1 um at rest (test_closed_loop.cpp), i.e. the bound is not met trivially.
      EXPECT_GT(r.steady_servo[i], std::string(k.experiment) == "periodic" ? 10e-6 : 1e-6);
    }
    std::printf("%s: tracking error after %.0f s %.3g m, bound %.3g m\n", k.experiment, kAfter, r.steady_tracking,
                std::hypot(bx.E, std::max(by1.E, by2.E)) + kNominalVirtualBound);
    EXPECT_LT(r.steady_tracking, std::hypot(bx.E, std::max(by1.E, by2.E)) + kNominalVirtualBound);
    EXPECT_TRUE(r.always_running);
    EXPECT_LE(r.peak_current, limit);
    EXPECT_LT(r.peak_servo, 0.2);  // as on the nominal plants: the start is 0.165 m from the circle
  }
}

/// The largest servo error (any axis) of vimfc on the twin's circle over [t0, t0 + 4 s), one
/// period of the 0.25 Hz circle.
double servo_error_over_period(const PlantParams& rig, const twin::TwinEffects& effects, double t0) {
  nodes::SimulationConfig c;
  c.controller = nodes::ControllerKind::vimfc;
  c.experiment = "periodic";
  c.plant = nodes::PlantKind::tilt4;
  c.duration = t0 + 4.0;
  c.tilt4 = rig.tilt4;
  c.twin = effects;
  ClosedLoop loop(c);
  SampleRecord r;
  double e = 0.0;
  while (loop.step(r)) {
    if (r.measured.t >= t0) e = std::max({e, std::abs(r.servo.e_x), std::abs(r.servo.e_y1), std::abs(r.servo.e_y2)});
  }
  return e;
}

// The modes sit in the servo loops (the servo measures them), so their gains are bounded by the
// loops' stability: under the 4 s-periodic circle a stable loop repeats its error every period
// (the measurement noise changes it by microns of ~100 um), so the last period of the 20 s
// experiment is within twice the first steady one (2-6 s). At twice rig.yaml's gains (peaks 10
// times the rigid-body response) the X loop oscillates at 155 Hz and the error grows past that:
// rig.yaml's gains keep a gain margin of about 2 against the modes.
TEST(TwinClosedLoop, TheServoLoopsStayStableWithTheModes) {
  const PlantParams rig = load_plant_params(std::string(HDRIVE_SOURCE_DIR) + "/sim/params/rig.yaml");
  EXPECT_LE(servo_error_over_period(rig, rig.effects, 16.0), 2.0 * servo_error_over_period(rig, rig.effects, 2.0));
  twin::TwinEffects doubled = rig.effects;
  for (auto& m : doubled.modes) {
    m.gain_x *= 2.0;
    m.gain_y *= 2.0;
  }
  EXPECT_GT(servo_error_over_period(rig, doubled, 16.0), 2.0 * servo_error_over_period(rig, doubled, 2.0));
}

/// The measured X motor position of Appendix A.5's run on the twin (chained form without the
/// switch-off, tilt4 with rig.yaml's effects, `modes` replacing rig.yaml's), from 20 s of 40 s,
/// as its Welch spectrum (Hann, 1024 samples, 512 overlap: A.5's, docs/twin.md).
twin::Spectrum residual_x_spectrum(const PlantParams& rig, const std::array<twin::FlexibleMode, 2>& modes) {
  nodes::SimulationConfig c;
  c.controller = nodes::ControllerKind::chained;
  c.experiment = "stabilise";
  c.chained.switch_off = false;
  c.duration = 40.0;
  c.plant = nodes::PlantKind::tilt4;
  c.tilt4 = rig.tilt4;
  c.twin = rig.effects;
  c.twin.modes = modes;
  ClosedLoop loop(c);
  SampleRecord r;
  std::vector<double> x;
  while (loop.step(r)) {
    if (r.measured.t >= 20.0) x.push_back(r.measured.x);
  }
  return twin::welch(x, c.rate, 1024, 512);
}

/// Whether the spectrum peaks at f0: the largest density within 15 Hz of f0 lies within one bin of
/// it and is at least `prominence` times the densities 15 Hz either side.
bool peaks_at(const twin::Spectrum& s, double f0, double prominence) {
  const double df = s.frequency[1] - s.frequency[0];
  const auto bin = [&](double f) { return static_cast<std::size_t>(std::lround(f / df)); };
  std::size_t best = bin(f0 - 15.0);
  for (std::size_t j = bin(f0 - 15.0); j <= bin(f0 + 15.0); ++j) {
    if (s.power[j] > s.power[best]) best = j;
  }
  const double edge = std::max(s.power[bin(f0 - 15.0)], s.power[bin(f0 + 15.0)]);
  return std::abs(s.frequency[best] - f0) <= df && s.power[best] >= prominence * edge;
}

// Figure A.9's resonances in the residual motion (issue 17: "the residual motion's power spectrum
// shows peaks at the configured resonances"), on the X motor, which both modes drive and the
// link encoder's quantisation excites: the law's r_y / theta feedback turns its steps into a
// broadband X force (the Y force near 85 Hz is about 400 times weaker, so Y1's 85 Hz mode stays
// below its encoder's floor, and theta's own floor is its quantisation, 7.9e-4 rad).
// Prominence 3: rig.yaml puts each peak at 5 times the rigid-body response; 15 Hz away the mode's
// own response is zeta f0 / 15 Hz of its peak (0.11 at 85 Hz, 0.21 at 155 Hz), so for a flat force
// spectrum the density falls by (1 + 5)^2 / (1 + 5 * 0.21)^2 = 8.6 or more; 3 leaves room for the
// force's and the rigid-body line's slopes across the 30 Hz. With the modes off the same run has
// neither peak, so the check is not met by the rest of the spectrum.
TEST(TwinClosedLoop, ResidualMotionSpectrumPeaksAtTheFlexibleModes) {
  const PlantParams rig = load_plant_params(std::string(HDRIVE_SOURCE_DIR) + "/sim/params/rig.yaml");
  const auto& modes = rig.effects.modes;
  ASSERT_TRUE(modes[0].gain_x > 0.0 && modes[1].gain_x > 0.0);
  const twin::Spectrum with = residual_x_spectrum(rig, modes);
  const twin::Spectrum without = residual_x_spectrum(rig, {});
  for (const auto& m : modes) {
    EXPECT_TRUE(peaks_at(with, m.frequency, 3.0)) << m.frequency << " Hz";
    EXPECT_FALSE(peaks_at(without, m.frequency, 3.0)) << m.frequency << " Hz without the modes";
  }
}

}  // namespace
}  // namespace hdrive::sim
