#include "hdrive/control/servo_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hdrive {

ServoFilter::ServoFilter(const ServoDesign& design, double current_limit, AntiWindup anti_windup)
    : design_(design), limit_(current_limit), anti_windup_(anti_windup) {
  if (!std::isfinite(current_limit) || current_limit <= 0.0) {
    throw std::invalid_argument("ServoFilter: current_limit must be finite and > 0 A");
  }
}

ServoOutput ServoFilter::step(double error, double feed_forward) {
  if (!std::isfinite(error) || !std::isfinite(feed_forward)) {
    return ServoOutput{0.0, ControlStatus::invalid_input};
  }
  const FirstOrderSection& ld = design_.lead;
  const FirstOrderSection& lp = design_.low_pass;
  const double lead = ld.b0 * error + ld.b1 * lead_in_ - ld.a1 * lead_out_;
  const double w = lp.b0 * lead + lp.b1 * lead_out_ - lp.a1 * lp_out_;
  const double proportional = design_.K * w;
  const double increment = design_.K * design_.integrator_gain * (w + lp_out_);

  double integral = integral_ + increment;
  double u = feed_forward + proportional + integral;
  if (anti_windup_ == AntiWindup::conditional_integration && std::abs(u) > limit_ && increment * u > 0.0) {
    integral = integral_;  // conditional integration: do not integrate further into saturation
    u = feed_forward + proportional + integral;
  }
  const double clipped = std::clamp(u, -limit_, limit_);
  if (!std::isfinite(clipped)) {
    return ServoOutput{0.0, ControlStatus::invalid_input};
  }

  lead_in_ = error;
  lead_out_ = lead;
  lp_out_ = w;
  integral_ = integral;
  return ServoOutput{clipped, clipped == u ? ControlStatus::ok : ControlStatus::saturated};
}

double ServoFilter::unclipped_next(double error) const noexcept {
  const FirstOrderSection& ld = design_.lead;
  const FirstOrderSection& lp = design_.low_pass;
  const double lead = ld.b0 * error + ld.b1 * lead_in_ - ld.a1 * lead_out_;
  const double w = lp.b0 * lead + lp.b1 * lead_out_ - lp.a1 * lp_out_;
  return design_.K * w + integral_ + design_.K * design_.integrator_gain * (w + lp_out_);
}

double ServoFilter::direct_gain() const noexcept {
  return design_.K * (1.0 + design_.integrator_gain) * design_.low_pass.b0 * design_.lead.b0;
}

void ServoFilter::retune(const ServoDesign& design, double current_limit) noexcept {
  const double before = unclipped_next(lead_in_);
  design_ = design;
  limit_ = current_limit;
  integral_ += before - unclipped_next(lead_in_);
}

void ServoFilter::reset() {
  lead_in_ = lead_out_ = lp_out_ = integral_ = 0.0;
}

void ServoFilter::seed(double error, double feed_forward, double current) {
  // Lead and low-pass have unit DC gain: constant input e leaves every section at e.
  lead_in_ = lead_out_ = lp_out_ = error;
  const double target = std::clamp(current, -limit_, limit_);
  // Next step(error, ff): ff + K e + integral_ + K g (e + e) = target.
  integral_ = target - feed_forward - design_.K * error * (1.0 + 2.0 * design_.integrator_gain);
}

}  // namespace hdrive
