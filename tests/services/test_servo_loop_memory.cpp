// The servo's real service loop (services/servo: run_servo) in its own thread, over the in-memory
// transport backend, driven from the test thread as the plant source and the supervisor would
// drive it. The inputs and the expected commands come from `hdrive simulate`'s ClosedLoop: the
// service must answer every measured sample with exactly the command the in-process simulation
// computes for it, then fault to zero current when the samples stop, and leave the amplifiers off
// when it is stopped. No middleware, no RouDi, no other process.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "hdrive/runtime/stop_signal.h"
#include "hdrive/service/service_main.h"
#include "hdrive/service/wire.h"
#include "hdrive/signals/event_codes.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/writer.h"
#include "service_loop_harness.h"
#include "servo_service.h"

namespace hdrive {
namespace {

using namespace std::chrono_literals;
using service::Wire;

/// A servo in a lockstep graph with a plant source and a supervisor (the test plays both), on
/// the in-memory backend. Lockstep: the servo waits for the set-point of each sample, so what it
/// answers does not depend on thread timing.
service::DeploymentConfig servo_graph() {
  service::DeploymentConfig d;
  d.timing = service::Timing::lockstep;
  d.services = {"sim", "servo", "supervisor"};
  d.lockstep_timeout = 0.3;  // [s] how long the servo waits for a sample before it faults
  d.transport.vendor = transport::Vendor::memory;
  d.transport.domain = 77;
  return d;
}

std::optional<signals::CurrentCommand> next_command(transport::Reader<Wire<signals::CurrentCommand>>& r,
                                                    std::chrono::nanoseconds limit = 10s) {
  return test::next<signals::CurrentCommand>(r, limit);
}

TEST(ServoLoopMemory, AnswersLikeTheSimulationThenFaultsToZeroCurrent) {
  service::ServiceContext ctx;
  test::init_context(ctx, "servo", servo_graph());

  // The test's side of the graph: its own participant on the same domain, raw endpoints (not
  // in the service EndpointRegistry, so they do not count as the servo's process wiring).
  transport::Participant plant(ctx.deployment.transport);
  transport::Writer<Wire<signals::MeasuredState>> measured(plant);
  transport::Writer<Wire<signals::ServoSetpoint>> setpoints(plant);
  transport::Reader<Wire<signals::CurrentCommand>> commands(plant);
  transport::Reader<Wire<signals::ServiceStatus>> status(plant);

  test::LoopThread loop(ctx, services::run_servo);
  ASSERT_TRUE(measured.wait_for_match(1, 10s));
  ASSERT_TRUE(commands.wait_for_match(1, 10s));

  // Sample after sample as `hdrive simulate` runs them: the supervisor's set-point first (the
  // servo uses it for the same sample), then the measured state; the answer must be the
  // simulation's command, field for field.
  sim::ClosedLoop reference(ctx.deployment.simulation);
  sim::SampleRecord rec;
  constexpr int kSamples = 400;
  std::uint64_t last_seq = 0;
  bool drove = false;
  for (int i = 0; i < kSamples; ++i) {
    ASSERT_TRUE(reference.step(rec));
    test::send(setpoints, rec.setpoint);
    test::send(measured, rec.measured);
    const auto c = next_command(commands);
    ASSERT_TRUE(c) << "no command for sample " << i;
    EXPECT_EQ(c->measured_seq, rec.measured.seq) << i;
    EXPECT_EQ(c->seq, rec.command.seq) << i;
    EXPECT_EQ(c->enable, rec.command.enable) << i;
    EXPECT_EQ(c->i_x, rec.command.i_x) << i;
    EXPECT_EQ(c->i_y1, rec.command.i_y1) << i;
    EXPECT_EQ(c->i_y2, rec.command.i_y2) << i;
    last_seq = c->seq;
    drove |= c->enable && c->i_x != 0.0;
  }
  EXPECT_TRUE(drove);  // currents flowed, so the zero command below is a change

  // The plant goes silent: after lockstep_timeout the servo commands zero current, disabled,
  // and reports the fault in its status.
  const auto fault = next_command(commands);
  ASSERT_TRUE(fault);
  EXPECT_FALSE(fault->enable);
  EXPECT_EQ(fault->i_x, 0.0);
  EXPECT_EQ(fault->i_y1, 0.0);
  EXPECT_EQ(fault->i_y2, 0.0);
  EXPECT_GT(fault->seq, last_seq);
  bool fault_reported = false;
  std::array<Wire<signals::ServiceStatus>, 16> st{};
  for (int tries = 0; tries < 100 && !fault_reported; ++tries) {
    (void)status.wait_for_data(100ms);
    for (std::size_t n = status.take(st), k = 0; k < n; ++k) {
      signals::ServiceStatus s;
      service::from_wire(st[k], s);
      fault_reported |= s.fault_code == signals::code(signals::EventCode::measured_missing) && s.lifecycle == signals::Lifecycle::fault;
    }
  }
  EXPECT_TRUE(fault_reported);

  // Stopped, the loop returns 0 and its last command leaves the amplifiers off.
  EXPECT_EQ(loop.stop(), 0);
  std::optional<signals::CurrentCommand> last;
  while (auto c = next_command(commands, 0ns)) last = c;
  ASSERT_TRUE(last);
  EXPECT_FALSE(last->enable);
  EXPECT_EQ(last->i_x, 0.0);
  ctx.status->stop();
}

/// A real-time servo woken once for two samples (a late wake-up) answers both, in order, each with
/// the simulation's command: its PI lead/lag filters advance one period per sample as the plant
/// does (docs/control.md "Every sample, in order"). The test writes the samples in pairs back to
/// back; a servo that served only the newest of a pair would leave the first unanswered.
TEST(ServoLoopMemory, InRealTimeEveryPendingSampleIsAnsweredInOrder) {
  service::DeploymentConfig d = servo_graph();
  d.timing = service::Timing::realtime;
  // A sample timeout of 1 s (2000 periods at 2 kHz) stays far above any scheduling delay of this
  // test thread, so the servo never declares a sample missing between two pairs.
  d.sample_timeout_periods = 2000;
  service::ServiceContext ctx;
  test::init_context(ctx, "servo", d);
  transport::Participant plant(ctx.deployment.transport);
  transport::Writer<Wire<signals::MeasuredState>> measured(plant);
  transport::Writer<Wire<signals::ServoSetpoint>> setpoints(plant);
  transport::Reader<Wire<signals::CurrentCommand>> commands(plant);

  test::LoopThread loop(ctx, services::run_servo);
  ASSERT_TRUE(measured.wait_for_match(1, 10s));
  ASSERT_TRUE(commands.wait_for_match(1, 10s));

  sim::ClosedLoop reference(ctx.deployment.simulation);
  constexpr int kPairs = 150;
  for (int i = 0; i < kPairs; ++i) {
    std::array<sim::SampleRecord, 2> rec;
    ASSERT_TRUE(reference.step(rec[0]));
    ASSERT_TRUE(reference.step(rec[1]));
    for (const auto& r : rec) test::send(setpoints, r.setpoint);
    for (const auto& r : rec) test::send(measured, r.measured);
    for (const auto& r : rec) {
      const auto c = next_command(commands);
      ASSERT_TRUE(c) << "no command for sample " << r.measured.seq;
      ASSERT_EQ(c->measured_seq, r.measured.seq) << "pair " << i;
      EXPECT_EQ(c->seq, r.command.seq) << r.measured.seq;
      EXPECT_EQ(c->i_x, r.command.i_x) << r.measured.seq;
      EXPECT_EQ(c->i_y1, r.command.i_y1) << r.measured.seq;
      EXPECT_EQ(c->i_y2, r.command.i_y2) << r.measured.seq;
    }
  }
  EXPECT_EQ(loop.stop(), 0);
  ctx.status->stop();
}

}  // namespace
}  // namespace hdrive
