// The chained-form map (chained_form.h): (C.1) and its inverse, the input feedback (C.2)-(C.3)
// through the IO law on rigid3 (3.2), and the domain.
#include "hdrive/control/chained_form.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "control_test_support.h"
#include "hdrive/control/io_linearizing_law.h"

namespace hdrive {
namespace {

using test::uniform;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Rigid3State random_inside(std::mt19937_64& rng, double theta_max) {
  Rigid3State x;
  x << uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -theta_max, theta_max),
      uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0), uniform(rng, -20.0, 20.0);
  return x;
}

TEST(ChainedForm, CentreOfPercussionForTable41) {
  const Rigid3Params p;
  EXPECT_DOUBLE_EQ(ChainedForm(p).K(), p.I / (p.m_3 * p.l));
}

TEST(ChainedForm, InverseAgreesToRoundingInsideTheDomain) {
  std::mt19937_64 rng(1601);
  const Rigid3Params p;
  const ChainedForm f(p);
  const double th_max = f.domain().theta_max;
  for (int k = 0; k < 2000; ++k) {
    const Rigid3State x = random_inside(rng, th_max);
    ChainedState z;
    ASSERT_EQ(f.to_chained(x, z), ControlStatus::ok) << k;
    Rigid3State back;
    ASSERT_EQ(f.from_chained(z, back), ControlStatus::ok) << k;
    // Each coordinate passes through a few roundings of quantities of the state's own size:
    // 64 ulp of the largest involved magnitude bounds them.
    const double scale = 1.0 + x.cwiseAbs().maxCoeff();
    EXPECT_LT((back - x).cwiseAbs().maxCoeff(), 64.0 * kEps * scale) << k;
    ChainedState z2;
    ASSERT_EQ(f.to_chained(back, z2), ControlStatus::ok);
    EXPECT_LT((z2 - z).cwiseAbs().maxCoeff(), 64.0 * kEps * (1.0 + z.cwiseAbs().maxCoeff())) << k;
  }
}

