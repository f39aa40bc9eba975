#include "hdrive/control/chained_form_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hdrive/control/io_linearizing_law.h"

namespace hdrive {
namespace {

bool positive(double v) { return v > 0.0 && std::isfinite(v); }

const ChainedFormConfig& validated(const ChainedFormConfig& c) {
  const ChainedGains& g = c.gains;
  for (double v : {g.k1, g.k2, g.k3, g.k4, g.k5, g.k6, g.eps}) {
    if (!positive(v)) throw std::invalid_argument("chained form: every gain of Table A.1 must be finite and positive");
  }
  const double omega = 2.0 * std::numbers::pi / g.eps;
  if (!(omega * omega > g.k5)) {
    throw std::invalid_argument("chained form: (2 pi / eps)^2 must exceed k5, else the coupling destabilises z3");
  }
  const ChainedExcitation& e = c.excitation;
  if (!positive(e.rho_min) || !positive(e.rho_max) || e.rho_min > e.rho_max || !positive(e.zeta_full) ||
      !(e.T_e >= 0.0 && std::isfinite(e.T_e)) || !positive(e.lambda)) {
    throw std::invalid_argument("chained form: excitation needs 0 < rho_min <= rho_max, zeta_full > 0, T_e >= 0, lambda > 0");
  }
  if (!positive(c.alpha)) throw std::invalid_argument("chained form: alpha must be finite and positive");
  if (c.switch_off && !(e.rho_min < c.alpha)) {
    throw std::invalid_argument("chained form: rho_min must be below alpha, else (A.1) is never met");
  }
  if (!positive(c.sample_period)) throw std::invalid_argument("chained form: sample period must be finite and positive");
  if (!c.target.allFinite() || !(std::abs(c.target(2)) < c.domain.theta_max)) {
    throw std::invalid_argument("chained form: target angle must lie inside the domain |theta_d| < theta_max");
  }
  return c;
}

}  // namespace

ChainedFormController::ChainedFormController(const ChainedFormConfig& config)
    : config_(validated(config)),
      form_(config.model, config.domain),
      omega_(2.0 * std::numbers::pi / config.gains.eps) {
  Rigid3State xd = Rigid3State::Zero();
  xd.head<3>() = config_.target;
  if (form_.to_chained(xd, target_chained_) != ControlStatus::ok) {
    throw std::invalid_argument("chained form: target outside the domain");
  }
}

void ChainedFormController::reset() {
  k_ = 0;
  seeded_ = false;
  rho_ = rho_dot_ = 0.0;
  phase_ = ChainedPhase::stabilising;
  t_off_ = -1.0;
}

double ChainedFormController::switch_off_error(const Rigid3State& x) const {
  const double e_th = std::remainder(x(2) - config_.target(2), 2.0 * std::numbers::pi);
  return std::max({std::abs(x(0) - config_.target(0)), std::abs(x(1) - config_.target(1)), std::abs(e_th),
                   std::abs(x(3)), std::abs(x(4)), std::abs(x(5))});
}

double ChainedFormController::rho_target(const ChainedState& z) const {
  const ChainedExcitation& e = config_.excitation;
  const double zeta = std::sqrt(z(2) * z(2) + (e.T_e * z(5)) * (e.T_e * z(5)) + (form_.K() * z(1)) * (form_.K() * z(1)));
  return std::clamp(e.rho_max * zeta / e.zeta_full, e.rho_min, e.rho_max);
}

ChainedFormOutput ChainedFormController::step(const Rigid3State& x) {
  ChainedFormOutput out;
  out.phase = phase_;
  if (!x.allFinite()) {
    out.status = ControlStatus::invalid_input;
    return out;  // amplifiers off, time not advanced
  }
  const double T = config_.sample_period;
  const double t = static_cast<double>(k_) * T;

  if (phase_ == ChainedPhase::stabilising) {
    ChainedState xc;
    if (const ControlStatus st = form_.to_chained(x, xc); st != ControlStatus::ok) {
      out.status = st;
      return out;
    }
    const double x2d = target_chained_(1);
    ChainedState& z = out.z;
    z.head<3>() = xc.head<3>() - target_chained_.head<3>();
    z.tail<3>() = xc.tail<3>();
    z(2) -= x2d * z(0);
    z(5) -= x2d * z(3);
    out.error = switch_off_error(x);
    if (config_.switch_off && out.error <= config_.alpha) {
      phase_ = config_.handover == ChainedHandover::hold ? ChainedPhase::holding : ChainedPhase::switched_off;
      hold_position_ = x.head<2>();
      t_off_ = t;
      out.switched_now = true;
      out.phase = phase_;
    } else {
      const ChainedGains& g = config_.gains;
      const ChainedExcitation& e = config_.excitation;
      const double rho_t = rho_target(z);
      if (!seeded_) {
        rho_ = rho_t;
        rho_dot_ = 0.0;
        seeded_ = true;
      }
      // The amplitude filter's acceleration at t_k with rho_t held over the sample.
      const double lam = e.lambda;
      const double d = rho_ - rho_t;
      const double rho_ddot = -lam * lam * d - 2.0 * lam * rho_dot_;
      const double sn = std::sin(omega_ * t);
      const double cs = std::cos(omega_ * t);
      const double w = omega_;
      const double x1r = rho_ * sn;
      const double x1r_dot = rho_dot_ * sn + rho_ * w * cs;
      const double x1r_ddot = rho_ddot * sn + 2.0 * rho_dot_ * w * cs - rho_ * w * w * sn;
      out.u = Vec2{x1r_ddot - g.k1 * (z(0) - x1r) - g.k2 * (z(3) - x1r_dot),
                   -g.k5 * z(1) - g.k6 * z(4) + x1r_ddot * (g.k3 * z(2) + g.k4 * z(5))};
      out.rho = rho_;
      out.x1r = x1r;
      if (const ControlStatus st = form_.accelerations(x, out.u, out.nu); st != ControlStatus::ok) {
        out = ChainedFormOutput{};
        out.status = st;
        return out;
      }
      out.currents = io_linearizing_currents(config_.model, x, out.nu);
      out.enable = true;
      // Exact zero-order-hold step of d'' + 2 lam d' + lam^2 d = 0 (critically damped).
      const double E = std::exp(-lam * T);
      const double c = rho_dot_ + lam * d;
      rho_ = rho_t + (d + c * T) * E;
      rho_dot_ = (rho_dot_ - lam * c * T) * E;
      ++k_;
      return out;
    }
  }

  if (phase_ == ChainedPhase::holding) {
    TrajectorySample ref;
    ref.position = hold_position_;
    out.nu = outer_loop_acceleration(config_.hold_gains, x.head<2>(), x.segment<2>(3), ref);
    out.currents = io_linearizing_currents(config_.model, x, out.nu);
    out.enable = true;
  }
  // switched_off: zero output, amplifiers off.
  out.error = switch_off_error(x);
  ++k_;
  return out;
}

}  // namespace hdrive
