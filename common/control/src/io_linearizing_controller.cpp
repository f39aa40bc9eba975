#include "hdrive/control/io_linearizing_controller.h"

namespace hdrive {

Vec2 IoLinearizingController::start(const ControllerInput& in) noexcept {
  if (setpoint_lead() == 0) {
    if (in.measured.allFinite()) law_.reset(in.measured);
    return Vec2::Zero();
  }
  return law_.start_ahead(in.measured, in.reference);
}

ControllerOutput IoLinearizingController::step(const ControllerInput& in) noexcept {
  ControllerOutput out;
  out.model_position = law_.virtual_model().position();  // at the set-point's sample
  const Rigid3State x =
      setpoint_lead() == 0 ? in.measured : next_sample_link_state(in.measured, law_.config().sample_period);
  const HighLevelOutput h = law_.step(x, in.reference);
  out.setpoints = h.setpoints;
  out.feed_forward = h.feed_forward;
  out.acceleration = h.nu;
  out.status = h.status;
  return out;
}

}  // namespace hdrive
