// TwinPlant (twin_plant.h) as a whole: every effect on (sim/params/rig.yaml's values) steps without
// allocating, fails like the nominal plant on bad input, and refuses a sub-step that is too long.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/alloc_counter.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

TwinEffects all_effects() {
  TwinEffects e;
  e.friction = {AxisFriction{6, 8, 0.005, 15}, AxisFriction{10, 13, 0.005, 25}, AxisFriction{11, 14, 0.005, 25}};
  e.bearing = LuGreParams{1.3, 0.047, 1.736e-5, 2.656e-4, 4.0e-4, 0.02};
  e.cogging = Cogging{0.024, 4.0, 1.5, 0.0};
  e.gravity = LinkGravity{1.027e-3, -0.0332};
  e.modes = {FlexibleMode{85, 0.02, 1.09e-3, 3.36e-4}, FlexibleMode{155, 0.02, 1.09e-3, 0.0}};
  e.sensors.resolution = {1e-6, 1e-6, 1e-6, 7.853981633974483e-4};
  e.sensors.noise = {5e-7, 5e-7, 5e-7, 0.0};
  e.sensors.seed = 17;
  e.sensors.velocity_cutoff = 200.0;
  e.amplifier = AmplifierParams{10.0, 1000.0, 1};
  e.substeps = 8;
  return e;
}

TEST(TwinPlant, EveryEffectOnStepsWithoutAllocatingOnBothModels) {
  Tilt4Twin tilt(Tilt4Params{}, all_effects(), 5e-4);
  Rigid3Twin rigid(Rigid3Params{}, all_effects(), 5e-4);
  for (Plant* p : {static_cast<Plant*>(&tilt), static_cast<Plant*>(&rigid)}) {
    p->reset(LinkState{});
    ASSERT_EQ(p->step({0.5, 0.5, 0.6}, 5e-4), PlantStatus::ok);  // warm up
    const std::size_t before = hdrive::testing::thread_allocations();
    for (int k = 0; k < 2000; ++k) ASSERT_EQ(p->step({0.5, 0.5, 0.6}, 5e-4), PlantStatus::ok);
    EXPECT_EQ(hdrive::testing::thread_allocations(), before);
    EXPECT_EQ(p->substeps(), 8);
  }
  // Y2 rougher than Y1 with equal currents: the beam tilts (tilt4 only).
  EXPECT_NE(tilt.beam_tilt(), 0.0);
  EXPECT_EQ(rigid.beam_tilt(), 0.0);
}

TEST(TwinPlant, BadInputLeavesTheStateAsItWas) {
  Tilt4Twin plant(Tilt4Params{}, all_effects(), 5e-4);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(plant.step({0.5, 0.5, 0.6}, 5e-4), PlantStatus::ok);
  const Tilt4State x = plant.base().state();
  const MachinePosition m = plant.machine_position();
  EXPECT_EQ(plant.step({std::nan(""), 0.0, 0.0}, 5e-4), PlantStatus::bad_input);
  EXPECT_EQ(plant.step({0.0, 0.0, 0.0}, -1.0), PlantStatus::bad_input);
  EXPECT_EQ(plant.base().state(), x);
  EXPECT_EQ(plant.machine_position().x, m.x);
}

TEST(TwinPlant, TheMeasuredStateIsTheSensorsAndTheTruthIsTheModel) {
  Tilt4Twin plant(Tilt4Params{}, all_effects(), 5e-4);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(plant.step({0.5, 0.5, 0.6}, 5e-4), PlantStatus::ok);
  const MachinePosition measured = plant.machine_position();
  const MachinePosition truth = plant.base().machine_position();
  EXPECT_NE(measured.x, truth.x);
  EXPECT_NEAR(measured.x / 1e-6, std::round(measured.x / 1e-6), 1e-6);  // whole counts
  // Within the modes, half a count and 6 noise deviations of the truth.
  EXPECT_LT(std::abs(measured.x - truth.x - plant.modal_displacement().x), 0.5e-6 + 6 * 5e-7);
}

TEST(TwinPlant, TooFewSubStepsForTheFrictionIsAConfigurationError) {
  TwinEffects e = all_effects();
  e.substeps = 1;
  EXPECT_THROW(Tilt4Twin(Tilt4Params{}, e, 5e-4), std::invalid_argument);
  EXPECT_NO_THROW(Tilt4Twin(Tilt4Params{}, all_effects(), 5e-4));
}

TEST(TwinPlant, InconsistentEffectsAreRefused) {
  TwinEffects e;
  e.friction[1] = AxisFriction{10.0, 5.0, 0.005, 0.0};  // stiction below Coulomb
  EXPECT_NE(effects_error(e), "");
  TwinEffects m;
  m.modes[0] = FlexibleMode{85.0, 1.0, 1e-3, 0.0};  // not underdamped
  EXPECT_NE(effects_error(m), "");
  EXPECT_EQ(effects_error(all_effects()), "");
}

}  // namespace
}  // namespace hdrive::twin
