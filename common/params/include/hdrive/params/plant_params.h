// Plant model parameters from YAML (sim/params/*.yaml). Configuration time only: every function
// here may throw ParamsError, whose message names the file, the key and what is wrong.
//
// File layout: a flat map. `model: rigid3` or `model: tilt4`, then exactly the keys of that model,
// named after the report's symbols, in SI units:
//   rigid3 (3.2)/Table 4.1: k_m, m_x, m_y, m_3, I, l, c_s, c_v, varphi
//   tilt4 Appendix B/Table B.2: D, L, m_Y1, m_Y2, m_X, m_p, m_b, I_p, I_b, k_m, c_s, c_v, varphi
// Either model also takes the digital twin's effects (common/twin, twin_effects.h), each an optional
// key (absent: off, the nominal model): friction_{x,y1,y2}_{coulomb,stiction,stribeck_velocity,viscous},
// friction_smoothing, bearing_{sigma0,sigma1,sigma2,coulomb,stiction,stribeck_velocity},
// cogging_{pitch,amplitude,amplitude_2,phase_2}, gravity_{torque,angle},
// mode{1,2}_{frequency,damping,gain_x,gain_y}, encoder_{x,y1,y2,link}, noise_{x,y1,y2,link},
// noise_seed, velocity_cutoff, amplifier_{current_limit,bandwidth}, delay_samples, twin_substeps
// (docs/twin.md; sim/params/rig.yaml sets them all).
// Checks: every model key present, no unknown key, numbers only, finite; masses, inertias, lengths and
// k_m > 0; friction coefficients >= 0; rigid3's M(theta) regular for all theta in [0, 2 pi)
// (sampled every 0.1 degree); tilt4's M(q) well conditioned at the rest point (0, 0, D, 0).
#pragma once

#include <stdexcept>
#include <string>

#include "hdrive/model/rigid3.h"
#include "hdrive/model/tilt4.h"
#include "hdrive/twin/twin_effects.h"

namespace hdrive {

class ParamsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ModelKind { rigid3, tilt4 };

/// The parsed file: which model, and its parameters (the other member keeps its defaults).
struct PlantParams {
  ModelKind model = ModelKind::rigid3;
  Rigid3Params rigid3{};
  Tilt4Params tilt4{};
  twin::TwinEffects effects{};  ///< the twin's effects (all off unless the file sets them)
};

/// Read and validate a parameter file.
[[nodiscard]] PlantParams load_plant_params(const std::string& path);
/// Parse YAML text; `source` names it in error messages.
[[nodiscard]] PlantParams parse_plant_params(const std::string& yaml, const std::string& source);
/// As load_plant_params, requiring the given model.
[[nodiscard]] Rigid3Params load_rigid3_params(const std::string& path);
[[nodiscard]] Tilt4Params load_tilt4_params(const std::string& path);

/// Value checks of the header comment, for parameters built in code; `source` prefixes messages.
void validate(const Rigid3Params& p, const std::string& source);
void validate(const Tilt4Params& p, const std::string& source);
void validate(const twin::TwinEffects& e, const std::string& source);

/// A loadable YAML document (with `model:`) holding exactly these values, for logs.
[[nodiscard]] std::string to_yaml(const Rigid3Params& p);
[[nodiscard]] std::string to_yaml(const Tilt4Params& p);
/// The effect keys that differ from the defaults (empty for the nominal model), to append to to_yaml.
[[nodiscard]] std::string effects_yaml(const twin::TwinEffects& e);

}  // namespace hdrive
