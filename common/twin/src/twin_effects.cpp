#include "hdrive/twin/twin_effects.h"

namespace hdrive::twin {

namespace {

std::string stribeck_error(const char* what, double coulomb, double stiction, double stribeck_velocity) {
  if (stiction < coulomb) return std::string(what) + ": stiction must be >= the Coulomb level";
  if (stiction > coulomb && !(stribeck_velocity > 0.0)) {
    return std::string(what) + ": stiction above the Coulomb level needs a Stribeck velocity > 0";
  }
  return {};
}

}  // namespace

std::string effects_error(const TwinEffects& e) {
  const char* axes[3] = {"friction_x", "friction_y1", "friction_y2"};
  for (int i = 0; i < 3; ++i) {
    const AxisFriction& f = e.friction[static_cast<std::size_t>(i)];
    if (auto s = stribeck_error(axes[i], f.coulomb, f.stiction, f.stribeck_velocity); !s.empty()) return s;
  }
  if (e.any_axis_friction() && !(e.friction_smoothing > 0.0)) return "friction_smoothing must be > 0";
  const LuGreParams& b = e.bearing;
  const bool bearing_set = b.sigma1 > 0.0 || b.sigma2 > 0.0 || b.coulomb > 0.0 || b.stiction > 0.0;
  if (bearing_set && !b.active()) return "bearing: sigma0 must be > 0 (the LuGre model is off when it is 0)";
  if (b.active()) {
    if (!(b.coulomb > 0.0)) return "bearing: the Coulomb level must be > 0 (g(v) > 0 in the LuGre model)";
    if (auto s = stribeck_error("bearing", b.coulomb, b.stiction, b.stribeck_velocity); !s.empty()) return s;
  }
  if (e.cogging.active() && !(e.cogging.pitch > 0.0)) return "cogging: the pitch must be > 0";
  for (const FlexibleMode& m : e.modes) {
    if (!m.active()) continue;
    if (!(m.frequency > 0.0)) return "mode: frequency must be > 0";
    if (!(m.damping > 0.0 && m.damping < 1.0)) return "mode: damping must be in (0, 1)";
  }
  if (e.amplifier.delay_samples < 0 || e.amplifier.delay_samples > AmplifierParams::kMaxDelay) {
    return "delay_samples must be in 0.." + std::to_string(AmplifierParams::kMaxDelay);
  }
  if (e.substeps < 1 || e.substeps > 1000) return "substeps must be in 1..1000";
  return {};
}

}  // namespace hdrive::twin
