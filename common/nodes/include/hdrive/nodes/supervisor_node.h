// The supervisor's per-sample logic (hdrive-supervisor and `hdrive simulate`): the experiment
// state machine around the high-level IO-linearizing controller (high_level_controller.h).
//
//   idle --enable--> hold --start EXP--> running --stop/hold/end of experiment--> hold
//   hold|running --disable--> idle;  any --estop or fault--> fault --reset--> idle
//
// idle and fault: set-points disable the amplifiers. hold: the position latched on entering
// hold (valid, zero feed-forward). running: the experiment's reference through (3.11), the IO
// law and the virtual internal model, seeded from the measured state at the start (no jump).
// Faults: a non-finite or out-of-travel measured state while enabled, a tracking error beyond
// tracking_error_limit while running, a missing sample, the controller reporting invalid input,
// or (hardware source only) a sample flagged with a latched bridge interlock (amp_fault,
// limit_switch, watchdog) while enabled.
// Live tuning (issue 13, docs/parameters.md): apply() takes a parameter set prepared off the loop
// at a cycle boundary; gains and limits act from the next sample, the experiment parameters at
// the next start, a controller plugin's tunables (controller.NAME) through its set() between two
// step()s, from the set-point computed from that sample on.
//
// Timing (docs/control.md, "Two hops per cycle"): the set-point computed from sample k is for
// sample k + setpoint_lead(feedback) and says so in measured_seq: k+1 with virtual_model
// feedback (the default), k with measured feedback. So with lead 1 every state change decided at
// sample k (a command handled before it, the end of the experiment, a fault) reaches the servo
// at sample k+1, the first running sample keeps the hold set-point, and the reference of the
// set-point is the experiment's at t_{k+1}. The telemetry row of sample k describes the set-point
// the servo answers sample k with (sent with sample k-1 under lead 1) and the tracking error of
// sample k against its reference; `state` is the state after sample k. The start sample's row
// (its set-point is the hold one) reports the experiment's reference at time 0, the nu the model
// starts with and the model's seed, with zero currents, so every running row has the experiment's
// reference at its sample.
//
// Law (HighLevelLaw): io_linearizing (default) runs the experiment's reference as above, through
// the controller interface (controller_interface.h): the built-in IoLinearizingController (vimfc or
// ideal by controller.feedback) or, when controller_plugin names one, a controller plugin loaded
// at construction (controller_loader.h; docs/controllers.md). A plugin runs as vimfc does: lead 1,
// its set-points through the servo loops; its tunables are the supervisor's controller.NAME, and
// the supervisor's own k0, k1 (the built-in law's) are refused as not_in_use while it runs;
// chained_form runs Appendix A's chained-form stabilisation (chained_form_controller.h) towards
// its configured target from the state at the start, closed on the measured state (lead 0), its
// IO-law currents as the servo's feed-forward (use the servo's ideal mode: the servo loops have no
// reference to follow). After its switch-off (A.1) its set-points disable the amplifiers or
// regulate the switch-off position (the hand-over); the experiment's duration still ends the
// run (then hold, as for every experiment). A state outside the chained form's domain is a fault.
//
// tilt_io runs the experiment's reference through the tilt-aware law (tilt_high_level_controller.h,
// Appendix B's model): three currents (i_Y1, i_Y2, i_X), the beam tilt phi an output regulated
// to 0; the measured tilt4 state comes from the encoders (tilt4_state_from_machine); a state
// the law refuses (|phi| > phi_max: near its singularity) is a fault. Its feedback source sets
// the lead as for the rigid law (virtual_model: servo loops follow its virtual model; measured:
// direct drive, the servo's ideal mode passes its currents to the amplifiers).
// Axis compensation (supervisor.compensation, live; axis_compensation.h): with either IO law the
// set-point's feed-forward also carries the friction (and cogging) currents at the reference of
// the sample it is for; the telemetry's i_*_ff stay the IO law's own.
//
// Plant selection (issue 6, docs/bridge.md "Runtime swap"): the node holds the selected plant
// source and accepts measured samples only from it (accepts()); the service drops the others
// before on_sample. `select-plant sim|hardware` is carried out only in idle (amplifiers off):
// refused while running an experiment, in hold (enabled) and with a latched fault. It changes the
// selection (selection() + 1), forgets the last sample, and refuses enable until the first
// sample of the new source arrived (take_swap_completed() reports that sample once), so hold
// later latches the new source's measured position: no set-point jump. Commands that are invalid in the current state are refused
// with a reason; nothing changes then.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hdrive/control/axis_compensation.h"
#include "hdrive/control/chained_form_controller.h"
#include "hdrive/control/experiments.h"
#include "hdrive/control/high_level_controller.h"
#include "hdrive/control/io_linearizing_controller.h"
#include "hdrive/controller_loader/controller_loader.h"
#include "hdrive/control/tilt_high_level_controller.h"
#include "hdrive/signals/messages.h"
#include "hdrive/tuning/params.h"

