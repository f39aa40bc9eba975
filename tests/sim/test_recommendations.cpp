// The report's recommendations on the twin (issue 18, docs/recommendations.md): the axis
// compensation against the twin's own friction model, and the tilt-aware law driving the
// amplifiers directly (tilt-direct) within a bound derived from rig.yaml's effects.
//
// Direct-drive bound, per output a of the tilt-aware law (y, x; phi alike), after the transient:
//   E_a = ||h_d||_1 D_a + ||s||_1 N_a                                                       (**)
// as for the servo loops in test_twin_closed_loop.cpp, but for the loop the direct law closes:
// the output's effective mass m_a (the Schur complement's diagonal, taken at its smallest: the
// law's S = M_aa - M_al M_la / M_ll, M_al <= m_p L), driven by the current m_a nu / k_m with
// nu = -k0 v_meas - k1 p_meas, v_meas the bridge's estimator (200 Hz) on the measured position,
// one sample of computation delay plus rig.yaml's delay and amplifier lag. ||h_d||_1 is the
// measured error's response to a unit force held one sample, ||s||_1 to a unit measurement error.
// The law's model is the twin's own nominal tilt4 (rig.yaml's masses), so what remains are the
// twin's effects, per output:
//   D_y = sum over Y1, Y2 of (F_s + F_v |v| + A_1 + A_2) + link torques / L,
//   D_x = F_s,x + F_v,x |v| + A_1 + A_2 + link torques / L,
//   D_phi = D (the two Y terms) + bearing stiction (the bearing's reaction turns the beam),
//   |v| <= v_ref + k0 E (the error's rate: s / (s + 50)^2 has l1 norm 2 / (50 e), 36.8/s times
//   the bound of the error it belongs to; k0 = 100/s bounds it), solved as a fixed point,
//   N = q/2 + 6 sigma + sum_i g_i ||h_i||_1 k_m I_max (encoder, noise, the modes under the 5 A
// clamp; for phi the Y pair's N over D). As there, the outputs are taken one by one (the coupling
// through S's small off-diagonal terms, about m_p L sin phi, is left out): a derived estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "hdrive/control/axis_compensation.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/sim/closed_loop.h"
#include "twin_bounds.h"

