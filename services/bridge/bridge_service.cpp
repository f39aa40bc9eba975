#include "bridge_service.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "hdrive/bridge/bridge_node.h"
#include "hdrive/bridge/comedi_device.h"
#include "hdrive/bridge/emulated_device.h"
#include "hdrive/model/machine_coordinates.h"
#include "hdrive/model/tilt4.h"
#include "hdrive/nodes/source_gate.h"
#include "hdrive/service/command_intake.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/loop_runner.h"
#include "hdrive/signals/event_codes.h"

namespace hdrive::services {
namespace {

/// A trip's event and fault code: 400 + the fault (signals/event_codes.h).
std::uint32_t bridge_trip_code(bridge::BridgeFault f) { return 400u + static_cast<std::uint32_t>(f); }
static_assert(400u + static_cast<std::uint32_t>(bridge::BridgeFault::foreign_writer) ==
              signals::code(signals::EventCode::bridge_foreign_writer));
static_assert(400u + static_cast<std::uint32_t>(bridge::BridgeFault::command_timeout) ==
              signals::code(signals::EventCode::bridge_command_timeout));

using bridge::BridgeFault;
using bridge::BridgeNode;
using bridge::BridgeStatus;
using service::Publisher;
using service::Subscriber;

/// [s] a selection older than this makes the bridge inactive (the supervisor republishes every 50 ms).
constexpr double kSelectionTimeout = 0.5;

struct BridgeIo {
  explicit BridgeIo(transport::Participant& p) : measured(p), commands(p), selection(p), operator_commands(p), parameters(p) {}
  Publisher<signals::MeasuredState> measured;
  Subscriber<signals::CurrentCommand> commands;
  Subscriber<signals::PlantSelection> selection;
  Subscriber<signals::OperatorCommand> operator_commands;
  Subscriber<signals::ParameterUpdate> parameters;
};

/// emulated.params: as given when it exists (relative to the working directory), else relative
/// to the bridge file's folder or its parent (the repository root for deploy/*.yaml).
std::string resolve_params(const std::string& params, const std::string& bridge_file) {
  namespace fs = std::filesystem;
  if (params.empty() || fs::path(params).is_absolute() || fs::exists(params)) return params;
  const fs::path dir = fs::path(bridge_file).parent_path();
  for (const fs::path& base : {dir, dir.parent_path()}) {
    if (fs::exists(base / params)) return (base / params).string();
  }
  return params;
}

/// The emulated rig's plant, placed at the configured home positions at rest (homing then reads 0 offset).
std::unique_ptr<Plant> emulated_plant(const bridge::BridgeConfig& c, const std::string& bridge_file) {
  const bool tilt4 = c.emulated.plant == "tilt4";
  PlantParams p;
  p.model = tilt4 ? ModelKind::tilt4 : ModelKind::rigid3;
  if (!c.emulated.params.empty()) {
    p = load_plant_params(resolve_params(c.emulated.params, bridge_file));
    if ((p.model == ModelKind::tilt4) != tilt4) {
      throw std::runtime_error(bridge_file + ": key 'bridge.emulated.params': holds parameters for the other model than bridge.emulated.plant");
    }
  }
  std::unique_ptr<Plant> plant;
  if (tilt4) {
    plant = std::make_unique<Tilt4Plant>(p.tilt4, MachineGeometry{}, c.emulated.substeps);
  } else {
    plant = std::make_unique<Rigid3Plant>(p.rigid3, MachineGeometry{}, c.emulated.substeps);
  }
  LinkState home;
  home.q = link_from_machine(MachineGeometry{}, {c.encoders[bridge::enc_x].home, c.encoders[bridge::enc_y1].home,
                                                 c.encoders[bridge::enc_y2].home, c.encoders[bridge::enc_link].home});
  home.q_dot.setZero();
  plant->reset(home);
  return plant;
}

/// Test and demonstration hook (emulated rig only): ParameterUpdate target "bridge", name
/// "emulated.limit_switch.N" (N 0..5) or "emulated.amp_fault.N" (N 0..2), value 1 trips, 0 clears.
bool apply_fault_input(bridge::EmulatedDevice& device, const signals::ParameterUpdate& u) {
  if (u.target.view() != "bridge") return false;
  const std::string name(u.name.view());
  const bool on = u.value != 0.0;
  for (const auto& [prefix, count] : {std::pair<std::string, int>{"emulated.limit_switch.", bridge::kLimitSwitches},
                                      std::pair<std::string, int>{"emulated.amp_fault.", bridge::kAmplifiers}}) {
    if (name.size() != prefix.size() + 1 || name.compare(0, prefix.size(), prefix) != 0) continue;
    const int index = name.back() - '0';
    if (index < 0 || index >= count) return false;
    if (count == bridge::kLimitSwitches) {
      device.set_limit_switch(index, on);
    } else {
      device.set_amp_fault(index, on);
    }
    return true;
  }
  return false;
}

/// The trip event and fault detail of `fault`: string literals, since the status reporter keeps
/// the pointer until its thread publishes (status_reporter.h).
const char* trip_message(BridgeFault fault) {
  switch (fault) {
    case BridgeFault::none: return "interlocks clear";
    case BridgeFault::command_timeout: return "interlock command_timeout tripped: amplifiers disabled (send reset)";
    case BridgeFault::late_command: return "interlock late_command tripped: amplifiers disabled (send reset)";
    case BridgeFault::non_finite_command: return "interlock non_finite_command tripped: amplifiers disabled (send reset)";
    case BridgeFault::over_limit_command: return "interlock over_limit_command tripped: amplifiers disabled (send reset)";
    case BridgeFault::limit_switch: return "interlock limit_switch tripped: amplifiers disabled (send reset)";
    case BridgeFault::amp_fault: return "interlock amp_fault tripped: amplifiers disabled (send reset)";
    case BridgeFault::position_limit: return "interlock position_limit tripped: amplifiers disabled (send reset)";
    case BridgeFault::skew_limit: return "interlock skew_limit tripped: amplifiers disabled (send reset)";
    case BridgeFault::device_error: return "interlock device_error tripped: amplifiers disabled (send reset)";
    case BridgeFault::foreign_writer: return "interlock foreign_writer tripped: another writer than the servo commanded currents, amplifiers disabled (send reset)";
  }
  return "interlock (unknown) tripped: amplifiers disabled (send reset)";
}

signals::Lifecycle service_lifecycle(const BridgeNode& node) {
  if (node.lifecycle() == signals::Lifecycle::active && !node.source_active()) return signals::Lifecycle::inactive;
  return node.lifecycle();
}

}  // namespace

int run_bridge(service::ServiceContext& ctx) {
  const service::DeploymentConfig& d = ctx.deployment;
  if (d.timing != service::Timing::realtime) {
    throw std::runtime_error(d.path + ": graph.timing: the bridge runs in real time only (the rig cannot wait)");
  }
  const bridge::BridgeConfig cfg = bridge::load_bridge_config(d.bridge_config);
  const double period = 1.0 / d.simulation.rate;
  if (std::abs(cfg.period - period) > 1e-9 * period) {
    throw std::runtime_error(d.bridge_config + ": key 'bridge.period': " + std::to_string(cfg.period) +
                             " s differs from 1 / graph.rate = " + std::to_string(period) + " s of " + d.path);
  }
  std::unique_ptr<bridge::Device> device;
  bridge::EmulatedDevice* emulated = nullptr;
  if (cfg.device == bridge::DeviceKind::emulated) {
    auto e = std::make_unique<bridge::EmulatedDevice>(emulated_plant(cfg, d.bridge_config), cfg);
    emulated = e.get();
    device = std::move(e);
  } else {
    device = std::make_unique<bridge::ComediDevice>(cfg);
  }
  BridgeNode node(*device, cfg);
  node.on_configure();  // throws DeviceError naming the device
  if (node.home() != BridgeStatus::ok) throw std::runtime_error("hdrive-bridge: homing failed (encoders unreadable)");
  node.set_source_active(false);  // a (re)started bridge is inactive until the supervisor selects it
  if (node.on_activate() != BridgeStatus::ok) {
    throw std::runtime_error("hdrive-bridge: cannot activate: a limit switch or amplifier fault input is active");
  }
  // With the simulator also in the graph the bridge waits for the supervisor's selection; as the
  // only plant source it still does (the supervisor then selects hardware at start).
  nodes::SourceGate gate(signals::PlantSource::hardware, kSelectionTimeout);
  service::CommandIntake intake(service::command_gate_config(period, cfg.safety.max_command_age_periods, cfg.safety.command_timeout_periods),
                                *ctx.status, "hdrive-bridge");
  BridgeIo io(*ctx.participant);
  std::fprintf(stderr, "hdrive-bridge: %s device at %.0f Hz, homed, inactive until selected\n",
               cfg.device == bridge::DeviceKind::emulated ? "emulated" : "comedi", d.simulation.rate);

  ctx.status->set_lifecycle(service_lifecycle(node));
  runtime::LoopStats stats(period);
  runtime::PeriodicTimer timer(period);
  bool active = false;
  service::FaultLatch fault(*ctx.status);  // raised while the node's interlock fault is latched
  std::uint64_t first_active_seq = 0, foreign = 0;
  signals::MeasuredState m;
  service::PacedCycle cycle{
      .before =
          [&](double start) {
            io.selection.take_each([&](const signals::PlantSelection& s) { gate.on_selection(s, start); });
            if (gate.active(start) != active) {
              active = !active;
              node.set_source_active(active);
              first_active_seq = node.seq() + 1;  // the first sample published in this activation
              intake.release();                   // the selection changed: the servo is locked afresh
              ctx.status->post_event(signals::Severity::info, active ? signals::code(signals::EventCode::source_active) : signals::code(signals::EventCode::source_inactive),
                                     active ? "plant source hardware active (selected by the supervisor)"
                                            : "plant source hardware inactive: no measured state, amplifiers off",
                                     m.t);
              ctx.status->set_lifecycle(service_lifecycle(node));
            }
            io.operator_commands.take_each([&](const signals::OperatorCommand& c) {
              if (c.kind != signals::CommandKind::reset || node.lifecycle() != signals::Lifecycle::fault) return;
              const BridgeStatus r = node.reset();
              const bool ok = r == BridgeStatus::ok && node.on_activate() == BridgeStatus::ok;
              if (ok) {
                intake.reset(m.t);
                node.set_source_active(active);
                first_active_seq = node.seq() + 1;
                ctx.status->set_fault(0, "interlock reset");
              }
              fault.assume(node.fault() != BridgeFault::none);  // a reset reports itself
              ctx.status->post_event(ok ? signals::Severity::info : signals::Severity::warning, ok ? signals::code(signals::EventCode::interlock_reset) : signals::code(signals::EventCode::interlock_reset_refused),
                                     ok ? "interlock reset: bridge active again, amplifiers off until enabled"
                                        : "interlock reset refused: a limit switch or amplifier fault input is still active",
                                     m.t);
              ctx.status->set_lifecycle(service_lifecycle(node));
            });
            if (emulated != nullptr) {
              io.parameters.take_each([&](const signals::ParameterUpdate& u) { (void)apply_fault_input(*emulated, u); });
            }
            const BridgeStatus read = node.read(m);
            if (intake.tripped()) m.flags |= signals::flags::foreign_command;
            if (active && read != BridgeStatus::not_homed) io.measured.publish(m);
            return service::Step::run;
          },
      .after =
          [&] {
            if (!active) {
              foreign += intake.drain(io.commands);
            } else {
              intake.take(io.commands, node.seq(), runtime::monotonic_now(), m.t, [&](const signals::CurrentCommand& c) {
                // Answers to samples before this activation are another source's (or pre-reset): not ours.
                if (c.measured_seq < first_active_seq) {
                  ++foreign;
                  return;
                }
                (void)node.command(c);  // every obeyed command is checked (a bad one trips), the last one is held
              });
              if (intake.tripped() && node.fault() == BridgeFault::none) node.on_error(BridgeFault::foreign_writer);
            }
            (void)node.write();
            (void)node.hold_period();
            // The node latches its first fault until a reset: one report per trip.
            if (node.fault() == BridgeFault::none) return;
            const char* text = trip_message(node.fault());
            if (fault.raise({.code = bridge_trip_code(node.fault()), .detail = text, .event = text, .lifecycle = service_lifecycle(node)},
                            m.t)) {
              std::fprintf(stderr, "hdrive-bridge: %s\n", text);
            }
          }};
  service::run_paced(service::stop_flag(ctx), *ctx.status, service::Pacing::grid, timer, stats, cycle);
  node.set_source_active(false);
  (void)node.write();
  node.on_cleanup();
  intake.print_tally(stderr);
  std::fprintf(stderr, "hdrive-bridge: stopped at sample %llu; %llu commands not for this bridge ignored\n",
               static_cast<unsigned long long>(node.seq()), static_cast<unsigned long long>(foreign));
  return 0;
}

}  // namespace hdrive::services
