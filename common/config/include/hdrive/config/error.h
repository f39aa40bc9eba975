// The one configuration error of hdrive: which file (or "environment", "command line"), which key
// (dotted path), what is wrong, and the line when known. what() reads
//   <file>: <key>: <problem> (line N); <hint>
// (the bridge's files quote the key: "<file>: key '<key>': ..."; docs/bridge.md).
#pragma once

#include <stdexcept>
#include <string>

namespace hdrive::config {

/// How what() writes the key: `transport.domain` or `key 'bridge.period'`.
enum class KeyForm : bool { plain, quoted };

class Error : public std::runtime_error {
 public:
  /// line: 1-based, 0 = unknown (not printed); hint: appended after "; " (e.g. "did you mean 'x'?").
  Error(std::string file, std::string key, std::string problem, int line = 0, std::string hint = {},
        KeyForm form = KeyForm::plain);
  /// A message already formatted (errors about a whole file or several keys).
  explicit Error(const std::string& message);

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& source() const noexcept { return file_; }
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }
  [[nodiscard]] int line() const noexcept { return line_; }

 private:
  std::string file_, key_, problem_;
  int line_ = 0;
};

}  // namespace hdrive::config
