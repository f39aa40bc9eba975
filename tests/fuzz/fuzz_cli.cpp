// Fuzz target: the shared command-line parser (common/cli) with an option set like the tools'
// (flags, text, bounded numbers, choices, positionals). Input: one argument per line.
// Usage errors and --help are the documented outcomes; the parser must not throw.
#include <iostream>

#include "fuzz_support.h"
#include "hdrive/cli/arg_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Help and usage errors go to std::cout/std::cerr: silence them (a stream without a buffer
  // drops the output).
  static const bool quiet = [] {
    std::cout.rdbuf(nullptr);
    std::cerr.rdbuf(nullptr);
    return true;
  }();
  (void)quiet;
  const std::vector<std::string> args = hdrive::fuzz::lines(data, size);
  std::vector<const char*> argv{"hdrive-fuzz"};
  for (const auto& a : args) argv.push_back(a.c_str());

  bool verbose = false;
  std::string out = "default";
  double rate = 1000.0;
  int count = 3;
  std::string mode = "auto";
  std::string file, extra;
  hdrive::cli::ArgParser p("hdrive-fuzz", "fuzzed parser");
  p.flag("verbose", &verbose, "more output");
  p.option("out", &out, "FILE", "output file");
  p.option("rate", &rate, "HZ", "rate", 0.1, 10000.0);
  p.option("count", &count, "N", "count", 1, 100);
  p.choice("mode", &mode, {"on", "off", "auto"}, "mode");
  p.positional("FILE", &file, "input");
  p.positional("EXTRA", &extra, "optional", false);
  p.epilog("environment: none");
  const hdrive::cli::ParseOutcome r = p.parse(static_cast<int>(argv.size()), argv.data());
  // Documented outcomes: run (exit 0), --help (exit 0) or a usage error (exit 2).
  if (r.run && r.exit_code != 0) hdrive::fuzz::finding("run with a nonzero exit code");
  if (!r.run && r.exit_code != 0 && r.exit_code != 2) hdrive::fuzz::finding("exit code not 0 or 2");
  if (r.run) {
    if (!(rate >= 0.1 && rate <= 10000.0)) hdrive::fuzz::finding("rate outside its bounds");
    if (count < 1 || count > 100) hdrive::fuzz::finding("count outside its bounds");
    if (mode != "on" && mode != "off" && mode != "auto") hdrive::fuzz::finding("mode not one of its choices");
  }
  return 0;
}
