// hdrive simulate: the closed loop in one process, as fast as the CPU allows.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/nodes/simulation_config.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/logged_run.h"
#include "hdrive/sim/run_summary.h"
#include "hdrive/tuning/params.h"
#include "subcommands.h"

namespace hdrive::tool {

std::string command_line(int argc, const char* const* argv) {
  std::string s = "hdrive";
  for (int i = 0; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= list.size() && !list.empty()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) items.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

int simulate(int argc, const char* const* argv) {
  std::string experiment, controller = "vimfc", plant = "rigid3", params, out = "run.db", handover = "off";
  std::string compensation = "off";
  double duration = 0.0, rate = 2000.0, current_limit = 0.0, theta_d_deg = 0.0, feed_forward_scale = 1.0;
  double alpha = ChainedFormConfig{}.alpha;
  std::string log_tables;
  std::vector<std::string> set_at;
  int substeps = 1, log_every = 1;
  bool overwrite = false, quiet = false, no_switch_off = false;
  cli::ArgParser p("hdrive simulate",
                   "Runs the report's experiment through the whole closed loop (supervisor, servo, plant)\n"
                   "in one process and writes the run log (SQLite, docs/log-format.md).");
  p.choice("experiment", &experiment, {"periodic", "constant", "stabilise", "stabilise-mirrored"},
           "chapter 4 experiment, or Appendix A's from Figure A.2 (a) / (b) (default periodic; stabilise for chained)");
  std::string controller_config;
  p.option("controller", &controller, "NAME",
           "ideal: IO-law currents straight into the plant; vimfc: through the servo loops (default); "
           "chained: Appendix A's chained-form stabilisation, currents straight to the 5 A amplifiers; "
           "tilt-vimfc: the tilt-aware IO law (Appendix B's model, phi regulated to 0) through the servo loops; "
           "tilt-direct: the tilt-aware law driving the amplifiers directly (no servo loops; the servo's 5 A "
           "clamp and refusals kept); plugin:NAME: the controller plugin libhdrive_controller_NAME.so, run as vimfc "
           "(searched in HDRIVE_CONTROLLER_PATH, then <hdrive's directory>/../lib/hdrive/controllers; docs/controllers.md)");
  p.option("controller-config", &controller_config, "YAML",
           "plugin:NAME: the plugin's configuration, YAML text (e.g. '{k0: 80, k1: 1600}'; default none)");
  p.option("feed-forward-scale", &feed_forward_scale, "X",
           "servo.feed_forward_scale: share of the IO-law current feed-forward the servo loops add (default 1; 0: loops alone)",
           0.0, 1.0);
  p.choice("compensation", &compensation, {"off", "friction", "friction+cogging"},
           "supervisor.compensation: axis friction (and cogging) feed-forward at the reference, from the twin's "
           "models in --params (default off)");
  p.option("theta-d", &theta_d_deg, "DEG", "chained: reference link angle (default 0)", -55.0, 55.0);
  p.option("alpha", &alpha, "X", "chained: switch-off threshold (A.1) on every state error, SI units (default 0.005)", 1e-6, 1.0);
  p.choice("handover", &handover, {"off", "hold"}, "chained: after the switch-off amplifiers off (default, the report) or hold the position");
  p.flag("no-switch-off", &no_switch_off, "chained: never switch off (the report's A.5)");
  p.choice("plant", &plant, {"rigid3", "tilt4"}, "plant model (default rigid3)");
  p.option("duration", &duration, "S", "simulated seconds (default: the experiment's length)", 0.0, 86400.0);
  p.option("rate", &rate, "HZ", "control rate (default 2000)", 1.0, 100000.0);
  p.option("substeps", &substeps, "N", "RK4 sub-steps per period (default 1)", 1, 1000);
  p.option("current-limit", &current_limit, "A", "amplifier limit (default: servo's 5 A for vimfc, none for ideal)", 0.0, 1000.0);
  p.option("params", &params, "FILE", "plant parameter file (default: built-in Table 4.1 / Table B.2; sim/params/rig.yaml: the digital twin)");
  p.option("out", &out, "FILE", "run log to write (default run.db)");
  p.option("log-tables", &log_tables, "LIST",
           "reduced log: only these comma-separated tables (of measured_state, servo_setpoint, "
           "supervisor_telemetry, servo_telemetry, current_command, plant_truth); no summary");
  p.option("log-every", &log_every, "N", "reduced log: only samples with seq % N == 0, and the last (default 1)", 1, 1000000);
  p.repeated("set-at", &set_at, "K:SERVICE.NAME=VALUE",
             "change a parameter before sample K (repeatable; several at one K and service: one request, "
             "all or nothing; docs/parameters.md). Logged in the parameter_change table");
  p.flag("overwrite", &overwrite, "replace an existing log file");
  p.flag("quiet", &quiet, "no progress lines");
  p.epilog("Example: hdrive simulate --experiment periodic --controller ideal --out /tmp/ideal.db\n"
           "         hdrive simulate --plant tilt4 --params sim/params/rig.yaml --controller tilt-direct --compensation friction\n"
           "         hdrive simulate --set-at 4000:servo.crossover_hz=40 --set-at 4000:servo.phase_margin_deg=45");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;

  nodes::SimulationConfig c;
  const auto choice = nodes::controller_choice(controller);
  if (!choice) {
    std::cerr << "hdrive simulate: --controller " << controller << ": unknown controller (known: " << nodes::controller_choices() << ")\n";
    return 2;
  }
  if (!controller_config.empty() && choice->kind != nodes::ControllerKind::plugin) {
    std::cerr << "hdrive simulate: --controller-config configures a controller plugin (--controller plugin:NAME)\n";
    return 2;
  }
  c.controller = choice->kind;
  c.controller_plugin = choice->plugin;
  c.controller_config = controller_config;
  if (experiment.empty()) experiment = c.controller == nodes::ControllerKind::chained ? "stabilise" : "periodic";
  c.experiment = experiment;
  c.chained.target = Vec3{0.0, 0.0, theta_d_deg * std::numbers::pi / 180.0};
  c.chained.alpha = alpha;
  c.chained.switch_off = !no_switch_off;
  c.chained.handover = handover == "hold" ? ChainedHandover::hold : ChainedHandover::amplifiers_off;
  c.plant = plant == "tilt4" ? nodes::PlantKind::tilt4 : nodes::PlantKind::rigid3;
  c.duration = duration;
  c.rate = rate;
  c.substeps = substeps;
  c.current_limit = current_limit;
  c.feed_forward_scale = feed_forward_scale;
  c.compensation = compensation == "friction"           ? CompensationMode::friction
                   : compensation == "friction+cogging" ? CompensationMode::friction_and_cogging
                                                        : CompensationMode::off;
  for (const std::string& text : set_at) {
    try {
      c.schedule.push_back(tuning::parse_scheduled_set(text));
    } catch (const std::invalid_argument& e) {
      std::cerr << "hdrive simulate: --set-at " << e.what() << "\n";
      return 2;
    }
  }
  if (const auto r = nodes::configured_refusal(c)) {  // the options through the rules a live set obeys
    std::cerr << "hdrive simulate: " << r->service << ": " << r->message << "\n";
    return 2;
  }
  try {  // a controller plugin loaded and configured before anything runs, as the supervisor will
    (void)nodes::load_controller_plugin(nodes::supervisor_node_config(c));
  } catch (const ControllerLoadError& e) {
    std::cerr << "hdrive simulate: " << e.what() << "\n";
    return 2;
  }
  try {  // validated before anything runs: a refused change is a usage error
    nodes::validate_schedule(c);
  } catch (const std::invalid_argument& e) {
    std::cerr << "hdrive simulate: --set-at " << e.what() << "\n";
    return 2;
  }
  std::string params_yaml;
  if (!params.empty()) {
    const PlantParams loaded = load_plant_params(params);
    const bool tilt = loaded.model == ModelKind::tilt4;
    if (tilt != (c.plant == nodes::PlantKind::tilt4)) {
      std::cerr << "hdrive simulate: " << params << " holds a " << (tilt ? "tilt4" : "rigid3")
                << " parameter set but --plant is " << plant << "\n";
      return 2;
    }
    c.rigid3 = loaded.rigid3;
    c.tilt4 = loaded.tilt4;
    c.twin = loaded.effects;
  }
  if (c.compensation != CompensationMode::off && !nodes::supervisor_node_config(c).compensation_model.any(c.compensation)) {
    std::cerr << "hdrive simulate: --compensation " << compensation << ": the plant parameters"
              << (params.empty() ? " (built-in)" : " of " + params) << " have no axis friction or cogging to compensate\n";
    return 2;
  }
  params_yaml = (c.plant == nodes::PlantKind::tilt4 ? to_yaml(c.tilt4) : to_yaml(c.rigid3)) + effects_yaml(c.twin);

  sim::LoggedRunOptions run;
  run.overwrite = overwrite;
  run.progress = !quiet;
  run.log.tables = split_list(log_tables);
  run.log.every = static_cast<std::uint64_t>(log_every);
  run.meta = {{"command_line", command_line(argc, argv)},
              {"plant_params", params_yaml},
              {"controller_params", to_yaml(c.controller_model)},
              {"experiment", experiment},
              {"controller", controller},
              {"rate_hz", std::to_string(rate)}};
  if (c.controller == nodes::ControllerKind::chained) {
    char eps[32];  // the time-varying term's period: hdrive log spectrum marks 1/eps and harmonics
    std::snprintf(eps, sizeof eps, "%.17g", c.chained.gains.eps);
    run.meta.emplace_back("chained_eps", eps);
  }
  // Non-default feed-forward and compensation are named; a default run's _meta stays as it was.
  if (feed_forward_scale != 1.0) run.meta.emplace_back("feed_forward_scale", tuning::format_value(feed_forward_scale));
  if (c.compensation != CompensationMode::off) run.meta.emplace_back("compensation", compensation);
  // Only a reduced log says so: a full log's _meta stays as it was.
  if (!controller_config.empty()) run.meta.emplace_back("controller_config", controller_config);
  if (!log_tables.empty()) run.meta.emplace_back("log_tables", log_tables);
  if (log_every > 1) run.meta.emplace_back("log_every", std::to_string(log_every));
  const sim::LoggedRun r = sim::run_logged(c, out, run);
  std::printf("hdrive simulate: %s, %s controller, %s plant, %.0f Hz: %.2f s simulated in %.3f s wall\n",
              experiment.c_str(), controller.c_str(), plant.c_str(), rate, r.simulated, r.wall);
  if (r.fault) std::printf("supervisor fault: %s\n", r.fault_reason.c_str());
  if (!log_tables.empty() || log_every > 1) {  // the summary needs three full tables
    std::printf("log: %s (reduced)\n", out.c_str());
    return 0;
  }
  const log::LogReader reader(out);
  std::printf("%s", sim::format_summary(sim::summarize(reader)).c_str());
  std::printf("log: %s\n", out.c_str());
  return 0;
}

}  // namespace hdrive::tool
