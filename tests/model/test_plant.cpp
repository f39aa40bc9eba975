// Rigid3Plant / Tilt4Plant behind the Plant interface.
#include "hdrive/model/plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "random_state.h"

namespace hdrive {
namespace {

LinkState start() { return LinkState{Vec3{0.16, 0.24, 1.5}, Vec3{0.1, -0.2, 3.0}}; }

std::vector<std::unique_ptr<Plant>> both(int substeps) {
  std::vector<std::unique_ptr<Plant>> plants;
  plants.push_back(std::make_unique<Rigid3Plant>(Rigid3Params{}, MachineGeometry{}, substeps));
  plants.push_back(std::make_unique<Tilt4Plant>(Tilt4Params{}, MachineGeometry{}, substeps));
  return plants;
}

TEST(Plant, ResetSetsLinkStateAndMachinePositions) {
  const MachineGeometry g;
  for (auto& plant : both(1)) {
    plant->reset(start());
    EXPECT_LT((plant->link_state().q - start().q).norm(), 1e-15);
    EXPECT_LT((plant->link_state().q_dot - start().q_dot).norm(), 1e-15);
    const MachinePosition m = plant->machine_position();
    EXPECT_LT((link_from_machine(g, m) - start().q).norm(), 1e-15);
    EXPECT_LT((link_rate_from_machine(plant->machine_velocity()) - start().q_dot).norm(), 1e-15);
    EXPECT_DOUBLE_EQ(m.y1, m.y2);
  }
}

TEST(Plant, RejectsBadInputAndKeepsState) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& plant : both(2)) {
    plant->reset(start());
    EXPECT_EQ(plant->step(MachineCurrents{nan, 0.0, 0.0}, 1e-3), PlantStatus::bad_input);
    EXPECT_EQ(plant->step(MachineCurrents{}, 0.0), PlantStatus::bad_input);
    EXPECT_EQ(plant->step(MachineCurrents{}, -1e-3), PlantStatus::bad_input);
    EXPECT_EQ(plant->step(MachineCurrents{}, std::numeric_limits<double>::infinity()), PlantStatus::bad_input);
    EXPECT_EQ(plant->link_state().q, start().q);
    EXPECT_EQ(plant->step(MachineCurrents{0.1, 0.2, 0.2}, 1e-3), PlantStatus::ok);
    EXPECT_NE(plant->link_state().q, start().q);
  }
  EXPECT_THROW(Rigid3Plant(Rigid3Params{}, MachineGeometry{}, 0), std::invalid_argument);
  EXPECT_THROW(Tilt4Plant(Tilt4Params{}, MachineGeometry{}, -1), std::invalid_argument);
}

TEST(Plant, SubstepsConvergeAtFourthOrder) {
  // One control period of 20 ms with a fast link: error against 256 sub-steps shrinks ~16x per doubling.
  const MachineCurrents u{0.5, 1.0, 0.8};
  const auto run = [&](int n) {
    Tilt4Plant plant(Tilt4Params{}, MachineGeometry{}, n);
    plant.reset(LinkState{Vec3{0.0, 0.0, 0.3}, Vec3{0.0, 0.0, 40.0}});
    EXPECT_EQ(plant.step(u, 0.02), PlantStatus::ok);
    return plant.state();
  };
  const Tilt4State ref = run(256);
  const double e4 = (run(4) - ref).norm();
  const double e8 = (run(8) - ref).norm();
  const double e16 = (run(16) - ref).norm();
  EXPECT_NEAR(std::log2(e4 / e8), 4.0, 0.5);
  EXPECT_NEAR(std::log2(e8 / e16), 4.0, 0.5);
}

TEST(Plant, Rigid3MachinePositionFollowsModel) {
  // Constant currents from rest with the link at theta = 0 (no link torque from i_Y):
  // r_x = k_m i_Y t^2 / (2 m_x) exactly, since theta'' stays zero while r_y'' = 0 too at i_X = 0.
  const Rigid3Params p;
  const MachineGeometry g;
  Rigid3Plant plant(p, g, 1);
  plant.reset(LinkState{});
  const double i_y = 0.7;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(plant.step(MachineCurrents{0.0, i_y, i_y}, 1e-3), PlantStatus::ok);
  }
  const double t = 0.1;
  const double r_x = p.k_m * i_y * t * t / (2 * p.m_x);
  EXPECT_NEAR(plant.machine_position().y1, g.y_centre + r_x, 1e-12);
  EXPECT_NEAR(plant.machine_position().x, g.x_centre, 1e-15);
  EXPECT_NEAR(plant.machine_velocity().y2, p.k_m * i_y * t / p.m_x, 1e-12);
}

TEST(Plant, Tilt4TiltsWithUnequalYCurrents) {
  Tilt4Plant plant(Tilt4Params{}, MachineGeometry{}, 1);
  plant.reset(LinkState{});
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(plant.step(MachineCurrents{0.0, 0.1, -0.1}, 1e-3), PlantStatus::ok);
  }
  const MachinePosition m = plant.machine_position();
  EXPECT_GT(m.y1, m.y2);
  EXPECT_GT(plant.state()(1), 0.0);
}

}  // namespace
}  // namespace hdrive
