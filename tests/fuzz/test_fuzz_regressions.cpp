// Regression tests of fuzz findings whose failure the GCC replay would not notice (undefined
// behaviour without a crash) or that the fuzz input cannot reach (docs/fuzzing.md "Findings").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hdrive/log/run_quality.h"
#include "hdrive/service/config_section.h"
#include "hdrive/service/deployment.h"

namespace {

using hdrive::log::ColumnData;
using hdrive::log::ColumnType;
using hdrive::log::TableData;

TableData table(const std::string& topic, const std::vector<std::pair<std::string, std::vector<double>>>& cols) {
  TableData t{topic, {}};
  for (const auto& [name, values] : cols) t.columns.push_back(ColumnData{{name, ColumnType::real, "", ""}, values, {}});
  return t;
}

// corpus/log_reader/regress-null-seq: a log whose seq column holds a NULL (read as NaN);
// run_quality converted it to an unsigned integer (undefined). Such rows now match nothing.
TEST(FuzzRegression, RunQualitySkipsSeqsThatAreNoSampleNumber) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  hdrive::log::QualityTables t;
  t.measured = table("measured_state", {{"seq", {0, 1, nan, -1, 1e30, 2}}});
  t.commands = table("current_command",
                     {{"measured_seq", {0, nan, 1, -5, 2}}, {"enable", {1, 1, 1, 1, 1}}, {"i_x", {0, 0, 0, 0, 0}},
                      {"i_y1", {0, 0, 0, 0, 0}}, {"i_y2", {0, 0, 0, 0, 0}}});
  t.supervisor = table("supervisor_telemetry", {{"t", {0, 1, 2, 3}},
                                                {"measured_seq", {0, nan, 1, 2}},
                                                {"state", {2, 2, 2, 2}},
                                                {"r_x_ref", {0, 0, 0, 0}},
                                                {"r_y_ref", {0, 0, 0, 0}},
                                                {"e_r_x", {0.1, 0.2, 0.3, 0.4}},
                                                {"e_r_y", {0, 0, 0, 0}}});
  hdrive::log::QualityOptions o;
  o.transient = 0.0;
  const hdrive::log::RunQuality q = hdrive::log::run_quality(t, o);
  EXPECT_EQ(q.samples, 3u);  // seqs 0, 1, 2; NaN, -1 and 1e30 are no samples
  EXPECT_EQ(q.missing, 0u);
  EXPECT_EQ(q.tail, 0u);
  EXPECT_EQ(q.steady_cycles, 4u);
  EXPECT_EQ(q.tracking_samples, 4u);  // without plant_truth e_r needs no seq
  EXPECT_DOUBLE_EQ(q.tracking_max, 0.4);
}

// load_yaml_file on a directory: libstdc++ opens it and throws std::ios_base::failure on the
// first read, which escaped load_deployment (transport_args/regress-config-directory is the
// same for --transport-config).
TEST(FuzzRegression, DeploymentFileThatIsADirectoryIsAConfigError) {
  EXPECT_THROW((void)hdrive::service::load_deployment(HDRIVE_SOURCE_DIR "/deploy"), hdrive::service::ConfigError);
}

}  // namespace