namespace hdrive::nodes {

/// What runs an experiment: (3.11) + IO law + virtual model, Appendix A's chained form, or
/// (3.11) + the tilt-aware IO law on Appendix B's model.
enum class HighLevelLaw { io_linearizing, chained_form, tilt_io };

struct SupervisorNodeConfig {
  HighLevelConfig controller{};
  HighLevelLaw law = HighLevelLaw::io_linearizing;
  /// law = io_linearizing: the controller plugin NAME (servo.controller: plugin:NAME) instead of the
  /// built-in law; empty: the built-in. Its context is controller's period, model and geometry.
  std::string controller_plugin;
  std::string controller_plugin_config;  ///< the plugin's configuration (YAML text; empty: none)
  ChainedFormConfig chained{};  ///< used when law = chained_form
  TiltHighLevelConfig tilt{};   ///< used when law = tilt_io (its gains follow controller.gains)
  AxisCompensation compensation_model{};  ///< the twin's axis friction and cogging (axis_compensation.h)
  CompensationMode compensation = CompensationMode::off;  ///< supervisor.compensation
  double travel_limit = 0.35;  ///< |r_x|, |r_y| beyond this while enabled is a fault [m]
  /// |e_r| beyond this while running is a fault [m]; checked against the reference of the
  /// set-point the servo answers the sample with (lead 1), the sample before's under lead 0.
  /// 1 m: never within the travel.
  double tracking_error_limit = 1.0;
  ExperimentParams experiment{};  ///< circle and profile of the experiments started
  double experiment_duration = 0.0;  ///< [s]; 0: each experiment's own length
  signals::PlantSource source = signals::PlantSource::sim;  ///< selected plant source at start
};

/// The sample a set-point computed from sample k is for: k + supervisor_lead(). 1 for (3.11) on the
/// virtual model (docs/control.md "Two hops per cycle") and for a controller plugin; 0 when
/// closing on the measurement, which the chained form always does.
[[nodiscard]] inline std::uint64_t supervisor_lead(const SupervisorNodeConfig& c) {
  if (c.law == HighLevelLaw::chained_form) return 0;
  if (c.law == HighLevelLaw::io_linearizing && !c.controller_plugin.empty()) return 1;
  return setpoint_lead(c.law == HighLevelLaw::tilt_io ? c.tilt.feedback : c.controller.feedback);
}

/// The controller plugin `c` names (c.controller_plugin, law io_linearizing), loaded and created
/// for c.controller's period, model and geometry, its lead checked; nullptr when it names none.
/// What SupervisorNode's constructor does; a deployment is checked with it before any process
/// starts. Throws ControllerLoadError.
[[nodiscard]] std::unique_ptr<LoadedController> load_controller_plugin(const SupervisorNodeConfig& c);

struct SupervisorNodeOutput {
  signals::ServoSetpoint setpoint{};
  signals::SupervisorTelemetry telemetry{};
};

/// An operator command of `kind` with `argument` (an experiment name for start), as `hdrive cmd`
/// sends it: a lockstep graph and `hdrive simulate` start their experiment with these.
[[nodiscard]] signals::OperatorCommand operator_command(signals::CommandKind kind, const std::string& argument = "");

/// A supervisor parameter set prepared off the loop thread (validated, gains built) for
/// SupervisorNode::apply at a cycle boundary. Trivially copyable (tuning::Mailbox).
struct SupervisorTuning {
  tuning::ParamValues values{};
  OuterLoopGains gains{};
};

/// The supervisor's parameters (tuning::supervisor_table) as `config` sets them.
[[nodiscard]] tuning::ParamValues supervisor_params(const SupervisorNodeConfig& config);

/// A controller plugin's tunable NAME is the supervisor's parameter "controller.NAME".
inline constexpr std::string_view kControllerParamPrefix = "controller.";

/// The supervisor's parameters in one process (docs/parameters.md, "A controller plugin's
/// tunables"): tuning::supervisor_table() and, when a controller plugin runs, each of its
/// tunables as controller.NAME (real, live, its unit, [min, max] and default), appended in its
/// table's order. Built off the loop when the supervisor is; read-only afterwards.
class SupervisorParams {
 public:
  /// `config` gives the built-in values, `plugin` (nullptr: the built-in law runs) its tunables
  /// and, from its get(), their values at the start. `plugin_runs`: a plugin is the law (then k0,
  /// k1 are refused as not_in_use), also when it is not at hand (`plugin` nullptr: no tunables).
  /// Throws ControllerLoadError for a tunable the table cannot hold (tuning::ExtendedTable's
  /// rules) or whose get() is not within its bounds.
  SupervisorParams(const SupervisorNodeConfig& config, const Controller* plugin, bool plugin_runs);
  [[nodiscard]] const tuning::ServiceTable& table() const noexcept { return table_->table(); }
  /// The values at the start (the configuration's, the plugin's get()).
  [[nodiscard]] const tuning::ParamValues& initial() const noexcept { return initial_; }
  /// A controller plugin is the law: the supervisor's own k0, k1 tune nothing (not_in_use).
  [[nodiscard]] bool plugin_runs() const noexcept { return plugin_runs_; }
  /// The plugin's name (Controller::set) of table index i >= first_tunable().
  [[nodiscard]] std::string_view tunable(std::size_t i) const noexcept { return tunables_[i - first_tunable()]; }
  [[nodiscard]] std::size_t first_tunable() const noexcept { return table_->first_extra(); }
  [[nodiscard]] std::size_t size() const noexcept { return table().params.size(); }

