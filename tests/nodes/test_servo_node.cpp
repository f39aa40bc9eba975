// ServoNode: amplifier enable, holding on missing/stale/invalid set-points, faults on bad or
// missing samples and recovery, ideal pass-through, and a seeded fuzz of hostile inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hdrive/model/rigid3.h"
#include "hdrive/nodes/servo_node.h"

namespace hdrive::nodes {
namespace {

namespace st = signals::servo_status;
constexpr double kPeriod = 5e-4;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ServoNodeConfig config(ServoMode mode = ServoMode::vimfc) {
  ServoNodeConfig c;
  c.loop = default_servo_loop3_config(Rigid3Params{}, kPeriod);
  c.mode = mode;
  return c;
}

signals::MeasuredState measured(std::uint64_t seq, double x = 0.3, double y = 0.5) {
  signals::MeasuredState m;
  m.seq = seq;
  m.t = static_cast<double>(seq) * kPeriod;
  m.x = x;
  m.y1 = m.y2 = y;
  return m;
}

signals::ServoSetpoint setpoint(std::uint64_t measured_seq, double x, double y, double i_ff = 0.0) {
  signals::ServoSetpoint s;
  s.measured_seq = measured_seq;
  s.enable = s.valid = true;
  s.x_pos = x;
  s.y1_pos = s.y2_pos = y;
  s.x_i_ff = i_ff;
  s.y1_i_ff = s.y2_i_ff = -i_ff;
  return s;
}

void expect_off(const ServoNodeOutput& out) {
  EXPECT_FALSE(out.command.enable);
  EXPECT_EQ(out.command.i_x, 0.0);
  EXPECT_EQ(out.command.i_y1, 0.0);
  EXPECT_EQ(out.command.i_y2, 0.0);
}

/// Drives a servo with a set-point 1 mm ahead of a rig standing still for n samples.
struct Driven {
  ServoNode servo{config()};
  std::uint64_t seq = 0;
  ServoNodeOutput last{};
  void run(int n, double x_target = 0.301) {
    for (int i = 0; i < n; ++i, ++seq) {
      const auto sp = setpoint(seq, x_target, 0.5);
      last = servo.on_sample(measured(seq), &sp);
    }
  }
};

TEST(ServoNode, AmplifiersOffUntilASetpointEnables) {
  ServoNode servo(config());
  for (std::uint64_t k = 0; k < 5; ++k) {
    const auto out = servo.on_sample(measured(k), nullptr);
    expect_off(out);
    EXPECT_EQ(out.command.measured_seq, k);
  }
  signals::ServoSetpoint off = setpoint(5, 0.31, 0.5, 1.0);
  off.enable = false;
  expect_off(servo.on_sample(measured(5), &off));
  EXPECT_FALSE(servo.faulted());
  const auto on = setpoint(6, 0.31, 0.5);
  const auto out = servo.on_sample(measured(6), &on);
  EXPECT_TRUE(out.command.enable);
  // 1 cm of X error: the servo pushes +X (a positive i_x accelerates +X, types.h).
  EXPECT_GT(out.command.i_x, 0.0);
  EXPECT_NEAR(out.telemetry.e_x, 0.01, 1e-12);
  EXPECT_EQ(out.telemetry.i_x, out.command.i_x);
  // Disabling again switches off at once.
  expect_off(servo.on_sample(measured(7), &off));
}

TEST(ServoNode, HoldsWhereTheRigWasWhenSetpointsStop) {
  Driven d;
  d.run(50);
  ASSERT_TRUE(d.last.command.enable);
  ASSERT_FALSE(d.servo.holding());
  // Set-points stop; the rig is at x = 0.3 when holding begins, then drifts 2 mm.
  auto out = d.servo.on_sample(measured(d.seq++), nullptr);
  EXPECT_TRUE(d.servo.holding());
  EXPECT_TRUE(out.command.enable);
  EXPECT_TRUE(out.telemetry.status & st::holding);
  EXPECT_EQ(out.telemetry.e_x, 0.0);
  for (int i = 0; i < 20; ++i) out = d.servo.on_sample(measured(d.seq++, 0.302), nullptr);
  EXPECT_NEAR(out.telemetry.e_x, -0.002, 1e-15);  // hold target 0.3 - measured 0.302
  EXPECT_LT(out.command.i_x, 0.0);                  // pushes back towards the hold position
  EXPECT_NEAR(out.telemetry.e_y1, 0.0, 1e-15);
}

TEST(ServoNode, StaleSetpointHoldsAtTheTimeoutBoundary) {
  const int timeout = config().setpoint_timeout;
  for (int age : {0, timeout / 2, timeout, timeout + 1, 10 * timeout}) {
    Driven d;
    d.run(5);
    const std::uint64_t k = d.seq + 100;
    const auto sp = setpoint(k - static_cast<std::uint64_t>(age), 0.305, 0.5);
    const auto out = d.servo.on_sample(measured(k), &sp);
    const bool stale = age > timeout;
    EXPECT_EQ(d.servo.holding(), stale) << "age " << age;
    EXPECT_EQ((out.telemetry.status & st::holding) != 0, stale) << "age " << age;
    EXPECT_TRUE(out.command.enable);
    EXPECT_NEAR(out.telemetry.e_x, stale ? 0.0 : 0.005, 1e-15) << "age " << age;
  }
}

TEST(ServoNode, SetpointFromTheFutureIsNotUsed) {
  Driven d;
  d.run(5);
  const auto sp = setpoint(d.seq + 3, 0.305, 0.5);  // claims a sample not measured yet
  (void)d.servo.on_sample(measured(d.seq), &sp);
  EXPECT_TRUE(d.servo.holding());
}

TEST(ServoNode, InvalidOrNonFiniteSetpointHolds) {
  for (int field = -1; field < 12; ++field) {
    for (double bad : {kNaN, kInf, -kInf}) {
      Driven d;
      d.run(5);
      auto sp = setpoint(d.seq, 0.305, 0.5, 0.5);
      if (field < 0) {
        sp.valid = false;
      } else {
        double* fields[] = {&sp.x_pos, &sp.x_vel, &sp.x_acc, &sp.x_i_ff, &sp.y1_pos, &sp.y1_vel,
                            &sp.y1_acc, &sp.y1_i_ff, &sp.y2_pos, &sp.y2_vel, &sp.y2_acc, &sp.y2_i_ff};
        *fields[field] = bad;
      }
      const auto out = d.servo.on_sample(measured(d.seq), &sp);
      EXPECT_TRUE(d.servo.holding()) << "field " << field;
      EXPECT_TRUE(out.command.enable);
      EXPECT_TRUE(std::isfinite(out.command.i_x) && std::isfinite(out.command.i_y1) && std::isfinite(out.command.i_y2));
      EXPECT_EQ(out.telemetry.e_x, 0.0) << "holds where it is, ignoring the set-point";
      if (field < 0) break;
    }
  }
}

// A set-point beyond the supervisor's travel (travel_limit about the machine centre) holds where
// the rig is, in the servo itself (so hdrive simulate and the graph refuse alike); the ideal mode,
// which never drives to the positions, passes it.
TEST(ServoNode, SetpointBeyondTheTravelHolds) {
  const MachineGeometry g{};
  const double limit = ServoNodeConfig{}.travel_limit;
  for (const auto& [dx, dy] : {std::pair{limit + 1e-3, 0.0}, std::pair{0.0, -limit - 1e-3}}) {
    Driven d;
    d.run(5);
    const auto far = setpoint(d.seq, g.x_centre + dx, g.y_centre + dy);
    const auto out = d.servo.on_sample(measured(d.seq++), &far);
    EXPECT_TRUE(d.servo.refusing_travel());
    EXPECT_TRUE(d.servo.holding());
    EXPECT_TRUE(out.command.enable);
    EXPECT_EQ(out.telemetry.e_x, 0.0) << "holds where it is";
    const auto near = setpoint(d.seq, g.x_centre + limit - 1e-3, g.y_centre);
    (void)d.servo.on_sample(measured(d.seq++), &near);
    EXPECT_FALSE(d.servo.refusing_travel()) << "just inside the travel is served";
    EXPECT_FALSE(d.servo.holding());
  }
  ServoNode ideal{config(ServoMode::ideal)};
  const auto far = setpoint(0, g.x_centre + 2.0 * limit, g.y_centre, 0.5);
  const auto out = ideal.on_sample(measured(0), &far);
  EXPECT_FALSE(ideal.refusing_travel());
  EXPECT_EQ(out.command.i_x, 0.5) << "the ideal mode passes the feed-forward";
}

TEST(ServoNode, NonFiniteSampleFaultsWithZeroCurrent) {
  for (int field = 0; field < 9; ++field) {
    Driven d;
    d.run(20);
    ASSERT_NE(d.last.command.i_x, 0.0);
    signals::MeasuredState m = measured(d.seq);
    double* fields[] = {&m.t, &m.x, &m.y1, &m.y2, &m.theta, &m.x_dot, &m.y1_dot, &m.y2_dot, &m.theta_dot};
    *fields[field] = kNaN;
    const auto sp = setpoint(d.seq, 0.301, 0.5);
    const auto out = d.servo.on_sample(m, &sp);
    expect_off(out);
    EXPECT_TRUE(d.servo.faulted()) << "field " << field;
    EXPECT_TRUE(out.telemetry.status & st::invalid_input);
  }
}

TEST(ServoNode, OutOfOrderSampleFaults) {
  for (std::uint64_t back : {0u, 1u, 5u}) {
    Driven d;
    d.run(10);  // last measured seq 9
    const std::uint64_t seq = d.seq - 1 - back;
    const auto sp = setpoint(seq, 0.301, 0.5);
    const auto out = d.servo.on_sample(measured(seq), &sp);
    expect_off(out);
    EXPECT_TRUE(d.servo.faulted()) << "seq " << seq << " after 9";
    EXPECT_TRUE(out.telemetry.status & st::invalid_input);
  }
}

TEST(ServoNode, MissingSampleFaults) {
  Driven d;
  d.run(20);
  const auto out = d.servo.on_missing_sample();
  expect_off(out);
  EXPECT_TRUE(d.servo.faulted());
  EXPECT_TRUE(out.telemetry.status & st::stale_sample);
  EXPECT_EQ(out.command.seq, d.last.command.seq + 1);
}

TEST(ServoNode, RecoversBumplesslyAfterARestartedSource) {
  Driven d;
  d.run(200);
  const auto old_sp = setpoint(d.seq - 1, 0.301, 0.5);
  (void)d.servo.on_missing_sample();
  ASSERT_TRUE(d.servo.faulted());
  // The source restarts at seq 0 with the rig 1 cm away; the last set-point (measured_seq 199)
  // still enables but is from the old source: the servo holds where the plant is, from zero current.
  const auto out = d.servo.on_sample(measured(0, 0.29, 0.52), &old_sp);
  EXPECT_FALSE(d.servo.faulted());
  EXPECT_TRUE(d.servo.holding());
  EXPECT_TRUE(out.command.enable);
  EXPECT_EQ(out.telemetry.e_x, 0.0);
  EXPECT_EQ(out.telemetry.e_y1, 0.0);
  EXPECT_EQ(out.command.i_x, 0.0);
  EXPECT_EQ(out.command.i_y1, 0.0);
  EXPECT_EQ(out.command.i_y2, 0.0);
  // Fresh set-points from the restarted source are followed again.
  const auto sp = setpoint(1, 0.292, 0.52);
  const auto next = d.servo.on_sample(measured(1, 0.29, 0.52), &sp);
  EXPECT_FALSE(d.servo.holding());
  EXPECT_NEAR(next.telemetry.e_x, 0.002, 1e-15);
  EXPECT_GT(next.command.i_x, 0.0);
}

TEST(ServoNode, FaultClearsOnTheNextValidSampleEvenWhenDisabled) {
  // servo_node.h: "The fault clears on the next valid sample".
  ServoNode servo(config());
  (void)servo.on_missing_sample();
  ASSERT_TRUE(servo.faulted());
  signals::ServoSetpoint off = setpoint(0, 0.3, 0.5);
  off.enable = false;
  expect_off(servo.on_sample(measured(0), &off));
  EXPECT_FALSE(servo.faulted());
  (void)servo.on_missing_sample();
  expect_off(servo.on_sample(measured(0), nullptr));
  EXPECT_FALSE(servo.faulted());
}

TEST(ServoNode, IdealModePassesFeedForwardThrough) {
  ServoNode servo(config(ServoMode::ideal));
  for (std::uint64_t k = 0; k < 10; ++k) {
    signals::ServoSetpoint sp = setpoint(k, 0.31, 0.48);
    sp.x_i_ff = 0.1 * static_cast<double>(k) - 0.3;
    sp.y1_i_ff = 1.7;
    sp.y2_i_ff = -2.2;
    const auto out = servo.on_sample(measured(k), &sp);
    EXPECT_TRUE(out.command.enable);
    EXPECT_EQ(out.command.i_x, sp.x_i_ff);
    EXPECT_EQ(out.command.i_y1, sp.y1_i_ff);
    EXPECT_EQ(out.command.i_y2, sp.y2_i_ff);
    EXPECT_NEAR(out.telemetry.e_x, 0.01, 1e-15);
  }
  // Without a usable set-point the ideal servo still holds (its loops take over).
  const auto held = servo.on_sample(measured(10, 0.305), nullptr);
  EXPECT_TRUE(servo.holding());
  EXPECT_TRUE(held.command.enable);
}

TEST(ServoNode, IdealModeRespectsTheCurrentLimit) {
  ServoNodeConfig c = config(ServoMode::ideal);
  c.loop.current_limit = 3.0;
  ServoNode servo(c);
  signals::ServoSetpoint sp = setpoint(0, 0.3, 0.5);
  sp.x_i_ff = 10.0;
  sp.y1_i_ff = -50.0;
  sp.y2_i_ff = 2.0;
  const auto out = servo.on_sample(measured(0), &sp);
  EXPECT_LE(std::abs(out.command.i_x), 3.0);
  EXPECT_LE(std::abs(out.command.i_y1), 3.0);
  EXPECT_EQ(out.command.i_y2, 2.0);
  EXPECT_TRUE(out.telemetry.status & st::saturated);
}

TEST(ServoNode, AbsurdFeedForwardIsRefusedNotSaturated) {
  for (ServoMode mode : {ServoMode::ideal, ServoMode::vimfc}) {
    ServoNodeConfig c = config(mode);
    c.loop.current_limit = 3.0;
    ServoNode servo(c);
    signals::ServoSetpoint sp = setpoint(0, 0.3, 0.5);
    sp.y1_i_ff = -(kFeedForwardLimitRatio * 3.0 + 1.0);
    const auto out = servo.on_sample(measured(0), &sp);
    EXPECT_TRUE(servo.holding());
    EXPECT_TRUE(out.telemetry.status & st::holding);
    EXPECT_EQ(out.command.i_y1, 0.0);  // holding where it is: no error, no current yet
  }
}

/// Seeded fuzz: random set-points and samples with NaN, inf and huge values, out-of-order and
/// repeated seqs, missing samples and missing set-points. Whatever comes in, every command is
/// finite and within the limit, and a disabled command carries zero current.
void fuzz(ServoMode mode, unsigned seed) {
  ServoNodeConfig c = config(mode);
  const double limit = c.loop.current_limit;
  ServoNode servo(c);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const double specials[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e12, -1e12, 0.0};
  auto value = [&](double nominal, double spread) {
    const int p = pick(rng);
    if (p < 3) return specials[static_cast<std::size_t>(pick(rng)) % std::size(specials)];
    return nominal + spread * u(rng);
  };
  std::uint64_t seq = 0;
  for (int i = 0; i < 20000; ++i) {
    ServoNodeOutput out;
    const int event = pick(rng);
    if (event < 2) {
      out = servo.on_missing_sample();
    } else {
      if (event < 4) {
        seq = seq > 3 ? seq - 3 : 0;  // out of order or repeated
      } else if (event < 5) {
        seq = 0;  // restarted source
      } else {
        ++seq;
      }
      signals::MeasuredState m = measured(seq, value(0.3, 0.01), value(0.5, 0.01));
      m.y2 = value(m.y1, 0.001);
      m.theta = value(0.0, 3.0);
      m.x_dot = value(0.0, 0.5);
      m.y1_dot = value(0.0, 0.5);
      m.y2_dot = value(0.0, 0.5);
      m.theta_dot = value(0.0, 5.0);
      signals::ServoSetpoint sp = setpoint(seq - std::min<std::uint64_t>(seq, static_cast<std::uint64_t>(pick(rng) % 25)),
                                           value(0.3, 0.02), value(0.5, 0.02), value(0.0, 8.0));
      sp.y2_pos = value(sp.y1_pos, 0.001);
      sp.y1_i_ff = value(0.0, 8.0);
      sp.y2_i_ff = value(0.0, 8.0);
      sp.x_vel = value(0.0, 0.5);
      sp.y1_vel = value(0.0, 0.5);
      sp.x_acc = value(0.0, 5.0);
      sp.enable = pick(rng) < 90;
      sp.valid = pick(rng) < 95;
      out = servo.on_sample(m, pick(rng) < 10 ? nullptr : &sp);
    }
    const double i3[] = {out.command.i_x, out.command.i_y1, out.command.i_y2};
    for (double v : i3) {
      ASSERT_TRUE(std::isfinite(v)) << "iteration " << i;
      ASSERT_LE(std::abs(v), limit) << "iteration " << i;
      if (!out.command.enable) {
        ASSERT_EQ(v, 0.0) << "iteration " << i;
      }
    }
    ASSERT_EQ(out.telemetry.i_x, out.command.i_x);
    ASSERT_EQ(out.telemetry.i_y1, out.command.i_y1);
    ASSERT_EQ(out.telemetry.i_y2, out.command.i_y2);
  }
}

TEST(ServoNode, FuzzNeverEmitsNonFiniteOrOverLimitCurrent) {
  for (unsigned seed : {1u, 2u, 3u}) fuzz(ServoMode::vimfc, seed);
}

TEST(ServoNode, FuzzIdealNeverEmitsNonFiniteOrOverLimitCurrent) {
  for (unsigned seed : {4u, 5u}) fuzz(ServoMode::ideal, seed);
}

}  // namespace
}  // namespace hdrive::nodes

