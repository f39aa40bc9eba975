// SupervisorNode: every transition of the state machine in supervisor_node.h, refusals with
// reasons, faults, the hold latch and the bumpless start.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hdrive/control/experiments.h"
#include "hdrive/control/io_linearizing_law.h"
#include "hdrive/control/outer_loop.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/nodes/supervisor_node.h"

namespace hdrive::nodes {
namespace {

using signals::CommandKind;
using signals::SupervisorState;

constexpr double kPeriod = 5e-4;

signals::OperatorCommand cmd(CommandKind kind, const std::string& argument = "", std::uint64_t id = 7) {
  signals::OperatorCommand c;
  c.command_id = id;
  c.client_id = 42;
  c.kind = kind;
  c.argument.assign(argument);
  return c;
}

/// Measured sample k of a rig standing at link position (r_x, r_y, theta) with link rates q_dot.
signals::MeasuredState sample(std::uint64_t k, const Vec3& q, const Vec3& q_dot = Vec3::Zero()) {
  const MachinePosition p = machine_from_link(MachineGeometry{}, q);
  signals::MeasuredState m;
  m.seq = k;
  m.t = static_cast<double>(k) * kPeriod;
  m.source = signals::PlantSource::sim;
  m.x = p.x;
  m.y1 = p.y1;
  m.y2 = p.y2;
  m.theta = p.theta;
  // Velocities: r_x' -> Y1' = Y2', r_y' -> -X' (machine_coordinates.h).
  m.x_dot = -q_dot(1);
  m.y1_dot = m.y2_dot = q_dot(0);
  m.theta_dot = q_dot(2);
  return m;
}

class Supervisor : public ::testing::Test {
 protected:
  SupervisorNodeConfig config() const {
    SupervisorNodeConfig c;
    c.controller.sample_period = kPeriod;
    return c;
  }
  SupervisorNode node{config()};
  std::uint64_t k = 0;
  Vec3 q{0.05, -0.02, 0.3};

