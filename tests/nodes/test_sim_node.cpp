// SimNode: sample clock, zero-order hold of commands, the watchdog, refusal of bad commands, and
// what it reports of the plant (checked against the same plant stepped directly).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "hdrive/model/plant.h"
#include "hdrive/nodes/sim_node.h"

namespace hdrive::nodes {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A plant that records the currents it is stepped with and can be told to fail.
class RecordingPlant final : public Plant {
 public:
  explicit RecordingPlant(std::vector<MachineCurrents>* log) : log_(log) {}
  PlantStatus step(const MachineCurrents& u, double) override {
    log_->push_back(u);
    return status;
  }
  MachinePosition machine_position() const override { return {0.3, 0.5, 0.5, 0.0}; }
  MachinePosition machine_velocity() const override { return {}; }
  LinkState link_state() const override { return {}; }
  void reset(const LinkState&) override {}
  int substeps() const override { return 1; }
  std::uint32_t end_stops() const override { return 0; }
  PlantStatus status = PlantStatus::ok;

 private:
  std::vector<MachineCurrents>* log_;
};

signals::CurrentCommand command(double i_x, double i_y1, double i_y2, bool enable = true) {
  signals::CurrentCommand c;
  c.enable = enable;
  c.i_x = i_x;
  c.i_y1 = i_y1;
  c.i_y2 = i_y2;
  return c;
}

struct Recorded {
  std::vector<MachineCurrents> steps;
  RecordingPlant* plant = nullptr;
  std::unique_ptr<SimNode> node;
  explicit Recorded(const SimNodeConfig& c = {}) {
    auto p = std::make_unique<RecordingPlant>(&steps);
    plant = p.get();
    node = std::make_unique<SimNode>(std::move(p), c);
  }
};

bool is_zero(const MachineCurrents& i) { return i.i_x == 0.0 && i.i_y1 == 0.0 && i.i_y2 == 0.0; }

TEST(SimNode, RejectsInvalidConfiguration) {
  std::vector<MachineCurrents> log;
  EXPECT_THROW(SimNode(nullptr, SimNodeConfig{}), std::invalid_argument);
  for (auto bad : {SimNodeConfig{0.0}, SimNodeConfig{-1e-3}, SimNodeConfig{kNaN}, SimNodeConfig{5e-4, 0},
                   SimNodeConfig{5e-4, 10, 0.0}, SimNodeConfig{5e-4, 10, kNaN}}) {
    EXPECT_THROW(SimNode(std::make_unique<RecordingPlant>(&log), bad), std::invalid_argument);
  }
}

TEST(SimNode, SeqAndTimeAdvanceExactly) {
  SimNodeConfig c;
  c.period = 1.0 / 3000.0;
  Recorded r(c);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const auto m = r.node->measure();
    ASSERT_EQ(m.seq, k);
    ASSERT_EQ(m.t, static_cast<double>(k) * c.period);  // no accumulated rounding
    ASSERT_EQ(r.node->truth().seq, k);
    ASSERT_EQ(r.node->truth().t, m.t);
    ASSERT_EQ(m.source, signals::PlantSource::sim);
    (void)r.node->apply(command(0.1, 0.1, 0.1));
    ASSERT_TRUE(r.node->advance());
  }
  r.node->reset(LinkState{});
  EXPECT_EQ(r.node->measure().seq, 0u);
  EXPECT_EQ(r.node->measure().t, 0.0);
  EXPECT_TRUE(is_zero(r.node->held_currents()));
}

TEST(SimNode, AmplifiersOffUntilTheFirstCommand) {
  Recorded r;
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(r.node->advance());
  for (const auto& i : r.steps) EXPECT_TRUE(is_zero(i));
  EXPECT_FALSE(r.node->watchdog_tripped());
  EXPECT_EQ(r.node->measure().flags & signals::flags::amp_enabled, 0u);
}

TEST(SimNode, HoldsTheCommandAndWatchdogZeroesAfterWatchdogPeriods) {
  for (int w : {1, 3, 10}) {
    SimNodeConfig c;
    c.watchdog_periods = w;
    Recorded r(c);
    ASSERT_EQ(r.node->apply(command(0.5, -1.0, 1.5)), CommandRejection::none);
    EXPECT_NE(r.node->measure().flags & signals::flags::amp_enabled, 0u);
    EXPECT_EQ(r.node->truth().i_y2, 1.5);
    for (int k = 0; k < w + 5; ++k) ASSERT_TRUE(r.node->advance());
    // Period 0 had its command; periods 1..w-1 hold it (w-1 samples missing); the period of
    // sample w, the w-th without a command, runs at zero current.
    for (int k = 0; k < w + 5; ++k) {
      const MachineCurrents& i = r.steps[static_cast<std::size_t>(k)];
      if (k < w) {
        EXPECT_EQ(i.i_x, 0.5) << "w " << w << " period " << k;
        EXPECT_EQ(i.i_y1, -1.0);
        EXPECT_EQ(i.i_y2, 1.5);
      } else {
        EXPECT_TRUE(is_zero(i)) << "w " << w << " period " << k;
      }
    }
    EXPECT_TRUE(r.node->watchdog_tripped());
    EXPECT_NE(r.node->measure().flags & signals::flags::watchdog, 0u);
    EXPECT_EQ(r.node->measure().flags & signals::flags::amp_enabled, 0u);
    EXPECT_TRUE(is_zero(r.node->held_currents()));
    // A new command clears the watchdog and is applied.
    EXPECT_EQ(r.node->apply(command(0.2, 0.2, 0.2)), CommandRejection::none);
    EXPECT_FALSE(r.node->watchdog_tripped());
    ASSERT_TRUE(r.node->advance());
    EXPECT_EQ(r.steps.back().i_x, 0.2);
  }
}

