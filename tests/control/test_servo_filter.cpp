#include "hdrive/control/servo_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "control_test_support.h"
#include "hdrive/model/rigid3.h"

namespace hdrive {
namespace {

ServoDesign y_axis_design() {
  ServoSpec s;
  s.mass = Rigid3Params{}.m_x;
  return design_servo(s);
}

TEST(ServoFilter, OutputNeverExceedsTheLimit) {
  std::mt19937_64 rng(5);
  for (AntiWindup aw : {AntiWindup::conditional_integration, AntiWindup::none}) {
    ServoFilter f(y_axis_design(), 2.0, aw);
    for (int k = 0; k < 20000; ++k) {
      const ServoOutput o = f.step(test::uniform(rng, -0.01, 0.01), test::uniform(rng, -3.0, 3.0));
      ASSERT_LE(std::abs(o.current), 2.0);
      ASSERT_NE(o.status, ControlStatus::invalid_input);
      if (std::abs(o.current) < 2.0) {
        ASSERT_EQ(o.status, ControlStatus::ok);
      }
    }
  }
}

TEST(ServoFilter, ReportsSaturation) {
  ServoFilter f(y_axis_design(), 1.0);
  const ServoOutput o = f.step(0.0, 5.0);
  EXPECT_EQ(o.current, 1.0);
  EXPECT_EQ(o.status, ControlStatus::saturated);
}

/// Axis blocked for `blocked` s at a constant 1 mm error, then released; seconds after release
/// until the error stays below 5 % of 1 mm (within a 3 s window).
double recovery_time(AntiWindup aw, double blocked) {
  const ServoDesign d = y_axis_design();
  ServoFilter f(d, 2.0, aw);
  const double T = d.spec.sample_period;
  const double gain = d.spec.k_m / d.spec.mass;
  double pos = 0.0, vel = 0.0, pending = 0.0;
  const double set = 1e-3;
  const int n_block = static_cast<int>(blocked / T);
  const int n_free = static_cast<int>(3.0 / T);
  double last_bad = 0.0;
  for (int k = 0; k < n_block; ++k) (void)f.step(set - pos);
  for (int k = 0; k < n_free; ++k) {
    const double e = set - pos;
    if (std::abs(e) > 0.05 * set) last_bad = (k + 1) * T;
    const double a = gain * pending;
    pos += vel * T + 0.5 * a * T * T;
    vel += a * T;
    pending = f.step(e).current;
  }
  return last_bad;
}

TEST(ServoFilter, AntiWindupRecoversQuicklyAfterLongSaturation) {
  const double with = recovery_time(AntiWindup::conditional_integration, 1.0);
  const double without = recovery_time(AntiWindup::none, 1.0);
  EXPECT_LT(with, 0.25);
  EXPECT_LT(with, 0.5 * without) << "with " << with << " s, without " << without << " s";
}

TEST(ServoFilter, NonFiniteInputGivesZeroCurrentAndKeepsState) {
  const ServoDesign d = y_axis_design();
  ServoFilter a(d, 5.0), b(d, 5.0);
  std::mt19937_64 rng(9);
  for (int k = 0; k < 100; ++k) {
    const double e = test::uniform(rng, -1e-4, 1e-4);
    (void)a.step(e, 0.1);
    (void)b.step(e, 0.1);
  }
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const ServoOutput o1 = a.step(bad, 0.0);
    const ServoOutput o2 = a.step(0.0, bad);
    EXPECT_EQ(o1.current, 0.0);
    EXPECT_EQ(o1.status, ControlStatus::invalid_input);
    EXPECT_EQ(o2.current, 0.0);
    EXPECT_EQ(o2.status, ControlStatus::invalid_input);
  }
  for (int k = 0; k < 100; ++k) {
    const double e = test::uniform(rng, -1e-4, 1e-4);
    EXPECT_EQ(a.step(e).current, b.step(e).current);
  }
}

TEST(ServoFilter, SeedMakesEnablingBumpless) {
  const ServoDesign d = y_axis_design();
  ServoFilter f(d, 5.0);
  f.seed(2e-5, 0.3, 1.2);
  EXPECT_NEAR(f.step(2e-5, 0.3).current, 1.2, 1e-12);
  // Zero error after seeding: the output holds the seeded current (no integration, no transient).
  ServoFilter g(d, 5.0);
  g.seed(0.0, 0.0, 0.7);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(g.step(0.0).current, 0.7, 1e-12);
}

TEST(ServoFilter, ResetClearsState) {
  const ServoDesign d = y_axis_design();
  ServoFilter f(d, 5.0), fresh(d, 5.0);
  for (int k = 0; k < 50; ++k) (void)f.step(1e-4);
  f.reset();
  EXPECT_EQ(f.integral(), 0.0);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(f.step(3e-5).current, fresh.step(3e-5).current);
}

TEST(ServoFilter, RejectsInvalidLimit) {
  EXPECT_THROW(ServoFilter(y_axis_design(), 0.0), std::invalid_argument);
  EXPECT_THROW(ServoFilter(y_axis_design(), std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive
