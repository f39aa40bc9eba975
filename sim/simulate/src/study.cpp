#include "hdrive/sim/study.h"

#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "hdrive/control/experiments.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/sim/logged_run.h"

namespace hdrive::sim {
namespace {

double* rigid3_param(Rigid3Params& p, const std::string& name) {
  if (name == "k_m") return &p.k_m;
  if (name == "m_x") return &p.m_x;
  if (name == "m_y") return &p.m_y;
  if (name == "m_3") return &p.m_3;
  if (name == "I") return &p.I;
  if (name == "l") return &p.l;
  if (name == "c_s") return &p.friction.c_s;
  if (name == "c_v") return &p.friction.c_v;
  return nullptr;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

int online_cpus() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace

nodes::SimulationConfig study_run_config(const StudyConfig& config, int index) {
  nodes::SimulationConfig c = config.base;
  const auto e = experiment_by_name(c.experiment, 1.0 / c.rate);
  if (!e) throw std::invalid_argument("unknown experiment '" + c.experiment + "'");
  std::seed_seq seq{static_cast<std::uint32_t>(config.seed), static_cast<std::uint32_t>(config.seed >> 32),
                    static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> normal(0.0, 1.0);
  Rigid3State x0 = c.initial_state.value_or(e->x0);
  x0(0) += config.sigma_position * normal(rng);
  x0(1) += config.sigma_position * normal(rng);
  x0(2) += config.sigma_angle * normal(rng);
  c.initial_state = x0;
  for (const auto& [name, sigma] : config.param_sigma) {
    if (c.plant != nodes::PlantKind::rigid3) throw std::invalid_argument("study: parameter perturbations need the rigid3 plant");
    double* p = rigid3_param(c.rigid3, name);
    if (p == nullptr) {
      throw std::invalid_argument("study: unknown rigid3 parameter '" + name + "' (known: k_m, m_x, m_y, m_3, I, l, c_s, c_v)");
    }
    *p *= 1.0 + sigma * normal(rng);
  }
  return c;
}

int study_workers(const StudyConfig& config) {
  const int cpus = online_cpus();
  const int wanted = config.workers > 0 ? std::min(config.workers, cpus) : cpus;
  return std::max(1, std::min(wanted, config.runs));
}

std::string study_run_path(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%03d.db", index + 1);
  return (std::filesystem::path(dir) / name).string();
}

std::vector<std::string> run_study(const StudyConfig& config) {
  if (config.runs < 1) throw std::invalid_argument("study: runs must be >= 1");
  std::filesystem::create_directories(config.dir);
  std::vector<nodes::SimulationConfig> runs;  // every configuration first: bad input fails before any run
  for (int i = 0; i < config.runs; ++i) runs.push_back(study_run_config(config, i));
  std::vector<std::string> paths;
  for (int i = 0; i < config.runs; ++i) paths.push_back(study_run_path(config.dir, i));
  const int workers = study_workers(config);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  const auto work = [&](int worker) {
    try {
      // Run i goes to worker i % workers: which runs share a worker does not depend on timing.
      for (int i = worker; i < config.runs; i += workers) {
        const nodes::SimulationConfig& c = runs[static_cast<std::size_t>(i)];
        LoggedRunOptions options;
        options.log = config.log;
        options.overwrite = true;
        options.meta = config.meta;
        const Vec3 target = c.controller == nodes::ControllerKind::chained ? c.chained.target : Vec3::Zero();
        const Rigid3State& x0 = *c.initial_state;
        options.meta.insert(options.meta.end(),
                            {{"study_run", std::to_string(i + 1)},
                             {"study_seed", std::to_string(config.seed)},
                             {"study_worker", std::to_string(worker)},
                             {"study_thread", std::to_string(static_cast<long>(syscall(SYS_gettid)))},
                             {"study_target", number(target(0)) + " " + number(target(1)) + " " + number(target(2))},
                             {"study_initial_state", number(x0(0)) + " " + number(x0(1)) + " " + number(x0(2))},
                             {"experiment", c.experiment}});
        options.record_fault = true;
        (void)run_logged(c, paths[static_cast<std::size_t>(i)], options);
      }
    } catch (...) {
      errors[static_cast<std::size_t>(worker)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(work, w);
  work(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return paths;
}

namespace {

/// The plant_truth row at the first sample with the amplifiers commanded off after being on.
std::optional<std::size_t> switch_off_row(const log::LogReader& reader, const log::TableData& truth) {
  const log::TableData command = reader.read("current_command");
  const auto& enable = command.column("enable").values;
  const auto& sample = command.column("measured_seq").values;
  bool was_on = false;
  for (std::size_t k = 0; k < command.rows(); ++k) {
    if (enable[k] != 0.0) {
      was_on = true;
    } else if (was_on) {
      const auto& seq = truth.column("seq").values;
      const auto it = std::lower_bound(seq.begin(), seq.end(), sample[k]);
      if (it != seq.end()) return static_cast<std::size_t>(it - seq.begin());
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace

StudyTable study_table(const std::vector<std::string>& logs, StudyErrorAt at) {
  StudyTable table;
  std::set<std::string> workers;
  for (const std::string& path : logs) {
    const log::LogReader reader(path);
    const auto target_text = reader.meta("study_target");
    if (!target_text) throw std::runtime_error("study: " + path + " has no _meta study_target");
    std::istringstream in(*target_text);
    double target[3];
    if (!(in >> target[0] >> target[1] >> target[2])) throw std::runtime_error("study: " + path + ": bad study_target");
    const log::TableData truth = reader.read("plant_truth");
    if (truth.rows() == 0) throw std::runtime_error("study: " + path + " has no plant_truth rows");
    std::size_t last = truth.rows() - 1;
    if (at == StudyErrorAt::switch_off) last = switch_off_row(reader, truth).value_or(last);
    StudyRow row;
    row.run = static_cast<int>(table.rows.size()) + 1;
    if (const auto run = reader.meta("study_run")) row.run = std::stoi(*run);
    row.e_r_x = 100.0 * (truth.column("r_x").values[last] - target[0]);
    row.e_r_y = 100.0 * (truth.column("r_y").values[last] - target[1]);
    row.e_theta = (truth.column("theta").values[last] - target[2]) * 180.0 / std::numbers::pi;
    row.t = truth.column("t").values[last];
    const auto worker = reader.meta("study_worker");
    row.worker = worker ? std::stoi(*worker) : 0;
    workers.insert(worker.value_or(""));
    const auto fault = reader.meta("supervisor_fault");
    row.fault = fault && !fault->empty();
    table.rows.push_back(row);
  }
  table.workers = static_cast<int>(workers.size());
  const double n = static_cast<double>(table.rows.size());
  for (int k = 0; k < 3; ++k) {
    const auto value = [k](const StudyRow& r) { return k == 0 ? r.e_r_x : k == 1 ? r.e_r_y : r.e_theta; };
    double sum = 0.0;
    for (const auto& r : table.rows) sum += value(r);
    table.mean[k] = n > 0 ? sum / n : std::nan("");
    double squares = 0.0;
    for (const auto& r : table.rows) squares += (value(r) - table.mean[k]) * (value(r) - table.mean[k]);
    table.stdev[k] = n > 1 ? std::sqrt(squares / (n - 1.0)) : std::nan("");
  }
  return table;
}

namespace {

std::string format(const StudyTable& t, const char* head, const char* rule, const char* row_format,
                   const char* stat_format) {
  std::string out = head;
  out += rule;
  char line[256];
  for (const auto& r : t.rows) {
    std::snprintf(line, sizeof line, row_format, std::to_string(r.run).c_str(), r.e_r_x, r.e_r_y, r.e_theta);
    out += line;
  }
  std::snprintf(line, sizeof line, stat_format, "mu", t.mean[0], t.mean[1], t.mean[2]);
  out += line;
  std::snprintf(line, sizeof line, stat_format, "sigma", t.stdev[0], t.stdev[1], t.stdev[2]);
  out += line;
  return out;
}

}  // namespace

std::string format_markdown(const StudyTable& t) {
  return format(t, "| measurement | r_x - r_x,d [cm] | r_y - r_y,d [cm] | theta - theta_d [deg] |\n",
                "| ---: | ---: | ---: | ---: |\n", "| %s | %.2f | %.2f | %.2f |\n", "| %s | %.2f | %.2f | %.2f |\n");
}

std::string format_csv(const StudyTable& t) {
  return format(t, "measurement,e_r_x_cm,e_r_y_cm,e_theta_deg\n", "", "%s,%.17g,%.17g,%.17g\n", "%s,%.17g,%.17g,%.17g\n");
}

std::string format_text(const StudyTable& t) {
  return format(t, "measurement   r_x - r_x,d [cm]   r_y - r_y,d [cm]   theta - theta_d [deg]\n", "",
                "%-11s   %16.2f   %16.2f   %21.2f\n", "%-11s   %16.2f   %16.2f   %21.2f\n");
}

}  // namespace hdrive::sim
