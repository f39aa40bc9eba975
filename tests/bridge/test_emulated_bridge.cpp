// The whole bridge path on the emulated rig: homing, closed loop against a directly stepped
// plant model, every interlock (trip, latch, reset, enable), inactive-source mode, and no
// allocation per sample.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "hdrive/bridge/bridge_node.h"
#include "hdrive/bridge/emulated_device.h"
#include "../support/alloc_counter.h"
#include "hdrive/model/plant.h"

namespace hdrive::bridge {
namespace {

using signals::Lifecycle;
namespace flags = signals::flags;

const std::string kConfigPath = std::string(HDRIVE_SOURCE_DIR) + "/deploy/bridge-emulated.yaml";

/// An emulated rig (Rigid3Plant at link state `start`) with a configured, homed bridge on it.
struct Rig {
  explicit Rig(BridgeConfig c = load_bridge_config(kConfigPath), LinkState start = {})
      : config(c), device(make_plant(start), config), node(device, config) {
    EXPECT_EQ(node.on_configure(), BridgeStatus::ok);
  }
  static std::unique_ptr<Plant> make_plant(const LinkState& start) {
    auto p = std::make_unique<Rigid3Plant>(Rigid3Params{});
    p->reset(start);
    return p;
  }
  void home_and_activate() {
    ASSERT_EQ(node.home(), BridgeStatus::ok);
    ASSERT_EQ(node.on_activate(), BridgeStatus::ok);
  }

  /// One sample: read, answer it with `current` (unless `send` is false), write, hold.
  signals::MeasuredState cycle(const MachineCurrents& current, bool send = true, std::uint64_t age = 0) {
    signals::MeasuredState m;
    last_read = node.read(m);
    if (send) {
      signals::CurrentCommand c;
      c.seq = ++command_seq;
      c.t = m.t;
      c.measured_seq = m.seq - age;
      c.enable = true;
      c.i_x = current.i_x;
      c.i_y1 = current.i_y1;
      c.i_y2 = current.i_y2;
      last_command = node.command(c);
    }
    EXPECT_EQ(node.write(), BridgeStatus::ok);
    EXPECT_EQ(node.hold_period(), BridgeStatus::ok);
    return m;
  }

