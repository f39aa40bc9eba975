// RK4 with ZOH input: fourth-order convergence against closed-form solutions.
#include "hdrive/model/rk4.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hdrive {
namespace {

using V2 = Eigen::Matrix<double, 2, 1>;
using V1 = Eigen::Matrix<double, 1, 1>;

constexpr double kOmega = 3.0;

/// Forced oscillator x'' = -w^2 x + u with u held: x = u/w^2 + (x0 - u/w^2) cos wt + v0/w sin wt.
V2 oscillator(const V2& x, const V1& u) { return V2{x(1), -kOmega * kOmega * x(0) + u(0)}; }

V2 oscillator_exact(const V2& x0, double u, double t) {
  const double xs = u / (kOmega * kOmega);
  const double c = std::cos(kOmega * t);
  const double s = std::sin(kOmega * t);
  return V2{xs + (x0(0) - xs) * c + x0(1) / kOmega * s, -(x0(0) - xs) * kOmega * s + x0(1) * c};
}

double oscillator_error(int steps) {
  const V2 x0{0.3, -0.7};
  const V1 u{2.0};
  const double t_end = 2.0;
  const V2 x = rk4_steps(oscillator, x0, u, t_end, steps);
  return (x - oscillator_exact(x0, u(0), t_end)).norm();
}

TEST(Rk4, FourthOrderOnForcedOscillator) {
  double prev = oscillator_error(20);
  for (int n = 40; n <= 320; n *= 2) {
    const double err = oscillator_error(n);
    const double order = std::log2(prev / err);
    EXPECT_NEAR(order, 4.0, 0.15) << "n = " << n;
    prev = err;
  }
}

TEST(Rk4, FourthOrderOnNonlinearBlowUp) {
  // x' = u x^2, x(t) = x0 / (1 - u x0 t).
  const auto f = [](const V1& x, const V1& u) { return V1{u(0) * x(0) * x(0)}; };
  const V1 x0{1.0};
  const V1 u{0.5};
  const double t = 1.0;
  const double exact = x0(0) / (1.0 - u(0) * x0(0) * t);
  double prev = std::abs(rk4_steps(f, x0, u, t, 10)(0) - exact);
  for (int n = 20; n <= 160; n *= 2) {
    const double err = std::abs(rk4_steps(f, x0, u, t, n)(0) - exact);
    EXPECT_NEAR(std::log2(prev / err), 4.0, 0.2) << "n = " << n;
    prev = err;
  }
}

TEST(Rk4, SubstepsEqualRepeatedSteps) {
  const V2 x0{0.1, 0.2};
  const V1 u{-1.0};
  V2 x = x0;
  for (int i = 0; i < 7; ++i) {
    x = rk4_step(oscillator, x, u, 0.01 / 7.0);
  }
  const V2 y = rk4_steps(oscillator, x0, u, 0.01, 7);
  EXPECT_LT((x - y).norm(), 1e-15);
  EXPECT_EQ(rk4_steps(oscillator, x0, u, 0.01, 0), rk4_step(oscillator, x0, u, 0.01));
}

TEST(Rk4, SingleStepLocalErrorIsFifthOrder) {
  const V2 x0{0.4, 0.1};
  const V1 u{0.5};
  const double e1 = (rk4_step(oscillator, x0, u, 0.02) - oscillator_exact(x0, u(0), 0.02)).norm();
  const double e2 = (rk4_step(oscillator, x0, u, 0.01) - oscillator_exact(x0, u(0), 0.01)).norm();
  EXPECT_NEAR(std::log2(e1 / e2), 5.0, 0.2);
}

}  // namespace
}  // namespace hdrive
