// Rigid3Plant and Tilt4Plant: RK4 with ZOH currents around the model functions (plant.h).
#include "hdrive/model/plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "hdrive/model/rk4.h"
#include "hdrive/model/tilt4_coordinates.h"

namespace hdrive {

namespace {

/// Shifts state coordinate x(i) until image(x) = (lowest, highest machine coordinate it sets) lies
/// in [lo, hi] as the mapping rounds it: a bound minus an offset, or an inverted mapping, lands a few
/// ulps off. slope: the sign of d image / d x(i). The first try shifts by the excess; later ones
/// also step an ulp inwards, so a few tries always suffice.
template <typename State, typename Image>
void settle(State& x, int i, double slope, double lo, double hi, const Image& image) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6; ++k) {
    const auto [low, high] = image(x);
    const double excess = high > hi ? high - hi : (low < lo ? low - lo : 0.0);
    if (excess == 0.0) return;
    const double shifted = x(i) - slope * excess;
    x(i) = k == 0 ? shifted : std::nextafter(shifted, excess > 0.0 ? -slope * inf : slope * inf);
  }
}

/// A machine axis that is one state coordinate x(i) with rate x(i_dot), now at machine position
/// `at` (image(x) that position as a (low, high) pair, slope the sign of the mapping): beyond a stop
/// it is put on the stop and its rate into the stop removed. Returns the stop's bit, 0 when inside.
template <typename State, typename Image>
std::uint32_t stop_axis(State& x, int i, int i_dot, double slope, double lo, double hi, double at,
                        const Image& image, std::uint32_t min_bit, std::uint32_t max_bit) {
  if (!(at > hi) && !(at < lo)) return 0;
  settle(x, i, slope, lo, hi, image);
  const double into = at > hi ? slope * x(i_dot) : -slope * x(i_dot);
  if (into > 0.0) x(i_dot) = 0.0;
  return at > hi ? max_bit : min_bit;
}

}  // namespace

template <>
struct PlantModel<Rigid3Params> {
  static Rigid3State derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
    return rigid3_derivative(p, x, u);
  }
  static Rigid3State derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, const LinkTorques& t) {
    return rigid3_derivative(p, x, u, t.relative + t.absolute);
  }
  static double tilt(const Rigid3State&) { return 0.0; }
  static double tilt_rate(const Rigid3State&) { return 0.0; }
  static Vec2 input(const MachineCurrents& u) { return rigid3_input(u); }
  static MachinePosition position(const Rigid3Params&, const MachineGeometry& g, const Rigid3State& x) {
    return machine_from_link(g, x.head<3>());
  }
  /// Rates of machine_from_link: Y1' = Y2' = r_x', X' = -r_y', encoder' = theta'.
  static MachinePosition velocity(const Rigid3Params&, const Rigid3State& x) {
    return MachinePosition{-x(4), x(3), x(3), x(5)};
  }
  static LinkState link(const Rigid3Params&, const Rigid3State& x) { return link_state_of(x); }
  static Rigid3State from_link(const Rigid3Params&, const LinkState& s) { return rigid3_state(s); }
  /// The end stops (plant.h): Y1 = Y2 = r_x + y_centre moves with r_x, X = x_centre - r_y against r_y.
  static std::uint32_t stop(const Rigid3Params& p, const MachineGeometry& g, const MachineTravel& t,
                            Rigid3State& x) {
    const auto y = [&](const Rigid3State& s) { const double v = position(p, g, s).y1; return std::pair{v, v}; };
    const auto x_of = [&](const Rigid3State& s) { const double v = position(p, g, s).x; return std::pair{v, v}; };
    const MachinePosition m = position(p, g, x);
    return stop_axis(x, 0, 3, 1.0, t.y_min, t.y_max, m.y1, y, end_stop::y1_min | end_stop::y2_min,
                     end_stop::y1_max | end_stop::y2_max) |
           stop_axis(x, 1, 4, -1.0, t.x_min, t.x_max, m.x, x_of, end_stop::x_min, end_stop::x_max);
  }
};

