// Rigid3Plant / Tilt4Plant behind the Plant interface.
#include "hdrive/model/plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "../support/alloc_counter.h"
#include "random_state.h"

namespace hdrive {
namespace {

LinkState start() { return LinkState{Vec3{0.16, 0.24, 1.5}, Vec3{0.1, -0.2, 3.0}}; }

std::vector<std::unique_ptr<Plant>> both(int substeps, const MachineTravel& travel = {}) {
  std::vector<std::unique_ptr<Plant>> plants;
  plants.push_back(std::make_unique<Rigid3Plant>(Rigid3Params{}, MachineGeometry{}, substeps, travel));
  plants.push_back(std::make_unique<Tilt4Plant>(Tilt4Params{}, MachineGeometry{}, substeps, travel));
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

// End stops (plant.h).

constexpr double kPeriod = 5e-4;     // the simulator's default control period (2 kHz) [s]
constexpr int kTwoSeconds = 4000;    // periods
// A spinning link off zero angle: its reaction forces make tilt4's beam tilt, so Y1 and Y2 part.
LinkState spinning() { return LinkState{Vec3{0.0, 0.0, 0.3}, Vec3{0.0, 0.0, 3.0}}; }

::testing::AssertionResult inside(const MachinePosition& m, const MachineTravel& t) {
  if (t.x_min <= m.x && m.x <= t.x_max && t.y_min <= m.y1 && m.y1 <= t.y_max && t.y_min <= m.y2 &&
      m.y2 <= t.y_max) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << std::setprecision(17) << "X " << m.x << ", Y1 " << m.y1 << ", Y2 "
                                       << m.y2 << " outside the travel";
}

/// The largest rate of an axis into a stop it touched (end_stop bits), 0 when none moves into one.
double rate_into_stops(std::uint32_t stops, const MachinePosition& v) {
  double r = 0.0;
  if (stops & end_stop::x_max) r = std::max(r, v.x);
  if (stops & end_stop::x_min) r = std::max(r, -v.x);
  if (stops & end_stop::y1_max) r = std::max(r, v.y1);
  if (stops & end_stop::y1_min) r = std::max(r, -v.y1);
  if (stops & end_stop::y2_max) r = std::max(r, v.y2);
  if (stops & end_stop::y2_min) r = std::max(r, -v.y2);
  return r;
}

TEST(PlantEndStops, FullCurrentEitherWayNeverLeavesTheTravel) {
  // The intruder: 5 A on every motor. Unstopped, 2 s of it would carry r_x some 45 m
  // (k_m 5 A / m_x = 22.8 m/s^2). The rig's travel and one whose bounds are not exact sums of the
  // centres (the stop must round onto the bound, not an ulp past it); 1 and 4 sub-steps.
  const MachineTravel odd{0.013, 0.587, 0.071, 0.933};
  for (const MachineTravel& t : {MachineTravel{}, odd}) {
    for (int n : {1, 4}) {
      for (auto& plant : both(n, t)) {
        plant->reset(spinning());
        for (double i : {5.0, -5.0}) {
          for (int k = 0; k < kTwoSeconds; ++k) {
            ASSERT_EQ(plant->step(MachineCurrents{i, i, i}, kPeriod), PlantStatus::ok);
            ASSERT_TRUE(inside(plant->machine_position(), t)) << "i = " << i << " A, period " << k;
            ASSERT_EQ(rate_into_stops(plant->end_stops(), plant->machine_velocity()), 0.0) << k;
            if (i < 0.0 && k == 199) {
              // 0.1 s after the force reversed, every axis has left its stop.
              const MachinePosition m = plant->machine_position();
              const MachinePosition v = plant->machine_velocity();
              EXPECT_EQ(plant->end_stops(), 0u);
              EXPECT_LT(m.x, t.x_max);
              EXPECT_LT(m.y1, t.y_max);
              EXPECT_LT(m.y2, t.y_max);
              EXPECT_LT(v.x, 0.0);
              EXPECT_LT(v.y1, 0.0);
              EXPECT_LT(v.y2, 0.0);
            }
          }
          // After 2 s every axis is pressed on the stop the current drives it to (+i_X drives X up,
          // +i_Y the Y sleds), on it to a few ulps, at rest.
          const bool up = i > 0.0;
          EXPECT_EQ(plant->end_stops(), up ? end_stop::x_max | end_stop::y1_max | end_stop::y2_max
                                           : end_stop::x_min | end_stop::y1_min | end_stop::y2_min);
          const MachinePosition m = plant->machine_position();
          const MachinePosition v = plant->machine_velocity();
          constexpr double ulps = 4 * std::numeric_limits<double>::epsilon();  // positions <= 1 m
          EXPECT_NEAR(m.x, up ? t.x_max : t.x_min, ulps);
          EXPECT_NEAR(m.y1, up ? t.y_max : t.y_min, ulps);
          EXPECT_NEAR(m.y2, up ? t.y_max : t.y_min, ulps);
          EXPECT_EQ(v.x, 0.0);
          EXPECT_EQ(v.y1, 0.0);
          EXPECT_EQ(v.y2, 0.0);
        }
      }
    }
  }
}

TEST(PlantEndStops, Tilt4OneSledOnItsStopTurnsTheBeamAboutIt) {
  // Y1 pushed a little harder than Y2: the beam tilts (phi > 0, Y1 ahead), Y1 reaches its stop
  // first and holds there while Y2 comes up, straightening the beam, until both are on the stop.
  const MachineTravel t;
  Tilt4Plant plant(Tilt4Params{}, MachineGeometry{}, 1, t);
  plant.reset(LinkState{});
  int y1_alone = 0;
  double phi_on_arrival = 0.0;
  for (int k = 0; k < kTwoSeconds; ++k) {
    ASSERT_EQ(plant.step(MachineCurrents{0.0, 1.0, 0.98}, kPeriod), PlantStatus::ok);
    const MachinePosition m = plant.machine_position();
    const MachinePosition v = plant.machine_velocity();
    ASSERT_TRUE(inside(m, t)) << k;
    if (plant.end_stops() == end_stop::y1_max) {
      if (y1_alone++ == 0) phi_on_arrival = plant.state()(1);
      ASSERT_EQ(v.y1, 0.0) << k;  // the pressed sled is at rest, exactly
      ASSERT_GT(v.y2, 0.0) << k;  // the other keeps coming
      ASSERT_LT(m.y2, m.y1) << k;
    }
  }
  EXPECT_GT(y1_alone, 0);
  EXPECT_GT(phi_on_arrival, 0.0);
  EXPECT_EQ(plant.end_stops(), end_stop::y1_max | end_stop::y2_max);
  EXPECT_NEAR(plant.state()(1), 0.0, 1e-15);  // both sleds on the stop: untilted to rounding
  EXPECT_EQ(plant.machine_velocity().y1, 0.0);
  EXPECT_EQ(plant.machine_velocity().y2, 0.0);
}

TEST(PlantEndStops, ARunInsideTheTravelIsBitIdenticalWithoutStops) {
  // A current A cos(w t) from rest swings an axis of mass m out by 2 F / (m w^2) and back. With
  // w = 2 pi 0.5 Hz, 0.48 A on each Y and 0.17 A on X: rigid3 Y 0.5 + 0.244 (m_x 16.3 kg per mean
  // amp) and X 0.3 + 0.245 m (m_y 10.5 kg); tilt4 Y 0.5 + 0.243 (59.5 kg, two motors) and
  // X 0.3 + 0.280 m (m_X + m_p 9.16 kg). Close to the stops (1.0, 0.6 m), never on them.
  const double w = 2.0 * M_PI * 0.5;
  for (int n : {1, 4}) {
    auto with = both(n);
    auto without = both(n, MachineTravel::unbounded());
    for (std::size_t j = 0; j < with.size(); ++j) {
      with[j]->reset(spinning());
      without[j]->reset(spinning());
      double y_max = 0.0;
      double x_max = 0.0;
      for (int k = 0; k < kTwoSeconds; ++k) {
        const double c = std::cos(w * k * kPeriod);
        const MachineCurrents u{0.17 * c, 0.48 * c, 0.48 * c};
        ASSERT_EQ(with[j]->step(u, kPeriod), PlantStatus::ok);
        ASSERT_EQ(without[j]->step(u, kPeriod), PlantStatus::ok);
        ASSERT_EQ(with[j]->end_stops(), 0u) << k;
        ASSERT_EQ(with[j]->link_state().q, without[j]->link_state().q) << k;
        ASSERT_EQ(with[j]->link_state().q_dot, without[j]->link_state().q_dot) << k;
        ASSERT_EQ(with[j]->machine_position().y2, without[j]->machine_position().y2) << k;
        y_max = std::max(y_max, with[j]->machine_position().y1);
        x_max = std::max(x_max, with[j]->machine_position().x);
      }
      EXPECT_GT(y_max, 0.7) << j;  // the run did travel (swings above, less the link's pull)
      EXPECT_GT(x_max, 0.5) << j;
    }
  }
}

TEST(PlantEndStops, SteppingAgainstTheStopsDoesNotAllocate) {
  for (auto& plant : both(4)) {
    plant->reset(spinning());
    const std::size_t before = hdrive::testing::thread_allocations();
    for (int k = 0; k < kTwoSeconds; ++k) {
      (void)plant->step(MachineCurrents{5.0, 5.0, 4.0}, kPeriod);
    }
    EXPECT_EQ(hdrive::testing::thread_allocations(), before);
    EXPECT_NE(plant->end_stops(), 0u);  // the stop path did run
  }
}

TEST(PlantEndStops, RejectsAnEmptyTravel) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Rigid3Plant(Rigid3Params{}, MachineGeometry{}, 1, MachineTravel{0.6, 0.0, 0.0, 1.0}),
               std::invalid_argument);
  EXPECT_THROW(Tilt4Plant(Tilt4Params{}, MachineGeometry{}, 1, MachineTravel{0.0, 0.6, 0.5, 0.5}),
               std::invalid_argument);
  EXPECT_THROW(Rigid3Plant(Rigid3Params{}, MachineGeometry{}, 1, MachineTravel{nan, 0.6, 0.0, 1.0}),
               std::invalid_argument);
  EXPECT_NO_THROW(Tilt4Plant(Tilt4Params{}, MachineGeometry{}, 1, MachineTravel::unbounded()));
}

}  // namespace
}  // namespace hdrive
