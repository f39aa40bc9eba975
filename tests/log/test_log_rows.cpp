#include <gtest/gtest.h>

#include "hdrive/log/log_rows.h"

namespace {

using namespace hdrive::signals;
using namespace hdrive::log;

TEST(LogRows, SpecPutsTFirstAndKeepsIdlOrder) {
  const auto spec = table_spec<ServoTelemetry>();
  EXPECT_EQ(spec.name, "servo_telemetry");
  ASSERT_EQ(spec.columns.size(), 10u);
  EXPECT_EQ(spec.columns[0].name, "t");
  EXPECT_EQ(spec.columns[1].name, "seq");
  EXPECT_EQ(spec.columns[1].type, ColumnType::integer);
  EXPECT_EQ(spec.columns[3].name, "e_x");
  EXPECT_EQ(spec.columns[3].unit, "m");
  EXPECT_EQ(spec.columns[9].name, "status");
  EXPECT_NO_THROW(hdrive::log::validate(spec));
}

TEST(LogRows, EverySpecIsAValidTable) {
  for_each_message([]<typename T>() { EXPECT_NO_THROW(hdrive::log::validate(table_spec<T>())); });
}

TEST(LogRows, RowValuesFollowTheSpec) {
  MeasuredState m;
  m.seq = 42;
  m.t = 0.0215;
  m.source = PlantSource::hardware;
  m.theta = -1.25;
  Row row;
  const auto cells = to_row(m, row);
  const auto spec = table_spec<MeasuredState>();
  ASSERT_EQ(cells.size(), spec.columns.size());
  EXPECT_DOUBLE_EQ(std::get<double>(cells[0]), 0.0215);
  EXPECT_EQ(std::get<std::int64_t>(cells[1]), 42);
  EXPECT_EQ(std::get<std::int64_t>(cells[2]), 2);
  EXPECT_EQ(spec.columns[7].name, "theta");
  EXPECT_DOUBLE_EQ(std::get<double>(cells[7]), -1.25);
}

TEST(LogRows, TextFieldsAndFallbackTime) {
  ServiceStatus s;
  s.name.assign("servo");
  s.detail.assign(std::string(300, 'x'));
  Row row;
  const auto cells = to_row(s, row, 12.5);
  EXPECT_DOUBLE_EQ(std::get<double>(cells[0]), 12.5);
  EXPECT_EQ(std::get<std::string_view>(cells[2]), "servo");
  EXPECT_EQ(s.detail.view().size(), 127u);  // truncated to the IDL bound
}

}  // namespace
