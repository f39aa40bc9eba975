#include "hdrive/control/experiments.h"

#include <numbers>

#include "hdrive/control/circle_trajectory.h"

namespace hdrive {

Experiment periodic_experiment() {
  Experiment e;
  e.name = "periodic";
  e.x0 << 0.16, 0.24, std::numbers::pi / 2.0, 0.0, 0.0, 0.0;
  e.reference = std::make_shared<CircleTrajectory>(0.2, 0.25, 20.0);
  e.duration = e.reference->duration();
  return e;
}

Experiment constant_experiment(double sample_period) {
  Experiment e;
  e.name = "constant";
  e.x0 << 0.2, 0.2, 0.0, 0.0, 0.0, 0.0;
  e.reference = std::make_shared<PointToPointTrajectory>(Vec2{0.2, 0.2}, Vec2{0.0, 0.0}, kConstantExperimentBounds,
                                                         sample_period);
  e.duration = 30.0;  // the link, kicked to ~6 rad/s by the move, needs ~22 s of bearing friction to stop
  return e;
}

std::optional<Experiment> experiment_by_name(std::string_view name, double sample_period) {
  if (name == "periodic") return periodic_experiment();
  if (name == "constant") return constant_experiment(sample_period);
  return std::nullopt;
}

}  // namespace hdrive
