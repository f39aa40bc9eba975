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

namespace hdrive {

namespace {

enum class Bound { positive, non_negative };

template <typename P>
struct Field {
  const char* key;
  double& (*ref)(P&);
  Bound bound;
  const char* doc;  ///< unit and meaning, written as the YAML comment
};

using R = Rigid3Params;
using T = Tilt4Params;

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
  } else if (name == "tilt4") {
    out.model = ModelKind::tilt4;
    out.tilt4 = parse_fields(kTilt4Fields, root, "tilt4", source);
    validate(out.tilt4, source);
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
std::string to_yaml(const Tilt4Params& p) { return emit(kTilt4Fields, p, "tilt4"); }

}  // namespace hdrive
