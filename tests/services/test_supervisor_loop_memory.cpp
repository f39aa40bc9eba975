// The supervisor's real service loop (services/supervisor: run_supervisor) in its own thread over
// the in-memory transport backend, the test playing the plant source. No middleware, no RouDi.

#include <gtest/gtest.h>

#include <array>
#include <chrono>

#include "hdrive/control/high_level_controller.h"
#include "hdrive/sim/closed_loop.h"
#include "service_loop_harness.h"
#include "supervisor_service.h"

namespace hdrive {
namespace {

using namespace std::chrono_literals;
using service::Wire;

/// A real-time supervisor woken once for two samples serves both, in order: its high-level law's
/// virtual model advances one period per sample, so skipping one would put it a period behind
/// its reference (docs/control.md "Every sample, in order"). Samples go out in pairs back to back;
/// every one must get its set-point (for the sample after it, lead 1) and its telemetry row.
TEST(SupervisorLoopMemory, InRealTimeEveryPendingSampleIsServedInOrder) {
  service::DeploymentConfig d;
  d.timing = service::Timing::realtime;
  d.services = {"sim", "servo", "supervisor"};
  d.sample_timeout_periods = 2000;  // 1 s at 2 kHz: no sample is ever declared missing here
  d.transport.vendor = transport::Vendor::memory;
  d.transport.domain = 78;
  service::ServiceContext ctx;
  test::init_context(ctx, "supervisor", d);
  transport::Participant plant(ctx.deployment.transport);
  transport::Writer<Wire<signals::MeasuredState>> measured(plant);
  transport::Reader<Wire<signals::ServoSetpoint>> setpoints(plant);
  transport::Reader<Wire<signals::SupervisorTelemetry>> telemetry(plant);

  test::LoopThread loop(ctx, services::run_supervisor);
  ASSERT_TRUE(measured.wait_for_match(1, 10s));
  ASSERT_TRUE(setpoints.wait_for_match(1, 10s));
  ASSERT_TRUE(telemetry.wait_for_match(1, 10s));

  const std::uint64_t lead = setpoint_lead(FeedbackSource::virtual_model);
  sim::ClosedLoop source(ctx.deployment.simulation);
  constexpr int kPairs = 150;
  for (int i = 0; i < kPairs; ++i) {
    std::array<sim::SampleRecord, 2> rec;
    ASSERT_TRUE(source.step(rec[0]));
    ASSERT_TRUE(source.step(rec[1]));
    for (const auto& r : rec) test::send(measured, r.measured);
    for (const auto& r : rec) {
      const auto sp = test::next<signals::ServoSetpoint>(setpoints);
      ASSERT_TRUE(sp) << "no set-point after sample " << r.measured.seq;
      ASSERT_EQ(sp->measured_seq, r.measured.seq + lead) << "pair " << i;
      const auto tm = test::next<signals::SupervisorTelemetry>(telemetry);
      ASSERT_TRUE(tm) << "no telemetry for sample " << r.measured.seq;
      ASSERT_EQ(tm->measured_seq, r.measured.seq) << "pair " << i;
    }
  }
  EXPECT_EQ(loop.stop(), 0);
  ctx.status->stop();
}

}  // namespace
}  // namespace hdrive