namespace hdrive::sim {
namespace {

constexpr double kAfter = 2.0;

PlantParams rig_params() { return load_plant_params(std::string(HDRIVE_SOURCE_DIR) + "/sim/params/rig.yaml"); }

nodes::SimulationConfig twin_config(const PlantParams& rig, nodes::ControllerKind controller, const char* experiment, double duration) {
  nodes::SimulationConfig c;
  c.controller = controller;
  c.experiment = experiment;
  c.plant = nodes::PlantKind::tilt4;
  c.duration = duration;
  c.tilt4 = rig.tilt4;
  c.twin = rig.effects;
  return c;
}

// The compensation the supervisor runs with (supervisor_node_config: rig.yaml's models and k_m)
// against the twin's friction model alone: on an axis moving at its reference velocity the twin
// adds -F(v) / k_m to the motor current (twin_plant.h) and the compensation +F(v_ref) / k_m, so
// the sum vanishes to rounding (a few ulp of F / k_m). With a compensation smoothing eps_c other
// than the twin's eps_t the residual is level(v) |tanh(v/eps_t) - tanh(v/eps_c)|; for |a| >= |b|,
// |tanh a - tanh b| <= 1 - tanh|b| = 2 / (1 + e^{2|b|}) < 2 e^{-2|b|}, so it stays below
// 2 max(F_s, F_c) e^{-2|v| / max(eps_t, eps_c)}: the model's smoothing error, largest near v = 0
// and exponentially small beyond a few eps.
TEST(AxisCompensation, CancelsTheTwinsFrictionAtTheReferenceVelocity) {
  const PlantParams rig = rig_params();
  nodes::SimulationConfig c = twin_config(rig, nodes::ControllerKind::tilt_direct, "periodic", 1.0);
  c.compensation = CompensationMode::friction;
  const nodes::SupervisorNodeConfig sup = nodes::supervisor_node_config(c);
  const AxisCompensation& comp = sup.compensation_model;
  ASSERT_TRUE(comp.any(CompensationMode::friction));
  EXPECT_EQ(comp.k_m, rig.tilt4.k_m);
  const twin::TwinEffects& e = rig.effects;
  for (double v = -0.5; v <= 0.5; v += 1.37e-4) {
    const MachinePosition vel{v, -0.7 * v, 1.3 * v, 0.0};
    const MachineCurrents i = compensation_currents(comp, sup.compensation, MachinePosition{}, vel);
    const double mine[3] = {i.i_x, i.i_y1, i.i_y2};
    const double axis_v[3] = {vel.x, vel.y1, vel.y2};
    for (std::size_t a = 0; a < 3; ++a) {
      const double twin_current = -e.friction[a].force(axis_v[a], e.friction_smoothing) / rig.tilt4.k_m;
      const double scale = (e.friction[a].stiction + e.friction[a].viscous * std::abs(axis_v[a])) / rig.tilt4.k_m;
      EXPECT_LE(std::abs(twin_current + mine[a]), 4.0 * std::numeric_limits<double>::epsilon() * scale) << v;
    }
  }
  // Off, or friction only: no cogging term; friction+cogging cancels the twin's cogging at p_ref.
  EXPECT_EQ(compensation_currents(comp, CompensationMode::off, MachinePosition{0.1, 0.2, 0.3, 0.0}, MachinePosition{1, 1, 1, 0}).i_x, 0.0);
  for (double p = 0.0; p < 0.1; p += 7.3e-4) {
    const MachineCurrents i = compensation_currents(comp, CompensationMode::friction_and_cogging, MachinePosition{p, p, p, 0.0}, {});
    EXPECT_NEAR(i.i_x * comp.k_m, -e.cogging.force(p), 1e-12) << p;
  }
  // A wider compensation smoothing: the residual meets the derived bound, and the bound is
  // nearly reached (at v = eps_c: tanh(10) - tanh(1) = 0.238 against 2 e^-2 = 0.271), so the
  // check is not met trivially.
  AxisCompensation wide = comp;
  wide.smoothing = 10.0 * e.friction_smoothing;
  const twin::AxisFriction& fy = e.friction[1];
  double closest = 0.0;
  for (double v = -0.01; v <= 0.01; v += 1.1e-6) {
    const MachineCurrents i = compensation_currents(wide, CompensationMode::friction, MachinePosition{}, MachinePosition{0, v, 0, 0});
    const double residual = std::abs(i.i_y1 * comp.k_m - fy.force(v, e.friction_smoothing));
    const double bound = 2.0 * std::max(fy.stiction, fy.coulomb) * std::exp(-2.0 * std::abs(v) / wide.smoothing);
    EXPECT_LE(residual, bound * (1.0 + 1e-12) + 1e-12) << v;
    closest = std::max(closest, residual / bound);
  }
  EXPECT_GT(closest, 0.5);
}

struct DirectNorms {
  double force = 0.0;   ///< ||h_d||_1 [m/N]
  double sensor = 0.0;  ///< ||s||_1 [-]
};

/// l1 norms of one output under the direct law: mass m, gains (k0, k1), the bridge's velocity
/// estimator at `cutoff`, one sample of computation delay plus the twin's amplifier.
DirectNorms direct_norms(double m, double k_m, const OuterLoopGains& g, const twin::TwinEffects& e, double T) {
  const double lag = e.amplifier.bandwidth > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * e.amplifier.bandwidth * T) : 1.0;
  const double pole = e.sensors.velocity_cutoff > 0.0 ? std::exp(-2.0 * std::numbers::pi * e.sensors.velocity_cutoff * T) : 0.0;
  const int d = e.amplifier.delay_samples;
  DirectNorms out;
  for (const bool sensor : {false, true}) {
    double x = 0.0, v = 0.0, current = 0.0, sum = 0.0, p_prev = 0.0, v_est = 0.0;
    double delayed[8] = {};
    for (int k = 0; k < static_cast<int>(4.0 / T); ++k) {  // poles at -50/s: e^-200 left after 4 s
      const double p = x + (sensor && k == 0 ? 1.0 : 0.0);
      v_est = pole * v_est + (1.0 - pole) * (p - p_prev) / T;
      p_prev = p;
      sum += std::abs(p);  // the measured error (the reference is 0)
      for (int j = d; j > 0; --j) delayed[j] = delayed[j - 1];
      delayed[0] = m * (-g.k0() * v_est - g.k1() * p) / k_m;
      current += lag * (delayed[d] - current);
      const double a = (k_m * current + (!sensor && k == 0 ? 1.0 : 0.0)) / m;
      x += v * T + 0.5 * a * T * T;
      v += a * T;
    }
    (sensor ? out.sensor : out.force) = sum;
  }
  return out;
}

double modal_noise(const twin::TwinEffects& e, int axis, double k_m, double current_limit) {
  double modal = 0.0;
  for (const auto& m : e.modes) {
    if (m.active()) modal += (axis == 0 ? m.gain_x : m.gain_y) * mode_l1(m) * k_m * current_limit;
  }
  const auto s = static_cast<std::size_t>(axis);
  return e.sensors.resolution[s] / 2.0 + 6.0 * e.sensors.noise[s] + modal;
}

/// (**) as the fixed point in |v|: E = (h (D0 + F_v v_ref) + s N) / (1 - h F_v k0).
double direct_bound(const DirectNorms& n, double D0, double viscous, double v_ref, double N, double k0) {
  const double small_gain = n.force * viscous * k0;
  EXPECT_LT(small_gain, 0.5);
  return (n.force * (D0 + viscous * v_ref) + n.sensor * N) / (1.0 - small_gain);
}

struct DirectRun {
  double tracking = 0.0;  ///< max |e_r| after kAfter [m]
  double tilt = 0.0;      ///< max |phi| after kAfter [rad]
  double peak_current = 0.0;
  bool always_running = true;
};

DirectRun run(const nodes::SimulationConfig& c) {
  ClosedLoop loop(c);
  DirectRun out;
  SampleRecord r;
  while (loop.step(r)) {
    out.peak_current = std::max({out.peak_current, std::abs(r.command.i_x), std::abs(r.command.i_y1), std::abs(r.command.i_y2)});
    if (r.supervisor.state != signals::SupervisorState::running) out.always_running = false;
    if (r.truth.t >= kAfter) {
      out.tracking = std::max(out.tracking, std::hypot(r.supervisor.e_r_x, r.supervisor.e_r_y));
      out.tilt = std::max(out.tilt, std::abs(r.truth.phi));
    }
  }
  return out;
}

TEST(TiltDirect, TracksBothExperimentsOnTheTwinWithinTheBoundItsEffectsGive) {
  const PlantParams rig = rig_params();
  const Tilt4Params& p = rig.tilt4;
  const twin::TwinEffects& e = rig.effects;
  const nodes::SimulationConfig defaults;
  const double T = 1.0 / defaults.rate, limit = ServoLoop3Config{}.current_limit;
  const OuterLoopGains g{};
  const double m_ll = p.m_p * p.L * p.L + p.I_p, coupling = (p.m_p * p.L) * (p.m_p * p.L) / m_ll;
  const double m_y = p.m_Y1 + p.m_Y2 + p.m_X + p.m_b + p.m_p - coupling;
  const double m_x = p.m_X + p.m_p - coupling;
  const double m_phi = (p.m_Y1 + p.m_Y2) * p.D * p.D + p.I_b - (p.m_p * p.L * 0.3) * (p.m_p * p.L * 0.3) / m_ll;  // |x - D| <= 0.3
  const double link = (e.bearing.stiction + e.gravity.torque) / p.L;
  const double cog = e.cogging.amplitude + e.cogging.amplitude_2;
  const DirectNorms nx = direct_norms(m_x, p.k_m, g, e, T), ny = direct_norms(m_y, p.k_m, g, e, T),
                    nphi = direct_norms(m_phi, p.k_m, g, e, T);
  const double R = 0.2, w = 2.0 * std::numbers::pi * 0.25;
  struct Case {
    const char* experiment;
    double duration, v_ref;
  };
  for (const Case& k : {Case{"periodic", 6.0, R * w}, Case{"constant", 3.0, 0.0}}) {
    SCOPED_TRACE(k.experiment);
    const auto& f = e.friction;
    const double Dy0 = f[1].stiction + f[2].stiction + 2.0 * cog + link;
    const double Ey = direct_bound(ny, Dy0, f[1].viscous + f[2].viscous, k.v_ref,
                                   0.5 * (modal_noise(e, 1, p.k_m, limit) + modal_noise(e, 2, p.k_m, limit)), g.k0());
    const double Ex = direct_bound(nx, f[0].stiction + cog + link, f[0].viscous, k.v_ref, modal_noise(e, 0, p.k_m, limit), g.k0());
    const double Ephi = direct_bound(nphi, p.D * Dy0 + e.bearing.stiction, p.D * (f[1].viscous + f[2].viscous), k.v_ref,
                                     (modal_noise(e, 1, p.k_m, limit) + modal_noise(e, 2, p.k_m, limit)) / (2.0 * p.D), g.k0());
    for (const CompensationMode comp : {CompensationMode::off, CompensationMode::friction_and_cogging}) {
      SCOPED_TRACE(compensation_name(comp));
      nodes::SimulationConfig c = twin_config(rig, nodes::ControllerKind::tilt_direct, k.experiment, k.duration);
      c.compensation = comp;
      const DirectRun r = run(c);
      std::printf("tilt-direct %s, compensation %s: tracking after %.0f s %.3g m (bound %.3g m: E_y %.3g, E_x %.3g; "
                  "||h_d|| %.3g / %.3g m/N, ||s|| %.3g / %.3g), tilt %.3g rad (bound %.3g)\n",
                  k.experiment, compensation_name(comp), kAfter, r.tracking, std::hypot(Ex, Ey), Ey, Ex, ny.force,
                  nx.force, ny.sensor, nx.sensor, r.tilt, Ephi);
      EXPECT_LT(r.tracking, std::hypot(Ex, Ey));
      EXPECT_LT(r.tilt, Ephi);
      EXPECT_TRUE(r.always_running);
      EXPECT_LE(r.peak_current, limit);  // the servo's clamp stays in the path
    }
  }
}

}  // namespace
}  // namespace hdrive::sim
