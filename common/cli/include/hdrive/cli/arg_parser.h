// A small declarative command-line parser shared by every hdrive binary, so all of them answer
// --help the same way and reject bad input with one clear line and exit code 2.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hdrive::cli {

/// Outcome of parse(): run, or exit with `exit_code` (0 after --help, 2 after a usage error).
struct ParseOutcome {
  bool run = true;
  int exit_code = 0;
};

class ArgParser {
 public:
  ArgParser(std::string program, std::string summary);

  /// --name (no value).
  void flag(const std::string& name, bool* out, const std::string& help);
  /// --name VALUE, stored as text.
  void option(const std::string& name, std::string* out, const std::string& metavar,
              const std::string& help);
  /// --name VALUE, parsed as a finite number; `min`/`max` bound it (inclusive).
  void option(const std::string& name, double* out, const std::string& metavar,
              const std::string& help, std::optional<double> min = {},
              std::optional<double> max = {});
  /// --name VALUE, parsed as an integer in [min, max].
  void option(const std::string& name, int* out, const std::string& metavar,
              const std::string& help, std::optional<int> min = {}, std::optional<int> max = {});
  /// --name VALUE, repeatable: every VALUE appended to *out in command-line order.
  void repeated(const std::string& name, std::vector<std::string>* out, const std::string& metavar,
                const std::string& help);
  /// --name VALUE where VALUE is one of `choices`.
  void choice(const std::string& name, std::string* out, std::vector<std::string> choices,
              const std::string& help);
  /// A positional argument, in declaration order.
  void positional(const std::string& name, std::string* out, const std::string& help,
                  bool required = true);
  /// Every positional argument after the declared ones, in order (at most one such list).
  void remaining(const std::string& name, std::vector<std::string>* out, const std::string& help);
  /// --name VALUE handled by `set`, which stores it and returns "" or says what is wrong with it
  /// (the error then reads "<program>: option '--name': <what>", exit code 2). May repeat.
  void custom(const std::string& name, const std::string& metavar, const std::string& help,
              std::function<std::string(const std::string&)> set);
  /// Options declared after this call are listed under `title` in --help (a group, such as the
  /// transport options every graph program shares).
  void section(const std::string& title);
  /// Free text appended to --help (examples, environment variables).
  void epilog(const std::string& text);

  /// Parses argv[first..argc). Prints help to stdout or an error to stderr.
  [[nodiscard]] ParseOutcome parse(int argc, const char* const* argv, int first = 1);
  /// As parse(), but the arguments this parser does not know (other options, with their values
  /// when separate; positionals; -h and --help) go to *unknown in order, for a later parser:
  /// fuzz targets and programs whose options another function registers on its own parser.
  [[nodiscard]] ParseOutcome parse_known(int argc, const char* const* argv, std::vector<std::string>* unknown,
                                         int first = 1);
  [[nodiscard]] std::string help() const;
  [[nodiscard]] const std::string& program() const { return program_; }

 private:
  struct Option {
    std::string name;
    std::string metavar;  // empty for flags
    std::string help;
    std::function<std::string(const std::string&)> set;  // returns an error text or ""
    bool* flag = nullptr;
    std::string section;  // "" = the main options
  };
  struct Positional {
    std::string name;
    std::string help;
    std::string* out;
    bool required;
  };
  [[nodiscard]] ParseOutcome usage_error(const std::string& message) const;
  [[nodiscard]] const Option* find(const std::string& name) const;
  void add(const std::string& name, const std::string& metavar, const std::string& help,
           std::function<std::string(const std::string&)> set, bool* flag);
  [[nodiscard]] ParseOutcome parse_impl(int argc, const char* const* argv, int first,
                                        std::vector<std::string>* unknown);

  std::string program_;
  std::string summary_;
  std::string epilog_;
  std::string section_;
  std::vector<Option> options_;
  std::vector<Positional> positionals_;
  std::vector<std::string>* remaining_ = nullptr;
  std::string remaining_name_, remaining_help_;
};

}  // namespace hdrive::cli
