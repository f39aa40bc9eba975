// Third-order (jerk-limited) point-to-point profile, Lambrechts, Boerlage, Steinbuch, Control
// Engineering Practice 13 (2005) 145-157 (formulas in control-notes.md).
//
// Jerk pattern +j, 0, -j, 0, -j, 0, +j with durations t1, t2, t1, t3, t1, t2, t1, so
//   distance p = j t1 (t1 + t2)(2 t1 + t2 + t3), peak acceleration j t1, peak velocity j t1 (t1 + t2).
// For bounds (v, a, j) and |p| > 0:
//   t1 = (p / 2j)^(1/3); if v < j t1^2: t1 = sqrt(v/j); if a < j t1: t1 = a/j
//   t2 = sqrt(t1^2/4 + p/(j t1)) - 1.5 t1; if v < j t1 (t1 + t2): t2 = v/(j t1) - t1
//   t3 = (p - 2 j t1^3 - 3 j t1^2 t2 - j t1 t2^2) / v
// Discrete time (sample_period T > 0): each duration is rounded up to whole samples and j is
// lowered to p / (t1 (t1 + t2)(2 t1 + t2 + t3)) so p is met exactly. Longer durations with this
// j lower the peak acceleration and velocity too, so the bounds still hold.
// Negative moves plan |p| and flip the sign; a zero-length move has zero duration.
#pragma once

#include "hdrive/control/trajectory.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Bounds on |velocity| [m/s], |acceleration| [m/s^2], |jerk| [m/s^3]; all finite and > 0.
struct MotionBounds {
  double velocity = 0.5;
  double acceleration = 5.0;
  double jerk = 100.0;
};

/// 1-D profile sample: position [m], velocity [m/s], acceleration [m/s^2], jerk [m/s^3].
struct ProfileSample {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
};

class ThirdOrderProfile {
 public:
  /// Throws std::invalid_argument for non-finite start/target, invalid bounds or a negative or
  /// non-finite sample period (0 = continuous time).
  ThirdOrderProfile(double start, double target, const MotionBounds& bounds, double sample_period = 0.0);

  /// Sample at time t [s] since the move began; holds start before 0, target after duration().
  [[nodiscard]] ProfileSample sample(double t) const;

  /// 4 t1 + 2 t2 + t3 [s] (summed segment by segment, so sample(duration()) is the hold).
  [[nodiscard]] double duration() const { return seg_t_[7]; }
  [[nodiscard]] double t1() const { return t1_; }
  [[nodiscard]] double t2() const { return t2_; }
  [[nodiscard]] double t3() const { return t3_; }
  [[nodiscard]] double jerk() const { return jerk_; }  ///< signed jerk of the first segment
  [[nodiscard]] double start() const { return start_; }
  [[nodiscard]] double target() const { return target_; }

 private:
  double start_;
  double target_;
  double t1_ = 0.0, t2_ = 0.0, t3_ = 0.0;
  double jerk_ = 0.0;
  // State (p, v, a) at the beginning of each of the seven segments, and segment start times.
  double seg_t_[8] = {};
  double seg_p_[7] = {}, seg_v_[7] = {}, seg_a_[7] = {}, seg_j_[7] = {};
};

/// The same kind of profile on both outputs, starting at start_time [s]; each output is planned
/// with the same bounds, so the duration is the longer of the two (plus start_time).
class PointToPointTrajectory final : public Trajectory {
 public:
  PointToPointTrajectory(const Vec2& start, const Vec2& target, const MotionBounds& bounds,
                         double sample_period = 0.0, double start_time = 0.0);

  [[nodiscard]] TrajectorySample sample(double t) const override;
  [[nodiscard]] double duration() const override;

  [[nodiscard]] const ThirdOrderProfile& profile_x() const { return x_; }
  [[nodiscard]] const ThirdOrderProfile& profile_y() const { return y_; }

 private:
  ThirdOrderProfile x_;
  ThirdOrderProfile y_;
  double start_time_;
};

}  // namespace hdrive
