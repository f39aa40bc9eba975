#include "supervisor_service.h"

#include <chrono>
#include <cstdio>

#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/runtime/loop_stats.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/endpoints.h"

namespace hdrive::services {
namespace {

using namespace std::chrono;

struct SupervisorIo {
  explicit SupervisorIo(transport::Participant& p)
      : measured(p), commands(p), setpoints(p), telemetry(p), acks(p) {}
  service::Subscriber<signals::MeasuredState> measured;
  service::Subscriber<signals::OperatorCommand> commands;
  service::Publisher<signals::ServoSetpoint> setpoints;
  service::Publisher<signals::SupervisorTelemetry> telemetry;
  service::Publisher<signals::CommandAck> acks;
};

void handle_commands(SupervisorIo& io, nodes::SupervisorNode& node, service::ServiceContext& ctx) {
  io.commands.take_each([&](const signals::OperatorCommand& c) {
    const signals::CommandAck ack = node.handle(c);
    io.acks.publish(ack);
    std::fprintf(stderr, "hdrive-supervisor: command %llu from %u: %s\n",
                 static_cast<unsigned long long>(c.command_id), c.client_id, std::string(ack.reason.view()).c_str());
    ctx.status->set_detail(nodes::state_name(node.state()));
  });
}

signals::OperatorCommand command(signals::CommandKind kind, const std::string& argument = "") {
  signals::OperatorCommand c;
  c.kind = kind;
  c.argument.assign(argument);
  return c;
}

}  // namespace

int run_supervisor(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  const bool lockstep = d.timing == service::Timing::lockstep;
  const double period = 1.0 / d.simulation.rate;
  nodes::SupervisorNode node(sim::supervisor_node_config(d.simulation));
  SupervisorIo io(*ctx.participant);
  if (lockstep) {
    for (const auto& c : {command(signals::CommandKind::enable), command(signals::CommandKind::start, d.simulation.experiment)}) {
      const auto ack = node.handle(c);
      if (!ack.accepted) throw std::runtime_error(std::string(ack.reason.view()));
    }
  }
  const auto sample_timeout = duration_cast<nanoseconds>(
      duration<double>(lockstep ? d.lockstep_timeout : d.sample_timeout_periods * period));

  ctx.status->set_lifecycle(signals::Lifecycle::active);
  ctx.status->set_detail(nodes::state_name(node.state()));
  runtime::LoopStats stats(period);
  signals::MeasuredState m;
  bool seen_sample = false;
  signals::SupervisorState last_state = node.state();
  while (!ctx.stop_requested()) {
    handle_commands(io, node, ctx);
    if (!io.measured.wait(seen_sample ? sample_timeout : nanoseconds(milliseconds(100)))) {
      if (!seen_sample) continue;
      const auto out = node.on_missing_sample();
      io.setpoints.publish(out.setpoint);
      io.telemetry.publish(out.telemetry);
      seen_sample = false;  // one fault per outage; wait quietly for the source to return
    } else {
      const double start = runtime::monotonic_now();
      if (!io.measured.take_latest(m)) continue;
      seen_sample = true;
      const auto out = node.on_sample(m);
      io.setpoints.publish(out.setpoint);
      io.telemetry.publish(out.telemetry);
      stats.record(start, runtime::monotonic_now());
      ctx.status->publish_stats(stats.snapshot());
    }
    if (node.state() != last_state) {
      last_state = node.state();
      ctx.status->set_detail(nodes::state_name(last_state));
      if (last_state == signals::SupervisorState::fault) {
        ctx.status->set_fault(1, "supervisor fault latched (see hdrive/event); send reset");
        ctx.status->post_event(signals::Severity::error, 1, "fault latched", m.t);
      } else {
        ctx.status->set_fault(0, nodes::state_name(last_state));
      }
    }
  }
  return 0;
}

}  // namespace hdrive::services
