#include "hdrive/control/circle_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hdrive {
namespace {

TEST(CircleTrajectory, Is41) {
  const CircleTrajectory c;
  for (double t : {0.0, 0.3, 1.0, 2.7}) {
    const TrajectorySample s = c.sample(t);
    EXPECT_NEAR(s.position(0), 0.2 * std::sin(2.0 * std::numbers::pi * 0.25 * t), 1e-15);
    EXPECT_NEAR(s.position(1), 0.2 * std::cos(2.0 * std::numbers::pi * 0.25 * t), 1e-15);
  }
  EXPECT_NEAR(c.angular_rate(), std::numbers::pi / 2.0, 1e-15);
}

TEST(CircleTrajectory, DerivativesMatchFiniteDifferences) {
  for (const CircleTrajectory& c : {CircleTrajectory(), CircleTrajectory(0.05, 1.3, 5.0)}) {
    const double h = 1e-5;
    for (double t = 0.0; t < 4.0; t += 0.173) {
      const TrajectorySample m = c.sample(t - h), s = c.sample(t), p = c.sample(t + h);
      const Vec2 fd_v = (p.position - m.position) / (2 * h);
      const Vec2 fd_a = (p.velocity - m.velocity) / (2 * h);
      const Vec2 fd_a2 = (p.position - 2 * s.position + m.position) / (h * h);
      EXPECT_LT((fd_v - s.velocity).norm(), 1e-7);
      EXPECT_LT((fd_a - s.acceleration).norm(), 1e-6);
      EXPECT_LT((fd_a2 - s.acceleration).norm(), 1e-3);
    }
  }
}

TEST(CircleTrajectory, RejectsInvalidParameters) {
  EXPECT_THROW(CircleTrajectory(0.0, 0.25), std::invalid_argument);
  EXPECT_THROW(CircleTrajectory(0.2, -1.0), std::invalid_argument);
  EXPECT_THROW(CircleTrajectory(0.2, 0.25, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive
