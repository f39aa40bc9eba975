#include "hdrive/control/high_level_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "control_test_support.h"
#include "hdrive/control/circle_trajectory.h"
#include "hdrive/control/io_linearizing_law.h"

namespace hdrive {
namespace {

Rigid3State periodic_x0() {
  Rigid3State x;
  x << 0.16, 0.24, std::numbers::pi / 2.0, 0.0, 0.0, 0.0;
  return x;
}

TEST(HighLevelController, FirstSetpointIsTheMeasuredPositionAndBeamIsNotTilted) {
  HighLevelConfig cfg;
  HighLevelController c(cfg);
  Rigid3State x = periodic_x0();
  x(3) = 0.1;
  x(4) = -0.2;
  c.reset(x);
  const HighLevelOutput out = c.step(x, CircleTrajectory().sample(0.0));
  ASSERT_EQ(out.status, ControlStatus::ok);
  const MachinePosition expected = machine_from_link(cfg.geometry, x.head<3>());
  EXPECT_DOUBLE_EQ(out.setpoints.position.x, expected.x);
  EXPECT_DOUBLE_EQ(out.setpoints.position.y1, expected.y1);
  EXPECT_DOUBLE_EQ(out.setpoints.position.y2, expected.y2);
  EXPECT_EQ(out.setpoints.position.y1, out.setpoints.position.y2);
  // Velocity set-point maps back to the measured link rates.
  const Vec3 rate = link_rate_from_machine(out.setpoints.velocity);
  EXPECT_NEAR(rate(0), 0.1, 1e-15);
  EXPECT_NEAR(rate(1), -0.2, 1e-15);
  EXPECT_EQ(out.setpoints.velocity.y1, out.setpoints.velocity.y2);
}

TEST(HighLevelController, FeedForwardIsTheIoLawAtTheMeasuredLinkState) {
  HighLevelConfig cfg;
  HighLevelController c(cfg);
  Rigid3State x = periodic_x0();
  x(5) = 3.0;
  c.reset(x);
  const HighLevelOutput out = c.step(x, CircleTrajectory().sample(0.3));
  const Vec2 u = io_linearizing_currents(cfg.model, x, out.nu);
  EXPECT_DOUBLE_EQ(out.currents(0), u(0));
  EXPECT_DOUBLE_EQ(out.currents(1), u(1));
  EXPECT_DOUBLE_EQ(out.feed_forward.i_x, u(1));
  EXPECT_DOUBLE_EQ(out.feed_forward.i_y1, u(0));
  EXPECT_DOUBLE_EQ(out.feed_forward.i_y2, u(0));
}

TEST(HighLevelController, VirtualFeedbackIgnoresMeasuredPositionMeasuredFeedbackUsesIt) {
  const CircleTrajectory circle;
  const Rigid3State x0 = periodic_x0();
  Rigid3State x_off = x0;
  x_off(0) += 0.01;
  x_off(4) += 0.05;

  HighLevelConfig cfg;
  HighLevelController a(cfg), b(cfg);
  a.reset(x0);
  b.reset(x0);
  (void)a.step(x0, circle.sample(0.0));
  (void)b.step(x0, circle.sample(0.0));
  const TrajectorySample ref = circle.sample(cfg.sample_period);
  EXPECT_EQ(a.step(x0, ref).nu, b.step(x_off, ref).nu);

  cfg.feedback = FeedbackSource::measured;
  HighLevelController m(cfg);
  m.reset(x0);
  const HighLevelOutput out = m.step(x_off, ref);
  const Vec2 expected = outer_loop_acceleration(cfg.gains, x_off.head<2>(), x_off.segment<2>(3), ref);
  EXPECT_EQ(out.nu, expected);
  EXPECT_EQ(out.tracking_error, Vec2(x_off.head<2>() - ref.position));
}

TEST(HighLevelController, NonFiniteInputGivesZeroOutputAndLeavesTheModelAlone) {
  HighLevelController c(HighLevelConfig{});
  const Rigid3State x0 = periodic_x0();
  c.reset(x0);
  Rigid3State bad = x0;
  bad(5) = std::numeric_limits<double>::quiet_NaN();
  const HighLevelOutput out = c.step(bad, CircleTrajectory().sample(0.0));
  EXPECT_EQ(out.status, ControlStatus::invalid_input);
  EXPECT_EQ(out.nu, Vec2::Zero());
  EXPECT_EQ(out.feed_forward.i_x, 0.0);
  EXPECT_EQ(c.virtual_model().position(), Vec2(x0.head<2>()));
  TrajectorySample ref;
  ref.acceleration(1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.step(x0, ref).status, ControlStatus::invalid_input);
}

TEST(HighLevelController, RejectsNonPositiveSamplePeriod) {
  HighLevelConfig cfg;
  cfg.sample_period = 0.0;
  EXPECT_THROW(HighLevelController{cfg}, std::invalid_argument);
}

TEST(HighLevelController, SetpointLeadIsOneSampleOnlyForVirtualModelFeedback) {
  EXPECT_EQ(setpoint_lead(FeedbackSource::virtual_model), 1u);
  EXPECT_EQ(setpoint_lead(FeedbackSource::measured), 0u);
}

TEST(HighLevelController, NextSampleLinkStateAdvancesPositionsAtConstantRates) {
  Rigid3State x;
  x << 0.1, -0.2, 1.0, 0.3, -0.4, 2.0;
  const Rigid3State n = next_sample_link_state(x, 5e-4);
  EXPECT_DOUBLE_EQ(n(0), 0.1 + 5e-4 * 0.3);
  EXPECT_DOUBLE_EQ(n(1), -0.2 - 5e-4 * 0.4);
  EXPECT_DOUBLE_EQ(n(2), 1.0 + 5e-4 * 2.0);
  EXPECT_EQ(n.tail<3>(), x.tail<3>());
}

TEST(HighLevelController, TwoHopTimingGivesTheSameVirtualModelOneSampleEarlier) {
  // Same-sample timing: step k with the reference at t_k. Two-hop: start_ahead at sample 0, then
  // step k with the reference at t_{k+1}, giving sample k+1's set-point. The virtual model does
  // not depend on the measurement, so both produce the same set-points and nu, bit for bit.
  HighLevelConfig cfg;
  const CircleTrajectory circle;
  const Rigid3State x0 = periodic_x0();
  HighLevelController same(cfg), ahead(cfg);
  same.reset(x0);
  const Vec2 nu0 = ahead.start_ahead(x0, circle.sample(0.0));
  EXPECT_EQ(nu0, same.step(x0, circle.sample(0.0)).nu);
  EXPECT_EQ(ahead.virtual_model().position(), same.virtual_model().position());
  for (int k = 0; k < 200; ++k) {
    const double T = cfg.sample_period;
    const HighLevelOutput a = ahead.step(x0, circle.sample((k + 1) * T));
    const HighLevelOutput b = same.step(x0, circle.sample((k + 1) * T));
    ASSERT_EQ(a.nu, b.nu) << "k = " << k;
    ASSERT_EQ(a.setpoints.position.x, b.setpoints.position.x);
    ASSERT_EQ(a.setpoints.position.y1, b.setpoints.position.y1);
    ASSERT_EQ(a.setpoints.velocity.x, b.setpoints.velocity.x);
  }
}

TEST(HighLevelController, StartAheadIgnoresNonFiniteInput) {
  HighLevelController c(HighLevelConfig{});
  const Rigid3State x0 = periodic_x0();
  c.reset(x0);
  Rigid3State bad = x0;
  bad(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.start_ahead(bad, CircleTrajectory().sample(0.0)), Vec2::Zero());
  EXPECT_EQ(c.virtual_model().position(), Vec2(x0.head<2>()));
}

/// e(t) = (e0 + (50 e0 + e0') t) exp(-50 t): the continuous error of (3.11) with k0 = 100, k1 = 2500.
double double_pole_error(double e0, double e0_dot, double t) {
  return (e0 + (50.0 * e0 + e0_dot) * t) * std::exp(-50.0 * t);
}

TEST(HighLevelController, IoLawOnRigid3ClosesTheErrorDynamicsAtMinus50) {
  // No servo: the IO-law currents drive rigid3 directly, (3.11) closed on the measurement.
  HighLevelConfig cfg;
  cfg.feedback = FeedbackSource::measured;
  HighLevelController c(cfg);
  const CircleTrajectory circle;
  Rigid3State x = periodic_x0();
  c.reset(x);
  const TrajectorySample r0 = circle.sample(0.0);
  const Vec2 e0 = x.head<2>() - r0.position;
  const Vec2 e0_dot = x.segment<2>(3) - r0.velocity;
  const double T = cfg.sample_period;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * T;
    const TrajectorySample ref = circle.sample(t);
    const Vec2 e = x.head<2>() - ref.position;
    for (int i = 0; i < 2; ++i) {
      // Zero-order hold of nu perturbs the continuous solution by O(T) of the initial error.
      EXPECT_NEAR(e(i), double_pole_error(e0(i), e0_dot(i), t), 0.02 * std::abs(e0(i)) + 1e-6) << "t = " << t;
    }
    const HighLevelOutput out = c.step(x, ref);
    ASSERT_EQ(out.status, ControlStatus::ok);
    x = test::rk4_rigid3(cfg.model, x, out.currents, T);
  }
  EXPECT_LT((x.head<2>() - circle.sample(4001 * T).position).norm(), 1e-5);
}

TEST(HighLevelController, VirtualModelAndIdealPlantStayTogether) {
  // With the ideal plant, the virtual model (integrating nu exactly) and rigid3 driven by the
  // IO-law currents see the same accelerations at each sample instant.
  HighLevelConfig cfg;
  HighLevelController c(cfg);
  const CircleTrajectory circle;
  Rigid3State x = periodic_x0();
  x.head<2>() = circle.sample(0.0).position;
  x.segment<2>(3) = circle.sample(0.0).velocity;
  c.reset(x);
  for (int k = 0; k < 4000; ++k) {
    const HighLevelOutput out = c.step(x, circle.sample(k * cfg.sample_period));
    x = test::rk4_rigid3(cfg.model, x, out.currents, cfg.sample_period);
    EXPECT_LT((x.head<2>() - c.virtual_model().position()).norm(), 1e-5) << "k = " << k;
  }
}

}  // namespace
}  // namespace hdrive
