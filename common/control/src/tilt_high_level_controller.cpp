#include "hdrive/control/tilt_high_level_controller.h"

#include <cmath>
#include <stdexcept>

namespace hdrive {

TiltReference tilt_reference(const Tilt4Params& p, const TrajectorySample& ref) {
  TiltReference r;
  r.position = Vec3{ref.position(0), 0.0, p.D - ref.position(1)};
  r.velocity = Vec3{ref.velocity(0), 0.0, -ref.velocity(1)};
  r.acceleration = Vec3{ref.acceleration(0), 0.0, -ref.acceleration(1)};
  return r;
}

Tilt4State next_sample_tilt4_state(const Tilt4State& x, double dt) {
  Tilt4State next = x;
  next.head<4>() += dt * x.tail<4>();
  return next;
}

TiltHighLevelController::TiltHighLevelController(const TiltHighLevelConfig& config) : config_(config) {
  if (!std::isfinite(config.sample_period) || config.sample_period <= 0.0) {
    throw std::invalid_argument("TiltHighLevelController: sample_period must be finite and > 0 s");
  }
}

Vec3 TiltHighLevelController::outer_loop(const Vec3& o, const Vec3& o_dot, const TiltReference& r) const {
  return r.acceleration - config_.gains.k0() * (o_dot - r.velocity) - config_.gains.k1() * (o - r.position);
}

void TiltHighLevelController::reset(const Tilt4State& measured) {
  model_.seed(measured.head<3>(), measured.segment<3>(4));
}

Vec3 TiltHighLevelController::start_ahead(const Tilt4State& measured, const TrajectorySample& ref) {
  if (!measured.allFinite() || !all_finite(ref)) return Vec3::Zero();
  reset(measured);
  const Vec3 nu = outer_loop(model_.position(), model_.velocity(), tilt_reference(config_.model, ref));
  model_.advance(nu, config_.sample_period);
  return nu;
}

TiltHighLevelOutput TiltHighLevelController::step(const Tilt4State& measured, const TrajectorySample& ref) {
  TiltHighLevelOutput out;
  if (!all_finite(ref)) {
    out.status = ControlStatus::invalid_input;
    return out;
  }
  out.status = tilt_io_check(config_.domain, measured);
  if (out.status != ControlStatus::ok) return out;
  const Tilt4Params& p = config_.model;
  const bool virt = config_.feedback == FeedbackSource::virtual_model;
  const Vec3 o = virt ? model_.position() : Vec3(measured.head<3>());
  const Vec3 o_dot = virt ? model_.velocity() : Vec3(measured.segment<3>(4));
  const TiltReference r = tilt_reference(p, ref);
  out.output_error = o - r.position;
  out.nu = outer_loop(o, o_dot, r);
  const TiltIoResult law = tilt_io_currents(p, config_.domain, measured, out.nu);
  out.status = law.status;
  if (law.status != ControlStatus::ok) {
    out.nu.setZero();
    return out;
  }
  out.currents = law.currents;
  out.feed_forward = MachineCurrents{law.currents(2), law.currents(0), law.currents(1)};
  const Vec3& v = model_.position();
  const Vec3& vd = model_.velocity();
  const MachineGeometry& g = config_.geometry;
  const double ds = p.D * std::sin(v(1));
  const double dc = p.D * std::cos(v(1)) * vd(1);
  out.setpoints.position = MachinePosition{g.x_centre + v(2) - p.D, g.y_centre + v(0) + ds, g.y_centre + v(0) - ds,
                                           measured(1) - measured(3)};
  out.setpoints.velocity = MachinePosition{vd(2), vd(0) + dc, vd(0) - dc, measured(5) - measured(7)};
  out.virtual_link = Vec2{v(0), p.D - v(2)};
  model_.advance(out.nu, config_.sample_period);
  return out;
}

}  // namespace hdrive
