#include "hdrive/control/chained_form.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hdrive {

ChainedForm::ChainedForm(const Rigid3Params& model, ChainedFormDomain domain)
    : model_(model), domain_(domain), K_(0.0), cos_min_(0.0), ml_(model.m_3 * model.l) {
  if (!(ml_ > 0.0) || !(model.I > 0.0) || !std::isfinite(ml_) || !std::isfinite(model.I)) {
    throw std::invalid_argument("chained form needs a link: m3 l > 0 and I > 0");
  }
  if (!(domain.theta_max > 0.0 && domain.theta_max < 0.5 * std::numbers::pi)) {
    throw std::invalid_argument("chained form: theta_max must be in (0, pi/2) rad");
  }
  K_ = model.I / ml_;
  cos_min_ = std::cos(domain.theta_max);
}

ControlStatus ChainedForm::check(const Rigid3State& x) const {
  if (!x.allFinite()) return ControlStatus::invalid_input;
  return std::cos(x(2)) >= cos_min_ ? ControlStatus::ok : ControlStatus::outside_domain;
}

ControlStatus ChainedForm::check(const Rigid3State& x, double c) const {
  if (!x.allFinite()) return ControlStatus::invalid_input;
  return c >= cos_min_ ? ControlStatus::ok : ControlStatus::outside_domain;
}

ControlStatus ChainedForm::to_chained(const Rigid3State& x, ChainedState& z) const {
  const double s = std::sin(x(2));
  const double c = std::cos(x(2));
  if (const ControlStatus st = check(x, c); st != ControlStatus::ok) return st;
  const double w = x(5);
  z << x(0) + K_ * c, s / c, x(1) + K_ * s,  //
      x(3) - K_ * s * w, w / (c * c), x(4) + K_ * c * w;
  return ControlStatus::ok;
}

ControlStatus ChainedForm::from_chained(const ChainedState& z, Rigid3State& x) const {
  if (!z.allFinite()) return ControlStatus::invalid_input;
  if (!(std::abs(z(1)) <= std::tan(domain_.theta_max))) return ControlStatus::outside_domain;
  const double th = std::atan(z(1));
  const double s = std::sin(th);
  const double c = std::cos(th);
  const double w = z(4) * c * c;
  x << z(0) - K_ * c, z(2) - K_ * s, th,  //
      z(3) + K_ * s * w, z(5) - K_ * c * w, w;
  return ControlStatus::ok;
}

ControlStatus ChainedForm::accelerations(const Rigid3State& x, const Vec2& u, Vec2& nu) const {
  const double s = std::sin(x(2));
  const double c = std::cos(x(2));
  if (const ControlStatus st = check(x, c); st != ControlStatus::ok) return st;
  if (!u.allFinite()) return ControlStatus::invalid_input;
  const double w2 = x(5) * x(5);
  const double f = model_.friction.torque(x(5)) / ml_;  // tau_f / (m3 l) [m/s^2]
  const double th_dd = c * c * u(1) - 2.0 * (s / c) * w2;
  const double a = (u(0) - s * f) / c + K_ * w2;
  const double b = K_ * th_dd + f;
  nu = Vec2{c * a + s * b, s * a - c * b};
  return ControlStatus::ok;
}

Vec3 ChainedForm::chained_accelerations(const Rigid3State& x, const Vec3& qdd) const {
  const double s = std::sin(x(2));
  const double c = std::cos(x(2));
  const double w2 = x(5) * x(5);
  return Vec3{qdd(0) - K_ * c * w2 - K_ * s * qdd(2),  //
              qdd(2) / (c * c) + 2.0 * s * w2 / (c * c * c),  //
              qdd(1) - K_ * s * w2 + K_ * c * qdd(2)};
}

double ChainedForm::third_equation_perturbation(const Rigid3State& x) const {
  return -model_.friction.torque(x(5)) / (ml_ * std::cos(x(2)));
}

}  // namespace hdrive
