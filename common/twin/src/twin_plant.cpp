// TwinPlant (twin_plant.h): the nominal plant stepped in sub-steps with the twin's forces.
#include "hdrive/twin/twin_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hdrive::twin {

namespace {

constexpr double kProbe = 1e-7;  // [s] step of the response probe: accelerations from one tiny step at rest

std::string number(double v) { return std::to_string(v); }

double axis_of(const MachinePosition& m, int a) { return a == 0 ? m.x : (a == 1 ? m.y1 : m.y2); }
double& current_of(MachineCurrents& i, int a) { return a == 0 ? i.i_x : (a == 1 ? i.i_y1 : i.i_y2); }
double current_of(const MachineCurrents& i, int a) { return a == 0 ? i.i_x : (a == 1 ? i.i_y1 : i.i_y2); }

}  // namespace

template <typename Params, typename State>
TwinPlant<Params, State>::TwinPlant(const Params& p, const TwinEffects& effects, double period,
                                    const MachineGeometry& g, int substeps, const MachineTravel& travel)
    : e_(effects),
      base_(p, g, 1, travel),
      n_(substeps > effects.substeps ? substeps : effects.substeps),
      k_m_(p.k_m),
      bearing_(effects.bearing),
      amp_(effects.amplifier),
      delay_(effects.amplifier.delay_samples),
      sensor_(effects.sensors) {
  if (const std::string why = effects_error(effects); !why.empty()) throw std::invalid_argument("twin: " + why);
  if (!(period > 0.0) || !std::isfinite(period)) throw std::invalid_argument("twin: period must be > 0 s");
  if (substeps < 1) throw std::invalid_argument("twin: substeps must be >= 1");
  check_stability(period);
  configure(period);
  reset(LinkState{});
}

template <typename Params, typename State>
void TwinPlant<Params, State>::check_stability(double period) const {
  const double h = period / n_;
  const auto response = [this](const MachineCurrents& u, const LinkTorques& t) {
    Base probe(base_.params(), MachineGeometry{}, 1, MachineTravel::unbounded());
    probe.reset(LinkState{});
    (void)probe.step(u, kProbe, t);
    return probe.machine_velocity();
  };
  if (e_.any_axis_friction()) {
    // G(:, j): machine accelerations (X, Y1, Y2) for 1 N on motor j.
    double g[3][3];
    for (int j = 0; j < 3; ++j) {
      MachineCurrents u{};
      current_of(u, j) = 1.0 / k_m_;
      const MachinePosition v = response(u, {});
      for (int i = 0; i < 3; ++i) g[i][j] = axis_of(v, i) / kProbe;
    }
    for (int i = 0; i < 3; ++i) {
      double row = 0.0;
      for (int j = 0; j < 3; ++j) {
        row += std::abs(g[i][j]) * e_.friction[static_cast<std::size_t>(j)].max_slope(e_.friction_smoothing);
      }
      if (!(h * row < 2.0)) {
        throw std::invalid_argument("twin: axis friction is not stable with a sub-step of " + number(h) +
                                    " s (h * slope / mass = " + number(h * row) +
                                    " >= 2): raise substeps to at least " +
                                    std::to_string(static_cast<int>(std::ceil(period * row / 2.0)) + 1) +
                                    " or friction_smoothing");
      }
    }
  }
  if (e_.bearing.active()) {
    const double g_link = response({}, LinkTorques{1.0, 0.0}).theta / kProbe;
    const LuGreParams& b = e_.bearing;
    const double x = h * std::abs(g_link) * (b.sigma1 + b.sigma2 + 0.5 * b.sigma0 * h);
    if (!(x < 2.0)) {
      throw std::invalid_argument("twin: the LuGre bearing is not stable with a sub-step of " + number(h) +
                                  " s (h G (sigma1 + sigma2 + sigma0 h / 2) = " + number(x) + " >= 2): raise substeps");
    }
  }
}

template <typename Params, typename State>
void TwinPlant<Params, State>::configure(double dt) {
  dt_ = dt;
  h_ = dt / n_;
  amp_.set_step(h_);
  for (std::size_t m = 0; m < filters_.size(); ++m) {
    if (e_.modes[m].active()) filters_[m] = ModeFilter(e_.modes[m].frequency, e_.modes[m].damping, h_);
  }
  sensor_.set_period(dt);
}

