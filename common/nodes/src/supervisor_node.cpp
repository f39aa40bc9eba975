#include "hdrive/nodes/supervisor_node.h"

#include <cmath>

#include "hdrive/model/machine_coordinates.h"
#include "hdrive/signals/reflect.h"

namespace hdrive::nodes {
namespace {

using signals::CommandKind;
using signals::SupervisorState;

Rigid3State link_state(const MachineGeometry& g, const signals::MeasuredState& m) {
  Rigid3State x;
  x.head<3>() = link_from_machine(g, {m.x, m.y1, m.y2, m.theta});
  x.tail<3>() = link_rate_from_machine({m.x_dot, m.y1_dot, m.y2_dot, m.theta_dot});
  return x;
}

/// The running row's reference, nu and virtual model position.
void set_reference(signals::SupervisorTelemetry& tm, const TrajectorySample& ref, const Vec2& nu, const Vec2& virtual_position) {
  tm.r_x_ref = ref.position(0);
  tm.r_y_ref = ref.position(1);
  tm.r_x_ref_dot = ref.velocity(0);
  tm.r_y_ref_dot = ref.velocity(1);
  tm.r_x_ref_ddot = ref.acceleration(0);
  tm.r_y_ref_ddot = ref.acceleration(1);
  tm.nu_x = nu(0);
  tm.nu_y = nu(1);
  tm.r_x_virtual = virtual_position(0);
  tm.r_y_virtual = virtual_position(1);
}

/// An enabling set-point's positions, velocities and current feed-forward.
void set_servo_targets(signals::ServoSetpoint& sp, const ServoSetpoints& s, const MachineCurrents& ff) {
  sp.enable = sp.valid = true;
  sp.x_pos = s.position.x;
  sp.y1_pos = s.position.y1;
  sp.y2_pos = s.position.y2;
  sp.x_vel = s.velocity.x;
  sp.y1_vel = s.velocity.y1;
  sp.y2_vel = s.velocity.y2;
  sp.x_i_ff = ff.i_x;
  sp.y1_i_ff = ff.i_y1;
  sp.y2_i_ff = ff.i_y2;
}

}  // namespace

signals::OperatorCommand operator_command(signals::CommandKind kind, const std::string& argument) {
  signals::OperatorCommand c;
  c.kind = kind;
  c.argument.assign(argument);
  return c;
}

std::optional<signals::PlantSource> plant_source_from_name(std::string_view name) {
  if (name == "bridge") return signals::PlantSource::hardware;  // the hardware source's other name
  const auto s = signals::enum_from_name<signals::PlantSource>(name);
  return s == signals::PlantSource::none ? std::nullopt : s;
}

tuning::ParamValues supervisor_params(const SupervisorNodeConfig& c) {
  namespace p = tuning::supervisor_param;
  tuning::ParamValues v;
  v[p::k0] = c.controller.gains.k0();
  v[p::k1] = c.controller.gains.k1();
  v[p::travel_limit] = c.travel_limit;
  v[p::tracking_error_limit] = c.tracking_error_limit;
  v[p::circle_radius] = c.experiment.circle_radius;
  v[p::circle_frequency] = c.experiment.circle_frequency;
  v[p::circle_centre_x] = c.experiment.circle_centre(0);
  v[p::circle_centre_y] = c.experiment.circle_centre(1);
  v[p::profile_target_x] = c.experiment.profile_target(0);
  v[p::profile_target_y] = c.experiment.profile_target(1);
  v[p::profile_v_max] = c.experiment.profile_bounds.velocity;
  v[p::profile_a_max] = c.experiment.profile_bounds.acceleration;
  v[p::profile_j_max] = c.experiment.profile_bounds.jerk;
  v[p::compensation] = static_cast<double>(static_cast<int>(c.compensation));
  return v;
}

namespace {

std::vector<tuning::ExtraParam> controller_params(const Controller* plugin) {
  std::vector<tuning::ExtraParam> out;
  if (plugin == nullptr) return out;
  for (const ControllerTunable& t : plugin->tunables()) {
    const std::string name = t.name != nullptr ? t.name : "";
    out.push_back({std::string(kControllerParamPrefix) + name, t.unit != nullptr ? t.unit : "", t.min, t.max,
                   t.default_value, std::string("controller plugin ") + plugin->name() + "'s tunable " + name});
  }
  return out;
}

}  // namespace

SupervisorParams::SupervisorParams(const SupervisorNodeConfig& config, const Controller* plugin, bool plugin_runs)
    : initial_(supervisor_params(config)), plugin_runs_(plugin_runs || plugin != nullptr) {
  const std::string who = plugin != nullptr ? std::string("controller plugin ") + plugin->name() + ": " : "";
  try {
    table_ = std::make_unique<tuning::ExtendedTable>(tuning::supervisor_table(), controller_params(plugin));
  } catch (const std::invalid_argument& e) {
    throw ControllerLoadError(who + "its tunables cannot be the supervisor's parameters: " + e.what());
  }
  for (std::size_t i = first_tunable(); i < size(); ++i) {
    const tuning::ParamDecl& d = table().params[i];
    tunables_.emplace_back(d.name.substr(kControllerParamPrefix.size()));
    const double v = plugin->get(tunables_.back());
    if (!(v >= d.min && v <= d.max)) {
      throw ControllerLoadError(who + "get(\"" + tunables_.back() + "\") gives " + tuning::format_value(v) +
                                ", not within its declared [" + tuning::format_value(d.min) + ", " +
                                tuning::format_value(d.max) + "]: a controller declaring tunables implements get() "
                                "(docs/controllers.md)");
    }
    initial_[i] = v;
  }
}

tuning::Verdict prepare_supervisor_tuning(const SupervisorParams& params, const tuning::ParamValues& in_force,
                                          std::span<const tuning::NamedValue> request, const tuning::Context& context,
                                          SupervisorTuning& out) {
  namespace p = tuning::supervisor_param;
  if (params.plugin_runs()) {
    for (const tuning::NamedValue& item : request) {
      if (item.name != "k0" && item.name != "k1") continue;
      std::string own;
      for (std::size_t i = params.first_tunable(); i < params.size(); ++i) {
        own += (own.empty() ? "" : ", ") + std::string(params.table().params[i].name);
      }
      return tuning::Verdict{tuning::Rule::not_in_use, item.name,
                             "k0, k1 tune the built-in law; a controller plugin runs (its tunables: " +
                                 (own.empty() ? std::string("none") : own) + ")"};
    }
  }
  tuning::ParamValues values;
  tuning::Verdict v = tuning::validate(params.table(), in_force, request, context, values);
  if (!v.ok()) return v;
  out = SupervisorTuning{values, OuterLoopGains(values[p::k0], values[p::k1])};  // Hurwitz: validated
  return v;
}

tuning::Applied SupervisorNode::apply(const SupervisorTuning& t, std::uint64_t sample, double time) noexcept {
  namespace p = tuning::supervisor_param;
  tuning::Applied a;
  a.sample = sample;
  a.t = time;
  a.before = a.after = params_;
  const SupervisorParams& table = *param_table_;
  if (running() && tuning::changes_idle_only(table.table(), params_, t.values)) {
    a.rule = tuning::Rule::not_while_running;
    return a;
  }
  const tuning::ParamValues& v = t.values;
  // The plugin's tunables first: should it refuse one (it may not, within the declared bounds),
  // the ones it took are set back and nothing of the request is applied.
  for (std::size_t i = table.first_tunable(); i < table.size(); ++i) {
    if (v[i] == params_[i]) continue;
    if (!plugin_->controller().set(table.tunable(i), v[i])) {
      for (std::size_t j = table.first_tunable(); j < i; ++j) {
        if (v[j] != params_[j]) (void)plugin_->controller().set(table.tunable(j), params_[j]);
      }
      a.rule = tuning::Rule::out_of_bounds;
      return a;
    }
  }
  config_.controller.gains = t.gains;
  builtin_.set_gains(t.gains);
  if (tilt_) tilt_->set_gains(t.gains);
  config_.compensation = static_cast<CompensationMode>(static_cast<int>(v[p::compensation]));
  config_.travel_limit = v[p::travel_limit];
  config_.tracking_error_limit = v[p::tracking_error_limit];
  ExperimentParams& e = config_.experiment;
  e.circle_radius = v[p::circle_radius];
  e.circle_frequency = v[p::circle_frequency];
  e.circle_centre = Vec2{v[p::circle_centre_x], v[p::circle_centre_y]};
  e.profile_target = Vec2{v[p::profile_target_x], v[p::profile_target_y]};
  e.profile_bounds = MotionBounds{v[p::profile_v_max], v[p::profile_a_max], v[p::profile_j_max]};
  params_ = v;
  a.after = params_;
  return a;
}

std::unique_ptr<LoadedController> load_controller_plugin(const SupervisorNodeConfig& c) {
  if (c.law != HighLevelLaw::io_linearizing || c.controller_plugin.empty()) return nullptr;
  const ControllerContext context{c.controller.sample_period, c.controller.model, c.controller.geometry};
  auto plugin = load_controller(c.controller_plugin, context, c.controller_plugin_config);
  if (const std::uint64_t lead = plugin->controller().setpoint_lead(); lead != supervisor_lead(c)) {
    throw ControllerLoadError("controller plugin " + plugin->path() + " has set-point lead " + std::to_string(lead) +
                              "; a plugin runs as vimfc does, through the servo loops with lead 1 (docs/controllers.md)");
  }
  return plugin;
}

SupervisorNode::SupervisorNode(const SupervisorNodeConfig& config)
    : config_(config),
      builtin_(config.controller),
      params_(supervisor_params(config)),
      lead_(supervisor_lead(config)),
      source_(config.source) {
  plugin_ = load_controller_plugin(config);
  param_table_ = std::make_unique<SupervisorParams>(config, plugin_ ? &plugin_->controller() : nullptr, plugin_ != nullptr);
  params_ = param_table_->initial();
  if (config.law == HighLevelLaw::chained_form) chained_.emplace(config.chained);
  if (config.law == HighLevelLaw::tilt_io) {
    TiltHighLevelConfig tilt = config.tilt;  // gains, period and geometry are the supervisor's
    tilt.gains = config.controller.gains;
    tilt.sample_period = config.controller.sample_period;
    tilt.geometry = config.controller.geometry;
    tilt_.emplace(tilt);
  }
}

bool SupervisorNode::take_swap_completed() {
  const bool done = swap_completed_;
  swap_completed_ = false;
  return done;
}

void SupervisorNode::enter_fault(const std::string& reason) {
  state_ = SupervisorState::fault;
  fault_reason_ = reason;
  experiment_.reset();
  t_start_.reset();
}

void SupervisorNode::enter_hold() {
  state_ = SupervisorState::hold;
  hold_pending_ = true;
  experiment_.reset();
  t_start_.reset();
}

signals::CommandAck SupervisorNode::handle(const signals::OperatorCommand& c) {
  signals::CommandAck ack;
  ack.command_id = c.command_id;
  ack.client_id = c.client_id;
  auto refuse = [&](const std::string& why) {
    ack.accepted = false;
    ack.state = state_;
    ack.reason.assign(std::string(signals::name_of(c.kind)) + " refused in state " + signals::name_of(state_) +
                      ": " + why);
    return ack;
  };
  const bool enabled = state_ == SupervisorState::hold || state_ == SupervisorState::running;
  switch (c.kind) {
    case CommandKind::enable:
      if (state_ == SupervisorState::fault) return refuse("a fault is latched (" + fault_reason_ + "); send reset first");
      if (state_ != SupervisorState::idle) return refuse("already enabled");
      if (swap_pending_) {
        return refuse(std::string("no sample from the newly selected plant source (") + signals::name_of(source_) + ") yet");
      }
      enter_hold();
      break;
    case CommandKind::disable:
      if (state_ == SupervisorState::fault) return refuse("a fault is latched; send reset first");
      state_ = SupervisorState::idle;
      experiment_.reset();
      break;
    case CommandKind::hold:
    case CommandKind::stop:
      if (!enabled) return refuse("amplifiers are not enabled; send enable first");
      enter_hold();
      break;
    case CommandKind::start: {
      if (state_ != SupervisorState::hold) return refuse("start needs state hold (enable first, or stop the running experiment)");
      auto exp = experiment_by_name(c.argument.view(), config_.controller.sample_period, config_.experiment);
      if (!exp) return refuse("unknown experiment '" + std::string(c.argument.view()) + "' (known: " + kExperimentNames + ")");
      if (config_.experiment_duration > 0.0) exp->duration = config_.experiment_duration;
      experiment_ = std::move(exp);
      t_start_.reset();
      state_ = SupervisorState::running;
      break;
    }
    case CommandKind::estop:
      enter_fault("emergency stop");
      break;
    case CommandKind::reset:
      if (state_ != SupervisorState::fault) return refuse("no fault to reset");
      state_ = SupervisorState::idle;
      fault_reason_.clear();
      break;
    case CommandKind::select_plant: {
      const auto source = plant_source_from_name(c.argument.view());
      if (!source) return refuse("unknown plant source '" + std::string(c.argument.view()) + "' (known: sim, hardware)");
      if (state_ == SupervisorState::running) return refuse("an experiment is running; stop and disable first (the swap needs the amplifiers off)");
      if (state_ == SupervisorState::hold) return refuse("the amplifiers are enabled; send disable first (the swap needs idle)");
      if (state_ == SupervisorState::fault) return refuse("a fault is latched (" + fault_reason_ + "); send reset first");
      if (*source == source_) {
        ack.accepted = true;
        ack.state = state_;
        ack.reason.assign(std::string("select-plant: ") + signals::name_of(source_) + " is already the plant source");
        return ack;
      }
      source_ = *source;
      ++selection_;
      last_.reset();
      swap_pending_ = true;
      swap_completed_ = false;
      ack.accepted = true;
      ack.state = state_;
      ack.reason.assign(std::string("select-plant done: ") + signals::name_of(source_) +
                        " selected, amplifiers off; enable once its first sample arrived");
      return ack;
    }
    default:
      return refuse("unknown command kind " + std::to_string(static_cast<int>(c.kind)));
  }
  ack.accepted = true;
  ack.state = state_;
  ack.reason.assign(std::string(signals::name_of(c.kind)) + " done, state " + signals::name_of(state_));
  return ack;
}

SupervisorNodeOutput SupervisorNode::disabled_output(std::uint64_t measured_seq) {
  pending_ = {};  // the set-point published now disables: nothing to report for its sample
  SupervisorNodeOutput out;
  out.setpoint.seq = out.telemetry.seq = cycle_;
  out.setpoint.measured_seq = measured_seq + lead_;
  out.telemetry.measured_seq = measured_seq;
  out.telemetry.state = state_;
  return out;  // enable = false, valid = false
}

SupervisorNodeOutput SupervisorNode::on_missing_sample() {
  ++cycle_;
  if (state_ != SupervisorState::idle) enter_fault("measured state missing (plant source silent or dead)");
  // Stamped with the last sample seen, so the log places the fault after it; for the sample
  // after it, so the servo takes this disable over the set-point sent with that sample.
  SupervisorNodeOutput out = disabled_output(last_ ? last_->seq : 0);
  if (last_) out.setpoint.t = out.telemetry.t = last_->t;
  return out;
}

SupervisorNodeOutput SupervisorNode::on_sample(const signals::MeasuredState& m) {
  ++cycle_;
  const bool enabled = state_ == SupervisorState::hold || state_ == SupervisorState::running;
  if (!accepts(m)) {  // not the selected source: never reaches the controller
    SupervisorNodeOutput out;
    out.setpoint.seq = out.telemetry.seq = cycle_;
    out.telemetry.state = state_;
    return out;
  }
  if (swap_pending_) {
    swap_pending_ = false;
    swap_completed_ = true;
  }
  constexpr std::uint32_t latched = signals::flags::amp_fault | signals::flags::limit_switch | signals::flags::watchdog;
  if (enabled && m.source == signals::PlantSource::hardware && (m.flags & latched) != 0u) {
    enter_fault("hardware bridge interlock tripped (amplifiers disabled by the bridge)");
  }
  // The simulator flags its mechanical end stops as limit_switch (its watchdog flag is a transient).
  if (enabled && m.source == signals::PlantSource::sim && (m.flags & signals::flags::limit_switch) != 0u) {
    enter_fault("simulated plant at a mechanical end stop");
  }
  if (enabled && (m.flags & signals::flags::foreign_command) != 0u) {
    enter_fault("plant source disabled the amplifiers: a foreign writer commanded currents");
  }
  if (!signals::all_finite(m)) {
    if (enabled) enter_fault("measured state has a non-finite value");
    return disabled_output(m.seq);
  }
  const Rigid3State x = link_state(config_.controller.geometry, m);
  if (enabled && (std::abs(x(0)) > config_.travel_limit || std::abs(x(1)) > config_.travel_limit)) {
    enter_fault("measured position outside the travel limit");
  }
  last_ = m;
  return output_for(m);
}

void SupervisorNode::plan_chained(const Rigid3State& x, double t, Plan& plan) {
  if (!t_start_) {
    t_start_ = t;
    chained_->reset();
  }
  if (t - *t_start_ > experiment_->duration) {
    enter_hold();
    return;
  }
  const ChainedFormOutput o = chained_->step(x);
  if (o.status == ControlStatus::invalid_input || o.status == ControlStatus::outside_domain) {
    enter_fault(std::string("chained-form controller: ") + describe(o.status));
    return;
  }
  auto& sp = plan.setpoint;
  const MachinePosition here = machine_from_link(config_.controller.geometry, x.head<3>());
  sp.valid = true;
  sp.enable = o.enable;
  sp.x_pos = here.x;
  sp.y1_pos = here.y1;
  sp.y2_pos = here.y2;
  sp.x_acc = -o.nu(1);
  sp.y1_acc = sp.y2_acc = o.nu(0);
  const MachineCurrents ff = machine_currents(o.currents);
  sp.x_i_ff = ff.i_x;
  sp.y1_i_ff = ff.i_y1;
  sp.y2_i_ff = ff.i_y2;
  TrajectorySample target;
  target.position = config_.chained.target.head<2>();
  set_reference(plan.telemetry, target, o.nu, x.head<2>());
  plan.telemetry.i_y_ff = o.currents(0);
  plan.telemetry.i_x_ff = o.currents(1);
  plan.tracking = true;
}

void SupervisorNode::plan_running(const signals::MeasuredState& m, const Rigid3State& x, Plan& plan) {
  const double t = m.t;
  if (config_.law == HighLevelLaw::chained_form) {
    plan_chained(x, t, plan);
    return;
  }
  const double T = config_.controller.sample_period;
  const bool tilt = config_.law == HighLevelLaw::tilt_io;
  Tilt4State xt = Tilt4State::Zero();
  if (tilt && !tilt4_state_from_machine(config_.tilt.model, config_.controller.geometry, {m.x, m.y1, m.y2, m.theta},
                                        {m.x_dot, m.y1_dot, m.y2_dot, m.theta_dot}, xt)) {
    enter_fault(std::string("tilt-aware law: ") + describe(ControlStatus::near_singular));
    return;
  }
  if (!t_start_) {
    t_start_ = t;
    if (lead_ == 0) {
      if (tilt) {
        tilt_->reset(xt);
      } else {
        (void)law().start(ControllerInput{x, 0.0, m.seq, experiment_->reference->sample(0.0)});
      }
    } else {
      // Two hops: the start sample keeps the hold set-point sent with the sample before; the
      // model moves on to the next sample. Its row reports the experiment's start as the model
      // has it (reference and nu at experiment time 0, the seed), with the hold's zero currents.
      const TrajectorySample ref0 = experiment_->reference->sample(0.0);
      Vec2 nu0;
      if (tilt) {
        const Vec3 n = tilt_->start_ahead(xt, ref0);
        nu0 = Vec2{n(0), -n(2)};
      } else {
        nu0 = law().start(ControllerInput{x, 0.0, m.seq, ref0});
      }
      pending_ = {};
      set_reference(pending_.telemetry, ref0, nu0, x.head<2>());
      pending_.tracking = true;
    }
  }
  const double te = t - *t_start_;
  if (te > experiment_->duration) {
    enter_hold();
    return;
  }
  // The set-point is for sample k + lead: its reference, and the link state expected there.
  const TrajectorySample ref = experiment_->reference->sample(te + static_cast<double>(lead_) * T);
  if (tilt) {
    plan_tilt(lead_ == 0 ? xt : next_sample_tilt4_state(xt, T), ref, plan);
    if (plan.tracking) add_compensation(ref, plan);
    return;
  }
  // The controller evaluates its law at the state it expects at the set-point's sample.
  const ControllerOutput h = law().step(ControllerInput{x, te, m.seq, ref});
  if (h.status == ControlStatus::invalid_input) {
    enter_fault("controller rejected its input");
    return;
  }
  if (h.status != ControlStatus::ok && h.status != ControlStatus::saturated) {
    enter_fault(std::string("controller ") + law().name() + ": " + describe(h.status));
    return;
  }
  auto& sp = plan.setpoint;
  auto& tm = plan.telemetry;
  set_servo_targets(sp, h.setpoints, h.feed_forward);
  // Accelerations in machine frame: Y axes follow r_x'', X follows -r_y'' (machine_coordinates.h).
  sp.x_acc = -h.acceleration(1);
  sp.y1_acc = sp.y2_acc = h.acceleration(0);
  set_reference(tm, ref, h.acceleration, h.model_position);
  // In the IO law's terms (i_Y, i_X); i_Y the mean of the pair (the rigid laws send Y1 = Y2).
  tm.i_y_ff = 0.5 * (h.feed_forward.i_y1 + h.feed_forward.i_y2);
  tm.i_x_ff = h.feed_forward.i_x;
  plan.tracking = true;
  add_compensation(ref, plan);
}

void SupervisorNode::plan_tilt(const Tilt4State& xt, const TrajectorySample& ref, Plan& plan) {
  const double D = config_.tilt.model.D;
  const Vec3 v = tilt_->virtual_model().position();  // at the set-point's sample
  const Vec3 vd = tilt_->virtual_model().velocity();
  const TiltHighLevelOutput h = tilt_->step(xt, ref);
  if (h.status == ControlStatus::invalid_input) {
    enter_fault("controller rejected its input");
    return;
  }
  if (h.status != ControlStatus::ok) {
    enter_fault(std::string("tilt-aware law: ") + describe(h.status));
    return;
  }
  auto& sp = plan.setpoint;
  set_servo_targets(sp, h.setpoints, h.feed_forward);
  // Machine accelerations at the virtual model's tilt: X = x'', Y1,2 = y'' +- D (cos phi phi'' - sin phi phi'^2).
  const double tilt_acc = D * (std::cos(v(1)) * h.nu(1) - std::sin(v(1)) * vd(1) * vd(1));
  sp.x_acc = h.nu(2);
  sp.y1_acc = h.nu(0) + tilt_acc;
  sp.y2_acc = h.nu(0) - tilt_acc;
  // In the rigid law's telemetry terms: nu = (r_x'', r_y'') = (y'', -x''), i_Y the mean of the pair.
  set_reference(plan.telemetry, ref, Vec2{h.nu(0), -h.nu(2)}, Vec2{v(0), D - v(2)});
  plan.telemetry.i_y_ff = 0.5 * (h.currents(0) + h.currents(1));
  plan.telemetry.i_x_ff = h.currents(2);
  plan.tracking = true;
}

void SupervisorNode::add_compensation(const TrajectorySample& ref, Plan& plan) const {
  if (config_.compensation == CompensationMode::off) return;
  // The reference of the set-point's sample in machine coordinates (machine_coordinates.h, Y1 = Y2).
  const MachinePosition p = machine_from_link(config_.controller.geometry, Vec3{ref.position(0), ref.position(1), 0.0});
  const MachinePosition v{-ref.velocity(1), ref.velocity(0), ref.velocity(0), 0.0};
  const MachineCurrents c = compensation_currents(config_.compensation_model, config_.compensation, p, v);
  plan.setpoint.x_i_ff += c.i_x;
  plan.setpoint.y1_i_ff += c.i_y1;
  plan.setpoint.y2_i_ff += c.i_y2;
}

void SupervisorNode::plan_hold(const signals::MeasuredState& m, Plan& plan) {
  if (hold_pending_) {
    hold_position_ = {m.x, m.y1, m.y2, m.theta};
    hold_pending_ = false;
  }
  auto& sp = plan.setpoint;
  sp.enable = sp.valid = true;
  sp.x_pos = hold_position_.x;
  sp.y1_pos = hold_position_.y1;
  sp.y2_pos = hold_position_.y2;
  const Vec3 q = link_from_machine(config_.controller.geometry, hold_position_);
  plan.telemetry.r_x_ref = plan.telemetry.r_x_virtual = q(0);
  plan.telemetry.r_y_ref = plan.telemetry.r_y_virtual = q(1);
  plan.tracking = true;
}

SupervisorNodeOutput SupervisorNode::output_for(const signals::MeasuredState& m) {
  const Rigid3State x = link_state(config_.controller.geometry, m);
  if (state_ == SupervisorState::running && pending_.tracking &&
      std::hypot(x(0) - pending_.telemetry.r_x_ref, x(1) - pending_.telemetry.r_y_ref) > config_.tracking_error_limit) {
    enter_fault("tracking error beyond tracking_error_limit");
  }
  Plan plan;  // the set-point for sample m.seq + lead_ and what it aims at
  if (state_ == SupervisorState::running && experiment_) plan_running(m, x, plan);
  if (state_ == SupervisorState::hold) plan_hold(m, plan);

  // The telemetry row of sample m.seq reports the set-point the servo answers it with: the one
  // planned now (lead 0) or with the sample before (lead 1), and the error of m against it.
  SupervisorNodeOutput out;
  if (lead_ == 0) pending_ = plan;
  out.telemetry = pending_.telemetry;
  if (pending_.tracking) {
    out.telemetry.e_r_x = x(0) - pending_.telemetry.r_x_ref;
    out.telemetry.e_r_y = x(1) - pending_.telemetry.r_y_ref;
  }
  if (lead_ != 0) pending_ = plan;
  out.setpoint = plan.setpoint;
  out.setpoint.seq = out.telemetry.seq = cycle_;
  out.setpoint.t = out.telemetry.t = m.t;
  out.setpoint.measured_seq = m.seq + lead_;
  out.telemetry.measured_seq = m.seq;
  out.telemetry.state = state_;
  return out;
}

}  // namespace hdrive::nodes
