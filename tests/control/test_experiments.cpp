#include "hdrive/control/experiments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control_test_support.h"
#include "hdrive/control/high_level_controller.h"

namespace hdrive {
namespace {

TEST(Experiments, NamedDefinitionsHaveTheReportsInitialStates) {
  const auto periodic = experiment_by_name("periodic");
  const auto constant = experiment_by_name("constant");
  ASSERT_TRUE(periodic && constant);
  EXPECT_FALSE(experiment_by_name("step"));
  Rigid3State x0p, x0c;
  x0p << 0.16, 0.24, std::numbers::pi / 2.0, 0.0, 0.0, 0.0;
  x0c << 0.2, 0.2, 0.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(periodic->x0, x0p);
  EXPECT_EQ(constant->x0, x0c);
  EXPECT_EQ(periodic->name, "periodic");
  EXPECT_EQ(constant->name, "constant");
  ASSERT_TRUE(periodic->reference && constant->reference);
}

TEST(Experiments, ConstantProfileStartsAtX0AndEndsAtTheOrigin) {
  const Experiment e = constant_experiment(5e-4);
  EXPECT_EQ(e.reference->sample(0.0).position, Vec2(e.x0.head<2>()));
  EXPECT_EQ(e.reference->sample(e.duration).position, Vec2::Zero());
  EXPECT_LT(e.reference->duration(), e.duration);
}

TEST(Experiments, ReferencesStayInsideTheTravel) {
  for (const Experiment& e : {periodic_experiment(), constant_experiment()}) {
    for (double t = 0.0; t <= e.duration; t += 1e-3) {
      EXPECT_LE(e.reference->sample(t).position.cwiseAbs().maxCoeff(), kTravelLimit) << e.name;
    }
  }
}

TEST(Experiments, ConstantExperimentCurrentsStayWellInsideAFewAmperes) {
  // IO law + (3.11) on rigid3 (Table 4.1), no servo, from x0: the law's currents.
  const Experiment e = constant_experiment(5e-4);
  HighLevelConfig cfg;
  HighLevelController c(cfg);
  Rigid3State x = e.x0;
  c.reset(x);
  double peak = 0.0;
  for (int k = 0; k * cfg.sample_period < e.duration; ++k) {
    const HighLevelOutput out = c.step(x, e.reference->sample(k * cfg.sample_period));
    peak = std::max(peak, out.currents.cwiseAbs().maxCoeff());
    x = test::rk4_rigid3(cfg.model, x, out.currents, cfg.sample_period);
  }
  EXPECT_LT(peak, 2.0);
  EXPECT_GT(peak, 0.5);  // the move does need current: about m_x a / k_m = 1.1 A
  EXPECT_LT(x.head<2>().norm(), 1e-4);
}

}  // namespace
}  // namespace hdrive

namespace hdrive {
namespace {

TEST(Experiments, StabiliseStatesAreMirroredInTheYAxisAndRestAtTheOrigin) {
  const auto a = experiment_by_name("stabilise");
  const auto b = experiment_by_name("stabilise-mirrored");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->x0(0), b->x0(0));
  EXPECT_EQ(a->x0(1), -b->x0(1));
  EXPECT_EQ(a->x0(2), -b->x0(2));
  EXPECT_GT(a->x0(2), 0.0);  // Figure A.2 (a): positive initial angle
  EXPECT_EQ(a->x0.tail<3>(), Vec3::Zero());
  for (const auto* e : {&*a, &*b}) {
    EXPECT_LE(e->x0.head<2>().cwiseAbs().maxCoeff(), kTravelLimit);
    const TrajectorySample s = e->reference->sample(e->duration);
    EXPECT_EQ(s.position, Vec2::Zero());
    EXPECT_EQ(s.velocity, Vec2::Zero());
  }
}

}  // namespace
}  // namespace hdrive
