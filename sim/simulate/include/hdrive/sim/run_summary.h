// The summary printed after a run, computed from its log file, so `hdrive simulate` and the
// multi-process `hdrive demo` report the same figures the same way.
#pragma once

#include <string>

#include "hdrive/log/log_reader.h"

namespace hdrive::sim {

struct RunSummary {
  double duration = 0.0;            ///< [s] last logged t
  double transient = 0.0;           ///< [s] errors after this count as steady state
  double peak_error = 0.0;          ///< [m] max |(e_r_x, e_r_y)| while running
  double peak_error_steady = 0.0;   ///< [m] the same for t >= transient
  double final_error = 0.0;         ///< [m] |e_r| at the last running sample
  double rate_window = 0.0;         ///< [s] length of the window mean_theta_dot averages over
  double mean_theta_dot = 0.0;      ///< [rad/s] mean link rate over the last quarter (>= 1 s)
  double final_theta_dot = 0.0;     ///< [rad/s] link rate at the last sample
  double peak_current[3] = {0, 0, 0};       ///< [A] max |i| of X, Y1, Y2 (applied)
  double peak_servo_error[3] = {0, 0, 0};   ///< [m] max |e| of X, Y1, Y2
  double peak_servo_error_steady[3] = {0, 0, 0};  ///< [m] the same for t >= transient
  std::size_t samples = 0;
};

/// Reads plant_truth, supervisor_telemetry and servo_telemetry. Throws std::runtime_error
/// naming what is missing when the log lacks them.
[[nodiscard]] RunSummary summarize(const log::LogReader& log, double transient = 2.0);
/// Human-readable lines (units included).
[[nodiscard]] std::string format_summary(const RunSummary& s);

}  // namespace hdrive::sim
