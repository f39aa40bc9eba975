#include "hdrive/control/virtual_model.h"

#include <gtest/gtest.h>

#include <random>

#include "control_test_support.h"

namespace hdrive {
namespace {

TEST(VirtualModel, SeedSetsStateWithoutJump) {
  VirtualModel m;
  m.seed(Vec2{0.16, 0.24}, Vec2{0.1, -0.2});
  EXPECT_EQ(m.position(), Vec2(0.16, 0.24));
  EXPECT_EQ(m.velocity(), Vec2(0.1, -0.2));
  EXPECT_EQ(m.acceleration(), Vec2::Zero());
}

TEST(VirtualModel, MatchesClosedFormForPiecewiseConstantAcceleration) {
  std::mt19937_64 rng(11);
  const double dt = 5e-4;
  VirtualModel m;
  Vec2 r{0.1, -0.05};
  Vec2 v{0.0, 0.3};
  m.seed(r, v);
  for (int piece = 0; piece < 20; ++piece) {
    const Vec2 a{test::uniform(rng, -5.0, 5.0), test::uniform(rng, -5.0, 5.0)};
    const int n = 1 + static_cast<int>(test::uniform(rng, 0.0, 200.0));
    for (int k = 0; k < n; ++k) m.advance(a, dt);
    // Exact over the whole piece of length n dt.
    const double t = n * dt;
    r += v * t + 0.5 * a * t * t;
    v += a * t;
    EXPECT_LT((m.position() - r).norm(), 1e-12);
    EXPECT_LT((m.velocity() - v).norm(), 1e-12);
    EXPECT_EQ(m.acceleration(), a);
  }
}

}  // namespace
}  // namespace hdrive