template <typename Params, typename State>
MachinePosition TwinPlant<Params, State>::modal_displacement() const {
  MachinePosition d{};
  for (const auto& mode : modes_) {
    d.x += mode[0](0);
    d.y1 += mode[1](0);
    d.y2 += mode[2](0);
  }
  return d;
}

template <typename Params, typename State>
MachinePosition TwinPlant<Params, State>::modal_rate() const {
  MachinePosition d{};
  for (const auto& mode : modes_) {
    d.x += mode[0](1);
    d.y1 += mode[1](1);
    d.y2 += mode[2](1);
  }
  return d;
}

template <typename Params, typename State>
void TwinPlant<Params, State>::reset(const LinkState& s) {
  base_.reset(s);
  bearing_.reset();
  amp_.reset();
  delay_.reset();
  for (auto& mode : modes_) mode.fill(Vec2::Zero());
  end_stops_ = 0;
  sensor_.reset(base_.machine_position(), base_.machine_velocity());
}

template <typename Params, typename State>
PlantStatus TwinPlant<Params, State>::step(const MachineCurrents& u, double dt) {
  if (!std::isfinite(u.i_x) || !std::isfinite(u.i_y1) || !std::isfinite(u.i_y2) || !std::isfinite(dt) || !(dt > 0.0)) {
    return PlantStatus::bad_input;
  }
  if (dt != dt_) configure(dt);
  const State saved_state = base_.state();
  const LuGreFriction saved_bearing = bearing_;
  const Amplifier saved_amp = amp_;
  const CommandDelay saved_delay = delay_;
  const auto saved_modes = modes_;
  const MachineCurrents command = delay_.push(u);
  const bool link_torques = e_.bearing.active() || e_.gravity.active();
  std::uint32_t touched = 0;
  for (int k = 0; k < n_; ++k) {
    const MachineCurrents i = amp_.step(command);
    const MachinePosition pos = base_.machine_position();
    const MachinePosition vel = base_.machine_velocity();
    MachineCurrents u_eq = i;
    for (int a = 0; a < 3; ++a) {
      double force = 0.0;
      if (e_.friction[static_cast<std::size_t>(a)].active()) {
        force -= e_.friction[static_cast<std::size_t>(a)].force(axis_of(vel, a), e_.friction_smoothing);
      }
      if (e_.cogging.active()) force += e_.cogging.force(axis_of(pos, a));
      if (force != 0.0) current_of(u_eq, a) += force / k_m_;
    }
    PlantStatus status;
    if (link_torques) {
      LinkTorques t;
      if (e_.bearing.active()) t.relative = -bearing_.step(vel.theta, h_);
      if (e_.gravity.active()) t.absolute = e_.gravity.on_link(base_.link_state().q(2));
      status = base_.step(u_eq, h_, t);
    } else {
      status = base_.step(u_eq, h_);
    }
    if (status != PlantStatus::ok) {
      base_.reset_state(saved_state);
      bearing_ = saved_bearing;
      amp_ = saved_amp;
      delay_ = saved_delay;
      modes_ = saved_modes;
      return status;
    }
    touched |= base_.end_stops();
    for (std::size_t m = 0; m < modes_.size(); ++m) {
      const FlexibleMode& mode = e_.modes[m];
      if (!mode.active()) continue;
      for (int a = 0; a < 3; ++a) {
        const double gain = a == 0 ? mode.gain_x : mode.gain_y;
        Vec2& x = modes_[m][static_cast<std::size_t>(a)];
        if (gain > 0.0) x = filters_[m].next(x, gain * k_m_ * current_of(i, a));
      }
    }
  }
  end_stops_ = touched;
  MachinePosition pos = base_.machine_position();
  MachinePosition vel = base_.machine_velocity();
  if (e_.any_mode()) {
    const MachinePosition d = modal_displacement();
    const MachinePosition r = modal_rate();
    pos.x += d.x;
    pos.y1 += d.y1;
    pos.y2 += d.y2;
    vel.x += r.x;
    vel.y1 += r.y1;
    vel.y2 += r.y2;
  }
  sensor_.sample(pos, vel);
  return PlantStatus::ok;
}

template class TwinPlant<Rigid3Params, Rigid3State>;
template class TwinPlant<Tilt4Params, Tilt4State>;

}  // namespace hdrive::twin
