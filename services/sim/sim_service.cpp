#include "sim_service.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/control/experiments.h"
#include "hdrive/nodes/log_backpressure.h"
#include "hdrive/nodes/sim_node.h"
#include "hdrive/nodes/source_gate.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/command_intake.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/graph_wiring.h"
#include "hdrive/service/logger_pacing.h"
#include "hdrive/service/loop_runner.h"
#include "hdrive/signals/event_codes.h"

namespace hdrive::services {
namespace {

using namespace std::chrono;
using service::Publisher;
using service::Subscriber;

/// [s] a selection older than this makes the sim inactive (the supervisor republishes every 50 ms).
constexpr double kSelectionTimeout = 0.5;

struct SimIo {
  explicit SimIo(transport::Participant& p)
      : measured(p), truth(p), commands(p), selection(p), progress(p), status(p), operator_commands(p) {}
  Publisher<signals::MeasuredState> measured;
  Publisher<signals::PlantTruth> truth;
  Subscriber<signals::CurrentCommand> commands;
  Subscriber<signals::PlantSelection> selection;
  Subscriber<signals::LoggerProgress> progress;
  Subscriber<signals::ServiceStatus> status;
  Subscriber<signals::OperatorCommand> operator_commands;  // `reset` clears a command-gate trip
};

/// Lockstep start: the listed peers whose newest status is not yet active (each turns active once
/// its endpoints are matched on its own side, service::await_wiring), or "" when none.
std::string inactive_peer(SimIo& io, const std::vector<std::string>& peers, std::vector<bool>& active) {
  io.status.take_each([&](const signals::ServiceStatus& s) {
    for (std::size_t i = 0; i < peers.size(); ++i)
      if (s.name.view() == peers[i]) active[i] = s.lifecycle == signals::Lifecycle::active;
  });
  for (std::size_t i = 0; i < peers.size(); ++i)
    if (!active[i]) return "hdrive-" + peers[i] + " not active yet";
  return "";
}

/// Lockstep: waits for the command answering sample `seq` (through the command gate). False
/// when none came in time.
bool wait_command(SimIo& io, service::CommandIntake& intake, std::uint64_t seq, double t, double timeout,
                  signals::CurrentCommand& out) {
  const auto deadline = steady_clock::now() + duration<double>(timeout);
  bool got = false;
  while (!got) {
    const auto left = deadline - steady_clock::now();
    if (left <= nanoseconds(0)) return false;
    if (!io.commands.wait(duration_cast<nanoseconds>(left))) continue;
    intake.take(io.commands, seq, runtime::monotonic_now(), t, [&](const signals::CurrentCommand& c) {
      if (c.measured_seq == seq) {
        out = c;
        got = true;
      }
    });
    if (intake.tripped()) return false;
  }
  return true;
}

}  // namespace

int run_sim(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  const bool lockstep = d.timing == service::Timing::lockstep;
  nodes::SimNode node(nodes::make_plant(d.simulation), nodes::sim_node_config(d.simulation));
  const auto experiment = experiment_by_name(d.simulation.experiment, 1.0 / d.simulation.rate);
  node.reset(link_state_of(experiment->x0));
  const double duration = d.simulation.duration > 0.0 ? d.simulation.duration : experiment->duration;
  const auto steps_total = static_cast<std::uint64_t>(std::llround(duration * d.simulation.rate));

  SimIo io(*ctx.participant);
  const std::int32_t readers = service::measured_state_readers(d);
  if (!service::wait_for_peers(ctx, readers, "readers of hdrive/measured_state",
                               [&] { return io.measured.writer().status().matched_readers; })) {
    return 0;
  }
  // Lockstep runs as fast as the graph can; the logger paces it (nodes/log_backpressure.h).
  const std::size_t recorders = service::lockstep_recorders(d);
  bool pace_by_logger = lockstep && recorders > 0;
  nodes::LogBackpressure backpressure(service::lockstep_log_window(d), recorders > 0 ? recorders : 1);
  if (service::lists(d, "servo") &&
      !service::wait_for_peers(ctx, 1, "the servo's hdrive/current_command",
                               [&] { return io.commands.reader().status().matched_writers; })) {
    return 0;
  }
  if (lockstep) {
    // Both sides of every loop topic matched before sample 0 (cross-vendor matching is
    // asymmetric by seconds): this process's endpoints, then every peer's (their status).
    // The logger's progress reader is one of them: pacing starts with it matched.
    const std::vector<std::string> peers = service::lockstep_peers(d);
    std::vector<bool> active(peers.size(), false);
    if (!service::wait_until_ready(ctx, [&] {
          std::string missing = service::unwired_endpoint(d);
          return missing.empty() ? inactive_peer(io, peers, active) : missing;
        })) {
      return 0;
    }
  }
  // A match seen by this writer may not be complete on the reader's side yet (discovery is
  // asymmetric): give every reader a moment so the first samples are not lost to any of them.
  std::this_thread::sleep_for(milliseconds(500));
  std::fprintf(stderr, "hdrive-sim: %s at %.0f Hz, %s plant, experiment %s initial state\n",
               service::timing_name(d.timing), d.simulation.rate,
               d.simulation.plant == nodes::PlantKind::tilt4 ? "tilt4" : "rigid3", d.simulation.experiment.c_str());

  // With the hardware bridge in the graph, the sim feeds the loop only while the supervisor
  // selects it (docs/bridge.md "Runtime swap"); alone, it is the plant source as before.
  const bool gated = service::lists(d, "bridge");
  nodes::SourceGate gate(signals::PlantSource::sim, kSelectionTimeout);
  bool active = !gated;
  ctx.status->set_lifecycle(gated ? signals::Lifecycle::inactive : signals::Lifecycle::active);
  const double period = 1.0 / d.simulation.rate;
  runtime::LoopStats stats(period);
  runtime::PeriodicTimer timer(period);
  service::CommandIntake intake(service::command_gate_config(period, node.config().watchdog_periods, node.config().watchdog_periods), *ctx.status, "hdrive-sim");
  std::uint64_t late = 0, missing = 0;
  double first_sample_at = 0.0, last_sample_at = 0.0;  // [s] monotonic: the steady state, from the first sample to the last step
  service::FaultLatch watchdog(*ctx.status);
  service::PacedCycle cycle{
      .before =
          [&](double start) {
            if (gated) {
              io.selection.take_each([&](const signals::PlantSelection& s) { gate.on_selection(s, start); });
              if (gate.active(start) != active) {
                active = !active;
                ctx.status->set_lifecycle(active ? signals::Lifecycle::active : signals::Lifecycle::inactive);
                intake.release();  // the selection changed: the servo is locked afresh
                ctx.status->post_event(signals::Severity::info, active ? signals::code(signals::EventCode::source_active) : signals::code(signals::EventCode::source_inactive),
                                       active ? "plant source sim active (selected by the supervisor)"
                                              : "plant source sim inactive: no measured state, no current",
                                       node.time());
              }
            }
            if (!active) return service::Step::idle;
            if (pace_by_logger &&
                !service::wait_for_logger(io.progress, backpressure, [&] { return backpressure.may_publish(node.seq()); }, d.lockstep_timeout)) {
              pace_by_logger = false;
              ctx.status->post_event(signals::Severity::warning, signals::code(signals::EventCode::logger_stalled),
                                     "a recorder (logger or telemetry) stopped reporting progress: lockstep goes on without waiting for it", node.time());
              std::fprintf(stderr, "hdrive-sim: the recorders are %llu samples behind for %.1f s: no longer waiting for them\n",
                           static_cast<unsigned long long>(node.seq() - backpressure.recorded_until()), d.lockstep_timeout);
            }
            io.operator_commands.take_each([&](const signals::OperatorCommand& c) {
              if (c.kind == signals::CommandKind::reset) intake.reset(node.time());
            });
            signals::MeasuredState m = node.measure();
            if (intake.tripped()) m.flags |= signals::flags::foreign_command;
            if (first_sample_at == 0.0) first_sample_at = runtime::monotonic_now();
            io.measured.publish(m);
            return service::Step::run;
          },
      .after =
          [&] {
            signals::CurrentCommand cmd;
            bool got = false;
            if (lockstep) {
              got = wait_command(io, intake, node.seq(), node.time(), d.lockstep_timeout, cmd);
            } else {
              // The gate passes answers to this or earlier samples only, each newer than the last.
              intake.take(io.commands, node.seq(), runtime::monotonic_now(), node.time(), [&](const signals::CurrentCommand& c) {
                cmd = c;
                got = true;
              });
              if (got && cmd.measured_seq != node.seq()) ++late;
            }
            if (intake.tripped()) {  // a persistent foreign writer: amplifiers off until reset
              cmd = signals::CurrentCommand{};
              cmd.measured_seq = node.seq();
              got = true;
            }
            if (got) {
              if (node.apply(cmd) != nodes::CommandRejection::none) {
                ctx.status->post_event(signals::Severity::error, signals::code(signals::EventCode::command_invalid), "command refused (non-finite or over the current limit): currents zeroed", node.time());
              }
            } else {
              ++missing;
            }
            io.truth.publish(node.truth());
            if (!node.advance()) {
              ctx.status->post_event(signals::Severity::error, signals::code(signals::EventCode::plant_model_failed), "plant model failed (non-finite state): currents zeroed", node.time());
            }
            if (intake.tripped()) {
              // the gate's fault stands; the watchdog cannot trip while the gate holds the currents off
              watchdog.assume(node.watchdog_tripped());
            } else if (node.watchdog_tripped()) {
              (void)watchdog.raise({.code = signals::code(signals::EventCode::command_watchdog),
                                    .detail = "watchdog: commands stopped, currents zeroed",
                                    .severity = signals::Severity::warning,
                                    .event = "watchdog: no current command, currents zeroed"},
                                   node.time());
            } else {
              (void)watchdog.clear("commands resumed");
            }
          },
      // Inactive: publishes nothing into the loop, drains and ignores commands, holds zero current.
      .idle =
          [&] {
            intake.drain(io.commands);
            signals::CurrentCommand off;
            off.measured_seq = node.seq();
            (void)node.apply(off);
            (void)node.advance();
          },
      .more = [&] { return !lockstep || node.seq() < steps_total; },
      .recorded =
          [&](double end) {
            if (lockstep && active) last_sample_at = end;
          }};
  service::run_paced(service::stop_flag(ctx), *ctx.status, lockstep ? service::Pacing::lockstep : service::Pacing::grid,
                     timer, stats, cycle);
  // The graph stops when the sim exits: first let the logger record the last samples.
  if (pace_by_logger && !ctx.stop_requested() &&
      !service::wait_for_logger(io.progress, backpressure, [&] { return backpressure.recorded_until() >= node.seq(); }, d.lockstep_timeout)) {
    std::fprintf(stderr, "hdrive-sim: the logger has recorded samples below %llu only, of %llu\n",
                 static_cast<unsigned long long>(backpressure.recorded_until()),
                 static_cast<unsigned long long>(node.seq()));
  }
  intake.print_tally(stderr);
  if (lockstep && first_sample_at > 0.0 && node.seq() > 1) {
    // The graph's own steady state (scripts/bench reads this line): from the first sample on,
    // the logger's pacing included, start-up and the final wait for the logger excluded.
    const double wall = last_sample_at - first_sample_at;
    std::fprintf(stderr, "hdrive-sim: lockstep steady state: %.3f simulated s in %.3f s wall (%.2f simulated s per wall s)\n",
                 static_cast<double>(node.seq() - 1) * period, wall, wall > 0.0 ? static_cast<double>(node.seq() - 1) * period / wall : 0.0);
  }
  std::fprintf(stderr, "hdrive-sim: stopped at sample %llu (t = %.3f s); %llu late and %llu missing commands\n",
               static_cast<unsigned long long>(node.seq()), node.time(), static_cast<unsigned long long>(late),
               static_cast<unsigned long long>(missing));
  return 0;
}

}  // namespace hdrive::services