template <>
struct PlantModel<Tilt4Params> {
  static Tilt4State derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u) {
    return tilt4_derivative(p, x, u);
  }
  static Tilt4State derivative(const Tilt4Params& p, const Tilt4State& x, const Vec3& u, const LinkTorques& t) {
    return tilt4_derivative(p, x, u, tilt4_link_torques(t));
  }
  static double tilt(const Tilt4State& x) { return x(1); }
  static double tilt_rate(const Tilt4State& x) { return x(5); }
  static Vec3 input(const MachineCurrents& u) { return tilt4_input(u); }
  static MachinePosition position(const Tilt4Params& p, const MachineGeometry& g, const Tilt4State& x) {
    return tilt4_machine_position(p, g, x);
  }
  static MachinePosition velocity(const Tilt4Params& p, const Tilt4State& x) { return tilt4_machine_velocity(p, x); }
  static LinkState link(const Tilt4Params& p, const Tilt4State& x) { return tilt4_link_state(p, x); }
  static Tilt4State from_link(const Tilt4Params& p, const LinkState& s) { return tilt4_state_from_link(p, s); }
  /// The end stops (plant.h): X = x_centre + (x - D) is one coordinate; Y1, Y2 = y_centre + y +- D sin phi
  /// are clamped separately and (y, phi, y', phi') solved back from them.
  static std::uint32_t stop(const Tilt4Params& p, const MachineGeometry& g, const MachineTravel& t,
                            Tilt4State& x) {
    const auto x_of = [&](const Tilt4State& s) { const double v = position(p, g, s).x; return std::pair{v, v}; };
    const MachinePosition m = position(p, g, x);  // Y1, Y2 do not depend on x: still valid after the X stop
    const std::uint32_t x_hit =
        stop_axis(x, 2, 6, 1.0, t.x_min, t.x_max, m.x, x_of, end_stop::x_min, end_stop::x_max);
    const auto bit = [&](double v, std::uint32_t lo_bit, std::uint32_t hi_bit) {
      return v > t.y_max ? hi_bit : (v < t.y_min ? lo_bit : 0u);
    };
    const std::uint32_t hit1 = bit(m.y1, end_stop::y1_min, end_stop::y1_max);
    const std::uint32_t hit2 = bit(m.y2, end_stop::y2_min, end_stop::y2_max);
    if ((hit1 | hit2) == 0) return x_hit;
    // Positions: the sleds on (or inside) their stops; tilt moved by the change of asin, on the
    // branch phi is on (|phi| < pi/2 on the rig, but nothing stops tilt4's beam from turning).
    const double y1 = std::clamp(m.y1, t.y_min, t.y_max);
    const double y2 = std::clamp(m.y2, t.y_min, t.y_max);
    const double turn = std::asin(std::clamp((y1 - y2) / (2.0 * p.D), -1.0, 1.0)) - std::asin(std::sin(x(1)));
    x(1) += std::cos(x(1)) >= 0.0 ? turn : -turn;
    x(0) = 0.5 * (y1 + y2) - g.y_centre;
    const auto sleds = [&](const Tilt4State& s) {
      const MachinePosition q = position(p, g, s);
      return std::pair{std::min(q.y1, q.y2), std::max(q.y1, q.y2)};
    };
    settle(x, 0, 1.0, t.y_min, t.y_max, sleds);
    // Rates: Y1', Y2' = y' +- D cos(phi) phi'; a sled moving into its stop is stopped, the other
    // keeps its rate. dc is rounded as tilt4_machine_velocity rounds it, so the stopped sled's
    // rate is exactly zero.
    const MachinePosition v = velocity(p, x);
    const bool stop1 = (hit1 == end_stop::y1_max && v.y1 > 0.0) || (hit1 == end_stop::y1_min && v.y1 < 0.0);
    const bool stop2 = (hit2 == end_stop::y2_max && v.y2 > 0.0) || (hit2 == end_stop::y2_min && v.y2 < 0.0);
    const double d_cos = p.D * std::cos(x(1));
    if (stop1 && stop2) {
      x(4) = 0.0;
      x(5) = 0.0;
    } else if ((stop1 || stop2) && d_cos != 0.0) {
      x(5) = (stop1 ? -v.y2 : v.y1) / (2.0 * d_cos);
      const double dc = p.D * std::cos(x(1)) * x(5);
      x(4) = stop1 ? -dc : dc;
    }
    return x_hit | hit1 | hit2;
  }
};

