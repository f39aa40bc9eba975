// hdrive: the operator and analysis tool. `hdrive help` lists the subcommands.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string_view>

#include "subcommands.h"

namespace {

struct Subcommand {
  const char* name;
  int (*run)(int, const char* const*);
  const char* summary;
};

constexpr Subcommand kSubcommands[] = {
    {"simulate", hdrive::tool::simulate, "the whole closed loop in one process, writing a run log"},
    {"study", hdrive::tool::study, "Appendix A's repeated runs: parallel, seeded, a table of remaining errors"},
    {"analyze", hdrive::tool::analyze, "controllability and tracking-dynamics analyses (JSON)"},
    {"log", hdrive::tool::log, "list, export (CSV, MAT, MCAP), plot, replay a run log; its loop quality (JSON)"},
    {"launch", hdrive::tool::launch, "start the services of a deployment file and supervise them"},
    {"status", hdrive::tool::status, "list the running services and their loop statistics"},
    {"echo", hdrive::tool::echo, "print a topic's samples as text"},
    {"cmd", hdrive::tool::cmd, "send an operator command to the supervisor"},
    {"param", hdrive::tool::param, "list, get and set the services' live parameters; doc: their table"},
    {"events", hdrive::tool::events, "the event and fault codes the services send: number, name, meaning"},
    {"topics", hdrive::tool::topics, "every topic: type, QoS profile, logged or not, who may publish; --doc: fields"},
    {"config-keys", hdrive::tool::config_keys, "the keys of a configuration section (transport, bridge); --doc: its docs table"},
    {"dashboard", hdrive::tool::dashboard, "a web page: live plots, services, events, operator commands"},
    {"demo", hdrive::tool::demo, "the main job: the graph on the simulator runs the periodic experiment"},
    {"security", hdrive::tool::security, "init: the lab's DDS Security CAs, identities and signed documents"},
};

int usage(std::FILE* out) {
  std::fprintf(out, "usage: hdrive SUBCOMMAND [options]   (hdrive SUBCOMMAND --help for its options)\n\n"
                    "hdrive: control stack for the underactuated H-drive.\n\nsubcommands:\n");
  for (const auto& s : kSubcommands) std::fprintf(out, "  %-11s %s\n", s.name, s.summary);
  std::fprintf(out, "  %-11s %s\n", "version", "print the version");
  return out == stdout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  const std::string_view name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") return usage(stdout);
  if (name == "version" || name == "--version") {
    std::printf("hdrive %s\n", HDRIVE_VERSION);
    return 0;
  }
  for (const auto& s : kSubcommands) {
    if (name == s.name) {
      try {
        return s.run(argc - 1, argv + 1);
      } catch (const std::exception& e) {
        std::cerr << "hdrive " << s.name << ": " << e.what() << "\n";
        return 1;
      }
    }
  }
  std::fprintf(stderr, "hdrive: unknown subcommand '%s'\n", argv[1]);
  return usage(stderr);
}