  SupervisorNodeOutput step() { return node.on_sample(sample(k++, q)); }
  signals::CommandAck send(CommandKind kind, const std::string& arg = "") { return node.handle(cmd(kind, arg)); }
  void to_hold() {
    ASSERT_TRUE(send(CommandKind::enable).accepted);
    (void)step();
  }
  void to_running() {
    to_hold();
    ASSERT_TRUE(send(CommandKind::start, "periodic").accepted);
    (void)step();
  }
  void to_fault() {
    (void)send(CommandKind::estop);
    ASSERT_EQ(node.state(), SupervisorState::fault);
  }
};

void expect_disabled(const SupervisorNodeOutput& out) {
  EXPECT_FALSE(out.setpoint.enable);
  EXPECT_FALSE(out.setpoint.valid);
  EXPECT_EQ(out.setpoint.x_i_ff, 0.0);
  EXPECT_EQ(out.setpoint.y1_i_ff, 0.0);
  EXPECT_EQ(out.setpoint.y2_i_ff, 0.0);
}

void expect_refused(const signals::CommandAck& ack, SupervisorState state, const std::string& must_contain) {
  EXPECT_FALSE(ack.accepted);
  EXPECT_EQ(ack.state, state);
  const std::string reason(ack.reason.view());
  EXPECT_NE(reason.find("refused"), std::string::npos) << reason;
  EXPECT_NE(reason.find(signals::name_of(state)), std::string::npos) << "reason names the state: " << reason;
  EXPECT_NE(reason.find(must_contain), std::string::npos) << reason;
}

TEST_F(Supervisor, StartsIdleWithAmplifiersDisabled) {
  EXPECT_EQ(node.state(), SupervisorState::idle);
  for (int i = 0; i < 3; ++i) {
    const auto out = step();
    expect_disabled(out);
    EXPECT_EQ(out.telemetry.state, SupervisorState::idle);
  }
}

TEST_F(Supervisor, AckEchoesIdsAndReportsTheNewState) {
  const auto ack = node.handle(cmd(CommandKind::enable, "", 1234));
  EXPECT_TRUE(ack.accepted);
  EXPECT_EQ(ack.command_id, 1234u);
  EXPECT_EQ(ack.client_id, 42u);
  EXPECT_EQ(ack.state, SupervisorState::hold);
  const auto refused = node.handle(cmd(CommandKind::reset, "", 99));
  EXPECT_EQ(refused.command_id, 99u);
  EXPECT_EQ(refused.client_id, 42u);
}

TEST_F(Supervisor, EnableLatchesTheMeasuredPositionAsHold) {
  (void)step();
  ASSERT_TRUE(send(CommandKind::enable).accepted);
  EXPECT_EQ(node.state(), SupervisorState::hold);
  const MachinePosition p = machine_from_link(MachineGeometry{}, q);
  const auto first = step();
  EXPECT_TRUE(first.setpoint.enable);
  EXPECT_TRUE(first.setpoint.valid);
  EXPECT_EQ(first.setpoint.x_pos, p.x);
  EXPECT_EQ(first.setpoint.y1_pos, p.y1);
  EXPECT_EQ(first.setpoint.y2_pos, p.y2);
  EXPECT_EQ(first.setpoint.x_i_ff, 0.0);
  EXPECT_EQ(first.setpoint.y1_i_ff, 0.0);
  EXPECT_EQ(first.telemetry.state, SupervisorState::hold);
  // The rig drifts: the hold set-point stays where it was latched.
  q += Vec3{0.01, 0.02, 0.1};
  const auto later = step();
  EXPECT_EQ(later.setpoint.x_pos, p.x);
  EXPECT_EQ(later.setpoint.y1_pos, p.y1);
  EXPECT_EQ(later.setpoint.y2_pos, p.y2);
  EXPECT_NEAR(later.telemetry.e_r_x, 0.01, 1e-12);
  EXPECT_NEAR(later.telemetry.e_r_y, 0.02, 1e-12);
}

TEST_F(Supervisor, EnableRefusedWhenAlreadyEnabled) {
  to_hold();
  expect_refused(send(CommandKind::enable), SupervisorState::hold, "already enabled");
  EXPECT_EQ(node.state(), SupervisorState::hold);
  ASSERT_TRUE(send(CommandKind::start, "constant").accepted);
  expect_refused(send(CommandKind::enable), SupervisorState::running, "already enabled");
  EXPECT_EQ(node.state(), SupervisorState::running);
}

TEST_F(Supervisor, StartRefusedFromIdleAndWhileRunning) {
  expect_refused(send(CommandKind::start, "periodic"), SupervisorState::idle, "hold");
  EXPECT_EQ(node.state(), SupervisorState::idle);
  expect_disabled(step());
  to_running();
  expect_refused(send(CommandKind::start, "constant"), SupervisorState::running, "hold");
  ASSERT_TRUE(node.experiment().has_value());
  EXPECT_EQ(node.experiment()->name, "periodic");
}

TEST_F(Supervisor, UnknownExperimentRefusedAndNothingChanges) {
  to_hold();
  const auto before = step();
  expect_refused(send(CommandKind::start, "spiral"), SupervisorState::hold, "unknown experiment 'spiral'");
  EXPECT_EQ(node.state(), SupervisorState::hold);
  EXPECT_FALSE(node.experiment().has_value());
  const auto after = step();
  EXPECT_EQ(after.setpoint.x_pos, before.setpoint.x_pos);
  EXPECT_EQ(after.setpoint.y1_pos, before.setpoint.y1_pos);
}

TEST_F(Supervisor, StartIsBumpless) {
  // Start from the periodic experiment's initial state with the link spinning. Two-hop timing
  // (virtual_model feedback): the start sample k0 keeps the hold set-point sent with k0-1; the
  // set-point sent with k0 is for k0+1: the virtual model seeded at the measured position and
  // velocity of k0 (not the circle's start (0, 0.2)), one period on under nu_0 of (3.11).
  const Experiment e = periodic_experiment();
  q = e.x0.head<3>();
  const Vec3 q_dot{0.03, -0.02, 1.5};
  ASSERT_TRUE(send(CommandKind::enable).accepted);
  const auto hold = node.on_sample(sample(k++, q, q_dot));
  ASSERT_TRUE(send(CommandKind::start, "periodic").accepted);
  EXPECT_EQ(node.state(), SupervisorState::running);
  const auto m = sample(k++, q, q_dot);
  const auto out = node.on_sample(m);
  EXPECT_EQ(out.telemetry.state, SupervisorState::running);
  EXPECT_TRUE(out.setpoint.enable);
  EXPECT_TRUE(out.setpoint.valid);
  EXPECT_EQ(out.setpoint.measured_seq, m.seq + 1);
  EXPECT_EQ(out.setpoint.t, m.t);
  const TrajectorySample ref0 = e.reference->sample(0.0);
  const Vec2 nu0 = outer_loop_acceleration(OuterLoopGains{}, q.head<2>(), q_dot.head<2>(), ref0);
  const Vec2 r1 = q.head<2>() + kPeriod * q_dot.head<2>() + 0.5 * kPeriod * kPeriod * nu0;
  const Vec2 v1 = q_dot.head<2>() + kPeriod * nu0;
  const MachinePosition p1 = machine_from_link(MachineGeometry{}, Vec3{r1(0), r1(1), q(2)});
  EXPECT_NEAR(out.setpoint.x_pos, p1.x, 1e-15);
  EXPECT_NEAR(out.setpoint.y1_pos, p1.y1, 1e-15);
  EXPECT_NEAR(out.setpoint.y2_pos, p1.y2, 1e-15);
  EXPECT_NEAR(out.setpoint.x_vel, -v1(1), 1e-14);
  EXPECT_NEAR(out.setpoint.y1_vel, v1(0), 1e-14);
  // Its reference is the experiment's at t_{k0+1}: experiment time T, whatever the clock says.
  const TrajectorySample ref1 = e.reference->sample(kPeriod);
  const Vec2 nu1 = outer_loop_acceleration(OuterLoopGains{}, r1, v1, ref1);
  EXPECT_NEAR(out.setpoint.y1_acc, nu1(0), 1e-9);
  EXPECT_NEAR(out.setpoint.x_acc, -nu1(1), 1e-9);
  // The start sample is answered with the hold set-point (the measured position, no currents);
  // its row reports the experiment's start as the model has it: reference and nu at time 0.
  EXPECT_EQ(hold.setpoint.x_pos, m.x);
  EXPECT_EQ(hold.setpoint.y1_i_ff, 0.0);
  EXPECT_EQ(out.telemetry.r_x_ref, ref0.position(0));
  EXPECT_EQ(out.telemetry.r_y_ref, ref0.position(1));
  EXPECT_NEAR(out.telemetry.e_r_x, q(0) - ref0.position(0), 1e-15);
  EXPECT_NEAR(out.telemetry.nu_x, nu0(0), 1e-9);
  EXPECT_NEAR(out.telemetry.r_x_virtual, q(0), 1e-15);
  EXPECT_EQ(out.telemetry.i_y_ff, 0.0);
  EXPECT_EQ(out.telemetry.measured_seq, m.seq);
  // The next row: the reference at experiment time T and the model where the set-point put it.
  const auto next = node.on_sample(sample(k++, q, q_dot));
  EXPECT_EQ(next.telemetry.r_x_ref, ref1.position(0));
  EXPECT_EQ(next.telemetry.r_y_ref, ref1.position(1));
  EXPECT_NEAR(next.telemetry.r_x_virtual, r1(0), 1e-15);
  EXPECT_NEAR(next.telemetry.e_r_x, q(0) - ref1.position(0), 1e-15);
  EXPECT_NEAR(next.telemetry.nu_x, nu1(0), 1e-9);
  // Ten samples after the start the row's reference has advanced by ten periods.
  SupervisorNodeOutput later;
  for (int i = 0; i < 9; ++i) later = node.on_sample(sample(k++, q, q_dot));
  const TrajectorySample ref10 = e.reference->sample(10 * kPeriod);
  EXPECT_NEAR(later.telemetry.r_x_ref, ref10.position(0), 1e-12);
  EXPECT_NEAR(later.telemetry.r_y_ref, ref10.position(1), 1e-12);
}

TEST_F(Supervisor, MeasuredFeedbackKeepsTheSameSampleTiming) {
  // measured feedback needs r, r' of the sample itself: set-point k from sample k (three hops),
  // the first running set-point is the measured position and velocity, reference at time 0.
  SupervisorNodeConfig c = config();
  c.controller.feedback = FeedbackSource::measured;
  SupervisorNode n(c);
  const Experiment e = periodic_experiment();
  q = e.x0.head<3>();
  const Vec3 q_dot{0.03, -0.02, 1.5};
  ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
  const auto hold = n.on_sample(sample(k++, q, q_dot));
  EXPECT_EQ(hold.setpoint.measured_seq, k - 1);
  ASSERT_TRUE(n.handle(cmd(CommandKind::start, "periodic")).accepted);
  const auto m = sample(k++, q, q_dot);
  const auto out = n.on_sample(m);
  EXPECT_EQ(out.setpoint.measured_seq, m.seq);
  EXPECT_NEAR(out.setpoint.x_pos, m.x, 1e-15);
  EXPECT_NEAR(out.setpoint.y1_pos, m.y1, 1e-15);
  EXPECT_NEAR(out.setpoint.x_vel, m.x_dot, 1e-15);
  EXPECT_NEAR(out.setpoint.y1_vel, m.y1_dot, 1e-15);
  const TrajectorySample ref = e.reference->sample(0.0);
  EXPECT_EQ(out.telemetry.r_x_ref, ref.position(0));
  EXPECT_NEAR(out.telemetry.e_r_x, q(0) - ref.position(0), 1e-15);
  // The feed-forward is the IO law at the measured state of the same sample.
  Rigid3State x;
  x << q, q_dot;
  const Vec2 u = io_linearizing_currents(c.controller.model, x, Vec2{out.telemetry.nu_x, out.telemetry.nu_y});
  EXPECT_NEAR(out.setpoint.y1_i_ff, u(0), 1e-9 * std::abs(u(0)));
  EXPECT_NEAR(out.setpoint.x_i_ff, u(1), 1e-9 * std::abs(u(1)));
}

TEST_F(Supervisor, TwoHopFeedForwardIsTheIoLawAtTheLinkStateOneSampleOn) {
  to_running();
  const Vec3 q_dot{0.1, -0.05, 2.0};
  const auto m = sample(k++, q, q_dot);
  const auto out = node.on_sample(m);
  Rigid3State x;
  x << q, q_dot;
  const Vec2 nu{out.setpoint.y1_acc, -out.setpoint.x_acc};
  const Vec2 u = io_linearizing_currents(config().controller.model, next_sample_link_state(x, kPeriod), nu);
  const Vec2 u_now = io_linearizing_currents(config().controller.model, x, nu);
  ASSERT_GT((u - u_now).norm(), 1e-6) << "the two link states give distinguishable currents";
  EXPECT_NEAR(out.setpoint.y1_i_ff, u(0), 1e-9 * std::abs(u(0)));
  EXPECT_EQ(out.setpoint.y2_i_ff, out.setpoint.y1_i_ff);
  EXPECT_NEAR(out.setpoint.x_i_ff, u(1), 1e-9 * std::abs(u(1)));
  // The next row reports the same set-point's currents, and its nu.
  const auto next = node.on_sample(sample(k++, q, q_dot));
  EXPECT_EQ(next.telemetry.i_y_ff, out.setpoint.y1_i_ff);
  EXPECT_EQ(next.telemetry.i_x_ff, out.setpoint.x_i_ff);
  EXPECT_EQ(next.telemetry.nu_x, nu(0));
}

TEST_F(Supervisor, TwoHopStateChangesReachTheSetpointForTheNextSample) {
  // Every set-point names the sample after the one it was computed from, in every state.
  for (int i = 0; i < 2; ++i) {
    const auto idle = step();
    EXPECT_EQ(idle.setpoint.measured_seq, k);
  }
  to_running();
  const auto running = step();
  EXPECT_EQ(running.setpoint.measured_seq, k);
  EXPECT_TRUE(running.setpoint.enable);
  // A fault at sample k disables the set-point for k+1; sample k's own (sent with k-1) enabled.
  const auto fault = node.on_sample(sample(k++, Vec3{1.0, 0.0, 0.0}));
  EXPECT_EQ(node.state(), SupervisorState::fault);
  EXPECT_EQ(fault.setpoint.measured_seq, k);
  expect_disabled(fault);
  EXPECT_EQ(fault.telemetry.state, SupervisorState::fault);
  EXPECT_NE(fault.telemetry.r_x_ref, 0.0) << "the row describes the set-point sample k is answered with";
  // A non-finite sample: the disabling set-point is for the sample after it too.
  signals::MeasuredState bad = sample(k++, q);
  bad.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(node.on_sample(bad).setpoint.measured_seq, bad.seq + 1);
}

TEST_F(Supervisor, TwoHopMissingSampleDisablesTheSampleAfterTheLastOne) {
  // The set-point sent with the last sample seen (seq L) is for L+1; the disable after the
  // timeout is stamped L+1 too, so the servo's ring takes it instead (later arrival on a tie).
  to_running();
  const auto last = step();
  const auto missing = node.on_missing_sample();
  EXPECT_EQ(missing.setpoint.measured_seq, last.setpoint.measured_seq);
  EXPECT_EQ(missing.telemetry.measured_seq, last.telemetry.measured_seq);
  EXPECT_EQ(missing.setpoint.t, last.setpoint.t);
  expect_disabled(missing);
}

TEST_F(Supervisor, StopAndHoldFromRunningLatchTheMeasuredPosition) {
  for (CommandKind kind : {CommandKind::stop, CommandKind::hold}) {
    SupervisorNode n(config());
    ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
    (void)n.on_sample(sample(k++, q));
    ASSERT_TRUE(n.handle(cmd(CommandKind::start, "constant")).accepted);
    (void)n.on_sample(sample(k++, q));
    const auto ack = n.handle(cmd(kind));
    EXPECT_TRUE(ack.accepted) << signals::name_of(kind);
    EXPECT_EQ(n.state(), SupervisorState::hold);
    EXPECT_FALSE(n.experiment().has_value());
    const Vec3 moved = q + Vec3{-0.01, 0.01, 0.0};
    const auto out = n.on_sample(sample(k++, moved));
    const MachinePosition p = machine_from_link(MachineGeometry{}, moved);
    EXPECT_EQ(out.setpoint.x_pos, p.x);
    EXPECT_EQ(out.setpoint.y1_pos, p.y1);
    EXPECT_EQ(out.setpoint.x_i_ff, 0.0);
    EXPECT_EQ(out.telemetry.state, SupervisorState::hold);
  }
}

TEST_F(Supervisor, HoldAndStopRefusedWhenNotEnabled) {
  expect_refused(send(CommandKind::hold), SupervisorState::idle, "enable");
  expect_refused(send(CommandKind::stop), SupervisorState::idle, "enable");
  to_fault();
  expect_refused(send(CommandKind::hold), SupervisorState::fault, "enable");
  expect_refused(send(CommandKind::stop), SupervisorState::fault, "enable");
}

TEST_F(Supervisor, ExperimentEndGoesToHoldAtTheMeasuredPosition) {
  SupervisorNodeConfig c = config();
  c.experiment_duration = 20 * kPeriod;
  SupervisorNode n(c);
  ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
  (void)n.on_sample(sample(k++, q));
  ASSERT_TRUE(n.handle(cmd(CommandKind::start, "periodic")).accepted);
  ASSERT_DOUBLE_EQ(n.experiment()->duration, 20 * kPeriod);
  const std::uint64_t k_start = k;
  for (;;) {
    const auto m = sample(k, q);
    const auto out = n.on_sample(m);
    const double te = m.t - static_cast<double>(k_start) * kPeriod;
    ++k;
    if (te <= c.experiment_duration - 1e-9) {
      ASSERT_EQ(out.telemetry.state, SupervisorState::running) << "te " << te;
      continue;
    }
    if (out.telemetry.state == SupervisorState::running) {
      // te within rounding of the duration: the boundary sample may still run.
      ASSERT_LT(te, c.experiment_duration + 1e-9);
      continue;
    }
    EXPECT_EQ(out.telemetry.state, SupervisorState::hold);
    EXPECT_EQ(n.state(), SupervisorState::hold);
    EXPECT_FALSE(n.experiment().has_value());
    // The hold set-point is latched at the sample the experiment ended on.
    EXPECT_TRUE(out.setpoint.valid);
    EXPECT_EQ(out.setpoint.x_pos, m.x);
    EXPECT_EQ(out.setpoint.y1_pos, m.y1);
    EXPECT_EQ(out.setpoint.y2_pos, m.y2);
    EXPECT_EQ(out.setpoint.y1_i_ff, 0.0);
    break;
  }
  // A new experiment can be started from there.
  EXPECT_TRUE(n.handle(cmd(CommandKind::start, "periodic")).accepted);
}

TEST_F(Supervisor, DisableFromHoldAndRunningGoesIdle) {
  to_hold();
  EXPECT_TRUE(send(CommandKind::disable).accepted);
  EXPECT_EQ(node.state(), SupervisorState::idle);
  expect_disabled(step());
  to_running();
  EXPECT_TRUE(send(CommandKind::disable).accepted);
  EXPECT_EQ(node.state(), SupervisorState::idle);
  EXPECT_FALSE(node.experiment().has_value());
  expect_disabled(step());
  // Re-enabling latches a fresh hold position, not the old one.
  q += Vec3{0.02, 0.0, 0.0};
  ASSERT_TRUE(send(CommandKind::enable).accepted);
  const auto out = step();
  EXPECT_EQ(out.setpoint.y1_pos, machine_from_link(MachineGeometry{}, q).y1);
}

TEST_F(Supervisor, EstopFromEveryStateFaults) {
  for (int from = 0; from < 3; ++from) {
    SupervisorNode n(config());
    if (from >= 1) {
      ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
      (void)n.on_sample(sample(k++, q));
    }
    if (from == 2) {
      ASSERT_TRUE(n.handle(cmd(CommandKind::start, "periodic")).accepted);
    }
    const auto ack = n.handle(cmd(CommandKind::estop));
    EXPECT_TRUE(ack.accepted);
    EXPECT_EQ(ack.state, SupervisorState::fault);
    EXPECT_EQ(n.state(), SupervisorState::fault);
    EXPECT_FALSE(n.fault_reason().empty());
    expect_disabled(n.on_sample(sample(k++, q)));
  }
}

TEST_F(Supervisor, FaultRefusesEverythingButResetAndEstop) {
  to_running();
  to_fault();
  expect_refused(send(CommandKind::enable), SupervisorState::fault, "reset");
  expect_refused(send(CommandKind::disable), SupervisorState::fault, "reset");
  expect_refused(send(CommandKind::start, "periodic"), SupervisorState::fault, "hold");
  EXPECT_EQ(node.state(), SupervisorState::fault);
  for (int i = 0; i < 3; ++i) {
    const auto out = step();
    expect_disabled(out);
    EXPECT_EQ(out.telemetry.state, SupervisorState::fault);
  }
  EXPECT_TRUE(send(CommandKind::estop).accepted);  // stays in fault
  EXPECT_EQ(node.state(), SupervisorState::fault);
  const auto ack = send(CommandKind::reset);
  EXPECT_TRUE(ack.accepted);
  EXPECT_EQ(ack.state, SupervisorState::idle);
  EXPECT_EQ(node.state(), SupervisorState::idle);
  EXPECT_TRUE(node.fault_reason().empty());
  expect_disabled(step());
  EXPECT_TRUE(send(CommandKind::enable).accepted);
}

TEST_F(Supervisor, EnableInFaultNamesTheLatchedFault) {
  to_hold();
  (void)node.on_missing_sample();
  ASSERT_EQ(node.state(), SupervisorState::fault);
  const auto ack = send(CommandKind::enable);
  expect_refused(ack, SupervisorState::fault, "reset");
  EXPECT_NE(std::string(ack.reason.view()).find(node.fault_reason()), std::string::npos)
      << ack.reason.view() << " vs " << node.fault_reason();
}

TEST_F(Supervisor, ResetRefusedWhenNotFaulted) {
  expect_refused(send(CommandKind::reset), SupervisorState::idle, "no fault");
  to_hold();
  expect_refused(send(CommandKind::reset), SupervisorState::hold, "no fault");
  ASSERT_TRUE(send(CommandKind::start, "periodic").accepted);
  expect_refused(send(CommandKind::reset), SupervisorState::running, "no fault");
  EXPECT_EQ(node.state(), SupervisorState::running);
}

TEST_F(Supervisor, PlantSwapOnlyWhenIdle) {
  to_hold();
  expect_refused(send(CommandKind::select_plant, "hardware"), SupervisorState::hold, "disable first");
  ASSERT_TRUE(send(CommandKind::start, "periodic").accepted);
  expect_refused(send(CommandKind::select_plant, "hardware"), SupervisorState::running, "experiment is running");
  ASSERT_TRUE(send(CommandKind::disable).accepted);
  EXPECT_TRUE(send(CommandKind::select_plant, "hardware").accepted);
}

TEST_F(Supervisor, UnknownPlantsAndUnknownKindsAreRefused) {
  expect_refused(send(CommandKind::select_plant, "tilt4"), SupervisorState::idle, "unknown plant source");
  signals::OperatorCommand bogus = cmd(CommandKind::enable);
  bogus.kind = static_cast<CommandKind>(99);
  const auto ack = node.handle(bogus);
  EXPECT_FALSE(ack.accepted);
  EXPECT_NE(std::string(ack.reason.view()).find("99"), std::string::npos) << ack.reason.view();
  EXPECT_EQ(node.state(), SupervisorState::idle);
  EXPECT_STREQ(signals::name_of(static_cast<CommandKind>(99)), "unknown");
}

TEST_F(Supervisor, NonFiniteSampleFaultsOnlyWhileEnabled) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  for (int field = 0; field < 9; ++field) {
    for (double b : bad) {
      for (int enabled = 0; enabled < 2; ++enabled) {
        SupervisorNode n(config());
        if (enabled) {
          ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
          (void)n.on_sample(sample(k++, q));
        }
        signals::MeasuredState m = sample(k++, q);
        double* fields[] = {&m.t, &m.x, &m.y1, &m.y2, &m.theta, &m.x_dot, &m.y1_dot, &m.y2_dot, &m.theta_dot};
        *fields[field] = b;
        const auto out = n.on_sample(m);
        expect_disabled(out);
        EXPECT_EQ(n.state(), enabled ? SupervisorState::fault : SupervisorState::idle) << "field " << field;
        if (enabled) {
          EXPECT_NE(n.fault_reason().find("non-finite"), std::string::npos) << n.fault_reason();
        }
      }
    }
  }
}

TEST_F(Supervisor, OutOfTravelSampleFaultsWhileEnabled) {
  const double limit = config().travel_limit;
  const Vec3 outside[] = {{limit * 1.001, 0, 0}, {-limit * 1.001, 0, 0}, {0, limit * 1.001, 0}, {0, -limit * 1.001, 0}};
  for (const Vec3& p : outside) {
    SupervisorNode running(config());
    ASSERT_TRUE(running.handle(cmd(CommandKind::enable)).accepted);
    (void)running.on_sample(sample(k++, Vec3::Zero()));
    ASSERT_TRUE(running.handle(cmd(CommandKind::start, "periodic")).accepted);
    (void)running.on_sample(sample(k++, Vec3::Zero()));
    const auto out = running.on_sample(sample(k++, p));
    EXPECT_EQ(running.state(), SupervisorState::fault);
    EXPECT_NE(running.fault_reason().find("travel"), std::string::npos);
    expect_disabled(out);

    SupervisorNode idle(config());
    expect_disabled(idle.on_sample(sample(k++, p)));
    EXPECT_EQ(idle.state(), SupervisorState::idle);
  }
  // Just inside the limit is fine.
  SupervisorNode n(config());
  ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
  const auto out = n.on_sample(sample(k++, Vec3{limit * 0.999, -limit * 0.999, 0}));
  EXPECT_EQ(n.state(), SupervisorState::hold);
  EXPECT_TRUE(out.setpoint.enable);
}

TEST_F(Supervisor, MissingSampleFaultsWhileEnabled) {
  const auto idle_out = node.on_missing_sample();
  EXPECT_EQ(node.state(), SupervisorState::idle);  // nothing energised: nothing to protect
  expect_disabled(idle_out);
  to_running();
  const auto out = node.on_missing_sample();
  EXPECT_EQ(node.state(), SupervisorState::fault);
  EXPECT_EQ(out.telemetry.state, SupervisorState::fault);
  EXPECT_FALSE(node.fault_reason().empty());
  expect_disabled(out);
  // A sample arriving again does not clear the fault by itself.
  expect_disabled(step());
  EXPECT_EQ(node.state(), SupervisorState::fault);
}

TEST_F(Supervisor, CycleCountersAdvanceOnEverySample) {
  const auto a = step();
  const auto b = node.on_missing_sample();
  const auto c = step();
  EXPECT_EQ(b.setpoint.seq, a.setpoint.seq + 1);
  EXPECT_EQ(c.setpoint.seq, b.setpoint.seq + 1);
  EXPECT_EQ(c.telemetry.seq, c.setpoint.seq);
}

TEST(SupervisorNames, EveryKindAndStateHasAName) {
  for (int kind = 0; kind <= static_cast<int>(CommandKind::select_plant); ++kind) {
    EXPECT_STRNE(signals::name_of(static_cast<CommandKind>(kind)), "unknown") << kind;
  }
  for (int s = 0; s <= static_cast<int>(SupervisorState::fault); ++s) {
    EXPECT_STRNE(signals::name_of(static_cast<SupervisorState>(s)), "unknown") << s;
  }
}

}  // namespace
}  // namespace hdrive::nodes