 private:
  std::unique_ptr<tuning::ExtendedTable> table_;
  std::vector<std::string> tunables_;
  tuning::ParamValues initial_{};
  bool plugin_runs_ = false;
};

/// Validates `request` against the values in force (off the loop): `params`' table and its rules,
/// and k0 or k1 refused as not_in_use when a controller plugin runs. On a refusal `out` is untouched.
[[nodiscard]] tuning::Verdict prepare_supervisor_tuning(const SupervisorParams& params, const tuning::ParamValues& in_force,
                                                        std::span<const tuning::NamedValue> request,
                                                        const tuning::Context& context, SupervisorTuning& out);

class SupervisorNode {
 public:
  /// Throws std::invalid_argument for an invalid configuration (e.g. non-Hurwitz gains), and
  /// ControllerLoadError (one) for a controller plugin that cannot be loaded or has lead 0.
  explicit SupervisorNode(const SupervisorNodeConfig& config);

  /// Handles an operator command; the ack says whether it was carried out and why not.
  [[nodiscard]] signals::CommandAck handle(const signals::OperatorCommand& command);
  /// One measured sample.
  [[nodiscard]] SupervisorNodeOutput on_sample(const signals::MeasuredState& measured);
  /// No sample arrived within the expected time: fault.
  [[nodiscard]] SupervisorNodeOutput on_missing_sample();

  /// Takes a prepared parameter set at a cycle boundary (between two samples): gains and limits
  /// from the next sample on, circle and profile for the next experiment started. Refused
  /// (not_while_running, nothing changes) when it changes an idle-only parameter while an
  /// experiment runs: validation may have seen the service idle. No allocation, lock or throw.
  /// `sample` and `t` stamp the answer.
  tuning::Applied apply(const SupervisorTuning& tuning, std::uint64_t sample, double t) noexcept;
  /// The values in force (param_table() order).
  [[nodiscard]] const tuning::ParamValues& params() const { return params_; }
  /// Its parameter table: the supervisor's and the controller plugin's tunables.
  [[nodiscard]] const SupervisorParams& param_table() const { return *param_table_; }
  /// An experiment runs (idle-only parameters are refused).
  [[nodiscard]] bool running() const { return state_ == signals::SupervisorState::running; }

