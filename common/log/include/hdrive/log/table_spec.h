// The schema of one log table: one table per topic, one column per (flattened) message field.
// See docs/log-format.md for the file format these specs become.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace hdrive::log {

/// Most columns a table may have (the async ring rows are sized by it).
inline constexpr std::size_t kMaxColumns = 32;

/// SQLite storage class of a column. IDL doubles are REAL, integers/booleans/enums INTEGER,
/// strings TEXT.
enum class ColumnType { real, integer, text };

/// "REAL", "INTEGER" or "TEXT": the SQL type name, also stored in _columns.type.
std::string_view sql_type_name(ColumnType type) noexcept;

/// One column: its name (an SQL identifier), type, SI unit ("" if dimensionless, e.g. "m",
/// "rad/s") and a one-line description.
struct ColumnSpec {
  std::string name;
  ColumnType type = ColumnType::real;
  std::string unit;
  std::string description;
};

/// One table. Its name is the topic name without the "hdrive/" prefix; the first column is
/// always t (REAL, seconds).
struct TableSpec {
  std::string name;
  std::vector<ColumnSpec> columns;
};

/// True if name is an identifier the log accepts for tables and columns: an ASCII letter
/// followed by letters, digits or underscores, at most 63 characters (MATLAB's limit, so the
/// MAT export can use it). Names starting with '_' are reserved for the log's own tables.
bool is_identifier(std::string_view name) noexcept;

/// Throws std::invalid_argument naming the table and the offending column unless: the table
/// name and every column name are identifiers, no column name repeats, the first column is
/// t of type REAL, and there are between 1 and kMaxColumns columns.
void validate(const TableSpec& spec);

}  // namespace hdrive::log