TEST(ChainedForm, AngleModuloTwoPiMapsToTheSameChainedState) {
  const ChainedForm f(Rigid3Params{});
  Rigid3State x;
  x << 0.1, -0.05, 0.3, 0.2, -0.1, 1.5;
  Rigid3State xw = x;
  xw(2) += 4.0 * std::numbers::pi;
  ChainedState z, zw;
  ASSERT_EQ(f.to_chained(x, z), ControlStatus::ok);
  ASSERT_EQ(f.to_chained(xw, zw), ControlStatus::ok);
  EXPECT_LT((z - zw).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ChainedForm, StatesOutsideTheDomainAreRefused) {
  std::mt19937_64 rng(16);
  const ChainedForm f(Rigid3Params{});
  const double th_max = f.domain().theta_max;
  for (int k = 0; k < 500; ++k) {
    Rigid3State x = random_inside(rng, th_max);
    // Beyond theta_max on either side, up to the far half of the circle (cos th < 0 included).
    x(2) = (k % 2 == 0 ? 1.0 : -1.0) * uniform(rng, th_max * (1.0 + 1e-9), std::numbers::pi);
    ChainedState z = ChainedState::Constant(7.0);
    EXPECT_EQ(f.to_chained(x, z), ControlStatus::outside_domain) << x(2);
    EXPECT_EQ(z, ChainedState::Constant(7.0)) << "output written for a refused state";
    Vec2 nu = Vec2::Constant(7.0);
    EXPECT_EQ(f.accelerations(x, Vec2{1.0, 1.0}, nu), ControlStatus::outside_domain);
    EXPECT_EQ(nu, Vec2::Constant(7.0));
  }
  ChainedState z = ChainedState::Zero();
  z(1) = std::tan(th_max) * (1.0 + 1e-9);
  Rigid3State x;
  EXPECT_EQ(f.from_chained(z, x), ControlStatus::outside_domain);
  Rigid3State nan = Rigid3State::Zero();
  nan(4) = std::nan("");
  EXPECT_EQ(f.check(nan), ControlStatus::invalid_input);
  // The message names the domain.
  EXPECT_NE(std::string(describe(ControlStatus::outside_domain)).find("domain"), std::string::npos);
}

TEST(ChainedForm, FeedbackThroughTheIoLawGivesTheChainedFormOnRigid3) {
  std::mt19937_64 rng(2003);
  for (int s = 0; s < 40; ++s) {
    const Rigid3Params p = s == 0 ? Rigid3Params{} : test::perturbed_params(rng);
    const ChainedForm f(p);
    for (int k = 0; k < 50; ++k) {
      const Rigid3State x = random_inside(rng, f.domain().theta_max);
      const Vec2 u{uniform(rng, -20.0, 20.0), uniform(rng, -50.0, 50.0)};
      Vec2 nu;
      ASSERT_EQ(f.accelerations(x, u, nu), ControlStatus::ok);
      const Vec3 qdd = rigid3_accel(p, x, io_linearizing_currents(p, x, nu));
      const Vec3 xdd = f.chained_accelerations(x, qdd);
      ChainedState z;
      ASSERT_EQ(f.to_chained(x, z), ControlStatus::ok);
      // Relative to the largest term that enters (the link's rate squared over cos^3 th, and
      // the inputs); the LU solve of (3.2) and the trigonometry cost a few hundred ulp.
      const double c = std::cos(x(2));
      const double scale = 1.0 + u.cwiseAbs().maxCoeff() + x(5) * x(5) / (c * c * c);
      EXPECT_NEAR(xdd(0), u(0), 1e-12 * scale) << s << " " << k;
      EXPECT_NEAR(xdd(1), u(1), 1e-12 * scale) << s << " " << k;
      EXPECT_NEAR(xdd(2), z(1) * u(0) + f.third_equation_perturbation(x), 1e-12 * scale) << s << " " << k;
    }
  }
}

TEST(ChainedForm, ChainedAccelerationsAreTheSecondDerivativeOfTheMap) {
  // Independent of the analytic formula: central second differences of (C.1) along the exact
  // quadratic path q(t) = q + q' t + qdd t^2 / 2. Truncation h^2/12 |f''''|: for |th| <= 54 deg,
  // |th'| <= 3, |th''| <= 20 the fourth derivative of tan th(t) is below 2e5 (tan'''' ~ 250,
  // tan''' ~ 40, tan'' ~ 8 there), the positions' far less; rounding 4 eps |f| / h^2, |f| <= 4.
  std::mt19937_64 rng(95);
  const ChainedForm f(Rigid3Params{});
  const double h = 1e-4;
  for (int k = 0; k < 200; ++k) {
    Rigid3State x = random_inside(rng, 0.9 * f.domain().theta_max);
    x(5) = uniform(rng, -3.0, 3.0);
    const Vec3 qdd{uniform(rng, -5.0, 5.0), uniform(rng, -5.0, 5.0), uniform(rng, -20.0, 20.0)};
    auto at = [&](double t) {
      Rigid3State y;
      y.head<3>() = x.head<3>() + x.tail<3>() * t + 0.5 * qdd * t * t;
      y.tail<3>() = x.tail<3>() + qdd * t;
      ChainedState z;
      EXPECT_EQ(f.to_chained(y, z), ControlStatus::ok);
      return z;
    };
    const ChainedState zm = at(-h), z0 = at(0.0), zp = at(h);
    const Vec3 fd = (zp.head<3>() - 2.0 * z0.head<3>() + zm.head<3>()) / (h * h);
    const Vec3 fd1 = (zp.head<3>() - zm.head<3>()) / (2.0 * h);
    const Vec3 xdd = f.chained_accelerations(x, qdd);
    const double tol = h * h / 12.0 * 2e5 + 16.0 * kEps / (h * h);
    EXPECT_LT((fd - xdd).cwiseAbs().maxCoeff(), tol) << k;
    // The map's rates are its first derivative.
    EXPECT_LT((fd1 - z0.tail<3>()).cwiseAbs().maxCoeff(), 1e-5) << k;
  }
}

TEST(ChainedForm, RejectsAModelWithoutALinkOrABadDomain) {
  Rigid3Params p;
  p.m_3 = 0.0;
  EXPECT_THROW(ChainedForm{p}, std::invalid_argument);
  EXPECT_THROW((ChainedForm{Rigid3Params{}, ChainedFormDomain{0.5 * std::numbers::pi}}), std::invalid_argument);
  EXPECT_THROW((ChainedForm{Rigid3Params{}, ChainedFormDomain{0.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive
