// vimfc_example: a controller plugin (docs/controllers.md). The report's VIMFC law, written out:
//   nu = r_ref'' - k0 (r_m' - r_ref') - k1 (r_m - r_ref)     (3.11) on the virtual model r_m
//   (i_Y, i_X) = IO law at the measured link state expected at the set-point's sample
//   set-points = the virtual model in machine coordinates; then the model advances holding nu.
// Set-point lead 1 (two hops per cycle, docs/control.md). With the same gains it computes what
// hdrive's built-in vimfc computes, bit for bit (tests/sim/test_controller_plugin.cpp).
//
// Configuration (YAML, every key optional): {k0: 100, k1: 2500} [1/s, 1/s^2], Table 4.1's. Its
// tunables k0, k1 are live: hdrive param set supervisor controller.k0 80 (docs/controllers.md).
#include <array>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "hdrive/control/controller_plugin.h"
#include "hdrive/control/high_level_controller.h"  // next_sample_link_state
#include "hdrive/control/io_linearizing_law.h"
#include "hdrive/control/outer_loop.h"
#include "hdrive/control/virtual_model.h"

namespace {

using namespace hdrive;

constexpr std::array<ControllerTunable, 2> kTunables{{
    {"k0", "1/s", 1.0, 1000.0, 100.0},
    {"k1", "1/s^2", 1.0, 250000.0, 2500.0},
}};

class VimfcExample final : public Controller {
 public:
  VimfcExample(const ControllerContext& context, double k0, double k1) : context_(context), gains_(k0, k1) {}

  const char* name() const noexcept override { return "vimfc_example"; }
  std::uint64_t setpoint_lead() const noexcept override { return 1; }

  Vec2 start(const ControllerInput& in) noexcept override {
    if (!in.measured.allFinite() || !all_finite(in.reference)) return Vec2::Zero();
    model_.seed(in.measured.head<2>(), in.measured.segment<2>(3));
    const Vec2 nu = outer_loop_acceleration(gains_, model_.position(), model_.velocity(), in.reference);
    model_.advance(nu, context_.sample_period);  // on to the sample after the start
    return nu;
  }

  ControllerOutput step(const ControllerInput& in) noexcept override {
    ControllerOutput out;
    out.model_position = model_.position();
    if (!in.measured.allFinite() || !all_finite(in.reference)) {
      out.status = ControlStatus::invalid_input;
      return out;
    }
    // The link state expected at the set-point's sample, one period after the measured one.
    const Rigid3State x = next_sample_link_state(in.measured, context_.sample_period);
    const Vec2 nu = outer_loop_acceleration(gains_, model_.position(), model_.velocity(), in.reference);
    out.acceleration = nu;
    out.feed_forward = machine_currents(io_linearizing_currents(context_.model, x, nu));
    const Vec2 p = model_.position();
    const Vec2 v = model_.velocity();
    out.setpoints.position = machine_from_link(context_.geometry, Vec3{p(0), p(1), x(2)});
    out.setpoints.velocity = machine_rate_from_link(Vec3{v(0), v(1), x(5)});
    model_.advance(nu, context_.sample_period);
    return out;
  }

  std::span<const ControllerTunable> tunables() const noexcept override { return kTunables; }

  bool set(std::string_view name, double value) noexcept override {
    const ControllerTunable* t = find_tunable(kTunables, name);
    if (t == nullptr || !(value >= t->min && value <= t->max)) return false;
    // Within the bounds both gains stay positive: the constructor does not throw.
    gains_ = name == "k0" ? OuterLoopGains(value, gains_.k1()) : OuterLoopGains(gains_.k0(), value);
    return true;
  }

  double get(std::string_view name) const noexcept override {
    if (name == "k0") return gains_.k0();
    if (name == "k1") return gains_.k1();
    return Controller::get(name);
  }

 private:
  ControllerContext context_;
  OuterLoopGains gains_;
  VirtualModel model_;
};

/// A gain from the configuration, within its declared bounds.
double gain(const YAML::Node& config, const ControllerTunable& t) {
  if (!config || !config[t.name]) return t.default_value;
  const double v = config[t.name].as<double>();
  if (!(v >= t.min && v <= t.max)) {
    char bounds[64];
    std::snprintf(bounds, sizeof bounds, " outside [%g, %g] ", t.min, t.max);
    throw std::invalid_argument(std::string("vimfc_example: ") + t.name + " = " + config[t.name].as<std::string>() +
                                bounds + t.unit);
  }
  return v;
}

std::unique_ptr<Controller> make(const ControllerContext& context, std::string_view config) {
  YAML::Node node;
  if (!config.empty()) node = YAML::Load(std::string(config));
  if (node && !node.IsNull() && !node.IsMap()) throw std::invalid_argument("vimfc_example: the configuration is not a mapping");
  if (node && node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (find_tunable(kTunables, key) == nullptr) throw std::invalid_argument("vimfc_example: unknown key '" + key + "' (known: k0, k1)");
    }
  }
  return std::make_unique<VimfcExample>(context, gain(node, kTunables[0]), gain(node, kTunables[1]));
}

}  // namespace

HDRIVE_CONTROLLER_PLUGIN(make)