namespace hdrive::nodes {
namespace {

TEST_F(Supervisor, TheSimulatorsEndStopFaultsWhileEnabledItsWatchdogDoesNot) {
  to_hold();
  signals::MeasuredState m = sample(k++, q);
  m.flags |= signals::flags::watchdog;  // a stalled servo for a few samples: not latched
  (void)node.on_sample(m);
  EXPECT_EQ(node.state(), SupervisorState::hold);
  m = sample(k++, q);
  m.flags |= signals::flags::limit_switch;
  expect_disabled(node.on_sample(m));
  EXPECT_EQ(node.state(), SupervisorState::fault);
  EXPECT_NE(node.fault_reason().find("end stop"), std::string::npos) << node.fault_reason();
}

TEST_F(Supervisor, AForeignCommandTripOfThePlantSourceFaultsWhileEnabled) {
  // Idle: the flag is reported, nothing to fault (the amplifiers are off anyway).
  signals::MeasuredState m = sample(k++, q);
  m.flags |= signals::flags::foreign_command;
  (void)node.on_sample(m);
  EXPECT_EQ(node.state(), SupervisorState::idle);
  for (const auto source : {signals::PlantSource::sim, signals::PlantSource::hardware}) {
    SupervisorNode n(config());
    if (source == signals::PlantSource::hardware) {
      ASSERT_TRUE(n.handle(cmd(CommandKind::select_plant, "hardware")).accepted);
    }
    signals::MeasuredState first = sample(k++, q);
    first.source = source;
    (void)n.on_sample(first);
    ASSERT_TRUE(n.handle(cmd(CommandKind::enable)).accepted);
    first = sample(k++, q);
    first.source = source;
    (void)n.on_sample(first);
    m = sample(k++, q);
    m.source = source;
    m.flags |= signals::flags::foreign_command;
    expect_disabled(n.on_sample(m));
    EXPECT_EQ(n.state(), SupervisorState::fault);
    EXPECT_NE(n.fault_reason().find("foreign writer"), std::string::npos) << n.fault_reason();
  }
}

}  // namespace
}  // namespace hdrive::nodes

