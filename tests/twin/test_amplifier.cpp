// Amplifier and computation delay (amplifier.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hdrive/twin/amplifier.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

TEST(Amplifier, FirstOrderStepResponseAndSaturation) {
  // i_k = I (1 - e^{-2 pi f_a k h}) exactly for the held step; a 20 A command saturates at 10 A.
  Amplifier a(AmplifierParams{10.0, 1000.0, 0});
  const double h = 6.25e-5;
  a.set_step(h);
  for (int k = 1; k <= 64; ++k) {
    const MachineCurrents& i = a.step({2.0, 20.0, -20.0});
    const double shape = 1.0 - std::exp(-2.0 * std::numbers::pi * 1000.0 * k * h);
    ASSERT_NEAR(i.i_x, 2.0 * shape, 1e-12);
    ASSERT_NEAR(i.i_y1, 10.0 * shape, 1e-12);
    ASSERT_NEAR(i.i_y2, -10.0 * shape, 1e-12);
  }
}

TEST(Amplifier, OneSampleOfDelayAppliesEachCommandOnePeriodLate) {
  TwinEffects e;
  e.amplifier.delay_samples = 1;
  auto plant = testing::make_twin(testing::decoupled_rigid3(), e, 5e-4);
  ASSERT_EQ(plant.step({1.0, 0.0, 0.0}, 5e-4), PlantStatus::ok);
  EXPECT_EQ(plant.motor_currents().i_x, 0.0);  // the first period still holds the reset's zero
  EXPECT_EQ(plant.base().machine_velocity().x, 0.0);
  ASSERT_EQ(plant.step({-3.0, 0.0, 0.0}, 5e-4), PlantStatus::ok);
  EXPECT_EQ(plant.motor_currents().i_x, 1.0);
  ASSERT_EQ(plant.step({0.0, 0.0, 0.0}, 5e-4), PlantStatus::ok);
  EXPECT_EQ(plant.motor_currents().i_x, -3.0);
}

}  // namespace
}  // namespace hdrive::twin
