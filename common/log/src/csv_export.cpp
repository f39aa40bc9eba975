#include "hdrive/log/csv_export.h"

#include <charconv>
#include <cmath>

namespace hdrive::log {

namespace {

void write_number(std::ostream& out, double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  out.write(text, result.ptr - text);
}

void write_quoted(std::ostream& out, std::string_view text) {
  out << '"';
  for (const char c : text) {
    if (c == '"') out << '"';
    out << c;
  }
  out << '"';
}

}  // namespace

void export_csv(const LogReader& reader, std::string_view topic, std::ostream& out) {
  const TableData table = reader.read(topic);
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    out << (c ? "," : "") << table.columns[c].spec.name;
  }
  out << '\n';
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const ColumnData& column = table.columns[c];
      if (c) out << ',';
      if (column.spec.type == ColumnType::text) {
        write_quoted(out, column.text[r]);
      } else {
        write_number(out, column.values[r]);
      }
    }
    out << '\n';
  }
}

}  // namespace hdrive::log
