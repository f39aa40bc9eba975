// What the rig's position measurement adds to the true positions (X, Y1, Y2, link encoder):
//   p_meas = q * round((p + n) / q),    n ~ N(0, s^2) seeded (gaussian_noise.h)
// per axis, with q the encoder resolution (one count; 0: no quantisation) and s the noise
// standard deviation (vibration and electrical noise seen by the read head; 0: none). The
// quantisation error of a moving axis is uniform on [-q/2, q/2], standard deviation q/sqrt(12).
// Velocities, as on the rig, come from the measured positions (the rig's encoders give positions
// only): the bridge's estimator (common/bridge velocity_estimator.h, repeated here so the model
// library does not depend on the hardware bridge), a backward difference through a first-order
// low-pass at f_c:  v_k = a v_{k-1} + (1 - a)(p_k - p_{k-1}) / T,  a = exp(-2 pi f_c T).
// f_c = 0: the twin reports the true rates (plus its modes' rates), as the nominal plants do.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "hdrive/model/machine_coordinates.h"
#include "hdrive/twin/gaussian_noise.h"

namespace hdrive::twin {

struct SensorParams {
  std::array<double, 4> resolution{};  ///< q per axis (X, Y1, Y2 [m], link [rad])
  std::array<double, 4> noise{};       ///< s per axis, same units
  std::uint64_t seed = 0;              ///< noise seed (reset() restarts the sequence)
  double velocity_cutoff = 0.0;        ///< f_c [Hz]; 0: true rates

  [[nodiscard]] bool active() const {
    for (int i = 0; i < 4; ++i) {
      if (resolution[static_cast<std::size_t>(i)] > 0.0 || noise[static_cast<std::size_t>(i)] > 0.0) return true;
    }
    return velocity_cutoff > 0.0;
  }
};

[[nodiscard]] inline double quantise(double v, double q) { return q > 0.0 ? q * std::round(v / q) : v; }

class EncoderSensor {
 public:
  explicit EncoderSensor(const SensorParams& p = {}) : p_(p), noise_(p.seed) {}

  /// Sample period T [s] for the velocity estimator.
  void set_period(double period) {
    period_ = period;
    pole_ = p_.velocity_cutoff > 0.0 ? std::exp(-2.0 * std::numbers::pi * p_.velocity_cutoff * period) : 0.0;
  }
  /// Restart the noise sequence and seed the estimator with the first sample (position p, rate v).
  void reset(const MachinePosition& p, const MachinePosition& v) {
    noise_.reseed(p_.seed);
    position_ = read(p);
    velocity_ = v;  // the estimator starts from the true rate: no start-up transient
  }
  /// One sample: true position p and rate v (both including the modes).
  void sample(const MachinePosition& p, const MachinePosition& v) {
    const MachinePosition previous = position_;
    position_ = read(p);
    if (p_.velocity_cutoff > 0.0) {
      const auto filter = [this](double& out, double now, double before) {
        out = pole_ * out + (1.0 - pole_) * (now - before) / period_;
      };
      filter(velocity_.x, position_.x, previous.x);
      filter(velocity_.y1, position_.y1, previous.y1);
      filter(velocity_.y2, position_.y2, previous.y2);
      filter(velocity_.theta, position_.theta, previous.theta);
    } else {
      velocity_ = v;
    }
  }
  [[nodiscard]] const MachinePosition& position() const { return position_; }
  [[nodiscard]] const MachinePosition& velocity() const { return velocity_; }

 private:
  double axis(double v, int i) {
    const double s = p_.noise[static_cast<std::size_t>(i)];
    return quantise(s > 0.0 ? v + s * noise_.next() : v, p_.resolution[static_cast<std::size_t>(i)]);
  }
  MachinePosition read(const MachinePosition& p) {
    return MachinePosition{axis(p.x, 0), axis(p.y1, 1), axis(p.y2, 2), axis(p.theta, 3)};
  }

  SensorParams p_;
  GaussianNoise noise_;
  double period_ = 1.0;
  double pole_ = 0.0;
  MachinePosition position_{};
  MachinePosition velocity_{};
};

}  // namespace hdrive::twin
