#include "hdrive/control/high_level_controller.h"

#include <cmath>
#include <stdexcept>

#include "hdrive/control/io_linearizing_law.h"

namespace hdrive {

HighLevelController::HighLevelController(const HighLevelConfig& config) : config_(config) {
  if (!std::isfinite(config.sample_period) || config.sample_period <= 0.0) {
    throw std::invalid_argument("HighLevelController: sample_period must be finite and > 0 s");
  }
}

Rigid3State next_sample_link_state(const Rigid3State& x, double dt) {
  Rigid3State next = x;
  next.head<3>() += dt * x.tail<3>();
  return next;
}

void HighLevelController::reset(const Rigid3State& measured) {
  model_.seed(measured.head<2>(), measured.segment<2>(3));
}

Vec2 HighLevelController::start_ahead(const Rigid3State& measured, const TrajectorySample& ref) {
  if (!measured.allFinite() || !all_finite(ref)) return Vec2::Zero();
  reset(measured);
  const Vec2 nu = outer_loop_acceleration(config_.gains, model_.position(), model_.velocity(), ref);
  model_.advance(nu, config_.sample_period);
  return nu;
}

HighLevelOutput HighLevelController::step(const Rigid3State& measured, const TrajectorySample& ref) {
  HighLevelOutput out;
  if (!measured.allFinite() || !all_finite(ref)) {
    out.status = ControlStatus::invalid_input;
    return out;
  }
  const bool virt = config_.feedback == FeedbackSource::virtual_model;
  const Vec2 y = virt ? model_.position() : Vec2(measured.head<2>());
  const Vec2 y_dot = virt ? model_.velocity() : Vec2(measured.segment<2>(3));

  out.tracking_error = y - ref.position;
  out.nu = outer_loop_acceleration(config_.gains, y, y_dot, ref);
  out.currents = io_linearizing_currents(config_.model, measured, out.nu);
  out.feed_forward = machine_currents(out.currents);
  out.setpoints.position =
      machine_from_link(config_.geometry, Vec3{model_.position()(0), model_.position()(1), measured(2)});
  out.setpoints.velocity =
      machine_rate_from_link(Vec3{model_.velocity()(0), model_.velocity()(1), measured(5)});

  model_.advance(out.nu, config_.sample_period);
  return out;
}

}  // namespace hdrive
