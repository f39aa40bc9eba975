#include "hdrive/nodes/simulation_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hdrive/nodes/tuning_schedule.h"
#include "hdrive/twin/twin_plant.h"

namespace hdrive::nodes {

const char* controller_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::ideal: return "ideal";
    case ControllerKind::chained: return "chained";
    case ControllerKind::tilt_vimfc: return "tilt-vimfc";
    case ControllerKind::tilt_direct: return "tilt-direct";
    case ControllerKind::plugin: return "plugin";
    case ControllerKind::vimfc: break;
  }
  return "vimfc";
}

std::optional<ControllerKind> controller_by_name(std::string_view name) {
  for (const auto kind : {ControllerKind::vimfc, ControllerKind::ideal, ControllerKind::chained,
                          ControllerKind::tilt_vimfc, ControllerKind::tilt_direct}) {
    if (name == controller_name(kind)) return kind;
  }
  return std::nullopt;
}

std::optional<ControllerChoice> controller_choice(std::string_view name) {
  if (name.starts_with(kPluginPrefix)) {
    if (name.size() == kPluginPrefix.size()) return std::nullopt;
    return ControllerChoice{ControllerKind::plugin, std::string(name.substr(kPluginPrefix.size()))};
  }
  if (const auto kind = controller_by_name(name)) return ControllerChoice{*kind, {}};
  return std::nullopt;
}

std::string controller_label(const SimulationConfig& c) {
  if (c.controller == ControllerKind::plugin) return std::string(kPluginPrefix) + c.controller_plugin;
  return controller_name(c.controller);
}

std::string controller_choices() {
  std::string s;
  for (const char* n : kControllerNames) s += std::string(n) + ", ";
  return s + std::string(kPluginPrefix) + "NAME";
}

namespace {

void validate(const SimulationConfig& c) {
  if (!(c.rate >= 1.0 && c.rate <= 100000.0)) throw std::invalid_argument("rate must be in 1..100000 Hz");
  if (!(c.duration >= 0.0) || !std::isfinite(c.duration)) throw std::invalid_argument("duration must be >= 0 s");
  if (c.substeps < 1) throw std::invalid_argument("substeps must be >= 1");
  if (!(c.current_limit >= 0.0) || !std::isfinite(c.current_limit)) throw std::invalid_argument("current limit must be >= 0 A");
  if (!(c.feed_forward_scale >= 0.0 && c.feed_forward_scale <= 1.0)) throw std::invalid_argument("feed-forward scale must be in [0, 1]");
  if (c.controller == ControllerKind::plugin && c.controller_plugin.empty()) {
    throw std::invalid_argument("controller plugin: no plugin name (plugin:NAME)");
  }
}

}  // namespace

std::unique_ptr<Plant> make_plant(const SimulationConfig& c) {
  validate(c);
  if (c.twin.any()) {
    if (c.plant == PlantKind::tilt4) return std::make_unique<twin::Tilt4Twin>(c.tilt4, c.twin, 1.0 / c.rate, MachineGeometry{}, c.substeps);
    return std::make_unique<twin::Rigid3Twin>(c.rigid3, c.twin, 1.0 / c.rate, MachineGeometry{}, c.substeps);
  }
  if (c.plant == PlantKind::tilt4) return std::make_unique<Tilt4Plant>(c.tilt4, MachineGeometry{}, c.substeps);
  return std::make_unique<Rigid3Plant>(c.rigid3, MachineGeometry{}, c.substeps);
}

SimNodeConfig sim_node_config(const SimulationConfig& c) {
  SimNodeConfig s;
  s.period = 1.0 / c.rate;
  // The ideal controller has no amplifier model: the report's simulation applies the IO law's
  // currents as they are, so the simulated amplifier is given a limit no command reaches.
  s.current_limit = c.current_limit > 0.0 ? c.current_limit
                    : c.controller == ControllerKind::ideal ? 1e9
                                                            : ServoLoop3Config{}.current_limit;
  return s;
}

ServoNodeConfig servo_node_config(const SimulationConfig& c) {
  ServoNodeConfig s;
  s.loop = default_servo_loop3_config(c.controller_model, 1.0 / c.rate);
  // The servo limits its commands to the amplifier's limit (ideal: one no IO-law current reaches).
  s.loop.current_limit = sim_node_config(c).current_limit;
  s.mode = uses_servo_loops(c.controller) ? ServoMode::vimfc : ServoMode::ideal;
  s.feed_forward_scale = c.feed_forward_scale;
  // The supervisor's travel: a set-point beyond it is refused by the servo too (servo_node.h).
  const SupervisorNodeConfig sup = supervisor_node_config(c);
  s.travel_limit = sup.travel_limit;
  s.geometry = sup.controller.geometry;
  return s;
}

