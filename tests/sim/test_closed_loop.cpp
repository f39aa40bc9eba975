// ClosedLoop: determinism, the documented per-sample order, and the chapter-4 physics issue 3
// asks for (ideal periodic tracking and link rate, zero dynamics after the constant move, vimfc
// on both plants with bounded servo error).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "hdrive/control/experiments.h"
#include "hdrive/sim/closed_loop.h"
#include "sample_bits.h"

namespace hdrive::sim {
namespace {

constexpr double kPi = std::numbers::pi;

nodes::SimulationConfig config(const char* experiment, nodes::ControllerKind controller, nodes::PlantKind plant,
                               double duration) {
  nodes::SimulationConfig c;
  c.experiment = experiment;
  c.controller = controller;
  c.plant = plant;
  c.duration = duration;
  return c;
}

/// The loop as closed_loop.h documents it, composed here from the nodes:
///   measured_k = plant; (setpoint, telemetry_k) = supervisor(measured_k), the set-point for
///   sample k + lead; command_k = servo(measured_k, the newest set-point for sample k or earlier,
///   else the newest); the plant holds command_k over [t_k, t_k+1).
/// x0 may differ from the experiment's initial state (ClosedLoop always uses the experiment's).
class DocumentedLoop {
 public:
  DocumentedLoop(const nodes::SimulationConfig& c, const LinkState& x0)
      : plant_(nodes::make_plant(c), nodes::sim_node_config(c)),
        supervisor_(nodes::supervisor_node_config(c)),
        servo_(nodes::servo_node_config(c)) {
    const auto e = experiment_by_name(c.experiment, 1.0 / c.rate);
    steps_ = static_cast<std::uint64_t>(std::llround((c.duration > 0.0 ? c.duration : e->duration) * c.rate));
    plant_.reset(x0);
    signals::OperatorCommand enable, start;
    enable.kind = signals::CommandKind::enable;
    start.kind = signals::CommandKind::start;
    start.argument.assign(c.experiment);
    if (!supervisor_.handle(enable).accepted || !supervisor_.handle(start).accepted) throw std::logic_error("refused");
  }
  bool step(SampleRecord& r) {
    if (plant_.seq() >= steps_) return false;
    r.measured = plant_.measure();
    const auto sup = supervisor_.on_sample(r.measured);
    r.setpoint = sup.setpoint;
    r.supervisor = sup.telemetry;
    sent_.push_back(sup.setpoint);
    const signals::ServoSetpoint* use = &sent_.back();  // nothing for k or earlier: the newest
    for (const auto& s : sent_) {
      if (s.measured_seq <= r.measured.seq && (use->measured_seq > r.measured.seq || s.measured_seq >= use->measured_seq)) use = &s;
    }
    const auto servo = servo_.on_sample(r.measured, use);
    r.command = servo.command;
    r.servo = servo.telemetry;
    (void)plant_.apply(r.command);
    r.truth = plant_.truth();
    (void)plant_.advance();
    return true;
  }

