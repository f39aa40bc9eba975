#include "hdrive/control/servo_loop3.h"

#include <cmath>

namespace hdrive {

namespace {

ServoSpec axis_spec(double mass, double k_m, double sample_period) {
  ServoSpec s;
  s.mass = mass;
  s.k_m = k_m;
  s.sample_period = sample_period;
  return s;
}

bool finite_xy(const MachinePosition& m) { return std::isfinite(m.x) && std::isfinite(m.y1) && std::isfinite(m.y2); }

bool finite(const MachineCurrents& i) { return std::isfinite(i.i_x) && std::isfinite(i.i_y1) && std::isfinite(i.i_y2); }

}  // namespace

ServoLoop3Config default_servo_loop3_config(const Rigid3Params& p, double sample_period) {
  ServoLoop3Config c;
  c.x = axis_spec(p.m_y, p.k_m, sample_period);
  c.y = axis_spec(p.m_x, p.k_m, sample_period);
  return c;
}

ServoLoop3::ServoLoop3(const ServoLoop3Config& config)
    : x_(design_servo(config.x), config.current_limit, config.anti_windup),
      y1_(design_servo(config.y), config.current_limit, config.anti_windup),
      y2_(y1_.design(), config.current_limit, config.anti_windup) {}

ServoLoop3Output ServoLoop3::step(const MachinePosition& setpoint, const MachinePosition& measured,
                                  const MachineCurrents& feed_forward) {
  ServoLoop3Output out;
  if (!finite_xy(setpoint) || !finite_xy(measured) || !finite(feed_forward)) {
    out.status = ControlStatus::invalid_input;
    return out;
  }
  out.errors = ServoErrors{setpoint.x - measured.x, setpoint.y1 - measured.y1, setpoint.y2 - measured.y2};
  const ServoOutput ox = x_.step(out.errors.x, feed_forward.i_x);
  const ServoOutput o1 = y1_.step(out.errors.y1, feed_forward.i_y1);
  const ServoOutput o2 = y2_.step(out.errors.y2, feed_forward.i_y2);
  out.currents = MachineCurrents{ox.current, o1.current, o2.current};
  out.status = worst(ox.status, worst(o1.status, o2.status));
  return out;
}

void ServoLoop3::reset() {
  x_.reset();
  y1_.reset();
  y2_.reset();
}

void ServoLoop3::retune(const ServoDesign& x, const ServoDesign& y, double current_limit) noexcept {
  x_.retune(x, current_limit);
  y1_.retune(y, current_limit);
  y2_.retune(y, current_limit);
}

void ServoLoop3::seed(const MachinePosition& setpoint, const MachinePosition& measured,
                      const MachineCurrents& feed_forward, const MachineCurrents& current) {
  x_.seed(setpoint.x - measured.x, feed_forward.i_x, current.i_x);
  y1_.seed(setpoint.y1 - measured.y1, feed_forward.i_y1, current.i_y1);
  y2_.seed(setpoint.y2 - measured.y2, feed_forward.i_y2, current.i_y2);
}

}  // namespace hdrive
