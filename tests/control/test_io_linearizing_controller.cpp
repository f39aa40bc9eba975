// IoLinearizingController: the built-in vimfc and ideal laws through the controller interface
// compute exactly what HighLevelController computes with the interface's timing (lead 1: the law
// at next_sample_link_state() of the measured sample; lead 0: at the measured sample).
#include "hdrive/control/io_linearizing_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hdrive/control/circle_trajectory.h"

namespace hdrive {
namespace {

Rigid3State measured(int k) {
  Rigid3State x;
  x << 0.16 + 1e-4 * k, 0.24 - 2e-4 * k, 1.5 + 0.01 * k, 0.1, -0.2, 0.3;
  return x;
}

void expect_same(const ControllerOutput& a, const HighLevelOutput& h, const Vec2& model_position) {
  EXPECT_EQ(a.status, h.status);
  EXPECT_EQ(a.acceleration, h.nu);
  EXPECT_EQ(a.model_position, model_position);
  EXPECT_EQ(a.feed_forward.i_x, h.feed_forward.i_x);
  EXPECT_EQ(a.feed_forward.i_y1, h.feed_forward.i_y1);
  EXPECT_EQ(a.feed_forward.i_y2, h.feed_forward.i_y2);
  EXPECT_EQ(a.setpoints.position.x, h.setpoints.position.x);
  EXPECT_EQ(a.setpoints.position.y1, h.setpoints.position.y1);
  EXPECT_EQ(a.setpoints.position.theta, h.setpoints.position.theta);
  EXPECT_EQ(a.setpoints.velocity.x, h.setpoints.velocity.x);
  EXPECT_EQ(a.setpoints.velocity.y2, h.setpoints.velocity.y2);
}

TEST(IoLinearizingController, VimfcIsTheHighLevelControllerOneSampleAhead) {
  HighLevelConfig cfg;  // virtual_model feedback
  IoLinearizingController c(cfg);
  HighLevelController h(cfg);
  EXPECT_STREQ(c.name(), "vimfc");
  EXPECT_EQ(c.setpoint_lead(), 1u);
  const CircleTrajectory circle;
  ControllerInput in{measured(0), 0.0, 0, circle.sample(0.0)};
  EXPECT_EQ(c.start(in), h.start_ahead(in.measured, in.reference));
  for (int k = 0; k < 5; ++k) {
    in = ControllerInput{measured(k), k * cfg.sample_period, static_cast<std::uint64_t>(k),
                         circle.sample((k + 1) * cfg.sample_period)};
    const Vec2 p = h.virtual_model().position();
    expect_same(c.step(in), h.step(next_sample_link_state(in.measured, cfg.sample_period), in.reference), p);
  }
}

TEST(IoLinearizingController, IdealIsTheHighLevelControllerOnTheMeasuredSample) {
  HighLevelConfig cfg;
  cfg.feedback = FeedbackSource::measured;
  IoLinearizingController c(cfg);
  HighLevelController h(cfg);
  EXPECT_STREQ(c.name(), "ideal");
  EXPECT_EQ(c.setpoint_lead(), 0u);
  const CircleTrajectory circle;
  EXPECT_EQ(c.start(ControllerInput{measured(0), 0.0, 0, circle.sample(0.0)}), Vec2::Zero());
  h.reset(measured(0));
  EXPECT_EQ(c.law().virtual_model().position(), h.virtual_model().position());
  for (int k = 0; k < 5; ++k) {
    const ControllerInput in{measured(k), k * cfg.sample_period, static_cast<std::uint64_t>(k),
                             circle.sample(k * cfg.sample_period)};
    const Vec2 p = h.virtual_model().position();
    expect_same(c.step(in), h.step(in.measured, in.reference), p);
  }
}

TEST(IoLinearizingController, NonFiniteInputIsInvalidAndChangesNothing) {
  IoLinearizingController c(HighLevelConfig{});
  const CircleTrajectory circle;
  (void)c.start(ControllerInput{measured(0), 0.0, 0, circle.sample(0.0)});
  const Vec2 before = c.law().virtual_model().position();
  ControllerInput in{measured(1), 0.0, 1, circle.sample(5e-4)};
  in.measured(4) = NAN;
  const ControllerOutput out = c.step(in);
  EXPECT_EQ(out.status, ControlStatus::invalid_input);
  EXPECT_EQ(out.acceleration, Vec2::Zero());
  EXPECT_EQ(c.law().virtual_model().position(), before);
  EXPECT_TRUE(c.tunables().empty());  // its gains are the supervisor's k0, k1
  EXPECT_FALSE(c.set("k0", 80.0));
}

}  // namespace
}  // namespace hdrive
