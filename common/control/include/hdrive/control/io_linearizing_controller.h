// The built-in implementations of the controller interface (controller_interface.h): (3.11) + the
// IO-linearizing law of high_level_controller.h, named by its feedback source:
//   vimfc: closed on the virtual internal model (Kosuge's VIMFC), set-point lead 1;
//   ideal: closed on the measured outputs, lead 0 (the law alone, `--controller ideal`).
// Both are HighLevelController; this adapter adds only the interface's timing: under lead 1 the
// law is evaluated at next_sample_link_state() of the measured sample.
#pragma once

#include "hdrive/control/controller_interface.h"
#include "hdrive/control/high_level_controller.h"

namespace hdrive {

class IoLinearizingController final : public Controller {
 public:
  /// Throws std::invalid_argument as HighLevelController does.
  explicit IoLinearizingController(const HighLevelConfig& config) : law_(config) {}

  [[nodiscard]] const char* name() const noexcept override {
    return law_.config().feedback == FeedbackSource::virtual_model ? "vimfc" : "ideal";
  }
  [[nodiscard]] std::uint64_t setpoint_lead() const noexcept override {
    return hdrive::setpoint_lead(law_.config().feedback);
  }
  Vec2 start(const ControllerInput& in) noexcept override;
  [[nodiscard]] ControllerOutput step(const ControllerInput& in) noexcept override;

  /// New outer-loop gains from the next step() on (the supervisor's live k0, k1).
  void set_gains(const OuterLoopGains& gains) noexcept { law_.set_gains(gains); }
  [[nodiscard]] const HighLevelController& law() const { return law_; }

 private:
  HighLevelController law_;
};

}  // namespace hdrive
