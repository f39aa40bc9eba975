// Writes a small synthetic run log with LogWriter for the plot_run.py test: the tables and
// IDL column names the script reads (plant_truth, supervisor_telemetry, servo_telemetry).
// Usage: make_plot_fixture OUT.db [--no-servo]
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "hdrive/log/log_writer.h"

namespace {

using hdrive::log::ColumnSpec;
using hdrive::log::ColumnType;
using hdrive::log::LogWriter;
using hdrive::log::TableSpec;

/// A REAL table whose columns are (name, unit) pairs, t first.
TableSpec real_table(const std::string& name,
                     const std::vector<std::pair<std::string, std::string>>& columns) {
  TableSpec spec{name, {}};
  for (const auto& [column, unit] : columns) {
    spec.columns.push_back({column, ColumnType::real, unit, "synthetic " + column});
  }
  return spec;
}

/// Quintic smooth step from 0 to 1 over [0, 1] and its derivative.
double smooth(double s) { return s <= 0 ? 0 : s >= 1 ? 1 : s * s * s * (10 - 15 * s + 6 * s * s); }
double smooth_dot(double s) { return s <= 0 || s >= 1 ? 0 : 30 * s * s * (1 - s) * (1 - s); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_plot_fixture OUT.db [--no-servo]\n");
    return 2;
  }
  const bool servo = !(argc > 2 && std::string(argv[2]) == "--no-servo");
  try {
    LogWriter writer(argv[1], {.overwrite = true});
    const auto plant = writer.add_table(real_table(
        "plant_truth", {{"t", "s"}, {"r_x", "m"}, {"r_y", "m"}, {"theta", "rad"},
                        {"r_x_dot", "m/s"}, {"r_y_dot", "m/s"}, {"theta_dot", "rad/s"},
                        {"i_x", "A"}, {"i_y1", "A"}, {"i_y2", "A"}}));
    const auto sup = writer.add_table(real_table(
        "supervisor_telemetry", {{"t", "s"}, {"r_x_ref", "m"}, {"r_y_ref", "m"},
                                 {"r_x_ref_dot", "m/s"}, {"r_y_ref_dot", "m/s"},
                                 {"e_r_x", "m"}, {"e_r_y", "m"}}));
    const auto servo_table = servo ? writer.add_table(real_table(
        "servo_telemetry", {{"t", "s"}, {"e_x", "m"}, {"e_y1", "m"}, {"e_y2", "m"}}))
                                   : hdrive::log::TableHandle{};
    constexpr double dt = 1e-3;
    for (int k = 0; k <= 4000; ++k) {
      const double t = k * dt;
      const double s = (t - 0.5) / 1.5;
      const double ref_x = 0.2 + 0.1 * smooth(s), ref_y = 0.2 + 0.15 * smooth(s);
      const double ref_x_dot = 0.1 * smooth_dot(s) / 1.5, ref_y_dot = 0.15 * smooth_dot(s) / 1.5;
      const double ringing = t > 0.5 ? std::exp(-3 * (t - 0.5)) * std::sin(12 * t) : 0.0;
      const double e_x = 0.004 * ringing, e_y = -0.006 * ringing;
      const double theta = 0.05 * ringing;
      const double plant_row[] = {t, ref_x + e_x, ref_y + e_y, theta, ref_x_dot, ref_y_dot,
                                  t > 0.5 ? 0.6 * std::cos(12 * t) : 0.0, 2 * ringing, 1.5 + ringing,
                                  1.5 - ringing};
      writer.append(plant, plant_row);
      const double sup_row[] = {t, ref_x, ref_y, ref_x_dot, ref_y_dot, e_x, e_y};
      writer.append(sup, sup_row);
      if (servo) {
        const double servo_row[] = {t, -0.2 * e_x, -0.2 * e_y, 0.25 * e_y};
        writer.append(servo_table, servo_row);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_plot_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
