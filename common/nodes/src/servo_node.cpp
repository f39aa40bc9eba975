#include "hdrive/nodes/servo_node.h"

#include <algorithm>
#include <cmath>

#include "hdrive/signals/reflect.h"

namespace hdrive::nodes {
namespace {

namespace st = signals::servo_status;

MachinePosition position_of(const signals::MeasuredState& m) { return {m.x, m.y1, m.y2, m.theta}; }

}  // namespace

tuning::ParamValues servo_params(const ServoNodeConfig& c) {
  namespace p = tuning::servo_param;
  tuning::ParamValues v = tuning::servo_table().defaults();
  v[p::crossover_hz] = c.loop.x.crossover_hz;
  v[p::phase_margin_deg] = c.loop.x.phase_margin_deg;
  v[p::current_limit] = c.loop.current_limit;
  v[p::setpoint_timeout] = c.setpoint_timeout;
  v[p::feed_forward_scale] = c.feed_forward_scale;
  return v;
}

tuning::Context servo_context(const ServoNodeConfig& c, double hardware_current_limit) {
  tuning::Context ctx;
  ctx.hardware_current_limit = hardware_current_limit;
  ctx.sample_period = c.loop.x.sample_period;
  ctx.servo_x = c.loop.x;
  ctx.servo_y = c.loop.y;
  return ctx;
}

tuning::Verdict prepare_servo_tuning(const ServoNodeConfig& c, const tuning::ParamValues& in_force,
                                     std::span<const tuning::NamedValue> request, const tuning::Context& context,
                                     ServoTuning& out) {
  namespace p = tuning::servo_param;
  tuning::ParamValues values;
  tuning::Verdict v = tuning::validate(tuning::servo_table(), in_force, request, context, values);
  if (!v.ok()) return v;
  ServoSpec x = c.loop.x, y = c.loop.y;
  for (ServoSpec* s : {&x, &y}) {
    s->crossover_hz = values[p::crossover_hz];
    s->phase_margin_deg = values[p::phase_margin_deg];
  }
  out = ServoTuning{values, design_servo(x), design_servo(y)};  // validate() tried both designs
  return v;
}

ServoNode::ServoNode(const ServoNodeConfig& config)
    : config_(config), loop_(config.loop), params_(servo_params(config)) {}

tuning::Applied ServoNode::apply(const ServoTuning& t, std::uint64_t sample, double time) noexcept {
  namespace p = tuning::servo_param;
  tuning::Applied a;
  a.sample = sample;
  a.t = time;
  a.before = params_;
  loop_.retune(t.x, t.y, t.values[p::current_limit]);
  config_.loop.x = t.x.spec;
  config_.loop.y = t.y.spec;
  config_.loop.current_limit = t.values[p::current_limit];
  config_.setpoint_timeout = static_cast<int>(t.values[p::setpoint_timeout]);
  config_.feed_forward_scale = t.values[p::feed_forward_scale];
  params_ = t.values;
  a.after = params_;
  return a;
}

ServoNodeOutput ServoNode::zero_output(std::uint32_t status) const {
  ServoNodeOutput out;
  out.command.seq = cycle_;
  out.command.t = last_t_;
  out.command.measured_seq = reported_seq_;
  out.command.enable = false;
  out.telemetry.seq = cycle_;
  out.telemetry.t = last_t_;
  out.telemetry.measured_seq = out.command.measured_seq;
  out.telemetry.status = status;
  return out;
}

bool ServoNode::within_travel(const signals::ServoSetpoint& sp) const {
  // Only where the positions are servoed: the ideal mode passes the feed-forward and never drives
  // to them (a direct-drive law's set-point positions are not targets).
  if (config_.mode != ServoMode::vimfc) return true;
  const double bound = config_.travel_limit;
  auto inside = [&](double v, double centre) { return std::abs(v - centre) <= bound; };  // false for NaN
  return inside(sp.x_pos, config_.geometry.x_centre) && inside(sp.y1_pos, config_.geometry.y_centre) &&
         inside(sp.y2_pos, config_.geometry.y_centre);
}

bool ServoNode::setpoint_usable(const signals::MeasuredState& m, const signals::ServoSetpoint* sp) const {
  if (sp == nullptr || !sp->valid || !signals::all_finite(*sp) || travel_refused_) return false;
  if (sp->measured_seq > m.seq) return false;
  // A feed-forward far beyond anything the amplifiers can give is a broken set-point, not a
  // saturating one: hold instead of driving the rig at the current limit.
  const double ff_limit = kFeedForwardLimitRatio * config_.loop.current_limit;
  for (double ff : {sp->x_i_ff, sp->y1_i_ff, sp->y2_i_ff}) {
    if (std::abs(ff) > ff_limit) return false;
  }
  return m.seq - sp->measured_seq <= static_cast<std::uint64_t>(config_.setpoint_timeout);
}

ServoNodeOutput ServoNode::on_missing_sample() {
  ++cycle_;
  fault_ = true;
  enabled_ = false;
  loop_.reset();
  last_measured_seq_.reset();  // a restarted source may count from 0 again
  return zero_output(st::stale_sample);  // stamped with the last sample seen
}

ServoNodeOutput ServoNode::on_sample(const signals::MeasuredState& m, const signals::ServoSetpoint* sp) {
  ++cycle_;
  travel_refused_ = sp != nullptr && sp->valid && !within_travel(*sp);
  // Another source is adopted only while nothing drives: servo disabled and set-point disabling.
  const bool other_source = source_ && m.source != *source_;
  const bool adopt = other_source && !enabled_ && (sp == nullptr || !sp->enable);
  if (adopt) last_measured_seq_.reset();  // it counts its own seq
  const bool in_order = !last_measured_seq_ || m.seq > *last_measured_seq_;
  if (!signals::all_finite(m) || !in_order || (other_source && !adopt)) {
    fault_ = true;
    last_measured_seq_.reset();
    enabled_ = false;
    loop_.reset();
    return zero_output(st::invalid_input);
  }
  last_measured_seq_ = m.seq;
  reported_seq_ = m.seq;
  source_ = m.source;
  last_t_ = m.t;
  fault_ = false;  // a valid sample clears the fault, whether or not a set-point enables
  const MachinePosition measured = position_of(m);

  const bool enable = sp != nullptr ? sp->enable : enabled_;
  if (!enable) {
    enabled_ = false;
    holding_ = false;
    loop_.reset();
    return zero_output(0);
  }
  if (!enabled_) {
    // Bumpless (re-)enable, also after a fault (which disabled): zero current at the present position.
    loop_.reset();
    hold_position_ = measured;
    holding_ = true;
  }
  enabled_ = true;

  MachinePosition target = hold_position_;
  MachineCurrents feed_forward{};
  std::uint32_t status = 0;
  if (setpoint_usable(m, sp)) {
    target = {sp->x_pos, sp->y1_pos, sp->y2_pos, m.theta};
    feed_forward = {sp->x_i_ff, sp->y1_i_ff, sp->y2_i_ff};
    holding_ = false;
  } else {
    if (!holding_) hold_position_ = measured;
    holding_ = true;
    target = hold_position_;
    status |= st::holding;
  }

  ServoNodeOutput out;
  MachineCurrents currents{};
  ServoErrors errors{target.x - measured.x, target.y1 - measured.y1, target.y2 - measured.y2};
  if (config_.mode == ServoMode::ideal && !holding_) {
    // The amplifier limit holds in every mode: the feed-forward is clipped to it.
    const double limit = config_.loop.current_limit;
    currents = {std::clamp(feed_forward.i_x, -limit, limit), std::clamp(feed_forward.i_y1, -limit, limit),
                std::clamp(feed_forward.i_y2, -limit, limit)};
    if (currents.i_x != feed_forward.i_x || currents.i_y1 != feed_forward.i_y1 || currents.i_y2 != feed_forward.i_y2) {
      status |= st::saturated;
    }
  } else {
    const double k = config_.feed_forward_scale;
    const MachineCurrents scaled{k * feed_forward.i_x, k * feed_forward.i_y1, k * feed_forward.i_y2};
    const ServoLoop3Output r = loop_.step(target, measured, scaled);
    currents = r.currents;
    errors = r.errors;
    if (r.status == ControlStatus::saturated) status |= st::saturated;
    if (r.status == ControlStatus::invalid_input) status |= st::invalid_input;
  }
  out.command = {cycle_, m.t, m.seq, true, currents.i_x, currents.i_y1, currents.i_y2};
  out.telemetry = {cycle_, m.t, m.seq, errors.x, errors.y1, errors.y2,
                   currents.i_x, currents.i_y1, currents.i_y2, status};
  return out;
}

}  // namespace hdrive::nodes
