#include "hdrive/log/table_spec.h"

#include <stdexcept>
#include <unordered_set>

namespace hdrive::log {

namespace {

bool is_letter(char c) noexcept { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

[[noreturn]] void reject(const TableSpec& spec, const std::string& why) {
  throw std::invalid_argument("hdrive::log: table '" + spec.name + "': " + why);
}

}  // namespace

std::string_view sql_type_name(ColumnType type) noexcept {
  switch (type) {
    case ColumnType::real: return "REAL";
    case ColumnType::integer: return "INTEGER";
    case ColumnType::text: return "TEXT";
  }
  return "REAL";
}

bool is_identifier(std::string_view name) noexcept {
  if (name.empty() || name.size() > 63 || !is_letter(name.front())) return false;
  for (const char c : name) {
    if (!is_letter(c) && !is_digit(c) && c != '_') return false;
  }
  return true;
}

void validate(const TableSpec& spec) {
  if (!is_identifier(spec.name)) {
    reject(spec, "the table name must be a letter followed by letters, digits or '_' (max 63)");
  }
  if (spec.columns.empty()) reject(spec, "no columns (the first column must be t)");
  if (spec.columns.size() > kMaxColumns) {
    reject(spec, std::to_string(spec.columns.size()) + " columns, at most " +
                     std::to_string(kMaxColumns) + " are allowed");
  }
  if (spec.columns.front().name != "t" || spec.columns.front().type != ColumnType::real) {
    reject(spec, "the first column must be t of type REAL (seconds), not '" +
                     spec.columns.front().name + "'");
  }
  std::unordered_set<std::string_view> seen;
  for (const ColumnSpec& column : spec.columns) {
    if (!is_identifier(column.name)) {
      reject(spec, "column '" + column.name +
                       "': a name must be a letter followed by letters, digits or '_' (max 63)");
    }
    if (!seen.insert(column.name).second) reject(spec, "column '" + column.name + "' repeats");
  }
}

}  // namespace hdrive::log
