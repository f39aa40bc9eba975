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

#include "hdrive/log/stop_signal.h"
#include "hdrive/service/service_main.h"
#include "hdrive/service/wire.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/writer.h"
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

/// Waits for the next command on `r`; empty after `limit` (bounds a hang, asserts no timing).
std::optional<signals::CurrentCommand> next_command(transport::Reader<Wire<signals::CurrentCommand>>& r,
                                                    std::chrono::nanoseconds limit = 10s) {
  std::array<Wire<signals::CurrentCommand>, 1> buf{};
  const auto end = std::chrono::steady_clock::now() + limit;
  for (;;) {
    if (r.take(buf) == 1) {
      signals::CurrentCommand c;
      service::from_wire(buf[0], c);
      return c;
    }
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    (void)r.wait_for_data(100ms);
  }
}

template <typename T>
void send(transport::Writer<Wire<T>>& w, const T& msg) {
  Wire<T> wire{};
  service::to_wire(msg, wire);
  ASSERT_EQ(w.write(wire), transport::WriteResult::ok);
}

TEST(ServoLoopMemory, AnswersLikeTheSimulationThenFaultsToZeroCurrent) {
  log::clear_stop_request();
  service::ServiceContext ctx;
  ctx.name = "servo";
  ctx.deployment = servo_graph();
  ctx.participant = std::make_unique<transport::Participant>(ctx.deployment.transport);
  ctx.status = std::make_unique<service::StatusReporter>(*ctx.participant, "servo");

  // The test's side of the graph: its own participant on the same domain, raw endpoints (not
  // in the service EndpointRegistry, so they do not count as the servo's process wiring).
  transport::Participant plant(ctx.deployment.transport);
  transport::Writer<Wire<signals::MeasuredState>> measured(plant);
  transport::Writer<Wire<signals::ServoSetpoint>> setpoints(plant);
  transport::Reader<Wire<signals::CurrentCommand>> commands(plant);
  transport::Reader<Wire<signals::ServiceStatus>> status(plant);

  int exit_code = -1;
  std::thread loop([&] { exit_code = services::run_servo(ctx); });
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
    send(setpoints, rec.setpoint);
    send(measured, rec.measured);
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
      fault_reported |= s.fault_code == 1 && s.lifecycle == signals::Lifecycle::fault;
    }
  }
  EXPECT_TRUE(fault_reported);

  // Stopped, the loop returns 0 and its last command leaves the amplifiers off.
  log::request_stop();
  loop.join();
  log::clear_stop_request();
  EXPECT_EQ(exit_code, 0);
  std::optional<signals::CurrentCommand> last;
  while (auto c = next_command(commands, 0ns)) last = c;
  ASSERT_TRUE(last);
  EXPECT_FALSE(last->enable);
  EXPECT_EQ(last->i_x, 0.0);
  ctx.status->stop();
}

}  // namespace
}  // namespace hdrive
