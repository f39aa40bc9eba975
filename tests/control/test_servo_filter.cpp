#include "hdrive/control/servo_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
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

namespace hdrive {
namespace {

ServoDesign y_axis_design(double crossover_hz, double phase_margin_deg) {
  ServoSpec s;
  s.mass = Rigid3Params{}.m_x;
  s.crossover_hz = crossover_hz;
  s.phase_margin_deg = phase_margin_deg;
  return design_servo(s);
}

// Live retune (issue 13): at the swap sample the new filter's current differs from the old one's
// by exactly (D_new - D_old)(e_k - e_{k-1}) (servo_filter.h), D the direct feed-through, for
// crossover and margin changes both ways, at random points of a random error history.
TEST(ServoFilter, RetuneAddsNoJumpBeyondWhatTheNewGainMakesOfTheErrorChange) {
  std::mt19937_64 rng(13);
  const ServoDesign designs[] = {y_axis_design(30.0, 40.0), y_axis_design(45.0, 40.0), y_axis_design(15.0, 55.0),
                                 y_axis_design(30.0, 25.0)};
  constexpr double kLimit = 1e6;  // no clip and no anti-windup action: the bound is about the filter
  int cases = 0;
  for (const ServoDesign& from : designs) {
    for (const ServoDesign& to : designs) {
      ServoFilter old_filter(from, kLimit);
      const int swap_at = 200 + static_cast<int>(rng() % 800);
      double e = 0.0;
      for (int k = 0; k < swap_at; ++k) {
        e += test::uniform(rng, -2e-5, 2e-5);  // a wandering error, micrometres per sample
        (void)old_filter.step(e, 0.3);
      }
      ServoFilter new_filter = old_filter;
      const double d_old = new_filter.direct_gain();
      new_filter.retune(to, kLimit);
      const double d_new = new_filter.direct_gain();
      EXPECT_EQ(new_filter.last_error(), e);
      const double e_next = e + test::uniform(rng, -2e-5, 2e-5);
      const double u_old = old_filter.step(e_next, 0.3).current;
      const double u_new = new_filter.step(e_next, 0.3).current;
      const double implied = (d_new - d_old) * (e_next - e);
      // Rounding only: about 20 operations on terms below 10 A, 2.2e-16 each.
      const double rounding = 20 * 10.0 * std::numeric_limits<double>::epsilon();
      EXPECT_NEAR(u_new - u_old, implied, rounding) << "swap at " << swap_at;
      EXPECT_LE(std::abs(u_new - u_old), std::abs(d_new - d_old) * std::abs(e_next - e) + rounding);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 16);
}

TEST(ServoFilter, RetuneAtConstantErrorIsSeamlessAndTakesTheNewLimit) {
  ServoFilter f(y_axis_design(30.0, 40.0), 5.0);
  for (int k = 0; k < 500; ++k) (void)f.step(1e-4, 0.0);
  ServoFilter same = f;
  const double u_old = same.step(1e-4, 0.0).current;
  f.retune(y_axis_design(20.0, 50.0), 2.0);
  EXPECT_EQ(f.current_limit(), 2.0);
  EXPECT_NEAR(f.step(1e-4, 0.0).current, std::clamp(u_old, -2.0, 2.0), 1e-12);
}

}  // namespace
}  // namespace hdrive
