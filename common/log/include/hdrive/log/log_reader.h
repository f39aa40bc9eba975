// LogReader: reads a run log written by LogWriter (offline analysis, export, tests).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hdrive/log/table_spec.h"

namespace hdrive::log {

/// One column of a table as read back. values holds every row (INTEGER converted to double,
/// exact up to 2^53; NULL, i.e. a logged NaN, as NaN; TEXT as NaN); text holds the rows of a
/// TEXT column and is empty otherwise.
struct ColumnData {
  ColumnSpec spec;
  std::vector<double> values;
  std::vector<std::string> text;
};

/// A whole table, columns in table order, rows in insertion order.
struct TableData {
  std::string topic;
  std::vector<ColumnData> columns;
  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().values.size(); }
  /// The column called name; throws std::out_of_range naming it if there is none.
  const ColumnData& column(std::string_view name) const;
};

/// One row of _gaps.
struct Gap {
  std::string topic;
  double t = 0.0;
  std::int64_t expected_seq = 0;
  std::int64_t received_seq = 0;
};

class LogReader {
 public:
  /// Opens path read-only. Throws std::runtime_error naming path if it cannot be opened or is
  /// not an hdrive log (no _columns/_meta tables).
  explicit LogReader(const std::string& path);
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;
  ~LogReader();

  /// Topic tables (every table whose name does not start with '_'), in creation order.
  std::vector<std::string> topics() const;
  /// The columns of topic as documented in _columns; throws std::invalid_argument naming the
  /// topic and the file if there is no such topic.
  std::vector<ColumnSpec> columns(std::string_view topic) const;
  /// Every row of topic; throws like columns() for an unknown topic.
  TableData read(std::string_view topic) const;
  /// Every row of the named columns of topic, in the order named: the same values as read()
  /// gives for them, for less work when a few of many columns are needed. Throws like columns()
  /// for an unknown topic and std::out_of_range naming an unknown column.
  TableData read(std::string_view topic, std::span<const std::string_view> names) const;
  /// _meta(key), or nullopt.
  std::optional<std::string> meta(std::string_view key) const;
  /// Every (key, value) of _meta, by key.
  std::vector<std::pair<std::string, std::string>> meta_entries() const;
  /// Every row of _gaps in insertion order.
  std::vector<Gap> gaps() const;

  const std::string& path() const noexcept;

 private:
  TableData read_columns(std::string_view topic, std::vector<ColumnSpec> specs) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hdrive::log
