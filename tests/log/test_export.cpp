// CSV and MAT exports read back independently (strtod, libmatio) equal the log's contents.
#include <gtest/gtest.h>
#include <matio.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <vector>

#include "hdrive/log/csv_export.h"
#include "hdrive/log/mat_export.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/log/log_writer.h"
#include "log_test_util.h"

namespace hdrive::log {
namespace {

using test::TempDir;

/// A log with a numeric table of seeded random doubles (wide exponent range, NaN and ±inf
/// included) and an event table with awkward text.
std::string make_log(const TempDir& dir) {
  const std::string path = dir.file("run.db");
  LogWriter writer(path);
  const TableHandle numbers = writer.add_table(
      {"servo_telemetry", {{"t", ColumnType::real, "s", ""}, {"seq", ColumnType::integer, "", ""},
                           {"e_x", ColumnType::real, "m", ""}, {"e_y1", ColumnType::real, "m", ""}}});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 500; ++i) {
    double e_x = std::ldexp(mantissa(rng), exponent(rng));
    if (i == 3) e_x = std::nan("");
    if (i == 4) e_x = INFINITY;
    if (i == 5) e_x = -INFINITY;
    const Value row[] = {i * 2.5e-4, std::int64_t{i} * 1000003, e_x, mantissa(rng)};
    writer.append(numbers, row);
  }
  const TableHandle events = writer.add_table(
      {"event", {{"t", ColumnType::real, "s", ""}, {"message", ColumnType::text, "", ""}}});
  for (const char* message : {"start", "a \"quoted\", comma", ""}) {
    const Value row[] = {1.0, std::string_view(message)};
    writer.append(events, row);
  }
  return path;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

void expect_identical(double expected, double actual, const std::string& where) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << where;
  } else {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(expected), std::bit_cast<std::uint64_t>(actual))
        << where;
  }
}

TEST(CsvExport, ParsesBackToTheSameDoubles) {
  TempDir dir;
  const LogReader reader(make_log(dir));
  std::stringstream csv;
  export_csv(reader, "servo_telemetry", csv);
  const TableData data = reader.read("servo_telemetry");

  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "t,seq,e_x,e_y1");
  std::size_t row = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> fields = split_csv_line(line);
    ASSERT_EQ(fields.size(), 4U) << line;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      char* end = nullptr;
      const double parsed = std::strtod(fields[c].c_str(), &end);
      EXPECT_EQ(*end, '\0') << fields[c];
      expect_identical(data.columns[c].values[row], parsed,
                       "row " + std::to_string(row) + " column " + std::to_string(c));
    }
    ++row;
  }
  EXPECT_EQ(row, 500U);
  // Integers print as integers.
  EXPECT_NE(csv.str().find(",1000003,"), std::string::npos);
}

TEST(CsvExport, QuotesText) {
  TempDir dir;
  const LogReader reader(make_log(dir));
  std::stringstream csv;
  export_csv(reader, "event", csv);
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> messages;
  while (std::getline(csv, line)) messages.push_back(split_csv_line(line).at(1));
  EXPECT_EQ(messages, (std::vector<std::string>{"start", "a \"quoted\", comma", ""}));
}

TEST(CsvExport, UnknownTopicIsAnError) {
  TempDir dir;
  const LogReader reader(make_log(dir));
  std::stringstream csv;
  EXPECT_THROW(export_csv(reader, "nope", csv), std::invalid_argument);
}

struct MatFile {
  explicit MatFile(const std::string& path) : mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {}
  ~MatFile() {
    if (mat != nullptr) Mat_Close(mat);
  }
  mat_t* mat;
};

TEST(MatExport, ReadsBackWithMatio) {
  TempDir dir;
  const LogReader reader(make_log(dir));
  const std::string path = dir.file("servo.mat");
  export_mat(reader, "servo_telemetry", path);
  const TableData data = reader.read("servo_telemetry");

  MatFile file(path);
  ASSERT_NE(file.mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(file.mat), MAT_FT_MAT5);
  matvar_t* root = Mat_VarRead(file.mat, "servo_telemetry");
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->class_type, MAT_C_STRUCT);
  EXPECT_EQ(Mat_VarGetNumberOfFields(root), 4U);
  for (const ColumnData& column : data.columns) {
    matvar_t* field = Mat_VarGetStructFieldByName(root, column.spec.name.c_str(), 0);
    ASSERT_NE(field, nullptr) << column.spec.name;
    ASSERT_EQ(field->class_type, MAT_C_DOUBLE);
    ASSERT_EQ(field->rank, 2);
    ASSERT_EQ(field->dims[0], column.values.size());
    ASSERT_EQ(field->dims[1], 1U);
    const auto* values = static_cast<const double*>(field->data);
    for (std::size_t i = 0; i < column.values.size(); ++i) {
      expect_identical(column.values[i], values[i], column.spec.name + "[" + std::to_string(i) + "]");
    }
  }
  Mat_VarFree(root);
}

TEST(MatExport, TextBecomesACellArray) {
  TempDir dir;
  const LogReader reader(make_log(dir));
  const std::string path = dir.file("event.mat");
  export_mat(reader, "event", path);
  MatFile file(path);
  ASSERT_NE(file.mat, nullptr);
  matvar_t* root = Mat_VarRead(file.mat, "event");
  ASSERT_NE(root, nullptr);
  matvar_t* cells = Mat_VarGetStructFieldByName(root, "message", 0);
  ASSERT_NE(cells, nullptr);
  ASSERT_EQ(cells->class_type, MAT_C_CELL);
  ASSERT_EQ(cells->dims[0], 3U);
  matvar_t* second = Mat_VarGetCell(cells, 1);
  ASSERT_NE(second, nullptr);
  ASSERT_EQ(second->class_type, MAT_C_CHAR);
  const std::string expected = "a \"quoted\", comma";
  ASSERT_EQ(second->dims[1], expected.size());
  EXPECT_EQ(std::string(static_cast<const char*>(second->data), expected.size()), expected);
  Mat_VarFree(root);
}

TEST(MatExport, BadPathAndUnknownTopicAreErrors) {
  TempDir dir;
  const LogReader reader(make_log(dir));
  const std::string bad = "/nonexistent_hdrive_dir/x.mat";
  test::expect_throw_mentioning([&] { export_mat(reader, "servo_telemetry", bad); }, bad);
  EXPECT_THROW(export_mat(reader, "nope", dir.file("x.mat")), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive::log
