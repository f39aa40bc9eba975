#include "hdrive/sim/run_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hdrive::sim {

RunSummary summarize(const log::LogReader& reader, double transient) {
  // Only the columns used: reading every column of a full log took longer than the run.
  constexpr std::string_view kTruth[] = {"t", "theta", "theta_dot", "i_x", "i_y1", "i_y2"};
  constexpr std::string_view kSupervisor[] = {"t", "state", "e_r_x", "e_r_y"};
  constexpr std::string_view kServo[] = {"t", "e_x", "e_y1", "e_y2"};
  const auto truth = reader.read("plant_truth", kTruth);
  const auto sup = reader.read("supervisor_telemetry", kSupervisor);
  const auto servo = reader.read("servo_telemetry", kServo);
  RunSummary s;
  s.samples = truth.rows();
  if (s.samples == 0) throw std::runtime_error(reader.path() + ": plant_truth has no rows");
  const auto& t = truth.column("t").values;
  s.duration = t.back();
  s.transient = std::min(transient, 0.25 * s.duration);

  const auto& st = sup.column("state").values;
  const auto& ts = sup.column("t").values;
  const auto& ex = sup.column("e_r_x").values;
  const auto& ey = sup.column("e_r_y").values;
  constexpr double kRunning = 2.0;  // SupervisorState::running
  for (std::size_t k = 0; k < sup.rows(); ++k) {
    if (st[k] != kRunning) continue;
    const double e = std::hypot(ex[k], ey[k]);
    s.peak_error = std::max(s.peak_error, e);
    if (ts[k] >= s.transient) s.peak_error_steady = std::max(s.peak_error_steady, e);
    s.final_error = e;
  }

  // Mean link rate over the last quarter: the link librates about its synchronous rotation for
  // tens of seconds, so an instantaneous rate says little.
  const auto& th = truth.column("theta").values;
  const double window_start = s.duration - std::max(1.0, 0.25 * s.duration);
  // 1 ns of slack: t = seq * T and duration - length round differently, and without it the
  // window can start one sample late, shorter than the length it promises.
  std::size_t k0 = 0;
  while (k0 + 1 < truth.rows() && t[k0] < window_start - 1e-9) ++k0;
  s.rate_window = t.back() - t[k0];
  s.mean_theta_dot = s.rate_window > 0.0 ? (th.back() - th[k0]) / s.rate_window : 0.0;
  s.final_theta_dot = truth.column("theta_dot").values.back();

  const char* currents[3] = {"i_x", "i_y1", "i_y2"};
  const char* errors[3] = {"e_x", "e_y1", "e_y2"};
  const auto& tv = servo.column("t").values;
  for (int a = 0; a < 3; ++a) {
    for (double i : truth.column(currents[a]).values) s.peak_current[a] = std::max(s.peak_current[a], std::abs(i));
    const auto& e = servo.column(errors[a]).values;
    for (std::size_t k = 0; k < e.size(); ++k) {
      s.peak_servo_error[a] = std::max(s.peak_servo_error[a], std::abs(e[k]));
      if (tv[k] >= s.transient) s.peak_servo_error_steady[a] = std::max(s.peak_servo_error_steady[a], std::abs(e[k]));
    }
  }
  return s;
}

std::string format_summary(const RunSummary& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "samples            %zu over %.3f s\n"
                "tracking error     peak %.3e m, after %.2f s %.3e m, final %.3e m\n"
                "link rate          mean over the last %.1f s %.4f rad/s, final %.4f rad/s (circle: 2*pi*0.25 = %.4f)\n"
                "peak currents      X %.3f A, Y1 %.3f A, Y2 %.3f A\n"
                "peak servo error   X %.3e m, Y1 %.3e m, Y2 %.3e m (after %.2f s: %.3e, %.3e, %.3e m)\n",
                s.samples, s.duration, s.peak_error, s.transient, s.peak_error_steady, s.final_error,
                s.rate_window, s.mean_theta_dot, s.final_theta_dot, 2.0 * M_PI * 0.25, s.peak_current[0], s.peak_current[1], s.peak_current[2],
                s.peak_servo_error[0], s.peak_servo_error[1], s.peak_servo_error[2], s.transient,
                s.peak_servo_error_steady[0], s.peak_servo_error_steady[1], s.peak_servo_error_steady[2]);
  return buf;
}

}  // namespace hdrive::sim
