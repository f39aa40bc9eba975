// Seeded random numbers shared by the model tests.
#pragma once

#include <Eigen/Core>
#include <random>

namespace hdrive::test {

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(double lo, double hi) {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      v(i) = uniform(lo, hi);
    }
    return v;
  }

 private:
  std::mt19937 gen_;
};

}  // namespace hdrive::test