namespace hdrive::nodes {
namespace {

tuning::Context supervisor_context(bool running) {
  tuning::Context c;
  c.running = running;
  return c;
}

SupervisorTuning prepared(const SupervisorNode& node, std::vector<tuning::NamedValue> request, bool running) {
  SupervisorTuning t;
  const tuning::Verdict v = prepare_supervisor_tuning(node.param_table(), node.params(), request, supervisor_context(running), t);
  EXPECT_TRUE(v.ok()) << v.message();
  return t;
}

TEST_F(Supervisor, GainsChangeLiveFromTheNextSample) {
  to_running();
  const SupervisorTuning t = prepared(node, {{"k0", 60.0}, {"k1", 900.0}}, true);
  const tuning::Applied a = node.apply(t, k, 0.0);
  EXPECT_EQ(a.rule, tuning::Rule::ok);
  EXPECT_EQ(node.params()[tuning::supervisor_param::k0], 60.0);
  EXPECT_EQ(node.params()[tuning::supervisor_param::k1], 900.0);
  EXPECT_EQ(node.state(), SupervisorState::running);
}

TEST_F(Supervisor, IdleOnlyChangeTakenWhileRunningIsRefusedAtTheBoundaryAndChangesNothing) {
  // Validated while in hold (not running), taken after the start.
  to_hold();
  const SupervisorTuning t = prepared(node, {{"circle_radius", 0.1}, {"k0", 80.0}}, false);
  ASSERT_TRUE(send(CommandKind::start, "periodic").accepted);
  (void)step();
  const tuning::ParamValues before = node.params();
  const tuning::Applied a = node.apply(t, k, 0.0);
  EXPECT_EQ(a.rule, tuning::Rule::not_while_running);
  EXPECT_EQ(node.params(), before);
  EXPECT_EQ(a.after, before);
}

TEST_F(Supervisor, CircleParametersTakeEffectAtTheNextStart) {
  to_hold();
  const SupervisorTuning t = prepared(node, {{"circle_radius", 0.1}, {"circle_centre_x", 0.05}}, false);
  EXPECT_EQ(node.apply(t, k, 0.0).rule, tuning::Rule::ok);
  ASSERT_TRUE(send(CommandKind::start, "periodic").accepted);
  const auto first = step();
  // The start row reports the reference at experiment time 0: centre + R (sin 0, cos 0).
  EXPECT_DOUBLE_EQ(first.telemetry.r_x_ref, 0.05);
  EXPECT_DOUBLE_EQ(first.telemetry.r_y_ref, 0.1);
}

TEST_F(Supervisor, TrackingErrorBeyondTheLimitIsAFault) {
  to_running();
  for (int i = 0; i < 5; ++i) (void)step();
  EXPECT_EQ(node.state(), SupervisorState::running);
  // The rig stands at q; the circle's reference is ~0.2 m away: a 1 cm limit trips.
  const SupervisorTuning t = prepared(node, {{"tracking_error_limit", 0.01}}, true);
  EXPECT_EQ(node.apply(t, k, 0.0).rule, tuning::Rule::ok);
  (void)step();
  EXPECT_EQ(node.state(), SupervisorState::fault);
  EXPECT_NE(node.fault_reason().find("tracking_error_limit"), std::string::npos);
}

}  // namespace
}  // namespace hdrive::nodes