TEST(SimNode, CommandsEverySampleNeverTripTheWatchdog) {
  SimNodeConfig c;
  c.watchdog_periods = 1;
  Recorded r(c);
  for (int k = 0; k < 100; ++k) {
    (void)r.node->apply(command(0.1, 0.2, 0.3));
    ASSERT_TRUE(r.node->advance());
    ASSERT_FALSE(r.node->watchdog_tripped());
    ASSERT_EQ(r.steps.back().i_y2, 0.3);
  }
}

TEST(SimNode, NonFiniteOrOverLimitCommandsAreNotApplied) {
  SimNodeConfig c;
  c.current_limit = 4.0;
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    signals::CurrentCommand cmd;
    CommandRejection why;
  };
  const Case cases[] = {
      {command(kNaN, 0.1, 0.1), CommandRejection::non_finite},
      {command(0.1, inf, 0.1), CommandRejection::non_finite},
      {command(0.1, 0.1, -inf), CommandRejection::non_finite},
      {command(4.0001, 0.1, 0.1), CommandRejection::over_limit},
      {command(0.1, -4.0001, 0.1), CommandRejection::over_limit},
      {command(0.1, 0.1, 1e300), CommandRejection::over_limit},
      {command(5.0, kNaN, 0.0), CommandRejection::non_finite},  // the worse reason wins
  };
  for (const Case& k : cases) {
    Recorded r(c);
    ASSERT_EQ(r.node->apply(command(1.0, 1.0, 1.0)), CommandRejection::none);
    ASSERT_TRUE(r.node->advance());
    EXPECT_EQ(r.node->apply(k.cmd), k.why);
    EXPECT_TRUE(is_zero(r.node->held_currents()));
    EXPECT_EQ(r.node->measure().flags & signals::flags::amp_enabled, 0u);
    ASSERT_TRUE(r.node->advance());
    EXPECT_TRUE(is_zero(r.steps.back()));
    const auto t = r.node->truth();
    EXPECT_EQ(t.i_x, 0.0);
    EXPECT_EQ(t.i_y1, 0.0);
  }
  // Exactly at the limit is applied.
  Recorded r(c);
  EXPECT_EQ(r.node->apply(command(-4.0, 4.0, 0.0)), CommandRejection::none);
  ASSERT_TRUE(r.node->advance());
  EXPECT_EQ(r.steps.back().i_y1, 4.0);
}

TEST(SimNode, DisabledCommandAppliesZeroCurrent) {
  Recorded r;
  EXPECT_EQ(r.node->apply(command(1.0, 1.0, 1.0, false)), CommandRejection::none);
  ASSERT_TRUE(r.node->advance());
  EXPECT_TRUE(is_zero(r.steps.back()));
  EXPECT_EQ(r.node->measure().flags & signals::flags::amp_enabled, 0u);
}

TEST(SimNode, PlantFailureZeroesTheCurrentsAndReportsIt) {
  Recorded r;
  (void)r.node->apply(command(1.0, 1.0, 1.0));
  r.plant->status = PlantStatus::diverged;
  EXPECT_FALSE(r.node->advance());
  EXPECT_TRUE(is_zero(r.node->held_currents()));
  EXPECT_EQ(r.node->seq(), 1u);  // the clock still advances
}

