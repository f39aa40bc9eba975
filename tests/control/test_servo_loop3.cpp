#include "hdrive/control/servo_loop3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hdrive/control/third_order_profile.h"

namespace hdrive {
namespace {

TEST(ServoLoop3, DefaultConfigUsesTheMassEachMotorMoves) {
  const Rigid3Params p;
  const ServoLoop3Config c = default_servo_loop3_config(p, 5e-4);
  EXPECT_EQ(c.x.mass, p.m_y);
  EXPECT_EQ(c.y.mass, p.m_x);
  EXPECT_EQ(c.x.sample_period, 5e-4);
  const ServoLoop3 loop(c);
  // Same crossover on both axes, so the gain scales with the mass.
  EXPECT_NEAR(loop.y1().design().K / loop.x().design().K, p.m_x / p.m_y, 1e-6);
}

TEST(ServoLoop3, EachMotorRunsItsOwnFilterOnItsOwnError) {
  const ServoLoop3Config c = default_servo_loop3_config(Rigid3Params{}, 5e-4);
  ServoLoop3 loop(c);
  ServoFilter fx(design_servo(c.x), c.current_limit), fy1(design_servo(c.y), c.current_limit),
      fy2(design_servo(c.y), c.current_limit);
  for (int k = 0; k < 50; ++k) {
    const MachinePosition set{0.3 + 1e-5 * k, 0.5, 0.5 - 2e-6 * k, 0.0};
    const MachinePosition meas{0.3, 0.5 + 1e-6 * k, 0.5, 1.0};
    const MachineCurrents ff{0.1, -0.2, 0.05};
    const ServoLoop3Output out = loop.step(set, meas, ff);
    EXPECT_DOUBLE_EQ(out.errors.x, set.x - meas.x);
    EXPECT_DOUBLE_EQ(out.errors.y1, set.y1 - meas.y1);
    EXPECT_DOUBLE_EQ(out.errors.y2, set.y2 - meas.y2);
    EXPECT_DOUBLE_EQ(out.currents.i_x, fx.step(set.x - meas.x, ff.i_x).current);
    EXPECT_DOUBLE_EQ(out.currents.i_y1, fy1.step(set.y1 - meas.y1, ff.i_y1).current);
    EXPECT_DOUBLE_EQ(out.currents.i_y2, fy2.step(set.y2 - meas.y2, ff.i_y2).current);
  }
}

TEST(ServoLoop3, NonFiniteInputGivesZeroCurrentsAndErrorStatus) {
  ServoLoop3 loop(default_servo_loop3_config(Rigid3Params{}, 5e-4));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const MachinePosition ok{0.3, 0.5, 0.5, 0.0};
  for (int which = 0; which < 3; ++which) {
    MachinePosition set = ok, meas = ok;
    MachineCurrents ff{};
    if (which == 0) set.y2 = nan;
    if (which == 1) meas.x = nan;
    if (which == 2) ff.i_y1 = nan;
    const ServoLoop3Output out = loop.step(set, meas, ff);
    EXPECT_EQ(out.status, ControlStatus::invalid_input);
    EXPECT_EQ(out.currents.i_x, 0.0);
    EXPECT_EQ(out.currents.i_y1, 0.0);
    EXPECT_EQ(out.currents.i_y2, 0.0);
  }
  // The link angle is not servoed: a NaN there is not an error of this loop.
  MachinePosition meas = ok;
  meas.theta = nan;
  EXPECT_EQ(loop.step(ok, meas, MachineCurrents{}).status, ControlStatus::ok);
}

TEST(ServoLoop3, ReportsSaturationOfAnyMotor) {
  ServoLoop3 loop(default_servo_loop3_config(Rigid3Params{}, 5e-4));
  const MachinePosition p{0.3, 0.5, 0.5, 0.0};
  const ServoLoop3Output out = loop.step(p, p, MachineCurrents{0.0, 0.0, 100.0});
  EXPECT_EQ(out.status, ControlStatus::saturated);
  EXPECT_EQ(out.currents.i_y2, 5.0);
}

TEST(ServoLoop3, SeedMakesEnablingBumpless) {
  ServoLoop3 loop(default_servo_loop3_config(Rigid3Params{}, 5e-4));
  const MachinePosition set{0.3, 0.5, 0.5, 0.0};
  const MachinePosition meas{0.3001, 0.4999, 0.5002, 0.0};
  const MachineCurrents ff{0.1, 0.2, 0.3};
  const MachineCurrents now{-0.4, 1.1, 0.9};
  loop.seed(set, meas, ff, now);
  const ServoLoop3Output out = loop.step(set, meas, ff);
  EXPECT_NEAR(out.currents.i_x, now.i_x, 1e-12);
  EXPECT_NEAR(out.currents.i_y1, now.i_y1, 1e-12);
  EXPECT_NEAR(out.currents.i_y2, now.i_y2, 1e-12);
}

/// Three independent ZOH double integrators with one sample of computation delay.
double max_tracking_error(bool with_feed_forward) {
  const Rigid3Params p;
  const double T = 5e-4;
  ServoLoop3 loop(default_servo_loop3_config(p, T));
  const ThirdOrderProfile prof(0.0, 0.2, MotionBounds{0.5, 5.0, 100.0}, T);
  const double masses[3] = {p.m_y, p.m_x, p.m_x};
  double pos[3] = {0, 0, 0}, vel[3] = {0, 0, 0}, pending[3] = {0, 0, 0};
  double worst = 0.0;
  for (int k = 0; k < static_cast<int>(1.5 / T); ++k) {
    const ProfileSample s = prof.sample(k * T);
    const MachinePosition set{s.position, s.position, s.position, 0.0};
    const MachinePosition meas{pos[0], pos[1], pos[2], 0.0};
    MachineCurrents ff{};
    if (with_feed_forward) ff = MachineCurrents{p.m_y * s.acceleration / p.k_m, p.m_x * s.acceleration / p.k_m,
                                                p.m_x * s.acceleration / p.k_m};
    const ServoLoop3Output out = loop.step(set, meas, ff);
    EXPECT_EQ(out.status, ControlStatus::ok);
    worst = std::max({worst, std::abs(out.errors.x), std::abs(out.errors.y1), std::abs(out.errors.y2)});
    const double cur[3] = {out.currents.i_x, out.currents.i_y1, out.currents.i_y2};
    for (int i = 0; i < 3; ++i) {
      const double a = p.k_m / masses[i] * pending[i];
      pos[i] += vel[i] * T + 0.5 * a * T * T;
      vel[i] += a * T;
      pending[i] = cur[i];
    }
  }
  return worst;
}

TEST(ServoLoop3, CurrentFeedForwardShrinksTheServoError) {
  const double without = max_tracking_error(false);
  const double with = max_tracking_error(true);
  EXPECT_LT(without, 2e-3);
  EXPECT_LT(with, 0.2 * without) << "with " << with << " m, without " << without << " m";
}

}  // namespace
}  // namespace hdrive