// The supervisor's parameter table with a controller plugin's tunables (SupervisorParams): named
// controller.NAME with the plugin's unit, bounds and default, starting from the plugin's get();
// the supervisor's own k0, k1 refused as not_in_use while a plugin runs; a plugin whose get()
// lies outside its bounds refused when the supervisor is built. (The closed loop with the example
// plugin: tests/sim/test_controller_plugin.cpp.)
namespace hdrive::nodes {
namespace {

class TunableStub final : public Controller {
 public:
  explicit TunableStub(double gain) : gain_(gain) {}
  const char* name() const noexcept override { return "stub"; }
  std::uint64_t setpoint_lead() const noexcept override { return 1; }
  Vec2 start(const ControllerInput&) noexcept override { return Vec2::Zero(); }
  ControllerOutput step(const ControllerInput&) noexcept override { return {}; }
  std::span<const ControllerTunable> tunables() const noexcept override { return kTunables; }
  double get(std::string_view n) const noexcept override { return n == "gain" ? gain_ : n == "mode" ? 1.0 : Controller::get(n); }

 private:
  static constexpr std::array<ControllerTunable, 2> kTunables{{{"gain", "1/s", 2.0, 50.0, 10.0}, {"mode", "", 0.0, 3.0, 0.0}}};
  double gain_;
};

TEST(SupervisorParams, APluginsTunablesAreControllerDotName) {
  const TunableStub stub(20.0);
  const SupervisorParams p(SupervisorNodeConfig{}, &stub, true);
  EXPECT_TRUE(p.plugin_runs());
  ASSERT_EQ(p.size(), tuning::supervisor_param::count + 2);
  EXPECT_EQ(p.first_tunable(), tuning::supervisor_param::count);
  const tuning::ParamDecl& gain = p.table().params[p.first_tunable()];
  EXPECT_EQ(gain.name, "controller.gain");
  EXPECT_EQ(gain.unit, "1/s");
  EXPECT_EQ(gain.min, 2.0);
  EXPECT_EQ(gain.max, 50.0);
  EXPECT_EQ(gain.default_value, 10.0);
  EXPECT_EQ(gain.when, tuning::When::live);
  EXPECT_NE(gain.meaning.find("stub"), std::string_view::npos);
  EXPECT_EQ(p.tunable(p.first_tunable()), "gain");
  EXPECT_EQ(p.tunable(p.first_tunable() + 1), "mode");
  // The values it starts with are the plugin's (its configuration's), not the declared defaults.
  EXPECT_EQ(p.initial()[p.first_tunable()], 20.0);
  EXPECT_EQ(p.initial()[p.first_tunable() + 1], 1.0);
  EXPECT_EQ(p.initial()[tuning::supervisor_param::k0], SupervisorNodeConfig{}.controller.gains.k0());
  // The built-in law: the supervisor's table alone.
  const SupervisorParams builtin(SupervisorNodeConfig{}, nullptr, false);
  EXPECT_FALSE(builtin.plugin_runs());
  EXPECT_EQ(builtin.size(), tuning::supervisor_param::count);
}

TEST(SupervisorParams, UnderAPluginK0K1AreRefusedAndItsTunablesKeepTheirBounds) {
  const TunableStub stub(20.0);
  const SupervisorParams p(SupervisorNodeConfig{}, &stub, true);
  tuning::Context running;
  running.running = true;
  SupervisorTuning out;
  out.values.v.fill(-7.0);
  auto refused = [&](std::vector<tuning::NamedValue> request, tuning::Rule rule, const std::string& name) {
    const tuning::Verdict v = prepare_supervisor_tuning(p, p.initial(), request, running, out);
    EXPECT_EQ(v.rule, rule) << v.message();
    EXPECT_EQ(v.name, name) << v.message();
    EXPECT_EQ(out.values[0], -7.0) << "a refusal wrote values";
    return v;
  };
  const tuning::Verdict k0 = refused({{"k0", 80.0}}, tuning::Rule::not_in_use, "k0");
  EXPECT_NE(k0.detail.find("controller.gain, controller.mode"), std::string::npos) << k0.detail;
  refused({{"controller.gain", 30.0}, {"k1", 1600.0}}, tuning::Rule::not_in_use, "k1");  // all or nothing
  refused({{"controller.gain", 1.0}}, tuning::Rule::out_of_bounds, "controller.gain");
  refused({{"controller.gain", std::numeric_limits<double>::quiet_NaN()}}, tuning::Rule::not_finite, "controller.gain");
  refused({{"controller.k0", 60.0}}, tuning::Rule::unknown_name, "controller.k0");
  ASSERT_TRUE(prepare_supervisor_tuning(p, p.initial(), std::vector<tuning::NamedValue>{{"controller.gain", 30.0}}, running, out).ok());
  EXPECT_EQ(out.values[p.first_tunable()], 30.0);
  EXPECT_EQ(out.values[p.first_tunable() + 1], 1.0);
  // A plugin configured but not at hand (a host checking a schedule without loading it): k0, k1
  // are still refused, and no tunables are known.
  const SupervisorParams absent(SupervisorNodeConfig{}, nullptr, true);
  EXPECT_EQ(prepare_supervisor_tuning(absent, absent.initial(), std::vector<tuning::NamedValue>{{"k1", 900.0}}, running, out).rule,
            tuning::Rule::not_in_use);
  // The built-in law: k0, k1 are its gains.
  const SupervisorParams builtin(SupervisorNodeConfig{}, nullptr, false);
  EXPECT_TRUE(prepare_supervisor_tuning(builtin, builtin.initial(), std::vector<tuning::NamedValue>{{"k0", 80.0}}, running, out).ok());
}

TEST(SupervisorParams, RefusesAPluginWhoseGetIsOutsideItsBounds) {
  const TunableStub low(1.0);  // gain below its min 2
  try {
    const SupervisorParams p(SupervisorNodeConfig{}, &low, true);
    ADD_FAILURE() << "accepted";
  } catch (const ControllerLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("get(\"gain\") gives 1, not within its declared [2, 50]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hdrive::nodes
