// The whole control cascade of Figure 3.2 on rigid3: HighLevelController (outer loop, IO law,
// virtual model) + ServoLoop3 with the IO-law currents as feed-forward. Checks the sign
// conventions between link and machine coordinates end to end.
#include <gtest/gtest.h>

#include <cmath>

#include "control_test_support.h"
#include "hdrive/control/experiments.h"
#include "hdrive/control/high_level_controller.h"
#include "hdrive/control/servo_loop3.h"

namespace hdrive {
namespace {

struct CascadeResult {
  double final_error = 0.0;   ///< |r - r_target| at the end [m]
  double peak_servo_error = 0.0;
  double peak_current = 0.0;
};

CascadeResult run_constant(const Rigid3Params& plant, FeedbackSource fb, bool feed_forward) {
  const Experiment e = constant_experiment(5e-4);
  HighLevelConfig cfg;
  cfg.feedback = fb;
  HighLevelController hl(cfg);
  ServoLoop3 servo(default_servo_loop3_config(cfg.model, cfg.sample_period));
  Rigid3State x = e.x0;
  hl.reset(x);
  CascadeResult r;
  for (int k = 0; k * cfg.sample_period < e.duration; ++k) {
    const HighLevelOutput h = hl.step(x, e.reference->sample(k * cfg.sample_period));
    const MachinePosition meas = machine_from_link(cfg.geometry, x.head<3>());
    const ServoLoop3Output s = servo.step(h.setpoints.position, meas, feed_forward ? h.feed_forward : MachineCurrents{});
    EXPECT_EQ(s.status, ControlStatus::ok) << "k = " << k;
    r.peak_servo_error = std::max({r.peak_servo_error, std::abs(s.errors.x), std::abs(s.errors.y1)});
    r.peak_current = std::max({r.peak_current, std::abs(s.currents.i_x), std::abs(s.currents.i_y1)});
    x = test::rk4_rigid3(plant, x, rigid3_input(s.currents), cfg.sample_period);
  }
  r.final_error = (x.head<2>() - e.reference->sample(e.duration).position).norm();
  return r;
}

TEST(Cascade, ConstantExperimentReachesTheTargetWithBothFeedbackSources) {
  for (FeedbackSource fb : {FeedbackSource::virtual_model, FeedbackSource::measured}) {
    const CascadeResult r = run_constant(Rigid3Params{}, fb, true);
    EXPECT_LT(r.final_error, 1e-4);
    EXPECT_LT(r.peak_current, 2.0);
  }
}

TEST(Cascade, FeedForwardShrinksTheServoErrorOnTheNominalPlant) {
  const CascadeResult with = run_constant(Rigid3Params{}, FeedbackSource::virtual_model, true);
  const CascadeResult without = run_constant(Rigid3Params{}, FeedbackSource::virtual_model, false);
  EXPECT_LT(with.peak_servo_error, 0.2 * without.peak_servo_error);
}

TEST(Cascade, ServoAbsorbsPlantModelMismatch) {
  // The plant's masses and link differ from the controller's Table 4.1 model.
  Rigid3Params plant;
  plant.m_x *= 1.3;
  plant.m_y *= 0.8;
  plant.m_3 *= 2.0;
  plant.friction.c_v *= 3.0;
  const CascadeResult r = run_constant(plant, FeedbackSource::virtual_model, true);
  EXPECT_LT(r.final_error, 1e-4);
  EXPECT_LT(r.peak_servo_error, 5e-4);
}

}  // namespace
}  // namespace hdrive