  BridgeConfig config;
  EmulatedDevice device;
  BridgeNode node;
  std::uint64_t command_seq = 0;
  BridgeStatus last_read = BridgeStatus::ok;
  BridgeStatus last_command = BridgeStatus::ok;
};

/// The current an amplifier delivers for a requested current, written out from the documented
/// conversion chain (volts = sign i / gain, offset-binary DAC, i = sign gain volts).
double quantised(double i, double gain, int sign, int bits, double v_min, double v_max) {
  const double lsb = (v_max - v_min) / std::pow(2.0, bits);
  const double code = std::round((sign * i / gain - v_min) / lsb);
  return sign * gain * (v_min + code * lsb);
}

/// Outputs safe: enable low, every DAC at exactly 0 V, and the plant gets no current.
void expect_safe(const Rig& r) {
  EXPECT_FALSE(r.node.amplifiers_enabled());
  EXPECT_FALSE(r.device.enable_line());
  for (int a = 0; a < kAmplifiers; ++a) EXPECT_EQ(r.device.dac_output(a), 0.0) << "amplifier " << a;
  const MachineCurrents i = r.device.amplifier_currents();
  EXPECT_EQ(i.i_x, 0.0);
  EXPECT_EQ(i.i_y1, 0.0);
  EXPECT_EQ(i.i_y2, 0.0);
}

const MachineCurrents kPush{0.4, 0.6, 0.6};

TEST(EmulatedBridge, RefusesPositionsAndEnableBeforeHoming) {
  Rig r;
  signals::MeasuredState m;
  EXPECT_EQ(r.node.read(m), BridgeStatus::not_homed);
  EXPECT_TRUE(std::isnan(m.x) && std::isnan(m.y1) && std::isnan(m.y2) && std::isnan(m.theta));
  EXPECT_TRUE(std::isnan(m.x_dot));
  EXPECT_EQ(m.source, signals::PlantSource::hardware);
  EXPECT_EQ(r.node.on_activate(), BridgeStatus::not_homed);
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::inactive);
}

TEST(EmulatedBridge, HomingMakesMeasuredPositionsEqualTheHomes) {
  // Start the plant away from the centre: the encoders show arbitrary counts; after homing the
  // bridge reports the configured homes, and afterwards home + the plant's displacement.
  LinkState start;
  start.q = Vec3{0.05, -0.04, 0.3};
  Rig r(load_bridge_config(kConfigPath), start);
  const MachinePosition p0 = r.device.plant().machine_position();
  ASSERT_EQ(r.node.home(), BridgeStatus::ok);
  signals::MeasuredState m;
  ASSERT_EQ(r.node.read(m), BridgeStatus::ok);
  EXPECT_DOUBLE_EQ(m.x, r.config.encoders[enc_x].home);
  EXPECT_DOUBLE_EQ(m.y1, r.config.encoders[enc_y1].home);
  EXPECT_DOUBLE_EQ(m.y2, r.config.encoders[enc_y2].home);
  EXPECT_DOUBLE_EQ(m.theta, r.config.encoders[enc_link].home);
  EXPECT_EQ(m.flags & flags::amp_enabled, 0u);

  ASSERT_EQ(r.node.on_activate(), BridgeStatus::ok);
  for (int k = 0; k < 100; ++k) r.cycle(kPush);
  ASSERT_EQ(r.node.read(m), BridgeStatus::ok);  // the sample after the last hold
  const MachinePosition p = r.device.plant().machine_position();
  const double count = 1.0 / r.config.encoders[enc_x].counts_per_unit;
  EXPECT_GT(p.y1 - p0.y1, 1000 * count);  // it moved
  EXPECT_NEAR(m.x - 0.3, p.x - p0.x, 1.5 * count);
  EXPECT_NEAR(m.y1 - 0.5, p.y1 - p0.y1, 1.5 * count);
  EXPECT_NEAR(m.y2 - 0.5, p.y2 - p0.y2, 1.5 * count);
  EXPECT_NEAR(m.theta, p.theta - p0.theta, 1.5 / r.config.encoders[enc_link].counts_per_unit);
}

TEST(EmulatedBridge, ConstantCurrentMovesThePlantAsTheModelPredicts) {
  Rig r;
  r.home_and_activate();
  Rigid3Plant reference{Rigid3Params{}};
  reference.reset(LinkState{});
  const BridgeConfig& c = r.config;
  const auto q = [&](double i, int a) {
    return quantised(i, c.amplifiers[a].gain, c.amplifiers[a].sign, c.dac.bits, c.dac.v_min, c.dac.v_max);
  };
  const MachineCurrents iq{q(kPush.i_x, amp_x), q(kPush.i_y1, amp_y1), q(kPush.i_y2, amp_y2)};
  EXPECT_NE(iq.i_x, kPush.i_x);  // the quantisation is visible at this resolution
  const double count = 1.0 / c.encoders[enc_x].counts_per_unit;
  const double link_count = 1.0 / c.encoders[enc_link].counts_per_unit;

  for (int k = 0; k < 400; ++k) {
    const signals::MeasuredState m = r.cycle(kPush);
    ASSERT_EQ(r.last_read, BridgeStatus::ok) << k;
    ASSERT_EQ(r.last_command, BridgeStatus::ok) << k;
    const MachinePosition p = reference.machine_position();
    ASSERT_NEAR(m.x, p.x, 1.5 * count) << k;
    ASSERT_NEAR(m.y1, p.y1, 1.5 * count) << k;
    ASSERT_NEAR(m.y2, p.y2, 1.5 * count) << k;
    ASSERT_NEAR(m.theta, p.theta, 1.5 * link_count) << k;
    EXPECT_EQ(m.flags, k == 0 ? 0u : flags::amp_enabled) << k;
    const MachineCurrents applied = r.device.amplifier_currents();
    ASSERT_DOUBLE_EQ(applied.i_x, iq.i_x);
    ASSERT_DOUBLE_EQ(applied.i_y1, iq.i_y1);
    ASSERT_EQ(reference.step(iq, c.period), PlantStatus::ok);
  }
  const MachinePosition p = reference.machine_position();
  EXPECT_GT(p.y1 - 0.5, 0.02);  // several centimetres: the comparison above is not vacuous
  EXPECT_GT(p.x - 0.3, 0.02);

  // Velocity estimate: within the filter's lag (tau + T) of the true rate under this
  // acceleration, plus the noise of one count.
  const MachinePosition v = reference.machine_velocity();
  signals::MeasuredState m;
  ASSERT_EQ(r.node.read(m), BridgeStatus::ok);
  const double a = std::exp(-2.0 * M_PI * c.velocity_cutoff * c.period);
  const double lag = a * c.period / (1.0 - a) + c.period;
  const double noise = 2.0 * (1.0 - a) / (c.encoders[enc_x].counts_per_unit * c.period);
  const double t = 400 * c.period;
  EXPECT_NEAR(m.y1_dot, v.y1, std::abs(v.y1) / t * lag + noise);
  EXPECT_NEAR(m.x_dot, v.x, std::abs(v.x) / t * lag + noise);
}

TEST(EmulatedBridge, CurrentsAreClampedToTheLimit) {
  Rig r;
  r.home_and_activate();
  r.cycle({6.0, -7.0, 2.0});  // within trip_current, beyond current_limit
  EXPECT_EQ(r.last_command, BridgeStatus::ok);
  EXPECT_EQ(r.node.output_currents().i_x, 5.0);
  EXPECT_EQ(r.node.output_currents().i_y1, -5.0);
  EXPECT_EQ(r.node.output_currents().i_y2, 2.0);
  const MachineCurrents i = r.device.amplifier_currents();
  EXPECT_NEAR(i.i_x, 5.0, 1e-3);
  EXPECT_NEAR(i.i_y1, -5.0, 1e-3);
}

/// Runs a few good samples, then `trip` (which must trip with `expected`), then checks the
/// latch, the reset and a new enable.
template <typename Trip, typename Clear>
void check_interlock(Rig& r, BridgeFault expected, std::uint32_t flag, Trip trip, Clear clear) {
  r.home_and_activate();
  for (int k = 0; k < 5; ++k) r.cycle(kPush);
  ASSERT_TRUE(r.device.enable_line());
  trip(r);
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::fault);
  EXPECT_EQ(r.node.fault(), expected) << to_string(r.node.fault());
  expect_safe(r);
  // Latched: good commands are ignored, outputs stay off, flags report it.
  for (int k = 0; k < 20; ++k) {
    const signals::MeasuredState m = r.cycle(kPush);
    EXPECT_EQ(r.last_command, BridgeStatus::ignored);
    EXPECT_EQ(m.flags & flags::amp_enabled, 0u);
    if (flag != 0) {
      EXPECT_NE(m.flags & flag, 0u) << "sample " << k;
    }
  }
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::fault);
  expect_safe(r);
  EXPECT_EQ(r.node.on_activate(), BridgeStatus::wrong_state);  // only reset leaves fault
  clear(r);
  ASSERT_EQ(r.node.reset(), BridgeStatus::ok);
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::inactive);  // not running again by itself
  r.cycle(kPush);
  EXPECT_EQ(r.last_command, BridgeStatus::ignored);
  expect_safe(r);
  ASSERT_EQ(r.node.on_activate(), BridgeStatus::ok);
  const signals::MeasuredState m = r.cycle(kPush);
  EXPECT_EQ(r.last_command, BridgeStatus::ok);
  EXPECT_EQ(m.flags & (flags::watchdog | flags::limit_switch | flags::amp_fault), 0u);
  EXPECT_TRUE(r.device.enable_line());
  EXPECT_GT(r.device.amplifier_currents().i_y1, 0.5);
}

