// Appendix A's chained-form stabilisation (chained_form_controller.h) on the nominal rigid3 model
// (Table 4.1, the controller's own model), from the Figure A.2 initial states
// (experiments.h), in closed loop at 2 kHz with the currents held over each period and clipped
// at the 5 A amplifier limit. Every bound below is alpha, the law's rho_min or the amplifier
// limit; none is fitted to a run.
#include "hdrive/control/chained_form_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "control_test_support.h"
#include "hdrive/control/experiments.h"
#include "hdrive/control/servo_loop3.h"

namespace hdrive {
namespace {

constexpr double kT = 5e-4;
constexpr double kDeg = std::numbers::pi / 180.0;

struct LoopRun {
  std::vector<double> t;
  std::vector<Rigid3State> x;
  std::vector<ChainedFormOutput> out;
  std::vector<Vec2> applied;  // currents the plant got
  double max_current = 0.0;
  int off_index = -1;  // first sample of the hand-over
};

LoopRun closed_loop(const ChainedFormConfig& cfg, const Rigid3State& x0, double duration) {
  ChainedFormController c(cfg);
  const Rigid3Params plant = cfg.model;
  const double limit = ServoLoop3Config{}.current_limit;
  LoopRun r;
  Rigid3State x = x0;
  const int n = static_cast<int>(std::lround(duration / kT));
  for (int k = 0; k < n; ++k) {
    const ChainedFormOutput o = c.step(x);
    Vec2 i = o.enable ? o.currents : Vec2::Zero();
    r.max_current = std::max(r.max_current, i.cwiseAbs().maxCoeff());
    i = i.cwiseMax(-limit).cwiseMin(limit);
    if (o.switched_now) r.off_index = k;
    r.t.push_back(k * kT);
    r.x.push_back(x);
    r.out.push_back(o);
    r.applied.push_back(i);
    x = test::rk4_rigid3(plant, x, i, kT);
  }
  return r;
}

Rigid3State initial(bool mirrored) { return stabilise_experiment(mirrored).x0; }

class ChainedStabilise : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(ChainedStabilise, ConvergesWithinAlphaAndSwitchesTheMotorsOff) {
  const auto [theta_d_deg, mirrored] = GetParam();
  ChainedFormConfig cfg;
  cfg.sample_period = kT;
  cfg.target = Vec3{0.0, 0.0, theta_d_deg * kDeg};
  const LoopRun r = closed_loop(cfg, initial(mirrored), kStabiliseDuration);
  ASSERT_GE(r.off_index, 0) << "(A.1) never met in " << kStabiliseDuration << " s";
  const Rigid3State& xo = r.x[static_cast<std::size_t>(r.off_index)];
  std::printf("theta_d %+.0f deg, %s: switch-off at t = %.3f s, error (A.1) %.4f, state %.4f %.4f %.4f deg, "
              "max current %.2f A\n",
              theta_d_deg, mirrored ? "mirrored" : "positive", r.t[static_cast<std::size_t>(r.off_index)],
              r.out[static_cast<std::size_t>(r.off_index)].error, xo(0), xo(1), xo(2) / kDeg, r.max_current);
  EXPECT_LE(std::abs(xo(0) - cfg.target(0)), cfg.alpha);
  EXPECT_LE(std::abs(xo(1) - cfg.target(1)), cfg.alpha);
  EXPECT_LE(std::abs(std::remainder(xo(2) - cfg.target(2), 2.0 * std::numbers::pi)), cfg.alpha);
  EXPECT_LE(xo.tail<3>().cwiseAbs().maxCoeff(), cfg.alpha);
  // Until then the law stays inside the amplifiers' limit (it never relies on the clip).
  EXPECT_LE(r.max_current, ServoLoop3Config{}.current_limit);
  // Motors off from the switch-off on, for good.
  for (std::size_t k = static_cast<std::size_t>(r.off_index); k < r.t.size(); ++k) {
    ASSERT_FALSE(r.out[k].enable) << k;
    ASSERT_EQ(r.applied[k], Vec2::Zero()) << k;
    ASSERT_EQ(r.out[k].phase, ChainedPhase::switched_off);
  }
}

INSTANTIATE_TEST_SUITE_P(FigureA2, ChainedStabilise,
                         ::testing::Combine(::testing::Values(0.0, 5.0, -5.0), ::testing::Bool()));

TEST(ChainedFormController, WithoutSwitchOffASustainedPeriodicMotionRemains) {
  // (A.5): with the switch-off disabled, x1 ends on x1d + rho sin(omega t) with rho >= rho_min
  // (the amplitude filter settles on rho_t >= rho_min): r_x oscillates at the excitation's period
  // eps with an amplitude that does not decay. Checked over the last ten periods of a 60 s run:
  // every period's half peak-to-peak of r_x is at least rho_min (1 - omega T) (sampling a sine
  // at 2 kHz misses its peak by at most 1 - cos(omega T / 2); the zero-order hold of the law
  // costs less than omega T relatively) and no later period is smaller than an earlier one by
  // more than that.
  ChainedFormConfig cfg;
  cfg.sample_period = kT;
  cfg.switch_off = false;
  const double duration = 60.0;
  const LoopRun r = closed_loop(cfg, initial(false), duration);
  EXPECT_LT(r.off_index, 0);
  const double omega = 2.0 * std::numbers::pi / cfg.gains.eps;
  const int per = static_cast<int>(std::lround(cfg.gains.eps / kT));
  const double rel = omega * kT;
  std::vector<double> amp;
  const int n = static_cast<int>(r.t.size());
  for (int p = 10; p >= 1; --p) {
    double lo = 1e9, hi = -1e9;
    for (int k = n - p * per; k < n - (p - 1) * per; ++k) {
      lo = std::min(lo, r.x[static_cast<std::size_t>(k)](0));
      hi = std::max(hi, r.x[static_cast<std::size_t>(k)](0));
    }
    amp.push_back(0.5 * (hi - lo));
  }
  std::printf("A.5: r_x half peak-to-peak over the last ten periods: first %.6f m, last %.6f m (rho_min %.4f m)\n",
              amp.front(), amp.back(), cfg.excitation.rho_min);
  for (std::size_t i = 0; i < amp.size(); ++i) {
    EXPECT_GE(amp[i], cfg.excitation.rho_min * (1.0 - rel)) << i;
    if (i > 0) {
      EXPECT_GE(amp[i], amp[i - 1] * (1.0 - rel)) << i;
    }
  }
  // And it is the law's excitation, not a drift: r_x stays within rho_max + alpha of the target.
  EXPECT_LE(std::abs(r.x.back()(0)), cfg.excitation.rho_max + cfg.alpha);
}

TEST(ChainedFormController, HoldHandOverKeepsThePositionOfTheSwitchOff) {
  ChainedFormConfig cfg;
  cfg.sample_period = kT;
  cfg.handover = ChainedHandover::hold;
  const LoopRun r = closed_loop(cfg, initial(false), kStabiliseDuration);
  ASSERT_GE(r.off_index, 0);
  const Vec2 p_off = r.x[static_cast<std::size_t>(r.off_index)].head<2>();
  // (3.11) with its double pole at -k0/2 = -50 1/s regulates (r_x, r_y) at the switch-off
  // position: from zero error and a rate |v0| <= alpha ((A.1)), e(t) = v0 t exp(-k0 t / 2) peaks
  // at |v0| / (e k0 / 2); the zero-order hold at 2 kHz changes that by O(k0 T).
  const double k0 = cfg.hold_gains.k0();
  const double bound = cfg.alpha / (std::numbers::e * 0.5 * k0) * (1.0 + k0 * kT);
  double worst = 0.0;
  for (std::size_t k = static_cast<std::size_t>(r.off_index); k < r.t.size(); ++k) {
    ASSERT_TRUE(r.out[k].enable);
    ASSERT_EQ(r.out[k].phase, ChainedPhase::holding);
    worst = std::max(worst, (r.x[k].head<2>() - p_off).cwiseAbs().maxCoeff());
  }
  std::printf("hold: largest excursion from the switch-off position %.3g m (bound %.3g m)\n", worst, bound);
  EXPECT_LE(worst, bound);
}

TEST(ChainedFormController, RefusesStatesOutsideTheDomainWithAmplifiersOff) {
  ChainedFormConfig cfg;
  ChainedFormController c(cfg);
  Rigid3State x = Rigid3State::Zero();
  x(2) = 0.5 * std::numbers::pi;
  const ChainedFormOutput o = c.step(x);
  EXPECT_EQ(o.status, ControlStatus::outside_domain);
  EXPECT_FALSE(o.enable);
  EXPECT_EQ(o.currents, Vec2::Zero());
  x(2) = std::nan("");
  EXPECT_EQ(c.step(x).status, ControlStatus::invalid_input);
}

TEST(ChainedFormController, RejectsConfigurationsTheLawCannotUse) {
  auto with = [](auto f) {
    ChainedFormConfig c;
    f(c);
    return c;
  };
  EXPECT_THROW(ChainedFormController{with([](auto& c) { c.gains.k3 = 0.0; })}, std::invalid_argument);
  EXPECT_THROW(ChainedFormController{with([](auto& c) { c.gains.eps = 3.0; })}, std::invalid_argument);  // omega^2 < k5
  EXPECT_THROW(ChainedFormController{with([](auto& c) { c.alpha = 0.001; })}, std::invalid_argument);  // < rho_min
  EXPECT_THROW(ChainedFormController{with([](auto& c) { c.target(2) = 1.2; })}, std::invalid_argument);
  EXPECT_NO_THROW(ChainedFormController{ChainedFormConfig{}});
}

}  // namespace
}  // namespace hdrive
