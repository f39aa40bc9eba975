#include "supervisor_service.h"

#include <array>
#include <chrono>
#include <cstdio>
#include <string>

#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/nodes/tuning_schedule.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/measured_intake.h"
#include "hdrive/service/param_server.h"
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/loop_runner.h"
#include "hdrive/signals/event_codes.h"

namespace hdrive::services {
namespace {

using namespace std::chrono;

struct SupervisorIo {
  explicit SupervisorIo(transport::Participant& p)
      : measured(p), commands(p), setpoints(p), telemetry(p), acks(p), selection(p) {}
  service::Subscriber<signals::MeasuredState> measured;
  service::Subscriber<signals::OperatorCommand> commands;
  service::Publisher<signals::ServoSetpoint> setpoints;
  service::Publisher<signals::SupervisorTelemetry> telemetry;
  service::Publisher<signals::CommandAck> acks;
  service::Publisher<signals::PlantSelection> selection;
};

/// [s] the selection is republished at least this often (sources time it out after 0.5 s).
constexpr double kSelectionPeriod = 0.05;

/// [s] break before make: after a change no source is selected for this long, so the old source
/// has stopped (and the servo's answers to it are drained) before the new one starts.
constexpr double kHandoverGap = 0.2;

/// Publishes the selected plant source on a change and every kSelectionPeriod; for kHandoverGap
/// after a change it publishes `none` (docs/bridge.md "Runtime swap").
class SelectionPublisher {
 public:
  void tick(SupervisorIo& io, const nodes::SupervisorNode& node, double now) {
    if (node.selection() != msg_.selection) changed_at_ = now;
    const signals::PlantSource source = now - changed_at_ < kHandoverGap ? signals::PlantSource::none : node.selected_source();
    if (node.selection() == msg_.selection && source == msg_.source && msg_.heartbeat > 0 && now - last_ < kSelectionPeriod) {
      return;
    }
    msg_.selection = node.selection();
    msg_.source = source;
    ++msg_.heartbeat;
    io.selection.publish(msg_);
    last_ = now;
  }

