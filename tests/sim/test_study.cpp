// hdrive study's core: a small study's table comes from its run logs, is repeatable for a seed,
// changes with the seed, and the runs are spread over more than one worker when more than one
// CPU is online.
#include "hdrive/sim/study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>

#include "hdrive/log/log_reader.h"

namespace hdrive::sim {
namespace {

namespace fs = std::filesystem;

StudyConfig small_study(const std::string& name, std::uint64_t seed) {
  StudyConfig c;
  c.base.controller = nodes::ControllerKind::chained;
  c.base.experiment = "stabilise";
  c.base.duration = 1.0;
  c.base.chained.target = Vec3{0.0, 0.0, 5.0 * std::numbers::pi / 180.0};
  c.runs = 4;
  c.seed = seed;
  c.param_sigma = {{"m_3", 0.05}};
  c.dir = (fs::temp_directory_path() / ("hdrive-study-" + std::to_string(::getpid())) / name).string();
  return c;
}

// The tilted platform (sim/params/rigid3-tilted.yaml: tau_g = T_g sin(psi - theta), psi = 185
// degrees, zero at theta = 5 degrees, as the report reads its Tables A.6-A.9). The chained law does
// not know the torque, so where it is not zero at the target it shifts the state the law settles
// in, in the torque's direction and the more the larger it is: |tau_g(-5 deg)| = T_g sin 10 deg >
// |tau_g(0)| = T_g sin 5 deg, both negative. At theta_d = 5 degrees the torque vanishes at the
// target and the run meets (A.1) as on the levelled platform.
TEST(Study, TiltedPlatformShiftsTheLinkTowardsItsEquilibrium) {
  const double deg = std::numbers::pi / 180.0;
  const auto run = [&](double theta_d_deg) {
    StudyConfig c = small_study("tilted", 1);
    c.base.duration = 0.0;  // the experiment's 40 s
    c.base.twin.gravity = {5.136e-4, 185.0 * deg};
    c.base.chained.target = Vec3{0.0, 0.0, theta_d_deg * deg};
    c.param_sigma.clear();
    c.runs = 1;
    const auto logs = run_study(c);
    const StudyRow row = study_table(logs, StudyErrorAt::switch_off).rows.at(0);
    fs::remove_all(fs::path(c.dir).parent_path());
    return row;
  };
  const double alpha = ChainedFormConfig{}.alpha;
  const StudyRow plus5 = run(5.0), zero = run(0.0), minus5 = run(-5.0);
  EXPECT_LT(plus5.t, 39.0);  // switched off
  EXPECT_LE(std::abs(plus5.e_r_x), 100.0 * alpha);
  EXPECT_LE(std::abs(plus5.e_r_y), 100.0 * alpha);
  EXPECT_LE(std::abs(plus5.e_theta), alpha / deg);
  for (const StudyRow& r : {zero, minus5}) EXPECT_GT(r.t, 39.9) << "no switch-off: the law settles off the target";
  EXPECT_LT(zero.e_theta, 0.0);
  EXPECT_LT(minus5.e_theta, zero.e_theta);
}

TEST(Study, TableComesFromTheRunLogs) {
  const StudyConfig c = small_study("logs", 11);
  const auto logs = run_study(c);
  ASSERT_EQ(logs.size(), 4u);
  const StudyTable table = study_table(logs, StudyErrorAt::end);
  ASSERT_EQ(table.rows.size(), 4u);
  double sum[3] = {0, 0, 0};
  for (std::size_t i = 0; i < logs.size(); ++i) {
    // Recomputed here from the log's last plant_truth row ...
    const log::LogReader reader(logs[i]);
    const auto truth = reader.read("plant_truth");
    ASSERT_EQ(truth.rows(), 2000u);  // 1 s at 2 kHz
    const std::size_t last = truth.rows() - 1;
    EXPECT_EQ(table.rows[i].run, static_cast<int>(i) + 1);
    EXPECT_EQ(table.rows[i].e_r_x, 100.0 * truth.column("r_x").values[last]);
    EXPECT_EQ(table.rows[i].e_r_y, 100.0 * truth.column("r_y").values[last]);
    EXPECT_EQ(table.rows[i].e_theta, (truth.column("theta").values[last] - c.base.chained.target(2)) * 180.0 / std::numbers::pi);
    // ... which is the state the run's own closed loop ends in (the log is that run's).
    ClosedLoop loop(study_run_config(c, static_cast<int>(i)));
    SampleRecord r, last_record;
    while (loop.step(r)) last_record = r;
    EXPECT_EQ(truth.column("r_x").values[last], last_record.truth.r_x);
    EXPECT_EQ(truth.column("theta").values[last], last_record.truth.theta);
    sum[0] += table.rows[i].e_r_x;
    sum[1] += table.rows[i].e_r_y;
    sum[2] += table.rows[i].e_theta;
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(table.mean[k], sum[k] / 4.0, 1e-12);
  // Runs differ (perturbed initial states), so sigma is not zero.
  EXPECT_GT(table.stdev[2], 0.0);
  const std::string md = format_markdown(table);
  EXPECT_NE(md.find("| mu |"), std::string::npos);
  EXPECT_NE(md.find("| sigma |"), std::string::npos);
  fs::remove_all(fs::path(c.dir).parent_path());
}

TEST(Study, RepeatableForASeedDifferentForAnother) {
  const auto csv = [](const std::string& name, std::uint64_t seed) {
    return format_csv(study_table(run_study(small_study(name, seed))));
  };
  const std::string a = csv("a", 5), again = csv("again", 5), other = csv("other", 6);
  EXPECT_EQ(a, again);
  EXPECT_NE(a, other);
  fs::remove_all(fs::path(small_study("a", 5).dir).parent_path());
}

TEST(Study, SpreadsRunsOverTheOnlineCpus) {
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  StudyConfig c = small_study("workers", 3);
  c.workers = 64;  // asks for more than any test machine has: capped at the online CPUs
  const int expected = static_cast<int>(std::min<long>(cpus, c.runs));
  EXPECT_EQ(study_workers(c), expected);
  const auto logs = run_study(c);
  const StudyTable table = study_table(logs);
  EXPECT_EQ(table.workers, expected);
  std::set<std::string> threads;  // the thread each run's log says ran it
  for (const auto& path : logs) threads.insert(log::LogReader(path).meta("study_thread").value_or(""));
  EXPECT_EQ(static_cast<int>(threads.size()), expected);
  if (cpus > 1) {
    EXPECT_GT(table.workers, 1);
  }
  fs::remove_all(fs::path(c.dir).parent_path());
}

TEST(Study, RefusesUnknownParameters) {
  StudyConfig c = small_study("bad", 1);
  c.param_sigma = {{"mass", 0.1}};
  EXPECT_THROW((void)study_run_config(c, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive::sim