  [[nodiscard]] signals::SupervisorState state() const { return state_; }
  [[nodiscard]] const std::string& fault_reason() const { return fault_reason_; }
  [[nodiscard]] const std::optional<Experiment>& experiment() const { return experiment_; }
  /// The plant source whose samples feed the loop.
  [[nodiscard]] signals::PlantSource selected_source() const { return source_; }
  /// +1 per accepted change of the selected source (0 at start).
  [[nodiscard]] std::uint64_t selection() const { return selection_; }
  /// True when `measured` comes from the selected source (only those may reach on_sample).
  [[nodiscard]] bool accepts(const signals::MeasuredState& measured) const { return measured.source == source_; }
  /// After a select-plant: true once, at the first sample of the new source (then in last_sample()).
  [[nodiscard]] bool take_swap_completed();
  [[nodiscard]] const std::optional<signals::MeasuredState>& last_sample() const { return last_; }

 private:
  /// A set-point and the telemetry fields describing it (references, nu, IO-law currents).
  struct Plan {
    signals::ServoSetpoint setpoint{};
    signals::SupervisorTelemetry telemetry{};
    bool tracking = false;  // hold or running: the tracking error against it is reported
  };

  void enter_fault(const std::string& reason);
  void enter_hold();
  void plan_running(const signals::MeasuredState& m, const Rigid3State& x, Plan& plan);
  void plan_chained(const Rigid3State& x, double t, Plan& plan);
  /// The tilt-aware law's set-point for reference `ref` at the set-point's sample, from the
  /// tilt4 state expected there.
  void plan_tilt(const Tilt4State& x, const TrajectorySample& ref, Plan& plan);
  /// Adds the axis compensation at `ref` to the set-point's feed-forward.
  void add_compensation(const TrajectorySample& ref, Plan& plan) const;
  void plan_hold(const signals::MeasuredState& m, Plan& plan);
  [[nodiscard]] SupervisorNodeOutput output_for(const signals::MeasuredState& m);
  /// Amplifiers off from the sample after `measured_seq` (lead 1) or from it (lead 0).
  [[nodiscard]] SupervisorNodeOutput disabled_output(std::uint64_t measured_seq);

  /// The io_linearizing law's controller: the plugin's when one is loaded, else the built-in.
  [[nodiscard]] Controller& law() { return plugin_ ? plugin_->controller() : builtin_; }

  SupervisorNodeConfig config_;
  IoLinearizingController builtin_;
  std::unique_ptr<LoadedController> plugin_;  // config.controller_plugin only
  std::unique_ptr<SupervisorParams> param_table_;
  tuning::ParamValues params_;
  std::optional<ChainedFormController> chained_;  // law = chained_form only
  std::optional<TiltHighLevelController> tilt_;   // law = tilt_io only
  std::uint64_t lead_;  // setpoint_lead(): the set-point from sample k is for sample k + lead_
  Plan pending_;        // the set-point for the sample after the last one (lead 1), for its telemetry row
  signals::SupervisorState state_ = signals::SupervisorState::idle;
  std::string fault_reason_;
  std::optional<Experiment> experiment_;
  std::optional<double> t_start_;     // experiment start, latched at its first sample
  bool hold_pending_ = false;         // latch the hold position at the next sample
  MachinePosition hold_position_{};
  std::uint64_t cycle_ = 0;
  std::optional<signals::MeasuredState> last_;
  signals::PlantSource source_ = signals::PlantSource::sim;
  std::uint64_t selection_ = 0;
  bool swap_pending_ = false;    // selected, no sample of the new source yet
  bool swap_completed_ = false;  // the first sample of the new source arrived, not yet reported
};

/// "sim" / "hardware" (also "bridge") -> source; nullopt for another name. Names of states,
/// sources and command kinds: signals::name_of (signals/enums.h).
[[nodiscard]] std::optional<signals::PlantSource> plant_source_from_name(std::string_view name);

}  // namespace hdrive::nodes
