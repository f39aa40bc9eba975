#include "hdrive/control/experiments.h"

#include <numbers>

#include "hdrive/control/circle_trajectory.h"

namespace hdrive {

Experiment periodic_experiment(const ExperimentParams& params) {
  Experiment e;
  e.name = "periodic";
  e.x0 << 0.16, 0.24, std::numbers::pi / 2.0, 0.0, 0.0, 0.0;
  e.reference = std::make_shared<CircleTrajectory>(params.circle_radius, params.circle_frequency, 20.0,
                                                   params.circle_centre);
  e.duration = e.reference->duration();
  return e;
}

Experiment constant_experiment(double sample_period, const ExperimentParams& params) {
  Experiment e;
  e.name = "constant";
  e.x0 << 0.2, 0.2, 0.0, 0.0, 0.0, 0.0;
  e.reference = std::make_shared<PointToPointTrajectory>(Vec2{0.2, 0.2}, params.profile_target, params.profile_bounds,
                                                         sample_period);
  e.duration = 30.0;  // the link, kicked to ~6 rad/s by the move, needs ~22 s of bearing friction to stop
  return e;
}

namespace {

/// A reference holding one position at rest.
class RestTrajectory final : public Trajectory {
 public:
  RestTrajectory(Vec2 position, double duration) : duration_(duration) { sample_.position = position; }
  [[nodiscard]] TrajectorySample sample(double) const override { return sample_; }
  [[nodiscard]] double duration() const override { return duration_; }

 private:
  TrajectorySample sample_;
  double duration_;
};

}  // namespace

Experiment stabilise_experiment(bool mirrored) {
  Experiment e;
  e.name = mirrored ? "stabilise-mirrored" : "stabilise";
  const Vec3 q0 = mirrored ? mirrored_position(kStabiliseInitialPosition) : kStabiliseInitialPosition;
  e.x0.head<3>() = q0;
  e.reference = std::make_shared<RestTrajectory>(Vec2::Zero(), kStabiliseDuration);
  e.duration = kStabiliseDuration;
  return e;
}

std::optional<Experiment> experiment_by_name(std::string_view name, double sample_period, const ExperimentParams& params) {
  if (name == "periodic") return periodic_experiment(params);
  if (name == "constant") return constant_experiment(sample_period, params);
  if (name == "stabilise") return stabilise_experiment(false);
  if (name == "stabilise-mirrored") return stabilise_experiment(true);
  return std::nullopt;
}

}  // namespace hdrive
