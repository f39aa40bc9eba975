// Controllability matrix (B.14) P = [B, AB, ..., A^(n-1) B] and its numerical rank.
//
// Rank: number of singular values of P above rel_tol * sigma_max (JacobiSVD), default
// rel_tol = 1e-9. The linearisations come from central differences with relative error ~1e-10
// (linearisation.h), so structurally zero directions appear at about that level relative to the
// largest column; 1e-9 sits above that noise and far below any physical coupling in these models.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>

namespace hdrive {

inline constexpr double kRankTolerance = 1e-9;

template <int N, int M>
[[nodiscard]] Eigen::Matrix<double, N, N * M> controllability_matrix(const Eigen::Matrix<double, N, N>& A,
                                                                      const Eigen::Matrix<double, N, M>& B) {
  Eigen::Matrix<double, N, N * M> P;
  Eigen::Matrix<double, N, M> block = B;
  for (int k = 0; k < N; ++k) {
    P.template middleCols<M>(k * M) = block;
    block = A * block;
  }
  return P;
}

/// Singular values of P, descending. P is embedded in a square zero-padded matrix (same nonzero
/// singular values) so that two-sided Jacobi runs without a QR preconditioner on fixed sizes.
template <int R, int C>
[[nodiscard]] Eigen::Matrix<double, (R < C ? R : C), 1> singular_values(const Eigen::Matrix<double, R, C>& P) {
  constexpr int S = R > C ? R : C;
  Eigen::Matrix<double, S, S> square = Eigen::Matrix<double, S, S>::Zero();
  square.template topLeftCorner<R, C>() = P;
  // GCC 12 reports a false -Wmaybe-uninitialized inside Eigen 3.4's fixed-size Jacobi SVD at -O2/-O3.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  const Eigen::JacobiSVD<Eigen::Matrix<double, S, S>, Eigen::NoQRPreconditioner> svd(square);
  Eigen::Matrix<double, (R < C ? R : C), 1> sv = svd.singularValues().template head<(R < C ? R : C)>();
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  return sv;
}

/// Number of singular values above rel_tol times the largest one (0 for a zero matrix).
template <int R, int C>
[[nodiscard]] int numerical_rank(const Eigen::Matrix<double, R, C>& P, double rel_tol = kRankTolerance) {
  const auto sv = singular_values(P);
  const double cut = rel_tol * sv(0);
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i) {
    if (sv(i) > cut && sv(i) > 0.0) {
      ++rank;
    }
  }
  return rank;
}

}  // namespace hdrive
