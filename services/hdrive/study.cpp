// hdrive study: Appendix A's repeated experiments (Tables A.2-A.9) from seeded perturbed runs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/params/plant_params.h"
#include "hdrive/sim/study.h"
#include "subcommands.h"

namespace hdrive::tool {
namespace {

/// "m_3=0.05,c_v=0.2" -> {(m_3, 0.05), (c_v, 0.2)}; throws std::invalid_argument naming a bad item.
std::vector<std::pair<std::string, double>> parse_param_sigmas(const std::string& list) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& item : split_list(list)) {
    const auto eq = item.find('=');
    double value = 0.0;
    std::size_t used = 0;
    try {
      if (eq != std::string::npos) value = std::stod(item.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (eq == std::string::npos || eq == 0 || used == 0 || used != item.size() - eq - 1 || !(value >= 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument("--perturb-params: '" + item + "' is not NAME=RELATIVE_STD (e.g. m_3=0.05)");
    }
    out.emplace_back(item.substr(0, eq), value);
  }
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int study(int argc, const char* const* argv) {
  std::string experiment = "stabilise", out = "study", handover = "off", params, plant_file, log_tables = "current_command,plant_truth", at = "switch-off";
  double theta_d_deg = 0.0, alpha = ChainedFormConfig{}.alpha, duration = 0.0;
  double sigma_pos_cm = 1.0, sigma_angle_deg = 2.0;
  int runs = 10, seed = 1, jobs = 0, log_every = 1;
  bool full_log = false;
  cli::ArgParser p("hdrive study",
                   "Runs Appendix A's chained-form experiment N times from seeded random perturbations of the\n"
                   "initial state (and optionally of plant parameters), in parallel, each run writing its own\n"
                   "log, and prints the table of remaining errors (Tables A.2-A.9) computed from those logs.\n"
                   "Writes OUT/run-NNN.db, OUT/table.csv and OUT/table.md.");
  p.choice("experiment", &experiment, {"stabilise", "stabilise-mirrored"},
           "Figure A.2 (a) or its mirror (b) (default stabilise)");
  p.option("runs", &runs, "N", "number of runs (default 10)", 1, 10000);
  p.option("seed", &seed, "S", "seed of the perturbations (default 1)", 0, 2147483647);
  p.option("jobs", &jobs, "J", "parallel workers (default: the online CPUs; never more)", 0, 4096);
  p.option("sigma-position", &sigma_pos_cm, "CM", "std of the r_x and r_y offsets at t = 0 (default 1)", 0.0, 10.0);
  p.option("sigma-angle", &sigma_angle_deg, "DEG", "std of the theta offset at t = 0 (default 2)", 0.0, 30.0);
  p.option("perturb-params", &params, "LIST",
           "plant parameters scaled by 1 + s N(0,1) per run, as NAME=s,... (k_m, m_x, m_y, m_3, I, l, c_s, c_v)");
  p.option("params", &plant_file, "FILE",
           "rigid3 plant parameter file (default Table 4.1; sim/params/rigid3-tilted.yaml: the tilted platform of Tables A.4-A.9)");
  p.option("theta-d", &theta_d_deg, "DEG", "reference link angle (default 0)", -55.0, 55.0);
  p.option("alpha", &alpha, "X", "switch-off threshold (A.1), SI units (default 0.005)", 1e-6, 1.0);
  p.choice("handover", &handover, {"off", "hold"}, "after the switch-off: amplifiers off (default) or hold");
  p.option("duration", &duration, "S", "simulated seconds per run (default: the experiment's 40 s)", 0.0, 86400.0);
  p.choice("at", &at, {"switch-off", "end"},
           "where the remaining error is read: the switch-off (A.1) sample (default; the last sample if none) or the end");
  p.option("log-tables", &log_tables, "LIST", "tables each run logs (default current_command,plant_truth: what the table reads)");
  p.option("log-every", &log_every, "N", "log samples with seq % N == 0 and the last (default 1)", 1, 1000000);
  p.flag("full-log", &full_log, "log every table of every sample, as hdrive simulate does");
  p.option("out", &out, "DIR", "output directory (default study)");
  p.epilog("Example: hdrive study --experiment stabilise-mirrored --runs 8 --seed 2 --out study-a2\n"
           "Tilted platform, Table A.7: hdrive study --params sim/params/rigid3-tilted.yaml --theta-d -5 --experiment stabilise-mirrored --runs 10");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;

  sim::StudyConfig c;
  c.base.controller = nodes::ControllerKind::chained;
  c.base.experiment = experiment;
  c.base.duration = duration;
  c.base.chained.target = Vec3{0.0, 0.0, theta_d_deg * std::numbers::pi / 180.0};
  c.base.chained.alpha = alpha;
  c.base.chained.handover = handover == "hold" ? ChainedHandover::hold : ChainedHandover::amplifiers_off;
  c.runs = runs;
  c.seed = static_cast<std::uint64_t>(seed);
  c.sigma_position = sigma_pos_cm / 100.0;
  c.sigma_angle = sigma_angle_deg * std::numbers::pi / 180.0;
  c.workers = jobs;
  c.dir = out;
  c.log.tables = full_log ? std::vector<std::string>{} : split_list(log_tables);
  c.log.every = full_log ? 1 : static_cast<std::uint64_t>(log_every);
  try {
    if (!plant_file.empty()) {
      const PlantParams loaded = load_plant_params(plant_file);
      if (loaded.model != ModelKind::rigid3) throw std::invalid_argument(plant_file + " holds a tilt4 parameter set; studies run rigid3");
      c.base.rigid3 = loaded.rigid3;
      c.base.twin = loaded.effects;
    }
    c.param_sigma = parse_param_sigmas(params);
    for (int i = 0; i < runs; ++i) (void)sim::study_run_config(c, i);  // names checked before any run
  } catch (const std::exception& e) {  // also load_plant_params' runtime_error for a bad file
    std::cerr << "hdrive study: " << e.what() << "\n";
    return 2;
  }
  const auto logged = [&](const char* table) {
    return c.log.tables.empty() || std::find(c.log.tables.begin(), c.log.tables.end(), table) != c.log.tables.end();
  };
  if (!logged("plant_truth") || (at == "switch-off" && !logged("current_command"))) {
    std::cerr << "hdrive study: --log-tables must include plant_truth (and current_command for --at switch-off)\n";
    return 2;
  }
  c.meta = {{"command_line", command_line(argc, argv)},
            {"controller", "chained"},
            {"rate_hz", std::to_string(c.base.rate)},
            {"plant_params", to_yaml(c.base.rigid3) + effects_yaml(c.base.twin)}};  // before the per-run perturbation

  const auto wall0 = std::chrono::steady_clock::now();
  const std::vector<std::string> logs = sim::run_study(c);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const sim::StudyTable table =
      sim::study_table(logs, at == "end" ? sim::StudyErrorAt::end : sim::StudyErrorAt::switch_off);  // from the logs, not from the runs' memory
  write_file((std::filesystem::path(out) / "table.csv").string(), sim::format_csv(table));
  write_file((std::filesystem::path(out) / "table.md").string(), sim::format_markdown(table));
  std::printf("hdrive study: %s, theta_d %g deg, %d runs, seed %d, %d workers, %.2f s wall; errors at the %s\n",
              experiment.c_str(), theta_d_deg, runs, seed, table.workers, wall, at.c_str());
  std::printf("%s", sim::format_text(table).c_str());
  int faults = 0;
  for (const auto& r : table.rows) faults += r.fault ? 1 : 0;
  if (faults > 0) std::printf("supervisor fault in %d run(s) (_meta supervisor_fault of their logs)\n", faults);
  std::printf("logs and table: %s/\n", out.c_str());
  return 0;
}

}  // namespace hdrive::tool
