#include "hdrive/log/log_reader.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "sqlite_db.h"

namespace hdrive::log {

namespace {

std::string column_text(sqlite3_stmt* stmt, int index) {
  const unsigned char* text = sqlite3_column_text(stmt, index);
  return text != nullptr ? std::string(reinterpret_cast<const char*>(text),
                                       static_cast<std::size_t>(sqlite3_column_bytes(stmt, index)))
                         : std::string();
}

ColumnType parse_type(std::string_view name) {
  if (name == "INTEGER") return ColumnType::integer;
  if (name == "TEXT") return ColumnType::text;
  return ColumnType::real;
}

}  // namespace

const ColumnData& TableData::column(std::string_view name) const {
  for (const ColumnData& c : columns) {
    if (c.spec.name == name) return c;
  }
  throw std::out_of_range("hdrive::log: table '" + topic + "' has no column '" +
                          std::string(name) + "'");
}

struct LogReader::Impl {
  explicit Impl(const std::string& path)
      : db(path, SQLITE_OPEN_READONLY, "cannot open log file") {}
  detail::Db db;
};

LogReader::LogReader(const std::string& path) : impl_(std::make_unique<Impl>(path)) {
  detail::Statement check = impl_->db.prepare(
      "SELECT count(*) FROM sqlite_master WHERE type='table' AND name IN ('_columns', '_meta')");
  // A file that is not SQLite at all fails here, inside prepare or step.
  impl_->db.step(check);
  if (sqlite3_column_int(check.get(), 0) != 2) {
    throw std::runtime_error("hdrive::log: '" + path +
                             "' is not an hdrive log (no _columns and _meta tables)");
  }
}

LogReader::~LogReader() = default;

std::vector<std::string> LogReader::topics() const {
  detail::Statement stmt = impl_->db.prepare(
      "SELECT name FROM sqlite_master WHERE type='table' AND substr(name, 1, 1) <> '_' "
      "ORDER BY rowid");
  std::vector<std::string> names;
  while (impl_->db.step(stmt)) names.push_back(column_text(stmt.get(), 0));
  return names;
}

std::vector<ColumnSpec> LogReader::columns(std::string_view topic) const {
  detail::Statement stmt = impl_->db.prepare(
      "SELECT name, type, unit, description FROM _columns WHERE topic = ? ORDER BY rowid");
  detail::bind_text(stmt.get(), 1, topic);
  std::vector<ColumnSpec> specs;
  while (impl_->db.step(stmt)) {
    specs.push_back({column_text(stmt.get(), 0), parse_type(column_text(stmt.get(), 1)),
                     column_text(stmt.get(), 2), column_text(stmt.get(), 3)});
  }
  if (specs.empty()) {
    throw std::invalid_argument("hdrive::log: no topic '" + std::string(topic) + "' in '" +
                                impl_->db.path() + "'");
  }
  return specs;
}

TableData LogReader::read(std::string_view topic) const { return read_columns(topic, columns(topic)); }

TableData LogReader::read(std::string_view topic, std::span<const std::string_view> names) const {
  const std::vector<ColumnSpec> all = columns(topic);
  std::vector<ColumnSpec> chosen;
  for (const std::string_view name : names) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const ColumnSpec& c) { return c.name == name; });
    if (it == all.end()) {
      throw std::out_of_range("hdrive::log: table '" + std::string(topic) + "' has no column '" + std::string(name) + "'");
    }
    chosen.push_back(*it);
  }
  return read_columns(topic, std::move(chosen));
}

TableData LogReader::read_columns(std::string_view topic, std::vector<ColumnSpec> specs) const {
  TableData table{std::string(topic), {}};
  std::string select = "SELECT ";
  for (ColumnSpec& spec : specs) {
    select += (table.columns.empty() ? "" : ", ") + detail::quote(spec.name);
    table.columns.push_back({std::move(spec), {}, {}});
  }
  detail::Statement stmt =
      impl_->db.prepare(select + " FROM " + detail::quote(topic) + " ORDER BY rowid");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  while (impl_->db.step(stmt)) {
    for (std::size_t i = 0; i < table.columns.size(); ++i) {
      ColumnData& column = table.columns[i];
      const int index = static_cast<int>(i);
      const int kind = sqlite3_column_type(stmt.get(), index);
      if (column.spec.type == ColumnType::text) {
        column.values.push_back(nan);
        column.text.push_back(column_text(stmt.get(), index));
      } else if (kind == SQLITE_INTEGER) {
        column.values.push_back(static_cast<double>(sqlite3_column_int64(stmt.get(), index)));
      } else if (kind == SQLITE_FLOAT) {
        column.values.push_back(sqlite3_column_double(stmt.get(), index));
      } else {
        column.values.push_back(nan);
      }
    }
  }
  return table;
}

std::optional<std::string> LogReader::meta(std::string_view key) const {
  detail::Statement stmt = impl_->db.prepare("SELECT value FROM _meta WHERE key = ?");
  detail::bind_text(stmt.get(), 1, key);
  if (!impl_->db.step(stmt)) return std::nullopt;
  return column_text(stmt.get(), 0);
}

std::vector<std::pair<std::string, std::string>> LogReader::meta_entries() const {
  detail::Statement stmt = impl_->db.prepare("SELECT key, value FROM _meta ORDER BY key");
  std::vector<std::pair<std::string, std::string>> entries;
  while (impl_->db.step(stmt)) entries.emplace_back(column_text(stmt.get(), 0), column_text(stmt.get(), 1));
  return entries;
}

std::vector<Gap> LogReader::gaps() const {
  detail::Statement stmt = impl_->db.prepare(
      "SELECT topic, t, expected_seq, received_seq FROM _gaps ORDER BY rowid");
  std::vector<Gap> gaps;
  while (impl_->db.step(stmt)) {
    gaps.push_back({column_text(stmt.get(), 0), sqlite3_column_double(stmt.get(), 1),
                    sqlite3_column_int64(stmt.get(), 2), sqlite3_column_int64(stmt.get(), 3)});
  }
  return gaps;
}

const std::string& LogReader::path() const noexcept { return impl_->db.path(); }

}  // namespace hdrive::log
