#include "hdrive/log/table_spec.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "log_test_util.h"

namespace hdrive::log {
namespace {

TableSpec good() {
  return {"plant_truth", {{"t", ColumnType::real, "s", "time"},
                          {"seq", ColumnType::integer, "", "sequence"},
                          {"r_x", ColumnType::real, "m", "link x"}}};
}

TEST(TableSpec, IdentifierRule) {
  EXPECT_TRUE(is_identifier("t"));
  EXPECT_TRUE(is_identifier("x_i_ff"));
  EXPECT_TRUE(is_identifier("Y2"));
  EXPECT_TRUE(is_identifier(std::string(63, 'a')));
  EXPECT_FALSE(is_identifier(std::string(64, 'a')));
  EXPECT_FALSE(is_identifier(""));
  EXPECT_FALSE(is_identifier("_meta"));  // reserved for the log's own tables
  EXPECT_FALSE(is_identifier("2x"));
  EXPECT_FALSE(is_identifier("r-x"));
  EXPECT_FALSE(is_identifier("r x"));
  EXPECT_FALSE(is_identifier("a\"b"));
  EXPECT_FALSE(is_identifier("hdrive/plant_truth"));
  EXPECT_FALSE(is_identifier("caf\xc3\xa9"));
}

TEST(TableSpec, AcceptsAGoodSpec) { EXPECT_NO_THROW(validate(good())); }

void expect_rejected(const TableSpec& spec, const std::string& fragment) {
  EXPECT_THROW(validate(spec), std::invalid_argument) << spec.name;
  test::expect_throw_mentioning([&] { validate(spec); }, fragment);
}

TEST(TableSpec, RejectsBadTableName) {
  TableSpec spec = good();
  spec.name = "plant truth";
  expect_rejected(spec, "plant truth");
}

TEST(TableSpec, RejectsBadColumnName) {
  TableSpec spec = good();
  spec.columns[2].name = "r.x";
  expect_rejected(spec, "r.x");
}

TEST(TableSpec, RejectsDuplicateColumn) {
  TableSpec spec = good();
  spec.columns[2].name = "seq";
  expect_rejected(spec, "'seq' repeats");
}

TEST(TableSpec, FirstColumnMustBeRealT) {
  TableSpec spec = good();
  std::swap(spec.columns[0], spec.columns[1]);
  expect_rejected(spec, "first column must be t");
  spec = good();
  spec.columns[0].type = ColumnType::integer;
  expect_rejected(spec, "first column must be t");
  expect_rejected(TableSpec{"empty", {}}, "no columns");
}

TEST(TableSpec, ColumnLimit) {
  TableSpec spec{"wide", {{"t", ColumnType::real, "s", ""}}};
  for (std::size_t i = 1; i < kMaxColumns; ++i) {
    std::string name = std::to_string(i);  // (not "c" + to_string: GCC 12 -Wrestrict false alarm)
    name.insert(0, 1, 'c');
    spec.columns.push_back({name, ColumnType::real, "", ""});
  }
  EXPECT_NO_THROW(validate(spec));
  spec.columns.push_back({"one_too_many", ColumnType::real, "", ""});
  expect_rejected(spec, "at most");
}

TEST(TableSpec, SqlTypeNames) {
  EXPECT_EQ(sql_type_name(ColumnType::real), "REAL");
  EXPECT_EQ(sql_type_name(ColumnType::integer), "INTEGER");
  EXPECT_EQ(sql_type_name(ColumnType::text), "TEXT");
}

}  // namespace
}  // namespace hdrive::log
