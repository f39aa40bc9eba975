#include "hdrive/control/outer_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hdrive {
namespace {

TEST(OuterLoopGains, Table41DefaultsGiveDoublePoleAtMinus50) {
  const OuterLoopGains g;
  EXPECT_EQ(g.k0(), 100.0);
  EXPECT_EQ(g.k1(), 2500.0);
  for (const auto& s : g.closed_loop_poles()) {
    EXPECT_NEAR(s.real(), -50.0, 1e-9);
    EXPECT_NEAR(s.imag(), 0.0, 1e-9);
  }
}

TEST(OuterLoopGains, PolesAreRootsOfTheCharacteristicPolynomial) {
  for (const auto& [k0, k1] : {std::pair{3.0, 2.0}, std::pair{2.0, 5.0}, std::pair{70.0, 900.0}}) {
    const OuterLoopGains g(k0, k1);
    for (const auto& s : g.closed_loop_poles()) {
      EXPECT_LT(std::abs(s * s + k0 * s + k1), 1e-9 * k1);
      EXPECT_LT(s.real(), 0.0);
    }
  }
  const auto p = OuterLoopGains(3.0, 2.0).closed_loop_poles();  // (s + 1)(s + 2)
  EXPECT_NEAR(std::min(p[0].real(), p[1].real()), -2.0, 1e-12);
  EXPECT_NEAR(std::max(p[0].real(), p[1].real()), -1.0, 1e-12);
}

TEST(OuterLoopGains, RejectsNonHurwitzGainsWithAClearMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [k0, k1] : {std::pair{0.0, 2500.0}, std::pair{100.0, 0.0}, std::pair{-1.0, 2500.0},
                               std::pair{100.0, -3.0}, std::pair{nan, 2500.0}, std::pair{100.0, inf}}) {
    try {
      const OuterLoopGains g(k0, k1);
      ADD_FAILURE() << "accepted k0 = " << k0 << ", k1 = " << k1;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("Hurwitz"), std::string::npos) << e.what();
    }
  }
}

TEST(OuterLoop, AccelerationIs311) {
  const OuterLoopGains g(10.0, 20.0);
  TrajectorySample ref;
  ref.position = Vec2{1.0, -1.0};
  ref.velocity = Vec2{0.5, 0.25};
  ref.acceleration = Vec2{3.0, 4.0};
  const Vec2 nu = outer_loop_acceleration(g, Vec2{1.1, -1.2}, Vec2{0.0, 1.0}, ref);
  // nu = y_ref'' - k0 (y' - y_ref') - k1 (y - y_ref), by hand:
  EXPECT_NEAR(nu(0), 3.0 - 10.0 * (-0.5) - 20.0 * 0.1, 1e-12);
  EXPECT_NEAR(nu(1), 4.0 - 10.0 * 0.75 - 20.0 * (-0.2), 1e-12);
}

}  // namespace
}  // namespace hdrive