 private:
  nodes::SimNode plant_;
  nodes::SupervisorNode supervisor_;
  nodes::ServoNode servo_;
  std::vector<signals::ServoSetpoint> sent_;  // every set-point so far
  std::uint64_t steps_ = 0;
};

LinkState experiment_x0(const char* name) { return link_state_of(experiment_by_name(name)->x0); }

TEST(ClosedLoop, TwoRunsAreBitIdentical) {
  for (nodes::PlantKind plant : {nodes::PlantKind::rigid3, nodes::PlantKind::tilt4}) {
    const nodes::SimulationConfig c = config("periodic", nodes::ControllerKind::vimfc, plant, 0.4);
    ClosedLoop a(c), b(c);
    SampleRecord ra, rb;
    std::size_t k = 0;
    while (a.step(ra)) {
      ASSERT_TRUE(b.step(rb));
      expect_same_bits(ra, rb, k++);
    }
    EXPECT_FALSE(b.step(rb));
    EXPECT_EQ(k, 800u);
  }
}

TEST(ClosedLoop, RunsTheDocumentedOrder) {
  for (nodes::ControllerKind controller : {nodes::ControllerKind::vimfc, nodes::ControllerKind::ideal}) {
    for (nodes::PlantKind plant : {nodes::PlantKind::rigid3, nodes::PlantKind::tilt4}) {
      const nodes::SimulationConfig c = config("periodic", controller, plant, 0.3);
      ClosedLoop loop(c);
      DocumentedLoop doc(c, experiment_x0("periodic"));
      SampleRecord a, b;
      std::size_t k = 0;
      while (loop.step(a)) {
        ASSERT_TRUE(doc.step(b));
        expect_same_bits(a, b, k++);
      }
      EXPECT_FALSE(doc.step(b));
    }
  }
}

TEST(ClosedLoop, SampleClockAndLength) {
  nodes::SimulationConfig c = config("constant", nodes::ControllerKind::vimfc, nodes::PlantKind::rigid3, 0.25);
  c.rate = 4000.0;
  ClosedLoop loop(c);
  EXPECT_EQ(loop.steps_total(), 1000u);
  EXPECT_EQ(loop.period(), 1.0 / 4000.0);
  SampleRecord r;
  std::uint64_t k = 0;
  while (loop.step(r)) {
    ASSERT_EQ(r.measured.seq, k);
    ASSERT_EQ(r.measured.t, static_cast<double>(k) * (1.0 / 4000.0)) << k;
    ASSERT_EQ(r.command.measured_seq, k);
    ASSERT_EQ(r.setpoint.measured_seq, k + 1) << "vimfc: the set-point sent with sample k is for k+1";
    ASSERT_EQ(r.truth.seq, k);
    ++k;
  }
  EXPECT_EQ(k, 1000u);
  EXPECT_FALSE(loop.step(r));  // stays over
  // ideal closes (3.11) on the measured outputs: the set-point of sample k comes from sample k.
  c.controller = nodes::ControllerKind::ideal;
  ClosedLoop same(c);
  for (k = 0; same.step(r); ++k) ASSERT_EQ(r.setpoint.measured_seq, k);
  EXPECT_EQ(k, 1000u);
  // The experiment's own length when no duration is given.
  const ClosedLoop full(config("constant", nodes::ControllerKind::vimfc, nodes::PlantKind::rigid3, 0.0));
  EXPECT_DOUBLE_EQ(full.duration(), constant_experiment().duration);
}

TEST(ClosedLoop, RejectsInvalidConfiguration) {
  EXPECT_THROW(ClosedLoop(config("spiral", nodes::ControllerKind::vimfc, nodes::PlantKind::rigid3, 1.0)), std::invalid_argument);
  nodes::SimulationConfig c = config("periodic", nodes::ControllerKind::vimfc, nodes::PlantKind::rigid3, 1.0);
  c.rate = 0.5;
  EXPECT_THROW(ClosedLoop{c}, std::invalid_argument);
  c = config("periodic", nodes::ControllerKind::vimfc, nodes::PlantKind::rigid3, -1.0);
  EXPECT_THROW(ClosedLoop{c}, std::invalid_argument);
  c = config("periodic", nodes::ControllerKind::vimfc, nodes::PlantKind::rigid3, 1.0);
  c.substeps = 0;
  EXPECT_THROW(ClosedLoop{c}, std::invalid_argument);
  c.substeps = 1;
  c.current_limit = std::nan("");
  EXPECT_THROW(ClosedLoop{c}, std::invalid_argument);
}

// Periodic experiment, ideal controller (IO law closed on the measured outputs, currents straight
// into the plant), rigid3 plant with Table 4.1 = the controller's model. The law linearises
// exactly, so after the transient (error poles at -50, i.e. gone in well under a second) r
// follows the circle r = R (sin wt, cos wt) to discretisation error: micrometres and below.
// The link: in the frame turning with the circle the pivot's centripetal acceleration R w^2
// acts on it like gravity pointing away from the centre, so the link turns with the circle (rate
// -w: the circle runs clockwise, r_x r_y' - r_y r_x' = -R^2 w < 0) and librates about that
// synchronous rotation at about sqrt(m3 l R w^2 / I) = 1.9 rad/s. Near theta' = -w the arctan
// friction is saturated (Coulomb, constant torque), so only the viscous c_v damps the libration:
// time constant I / c_v = 46 s. Hence the mean rate over a late window (60..80 s) is close to
// w = 2 pi 0.25 (a few %), and closer than over an earlier one (20..40 s), where the libration
// is about e^(40/46) = 2.4 times larger. The instantaneous rate is not a useful measure.
TEST(ClosedLoop, IdealPeriodicTracksTheCircleAndTheLinkTurnsWithIt) {
  const nodes::SimulationConfig c = config("periodic", nodes::ControllerKind::ideal, nodes::PlantKind::rigid3, 80.0);
  ClosedLoop loop(c);
  const double R = 0.2, w = 2 * kPi * 0.25;
  SampleRecord r;
  double max_radius_error = 0.0, max_tracking_error = 0.0, max_abs_current = 0.0;
  double theta_20 = 0, theta_40 = 0, theta_60 = 0, theta_end = 0, t_end = 0;
  while (loop.step(r)) {
    const double t = r.truth.t;
    const auto k = r.truth.seq;
    if (k == 40000) theta_20 = r.truth.theta;
    if (k == 80000) theta_40 = r.truth.theta;
    if (k == 120000) theta_60 = r.truth.theta;
    theta_end = r.truth.theta;
    t_end = t;
    ASSERT_EQ(r.supervisor.state, signals::SupervisorState::running) << "t " << t;
    max_abs_current = std::max({max_abs_current, std::abs(r.truth.i_x), std::abs(r.truth.i_y1)});
    if (t < 2.0) continue;
    // Against the circle itself (not the code's reference): on it, and in phase with it.
    max_radius_error = std::max(max_radius_error, std::abs(std::hypot(r.truth.r_x, r.truth.r_y) - R));
    max_tracking_error = std::max(max_tracking_error, std::hypot(r.truth.r_x - R * std::sin(w * t), r.truth.r_y - R * std::cos(w * t)));
  }
  ASSERT_NEAR(t_end, 80.0, 1e-3);
  EXPECT_LT(max_radius_error, 1e-6);
  EXPECT_LT(max_tracking_error, 1e-6);
  // The ideal controller has no amplifier limit: the transient's IO-law currents (about 81 A on
  // i_Y at t = 0, experiments.h) are applied as they are.
  EXPECT_GT(max_abs_current, 50.0);
  const double rate_early = (theta_40 - theta_20) / 20.0;
  const double rate_late = (theta_end - theta_60) / (t_end - 60.0);
  EXPECT_LT(rate_late, 0.0) << "the link turns with the (clockwise) circle";
  EXPECT_NEAR(std::abs(rate_late), w, 0.03 * w);
  EXPECT_LT(std::abs(std::abs(rate_late) - w), std::abs(std::abs(rate_early) - w));
}

/// (3.16) integrated independently with RK4: theta'' = -(c_v theta' + c_s (2/pi) atan(varphi theta')) / I.
Vec2 integrate_zero_dynamics(const Rigid3Params& p, Vec2 z, double duration, double h) {
  auto f = [&](const Vec2& s) {
    const double tau = p.friction.c_v * s(1) + p.friction.c_s * (2.0 / kPi) * std::atan(p.friction.varphi * s(1));
    return Vec2{s(1), -tau / p.I};
  };
  const int n = static_cast<int>(std::llround(duration / h));
  for (int i = 0; i < n; ++i) {
    const Vec2 k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
    z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return z;
}

struct ConstantRun {
  Vec2 z_after_move = Vec2::Zero();  // (theta, theta') at t = 1 s
  Vec2 z_end = Vec2::Zero();
  double t_end = 0.0;
  double peak_rate = 0.0;
  double max_output_error_after_move = 0.0;
  bool rate_nonincreasing = true;
  double theta_2s_before_end = 0.0;
};

ConstantRun run_constant(double theta0) {
  const nodes::SimulationConfig c = config("constant", nodes::ControllerKind::ideal, nodes::PlantKind::rigid3, 0.0);
  LinkState x0 = experiment_x0("constant");
  x0.q(2) = theta0;
  DocumentedLoop loop(c, x0);
  ConstantRun out;
  SampleRecord r;
  double last_abs_rate = 1e9;
  while (loop.step(r)) {
    const double t = r.truth.t;
    out.peak_rate = std::max(out.peak_rate, std::abs(r.truth.theta_dot));
    if (r.truth.seq == 2000) out.z_after_move = Vec2{r.truth.theta, r.truth.theta_dot};
    if (t >= 1.0) {
      // The move (0.2 m -> 0 on both outputs) ended at 0.55 s; the outputs stay at the target.
      out.max_output_error_after_move = std::max(out.max_output_error_after_move, std::hypot(r.truth.r_x, r.truth.r_y));
      if (std::abs(r.truth.theta_dot) > last_abs_rate + 1e-9) out.rate_nonincreasing = false;
      last_abs_rate = std::abs(r.truth.theta_dot);
    }
    if (r.truth.seq == 56000) out.theta_2s_before_end = r.truth.theta;  // t = 28 s
    out.z_end = Vec2{r.truth.theta, r.truth.theta_dot};
    out.t_end = t;
  }
  return out;
}

// Constant experiment, ideal controller, rigid3: the move sets the link spinning; afterwards the
// outputs rest at the target and the link follows the zero dynamics (3.16): friction brings
// theta' to zero (|theta'| never grows) and theta stays wherever it stopped. The run is checked
// against (3.16) integrated here from the state at t = 1 s, and two different initial link angles
// come to rest at different angles (a continuum of equilibria).
TEST(ClosedLoop, ConstantMoveLeavesTheLinkAtRestWhereItStopped) {
  const Rigid3Params p{};
  const ConstantRun a = run_constant(0.0);
  const ConstantRun b = run_constant(1.0);
  for (const ConstantRun* run : {&a, &b}) {
    EXPECT_GT(run->peak_rate, 1.0) << "the move sets the link spinning";
    EXPECT_LT(run->max_output_error_after_move, 1e-6);
    EXPECT_TRUE(run->rate_nonincreasing);
    EXPECT_LT(std::abs(run->z_end(1)), 1e-4) << "at rest";
    EXPECT_LT(std::abs(run->z_end(0) - run->theta_2s_before_end), 1e-3) << "and stays there";
    const Vec2 z = integrate_zero_dynamics(p, run->z_after_move, run->t_end - 1.0, 1e-4);
    EXPECT_NEAR(run->z_end(0), z(0), 1e-3);
    EXPECT_NEAR(run->z_end(1), z(1), 1e-4);
  }
  EXPECT_GT(std::abs(a.z_end(0) - b.z_end(0)), 0.05);
}

struct VimfcResult {
  double peak_servo_error = 0.0;
  double steady_servo_error = 0.0;   // max over t >= 2 s, all three axes
  double steady_tracking_error = 0.0;
  double peak_current = 0.0;
  bool always_running = true;
};

VimfcResult run_vimfc(const char* experiment, nodes::PlantKind plant, double duration) {
  ClosedLoop loop(config(experiment, nodes::ControllerKind::vimfc, plant, duration));
  VimfcResult out;
  SampleRecord r;
  while (loop.step(r)) {
    const double e = std::max({std::abs(r.servo.e_x), std::abs(r.servo.e_y1), std::abs(r.servo.e_y2)});
    out.peak_servo_error = std::max(out.peak_servo_error, e);
    out.peak_current = std::max({out.peak_current, std::abs(r.truth.i_x), std::abs(r.truth.i_y1), std::abs(r.truth.i_y2)});
    if (r.supervisor.state != signals::SupervisorState::running) out.always_running = false;
    if (r.truth.t >= 2.0) {
      out.steady_servo_error = std::max(out.steady_servo_error, e);
      out.steady_tracking_error =
          std::max(out.steady_tracking_error, std::hypot(r.supervisor.e_r_x, r.supervisor.e_r_y));
    }
  }
  return out;
}

// vimfc: high-level law around the virtual model, servo loops (30 Hz crossover, PI lead/lag,
// 5 A limit) on the real axes with the IO-law currents as feed-forward.
// Bounds after the transient (t >= 2 s; the periodic start saturates the amplifiers for about
// 0.1 s and the servos have recovered by about 1.5 s):
//   rigid3 plant = the controller's model: the feed-forward is exact, the servo only corrects
//     discretisation effects: below 1 um.
//   tilt4 plant (Table B.2 masses): on the circle (|r''| = R w^2 = 0.49 m/s^2) each Y motor moves
//     (m_Y1 + m_Y2 + m_X + m_p + m_b) / 2 = 29.7 kg but the feed-forward assumes m_x = 16.3 kg:
//     13.4 kg * 0.49 m/s^2 = 6.6 N = 0.09 A that the servo must supply. At 0.25 Hz the PI lead/lag
//     has |C| ~ K wi / w with K ~ 0.33 m wc^2 / k_m ~ 2600 A/m, wi = wc/10 = 19 rad/s, w = 1.57
//     rad/s: ~3e4 A/m, so the error is ~3 um. Bound: 10 um (3x). After the constant move the rig
//     stands still and the integral removes the error: below 1 um too.
// Whole run: the servo error never exceeds 0.2 m (the rig starts 0.165 m from the circle's
// start and the virtual model converges to the reference, so it cannot lead the rig by more),
// no current beyond the 5 A limit, and the supervisor never leaves running (no travel fault).
TEST(ClosedLoop, VimfcTracksBothExperimentsOnBothPlantsWithBoundedServoError) {
  struct Case {
    const char* experiment;
    nodes::PlantKind plant;
    double duration;  // periodic: one full circle after the transient; constant: move + rest
    double steady_bound;
  };
  const Case cases[] = {
      {"periodic", nodes::PlantKind::rigid3, 6.0, 1e-6},
      {"periodic", nodes::PlantKind::tilt4, 6.0, 10e-6},
      {"constant", nodes::PlantKind::rigid3, 3.0, 1e-6},
      {"constant", nodes::PlantKind::tilt4, 3.0, 1e-6},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(std::string(k.experiment) + (k.plant == nodes::PlantKind::tilt4 ? " tilt4" : " rigid3"));
    const VimfcResult r = run_vimfc(k.experiment, k.plant, k.duration);
    EXPECT_TRUE(r.always_running);
    EXPECT_LE(r.peak_current, 5.0);
    EXPECT_LT(r.peak_servo_error, 0.2);
    EXPECT_LT(r.steady_servo_error, k.steady_bound);
    EXPECT_LT(r.steady_tracking_error, k.steady_bound);
  }
}

}  // namespace
}  // namespace hdrive::sim