namespace {

int checked_substeps(int n) {
  if (n < 1) {
    throw std::invalid_argument("plant: substeps must be >= 1, got " + std::to_string(n));
  }
  return n;
}

const MachineTravel& checked_travel(const MachineTravel& t) {
  if (!(t.x_min < t.x_max) || !(t.y_min < t.y_max)) {
    throw std::invalid_argument("plant: travel needs x_min < x_max and y_min < y_max");
  }
  return t;
}

bool valid_step_input(const MachineCurrents& u, double dt) {
  return std::isfinite(u.i_x) && std::isfinite(u.i_y1) && std::isfinite(u.i_y2) && std::isfinite(dt) && dt > 0.0;
}

}  // namespace

template <typename Params, typename State>
ModelPlant<Params, State>::ModelPlant(const Params& p, const MachineGeometry& g, int substeps,
                                      const MachineTravel& travel)
    : p_(p), g_(g), substeps_(checked_substeps(substeps)), travel_(checked_travel(travel)) {}

template <typename Params, typename State>
PlantStatus ModelPlant<Params, State>::step(const MachineCurrents& u, double dt) {
  return advance([this](const State& x, const auto& v) { return PlantModel<Params>::derivative(p_, x, v); }, u, dt);
}

template <typename Params, typename State>
PlantStatus ModelPlant<Params, State>::step(const MachineCurrents& u, double dt, const LinkTorques& extra) {
  if (!std::isfinite(extra.relative) || !std::isfinite(extra.absolute)) return PlantStatus::bad_input;
  return advance(
      [this, &extra](const State& x, const auto& v) { return PlantModel<Params>::derivative(p_, x, v, extra); }, u,
      dt);
}

template <typename Params, typename State>
template <typename F>
PlantStatus ModelPlant<Params, State>::advance(const F& f, const MachineCurrents& u, double dt) {
  using Model = PlantModel<Params>;
  if (!valid_step_input(u, dt)) {
    return PlantStatus::bad_input;
  }
  std::uint32_t touched = 0;
  const auto stops = [this, &touched](State& x) { touched |= Model::stop(p_, g_, travel_, x); };
  const State next = rk4_steps(f, x_, Model::input(u), dt, substeps_, stops);
  if (!next.allFinite()) {
    return PlantStatus::diverged;
  }
  x_ = next;
  end_stops_ = touched;
  return PlantStatus::ok;
}

template <typename Params, typename State>
MachinePosition ModelPlant<Params, State>::machine_position() const {
  return PlantModel<Params>::position(p_, g_, x_);
}

template <typename Params, typename State>
MachinePosition ModelPlant<Params, State>::machine_velocity() const {
  return PlantModel<Params>::velocity(p_, x_);
}

template <typename Params, typename State>
LinkState ModelPlant<Params, State>::link_state() const {
  return PlantModel<Params>::link(p_, x_);
}

template <typename Params, typename State>
double ModelPlant<Params, State>::beam_tilt() const {
  return PlantModel<Params>::tilt(x_);
}

template <typename Params, typename State>
double ModelPlant<Params, State>::beam_tilt_rate() const {
  return PlantModel<Params>::tilt_rate(x_);
}

template <typename Params, typename State>
void ModelPlant<Params, State>::reset(const LinkState& s) {
  x_ = PlantModel<Params>::from_link(p_, s);
  end_stops_ = 0;
}

template class ModelPlant<Rigid3Params, Rigid3State>;
template class ModelPlant<Tilt4Params, Tilt4State>;

}  // namespace hdrive