const auto kNothing = [](Rig&) {};

TEST(EmulatedBridge, CommandTimeoutTripsAfterTheConfiguredPeriods) {
  Rig r;
  const int timeout = r.config.safety.command_timeout_periods;
  check_interlock(r, BridgeFault::command_timeout, flags::watchdog,
                  [timeout](Rig& rig) {
                    // The last command is held for `timeout` silent samples, then the amplifiers go off.
                    for (int k = 1; k <= timeout; ++k) {
                      rig.cycle({}, false);
                      ASSERT_EQ(rig.node.lifecycle(), Lifecycle::active) << k;
                      ASSERT_TRUE(rig.device.enable_line()) << k;
                    }
                    rig.cycle({}, false);
                    EXPECT_EQ(rig.last_read, BridgeStatus::tripped);
                  },
                  kNothing);
}

TEST(EmulatedBridge, LateCommandTrips) {
  Rig r;
  const std::uint64_t max_age = static_cast<std::uint64_t>(r.config.safety.max_command_age_periods);
  check_interlock(r, BridgeFault::late_command, flags::watchdog,
                  [max_age](Rig& rig) {
                    rig.cycle(kPush, true, max_age);  // as old as allowed
                    ASSERT_EQ(rig.last_command, BridgeStatus::ok);
                    rig.cycle(kPush, true, max_age + 1);
                    EXPECT_EQ(rig.last_command, BridgeStatus::tripped);
                  },
                  kNothing);
}

TEST(EmulatedBridge, CommandFromTheFutureTrips) {
  Rig r;
  r.home_and_activate();
  signals::MeasuredState m;
  r.node.read(m);
  signals::CurrentCommand c;
  c.measured_seq = m.seq + 1;
  c.enable = true;
  EXPECT_EQ(r.node.command(c), BridgeStatus::tripped);
  EXPECT_EQ(r.node.fault(), BridgeFault::late_command);
}

