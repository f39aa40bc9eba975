// hdrive simulate: the closed loop in one process, as fast as the CPU allows.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/log/log_writer.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/run_log.h"
#include "hdrive/sim/run_summary.h"
#include "subcommands.h"

namespace hdrive::tool {
namespace {

std::string command_line(int argc, const char* const* argv) {
  std::string s = "hdrive";
  for (int i = 0; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

}  // namespace

int simulate(int argc, const char* const* argv) {
  std::string experiment, controller = "vimfc", plant = "rigid3", params, out = "run.db", handover = "off";
  double duration = 0.0, rate = 2000.0, current_limit = 0.0, theta_d_deg = 0.0;
  double alpha = ChainedFormConfig{}.alpha;
  int substeps = 1;
  bool overwrite = false, quiet = false, no_switch_off = false;
  cli::ArgParser p("hdrive simulate",
                   "Runs the report's experiment through the whole closed loop (supervisor, servo, plant)\n"
                   "in one process and writes the run log (SQLite, docs/log-format.md).");
  p.choice("experiment", &experiment, {"periodic", "constant", "stabilise", "stabilise-mirrored"},
           "chapter 4 experiment, or Appendix A's from Figure A.2 (a) / (b) (default periodic; stabilise for chained)");
  p.choice("controller", &controller, {sim::kControllerNames.begin(), sim::kControllerNames.end()},
           "ideal: IO-law currents straight into the plant; vimfc: through the servo loops (default); "
           "chained: Appendix A's chained-form stabilisation, currents straight to the 5 A amplifiers");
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
  p.flag("overwrite", &overwrite, "replace an existing log file");
  p.flag("quiet", &quiet, "no progress lines");
  p.epilog("Example: hdrive simulate --experiment periodic --controller ideal --out /tmp/ideal.db");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;

  sim::SimulationConfig c;
  c.controller = *sim::controller_by_name(controller);  // the parser allowed only known names
  if (experiment.empty()) experiment = c.controller == sim::ControllerKind::chained ? "stabilise" : "periodic";
  c.experiment = experiment;
  c.chained.target = Vec3{0.0, 0.0, theta_d_deg * std::numbers::pi / 180.0};
  c.chained.alpha = alpha;
  c.chained.switch_off = !no_switch_off;
  c.chained.handover = handover == "hold" ? ChainedHandover::hold : ChainedHandover::amplifiers_off;
  c.plant = plant == "tilt4" ? sim::PlantKind::tilt4 : sim::PlantKind::rigid3;
  c.duration = duration;
  c.rate = rate;
  c.substeps = substeps;
  c.current_limit = current_limit;
  std::string params_yaml;
  if (!params.empty()) {
    const PlantParams loaded = load_plant_params(params);
    const bool tilt = loaded.model == ModelKind::tilt4;
    if (tilt != (c.plant == sim::PlantKind::tilt4)) {
      std::cerr << "hdrive simulate: " << params << " holds a " << (tilt ? "tilt4" : "rigid3")
                << " parameter set but --plant is " << plant << "\n";
      return 2;
    }
    c.rigid3 = loaded.rigid3;
    c.tilt4 = loaded.tilt4;
    c.twin = loaded.effects;
  }
  params_yaml = (c.plant == sim::PlantKind::tilt4 ? to_yaml(c.tilt4) : to_yaml(c.rigid3)) + effects_yaml(c.twin);

  if (overwrite) std::filesystem::remove(out);
  sim::ClosedLoop loop(c);
  {
    log::LogWriter writer(out);
    writer.set_meta("command_line", command_line(argc, argv));
    writer.set_meta("plant_params", params_yaml);
    writer.set_meta("controller_params", to_yaml(c.controller_model));
    writer.set_meta("experiment", experiment);
    writer.set_meta("controller", controller);
    if (c.controller == sim::ControllerKind::chained) {
      char eps[32];  // the time-varying term's period: hdrive log spectrum marks 1/eps and harmonics
      std::snprintf(eps, sizeof eps, "%.17g", c.chained.gains.eps);
      writer.set_meta("chained_eps", eps);
    }
    writer.set_meta("rate_hz", std::to_string(rate));
    sim::RunLog runlog(writer);
    sim::SampleRecord record;
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_progress = wall0;
    while (loop.step(record)) {
      runlog.write(record);
      const auto now = std::chrono::steady_clock::now();
      if (!quiet && now - last_progress > std::chrono::seconds(2)) {
        std::fprintf(stderr, "hdrive simulate: t = %.2f of %.2f s\n", record.measured.t, loop.duration());
        last_progress = now;
      }
    }
    writer.close();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::printf("hdrive simulate: %s, %s controller, %s plant, %.0f Hz: %.2f s simulated in %.2f s wall\n",
                experiment.c_str(), controller.c_str(), plant.c_str(), rate, loop.duration(), wall);
    if (loop.supervisor().state() == signals::SupervisorState::fault) {
      std::printf("supervisor fault: %s\n", loop.supervisor().fault_reason().c_str());
    }
  }
  const log::LogReader reader(out);
  std::printf("%s", sim::format_summary(sim::summarize(reader)).c_str());
  std::printf("log: %s\n", out.c_str());
  return 0;
}

}  // namespace hdrive::tool
