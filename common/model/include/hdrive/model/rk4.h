// Fixed-step fourth-order Runge-Kutta integration with a zero-order-hold input.
//
// For x' = f(x, u) with u held constant over the step (ZOH, as a sampled controller applies it):
//   k1 = f(x, u), k2 = f(x + h/2 k1, u), k3 = f(x + h/2 k2, u), k4 = f(x + h k3, u)
//   x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)                       (local error O(h^5))
// rk4_steps splits one control period dt into n equal sub-steps h = dt/n with the same held u.
// Header-only and templated on the fixed state/input sizes: no allocation, no exceptions.
#pragma once

#include <Eigen/Core>

namespace hdrive {

/// One RK4 step of length h [s] for x' = f(x, u); f is callable as f(x, u) -> dx/dt.
template <int N, int M, typename F>
[[nodiscard]] Eigen::Matrix<double, N, 1> rk4_step(const F& f, const Eigen::Matrix<double, N, 1>& x,
                                                   const Eigen::Matrix<double, M, 1>& u, double h) {
  using V = Eigen::Matrix<double, N, 1>;
  const V k1 = f(x, u);
  const V k2 = f(V(x + 0.5 * h * k1), u);
  const V k3 = f(V(x + 0.5 * h * k2), u);
  const V k4 = f(V(x + h * k3), u);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// One control period dt [s] as `substeps` RK4 steps of dt/substeps with u held (ZOH); after each
/// sub-step `after(x)` may change the state in place (the plants' end stops).
/// substeps < 1 is treated as 1.
template <int N, int M, typename F, typename G>
[[nodiscard]] Eigen::Matrix<double, N, 1> rk4_steps(const F& f, const Eigen::Matrix<double, N, 1>& x,
                                                    const Eigen::Matrix<double, M, 1>& u, double dt,
                                                    int substeps, const G& after) {
  const int n = substeps < 1 ? 1 : substeps;
  const double h = dt / static_cast<double>(n);
  Eigen::Matrix<double, N, 1> y = x;
  for (int i = 0; i < n; ++i) {
    y = rk4_step(f, y, u, h);
    after(y);
  }
  return y;
}

/// One control period dt [s] as `substeps` RK4 steps of dt/substeps with u held (ZOH).
template <int N, int M, typename F>
[[nodiscard]] Eigen::Matrix<double, N, 1> rk4_steps(const F& f, const Eigen::Matrix<double, N, 1>& x,
                                                    const Eigen::Matrix<double, M, 1>& u, double dt,
                                                    int substeps) {
  return rk4_steps(f, x, u, dt, substeps, [](Eigen::Matrix<double, N, 1>&) {});
}

}  // namespace hdrive
