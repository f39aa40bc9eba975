// A controller plugin fixture with set-point lead 0 (the built-in ideal law): a plugin runs as
// vimfc does (lead 1), so the supervisor must refuse it.
#include <memory>
#include <string_view>

#include "hdrive/control/controller_plugin.h"
#include "hdrive/control/io_linearizing_controller.h"

namespace {

std::unique_ptr<hdrive::Controller> make(const hdrive::ControllerContext& context, std::string_view) {
  hdrive::HighLevelConfig c;
  c.model = context.model;
  c.geometry = context.geometry;
  c.sample_period = context.sample_period;
  c.feedback = hdrive::FeedbackSource::measured;
  return std::make_unique<hdrive::IoLinearizingController>(c);
}

}  // namespace

HDRIVE_CONTROLLER_PLUGIN(make)