TEST(EmulatedBridge, NonFiniteCommandTrips) {
  Rig r;
  check_interlock(r, BridgeFault::non_finite_command, flags::watchdog,
                  [](Rig& rig) {
                    rig.cycle({0.1, std::nan(""), 0.1});
                    EXPECT_EQ(rig.last_command, BridgeStatus::tripped);
                  },
                  kNothing);
}

TEST(EmulatedBridge, OverLimitCommandTrips) {
  Rig r;
  check_interlock(r, BridgeFault::over_limit_command, flags::watchdog,
                  [](Rig& rig) {
                    rig.cycle({0.0, 0.0, -7.6});
                    EXPECT_EQ(rig.last_command, BridgeStatus::tripped);
                  },
                  kNothing);
}

/// A trip by a digital input, `set(rig, true)`; reset is refused until `set(rig, false)`.
template <typename Set>
void check_input_interlock(BridgeFault expected, std::uint32_t flag, Set set) {
  Rig r;
  check_interlock(r, expected, flag,
                  [set](Rig& rig) {
                    set(rig, true);
                    rig.cycle(kPush);
                    EXPECT_EQ(rig.last_read, BridgeStatus::tripped);
                    EXPECT_EQ(rig.node.reset(), BridgeStatus::inputs_tripped);  // still active
                  },
                  [set](Rig& rig) { set(rig, false); });
}

TEST(EmulatedBridge, LimitSwitchTripsAndResetNeedsItCleared) {
  // Y1 positive end.
  check_input_interlock(BridgeFault::limit_switch, flags::limit_switch,
                        [](Rig& rig, bool on) { rig.device.set_limit_switch(3, on); });
}

TEST(EmulatedBridge, AmplifierFaultTripsAndResetNeedsItCleared) {
  check_input_interlock(BridgeFault::amp_fault, flags::amp_fault,
                        [](Rig& rig, bool on) { rig.device.set_amp_fault(amp_x, on); });
}

TEST(EmulatedBridge, SoftPositionLimitTrips) {
  BridgeConfig c = load_bridge_config(kConfigPath);
  c.safety.position_max[amp_y1] = 0.51;
  c.safety.position_max[amp_y2] = 0.51;
  Rig r(c);
  r.home_and_activate();
  int k = 0;
  for (; k < 2000 && r.node.lifecycle() == Lifecycle::active; ++k) r.cycle(kPush);
  ASSERT_EQ(r.node.lifecycle(), Lifecycle::fault);
  EXPECT_EQ(r.node.fault(), BridgeFault::position_limit);
  expect_safe(r);
  // It tripped on the first sample past the limit: the plant is barely beyond it.
  EXPECT_GT(r.device.plant().machine_position().y1, 0.51);
  EXPECT_LT(r.device.plant().machine_position().y1, 0.512);
  // Still outside: the flag stays, the latch holds.
  const signals::MeasuredState m = r.cycle(kPush);
  EXPECT_NE(m.flags & flags::limit_switch, 0u);
}

TEST(EmulatedBridge, DeviceErrorTrips) {
  Rig r;
  check_interlock(r, BridgeFault::device_error, 0,
                  [](Rig& rig) {
                    rig.device.set_io_error(true);
                    signals::MeasuredState m;
                    EXPECT_EQ(rig.node.read(m), BridgeStatus::device_error);
                    rig.device.set_io_error(false);
                    rig.node.write();
                    rig.node.hold_period();
                  },
                  kNothing);
}

TEST(EmulatedBridge, FirstFaultIsKept) {
  Rig r;
  r.home_and_activate();
  r.cycle(kPush);
  r.cycle({std::nan(""), 0.0, 0.0});
  r.device.set_amp_fault(amp_y2, true);
  r.cycle(kPush);
  EXPECT_EQ(r.node.fault(), BridgeFault::non_finite_command);
}

TEST(EmulatedBridge, InactiveSourceAppliesNoCurrentAndDoesNotTrip) {
  Rig r;
  r.home_and_activate();
  for (int k = 0; k < 5; ++k) r.cycle(kPush);
  ASSERT_TRUE(r.device.enable_line());
  r.node.set_source_active(false);
  const MachinePosition before = r.device.plant().machine_position();
  for (int k = 0; k < 5 * r.config.safety.command_timeout_periods; ++k) {
    const signals::MeasuredState m = r.cycle(kPush, k % 2 == 0);
    EXPECT_NE(m.flags & flags::inactive, 0u);
    EXPECT_EQ(m.flags & flags::amp_enabled, 0u);
    if (k % 2 == 0) {
      EXPECT_EQ(r.last_command, BridgeStatus::ignored);
    }
    expect_safe(r);
  }
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::active);  // silence is expected while inactive
  EXPECT_GT(r.device.plant().machine_position().y1, before.y1);  // coasting, no current
  r.node.set_source_active(true);
  const signals::MeasuredState m = r.cycle(kPush);
  EXPECT_EQ(m.flags & flags::inactive, 0u);
  EXPECT_EQ(r.last_command, BridgeStatus::ok);
  EXPECT_TRUE(r.device.enable_line());
}

