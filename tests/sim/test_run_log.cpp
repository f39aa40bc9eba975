// RunLog writes every topic of every sample; summarize() reports what the samples say
// (recomputed here from the records themselves).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "hdrive/log/log_reader.h"
#include "hdrive/log/log_writer.h"
#include "hdrive/signals/log_rows.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/run_log.h"
#include "hdrive/sim/run_summary.h"

namespace hdrive::sim {
namespace {

namespace fs = std::filesystem;

fs::path temp_log(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hdrive-sim-tests-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p;
}

std::vector<SampleRecord> run_and_log(const SimulationConfig& c, const fs::path& path) {
  std::vector<SampleRecord> records;
  ClosedLoop loop(c);
  log::LogWriter writer(path.string());
  RunLog runlog(writer);
  SampleRecord r;
  while (loop.step(r)) {
    runlog.write(r);
    records.push_back(r);
  }
  writer.close();
  return records;
}

/// Every column of `topic` equals the messages' fields, row by row (NaN as NaN).
template <typename T>
void expect_table_holds(const log::LogReader& reader, const std::vector<SampleRecord>& records, T SampleRecord::*member) {
  const log::TableData table = reader.read(signals::table_name(signals::Reflect<T>::topic));
  ASSERT_EQ(table.rows(), records.size()) << table.topic;
  signals::Row row{};
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto cells = signals::to_row(records[k].*member, row);
    ASSERT_EQ(cells.size(), table.columns.size());
    for (std::size_t col = 0; col < cells.size(); ++col) {
      const double expected = std::holds_alternative<double>(cells[col]) ? std::get<double>(cells[col])
                                                                         : static_cast<double>(std::get<std::int64_t>(cells[col]));
      const double got = table.columns[col].values[k];
      if (std::isnan(expected)) {
        ASSERT_TRUE(std::isnan(got)) << table.topic << "." << table.columns[col].spec.name << " row " << k;
      } else {
        ASSERT_EQ(got, expected) << table.topic << "." << table.columns[col].spec.name << " row " << k;
      }
    }
  }
}

TEST(RunLog, EveryTopicEverySample) {
  SimulationConfig c;
  c.plant = PlantKind::tilt4;
  c.duration = 0.2;
  const fs::path path = temp_log("every-topic.db");
  const auto records = run_and_log(c, path);
  ASSERT_EQ(records.size(), 400u);
  const log::LogReader reader(path.string());
  const std::vector<std::string> expected = {"measured_state", "servo_setpoint", "supervisor_telemetry",
                                             "servo_telemetry", "current_command", "plant_truth"};
  auto topics = reader.topics();
  for (const auto& name : expected) {
    EXPECT_NE(std::find(topics.begin(), topics.end(), name), topics.end()) << name;
  }
  // The columns issue 3 names.
  const auto truth = reader.read("plant_truth");
  for (const char* col : {"t", "r_x", "r_y", "theta", "r_x_dot", "r_y_dot", "theta_dot", "phi", "i_x", "i_y1", "i_y2"}) {
    EXPECT_NO_THROW((void)truth.column(col)) << col;
  }
  const auto sup = reader.read("supervisor_telemetry");
  EXPECT_NO_THROW((void)sup.column("r_x_ref"));
  EXPECT_NO_THROW((void)sup.column("r_y_ref"));
  const auto servo = reader.read("servo_telemetry");
  for (const char* col : {"e_x", "e_y1", "e_y2", "i_x", "i_y1", "i_y2"}) EXPECT_NO_THROW((void)servo.column(col)) << col;

  expect_table_holds(reader, records, &SampleRecord::measured);
  expect_table_holds(reader, records, &SampleRecord::setpoint);
  expect_table_holds(reader, records, &SampleRecord::supervisor);
  expect_table_holds(reader, records, &SampleRecord::servo);
  expect_table_holds(reader, records, &SampleRecord::command);
  expect_table_holds(reader, records, &SampleRecord::truth);
  fs::remove_all(path.parent_path());
}

TEST(RunSummary, ReportsWhatTheSamplesSay) {
  SimulationConfig c;
  c.duration = 3.0;
  const fs::path path = temp_log("summary.db");
  const auto records = run_and_log(c, path);
  const log::LogReader reader(path.string());
  const double transient = 0.5;
  const RunSummary s = summarize(reader, transient);

  // Recomputed from the records (run_summary.h's definitions).
  double peak = 0, peak_steady = 0, final_error = 0;
  double peak_current[3] = {0, 0, 0}, peak_servo[3] = {0, 0, 0}, peak_servo_steady[3] = {0, 0, 0};
  for (const auto& r : records) {
    const double e = std::hypot(r.supervisor.e_r_x, r.supervisor.e_r_y);
    if (r.supervisor.state == signals::SupervisorState::running) {
      peak = std::max(peak, e);
      if (r.supervisor.t >= transient) peak_steady = std::max(peak_steady, e);
      final_error = e;
    }
    const double i[3] = {r.truth.i_x, r.truth.i_y1, r.truth.i_y2};
    const double se[3] = {r.servo.e_x, r.servo.e_y1, r.servo.e_y2};
    for (int a = 0; a < 3; ++a) {
      peak_current[a] = std::max(peak_current[a], std::abs(i[a]));
      peak_servo[a] = std::max(peak_servo[a], std::abs(se[a]));
      if (r.servo.t >= transient) peak_servo_steady[a] = std::max(peak_servo_steady[a], std::abs(se[a]));
    }
  }
  EXPECT_EQ(s.samples, records.size());
  EXPECT_DOUBLE_EQ(s.duration, records.back().truth.t);
  EXPECT_DOUBLE_EQ(s.transient, transient);
  EXPECT_DOUBLE_EQ(s.peak_error, peak);
  EXPECT_DOUBLE_EQ(s.peak_error_steady, peak_steady);
  EXPECT_DOUBLE_EQ(s.final_error, final_error);
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(s.peak_current[a], peak_current[a]) << a;
    EXPECT_DOUBLE_EQ(s.peak_servo_error[a], peak_servo[a]) << a;
    EXPECT_DOUBLE_EQ(s.peak_servo_error_steady[a], peak_servo_steady[a]) << a;
  }
  // Mean rate over the last quarter (at least 1 s): here the last 1 s of 3 s.
  const auto& last = records.back().truth;
  const std::size_t k0 = records.size() - 1 - 2000;  // 1 s at 2 kHz before the last sample
  EXPECT_NEAR(s.rate_window, 1.0, 1e-9);
  EXPECT_NEAR(s.mean_theta_dot, (last.theta - records[k0].truth.theta) / (last.t - records[k0].truth.t), 1e-12);
  EXPECT_EQ(s.final_theta_dot, last.theta_dot);
  // The transient is capped at a quarter of the run.
  EXPECT_DOUBLE_EQ(summarize(reader, 10.0).transient, 0.25 * s.duration);
  const std::string text = format_summary(s);
  EXPECT_NE(text.find("samples"), std::string::npos);
  EXPECT_NE(text.find(std::to_string(s.samples)), std::string::npos);
  fs::remove_all(path.parent_path());
}

TEST(RunSummary, NamesWhatAnIncompleteLogLacks) {
  const fs::path path = temp_log("incomplete.db");
  {
    log::LogWriter writer(path.string());
    (void)writer.add_table(signals::table_spec<signals::PlantTruth>());
    writer.close();
  }
  const log::LogReader reader(path.string());
  try {
    (void)summarize(reader);
    FAIL() << "summarize accepted a log without supervisor_telemetry";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("supervisor_telemetry") != std::string::npos || what.find("plant_truth") != std::string::npos) << what;
  }
  fs::remove_all(path.parent_path());
}

}  // namespace
}  // namespace hdrive::sim
