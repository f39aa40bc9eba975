// Fuzz target: transport configuration from the environment and the command line
// (add_transport_flags on a cli::ArgParser, then TransportFlags::resolve: file < environment <
// flags; common/transport transport_config.cpp). Input: one item per line;
// a line "HDRIVE_NAME=VALUE" (NAME one of the variables the parser reads) sets that variable,
// every other line is one argument. HDRIVE_TRANSPORT_CONFIG and --transport-config name the
// scratch file, whose text is everything after a line "---" (a transport: YAML document).
// Documented errors: a refused flag value (the parser's exit code 2) and transport::ConfigError; a
// configuration returned must pass validate().
#include <cstdlib>
#include <iostream>

#include "fuzz_support.h"
#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/transport_config.h"

namespace {

constexpr const char* kVariables[] = {"HDRIVE_DOMAIN", "HDRIVE_PARTITION", "HDRIVE_INTERFACE", "HDRIVE_PEERS",
                                      "HDRIVE_MULTICAST", "HDRIVE_SHM", "HDRIVE_ROUDI_SOCKET", "HDRIVE_DDS",
                                      "HDRIVE_DISCOVERY_SERVER", "HDRIVE_TRANSPORT_CONFIG"};

bool is_variable(const std::string& name) {
  for (const char* v : kVariables) {
    if (name == v) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A refused flag's usage error goes to std::cerr (--help is passed through, not printed): silence it.
  static const bool quiet = [] {
    std::cerr.rdbuf(nullptr);
    return true;
  }();
  (void)quiet;
  for (const char* v : kVariables) unsetenv(v);
  const std::vector<std::string> items = hdrive::fuzz::lines(data, size);
  std::vector<std::string> args;
  std::string file_text;
  bool in_file = false;
  for (const std::string& item : items) {
    if (in_file) {
      file_text += item + "\n";
    } else if (item == "---") {
      in_file = true;
    } else if (const auto eq = item.find('='); eq != std::string::npos && is_variable(item.substr(0, eq))) {
      setenv(item.substr(0, eq).c_str(), item.c_str() + eq + 1, 1);
    } else {
      args.push_back(item);
    }
  }
  const std::string scratch = hdrive::fuzz::write_scratch("transport", ".yaml",
                                                          reinterpret_cast<const std::uint8_t*>(file_text.data()),
                                                          file_text.size());
  // The file is named "@": the fuzzer needs no knowledge of the scratch path.
  for (std::string& a : args) {
    if (a == "@") a = scratch;
  }
  if (const char* v = std::getenv("HDRIVE_TRANSPORT_CONFIG"); v != nullptr && std::string(v) == "@") {
    setenv("HDRIVE_TRANSPORT_CONFIG", scratch.c_str(), 1);
  }
  std::vector<const char*> argv{"hdrive-fuzz"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::vector<std::string> rest;
  hdrive::transport::TransportFlags flags;
  hdrive::cli::ArgParser parser("hdrive-fuzz", "");
  hdrive::transport::add_transport_flags(parser, flags, /*config_file_flag=*/true);
  if (!parser.parse_known(static_cast<int>(argv.size()), argv.data(), &rest).run) return 0;
  hdrive::transport::TransportConfig c;
  try {
    c = flags.resolve();
  } catch (const hdrive::transport::ConfigError&) {
    return 0;
  }
  try {
    hdrive::transport::validate(c, "fuzz");
  } catch (const hdrive::transport::ConfigError& e) {
    hdrive::fuzz::finding(std::string("TransportFlags::resolve returned an invalid configuration: ") + e.what());
  }
  return 0;
}
