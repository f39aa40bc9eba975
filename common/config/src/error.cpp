#include "hdrive/config/error.h"

namespace hdrive::config {
namespace {

std::string format(const std::string& file, const std::string& key, const std::string& problem, int line,
                   const std::string& hint, KeyForm form) {
  std::string m = file + ": ";
  if (!key.empty()) m += (form == KeyForm::quoted ? "key '" + key + "'" : key) + ": ";
  m += problem;
  if (line > 0) m += " (line " + std::to_string(line) + ")";
  if (!hint.empty()) m += "; " + hint;
  return m;
}

}  // namespace

Error::Error(std::string file, std::string key, std::string problem, int line, std::string hint, KeyForm form)
    : std::runtime_error(format(file, key, problem, line, hint, form)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)),
      line_(line) {}

Error::Error(const std::string& message) : std::runtime_error(message), problem_(message) {}

}  // namespace hdrive::config
