// YAML <-> Rigid3Params / Tilt4Params (plant_params.h). One field table per model drives
// parsing, validation and to_yaml, so the three cannot drift apart.
#include "hdrive/params/plant_params.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <type_traits>

namespace hdrive {

namespace {

enum class Bound { positive, non_negative, any };

template <typename P>
struct Field {
  const char* key;
  double& (*ref)(P&);
  Bound bound;
  const char* doc;  ///< unit and meaning, written as the YAML comment
};

using R = Rigid3Params;
using T = Tilt4Params;
using E = twin::TwinEffects;

const std::array<Field<R>, 9> kRigid3Fields{{
    {"k_m", [](R& p) -> double& { return p.k_m; }, Bound::positive, "[N/A] motor constant"},
    {"m_x", [](R& p) -> double& { return p.m_x; }, Bound::positive, "[kg] mass along r_x per unit i_Y (3.3)"},
    {"m_y", [](R& p) -> double& { return p.m_y; }, Bound::positive, "[kg] mass along r_y, m_X + m_3 (3.3)"},
    {"m_3", [](R& p) -> double& { return p.m_3; }, Bound::positive, "[kg] link mass"},
    {"I", [](R& p) -> double& { return p.I; }, Bound::positive, "[kg m^2] link inertia in (3.2)"},
    {"l", [](R& p) -> double& { return p.l; }, Bound::positive, "[m] pivot to link centre of mass"},
    {"c_s", [](R& p) -> double& { return p.friction.c_s; }, Bound::non_negative, "[N m] Coulomb friction level"},
    {"c_v", [](R& p) -> double& { return p.friction.c_v; }, Bound::non_negative, "[N m s/rad] viscous friction"},
    {"varphi", [](R& p) -> double& { return p.friction.varphi; }, Bound::non_negative, "[s/rad] arctan sharpness"},
}};

const std::array<Field<T>, 13> kTilt4Fields{{
    {"D", [](T& p) -> double& { return p.D; }, Bound::positive, "[m] half the distance between the Y motors"},
    {"L", [](T& p) -> double& { return p.L; }, Bound::positive, "[m] pivot to link centre of mass"},
    {"m_Y1", [](T& p) -> double& { return p.m_Y1; }, Bound::positive, "[kg] Y1 motor mass"},
    {"m_Y2", [](T& p) -> double& { return p.m_Y2; }, Bound::positive, "[kg] Y2 motor mass"},
    {"m_X", [](T& p) -> double& { return p.m_X; }, Bound::positive, "[kg] X motor mass"},
    {"m_p", [](T& p) -> double& { return p.m_p; }, Bound::positive, "[kg] link mass"},
    {"m_b", [](T& p) -> double& { return p.m_b; }, Bound::positive, "[kg] X beam mass"},
    {"I_p", [](T& p) -> double& { return p.I_p; }, Bound::positive, "[kg m^2] link inertia about its centre of mass"},
    {"I_b", [](T& p) -> double& { return p.I_b; }, Bound::positive, "[kg m^2] beam inertia about its centre"},
    {"k_m", [](T& p) -> double& { return p.k_m; }, Bound::positive, "[N/A] motor constant"},
    {"c_s", [](T& p) -> double& { return p.friction.c_s; }, Bound::non_negative, "[N m] Coulomb friction level"},
    {"c_v", [](T& p) -> double& { return p.friction.c_v; }, Bound::non_negative, "[N m s/rad] viscous friction"},
    {"varphi", [](T& p) -> double& { return p.friction.varphi; }, Bound::non_negative, "[s/rad] arctan sharpness"},
}};

// Optional tilt4 keys, absent = 0 (Appendix B's free tilt); written by to_yaml only when set.
const std::array<Field<T>, 2> kTilt4OptionalFields{{
    {"joint_stiffness", [](T& p) -> double& { return p.joint_stiffness; }, Bound::non_negative, "[N m/rad] beam joints' tilt stiffness k_phi"},
    {"joint_damping", [](T& p) -> double& { return p.joint_damping; }, Bound::non_negative, "[N m s/rad] beam joints' tilt damping d_phi"},
}};

// The twin's effects (twin_effects.h): optional keys of either model, absent = the default (off).
const std::array<Field<E>, 44> kEffectFields{{
    {"friction_x_coulomb", [](E& e) -> double& { return e.friction[0].coulomb; }, Bound::non_negative, "[N] X guide: Coulomb level F_c"},
    {"friction_x_stiction", [](E& e) -> double& { return e.friction[0].stiction; }, Bound::non_negative, "[N] X guide: level F_s at rest (Stribeck)"},
    {"friction_x_stribeck_velocity", [](E& e) -> double& { return e.friction[0].stribeck_velocity; }, Bound::non_negative, "[m/s] X guide: Stribeck velocity v_s"},
    {"friction_x_viscous", [](E& e) -> double& { return e.friction[0].viscous; }, Bound::non_negative, "[N s/m] X guide: viscous F_v"},
    {"friction_y1_coulomb", [](E& e) -> double& { return e.friction[1].coulomb; }, Bound::non_negative, "[N] Y1 guide: Coulomb level F_c"},
    {"friction_y1_stiction", [](E& e) -> double& { return e.friction[1].stiction; }, Bound::non_negative, "[N] Y1 guide: level F_s at rest (Stribeck)"},
    {"friction_y1_stribeck_velocity", [](E& e) -> double& { return e.friction[1].stribeck_velocity; }, Bound::non_negative, "[m/s] Y1 guide: Stribeck velocity v_s"},
    {"friction_y1_viscous", [](E& e) -> double& { return e.friction[1].viscous; }, Bound::non_negative, "[N s/m] Y1 guide: viscous F_v"},
    {"friction_y2_coulomb", [](E& e) -> double& { return e.friction[2].coulomb; }, Bound::non_negative, "[N] Y2 guide: Coulomb level F_c"},
    {"friction_y2_stiction", [](E& e) -> double& { return e.friction[2].stiction; }, Bound::non_negative, "[N] Y2 guide: level F_s at rest (Stribeck)"},
    {"friction_y2_stribeck_velocity", [](E& e) -> double& { return e.friction[2].stribeck_velocity; }, Bound::non_negative, "[m/s] Y2 guide: Stribeck velocity v_s"},
    {"friction_y2_viscous", [](E& e) -> double& { return e.friction[2].viscous; }, Bound::non_negative, "[N s/m] Y2 guide: viscous F_v"},
    {"friction_smoothing", [](E& e) -> double& { return e.friction_smoothing; }, Bound::positive, "[m/s] v_eps of the axis friction's tanh sign"},
    {"bearing_sigma0", [](E& e) -> double& { return e.bearing.sigma0; }, Bound::non_negative, "link bearing LuGre: [N m/rad] bristle stiffness"},
    {"bearing_sigma1", [](E& e) -> double& { return e.bearing.sigma1; }, Bound::non_negative, "link bearing LuGre: [N m s/rad] bristle damping"},
    {"bearing_sigma2", [](E& e) -> double& { return e.bearing.sigma2; }, Bound::non_negative, "link bearing LuGre: [N m s/rad] viscous"},
    {"bearing_coulomb", [](E& e) -> double& { return e.bearing.coulomb; }, Bound::non_negative, "link bearing LuGre: [N m] Coulomb level F_c"},
    {"bearing_stiction", [](E& e) -> double& { return e.bearing.stiction; }, Bound::non_negative, "link bearing LuGre: [N m] static level F_s"},
    {"bearing_stribeck_velocity", [](E& e) -> double& { return e.bearing.stribeck_velocity; }, Bound::non_negative, "link bearing LuGre: [rad/s] Stribeck velocity v_s"},
    {"cogging_pitch", [](E& e) -> double& { return e.cogging.pitch; }, Bound::non_negative, "[m] cogging period (magnet pitch)"},
    {"cogging_amplitude", [](E& e) -> double& { return e.cogging.amplitude; }, Bound::non_negative, "[N] cogging fundamental"},
    {"cogging_amplitude_2", [](E& e) -> double& { return e.cogging.amplitude_2; }, Bound::non_negative, "[N] cogging second harmonic"},
    {"cogging_phase_2", [](E& e) -> double& { return e.cogging.phase_2; }, Bound::any, "[rad] phase of the second harmonic"},
    {"gravity_torque", [](E& e) -> double& { return e.gravity.torque; }, Bound::non_negative, "[N m] link gravity T_g = m3 l g sin(alpha)"},
    {"gravity_angle", [](E& e) -> double& { return e.gravity.angle; }, Bound::any, "[rad] preferred (downhill) link angle psi"},
    {"mode1_frequency", [](E& e) -> double& { return e.modes[0].frequency; }, Bound::non_negative, "[Hz] flexible mode 1"},
    {"mode1_damping", [](E& e) -> double& { return e.modes[0].damping; }, Bound::non_negative, "[-] mode 1 damping ratio"},
    {"mode1_gain_x", [](E& e) -> double& { return e.modes[0].gain_x; }, Bound::non_negative, "[1/kg] mode 1 on X (1/modal mass)"},
    {"mode1_gain_y", [](E& e) -> double& { return e.modes[0].gain_y; }, Bound::non_negative, "[1/kg] mode 1 on Y1, Y2"},
    {"mode2_frequency", [](E& e) -> double& { return e.modes[1].frequency; }, Bound::non_negative, "[Hz] flexible mode 2"},
    {"mode2_damping", [](E& e) -> double& { return e.modes[1].damping; }, Bound::non_negative, "[-] mode 2 damping ratio"},
    {"mode2_gain_x", [](E& e) -> double& { return e.modes[1].gain_x; }, Bound::non_negative, "[1/kg] mode 2 on X (1/modal mass)"},
    {"mode2_gain_y", [](E& e) -> double& { return e.modes[1].gain_y; }, Bound::non_negative, "[1/kg] mode 2 on Y1, Y2"},
    {"encoder_x", [](E& e) -> double& { return e.sensors.resolution[0]; }, Bound::non_negative, "[m] x encoder resolution (one count)"},
    {"encoder_y1", [](E& e) -> double& { return e.sensors.resolution[1]; }, Bound::non_negative, "[m] y1 encoder resolution (one count)"},
    {"encoder_y2", [](E& e) -> double& { return e.sensors.resolution[2]; }, Bound::non_negative, "[m] y2 encoder resolution (one count)"},
    {"encoder_link", [](E& e) -> double& { return e.sensors.resolution[3]; }, Bound::non_negative, "[rad] link encoder resolution (one count)"},
    {"noise_x", [](E& e) -> double& { return e.sensors.noise[0]; }, Bound::non_negative, "[m] x measurement noise (standard deviation)"},
    {"noise_y1", [](E& e) -> double& { return e.sensors.noise[1]; }, Bound::non_negative, "[m] y1 measurement noise (standard deviation)"},
    {"noise_y2", [](E& e) -> double& { return e.sensors.noise[2]; }, Bound::non_negative, "[m] y2 measurement noise (standard deviation)"},
    {"noise_link", [](E& e) -> double& { return e.sensors.noise[3]; }, Bound::non_negative, "[rad] link measurement noise (standard deviation)"},
    {"velocity_cutoff", [](E& e) -> double& { return e.sensors.velocity_cutoff; }, Bound::non_negative, "[Hz] measured rates from positions through this low-pass (the bridge's)"},
    {"amplifier_current_limit", [](E& e) -> double& { return e.amplifier.current_limit; }, Bound::non_negative, "[A] amplifier saturation"},
    {"amplifier_bandwidth", [](E& e) -> double& { return e.amplifier.bandwidth; }, Bound::non_negative, "[Hz] amplifier current-loop bandwidth"},
}};

/// The effects' integer keys: (key, min, max, doc).
struct IntField {
  const char* key;
  long long min;
  long long max;
  const char* doc;
};
const std::array<IntField, 3> kEffectInts{{
    {"noise_seed", 0, 9007199254740992LL, "[-] seed of the measurement noise"},
    {"delay_samples", 0, twin::AmplifierParams::kMaxDelay, "[samples] computation delay before a command is applied"},
    {"twin_substeps", 1, 1000, "[-] sub-steps per period for the twin's effects"},
}};
const char* model_name(ModelKind m) { return m == ModelKind::rigid3 ? "rigid3" : "tilt4"; }

/// Shortest text that reads back as exactly v.
std::string number(double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

[[noreturn]] void fail(const std::string& source, const std::string& what) { throw ParamsError(source + ": " + what); }

template <typename P, std::size_t N>
void check_bounds(const std::array<Field<P>, N>& fields, P p, const std::string& source) {
  for (const Field<P>& f : fields) {
    const double v = f.ref(p);
    const std::string where = std::string("key '") + f.key + "': ";
    if (!std::isfinite(v)) {
      fail(source, where + "must be finite, got " + number(v));
    }
    if (f.bound == Bound::positive && !(v > 0.0)) {
      fail(source, where + "must be > 0, got " + number(v));
    }
    if (f.bound == Bound::non_negative && v < 0.0) {
      fail(source, where + "must be >= 0, got " + number(v));
    }
  }
}

template <typename P, std::size_t N>
P parse_fields(const std::array<Field<P>, N>& fields, const YAML::Node& root, const char* model,
               const std::string& source) {
  std::set<std::string> known{"model"};
  for (const Field<P>& f : fields) {
    known.insert(f.key);
  }
  for (const Field<E>& f : kEffectFields) known.insert(f.key);
  for (const IntField& f : kEffectInts) known.insert(f.key);
  if constexpr (std::is_same_v<P, T>) {
    for (const Field<T>& f : kTilt4OptionalFields) known.insert(f.key);
  }
  for (const auto& kv : root) {
    // A list or map as a key would escape as YAML::BadConversion, without the file's name.
    if (!kv.first.IsScalar()) fail(source, "a key is not a name (a list or map) for model " + std::string(model));
    const std::string key = kv.first.as<std::string>();
    if (known.count(key) == 0) {
      fail(source, "unknown key '" + key + "' for model " + model);
    }
  }
  P p{};
  for (const Field<P>& f : fields) {
    const YAML::Node node = root[f.key];
    if (!node) {
      fail(source, std::string("missing key '") + f.key + "' (model " + model + ")");
    }
    if (!node.IsScalar()) {
      fail(source, std::string("key '") + f.key + "': expected a number, got a " + (node.IsSequence() ? "list" : "map"));
    }
    try {
      f.ref(p) = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(source, std::string("key '") + f.key + "': expected a number, got '" + node.Scalar() + "'");
    }
  }
  return p;
}

/// The optional effect keys present in root (the others keep their defaults).
/// The optional keys present in root, into p.
template <typename P, std::size_t N>
void parse_optional(const std::array<Field<P>, N>& fields, const YAML::Node& root, P& p, const std::string& source) {
  for (const Field<P>& f : fields) {
    const YAML::Node node = root[f.key];
    if (!node) continue;
    if (!node.IsScalar()) fail(source, std::string("key '") + f.key + "': expected a number");
    try {
      f.ref(p) = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(source, std::string("key '") + f.key + "': expected a number, got '" + node.Scalar() + "'");
    }
  }
}

E parse_effects(const YAML::Node& root, const std::string& source) {
  E e{};
  parse_optional(kEffectFields, root, e, source);
  for (const IntField& f : kEffectInts) {
    const YAML::Node node = root[f.key];
    if (!node) continue;
    long long v = 0;
    try {
      if (!node.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
      v = node.as<long long>();
    } catch (const YAML::Exception&) {
      fail(source, std::string("key '") + f.key + "': expected an integer");
    }
    if (v < f.min || v > f.max) {
      fail(source, std::string("key '") + f.key + "': must be in " + std::to_string(f.min) + ".." + std::to_string(f.max));
    }
    const std::string key = f.key;
    if (key == "noise_seed") e.sensors.seed = static_cast<std::uint64_t>(v);
    if (key == "delay_samples") e.amplifier.delay_samples = static_cast<int>(v);
    if (key == "twin_substeps") e.substeps = static_cast<int>(v);
  }
  return e;
}

template <typename P, std::size_t N>
std::string emit(const std::array<Field<P>, N>& fields, P p, const char* model) {
  std::ostringstream out;
  out << "model: " << model << "\n";
  for (const Field<P>& f : fields) {
    out << f.key << ": " << number(f.ref(p)) << "  # " << f.doc << "\n";
  }
  return out.str();
}

}  // namespace

void validate(const twin::TwinEffects& e, const std::string& source) {
  check_bounds(kEffectFields, e, source);
  if (const std::string why = twin::effects_error(e); !why.empty()) fail(source, why);
}

std::string effects_yaml(const twin::TwinEffects& e) {
  std::ostringstream out;
  E defaults{};
  E copy = e;
  for (const Field<E>& f : kEffectFields) {
    if (f.ref(copy) != f.ref(defaults)) out << f.key << ": " << number(f.ref(copy)) << "  # " << f.doc << "\n";
  }
  const long long ints[3] = {static_cast<long long>(e.sensors.seed), e.amplifier.delay_samples, e.substeps};
  const long long int_defaults[3] = {static_cast<long long>(defaults.sensors.seed), defaults.amplifier.delay_samples,
                                     defaults.substeps};
  for (std::size_t i = 0; i < kEffectInts.size(); ++i) {
    if (ints[i] != int_defaults[i]) out << kEffectInts[i].key << ": " << ints[i] << "  # " << kEffectInts[i].doc << "\n";
  }
  return out.str();
}

void validate(const Rigid3Params& p, const std::string& source) {
  check_bounds(kRigid3Fields, p, source);
  // det M(theta) = m_x m_y I - (m_3 l)^2 (m_x cos^2 + m_y sin^2 / 2); must stay clear of zero.
  constexpr int kSamples = 3600;
  const double scale = p.m_x * p.m_y * p.I;
  for (int k = 0; k < kSamples; ++k) {
    const double theta = 2.0 * std::numbers::pi * k / kSamples;
    const double det = rigid3_mass_matrix(p, theta).determinant();
    if (!(det > 1e-9 * scale)) {
      fail(source, "rigid3 mass matrix M(theta) of (3.2) is singular at theta = " + number(theta) +
                       " rad (det = " + number(det) + "): need m_x m_y I > (m_3 l)^2 max(m_x, m_y/2)");
    }
  }
}

void validate(const Tilt4Params& p, const std::string& source) {
  check_bounds(kTilt4Fields, p, source);
  check_bounds(kTilt4OptionalFields, p, source);
  const Vec4 rest{0.0, 0.0, p.D, 0.0};
  const Eigen::SelfAdjointEigenSolver<Mat4> eig(tilt4_mass_matrix(p, rest), Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0);
  const double hi = eig.eigenvalues()(3);
  if (!(lo > 1e-12 * hi)) {
    fail(source, "tilt4 mass matrix M(q) of (B.5) is singular or ill-conditioned at the rest point (0, 0, D, 0): "
                 "eigenvalues " + number(lo) + " .. " + number(hi));
  }
}

PlantParams parse_plant_params(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    fail(source, std::string("YAML parse error: ") + e.what());
  }
  if (!root.IsMap()) {
    fail(source, "expected a map of parameters");
  }
  const YAML::Node model = root["model"];
  if (!model) {
    fail(source, "missing key 'model' (rigid3 or tilt4)");
  }
  const std::string name = model.IsScalar() ? model.Scalar() : std::string("<not a scalar>");
  PlantParams out;
  if (name == "rigid3") {
    out.model = ModelKind::rigid3;
    out.rigid3 = parse_fields(kRigid3Fields, root, "rigid3", source);
    validate(out.rigid3, source);
    out.effects = parse_effects(root, source);
    validate(out.effects, source);
  } else if (name == "tilt4") {
    out.model = ModelKind::tilt4;
    out.tilt4 = parse_fields(kTilt4Fields, root, "tilt4", source);
    parse_optional(kTilt4OptionalFields, root, out.tilt4, source);
    validate(out.tilt4, source);
    out.effects = parse_effects(root, source);
    validate(out.effects, source);
  } else {
    fail(source, "key 'model': must be rigid3 or tilt4, got '" + name + "'");
  }
  return out;
}

PlantParams load_plant_params(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    fail(path, "cannot open parameter file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_plant_params(text.str(), path);
}

namespace {
PlantParams load_expecting(const std::string& path, ModelKind want) {
  PlantParams p = load_plant_params(path);
  if (p.model != want) {
    fail(path, std::string("key 'model': expected ") + model_name(want) + ", got " + model_name(p.model));
  }
  return p;
}
}  // namespace

Rigid3Params load_rigid3_params(const std::string& path) { return load_expecting(path, ModelKind::rigid3).rigid3; }
Tilt4Params load_tilt4_params(const std::string& path) { return load_expecting(path, ModelKind::tilt4).tilt4; }

std::string to_yaml(const Rigid3Params& p) { return emit(kRigid3Fields, p, "rigid3"); }
std::string to_yaml(const Tilt4Params& p) {
  std::string yaml = emit(kTilt4Fields, p, "tilt4");
  T copy = p;
  for (const Field<T>& f : kTilt4OptionalFields) {
    if (f.ref(copy) != 0.0) yaml += std::string(f.key) + ": " + number(f.ref(copy)) + "  # " + f.doc + "\n";
  }
  return yaml;
}

}  // namespace hdrive
