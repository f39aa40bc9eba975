#include "hdrive/nodes/telemetry_combiner.h"

#include <cmath>
#include <stdexcept>

namespace hdrive::nodes {

TelemetryCombiner::TelemetryCombiner(double rate, bool with_supervisor, bool with_servo)
    : period_(1.0 / rate), with_supervisor_(with_supervisor), with_servo_(with_servo) {
  if (!std::isfinite(rate) || rate <= 0.0) throw std::invalid_argument("telemetry rate must be finite and > 0 Hz");
  for (auto& s : supervisor_) s.measured_seq = ~std::uint64_t{0};  // no slot matches before it is written
  for (auto& s : servo_) s.measured_seq = ~std::uint64_t{0};
}

void TelemetryCombiner::set_rate(double rate) noexcept {
  if (started_) {
    t0_ += static_cast<double>(next_k_) * period_;  // the next instant, now k = 0
    next_k_ = 0;
  }
  period_ = 1.0 / rate;
}

std::optional<signals::Telemetry> TelemetryCombiner::on_measured(const signals::MeasuredState& m) noexcept {
  if (!started_) {
    started_ = true;
    t0_ = m.t;
  }
  // 1 ns slack: t = seq * T is not exact in floating point.
  if (m.t + 1e-9 < t0_ + static_cast<double>(next_k_) * period_) return std::nullopt;
  while (t0_ + static_cast<double>(next_k_) * period_ <= m.t + 1e-9) ++next_k_;
  std::optional<signals::Telemetry> late;
  if (pending_) late = release();
  pending_ = true;
  have_supervisor_ = have_servo_ = false;
  sample_ = {};
  sample_.t = m.t;
  sample_.measured_seq = m.seq;
  sample_.source = m.source;
  sample_.x = m.x;
  sample_.y1 = m.y1;
  sample_.y2 = m.y2;
  sample_.theta = m.theta;
  sample_.theta_dot = m.theta_dot;
  // Parts already in: the one of this sample, else the newest (replaced if this one arrives).
  const std::size_t slot = m.seq % kParts;
  if (seen_supervisor_) fill_supervisor(supervisor_[slot].measured_seq == m.seq ? supervisor_[slot] : supervisor_[newest_supervisor_ % kParts]);
  if (seen_servo_) fill_servo(servo_[slot].measured_seq == m.seq ? servo_[slot] : servo_[newest_servo_ % kParts]);
  return late;
}

void TelemetryCombiner::on_supervisor(const signals::SupervisorTelemetry& s) noexcept {
  supervisor_[s.measured_seq % kParts] = s;
  if (!seen_supervisor_ || s.measured_seq > newest_supervisor_) newest_supervisor_ = s.measured_seq;
  seen_supervisor_ = true;
  if (pending_ && !have_supervisor_ && s.measured_seq <= sample_.measured_seq) fill_supervisor(s);
}

void TelemetryCombiner::on_servo(const signals::ServoTelemetry& s) noexcept {
  servo_[s.measured_seq % kParts] = s;
  if (!seen_servo_ || s.measured_seq > newest_servo_) newest_servo_ = s.measured_seq;
  seen_servo_ = true;
  if (pending_ && !have_servo_ && s.measured_seq <= sample_.measured_seq) fill_servo(s);
}

void TelemetryCombiner::fill_supervisor(const signals::SupervisorTelemetry& s) noexcept {
  sample_.state = s.state;
  sample_.r_x_ref = s.r_x_ref;
  sample_.r_y_ref = s.r_y_ref;
  sample_.e_r_x = s.e_r_x;
  sample_.e_r_y = s.e_r_y;
  if (s.measured_seq == sample_.measured_seq) have_supervisor_ = true;
}

void TelemetryCombiner::fill_servo(const signals::ServoTelemetry& s) noexcept {
  sample_.e_x = s.e_x;
  sample_.e_y1 = s.e_y1;
  sample_.e_y2 = s.e_y2;
  sample_.i_x = s.i_x;
  sample_.i_y1 = s.i_y1;
  sample_.i_y2 = s.i_y2;
  if (s.measured_seq == sample_.measured_seq) have_servo_ = true;
}

std::optional<signals::Telemetry> TelemetryCombiner::take_complete() noexcept {
  if (!pending_) return std::nullopt;
  if ((with_supervisor_ && !have_supervisor_) || (with_servo_ && !have_servo_)) return std::nullopt;
  return release();
}

signals::Telemetry TelemetryCombiner::release() noexcept {
  pending_ = false;
  sample_.seq = seq_++;
  return sample_;
}

}  // namespace hdrive::nodes
