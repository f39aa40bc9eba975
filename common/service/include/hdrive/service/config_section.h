// Typed, schema-checked reading of one YAML mapping (a service's section of the deployment file).
// Every read names its key, so errors say "<file>: services.servo.current_limit: must be > 0 (line 12)";
// finish() rejects keys nobody read (typos), so a misspelt key never silently falls back to a default.
#pragma once

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hdrive/config/error.h"

namespace hdrive::service {

/// A configuration error naming the file and key: hdrive's one configuration error
/// (config::Error; a subclass so that code telling deployment errors apart still can).
class ConfigError : public config::Error {
 public:
  using config::Error::Error;
};

class ConfigSection {
 public:
  /// `node` may be null (absent section: every read returns its default).
  ConfigSection(YAML::Node node, std::string source, std::string path);

  [[nodiscard]] double number(const std::string& key, double fallback, std::optional<double> min = {},
                              std::optional<double> max = {});
  [[nodiscard]] int integer(const std::string& key, int fallback, std::optional<int> min = {},
                            std::optional<int> max = {});
  [[nodiscard]] bool boolean(const std::string& key, bool fallback);
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback);
  /// The value as YAML text, whatever it holds (a text value as it is, a mapping or list emitted
  /// again): configuration handed on to another reader (a controller plugin's).
  [[nodiscard]] std::string yaml_text(const std::string& key, const std::string& fallback);
  [[nodiscard]] std::string choice(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& choices);
  [[nodiscard]] std::vector<int> integers(const std::string& key);
  /// A list of strings (absent: empty).
  [[nodiscard]] std::vector<std::string> texts(const std::string& key);
  [[nodiscard]] bool has(const std::string& key) const;
  /// A nested mapping (may be absent).
  [[nodiscard]] ConfigSection section(const std::string& key);
  /// The keys of this mapping, in file order.
  [[nodiscard]] std::vector<std::string> keys() const;
  /// Throws ConfigError for a key present but never read, with "did you mean" the read key nearest it.
  void finish() const;

  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& key, const std::string& problem, const std::string& hint = {}) const;

 private:
  /// The value of key, or nullopt when absent (or explicitly null).
  [[nodiscard]] std::optional<YAML::Node> get(const std::string& key);

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> read_;
};

/// Loads a YAML file; a missing or unparsable file is a ConfigError naming it.
[[nodiscard]] YAML::Node load_yaml_file(const std::string& path);

}  // namespace hdrive::service