TEST(EmulatedBridge, CommandWithEnableFalseGivesZeroVoltsWithoutFault) {
  Rig r;
  r.home_and_activate();
  r.cycle(kPush);
  signals::MeasuredState m;
  r.node.read(m);
  signals::CurrentCommand c;
  c.measured_seq = m.seq;
  c.enable = false;
  c.i_y1 = 1.0;
  EXPECT_EQ(r.node.command(c), BridgeStatus::ok);
  r.node.write();
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::active);
  expect_safe(r);
}

TEST(EmulatedBridge, LifecycleTransitions) {
  Rig r;
  EXPECT_EQ(r.node.on_configure(), BridgeStatus::wrong_state);
  EXPECT_EQ(r.node.on_deactivate(), BridgeStatus::wrong_state);
  EXPECT_EQ(r.node.reset(), BridgeStatus::wrong_state);
  r.home_and_activate();
  EXPECT_EQ(r.node.home(), BridgeStatus::wrong_state);  // not while the amplifiers may be on
  r.cycle(kPush);
  EXPECT_EQ(r.node.on_deactivate(), BridgeStatus::ok);
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::inactive);
  expect_safe(r);
  r.node.on_error(BridgeFault::device_error);
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::fault);
  EXPECT_EQ(r.node.on_cleanup(), BridgeStatus::ok);
  EXPECT_EQ(r.node.lifecycle(), Lifecycle::unconfigured);
  EXPECT_FALSE(r.device.is_open());
  EXPECT_FALSE(r.node.homed());
  signals::MeasuredState m;
  EXPECT_EQ(r.node.read(m), BridgeStatus::wrong_state);
}

TEST(EmulatedBridge, PerSampleCallsDoNotAllocate) {
  Rig r;
  r.home_and_activate();
  r.cycle(kPush);
  const std::size_t before = hdrive::testing::thread_allocations();
  for (int k = 0; k < 200; ++k) r.cycle(kPush);
  r.device.set_limit_switch(0, true);
  for (int k = 0; k < 20; ++k) r.cycle(kPush);  // through a trip and the latched state
  EXPECT_EQ(hdrive::testing::thread_allocations(), before);
}

TEST(EmulatedBridge, Tilt4PlantRunsBehindTheSameBridgeAndTheSkewLimitTrips) {
  BridgeConfig c = load_bridge_config(kConfigPath);
  c.emulated.plant = "tilt4";
  auto plant = std::make_unique<Tilt4Plant>(Tilt4Params{});
  plant->reset(LinkState{});
  EmulatedDevice device(std::move(plant), c);
  BridgeNode node(device, c);
  ASSERT_EQ(node.on_configure(), BridgeStatus::ok);
  ASSERT_EQ(node.home(), BridgeStatus::ok);
  ASSERT_EQ(node.on_activate(), BridgeStatus::ok);
  double skew = 0.0;
  double previous_skew = 0.0;
  for (int k = 0; k < 4000 && node.lifecycle() == Lifecycle::active; ++k) {
    signals::MeasuredState m;
    node.read(m);
    previous_skew = skew;
    skew = std::abs(m.y1 - m.y2);
    // Opposite Y currents turn the beam: Y1 and Y2 part.
    signals::CurrentCommand cmd;
    cmd.measured_seq = m.seq;
    cmd.enable = true;
    cmd.i_y1 = 1.0;
    cmd.i_y2 = -1.0;
    node.command(cmd);
    node.write();
    node.hold_period();
  }
  ASSERT_EQ(node.lifecycle(), Lifecycle::fault);
  EXPECT_EQ(node.fault(), BridgeFault::skew_limit);
  // It tripped on the first sample whose measured skew exceeded the limit.
  EXPECT_GT(skew, c.safety.max_skew);
  EXPECT_LE(previous_skew, c.safety.max_skew);
  EXPECT_GT(previous_skew, 0.8 * c.safety.max_skew);
  EXPECT_FALSE(device.enable_line());
}

}  // namespace
}  // namespace hdrive::bridge
