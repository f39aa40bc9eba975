// Repeated runs of one experiment with seeded random perturbations (Appendix A's Tables
// A.2-A.9): the runs go in parallel (a thread per worker, at most the online CPUs), each writes
// its own run log, and the table of remaining errors is computed from those logs alone.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/run_log.h"

namespace hdrive::sim {

struct StudyConfig {
  nodes::SimulationConfig base;           ///< the experiment every run repeats (its plant is rigid3)
  int runs = 10;                   ///< N
  std::uint64_t seed = 1;
  double sigma_position = 0.01;    ///< [m] std of the normal offset of r_x and r_y at t = 0
  double sigma_angle = 0.0349;     ///< [rad] std of the offset of theta at t = 0 (2 deg)
  /// Plant parameters (rigid3 names: k_m, m_x, m_y, m_3, I, l, c_s, c_v) scaled by
  /// (1 + s N(0, 1)) per run, s the relative std given here; the controller's model stays nominal.
  std::vector<std::pair<std::string, double>> param_sigma;
  int workers = 0;                 ///< 0: the online CPUs; never more than those, nor than runs
  std::string dir;                 ///< run logs go to dir/run-NNN.db (dir is created)
  RunLogOptions log{.tables = {"current_command", "plant_truth"}, .every = 1};  ///< what each run logs
  std::vector<std::pair<std::string, std::string>> meta;    ///< extra _meta rows of every run log
};

/// The configuration of run `index` (0-based): base with the perturbed initial state and plant
/// parameters drawn from a generator seeded with (seed, index), so a run does not depend on the
/// others or on the worker that runs it. Throws std::invalid_argument for an unknown parameter.
[[nodiscard]] nodes::SimulationConfig study_run_config(const StudyConfig& config, int index);
/// How many workers run_study uses: min(workers or online CPUs, online CPUs, runs).
[[nodiscard]] int study_workers(const StudyConfig& config);
/// dir/run-NNN.db for run index.
[[nodiscard]] std::string study_run_path(const std::string& dir, int index);

/// Runs the study; returns the run logs' paths in run order. Throws the first error of a run
/// (after every worker has stopped). Existing run logs in dir are replaced.
std::vector<std::string> run_study(const StudyConfig& config);

/// One row of the table, read from one run log.
struct StudyRow {
  int run = 0;                 ///< 1-based, as the report numbers its measurements
  double e_r_x = 0.0;          ///< [cm] r_x - r_x,d at the last logged sample
  double e_r_y = 0.0;          ///< [cm]
  double e_theta = 0.0;        ///< [deg] theta - theta_d
  double t = 0.0;              ///< [s] the sample read
  int worker = 0;              ///< the worker that ran it (from the log's _meta)
  bool fault = false;          ///< the supervisor ended in fault (_meta)
};

struct StudyTable {
  std::vector<StudyRow> rows;
  double mean[3] = {0, 0, 0};    ///< mu of r_x [cm], r_y [cm], theta [deg]
  double stdev[3] = {0, 0, 0};   ///< sigma: sample standard deviation (n - 1), as the report's
  int workers = 0;               ///< distinct workers the logs name
};

/// Where a run's remaining error is read. switch_off: the first sample whose current command
/// has the amplifiers off after they were on (the practical-convergence switch-off (A.1) with
/// hand-over off), the last sample if there is none. end: the last logged sample. rigid3 has no
/// friction on the linear axes, so after the switch-off the carriage keeps the velocity (below
/// alpha) it had; the rig's axes stop by friction, which is why the report reads "at rest".
enum class StudyErrorAt { switch_off, end };

/// Reads plant_truth (and current_command for switch_off) and the target (_meta study_target)
/// of each log. Throws std::runtime_error naming a log that lacks them.
[[nodiscard]] StudyTable study_table(const std::vector<std::string>& logs, StudyErrorAt at = StudyErrorAt::switch_off);
/// The table as the report prints it (measurement, r_x - r_x,d [cm], r_y - r_y,d [cm],
/// theta - theta_d [deg], then mu and sigma), two decimals.
[[nodiscard]] std::string format_markdown(const StudyTable& table);
[[nodiscard]] std::string format_csv(const StudyTable& table);
[[nodiscard]] std::string format_text(const StudyTable& table);

}  // namespace hdrive::sim
