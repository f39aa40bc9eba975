// hdrive param list|get|set SERVICE ...: the services' live parameters over DDS
// (hdrive/parameter_request -> hdrive/parameter_answer, docs/parameters.md); hdrive param doc:
// the parameter page, generated from the declaration tables the code uses.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/tuning/docs.h"
#include "hdrive/tuning/params.h"
#include "param_client.h"
#include "subcommands.h"
#include "tool_transport.h"

namespace hdrive::tool {
namespace {

using namespace std::chrono;

void print_answer(const signals::ParameterAnswer& a, bool long_form) {
  const std::string service(a.service.view()), name(a.name.view()), unit(a.unit.view());
  if (long_form) {
    std::printf("%-22s %-24s %-8s [%s, %s] default %s, %s: %s\n", name.c_str(), tuning::format_value(a.value).c_str(),
                unit.c_str(), tuning::format_value(a.min).c_str(), tuning::format_value(a.max).c_str(),
                tuning::format_value(a.default_value).c_str(), a.live ? "live" : "idle-only",
                std::string(a.detail.view()).c_str());
    return;
  }
  std::printf("%s.%s = %s %s", service.c_str(), name.c_str(), tuning::format_value(a.value).c_str(), unit.c_str());
  if (a.sample > 0 && a.in_force) std::printf("  (in force from sample %llu)", static_cast<unsigned long long>(a.sample));
  std::printf("\n");
}

int doc(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "hdrive param doc: takes no arguments (write it with > docs/parameters.md)\n");
    return 2;
  }
  std::fputs(tuning::parameters_markdown().c_str(), stdout);
  return 0;
}

}  // namespace

int param(int argc, const char* const* argv) {
  transport::TransportFlags flags;
  std::string action, service, at_sample_text = "0";
  std::vector<std::string> args;
  bool wait = false;
  double timeout = 5.0;
  cli::ArgParser p("hdrive param",
                   "The services' live parameters (docs/parameters.md):\n"
                   "  list SERVICE                       every parameter, value in force, unit, bounds, default, meaning\n"
                   "  get SERVICE NAME [NAME ...]        values in force\n"
                   "  set SERVICE NAME VALUE [NAME VALUE ...]   one request: validated together, applied together at\n"
                   "                                     one cycle boundary, or refused whole (the rule is printed)\n"
                   "  doc                                the parameter page (docs/parameters.md) from the tables\n"
                   "SERVICE: supervisor | servo | telemetry.\n"
                   "Exit code 0 when answered (set: validated; with --wait: in force), 1 when refused or\n"
                   "unanswered within the timeout, 2 for bad usage.");
  p.positional("ACTION", &action, "list | get | set | doc");
  p.positional("SERVICE", &service, "supervisor | servo | telemetry", false);
  p.remaining("ARG", &args, "get: parameter names; set: NAME VALUE pairs");
  p.flag("wait", &wait, "set: return once the values are in force (after the cycle boundary that applied them)");
  p.option("at-sample", &at_sample_text, "K",
           "set: apply before the measured sample with seq K (lockstep and scripted runs; refused as too_late "
           "once K was served); default: the next cycle boundary");
  p.option("timeout", &timeout, "S", "how long to wait for the service and its answer (default 5 s)", 0.1, 600.0);
  p.epilog("Example: hdrive param set servo crossover_hz 40 phase_margin_deg 45 --wait");
  add_tool_transport(p, flags);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const auto tc = tool_transport(p, flags);
  if (!tc) return 2;
  if (action == "doc") return doc(service.empty() ? args : std::vector<std::string>{service});
  if (action != "list" && action != "get" && action != "set") {
    std::fprintf(stderr, "hdrive param: unknown action '%s' (list, get, set, doc)\n", action.c_str());
    return 2;
  }
  const tuning::ServiceTable* table = tuning::table_for(service);
  if (table == nullptr) {
    std::fprintf(stderr, "hdrive param: unknown service '%s' (supervisor, servo, telemetry)\n", service.c_str());
    return 2;
  }
  if (at_sample_text.empty() || at_sample_text.find_first_not_of("0123456789") != std::string::npos) {
    std::fprintf(stderr, "hdrive param: --at-sample '%s' is not a whole number\n", at_sample_text.c_str());
    return 2;
  }
  ParamCall call;
  call.service = service;
  call.at_sample = std::strtoull(at_sample_text.c_str(), nullptr, 10);
  call.wait = wait;
  if (action == "list") {
    call.op = signals::ParameterOp::list;
    if (!args.empty()) {
      std::fprintf(stderr, "hdrive param list: takes only SERVICE\n");
      return 2;
    }
  } else if (action == "get") {
    call.op = signals::ParameterOp::get;
    if (args.empty()) {
      std::fprintf(stderr, "hdrive param get: name at least one parameter (or use list)\n");
      return 2;
    }
    call.names = args;
  } else {
    call.op = signals::ParameterOp::set;
    if (args.empty() || args.size() % 2 != 0 || args.size() / 2 > 8) {
      std::fprintf(stderr, "hdrive param set: give 1 to 8 NAME VALUE pairs\n");
      return 2;
    }
    for (std::size_t i = 0; i < args.size(); i += 2) {
      char* end = nullptr;
      const double v = std::strtod(args[i + 1].c_str(), &end);
      if (args[i + 1].empty() || end != args[i + 1].c_str() + args[i + 1].size()) {
        std::fprintf(stderr, "hdrive param set: %s: '%s' is not a number (wrong_type)\n", args[i].c_str(),
                     args[i + 1].c_str());
        return 2;
      }
      call.names.push_back(args[i]);
      call.values.push_back(v);
    }
  }

  transport::Participant participant(*tc);
  ParamClient client(participant, "hdrive param (pid " + std::to_string(getpid()) + ")");
  if (signals::ParameterRequest req; const auto why = client.build(call, req)) {
    std::fprintf(stderr, "hdrive param: %s\n", why->c_str());
    return 2;
  }
  const ParamOutcome r = client.call(call, duration_cast<milliseconds>(duration<double>(timeout)));
  switch (r.status) {
    case ParamOutcome::Status::answered: break;
    case ParamOutcome::Status::refused: std::fprintf(stderr, "%s\n", r.error.c_str()); return 1;
    case ParamOutcome::Status::no_service:
      std::fprintf(stderr, "hdrive param: on domain %u %s\n", tc->domain, r.error.c_str());
      return 1;
    case ParamOutcome::Status::bad_request: std::fprintf(stderr, "hdrive param: %s\n", r.error.c_str()); return 2;
    case ParamOutcome::Status::unanswered: std::fprintf(stderr, "hdrive param: %s\n", r.error.c_str()); return 1;
  }
  if (call.op == signals::ParameterOp::set && !wait) std::printf("validated; applied at the next cycle boundary:\n");
  for (const auto& a : r.answers) print_answer(a, call.op == signals::ParameterOp::list);
  return 0;
}

}  // namespace hdrive::tool