 private:
  signals::PlantSelection msg_{};
  double last_ = 0.0;
  double changed_at_ = -1e9;
};

// The swap's events. The status reporter keeps the message pointer until its thread publishes
// (status_reporter.h: string literals only), so these are literals; the ack's full reason is in
// hdrive/command_ack, the first sample's seq and positions in hdrive/measured_state.
const char* selected_message(signals::PlantSource source) {
  return source == signals::PlantSource::hardware
             ? "select-plant done: hardware selected, amplifiers off; enable once its first sample arrived"
             : "select-plant done: sim selected, amplifiers off; enable once its first sample arrived";
}

const char* feeds_message(signals::PlantSource source) {
  return source == signals::PlantSource::hardware ? "plant source hardware feeds the loop (its first sample arrived)"
                                                  : "plant source sim feeds the loop (its first sample arrived)";
}

void handle_commands(SupervisorIo& io, nodes::SupervisorNode& node, service::ServiceContext& ctx, double t) {
  io.commands.take_each([&](const signals::OperatorCommand& c) {
    const std::uint64_t selection = node.selection();
    const signals::CommandAck ack = node.handle(c);
    io.acks.publish(ack);
    if (c.kind == signals::CommandKind::select_plant) {
      // The swap in the log: request outcome now, completion at the new source's first sample.
      const bool changed = node.selection() != selection;
      const char* text = changed        ? selected_message(node.selected_source())
                         : ack.accepted ? "select-plant: the source asked for is already the plant source"
                                        : "select-plant refused (reason in the command_ack)";
      ctx.status->post_event(ack.accepted ? signals::Severity::info : signals::Severity::warning, changed ? signals::code(signals::EventCode::command_accepted) : signals::code(signals::EventCode::command_refused),
                             text, t);
    }
    std::fprintf(stderr, "hdrive-supervisor: command %llu from %u: %s\n",
                 static_cast<unsigned long long>(c.command_id), c.client_id, std::string(ack.reason.view()).c_str());
    ctx.status->set_detail(signals::name_of(node.state()));
  });
}

}  // namespace

int run_supervisor(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  const bool lockstep = d.timing == service::Timing::lockstep;
  const double period = 1.0 / d.simulation.rate;
  nodes::SupervisorNodeConfig config = nodes::supervisor_node_config(d.simulation);
  // The plant source selected at start: the simulator when the graph has one, else the rig.
  config.source = service::lists(d, "sim") || !service::lists(d, "bridge") ? signals::PlantSource::sim
                                                                          : signals::PlantSource::hardware;
  nodes::SupervisorNode node(config);
  // Scheduled changes (graph.set_at), applied before the sample they name as sim::ClosedLoop does.
  nodes::ScheduleCursor<nodes::SupervisorTuning> schedule(
      nodes::prepare_supervisor_schedule(node.param_table(), period, tuning::group_schedule(d.simulation.schedule)));
  // Live tuning from the wire (hdrive param): prepared on the server's thread, taken below at a
  // cycle boundary. The table is the node's: a controller plugin's tunables included (read-only).
  const nodes::SupervisorParams& table = node.param_table();
  service::ParamServer<nodes::SupervisorTuning> param_server(
      *ctx.participant, table.table(), node.params(),
      [period, &table](const tuning::ParamValues& in_force, std::span<const tuning::NamedValue> request, bool running,
                       nodes::SupervisorTuning& out) {
        tuning::Context c;
        c.running = running;
        c.sample_period = period;
        return nodes::prepare_supervisor_tuning(table, in_force, request, c, out);
      },
      service::schedule_horizon(d.simulation.rate));
  auto apply_tuning = [&](const nodes::SupervisorTuning& t, std::uint64_t seq, double time) {
    return node.apply(t, seq, time);
  };
  param_server.set_running(node.running());
  SelectionPublisher selection;
  SupervisorIo io(*ctx.participant);
  if (lockstep) {
    for (const auto& c : {nodes::operator_command(signals::CommandKind::enable),
                          nodes::operator_command(signals::CommandKind::start, d.simulation.experiment)}) {
      const auto ack = node.handle(c);
      if (!ack.accepted) throw std::runtime_error(std::string(ack.reason.view()));
    }
  }
  const auto sample_timeout = duration_cast<nanoseconds>(
      duration<double>(lockstep ? d.lockstep_timeout
                                 : (d.supervisor_sample_timeout_periods > 0 ? d.supervisor_sample_timeout_periods
                                                                            : d.sample_timeout_periods) *
                                       period));

  if (!service::await_wiring(ctx)) return 0;
  ctx.status->set_detail(signals::name_of(node.state()));
  runtime::LoopStats stats(period);
  signals::MeasuredState m;
  const double timeout_s = duration<double>(sample_timeout).count();
  service::MeasuredIntake measured(timeout_s, *ctx.status, signals::EventCode::supervisor_measured_impostor);
  std::uint64_t selection_seen = node.selection();
  signals::SupervisorState last_state = node.state();
  service::FaultLatch fault(*ctx.status);
  auto publish = [&](const auto& out) {
    io.setpoints.publish(out.setpoint);
    io.telemetry.publish(out.telemetry);
  };
  auto serve = [&] {
    schedule.apply_due(node, m.seq, m.t, [&](const tuning::Applied& a) { param_server.scheduled(a); });
    param_server.at_boundary(m.seq, m.t, node.params(), apply_tuning);
    const auto out = node.on_sample(m);
    param_server.set_running(node.running());
    if (node.take_swap_completed()) {
      ctx.status->post_event(signals::Severity::info, signals::code(signals::EventCode::plant_feeds), feeds_message(m.source), m.t);
      std::fprintf(stderr, "hdrive-supervisor: plant source %s feeds the loop from seq %llu (x %.4f, y1 %.4f, y2 %.4f m)\n",
                   signals::name_of(m.source), static_cast<unsigned long long>(m.seq), m.x, m.y1, m.y2);
    }
    publish(out);
  };
  service::InputCycle cycle{
      .between =
          [&](bool seen) {
            handle_commands(io, node, ctx, m.t);
            param_server.set_running(node.running());
            // Between samples: a set for the next boundary is taken even while no sample comes.
            param_server.at_boundary(seen ? m.seq + 1 : 0, m.t, node.params(), apply_tuning, true);
            selection.tick(io, node, runtime::monotonic_now());
            if (node.selection() != selection_seen) {  // a swap: the new source's writer is locked afresh
              selection_seen = node.selection();
              measured.release();
            }
          },
      // Only the selected source's samples, from the writer followed, reach the node: every one,
      // in order, in real time as in lockstep (`hdrive simulate`). The high-level law's virtual
      // model advances one period per sample, so a late supervisor that skipped samples would
      // fall behind its reference and kick the servo (docs/control.md "Two hops per cycle").
      .take =
          [&](double start) {
            bool got = false;
            (void)measured.take(io.measured, start, [&](const signals::MeasuredState& s, const nodes::SenderId& from) {
              if (!node.accepts(s)) return;
              m = s;
              got = true;
              measured.accepted(s, from, start);
              serve();
            });
            return got;
          },
      .missing =
          [&] {
            publish(node.on_missing_sample());
            return service::AfterMissing::wait_for_return;  // one fault per outage; wait quietly for the source
          },
      .after_cycle =
          [&] {
            if (node.state() == last_state) return;
            last_state = node.state();
            ctx.status->set_detail(signals::name_of(last_state));
            if (last_state != signals::SupervisorState::fault) {
              (void)fault.clear(signals::name_of(last_state));
              return;
            }
            // The cause in the event itself: the log of a run that faulted must say why.
            char message[160];
            std::snprintf(message, sizeof message, "fault latched: %s", node.fault_reason().c_str());
            (void)fault.raise({.code = signals::code(signals::EventCode::supervisor_fault),
                               .detail = "supervisor fault latched (see hdrive/event); send reset",
                               .event = message},
                              m.t);
          }};
  service::run_on_input(service::stop_flag(ctx), *ctx.status, io.measured,
                        {.first_wait = milliseconds(50), .sample_timeout = sample_timeout}, stats, cycle);
  std::fprintf(stderr, "hdrive-supervisor: refused %llu measured samples from second writers\n",
               static_cast<unsigned long long>(measured.refused()));
  return 0;
}

}  // namespace hdrive::services
