#include "hdrive/nodes/sim_node.h"

#include <cmath>
#include <stdexcept>

namespace hdrive::nodes {

SimNode::SimNode(std::unique_ptr<Plant> plant, const SimNodeConfig& config)
    : plant_(std::move(plant)), config_(config) {
  if (!plant_) throw std::invalid_argument("SimNode: no plant");
  if (!(config.period > 0.0) || !std::isfinite(config.period)) {
    throw std::invalid_argument("SimNode: period must be a positive number of seconds");
  }
  if (config.watchdog_periods < 1) throw std::invalid_argument("SimNode: watchdog_periods must be >= 1");
  if (!(config.current_limit > 0.0) || !std::isfinite(config.current_limit)) {
    throw std::invalid_argument("SimNode: current_limit must be a positive number of amperes");
  }
}

void SimNode::reset(const LinkState& initial) {
  plant_->reset(initial);
  seq_ = 0;
  last_command_seq_ = 0;
  has_command_ = false;
  enabled_ = false;
  watchdog_ = false;
  held_ = {};
}

signals::MeasuredState SimNode::measure() const {
  const MachinePosition p = plant_->machine_position();
  const MachinePosition v = plant_->machine_velocity();
  signals::MeasuredState m;
  m.seq = seq_;
  m.t = time();
  m.source = config_.source;
  m.flags = (enabled_ ? signals::flags::amp_enabled : 0u) | (watchdog_ ? signals::flags::watchdog : 0u) |
            (plant_->end_stops() != 0 ? signals::flags::limit_switch : 0u);
  m.x = p.x;
  m.y1 = p.y1;
  m.y2 = p.y2;
  m.theta = p.theta;
  m.x_dot = v.x;
  m.y1_dot = v.y1;
  m.y2_dot = v.y2;
  m.theta_dot = v.theta;
  return m;
}

signals::PlantTruth SimNode::truth() const {
  const LinkState s = plant_->link_state();
  signals::PlantTruth t;
  t.seq = seq_;
  t.t = time();
  t.r_x = s.q(0);
  t.r_y = s.q(1);
  t.theta = s.q(2);
  t.r_x_dot = s.q_dot(0);
  t.r_y_dot = s.q_dot(1);
  t.theta_dot = s.q_dot(2);
  t.phi = plant_->beam_tilt();
  t.phi_dot = plant_->beam_tilt_rate();
  t.i_x = held_.i_x;
  t.i_y1 = held_.i_y1;
  t.i_y2 = held_.i_y2;
  return t;
}

CommandRejection SimNode::apply(const signals::CurrentCommand& c) {
  has_command_ = true;
  last_command_seq_ = seq_;
  watchdog_ = false;
  const double i[3] = {c.i_x, c.i_y1, c.i_y2};
  CommandRejection why = CommandRejection::none;
  for (double v : i) {
    if (!std::isfinite(v)) {
      why = CommandRejection::non_finite;
    } else if (std::abs(v) > config_.current_limit && why == CommandRejection::none) {
      why = CommandRejection::over_limit;
    }
  }
  enabled_ = c.enable && why == CommandRejection::none;
  held_ = enabled_ ? MachineCurrents{c.i_x, c.i_y1, c.i_y2} : MachineCurrents{};
  return why;
}

bool SimNode::advance() {
  if (has_command_ && seq_ - last_command_seq_ >= static_cast<std::uint64_t>(config_.watchdog_periods)) {
    watchdog_ = true;
    enabled_ = false;
    held_ = {};
  }
  const bool ok = plant_->step(held_, config_.period) == PlantStatus::ok;
  if (!ok) {
    enabled_ = false;
    held_ = {};
  }
  ++seq_;
  return ok;
}

}  // namespace hdrive::nodes
