#include "servo_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "hdrive/bridge/bridge_config.h"
#include "hdrive/nodes/servo_node.h"
#include "hdrive/nodes/setpoint_ring.h"
#include "hdrive/nodes/simulation_config.h"
#include "hdrive/nodes/tuning_schedule.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/loop_runner.h"
#include "hdrive/service/measured_intake.h"
#include "hdrive/service/param_server.h"
#include "hdrive/signals/event_codes.h"

namespace hdrive::services {
namespace {

using namespace std::chrono;

struct ServoIo {
  explicit ServoIo(transport::Participant& p) : measured(p), setpoints(p), commands(p), telemetry(p) {}
  service::Subscriber<signals::MeasuredState> measured;
  service::Subscriber<signals::ServoSetpoint> setpoints;
  service::Publisher<signals::CurrentCommand> commands;
  service::Publisher<signals::ServoTelemetry> telemetry;
};

/// The servo follows one supervisor: set-points of any other writer are refused (docs/safety.md).
struct SetpointIntake {
  nodes::WriterLock lock;
  service::RefusalReport refusals;
};

/// Takes pending set-points into `ring`; waits up to `wait` until it covers sample `seq`.
void collect_setpoints(ServoIo& io, SetpointIntake& intake, service::StatusReporter& status, std::uint64_t seq,
                       nanoseconds wait, nodes::SetpointRing& ring) {
  const auto deadline = steady_clock::now() + wait;
  for (;;) {
    const double now = runtime::monotonic_now();
    io.setpoints.take_each_from([&](const signals::ServoSetpoint& s, const transport::WriterId& w) {
      const nodes::SenderId from = service::sender_of(w);
      if (intake.lock.foreign(from, now)) {
        if (intake.refusals.refused(now)) {
          status.post_event(signals::Severity::warning, signals::code(signals::EventCode::setpoint_foreign_writer), "set-point refused: from a writer other than the supervisor this servo follows", s.t);
        }
        return;
      }
      (void)intake.lock.obey(from, now);
      ring.push(s);
    });
    if (ring.covers(seq)) return;
    const auto left = deadline - steady_clock::now();
    if (left <= nanoseconds(0)) return;
    (void)io.setpoints.wait(duration_cast<nanoseconds>(left));
  }
}

/// The limit the servo's current limit may never exceed (tuning rule above_hardware_limit): the
/// simulated amplifier's when the graph has the simulator, the bridge configuration's clamp
/// (safety.current_limit) when it has the bridge, the lower of both when it has both.
double amplifier_limit(const service::DeploymentConfig& d) {
  const bool sim = service::lists(d, "sim"), bridge = service::lists(d, "bridge") && !d.bridge_config.empty();
  const double simulated = nodes::sim_node_config(d.simulation).current_limit;
  if (!bridge) return simulated;
  const double clamp = bridge::load_bridge_config(d.bridge_config).safety.current_limit;
  return sim ? std::min(simulated, clamp) : clamp;
}

}  // namespace

int run_servo(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  const bool lockstep = d.timing == service::Timing::lockstep;
  const double period = 1.0 / d.simulation.rate;
  const nodes::ServoNodeConfig node_config = nodes::servo_node_config(d.simulation);
  nodes::ServoNode node(node_config);
  const double hardware_current_limit = amplifier_limit(d);
  // Scheduled changes (graph.set_at), applied before the sample they name as sim::ClosedLoop does.
  nodes::ScheduleCursor<nodes::ServoTuning> schedule(nodes::prepare_servo_schedule(
      node_config, hardware_current_limit, tuning::group_schedule(d.simulation.schedule)));
  // Live tuning from the wire (hdrive param): prepared on the server's thread, taken below at a
  // cycle boundary.
  const tuning::Context tuning_context = nodes::servo_context(node_config, hardware_current_limit);
  service::ParamServer<nodes::ServoTuning> param_server(
      *ctx.participant, tuning::servo_table(), node.params(),
      [&](const tuning::ParamValues& in_force, std::span<const tuning::NamedValue> request, bool running,
          nodes::ServoTuning& out) {
        tuning::Context c = tuning_context;
        c.running = running;
        return nodes::prepare_servo_tuning(node_config, in_force, request, c, out);
      },
      service::schedule_horizon(d.simulation.rate));
  auto apply_tuning = [&](const nodes::ServoTuning& t, std::uint64_t seq, double time) { return node.apply(t, seq, time); };
  const nodes::SupervisorNodeConfig limits = nodes::supervisor_node_config(d.simulation);
  ServoIo io(*ctx.participant);
  const bool with_supervisor = service::lists(d, "supervisor");
  // Two hops per cycle (docs/control.md): in real time under the virtual model the set-point was
  // sent with the sample before, so the wait ends at once unless the supervisor is late; then the
  // newest set-point for the sample or an earlier one (SetpointRing).
  const auto setpoint_wait = duration_cast<nanoseconds>(duration<double>(
      nodes::setpoint_wait(lockstep, nodes::supervisor_lead(limits), period, d.lockstep_timeout)));
  const auto sample_timeout = duration_cast<nanoseconds>(
      duration<double>(lockstep ? d.lockstep_timeout : d.sample_timeout_periods * period));

  if (!service::await_wiring(ctx)) return 0;
  runtime::LoopStats stats(period);
  signals::MeasuredState m;
  nodes::SetpointRing setpoints;
  const double timeout_s = duration<double>(sample_timeout).count();
  service::MeasuredIntake measured(timeout_s, *ctx.status, signals::EventCode::servo_measured_impostor);
  SetpointIntake setpoint_intake{nodes::WriterLock({.lapse = timeout_s}), {}};
  bool refusing = false;
  std::uint64_t last_command_seq = 0;
  service::FaultLatch fault(*ctx.status);
  auto publish = [&](const auto& out) {
    last_command_seq = out.command.seq;
    io.commands.publish(out.command);
    io.telemetry.publish(out.telemetry);
  };
  // One sample: its set-point, the servo node, the command and telemetry out.
  auto serve = [&](const signals::MeasuredState& s, const nodes::SenderId& from, double start) {
    m = s;
    if (with_supervisor) collect_setpoints(io, setpoint_intake, *ctx.status, m.seq, setpoint_wait, setpoints);
    const signals::ServoSetpoint* sp = setpoints.select(m.seq);
    schedule.apply_due(node, m.seq, m.t, [&](const tuning::Applied& a) { param_server.scheduled(a); });
    param_server.at_boundary(m.seq, m.t, node.params(), apply_tuning);
    const auto out = node.on_sample(m, sp);
    if (node.refusing_travel() && !refusing) {
      ctx.status->post_event(signals::Severity::error, signals::code(signals::EventCode::setpoint_beyond_travel), "set-point outside the travel limit refused: holding", m.t);
    }
    refusing = node.refusing_travel();
    if (!node.faulted()) measured.accepted(m, from, start);
    publish(out);
    if (!node.faulted()) {
      (void)fault.clear("measured state back", signals::Lifecycle::active);
    } else {
      (void)fault.raise({.code = signals::code(signals::EventCode::measured_invalid),
                         .detail = "invalid measured sample: currents zero, amplifiers disabled",
                         .event = "invalid measured sample (non-finite or out of order)",
                         .lifecycle = signals::Lifecycle::fault},
                        m.t);
    }
  };
  service::InputCycle cycle{
      // Between samples: a set for the next boundary is taken even while no sample comes.
      .between = [&](bool seen) { param_server.at_boundary(seen ? m.seq + 1 : 0, m.t, node.params(), apply_tuning, true); },
      // Every pending sample in order, as in lockstep: the PI lead/lag filters advance one period
      // per sample, like the plant. A late servo answers stale samples too; the plant source
      // applies the newest answer it holds (nodes/command_gate.h).
      .take =
          [&](double start) {
            return measured.take(io.measured, start, [&](const signals::MeasuredState& s, const nodes::SenderId& f) {
                     serve(s, f, start);
                   }) > 0;
          },
      .missing =
          [&] {
            const auto out = node.on_missing_sample();
            publish(out);
            (void)fault.raise({.code = signals::code(signals::EventCode::measured_missing),
                               .detail = "measured state missing: currents zero, amplifiers disabled",
                               .event = "measured state missing: commanding zero current",
                               .lifecycle = signals::Lifecycle::fault},
                              out.telemetry.t);
            return service::AfterMissing::keep_guarding;  // zero current again after every timeout
          }};
  service::run_on_input(service::stop_flag(ctx), *ctx.status, io.measured,
                        {.first_wait = milliseconds(100), .sample_timeout = sample_timeout}, stats, cycle);
  // Leave the amplifiers off on the way out: the next command number, so the command stream
  // stays gap-free for the logger (seq 0 here was logged as a sequence gap on every clean stop).
  signals::CurrentCommand off;
  off.seq = last_command_seq + 1;
  off.measured_seq = m.seq;
  off.t = m.t;
  io.commands.publish(off);
  std::fprintf(stderr, "hdrive-servo: refused %llu measured samples and %llu set-points from second writers\n",
               static_cast<unsigned long long>(measured.refused()),
               static_cast<unsigned long long>(setpoint_intake.refusals.count()));
  return 0;
}

}  // namespace hdrive::services
