// Jacobian linearisation x~' = A x~ + B u~ of x' = f(x, u) about (x0, u0), as (B.11)-(B.13).
//
// Central differences, column j: (f(x0 + h_j e_j, u0) - f(x0 - h_j e_j, u0)) / (2 h_j) with
//   h_j = step * max(1, |x0_j|),  step = cbrt(machine epsilon) ~ 6e-6 by default,
// which balances the O(h^2) truncation error against the O(eps/h) rounding error (relative
// error ~ 1e-10 for smooth f). The same for B with u0. Fixed-size, no allocation.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hdrive/model/rigid3.h"
#include "hdrive/model/tilt4.h"

namespace hdrive {

template <int N, int M>
struct Linearisation {
  Eigen::Matrix<double, N, N> A;
  Eigen::Matrix<double, N, M> B;
};

/// Default relative step of the central differences: cbrt(epsilon).
inline const double kLinearisationStep = std::cbrt(std::numeric_limits<double>::epsilon());

/// Jacobian dg/dv at v0 by central differences with h_j = step * max(1, |v0_j|); g(v) -> R^N.
template <int N, int C, typename G>
[[nodiscard]] Eigen::Matrix<double, N, C> central_jacobian(const G& g, const Eigen::Matrix<double, C, 1>& v0,
                                                          double step = kLinearisationStep) {
  Eigen::Matrix<double, N, C> J;
  for (int j = 0; j < C; ++j) {
    const double h = step * std::max(1.0, std::abs(v0(j)));
    Eigen::Matrix<double, C, 1> vp = v0;
    Eigen::Matrix<double, C, 1> vm = v0;
    vp(j) += h;
    vm(j) -= h;
    J.col(j) = (g(vp) - g(vm)) / (vp(j) - vm(j));
  }
  return J;
}

/// A = df/dx, B = df/du at (x0, u0) by central differences; f(x, u) -> x'.
template <int N, int M, typename F>
[[nodiscard]] Linearisation<N, M> linearise(const F& f, const Eigen::Matrix<double, N, 1>& x0,
                                            const Eigen::Matrix<double, M, 1>& u0,
                                            double step = kLinearisationStep) {
  using VN = Eigen::Matrix<double, N, 1>;
  using VM = Eigen::Matrix<double, M, 1>;
  return Linearisation<N, M>{central_jacobian<N>([&](const VN& x) -> VN { return f(x, u0); }, x0, step),
                             central_jacobian<N>([&](const VM& u) -> VN { return f(x0, u); }, u0, step)};
}

/// Linearisation of (3.2) in the state (3.4) and inputs (i_Y, i_X).
[[nodiscard]] Linearisation<6, 2> rigid3_linearisation(const Rigid3Params& p, const Rigid3State& x0, const Vec2& u0);
/// Linearisation (B.11)-(B.13) of tilt4 in the state (B.8) and inputs (i_Y1, i_Y2, i_X).
[[nodiscard]] Linearisation<8, 3> tilt4_linearisation(const Tilt4Params& p, const Tilt4State& x0, const Vec3& u0);

}  // namespace hdrive