/// The node's measurement and truth are the plant's, stepped with the commanded currents.
template <typename PlantT, typename Params>
void expect_matches_direct_plant(const Params& params, const LinkState& x0) {
  SimNodeConfig c;
  PlantT direct(params);
  direct.reset(x0);
  SimNode node(std::make_unique<PlantT>(params), c);
  node.reset(x0);
  for (int k = 0; k < 400; ++k) {
    const double s = std::sin(0.01 * k);
    const MachineCurrents u{0.8 * s, 1.0 + 0.5 * s, 1.0 - 0.5 * s};  // Y1 != Y2: tilts the tilt4 beam
    (void)node.apply(command(u.i_x, u.i_y1, u.i_y2));
    const auto t = node.truth();
    const LinkState ls = direct.link_state();
    ASSERT_EQ(t.r_x, ls.q(0));
    ASSERT_EQ(t.r_y, ls.q(1));
    ASSERT_EQ(t.theta, ls.q(2));
    ASSERT_EQ(t.theta_dot, ls.q_dot(2));
    ASSERT_EQ(t.i_y1, u.i_y1);
    const auto m = node.measure();
    const MachinePosition p = direct.machine_position();
    ASSERT_EQ(m.x, p.x);
    ASSERT_EQ(m.y1, p.y1);
    ASSERT_EQ(m.y2, p.y2);
    ASSERT_EQ(m.theta, p.theta);
    ASSERT_EQ(m.y1_dot, direct.machine_velocity().y1);
    ASSERT_EQ(m.flags & signals::flags::limit_switch, 0u);  // inside the travel: no stop touched
    if constexpr (std::is_same_v<PlantT, Tilt4Plant>) {
      ASSERT_EQ(t.phi, direct.state()(1));
      ASSERT_EQ(t.phi_dot, direct.state()(5));
    } else {
      ASSERT_EQ(t.phi, 0.0);
      ASSERT_EQ(t.phi_dot, 0.0);
    }
    ASSERT_TRUE(node.advance());
    ASSERT_EQ(direct.step(u, c.period), PlantStatus::ok);
  }
}

TEST(SimNode, Rigid3ReportsThePlantAndNoTilt) {
  LinkState x0;
  x0.q = Vec3{0.1, -0.05, 0.4};
  x0.q_dot = Vec3{0.0, 0.0, 2.0};
  expect_matches_direct_plant<Rigid3Plant>(Rigid3Params{}, x0);
}

TEST(SimNode, Tilt4ReportsTheBeamTilt) {
  LinkState x0;
  x0.q = Vec3{0.1, -0.05, 0.4};
  expect_matches_direct_plant<Tilt4Plant>(Tilt4Params{}, x0);
  // Unequal Y forces do tilt the beam: phi is reported, not a constant zero.
  SimNode node(std::make_unique<Tilt4Plant>(Tilt4Params{}), SimNodeConfig{});
  node.reset(x0);
  for (int k = 0; k < 200; ++k) {
    (void)node.apply(command(0.0, 1.0, -1.0));
    ASSERT_TRUE(node.advance());
  }
  // Y1 pushed +, Y2 pushed -: (B.15)'s phi row is +8.57 rad/s^2 per A for Y1, -8.57 for Y2,
  // so phi'' ~ 17.1 rad/s^2 and after 0.1 s phi ~ 0.5 * 17.1 * 0.01 ~ 0.086 rad.
  const auto t = node.truth();
  EXPECT_NEAR(t.phi, 0.5 * 2 * 8.571 * 0.1 * 0.1, 0.01);
  EXPECT_NEAR(t.phi_dot, 2 * 8.571 * 0.1, 0.1);
}

/// Some machine coordinate on an end stop (to rounding; a moving axis is millimetres away).
bool on_a_stop(const signals::MeasuredState& m, const MachineTravel& t) {
  const auto on = [](double v, double stop) { return std::abs(v - stop) < 1e-12; };
  return on(m.x, t.x_min) || on(m.x, t.x_max) || on(m.y1, t.y_min) || on(m.y1, t.y_max) || on(m.y2, t.y_min) ||
         on(m.y2, t.y_max);
}

template <typename PlantT, typename Params>
void expect_limit_switch_on_the_stops(const Params& params) {
  // The intruder of issue 12: 5 A (the limit, accepted) on every motor, then -5 A. The measured
  // machine never leaves the travel and carries limit_switch exactly while on a stop.
  const MachineTravel t;
  SimNode node(std::make_unique<PlantT>(params), SimNodeConfig{});
  node.reset(LinkState{});
  int flagged = 0;
  for (double i : {5.0, -5.0}) {
    for (int k = 0; k < 4000; ++k) {
      const auto m = node.measure();
      ASSERT_TRUE(t.x_min <= m.x && m.x <= t.x_max && t.y_min <= m.y1 && m.y1 <= t.y_max && t.y_min <= m.y2 &&
                  m.y2 <= t.y_max)
          << k;
      const bool flag = (m.flags & signals::flags::limit_switch) != 0;
      ASSERT_EQ(flag, on_a_stop(m, t)) << "i = " << i << " A, sample " << k;
      flagged += flag ? 1 : 0;
      ASSERT_EQ(node.apply(command(i, i, i)), CommandRejection::none);
      ASSERT_TRUE(node.advance());
    }
    EXPECT_NE(node.measure().flags & signals::flags::limit_switch, 0u);  // pressed on the stops
  }
  EXPECT_GT(flagged, 0);
  node.reset(LinkState{});
  EXPECT_EQ(node.measure().flags & signals::flags::limit_switch, 0u);
}

TEST(SimNode, FlagsLimitSwitchWhileAPlantEndStopIsTouched) {
  expect_limit_switch_on_the_stops<Rigid3Plant>(Rigid3Params{});
  expect_limit_switch_on_the_stops<Tilt4Plant>(Tilt4Params{});
}

}  // namespace
}  // namespace hdrive::nodes