SupervisorNodeConfig supervisor_node_config(const SimulationConfig& c) {
  SupervisorNodeConfig s;
  s.controller.model = c.controller_model;
  s.controller.sample_period = 1.0 / c.rate;
  s.experiment_duration = c.duration;
  // Ideal: the IO law alone, so (3.11) must close on the measured outputs.
  s.controller.feedback = c.controller == ControllerKind::ideal ? FeedbackSource::measured
                                                                : FeedbackSource::virtual_model;
  if (c.controller == ControllerKind::plugin) {
    s.controller_plugin = c.controller_plugin;
    s.controller_plugin_config = c.controller_config;
  }
  if (c.controller == ControllerKind::chained) {
    s.law = HighLevelLaw::chained_form;
    s.chained = c.chained;
    s.chained.model = c.controller_model;
    s.chained.sample_period = 1.0 / c.rate;
  }
  if (c.controller == ControllerKind::tilt_vimfc || c.controller == ControllerKind::tilt_direct) {
    s.law = HighLevelLaw::tilt_io;
    s.tilt.model = c.tilt_law_model.value_or(c.plant == PlantKind::tilt4 ? c.tilt4 : Tilt4Params{});
    s.tilt.domain = c.tilt_domain;
    // Direct drive has no servo loops to follow a virtual model: (3.11) closes on the measurement.
    s.tilt.feedback = c.controller == ControllerKind::tilt_direct ? FeedbackSource::measured : FeedbackSource::virtual_model;
  }
  // The compensation uses the twin's own models and the plant's motor constant (the twin divides by it).
  s.compensation_model.friction = c.twin.friction;
  s.compensation_model.smoothing = c.twin.friction_smoothing;
  s.compensation_model.cogging = c.twin.cogging;
  s.compensation_model.k_m = c.plant == PlantKind::tilt4 ? c.tilt4.k_m : c.rigid3.k_m;
  s.compensation = c.compensation;
  return s;
}

namespace {

std::optional<ConfiguredRefusal> refusal_of(const tuning::ServiceTable& table, const tuning::ParamValues& configured,
                                            const tuning::Context& context) {
  const tuning::Verdict v = tuning::validate_configured(table, configured, context);
  if (v.ok()) return std::nullopt;
  return ConfiguredRefusal{std::string(table.service), v.message()};
}

}  // namespace

std::optional<ConfiguredRefusal> configured_refusal(const SimulationConfig& c, bool supervisor, bool servo_loops) {
  const SupervisorNodeConfig sup = supervisor_node_config(c);
  tuning::Context sup_context;
  sup_context.sample_period = sup.controller.sample_period;
  if (supervisor) {
    if (auto r = refusal_of(tuning::supervisor_table(), supervisor_params(sup), sup_context)) return r;
  }
  // The servo's tunables act only in its loops.
  if (!servo_loops || !uses_servo_loops(c.controller)) return std::nullopt;
  const ServoNodeConfig servo = servo_node_config(c);
  return refusal_of(tuning::servo_table(), servo_params(servo), servo_context(servo, sim_node_config(c).current_limit));
}

std::vector<tuning::ScheduledRequest> scheduled_requests(const SimulationConfig& c) {
  std::vector<tuning::ScheduledRequest> g = tuning::group_schedule(c.schedule);
  for (const tuning::ScheduledRequest& r : g) {
    if (r.service != tuning::servo_table().service && r.service != tuning::supervisor_table().service) {
      throw std::invalid_argument("change at sample " + std::to_string(r.sample) + " for " + r.service + " refused (" +
                                  tuning::rule_name(tuning::Rule::unknown_service) +
                                  "): the closed loop tunes supervisor and servo only");
    }
  }
  return g;
}

void validate_schedule(const SimulationConfig& c) {
  const auto g = scheduled_requests(c);
  const SupervisorNodeConfig sup = supervisor_node_config(c);
  if (std::any_of(g.begin(), g.end(), [](const auto& r) { return r.service == tuning::supervisor_table().service; })) {
    // The supervisor's table as its process will have it: a controller plugin's tunables included.
    const auto plugin = load_controller_plugin(sup);
    const SupervisorParams params(sup, plugin ? &plugin->controller() : nullptr, plugin != nullptr);
    (void)prepare_supervisor_schedule(params, sup.controller.sample_period, g);
  }
  (void)prepare_servo_schedule(servo_node_config(c), sim_node_config(c).current_limit, g);
}

}  // namespace hdrive::nodes
