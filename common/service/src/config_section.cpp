#include "hdrive/service/config_section.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "hdrive/config/reader.h"

namespace hdrive::service {

ConfigSection::ConfigSection(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) fail("", "must be a mapping of key: value");
}

void ConfigSection::fail(const std::string& key, const std::string& problem, const std::string& hint) const {
  YAML::Node at = node_;
  if (!key.empty() && has(key)) {
    const YAML::Node& map = node_;
    at = map[key];
  }
  const int line = at && at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
  throw ConfigError(source_, path_ + (key.empty() || path_.empty() ? "" : ".") + key, problem, line, hint);
}

std::optional<YAML::Node> ConfigSection::get(const std::string& key) {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  const YAML::Node& map = node_;  // const access: a missing key must not be inserted
  YAML::Node n = map[key];
  if (n.IsNull()) return std::nullopt;
  return n;
}

bool ConfigSection::has(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return false;
  const YAML::Node& map = node_;
  return static_cast<bool>(map[key]);
}

double ConfigSection::number(const std::string& key, double fallback, std::optional<double> min,
                             std::optional<double> max) {
  const auto got = get(key);
  if (!got) return fallback;
  const YAML::Node& n = *got;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail(key, "must be a number");
  if (!std::isfinite(v)) fail(key, "must be a finite number");
  if (min && v < *min) fail(key, "must be >= " + std::to_string(*min) + ", got " + n.Scalar());
  if (max && v > *max) fail(key, "must be <= " + std::to_string(*max) + ", got " + n.Scalar());
  return v;
}

int ConfigSection::integer(const std::string& key, int fallback, std::optional<int> min, std::optional<int> max) {
  const auto got = get(key);
  if (!got) return fallback;
  const YAML::Node& n = *got;
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) fail(key, "must be an integer");
  if (min && v < *min) fail(key, "must be >= " + std::to_string(*min) + ", got " + n.Scalar());
  if (max && v > *max) fail(key, "must be <= " + std::to_string(*max) + ", got " + n.Scalar());
  return v;
}

bool ConfigSection::boolean(const std::string& key, bool fallback) {
  const auto got = get(key);
  if (!got) return fallback;
  const YAML::Node& n = *got;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, "must be true or false");
  return v;
}

std::string ConfigSection::text(const std::string& key, const std::string& fallback) {
  const auto got = get(key);
  if (!got) return fallback;
  if (!got->IsScalar()) fail(key, "must be a text value");
  return got->Scalar();
}

std::string ConfigSection::yaml_text(const std::string& key, const std::string& fallback) {
  const auto got = get(key);
  if (!got) return fallback;
  if (got->IsScalar()) return got->Scalar();
  YAML::Emitter out;
  out << *got;
  return out.c_str();
}

std::string ConfigSection::choice(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& choices) {
  const std::string v = text(key, fallback);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "'" + v + "' is not one of " + list);
}

std::vector<int> ConfigSection::integers(const std::string& key) {
  const auto got = get(key);
  std::vector<int> out;
  if (!got) return out;
  const YAML::Node& n = *got;
  if (!n.IsSequence()) fail(key, "must be a list of integers, e.g. [0, 1]");
  for (const auto& item : n) {
    int v = 0;
    if (!item.IsScalar() || !YAML::convert<int>::decode(item, v)) fail(key, "must be a list of integers");
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> ConfigSection::texts(const std::string& key) {
  const auto got = get(key);
  std::vector<std::string> out;
  if (!got) return out;
  if (!got->IsSequence()) fail(key, "must be a list of strings");
  for (const auto& item : *got) {
    if (!item.IsScalar()) fail(key, "must be a list of strings");
    out.push_back(item.Scalar());
  }
  return out;
}

ConfigSection ConfigSection::section(const std::string& key) {
  const auto got = get(key);
  return ConfigSection(got ? *got : YAML::Node(YAML::NodeType::Undefined), source_,
                       path_.empty() ? key : path_ + "." + key);
}

std::vector<std::string> ConfigSection::keys() const {
  std::vector<std::string> out;
  if (!node_ || !node_.IsMap()) return out;
  for (const auto& kv : node_) {
    // A list or map as a key would escape as YAML::BadConversion, without the file's name.
    if (!kv.first.IsScalar()) fail("", "has a key that is not a name (a list or map)");
    out.push_back(kv.first.as<std::string>());
  }
  return out;
}

void ConfigSection::finish() const {
  for (const auto& k : keys()) {
    if (read_.count(k)) continue;
    const auto near = config::near_miss(k, std::vector<std::string>(read_.begin(), read_.end()));
    fail(k, "unknown key (check its spelling against docs/deployment.md)", near ? "did you mean '" + *near + "'?" : "");
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  std::error_code ec;  // the throwing overloads escape with filesystem_error (e.g. a name too long)
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": no such file");
  // yaml-cpp leaks its buffer when reading a directory fails (found by tests/fuzz).
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, not a file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  } catch (const std::ios_base::failure&) {
    // libstdc++ opens a directory, then throws this on the first read.
    throw ConfigError(path + ": cannot read file (a directory?)");
  }
}

}  // namespace hdrive::service
