// The closed loop's configuration, the one fact every node configuration is derived from: the
// deployment file's graph and services sections (hdrive_service, deployment.h) and `hdrive
// simulate`'s flags both fill a SimulationConfig, and the graph's services and the in-process
// simulator (sim::ClosedLoop) build their plant and their node configurations from it with the
// functions below, so the distribution cannot change the control behaviour.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hdrive/control/axis_compensation.h"
#include "hdrive/control/chained_form_controller.h"
#include "hdrive/control/tilt_io_law.h"
#include "hdrive/model/plant.h"
#include "hdrive/model/tilt4.h"
#include "hdrive/nodes/servo_node.h"
#include "hdrive/nodes/sim_node.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/tuning/params.h"
#include "hdrive/twin/twin_effects.h"

namespace hdrive::nodes {

enum class PlantKind { rigid3, tilt4 };
/// ideal and vimfc: (3.11) + IO law without / through the servo loops; chained: Appendix A's
/// chained-form stabilisation, its IO-law currents straight to the amplifiers (servo ideal mode,
/// the 5 A limit). tilt_vimfc and tilt_direct: (3.11) + the tilt-aware IO law on Appendix B's
/// model (tilt_high_level_controller.h) through the servo loops, or driving the amplifiers
/// directly (direct drive: (3.11) on the measured outputs, the servo node's ideal mode with its
/// refusals and the servo's current limit, 5 A by default; docs/control.md "Direct drive").
/// plugin: a controller plugin (SimulationConfig::controller_plugin; docs/controllers.md), run as
/// vimfc is: (3.11)-like set-points one sample ahead through the servo loops.
enum class ControllerKind { ideal, vimfc, chained, tilt_vimfc, tilt_direct, plugin };
/// "ideal", "vimfc", "chained", "tilt-vimfc", "tilt-direct": the names the command line, the
/// deployment file and the log use.
[[nodiscard]] const char* controller_name(ControllerKind kind);
/// The kind named `name`; std::nullopt for any other name.
[[nodiscard]] std::optional<ControllerKind> controller_by_name(std::string_view name);
/// Every controller name, for messages and choices.
inline constexpr std::array<const char*, 5> kControllerNames{"vimfc", "ideal", "chained", "tilt-vimfc", "tilt-direct"};
/// "plugin:NAME" names the controller plugin NAME (libhdrive_controller_NAME.so, docs/controllers.md).
inline constexpr std::string_view kPluginPrefix = "plugin:";
/// A controller as the command line and the deployment file name it.
struct ControllerChoice {
  ControllerKind kind = ControllerKind::vimfc;
  std::string plugin;  ///< kind = plugin: its NAME
};
/// One of kControllerNames or "plugin:NAME" (NAME not empty); std::nullopt for anything else. Whether
/// the plugin exists is found out when it is loaded.
[[nodiscard]] std::optional<ControllerChoice> controller_choice(std::string_view name);
/// "vimfc, ideal, ..., plugin:NAME": every name controller_choice() takes, for messages.
[[nodiscard]] std::string controller_choices();
/// The controller's servo loops run (vimfc, tilt-vimfc, a plugin); otherwise the servo passes the feed-forward.
[[nodiscard]] constexpr bool uses_servo_loops(ControllerKind k) {
  return k == ControllerKind::vimfc || k == ControllerKind::tilt_vimfc || k == ControllerKind::plugin;
}

struct SimulationConfig {
  std::string experiment = "periodic";   ///< periodic | constant (chapter 4)
  ControllerKind controller = ControllerKind::vimfc;
  std::string controller_plugin;         ///< controller = plugin: the plugin's NAME
  std::string controller_config;         ///< controller = plugin: its configuration (YAML text; empty: none)
  PlantKind plant = PlantKind::rigid3;
  double rate = 2000.0;                  ///< control rate [Hz]
  double duration = 0.0;                 ///< [s]; 0: the experiment's own length
  int substeps = 1;                      ///< RK4 sub-steps per period
  Rigid3Params rigid3{};                 ///< plant parameters when plant = rigid3
  Tilt4Params tilt4{};                   ///< plant parameters when plant = tilt4
  twin::TwinEffects twin{};              ///< the digital twin's effects (docs/twin.md); all off: the nominal plant
  Rigid3Params controller_model{};       ///< the IO law's model (Table 4.1)
  double current_limit = 0.0;            ///< amplifier limit [A]; 0: servo default (vimfc, chained), none (ideal)
  ChainedFormConfig chained{};           ///< chained: target, alpha, hand-over, gains (model and period from above)
  /// tilt-vimfc, tilt-direct: the tilt-aware law's model; none: the plant's tilt4 parameter set
  /// (`tilt4`, the nominal part of the twin's file), Table B.2 for a rigid3 plant.
  std::optional<Tilt4Params> tilt_law_model;
  TiltIoDomain tilt_domain{};            ///< the tilt-aware law's domain (phi_max)
  double feed_forward_scale = 1.0;       ///< servo.feed_forward_scale, [0, 1]
  /// supervisor.compensation: axis friction (and cogging) feed-forward from `twin`'s models.
  CompensationMode compensation = CompensationMode::off;
  std::optional<Rigid3State> initial_state;  ///< replaces the experiment's x0 (studies perturb it)
  /// Parameter changes at given samples (`--set-at`, graph.set_at; issue 13): each applied before
  /// the measured sample it names, by the same node code in a lockstep graph.
  std::vector<tuning::ScheduledSet> schedule;
};

/// The name `config`'s controller goes by (the log's _meta controller): controller_name(), or
/// plugin:NAME for a plugin.
[[nodiscard]] std::string controller_label(const SimulationConfig& config);

/// Builds the plant named by the configuration (throws std::invalid_argument when invalid): the
/// nominal model, or, when any twin effect is on, a twin::TwinPlant around it.
[[nodiscard]] std::unique_ptr<Plant> make_plant(const SimulationConfig& config);
/// Node configurations derived from a simulation configuration; the services use the same.
[[nodiscard]] SimNodeConfig sim_node_config(const SimulationConfig& config);
[[nodiscard]] ServoNodeConfig servo_node_config(const SimulationConfig& config);
[[nodiscard]] SupervisorNodeConfig supervisor_node_config(const SimulationConfig& config);

/// A configured tunable a live set would be refused (issue 13: configuration and wire, one
/// validation): the service and the verdict ("refused (not_hurwitz): k1: ...").
struct ConfiguredRefusal {
  std::string service;
  std::string message;
};
/// The supervisor's and (vimfc) the servo's configured values through the rules of a live set,
/// as one request against the table's defaults with the service idle; nullopt when they pass.
/// `supervisor`, `servo`: whether that service runs (a graph may list only some).
[[nodiscard]] std::optional<ConfiguredRefusal> configured_refusal(const SimulationConfig& config, bool supervisor = true,
                                                                  bool servo = true);

/// config.schedule grouped into requests (tuning::group_schedule); a change for a service other
/// than supervisor and servo is refused (throws std::invalid_argument): the closed loop tunes those only.
[[nodiscard]] std::vector<tuning::ScheduledRequest> scheduled_requests(const SimulationConfig& config);

/// Validates config.schedule as sim::ClosedLoop and the graph's services will (throws
/// std::invalid_argument with the first refusal: rule and reason).
void validate_schedule(const SimulationConfig& config);

}  // namespace hdrive::nodes

