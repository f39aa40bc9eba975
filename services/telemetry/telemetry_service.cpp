#include "telemetry_service.h"

#include <chrono>
#include <cstdio>
#include <optional>

#include "hdrive/nodes/log_backpressure.h"
#include "hdrive/nodes/telemetry_combiner.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/loop_runner.h"
#include "hdrive/service/param_server.h"

namespace hdrive::services {
namespace {

using namespace std::chrono;

struct TelemetryIo {
  explicit TelemetryIo(transport::Participant& p) : measured(p), supervisor(p), servo(p), out(p), progress(p) {}
  service::Subscriber<signals::MeasuredState> measured;
  service::Subscriber<signals::SupervisorTelemetry> supervisor;
  service::Subscriber<signals::ServoTelemetry> servo;
  service::Publisher<signals::Telemetry> out;
  service::Publisher<signals::LoggerProgress> progress;  // lockstep: paces the sim as the logger does
};

}  // namespace

int run_telemetry(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  nodes::TelemetryCombiner combiner(d.telemetry_rate, service::lists(d, "supervisor"), service::lists(d, "servo"));
  TelemetryIo io(*ctx.participant);
  // Live tuning of the rate (hdrive param set telemetry rate HZ), taken between batches.
  struct RateTuning {
    tuning::ParamValues values;
  };
  tuning::ParamValues in_force = tuning::telemetry_table().defaults();
  in_force[tuning::telemetry_param::rate] = d.telemetry_rate;
  const double loop_period = 1.0 / d.simulation.rate;
  service::ParamServer<RateTuning> param_server(
      *ctx.participant, tuning::telemetry_table(), in_force,
      [loop_period](const tuning::ParamValues& now, std::span<const tuning::NamedValue> request, bool running,
                    RateTuning& out) {
        tuning::Context c;
        c.running = running;
        c.sample_period = loop_period;
        return tuning::validate(tuning::telemetry_table(), now, request, c, out.values);
      },
      service::schedule_horizon(d.simulation.rate));
  std::uint64_t last_seq = 0;
  double last_t = 0.0;
  auto apply_rate = [&](const RateTuning& t, std::uint64_t seq, double time) {
    tuning::Applied a;
    a.sample = seq;
    a.t = time;
    a.before = in_force;
    combiner.set_rate(t.values[tuning::telemetry_param::rate]);
    in_force = a.after = t.values;
    return a;
  };
  if (!service::await_wiring(ctx)) return 0;
  ctx.status->set_detail("publishing hdrive/telemetry");
  std::fprintf(stderr, "hdrive-telemetry: hdrive/telemetry at %.6g Hz of source time\n", d.telemetry_rate);

  // The service is only a reader of the fast path: best-effort output, no waiting for viewers,
  // nothing it does can hold up the loop's writers (KEEP_LAST histories, see docs/transport.md).
  // It polls as the logger does: a reader asleep on its WaitSet makes every publish of the loop's
  // writers pay a wake-up (a futex wake across CPUs, some 10 us on a VM), for a 100 Hz stream.
  runtime::LoopStats stats(combiner.period());
  std::uint64_t published = 0;
  auto publish = [&](const std::optional<signals::Telemetry>& s) {
    if (s && io.out.publish(*s)) ++published;
  };
  auto take_parts = [&] {
    io.supervisor.take_each([&](const signals::SupervisorTelemetry& s) { combiner.on_supervisor(s); });
    io.servo.take_each([&](const signals::ServoTelemetry& s) { combiner.on_servo(s); });
    publish(combiner.take_complete());
  };
  nodes::ProgressReporter reporter;
  std::optional<std::uint64_t> newest_taken;
  service::PollingCycle cycle{
      .poll =
          [&](double) {
            param_server.at_boundary(last_seq + 1, last_t, in_force, apply_rate, true);
            const std::size_t taken = io.measured.take_each([&](const signals::MeasuredState& m) {
              param_server.at_boundary(m.seq, m.t, in_force, apply_rate);
              last_seq = m.seq;
              last_t = m.t;
              newest_taken = m.seq;
              publish(combiner.on_measured(m));
              take_parts();  // parts of this sample may already be queued: before the next sample
            });
            take_parts();
            return taken;
          },
      .polled =
          [&](std::size_t taken, double end) {
            if (auto p = reporter.update(newest_taken, true, taken == 0, end)) io.progress.publish(*p);
          }};
  service::run_polling(service::stop_flag(ctx), *ctx.status, {.idle_sleep = milliseconds(1), .stats_every = 0.1}, stats,
                       cycle);
  std::fprintf(stderr, "hdrive-telemetry: %llu samples published\n", static_cast<unsigned long long>(published));
  return 0;
}

}  // namespace hdrive::services
