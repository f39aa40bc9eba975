#include "hdrive/cli/arg_parser.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>
#include <utility>

namespace hdrive::cli {
namespace {

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += sep;
    out += item;
  }
  return out;
}

template <typename T>
std::string parse_number(const std::string& text, T* out, std::optional<T> min, std::optional<T> max) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return "'" + text + "' is not a number";
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) return "'" + text + "' is not a finite number";
  }
  std::ostringstream bound;
  if (min && value < *min) {
    bound << "must be >= " << *min << ", got " << text;
    return bound.str();
  }
  if (max && value > *max) {
    bound << "must be <= " << *max << ", got " << text;
    return bound.str();
  }
  *out = value;
  return "";
}

}  // namespace

ArgParser::ArgParser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void ArgParser::flag(const std::string& name, bool* out, const std::string& help) {
  add(name, "", help, nullptr, out);
}

void ArgParser::option(const std::string& name, std::string* out, const std::string& metavar,
                       const std::string& help) {
  add(name, metavar, help,
                      [out](const std::string& v) {
                        *out = v;
                        return std::string();
                      },
                      nullptr);
}

void ArgParser::repeated(const std::string& name, std::vector<std::string>* out, const std::string& metavar,
                         const std::string& help) {
  add(name, metavar, help,
                      [out](const std::string& v) {
                        out->push_back(v);
                        return std::string();
                      },
                      nullptr);
}

void ArgParser::option(const std::string& name, double* out, const std::string& metavar,
                       const std::string& help, std::optional<double> min,
                       std::optional<double> max) {
  add(name, metavar, help,
                      [=](const std::string& v) { return parse_number(v, out, min, max); },
                      nullptr);
}

void ArgParser::option(const std::string& name, int* out, const std::string& metavar,
                       const std::string& help, std::optional<int> min, std::optional<int> max) {
  add(name, metavar, help,
                      [=](const std::string& v) { return parse_number(v, out, min, max); },
                      nullptr);
}

void ArgParser::choice(const std::string& name, std::string* out, std::vector<std::string> choices,
                       const std::string& help) {
  const std::string metavar = join(choices, "|");
  add(name, metavar, help,
                      [out, choices](const std::string& v) {
                        for (const auto& c : choices) {
                          if (c == v) {
                            *out = v;
                            return std::string();
                          }
                        }
                        return "'" + v + "' is not one of " + join(choices, ", ");
                      },
                      nullptr);
}

void ArgParser::custom(const std::string& name, const std::string& metavar, const std::string& help,
                       std::function<std::string(const std::string&)> set) {
  add(name, metavar, help, std::move(set), nullptr);
}

void ArgParser::section(const std::string& title) { section_ = title; }

void ArgParser::add(const std::string& name, const std::string& metavar, const std::string& help,
                    std::function<std::string(const std::string&)> set, bool* flag) {
  options_.push_back({name, metavar, help, std::move(set), flag, section_});
}

void ArgParser::positional(const std::string& name, std::string* out, const std::string& help,
                           bool required) {
  positionals_.push_back({name, help, out, required});
}

void ArgParser::epilog(const std::string& text) { epilog_ = text; }

const ArgParser::Option* ArgParser::find(const std::string& name) const {
  for (const auto& o : options_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

ParseOutcome ArgParser::usage_error(const std::string& message) const {
  std::cerr << program_ << ": " << message << " (try '" << program_ << " --help')\n";
  return {false, 2};
}

void ArgParser::remaining(const std::string& name, std::vector<std::string>* out, const std::string& help) {
  remaining_ = out;
  remaining_name_ = name;
  remaining_help_ = help;
}

ParseOutcome ArgParser::parse(int argc, const char* const* argv, int first) {
  return parse_impl(argc, argv, first, nullptr);
}

ParseOutcome ArgParser::parse_known(int argc, const char* const* argv, std::vector<std::string>* unknown, int first) {
  return parse_impl(argc, argv, first, unknown);
}

ParseOutcome ArgParser::parse_impl(int argc, const char* const* argv, int first, std::vector<std::string>* unknown) {
  std::size_t next_positional = 0;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    const bool is_option = arg.size() > 2 && arg.rfind("--", 0) == 0;
    if (unknown != nullptr && (arg == "-h" || arg == "--help" || (is_option && find(arg.substr(2, arg.find('=') - 2)) == nullptr))) {
      unknown->push_back(arg);
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      std::cout << help();
      return {false, 0};
    }
    if (is_option) {
      std::string value;
      bool has_value = false;
      if (const auto eq = arg.find('='); eq != std::string::npos) {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        has_value = true;
      }
      const Option* opt = find(arg.substr(2));
      if (opt == nullptr) return usage_error("unknown option '" + arg + "'");
      if (opt->flag != nullptr) {
        if (has_value) return usage_error("option '" + arg + "' takes no value");
        *opt->flag = true;
        continue;
      }
      if (!has_value) {
        if (i + 1 >= argc) return usage_error("option '" + arg + "' needs a value " + opt->metavar);
        value = argv[++i];
      }
      if (const std::string err = opt->set(value); !err.empty()) {
        return usage_error("option '" + arg + "': " + err);
      }
      continue;
    }
    if (unknown != nullptr && next_positional >= positionals_.size() && remaining_ == nullptr) {
      unknown->push_back(arg);
      continue;
    }
    if (next_positional >= positionals_.size() && remaining_ != nullptr) {
      remaining_->push_back(arg);
      continue;
    }
    if (next_positional >= positionals_.size()) return usage_error("unexpected argument '" + arg + "'");
    *positionals_[next_positional++].out = arg;
  }
  for (std::size_t k = next_positional; k < positionals_.size(); ++k) {
    if (positionals_[k].required) return usage_error("missing argument " + positionals_[k].name);
  }
  return {true, 0};
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: " << program_;
  for (const auto& p : positionals_) out << (p.required ? " " + p.name : " [" + p.name + "]");
  if (remaining_ != nullptr) out << " [" << remaining_name_ << " ...]";
  if (!options_.empty()) out << " [options]";
  out << "\n\n" << summary_ << "\n";
  if (!positionals_.empty() || remaining_ != nullptr) {
    out << "\narguments:\n";
    for (const auto& p : positionals_) out << "  " << p.name << "\n      " << p.help << "\n";
    if (remaining_ != nullptr) out << "  " << remaining_name_ << " ...\n      " << remaining_help_ << "\n";
  }
  out << "\noptions:\n  -h, --help\n      show this help and exit\n";
  // The main options first, then each section in the order of its first option.
  std::vector<std::string> sections{""};
  for (const auto& o : options_) {
    if (std::find(sections.begin(), sections.end(), o.section) == sections.end()) sections.push_back(o.section);
  }
  for (const auto& section : sections) {
    if (!section.empty()) out << "\n" << section << ":\n";
    for (const auto& o : options_) {
      if (o.section != section) continue;
      out << "  --" << o.name << (o.metavar.empty() ? "" : " " + o.metavar) << "\n      " << o.help << "\n";
    }
  }
  if (!epilog_.empty()) out << "\n" << epilog_ << "\n";
  return out.str();
}

}  // namespace hdrive::cli
