// run_quality on small synthetic runs written with the real log writer and the real topic
// schemas (log::table_spec), read back from the SQLite file: every count is known by
// construction, and each scenario is built so that a wrong rule gives a different number.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <set>

#include "hdrive/log/log_reader.h"
#include "hdrive/log/log_writer.h"
#include "hdrive/log/run_quality.h"
#include "hdrive/log/log_rows.h"
#include "hdrive/signals/messages.h"
#include "log_test_util.h"

namespace hdrive::log {
namespace {

using test::TempDir;
namespace sg = hdrive::signals;

// run_quality.cpp reads the state column as the enum's ordinal.
static_assert(static_cast<int>(sg::SupervisorState::running) == 2);

constexpr double kRate = 1000.0;

/// A 1 kHz run of samples 0..4999 (t = seq / 1000) plus two samples after the servo's last
/// answer. The supervisor is idle (amplifiers off, commands disabled) before seq 1000, runs
/// from seq 1000 (t = 1 s) to 4949 and holds afterwards, so with a 2 s transient the window is
/// seq 3000..4949 (1950 cycles).
struct Scenario {
  std::set<std::uint64_t> no_answer{10, 11, 3500};      // missing commands
  std::set<std::uint64_t> plant_held_old{1020, 3600, 3601};  // late: the plant kept the previous currents
  std::uint64_t refused = 3800;                        // i_x 7 A: the plant refuses it and holds 0
  std::set<std::uint64_t> y2_at_limit{1500, 3100, 3200, 3300, 3400};  // 1500 is before the window
  std::uint64_t y2_just_below = 3700;                  // 4.9999 A: not at the limit
  bool with_truth = true;
  bool with_commands = true;
};

/// Tracking error of window sample s: distinct values (j + 1) * 1e-6 m for j = s - 3000, so the
/// nearest-rank p99 of the 1950 values is the ceil(1930.5) = 1931st smallest.
double window_error(std::uint64_t s) { return static_cast<double>(s - 3000 + 1) * 1e-6; }

sg::CurrentCommand command_for(std::uint64_t s, const Scenario& sc) {
  sg::CurrentCommand c;
  c.seq = s;
  c.t = static_cast<double>(s) / kRate;
  c.measured_seq = s;
  c.enable = s >= 1000;
  // Disabled commands still carry numbers: the plant holds zero for them, not these.
  c.i_x = s == sc.refused ? 7.0 : 0.5 + 1e-4 * static_cast<double>(s % 97);
  c.i_y1 = -0.25 - 1e-4 * static_cast<double>(s % 13);
  c.i_y2 = sc.y2_at_limit.count(s) ? -5.0 : s == sc.y2_just_below ? 4.9999 : 0.125;
  return c;
}

std::string write_run(const TempDir& dir, const Scenario& sc) {
  const std::string path = dir.file("run.db");
  LogWriter w(path);
  const TableHandle measured = w.add_table(table_spec<sg::MeasuredState>());
  const TableHandle commands = w.add_table(table_spec<sg::CurrentCommand>());
  const TableHandle truth = w.add_table(table_spec<sg::PlantTruth>());
  const TableHandle sup = w.add_table(table_spec<sg::SupervisorTelemetry>());
  Row row{};
  sg::PlantTruth held{};  // what the plant holds (its previous currents for a late command)
  for (std::uint64_t s = 0; s < 5002; ++s) {
    const double t = static_cast<double>(s) / kRate;
    sg::MeasuredState m;
    m.seq = s;
    m.t = t;
    w.append(measured, to_row(m, row));
    if (s >= 5000) continue;  // the graph stopping: the servo answered up to 4999 only
    const sg::CurrentCommand c = command_for(s, sc);
    const bool answered = !sc.no_answer.count(s);
    if (answered && sc.with_commands) w.append(commands, to_row(c, row));
    if (answered && !sc.plant_held_old.count(s)) {
      const bool on = c.enable && s != sc.refused;
      held.i_x = on ? c.i_x : 0.0;
      held.i_y1 = on ? c.i_y1 : 0.0;
      held.i_y2 = on ? c.i_y2 : 0.0;
    }
    sg::SupervisorTelemetry st;
    st.seq = s;
    st.t = t;
    st.measured_seq = s;
    st.state = s < 1000 ? sg::SupervisorState::idle : s < 4950 ? sg::SupervisorState::running : sg::SupervisorState::hold;
    st.r_x_ref = 0.1 + 1e-5 * static_cast<double>(s);
    st.r_y_ref = -0.2;
    // Before the window the errors are huge (they must not enter the p99); in it, distinct.
    const double e = s >= 3000 && s < 4950 ? window_error(s) : 1.0;
    // The supervisor's own e_r differs from the plant's truth (3 * e along y): the source is visible.
    st.e_r_x = 0.0;
    st.e_r_y = 3.0 * e;
    w.append(sup, to_row(st, row));
    if (sc.with_truth) {
      sg::PlantTruth pt = held;
      pt.seq = s;
      pt.t = t;
      pt.r_x = st.r_x_ref + 0.6 * e;  // ||(0.6 e, 0.8 e)|| = e
      pt.r_y = st.r_y_ref - 0.8 * e;
      w.append(truth, to_row(pt, row));
    }
  }
  // The servo's zero-current command on its way out repeats the last measured_seq: the first
  // answer counts, so this one must not make sample 4999 late.
  sg::CurrentCommand off;
  off.seq = 5000;
  off.measured_seq = 4999;
  off.t = 4.999;
  if (sc.with_commands) w.append(commands, to_row(off, row));
  w.close();
  return path;
}

RunQuality quality_of(const Scenario& sc, const TempDir& dir) {
  const LogReader reader(write_run(dir, sc));
  const QualityTables tables = read_quality_tables(reader);
  return run_quality(tables, QualityOptions{2.0, 5.0, 1e-6});
}

TEST(RunQuality, CountsMissingLateAndLimitCyclesOfAKnownRun) {
  TempDir dir;
  const RunQuality q = quality_of(Scenario{}, dir);
  EXPECT_EQ(q.samples, 5000u);
  EXPECT_EQ(q.tail, 2u);
  EXPECT_EQ(q.missing, 3u);
  ASSERT_TRUE(q.late.has_value());
  EXPECT_EQ(*q.late, 3u);
  // Answered: 5000 - 3. Not checkable: the 998 answered disabled samples 0..999 (they ask for
  // the zero the plant holds), so a rule ignoring `enable` would find 998 more late ones.
  EXPECT_EQ(q.late_checked, 3999u);
  EXPECT_DOUBLE_EQ(q.experiment_start, 1.0);
  EXPECT_EQ(q.steady_cycles, 1950u);
  EXPECT_EQ(q.at_limit, 5u);  // 3100..3400 at -5 A on Y2, 3800 at 7 A on X
  EXPECT_EQ(q.tracking_source, "plant_truth");
  EXPECT_EQ(q.tracking_samples, 1950u);
  EXPECT_NEAR(q.tracking_p99, 1931e-6, 1e-15);
  EXPECT_NEAR(q.tracking_max, 1950e-6, 1e-15);
}

TEST(RunQuality, WithoutPlantTruthLateIsUnknownAndTrackingUsesTheSupervisorsError) {
  TempDir dir;
  Scenario sc;
  sc.with_truth = false;
  const LogReader reader(write_run(dir, sc));
  // The logger creates every topic's table: an empty plant_truth means a hardware run.
  const QualityTables tables = read_quality_tables(reader);
  EXPECT_FALSE(tables.truth.has_value());
  const RunQuality q = run_quality(tables);
  EXPECT_FALSE(q.late.has_value());
  EXPECT_EQ(q.missing, 3u);
  EXPECT_EQ(q.tracking_source, "supervisor_telemetry");
  EXPECT_NEAR(q.tracking_p99, 3.0 * 1931e-6, 1e-15);
  EXPECT_NE(quality_json(q).find("\"late\": null"), std::string::npos) << quality_json(q);
}

TEST(RunQuality, WithNoCommandEverySampleIsMissing) {
  TempDir dir;
  Scenario sc;
  sc.with_commands = false;
  const RunQuality q = quality_of(sc, dir);
  EXPECT_EQ(q.samples, 5002u);
  EXPECT_EQ(q.tail, 0u);
  EXPECT_EQ(q.missing, 5002u);
  EXPECT_EQ(q.at_limit, 0u);
  EXPECT_EQ(q.late_checked, 0u);
}

TEST(RunQuality, JsonCarriesEveryFigure) {
  TempDir dir;
  const std::string j = quality_json(quality_of(Scenario{}, dir));
  for (const char* part : {"\"samples\": 5000", "\"tail\": 2", "\"missing\": 3", "\"late\": 3", "\"at_limit\": 5",
                           "\"steady_cycles\": 1950", "\"tracking_p99_m\": 0.001931", "\"tracking_source\": \"plant_truth\""}) {
    EXPECT_NE(j.find(part), std::string::npos) << part << " not in " << j;
  }
}

TEST(RunQuality, MissingColumnIsNamed) {
  QualityTables empty;
  test::expect_throw_mentioning([&] { (void)run_quality(empty); }, "measured_seq");
}

}  // namespace
}  // namespace hdrive::log
