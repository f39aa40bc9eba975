// `hdrive simulate --controller chained` through sim::ClosedLoop (supervisor, servo in ideal mode,
// the simulated 5 A amplifiers, rigid3 with Table 4.1): Appendix A from the Figure A.2 initial
// states. Bounds are the switch-off threshold alpha and the amplifier limit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>

#include "hdrive/control/experiments.h"
#include "hdrive/sim/closed_loop.h"

namespace hdrive::sim {
namespace {

class ChainedClosedLoop : public ::testing::TestWithParam<std::tuple<double, const char*>> {};

TEST_P(ChainedClosedLoop, ConvergesWithinAlphaAndTheAmplifiersGoOffThere) {
  const auto [theta_d_deg, experiment] = GetParam();
  nodes::SimulationConfig c;
  c.controller = nodes::ControllerKind::chained;
  c.experiment = experiment;
  c.chained.target = Vec3{0.0, 0.0, theta_d_deg * std::numbers::pi / 180.0};
  ClosedLoop loop(c);
  SampleRecord r;
  bool off = false;
  double t_off = -1.0;
  while (loop.step(r)) {
    if (!off && !r.command.enable) {
      off = true;
      t_off = r.measured.t;
      // The sample whose measurement met (A.1): the plant's true state there is within alpha.
      const double a = c.chained.alpha;
      EXPECT_LE(std::abs(r.truth.r_x - c.chained.target(0)), a);
      EXPECT_LE(std::abs(r.truth.r_y - c.chained.target(1)), a);
      EXPECT_LE(std::abs(std::remainder(r.truth.theta - c.chained.target(2), 2.0 * std::numbers::pi)), a);
      EXPECT_LE(std::abs(r.truth.r_x_dot), a);
      EXPECT_LE(std::abs(r.truth.r_y_dot), a);
      EXPECT_LE(std::abs(r.truth.theta_dot), a);
    }
    if (off) {
      ASSERT_FALSE(r.command.enable) << "amplifiers back on at t = " << r.measured.t;
      ASSERT_EQ(r.command.i_x, 0.0);
      ASSERT_EQ(r.command.i_y1, 0.0);
      ASSERT_EQ(r.command.i_y2, 0.0);
    } else {
      ASSERT_TRUE(r.command.enable) << "amplifiers off before (A.1) at t = " << r.measured.t;
      ASSERT_EQ(r.supervisor.state, signals::SupervisorState::running);
    }
  }
  EXPECT_TRUE(off) << "(A.1) never met";
  // Within the experiment (the supervisor ends it at its duration with hold).
  EXPECT_GT(t_off, 0.0);
  EXPECT_LT(t_off, kStabiliseDuration);
}

INSTANTIATE_TEST_SUITE_P(FigureA2, ChainedClosedLoop,
                         ::testing::Combine(::testing::Values(0.0, 5.0, -5.0),
                                            ::testing::Values("stabilise", "stabilise-mirrored")));

TEST(ChainedClosedLoop, AStateOutsideTheDomainIsAFaultWithTheReason) {
  // The periodic experiment starts at theta = pi/2: outside the chained form's domain.
  nodes::SimulationConfig c;
  c.controller = nodes::ControllerKind::chained;
  c.experiment = "periodic";
  c.duration = 0.01;
  ClosedLoop loop(c);
  SampleRecord r;
  ASSERT_TRUE(loop.step(r));
  EXPECT_FALSE(r.command.enable);
  EXPECT_EQ(loop.supervisor().state(), signals::SupervisorState::fault);
  EXPECT_NE(loop.supervisor().fault_reason().find("domain"), std::string::npos) << loop.supervisor().fault_reason();
}

}  // namespace
}  // namespace hdrive::sim
