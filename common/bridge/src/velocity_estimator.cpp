#include "hdrive/bridge/velocity_estimator.h"

#include <cmath>
#include <numbers>

namespace hdrive::bridge {

VelocityEstimator::VelocityEstimator(double period, double cutoff)
    : period_(period), a_(std::exp(-2.0 * std::numbers::pi * cutoff * period)) {}

void VelocityEstimator::reset() {
  seeded_ = false;
  v_ = {};
}

const VelocityEstimator::Values& VelocityEstimator::update(const Values& position) {
  if (seeded_) {
    for (int i = 0; i < kEncoders; ++i) {
      const double difference = (position[i] - previous_[i]) / period_;
      v_[i] = a_ * v_[i] + (1.0 - a_) * difference;
    }
  }
  previous_ = position;
  seeded_ = true;
  return v_;
}

}  // namespace hdrive::bridge
