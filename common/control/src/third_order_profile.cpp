#include "hdrive/control/third_order_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hdrive {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

/// Whole samples covering t [s] (a duration already on the grid is not lengthened).
double round_up(double t, double T) { return std::ceil(t / T - 1e-9) * T; }

}  // namespace

ThirdOrderProfile::ThirdOrderProfile(double start, double target, const MotionBounds& b, double sample_period)
    : start_(start), target_(target) {
  if (!std::isfinite(start) || !std::isfinite(target)) {
    throw std::invalid_argument("ThirdOrderProfile: start and target must be finite");
  }
  if (!positive(b.velocity) || !positive(b.acceleration) || !positive(b.jerk)) {
    throw std::invalid_argument("ThirdOrderProfile: velocity, acceleration and jerk bounds must be finite and > 0");
  }
  if (!std::isfinite(sample_period) || sample_period < 0.0) {
    throw std::invalid_argument("ThirdOrderProfile: sample_period must be finite and >= 0 (0 = continuous)");
  }
  const double p = std::abs(target - start);
  const double dir = target >= start ? 1.0 : -1.0;
  if (p > 0.0) {
    // Continuous-time durations (Lambrechts et al. 2005).
    double j = b.jerk;
    double t1 = std::cbrt(p / (2.0 * j));
    if (b.velocity < j * t1 * t1) t1 = std::sqrt(b.velocity / j);
    if (b.acceleration < j * t1) t1 = b.acceleration / j;
    double t2 = std::max(0.0, std::sqrt(0.25 * t1 * t1 + p / (j * t1)) - 1.5 * t1);
    if (b.velocity < j * t1 * (t1 + t2)) t2 = std::max(0.0, b.velocity / (j * t1) - t1);
    // Divided by the reached peak velocity j t1 (t1 + t2), which equals v whenever t3 > 0.
    double t3 = std::max(0.0, (p - j * t1 * (t1 + t2) * (2.0 * t1 + t2)) / (j * t1 * (t1 + t2)));
    if (sample_period > 0.0) {
      t1 = round_up(t1, sample_period);
      t2 = round_up(t2, sample_period);
      t3 = round_up(t3, sample_period);
    }
    // Exact distance (lowers j in discrete time; identity up to rounding in continuous time).
    j = p / (t1 * (t1 + t2) * (2.0 * t1 + t2 + t3));
    t1_ = t1;
    t2_ = t2;
    t3_ = t3;
    jerk_ = dir * j;
  }
  const double durations[7] = {t1_, t2_, t1_, t3_, t1_, t2_, t1_};
  const double jerks[7] = {jerk_, 0.0, -jerk_, 0.0, -jerk_, 0.0, jerk_};
  double pos = start_, vel = 0.0, acc = 0.0;
  seg_t_[0] = 0.0;
  for (int k = 0; k < 7; ++k) {
    const double d = durations[k];
    const double jk = jerks[k];
    seg_p_[k] = pos;
    seg_v_[k] = vel;
    seg_a_[k] = acc;
    seg_j_[k] = jk;
    pos += vel * d + acc * d * d / 2.0 + jk * d * d * d / 6.0;
    vel += acc * d + jk * d * d / 2.0;
    acc += jk * d;
    seg_t_[k + 1] = seg_t_[k] + d;
  }
}

ProfileSample ThirdOrderProfile::sample(double t) const {
  if (!(t > 0.0)) return ProfileSample{start_, 0.0, 0.0, 0.0};
  if (t >= seg_t_[7]) return ProfileSample{target_, 0.0, 0.0, 0.0};
  int k = 0;
  while (k < 6 && t >= seg_t_[k + 1]) ++k;
  const double tau = t - seg_t_[k];
  const double j = seg_j_[k];
  const double a = seg_a_[k];
  const double v = seg_v_[k];
  return ProfileSample{seg_p_[k] + v * tau + a * tau * tau / 2.0 + j * tau * tau * tau / 6.0,
                       v + a * tau + j * tau * tau / 2.0, a + j * tau, j};
}

PointToPointTrajectory::PointToPointTrajectory(const Vec2& start, const Vec2& target, const MotionBounds& bounds,
                                               double sample_period, double start_time)
    : x_(start(0), target(0), bounds, sample_period),
      y_(start(1), target(1), bounds, sample_period),
      start_time_(start_time) {
  if (!std::isfinite(start_time) || start_time < 0.0) {
    throw std::invalid_argument("PointToPointTrajectory: start_time must be finite and >= 0 s");
  }
}

TrajectorySample PointToPointTrajectory::sample(double t) const {
  const ProfileSample sx = x_.sample(t - start_time_);
  const ProfileSample sy = y_.sample(t - start_time_);
  return TrajectorySample{Vec2{sx.position, sy.position}, Vec2{sx.velocity, sy.velocity},
                          Vec2{sx.acceleration, sy.acceleration}};
}

double PointToPointTrajectory::duration() const { return start_time_ + std::max(x_.duration(), y_.duration()); }

}  // namespace hdrive