namespace hdrive::nodes {
namespace {

// Live tuning (issue 13): a retune taken at a cycle boundary while the servo drives. At the swap
// sample each motor's current differs from an untouched twin's by (D_new - D_old)(e_k - e_{k-1})
// (ServoFilter::retune), the current limit is the new one, and the values in force say so.
TEST(ServoNodeTuning, RetuneAtACycleBoundaryIsBumpless) {
  Driven tuned, untouched;
  // A set-point moving 1 um per sample: the error changes every sample.
  auto drive = [](Driven& d, int n) {
    for (int i = 0; i < n; ++i, ++d.seq) {
      const auto sp = setpoint(d.seq, 0.3 + 1e-6 * static_cast<double>(d.seq), 0.5 - 1e-6 * static_cast<double>(d.seq));
      d.last = d.servo.on_sample(measured(d.seq), &sp);
    }
  };
  drive(tuned, 300);
  drive(untouched, 300);
  ASSERT_TRUE(tuned.last.command.enable);
  const ServoNodeConfig c = config();
  ServoTuning t;
  const std::vector<tuning::NamedValue> request{{"crossover_hz", 40.0}, {"phase_margin_deg", 45.0}, {"current_limit", 4.0}};
  ASSERT_TRUE(prepare_servo_tuning(c, tuned.servo.params(), request, servo_context(c, 5.0), t).ok());
  const double e_before[3] = {tuned.last.telemetry.e_x, tuned.last.telemetry.e_y1, tuned.last.telemetry.e_y2};
  const double d_old[3] = {tuned.servo.loop().x().direct_gain(), tuned.servo.loop().y1().direct_gain(),
                           tuned.servo.loop().y2().direct_gain()};
  const tuning::Applied a = tuned.servo.apply(t, tuned.seq, 0.0);
  EXPECT_EQ(a.rule, tuning::Rule::ok);
  EXPECT_EQ(a.after, t.values);
  EXPECT_EQ(a.before, servo_params(c));
  EXPECT_EQ(tuned.servo.params()[tuning::servo_param::crossover_hz], 40.0);
  EXPECT_EQ(tuned.servo.loop().x().current_limit(), 4.0);
  const double d_new[3] = {tuned.servo.loop().x().direct_gain(), tuned.servo.loop().y1().direct_gain(),
                           tuned.servo.loop().y2().direct_gain()};
  drive(tuned, 1);
  drive(untouched, 1);
  const double e_after[3] = {tuned.last.telemetry.e_x, tuned.last.telemetry.e_y1, tuned.last.telemetry.e_y2};
  const double i_new[3] = {tuned.last.command.i_x, tuned.last.command.i_y1, tuned.last.command.i_y2};
  const double i_old[3] = {untouched.last.command.i_x, untouched.last.command.i_y1, untouched.last.command.i_y2};
  for (int m = 0; m < 3; ++m) {
    ASSERT_LT(std::abs(i_old[m]), 4.0) << "the bound is about the filter: no clip at the swap";
    const double implied = std::abs(d_new[m] - d_old[m]) * std::abs(e_after[m] - e_before[m]);
    EXPECT_GT(implied, 0.0);
    EXPECT_LE(std::abs(i_new[m] - i_old[m]), implied + 200 * std::numeric_limits<double>::epsilon()) << "motor " << m;
  }
}

}  // namespace
}  // namespace hdrive::nodes

