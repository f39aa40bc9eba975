// RunLog writes every topic of every sample; summarize() reports what the samples say
// (recomputed here from the records themselves).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hdrive/log/log_reader.h"
#include "hdrive/log/log_writer.h"
#include "hdrive/log/log_rows.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/sim/logged_run.h"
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

std::vector<SampleRecord> run_and_log(const nodes::SimulationConfig& c, const fs::path& path) {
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
  log::Row row{};
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto cells = log::to_row(records[k].*member, row);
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
  nodes::SimulationConfig c;
  c.plant = nodes::PlantKind::tilt4;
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

/// Row k of `table` as bit patterns (INTEGER cells as the double LogReader gives, NaN = NULL).
std::vector<std::uint64_t> row_bits(const log::TableData& table, std::size_t k) {
  std::vector<std::uint64_t> bits;
  for (const auto& column : table.columns) bits.push_back(std::bit_cast<std::uint64_t>(column.values[k]));
  return bits;
}

/// A chained-form run: 2.1 s at 2 kHz = 4200 samples, 25200 rows: two commits (10000 rows) in
/// the middle of batches and a last batch of 4200 % 64 = 40 rows.
nodes::SimulationConfig chained_run() {
  nodes::SimulationConfig c;
  c.controller = nodes::ControllerKind::chained;
  c.experiment = "stabilise";
  c.duration = 2.1;
  return c;
}

// hdrive simulate's log (run_logged: the numeric tables' pages written by LogWriter's
// direct_pages, past SQLite's INSERT) holds the same rows as the row-by-row writer it replaced:
// every table, every row in order, every cell's bits.
TEST(RunLog, BatchedLogEqualsRowByRowLog) {
  const nodes::SimulationConfig c = chained_run();
  const fs::path reference = temp_log("row-by-row.db"), batched = temp_log("batched.db");
  (void)run_and_log(c, reference);
  (void)run_logged(c, batched.string());
  const log::LogReader a(reference.string()), b(batched.string());
  for (const char* topic : kRunLogTables) {
    const auto ta = a.read(topic), tb = b.read(topic);
    ASSERT_EQ(ta.rows(), 4200u) << topic;
    ASSERT_EQ(tb.rows(), ta.rows()) << topic;
    for (std::size_t k = 0; k < ta.rows(); ++k) ASSERT_EQ(row_bits(tb, k), row_bits(ta, k)) << topic << " row " << k;
  }
  fs::remove_all(reference.parent_path());
}

// A reduced log keeps the named tables only, the samples with seq % every == 0 and the last
// one, each row equal to the full log's row of that sample.
TEST(RunLog, ReducedLogRowsAreTheFullLogsRows) {
  const nodes::SimulationConfig c = chained_run();
  const fs::path full = temp_log("full.db"), reduced = temp_log("reduced.db");
  (void)run_logged(c, full.string());
  LoggedRunOptions options;
  options.log.tables = {"plant_truth", "supervisor_telemetry"};
  options.log.every = 64;
  (void)run_logged(c, reduced.string(), options);
  const log::LogReader a(full.string()), b(reduced.string());
  auto topics = b.topics();
  std::sort(topics.begin(), topics.end());
  EXPECT_EQ(topics, (std::vector<std::string>{"plant_truth", "supervisor_telemetry"}));
  for (const char* topic : {"plant_truth", "supervisor_telemetry"}) {
    const auto ta = a.read(topic), tb = b.read(topic);
    std::vector<std::size_t> kept;  // full-log rows (row k is sample seq k) the reduced log keeps
    for (std::size_t k = 0; k < ta.rows(); k += 64) kept.push_back(k);
    if (kept.back() != ta.rows() - 1) kept.push_back(ta.rows() - 1);
    ASSERT_EQ(tb.rows(), kept.size()) << topic;
    ASSERT_EQ(kept.size(), 4200u / 64 + 2);  // 0, 64, ..., 4160 and the last, 4199
    for (std::size_t i = 0; i < kept.size(); ++i) {
      // The sample's seq: plant_truth's own, the telemetry's measured_seq (its seq is its own count).
      const char* sample_seq = std::string_view(topic) == "plant_truth" ? "seq" : "measured_seq";
      EXPECT_EQ(tb.column(sample_seq).values[i], static_cast<double>(kept[i])) << topic;
      ASSERT_EQ(row_bits(tb, i), row_bits(ta, kept[i])) << topic << " sample " << kept[i];
    }
  }
  LoggedRunOptions unknown;
  unknown.log.tables = {"plant"};
  EXPECT_THROW((void)run_logged(c, temp_log("bad.db").string(), unknown), std::invalid_argument);
  fs::remove_all(full.parent_path());
}

TEST(RunSummary, ReportsWhatTheSamplesSay) {
  nodes::SimulationConfig c;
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
    (void)writer.add_table(log::table_spec<signals::PlantTruth>());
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