namespace hdrive::nodes {
namespace {

/// The currents a servo with feed-forward scale `scale` commands against a moving set-point whose
/// feed-forward changes every sample, next to a bare ServoLoop3 fed `reference_ff` times that
/// feed-forward (the loops alone at 0, the whole feed-forward at 1).
void expect_scale_matches_loop(double scale, double reference_ff) {
  ServoNodeConfig c = config();
  c.feed_forward_scale = scale;
  ServoNode servo(c);
  ServoLoop3 loop(c.loop);
  for (std::uint64_t k = 0; k < 400; ++k) {
    const double s = static_cast<double>(k);
    signals::ServoSetpoint sp = setpoint(k, 0.3 + 2e-6 * s, 0.5 - 1e-6 * s);
    sp.x_i_ff = 0.3 * std::sin(0.01 * s);
    sp.y1_i_ff = -0.2 + 1e-3 * s;
    sp.y2_i_ff = 0.1 * std::cos(0.02 * s);
    const signals::MeasuredState m = measured(k, 0.3 + 1e-6 * s, 0.5);
    const auto out = servo.on_sample(m, &sp);
    const ServoLoop3Output r = loop.step({sp.x_pos, sp.y1_pos, sp.y2_pos, 0.0}, {m.x, m.y1, m.y2, 0.0},
                                         {reference_ff * sp.x_i_ff, reference_ff * sp.y1_i_ff, reference_ff * sp.y2_i_ff});
    ASSERT_TRUE(out.command.enable);
    EXPECT_EQ(out.command.i_x, r.currents.i_x) << "sample " << k;
    EXPECT_EQ(out.command.i_y1, r.currents.i_y1) << "sample " << k;
    EXPECT_EQ(out.command.i_y2, r.currents.i_y2) << "sample " << k;
  }
}

// servo.feed_forward_scale: 0 gives exactly the servo loops' own currents (no feed-forward), 1
// exactly the loops with the whole feed-forward, as before the scale existed (bit for bit).
TEST(ServoNodeFeedForward, ScaleZeroIsTheLoopsAloneScaleOneTheWholeFeedForwardBitForBit) {
  expect_scale_matches_loop(0.0, 0.0);
  expect_scale_matches_loop(1.0, 1.0);
  expect_scale_matches_loop(0.25, 0.25);
  // The default is 1 (the table's default too), and the feed-forward matters for these currents.
  EXPECT_EQ(ServoNodeConfig{}.feed_forward_scale, 1.0);
  EXPECT_EQ(tuning::servo_table().defaults()[tuning::servo_param::feed_forward_scale], 1.0);
  ServoNodeConfig c = config();
  ServoNode full(c);
  c.feed_forward_scale = 0.0;
  ServoNode none(c);
  signals::ServoSetpoint sp = setpoint(0, 0.3, 0.5, 0.4);
  EXPECT_NE(full.on_sample(measured(0), &sp).command.i_x, none.on_sample(measured(0), &sp).command.i_x);
}

TEST(ServoNodeFeedForward, IdealModeDrivesWithTheWholeFeedForwardWhateverTheScale) {
  ServoNodeConfig c = config(ServoMode::ideal);
  c.feed_forward_scale = 0.0;
  ServoNode servo(c);
  signals::ServoSetpoint sp = setpoint(0, 0.31, 0.5);
  sp.x_i_ff = 1.25;
  sp.y1_i_ff = -0.5;
  sp.y2_i_ff = 0.75;
  const auto out = servo.on_sample(measured(0), &sp);
  EXPECT_EQ(out.command.i_x, 1.25);
  EXPECT_EQ(out.command.i_y1, -0.5);
  EXPECT_EQ(out.command.i_y2, 0.75);
}

TEST(ServoNodeFeedForward, ScaleIsALiveParameterWithinZeroAndOne) {
  const ServoNodeConfig c = config();
  ServoNode servo(c);
  ServoTuning t;
  const tuning::Context ctx = servo_context(c, 5.0);
  for (double bad : {-0.1, 1.5}) {
    const std::vector<tuning::NamedValue> r{{"feed_forward_scale", bad}};
    EXPECT_EQ(prepare_servo_tuning(c, servo.params(), r, ctx, t).rule, tuning::Rule::out_of_bounds) << bad;
  }
  tuning::Context running = ctx;
  running.running = true;
  const std::vector<tuning::NamedValue> r{{"feed_forward_scale", 0.0}};
  ASSERT_TRUE(prepare_servo_tuning(c, servo.params(), r, running, t).ok());  // live: taken while running
  // Taken at a cycle boundary: from the next sample on the loops run without the feed-forward.
  ServoNode reference(c);
  for (std::uint64_t k = 0; k < 3; ++k) {
    const auto sp = setpoint(k, 0.301, 0.5, 0.4);
    (void)servo.on_sample(measured(k), &sp);
    (void)reference.on_sample(measured(k), &sp);
  }
  (void)servo.apply(t, 3, 0.0);
  EXPECT_EQ(servo.params()[tuning::servo_param::feed_forward_scale], 0.0);
  signals::ServoSetpoint with = setpoint(3, 0.301, 0.5, 0.4);
  signals::ServoSetpoint without = setpoint(3, 0.301, 0.5, 0.0);
  EXPECT_EQ(servo.on_sample(measured(3), &with).command.i_x, reference.on_sample(measured(3), &without).command.i_x);
}

}  // namespace
}  // namespace hdrive::nodes
